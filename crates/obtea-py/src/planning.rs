//! `plan(...)` and its result.

use std::sync::Arc;

use obtea_planner::{self as planner, Algorithm, PlannerConfig};
use obtea_scenario as sc;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use crate::errors;
use crate::packed::{self, Lazy, SummaryWire};
use crate::scenario::{PyGoal, PyScenario};
use crate::state::state_from_py;
pub(crate) use crate::subgoal::PySubgoal;
use crate::tree::PyBehaviorTree;

/// A planned tree and how it was found.
#[pyclass(frozen, module = "obtea_rs", name = "PlanResult")]
pub struct PyPlanResult {
    /// Decoded on first access in a result that was unpickled (`packed.rs`).
    pub(crate) tree: Lazy<PyBehaviorTree>,
    pub(crate) goal: Lazy<PyGoal>,
    /// Cost of executing the tree from the start state (the cheapest reachable sub-goal).
    #[pyo3(get)]
    pub(crate) cost: u64,
    /// Per sub-goal (DNF order) cost; None for unreachable ones.
    #[pyo3(get)]
    pub(crate) costs: Vec<Option<u64>>,
    #[pyo3(get)]
    pub(crate) subgoals: Vec<PySubgoal>,
    #[pyo3(get)]
    pub(crate) planner: String,
    #[pyo3(get)]
    pub(crate) compaction_depth: usize,
    #[pyo3(get)]
    pub(crate) expanded: usize,
    #[pyo3(get)]
    pub(crate) explored: usize,
    /// Seconds spent in the planner (wall clock, GIL released).
    #[pyo3(get)]
    pub(crate) time: f64,
    pub(crate) nodes: obtea_bt::NodeCounts,
}

impl PyPlanResult {
    /// The tree, knowing the goal it was planned for (decoded from the wire form the first
    /// time, the goal's terms with it).
    pub fn tree_object(&self, py: Python<'_>) -> PyResult<Py<PyBehaviorTree>> {
        self.tree.get_or_decode(py, |scen, bytes| {
            let mut tree = packed::decode_tree(scen, bytes)?;
            let goal = self.goal_object(py)?;
            tree.goal = goal
                .get()
                .checked
                .as_ref()
                .map(|(_, g)| g.dnf.terms.clone().into());
            Ok(tree)
        })
    }

    pub fn goal_object(&self, py: Python<'_>) -> PyResult<Py<PyGoal>> {
        self.goal.get_or_decode(py, packed::decode_goal)
    }

    /// The scenario the result belongs to (its tree's).
    pub fn scenario(&self, py: Python<'_>) -> PyResult<Arc<sc::Scenario>> {
        match self.tree.wire_scenario() {
            Some(s) => Ok(s.clone()),
            None => Ok(self.tree_object(py)?.get().scenario.clone()),
        }
    }

    /// `(summary, goal, tree)`: the blobs of the result's wire form (`packed.rs`).
    pub fn wire<'py>(&self, py: Python<'py>) -> PyResult<[Bound<'py, PyBytes>; 3]> {
        let n = &self.nodes;
        let summary = SummaryWire {
            cost: self.cost,
            costs: self.costs.clone(),
            subgoals: self.subgoals.iter().map(Into::into).collect(),
            planner: self.planner.clone(),
            compaction_depth: self.compaction_depth,
            expanded: self.expanded,
            explored: self.explored,
            time: self.time,
            counts: [n.nodes, n.conditions, n.literals, n.actions, n.depth],
        };
        Ok([
            PyBytes::new(py, &packed::encode("summary", &summary)?),
            self.goal.bytes(py, packed::encode_goal)?,
            self.tree
                .bytes(py, |t| packed::encode("tree", t.root.as_ref()))?,
        ])
    }

    /// The result of a wire form, for `scenario` (the tree and goal decoded when first asked for).
    pub fn from_wire(
        scenario: Arc<sc::Scenario>,
        summary: &[u8],
        goal: Py<PyBytes>,
        tree: Py<PyBytes>,
    ) -> PyResult<Self> {
        let s: SummaryWire = packed::decode("summary", summary)?;
        let subgoals = s
            .subgoals
            .into_iter()
            .map(PySubgoal::try_from)
            .collect::<PyResult<Vec<_>>>()?;
        let [nodes, conditions, literals, actions, depth] = s.counts;
        Ok(PyPlanResult {
            tree: Lazy::packed(scenario.clone(), tree),
            goal: Lazy::packed(scenario, goal),
            cost: s.cost,
            costs: s.costs,
            subgoals,
            planner: s.planner,
            compaction_depth: s.compaction_depth,
            expanded: s.expanded,
            explored: s.explored,
            time: s.time,
            nodes: obtea_bt::NodeCounts {
                nodes,
                conditions,
                literals,
                actions,
                depth,
            },
        })
    }
}

