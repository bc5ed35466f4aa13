//! `BehaviorTree`: ticking (symbolic or through Python callbacks), simulation, rendering, and
//! iteration over nodes.
//!
//! One Python class and its whole method surface (each method a thin conversion over obtea-bt
//! and obtea-export); splitting it would scatter one class's API, which is why the file is a
//! little over 600 lines.

use std::sync::Arc;

use obtea_bt::{self as bt, Node, TickCounters, World};
use obtea_scenario::{self as sc, ActionId, Literal};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyFrozenSet, PyString};

use crate::scenario::PyScenario;
use crate::state::{state_from_py, state_to_py};

/// What a tick returns.
#[pyclass(eq, eq_int, frozen, hash, module = "obtea_rs", name = "Status")]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PyStatus {
    #[pyo3(name = "SUCCESS")]
    Success,
    #[pyo3(name = "FAILURE")]
    Failure,
    #[pyo3(name = "RUNNING")]
    Running,
}

#[pymethods]
impl PyStatus {
    fn __str__(&self) -> &'static str {
        match self {
            PyStatus::Success => "success",
            PyStatus::Failure => "failure",
            PyStatus::Running => "running",
        }
    }
}

impl From<bt::Status> for PyStatus {
    fn from(s: bt::Status) -> Self {
        match s {
            bt::Status::Success => PyStatus::Success,
            bt::Status::Failure => PyStatus::Failure,
            bt::Status::Running => PyStatus::Running,
        }
    }
}

impl From<PyStatus> for bt::Status {
    fn from(s: PyStatus) -> Self {
        match s {
            PyStatus::Success => bt::Status::Success,
            PyStatus::Failure => bt::Status::Failure,
            PyStatus::Running => bt::Status::Running,
        }
    }
}

/// What an action callback may return: a Status, 'success'/'failure'/'running', a bool
/// (True → SUCCESS, False → FAILURE) or None (→ RUNNING: the action ran; tick again).
pub(crate) fn status_from_py(v: &Bound<'_, PyAny>) -> PyResult<bt::Status> {
    if v.is_none() {
        return Ok(bt::Status::Running);
    }
    if let Ok(s) = v.extract::<PyStatus>() {
        return Ok(s.into());
    }
    if let Ok(b) = v.cast::<pyo3::types::PyBool>() {
        return Ok(if b.is_true() {
            bt::Status::Success
        } else {
            bt::Status::Failure
        });
    }
    if let Ok(s) = v.extract::<String>() {
        return match s.to_ascii_lowercase().as_str() {
            "success" => Ok(bt::Status::Success),
            "failure" => Ok(bt::Status::Failure),
            "running" => Ok(bt::Status::Running),
            _ => Err(PyValueError::new_err(format!(
                "action callback returned {s:?}; expected 'success', 'failure' or 'running'"
            ))),
        };
    }
    Err(PyTypeError::new_err(format!(
        "action callback returned {}; expected a Status, a str, a bool or None",
        v.get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default()
    )))
}

/// A node of a tree, for inspection.
#[pyclass(frozen, module = "obtea_rs", name = "TreeNode")]
pub struct PyTreeNode {
    pub(crate) scenario: Arc<sc::Scenario>,
    pub(crate) node: Node,
    /// Depth below the root (0 for the root).
    #[pyo3(get)]
    pub(crate) depth: usize,
}

#[pymethods]
impl PyTreeNode {
    /// 'condition', 'action', 'sequence', 'fallback' or 'inverter'.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.node {
            Node::Condition(_) => "condition",
            Node::Action(_) => "action",
            Node::Sequence { .. } => "sequence",
            Node::Fallback { .. } => "fallback",
            Node::Inverter(_) => "inverter",
        }
    }
    /// The literals of a condition node (empty for other kinds).
    #[getter]
    fn literals(&self) -> Vec<String> {
        match &self.node {
            Node::Condition(l) => l.iter().map(|&x| self.scenario.literal_name(x)).collect(),
            _ => vec![],
        }
    }
    /// The action name of an action node.
    #[getter]
    fn action(&self) -> Option<String> {
        match &self.node {
            Node::Action(a) => Some(self.scenario.actions[*a as usize].name.clone()),
            _ => None,
        }
    }
    /// An action's cost, or a composite's cost-to-goal when the planner recorded it.
    #[getter]
    fn cost(&self) -> Option<u64> {
        match &self.node {
            Node::Action(a) => Some(self.scenario.actions[*a as usize].cost),
            Node::Sequence { cost, .. } | Node::Fallback { cost, .. } => *cost,
            _ => None,
        }
    }
    #[getter]
    fn children(&self) -> Vec<PyTreeNode> {
        self.node
            .children()
            .iter()
            .map(|c| PyTreeNode {
                scenario: self.scenario.clone(),
                node: c.clone(),
                depth: self.depth + 1,
            })
            .collect()
    }
    fn __str__(&self) -> String {
        bt::to_text(&self.node, &self.scenario)
            .lines()
            .next()
            .unwrap_or_default()
            .to_string()
    }
    fn __repr__(&self) -> String {
        format!("<TreeNode {} at depth {}>", self.__str__(), self.depth)
    }
}

/// Result of one tick against a symbolic state.
#[pyclass(frozen, module = "obtea_rs", name = "TickResult")]
pub struct PyTickResult {
    #[pyo3(get)]
    pub(crate) status: PyStatus,
    /// The action applied during this tick, if any.
    #[pyo3(get)]
    pub(crate) action: Option<String>,
    /// The state after the tick (the action's effects applied).
    #[pyo3(get)]
    pub(crate) state: Py<PyFrozenSet>,
    #[pyo3(get)]
    pub(crate) condition_ticks: u64,
    /// An action ticked whose preconditions did not hold.
    #[pyo3(get)]
    pub(crate) inapplicable: Option<String>,
}

#[pymethods]
impl PyTickResult {
    fn __repr__(&self) -> String {
        format!(
            "TickResult(status={}, action={}, condition_ticks={})",
            self.status.__str__(),
            self.action
                .as_ref()
                .map_or("None".into(), |a| format!("{a:?}")),
            self.condition_ticks
        )
    }
}

/// A symbolic run of a tree: executed actions, cost, counters, final state.
#[pyclass(frozen, module = "obtea_rs", name = "SimulationResult")]
pub struct PySimulationResult {
    /// 'success', 'failure' or 'step_limit'.
    #[pyo3(get)]
    pub(crate) outcome: &'static str,
    #[pyo3(get)]
    pub(crate) actions: Vec<String>,
    #[pyo3(get)]
    pub(crate) cost: u64,
    /// Ticks of the root.
    #[pyo3(get)]
    pub(crate) ticks: u64,
    /// Literals evaluated, stopping at each condition's first false literal, over all ticks.
    #[pyo3(get)]
    pub(crate) condition_ticks: u64,
    #[pyo3(get)]
    pub(crate) condition_node_ticks: u64,
    /// Every literal of every condition node ticked (the authors' measure).
    #[pyo3(get)]
    pub(crate) paper_condition_ticks: u64,
    #[pyo3(get)]
    pub(crate) action_ticks: u64,
    #[pyo3(get)]
    pub(crate) final_state: Py<PyFrozenSet>,
    #[pyo3(get)]
    pub(crate) inapplicable: Option<String>,
}

#[pymethods]
impl PySimulationResult {
    #[getter]
    fn succeeded(&self) -> bool {
        self.outcome == "success"
    }
    fn __repr__(&self) -> String {
        format!(
            "SimulationResult(outcome={:?}, cost={}, actions={}, ticks={}, condition_ticks={})",
            self.outcome,
            self.cost,
            self.actions.len(),
            self.ticks,
            self.condition_ticks
        )
    }
}

/// Result of `tick_with`: the last status and the counters over all ticks.
#[pyclass(frozen, module = "obtea_rs", name = "RunResult")]
pub struct PyRunResult {
    #[pyo3(get)]
    pub(crate) status: PyStatus,
    #[pyo3(get)]
    pub(crate) ticks: u64,
    #[pyo3(get)]
    pub(crate) condition_ticks: u64,
    #[pyo3(get)]
    pub(crate) condition_node_ticks: u64,
    #[pyo3(get)]
    pub(crate) action_ticks: u64,
    /// Every action callback invocation, in order.
    #[pyo3(get)]
    pub(crate) actions: Vec<String>,
}

#[pymethods]
impl PyRunResult {
    fn __repr__(&self) -> String {
        format!(
            "RunResult(status={}, ticks={}, condition_ticks={}, actions={})",
            self.status.__str__(),
            self.ticks,
            self.condition_ticks,
            self.actions.len()
        )
    }
}

/// Calls Python for conditions and actions; the first exception stops the tick and is re-raised.
struct PyWorld<'py, 'a> {
    py: Python<'py>,
    scenario: &'a sc::Scenario,
    condition_fn: &'a Bound<'py, PyAny>,
    action_fn: &'a Bound<'py, PyAny>,
    atom_names: Vec<Option<Bound<'py, PyString>>>,
    actions: Vec<String>,
    error: Option<PyErr>,
}