#[pymethods]
impl PyPlanResult {
    #[getter]
    fn tree(&self, py: Python<'_>) -> PyResult<Py<PyBehaviorTree>> {
        self.tree_object(py)
    }
    #[getter]
    fn goal(&self, py: Python<'_>) -> PyResult<Py<PyGoal>> {
        self.goal_object(py)
    }
    /// expanded, explored, time (s) and the tree's size figures, as one dict.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(py);
        d.set_item("expanded", self.expanded)?;
        d.set_item("explored", self.explored)?;
        d.set_item("time", self.time)?;
        d.set_item("nodes", self.nodes.nodes)?;
        d.set_item("conditions", self.nodes.conditions)?;
        d.set_item("literals", self.nodes.literals)?;
        d.set_item("actions", self.nodes.actions)?;
        d.set_item("depth", self.nodes.depth)?;
        Ok(d)
    }
    fn __repr__(&self) -> String {
        format!(
            "<PlanResult cost={} subgoals={} nodes={} expanded={} time={:.3} ms>",
            self.cost,
            self.subgoals.len(),
            self.nodes.nodes,
            self.expanded,
            self.time * 1e3
        )
    }
}

/// `plan` and `_plan_for_transfer`, from one signature: they differ only in the form of the
/// result (`Form`).
macro_rules! plan_function {
    ($(#[doc = $doc:literal])* $name:ident, $python_name:literal, $form:expr) => {
        $(#[doc = $doc])*
        #[pyfunction]
        #[pyo3(name = $python_name, signature = (
            scenario, goal = None, *, planner = None, compaction_depth = obtea_planner::DEFAULT_COMPACTION_DEPTH,
            max_expanded = Some(1_000_000), timeout = None, max_memory = Some(obtea_planner::DEFAULT_MAX_MEMORY >> 20), start = None,
            max_dnf_terms = obtea_logic::DEFAULT_MAX_DNF_TERMS
        ))]
        #[allow(clippy::too_many_arguments)]
        pub fn $name(
            py: Python<'_>,
            scenario: &Bound<'_, PyScenario>,
            goal: Option<&Bound<'_, PyAny>>,
            planner: Option<&str>,
            compaction_depth: usize,
            max_expanded: Option<usize>,
            timeout: Option<f64>,
            max_memory: Option<usize>,
            start: Option<&Bound<'_, PyAny>>,
            max_dnf_terms: usize,
        ) -> PyResult<PyPlanResult> {
            let options = Options {
                planner,
                compaction_depth,
                max_expanded,
                timeout,
                max_memory,
                start,
                max_dnf_terms,
            };
            plan_as(py, scenario.get(), goal, &options, $form)
        }
    };
}

plan_function!(
    /// Plans an optimal reactive behavior tree for `goal` (a Goal, a formula string, or None for the
    /// scenario's default goal) from `start` (atom names; default: the initial state).
    ///
    /// `planner` is 'obtea' (optimal), 'obtea-astar' (optimal, h_max-guided), 'obtea-forward' (optimal, forward A* with LM-cut: for classical planning tasks) or 'bt-expansion' (the AAAI 2021 baseline);
    /// None (the default) picks by the scenario's source as `obtea plan` does: obtea-forward
    /// (`Algorithm::PDDL_DEFAULT`) for one read from PDDL, obtea otherwise. compaction_depth
    /// 0 disables compaction; `max_expanded` bounds expanded conditions per sub-goal (None: no
    /// bound); `timeout` is in seconds; `max_memory` bounds the memory of the planning call in
    /// MiB, as `--max-memory` does (None: no bound; a value of 2^20 or more is read as bytes,
    /// the unit before 0.2, with a DeprecationWarning). The GIL is released while planning.
    plan,
    "plan",
    Form::Objects
);

plan_function!(
    /// `plan` for a batch worker that sends its results to another process: the same result, born
    /// in its wire form (`packed.rs`: the tree and goal encoded as soon as planned, without the
    /// GIL and while the tree is still in the CPU's caches, and never made into Python objects
    /// here), so pickling it copies bytes. Its tree and goal are decoded when first asked for,
    /// wherever that is. (On the 810 BTPG goals on Ray, loaded machine: the CPU of all processes
    /// per pass was 1.25–1.28 times the loop's planning CPU over three runs with this, 1.28 over
    /// two with `plan(...)` re-encoded right after planning, 1.30 when results were pickled as
    /// `plan` made them.)
    plan_for_transfer,
    "_plan_for_transfer",
    Form::Wire
);

/// Smallest `max_memory` read as bytes rather than MiB: 2^20 MiB would be a TiB, so such a
/// value is a caller still using the old unit (bytes).
const LEGACY_BYTES_FROM: usize = 1 << 20;

/// `max_memory` (MiB, as on the command line) in bytes; see [`LEGACY_BYTES_FROM`].
fn memory_bytes(py: Python<'_>, max_memory: usize) -> PyResult<usize> {
    if max_memory < LEGACY_BYTES_FROM {
        return Ok(max_memory.saturating_mul(1 << 20));
    }
    let msg = std::ffi::CString::new(format!(
        "max_memory is in MiB, as --max-memory; {max_memory} is read as bytes (the old unit): pass {} instead",
        max_memory >> 20
    ))
    .unwrap_or_default();
    PyErr::warn(
        py,
        &py.get_type::<pyo3::exceptions::PyDeprecationWarning>(),
        &msg,
        1,
    )?;
    Ok(max_memory)
}

/// The keyword arguments of `plan`.
struct Options<'a, 'py> {
    planner: Option<&'a str>,
    compaction_depth: usize,
    max_expanded: Option<usize>,
    timeout: Option<f64>,
    max_memory: Option<usize>,
    start: Option<&'a Bound<'py, PyAny>>,
    max_dnf_terms: usize,
}

/// How a result holds its tree and goal: as Python objects, or as their wire bytes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Form {
    Objects,
    Wire,
}

fn plan_as(
    py: Python<'_>,
    scen: &PyScenario,
    goal: Option<&Bound<'_, PyAny>>,
    o: &Options<'_, '_>,
    form: Form,
) -> PyResult<PyPlanResult> {
    let algorithm: Algorithm = match o.planner {
        Some(name) => name.parse().map_err(errors::unknown_name)?,
        None if crate::scenario_document::is_pddl(&scen.inner) => Algorithm::PDDL_DEFAULT,
        None => Algorithm::Obtea,
    };
    let timeout = o
        .timeout
        .map(|t| crate::seconds::seconds("timeout", t, true))
        .transpose()?;
    let goal: PyGoal = crate::scenario::goal_arg(py, scen, goal, o.max_dnf_terms)?;
    let checked = goal.for_scenario(py, scen)?;
    let start = state_from_py(&scen.inner, o.start)?;
    if let Some(only) = &scen.inner.planned_only_for {
        let same = |a: &str, b: &str| a.split_whitespace().eq(b.split_whitespace());
        if !same(&checked.text, only) || start != scen.inner.initial_state {
            return Err(errors::GoalError::new_err(format!(
                "this scenario holds only the steps of the plan for `{only}` from its initial state (a PDDL task planned at import: too many cases of conditional effects, or a goal over the DNF cap); plan that goal from there, or import the problem with this goal"
            )));
        }
    }
    let cfg = PlannerConfig {
        algorithm,
        compaction_depth: o.compaction_depth,
        max_expanded: o.max_expanded,
        timeout,
        max_memory: o.max_memory.map(|m| memory_bytes(py, m)).transpose()?,
    };
    let s: &sc::Scenario = &scen.inner;
    let subgoals = checked.subgoals(s.n_atoms());
    let goal_terms = Some(checked.dnf.terms.clone().into());
    let goal = PyGoal {
        checked: Some((scen.inner.clone(), checked)),
        raw_dnf: None,
        ..goal
    };
    let (result, blobs) = py
        .detach(|| {
            let r = planner::plan_with_context(s, &scen.context(&start), &subgoals, &cfg)?;
            // Encoded here, without the GIL and right after planning, in the wire form.
            let blobs = (form == Form::Wire)
                .then(|| (packed::encode_goal(&goal), packed::encode("tree", &r.tree)));
            Ok((r, blobs))
        })
        .map_err(|e| errors::plan_error(py, s, e))?;
    let nodes = result.tree.counts();
    let costs = result.subgoals.iter().map(|r| r.cost).collect();
    let reports = result
        .subgoals
        .iter()
        .map(|r| PySubgoal::new(s, r))
        .collect();
    let (tree, goal) = match blobs {
        None => (
            Lazy::ready(Py::new(
                py,
                PyBehaviorTree {
                    scenario: scen.inner.clone(),
                    root: Arc::new(result.tree),
                    goal: goal_terms,
                },
            )?),
            Lazy::ready(Py::new(py, goal)?),
        ),
        Some((g, t)) => (
            Lazy::packed(scen.inner.clone(), PyBytes::new(py, &t?).unbind()),
            Lazy::packed(scen.inner.clone(), PyBytes::new(py, &g?).unbind()),
        ),
    };
    Ok(PyPlanResult {
        nodes,
        tree,
        goal,
        cost: result.cost,
        costs,
        subgoals: reports,
        planner: algorithm.to_string(),
        compaction_depth: o.compaction_depth,
        expanded: result.expanded,
        explored: result.explored,
        time: result.time.as_secs_f64(),
    })
}