impl World for PyWorld<'_, '_> {
    fn check(&mut self, literal: Literal) -> bool {
        if self.error.is_some() {
            return false;
        }
        let i = literal.atom as usize;
        let name = self.atom_names[i]
            .get_or_insert_with(|| PyString::new(self.py, self.scenario.atom_name(literal.atom)))
            .clone();
        match self.condition_fn.call1((name,)).and_then(|v| v.is_truthy()) {
            Ok(v) => v == literal.positive,
            Err(e) => {
                self.error = Some(e);
                false
            }
        }
    }
    fn act(&mut self, action: ActionId) -> bt::Status {
        if self.error.is_some() {
            return bt::Status::Failure;
        }
        let name = &self.scenario.actions[action as usize].name;
        self.actions.push(name.clone());
        match self
            .action_fn
            .call1((name.as_str(),))
            .and_then(|v| status_from_py(&v))
        {
            Ok(s) => s,
            Err(e) => {
                self.error = Some(e);
                bt::Status::Failure
            }
        }
    }
}

/// A behavior tree over a scenario's literals and ground actions.
///
/// Iterating yields every node in pre-order; `len()` is the node count.
#[pyclass(frozen, module = "obtea_rs", name = "BehaviorTree")]
#[derive(Clone)]
pub struct PyBehaviorTree {
    pub scenario: Arc<sc::Scenario>,
    pub root: Arc<Node>,
    /// The DNF terms of the goal the tree was planned for (None for a tree read from a JSON
    /// document): what `to_btcpp`'s goal-checking root tests.
    pub goal: Option<Arc<[Vec<Literal>]>>,
}

impl PyBehaviorTree {
    /// The symbolic simulation from `state` (default: the initial state), without the GIL.
    fn run(
        &self,
        py: Python<'_>,
        state: Option<&Bound<'_, PyAny>>,
        max_steps: usize,
    ) -> PyResult<bt::SimulationResult> {
        let s = state_from_py(&self.scenario, state)?;
        let (scen, root) = (&*self.scenario, &*self.root);
        Ok(py.detach(|| bt::simulate(root, scen, s, max_steps)))
    }
}

#[pymethods]
impl PyBehaviorTree {
    #[getter]
    fn scenario(&self) -> PyScenario {
        PyScenario::new(self.scenario.clone())
    }
    #[getter]
    fn root(&self) -> PyTreeNode {
        PyTreeNode {
            scenario: self.scenario.clone(),
            node: (*self.root).clone(),
            depth: 0,
        }
    }

    /// Ticks once against `state` (atom names; default: the initial state) and applies the
    /// action that ran, as the simulator does.
    #[pyo3(signature = (state = None))]
    fn tick(&self, py: Python<'_>, state: Option<&Bound<'_, PyAny>>) -> PyResult<PyTickResult> {
        let s = state_from_py(&self.scenario, state)?;
        let mut world = bt::SymbolicWorld::new(&self.scenario, s);
        let mut c = TickCounters::default();
        let status = bt::tick(&self.root, &mut world, &mut c);
        let name = |a: ActionId| self.scenario.actions[a as usize].name.clone();
        Ok(PyTickResult {
            status: status.into(),
            action: world.executed.last().map(|&a| name(a)),
            state: state_to_py(py, &self.scenario, &world.state)?.unbind(),
            condition_ticks: c.condition_ticks,
            inapplicable: world.inapplicable.map(name),
        })
    }

    /// Runs the tree in the symbolic world from `state` (default: the initial state) until it
    /// returns SUCCESS or FAILURE, or `max_steps` actions ran. Releases the GIL.
    #[pyo3(signature = (state = None, *, max_steps = 10_000))]
    fn simulate(
        &self,
        py: Python<'_>,
        state: Option<&Bound<'_, PyAny>>,
        max_steps: usize,
    ) -> PyResult<PySimulationResult> {
        let r = self.run(py, state, max_steps)?;
        let scen = &*self.scenario;
        let name = |a: ActionId| scen.actions[a as usize].name.clone();
        Ok(PySimulationResult {
            outcome: match r.outcome {
                bt::SimOutcome::Success => "success",
                bt::SimOutcome::Failure => "failure",
                bt::SimOutcome::StepLimit => "step_limit",
            },
            actions: r.actions.iter().map(|&a| name(a)).collect(),
            cost: r.cost,
            ticks: r.counters.ticks,
            condition_ticks: r.counters.condition_ticks,
            condition_node_ticks: r.counters.condition_node_ticks,
            paper_condition_ticks: r.counters.paper_condition_ticks,
            action_ticks: r.counters.action_ticks,
            final_state: state_to_py(py, scen, &r.final_state)?.unbind(),
            inapplicable: r.inapplicable.map(name),
        })
    }

    /// The paper's condition-tick measure (the authors' `cost_tick_cond`): run from `state`
    /// (default: initial) and count, for every condition node ticked, all its literals.
    /// Returns `(condition_ticks, cost)`. `simulate().condition_ticks` counts short-circuited
    /// literal evaluations instead.
    #[pyo3(signature = (state = None, *, max_steps = 500))]
    fn paper_condition_ticks(
        &self,
        py: Python<'_>,
        state: Option<&Bound<'_, PyAny>>,
        max_steps: usize,
    ) -> PyResult<(u64, u64)> {
        let r = self.run(py, state, max_steps)?;
        Ok((r.counters.paper_condition_ticks, r.cost))
    }

    /// Drives the tree with a robot's own callbacks: `condition_fn(atom: str) -> bool` says
    /// whether an atom holds now (negated literals are handled by the tree);
    /// `action_fn(action: str)` starts or continues an action and returns a Status (or
    /// 'running'/'success'/'failure', a bool, or None for RUNNING). Ticks until the root returns
    /// SUCCESS or FAILURE, or `max_ticks` ticks were made (then the status is RUNNING).
    /// An exception in a callback stops the run and propagates.
    #[pyo3(signature = (condition_fn, action_fn, *, max_ticks = 10_000))]
    fn tick_with(
        &self,
        py: Python<'_>,
        condition_fn: &Bound<'_, PyAny>,
        action_fn: &Bound<'_, PyAny>,
        max_ticks: u64,
    ) -> PyResult<PyRunResult> {
        if !condition_fn.is_callable() || !action_fn.is_callable() {
            return Err(PyTypeError::new_err(
                "tick_with needs two callables: condition_fn(atom) and action_fn(action)",
            ));
        }
        let mut world = PyWorld {
            py,
            scenario: &self.scenario,
            condition_fn,
            action_fn,
            atom_names: vec![None; self.scenario.n_atoms()],
            actions: Vec::new(),
            error: None,
        };
        let mut c = TickCounters::default();
        let mut status = bt::Status::Running;
        while c.ticks < max_ticks {
            status = bt::tick(&self.root, &mut world, &mut c);
            if let Some(e) = world.error.take() {
                return Err(e);
            }
            if status != bt::Status::Running {
                break;
            }
        }
        Ok(PyRunResult {
            status: status.into(),
            ticks: c.ticks,
            condition_ticks: c.condition_ticks,
            condition_node_ticks: c.condition_node_ticks,
            action_ticks: c.action_ticks,
            actions: world.actions,
        })
    }

    /// An indented drawing, as `obtea plan` prints it.
    fn to_text(&self) -> String {
        bt::to_text(&self.root, &self.scenario)
    }

    /// Size figures: nodes, conditions, literals, actions, depth.
    #[getter]
    fn size(&self) -> std::collections::BTreeMap<&'static str, usize> {
        let k = self.root.counts();
        [
            ("nodes", k.nodes),
            ("conditions", k.conditions),
            ("literals", k.literals),
            ("actions", k.actions),
            ("depth", k.depth),
        ]
        .into_iter()
        .collect()
    }

    /// Every node in pre-order.
    fn nodes(&self) -> Vec<PyTreeNode> {
        let mut out = Vec::new();
        self.root.walk(&mut |n, d| {
            out.push(PyTreeNode {
                scenario: self.scenario.clone(),
                node: n.clone(),
                depth: d,
            })
        });
        out
    }

    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let list = pyo3::types::PyList::new(py, self.nodes())?;
        Ok(list.try_iter()?.into_any().unbind())
    }

    fn __len__(&self) -> usize {
        self.root.counts().nodes
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<PyBehaviorTree>() {
            Ok(o) => {
                let o = o.get();
                (Arc::ptr_eq(&self.scenario, &o.scenario)
                    || self.scenario.atoms.len() == o.scenario.atoms.len())
                    && *self.root == *o.root
            }
            Err(_) => false,
        }
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.root.hash(&mut h);
        h.finish()
    }

    fn __str__(&self) -> String {
        self.to_text()
    }

    fn __repr__(&self) -> String {
        let k = self.root.counts();
        format!(
            "<BehaviorTree: {} nodes ({} conditions, {} actions), depth {}>",
            k.nodes, k.conditions, k.actions, k.depth
        )
    }
}
