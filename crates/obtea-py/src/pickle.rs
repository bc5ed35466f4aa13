//! Pickling: every data-holding class of the module reduces to `_unpickle(kind, state)`, so
//! scenarios, goals, trees and results cross process boundaries (multiprocessing, Ray).
//! Scenarios travel as their source documents (`scenario_document.rs`), trees as the versioned
//! `obtea-tree` JSON document of obtea-export, goals as text and formula (re-checked against
//! their scenario on arrival). A `PlanResult`, which batch workers send by the thousand, travels
//! compactly instead: its scenario's document plus the postcard blobs of `packed.rs`.
//!
//! The `__reduce__` methods live here (pyo3's `multiple-pymethods`), next to their inverse in
//! `unpickle`; keeping each class's two halves in one file is why it is a little over 600 lines.

use std::sync::{Arc, Mutex};

use obtea_bt::Node;
use obtea_logic::{Atom, Formula, Span};
use obtea_scenario as sc;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyFrozenSet, PyTuple};
use pyo3::IntoPyObjectExt;

use crate::datasets::PyBenchmarkGoal;
use crate::errors::{self, PyDiagnostic, PyGoalIssue};
use crate::llm::PyInterpretation;
use crate::planning::{PyPlanResult, PySubgoal};
use crate::random::PyRandomProblem;
use crate::scenario::{PyAction, PyGoal, PyPredicate, PyScenario};
use crate::scenario_document::{scenario_of, scenario_state};
use crate::tree::{
    PyBehaviorTree, PyRunResult, PySimulationResult, PyStatus, PyTickResult, PyTreeNode,
};

// ---------------------------------------------------------------- goals and trees

fn formula_state<'py>(py: Python<'py>, f: &Formula) -> PyResult<Bound<'py, PyAny>> {
    let list = |v: &[Formula]| -> PyResult<Vec<Bound<'py, PyAny>>> {
        v.iter().map(|x| formula_state(py, x)).collect()
    };
    Ok(match f {
        Formula::Atom(a) => ("atom", &a.predicate, &a.args, a.span.start, a.span.end)
            .into_pyobject(py)?
            .into_any(),
        Formula::Not(x) => ("not", formula_state(py, x)?).into_pyobject(py)?.into_any(),
        Formula::And(v) => ("and", list(v)?).into_pyobject(py)?.into_any(),
        Formula::Or(v) => ("or", list(v)?).into_pyobject(py)?.into_any(),
    })
}

fn formula_from(state: &Bound<'_, PyAny>) -> PyResult<Formula> {
    let kind: String = state.get_item(0)?.extract()?;
    let children = || -> PyResult<Vec<Formula>> {
        state
            .get_item(1)?
            .try_iter()?
            .map(|x| formula_from(&x?))
            .collect()
    };
    Ok(match kind.as_str() {
        "atom" => {
            let (_, predicate, args, start, end): (String, String, Vec<String>, usize, usize) =
                state.extract()?;
            Formula::Atom(Atom {
                predicate,
                args,
                span: Span { start, end },
            })
        }
        "not" => Formula::Not(Box::new(formula_from(&state.get_item(1)?)?)),
        "and" => Formula::And(children()?),
        "or" => Formula::Or(children()?),
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown formula node {other:?}"
            )))
        }
    })
}

/// A goal without its scenario: (text, formula, max_dnf_terms).
fn goal_parts<'py>(py: Python<'py>, g: &PyGoal) -> PyResult<Bound<'py, PyTuple>> {
    (&g.text, formula_state(py, &g.formula)?, g.max_dnf_terms).into_pyobject(py)
}

fn goal_from_parts(
    py: Python<'_>,
    scen: Option<Arc<sc::Scenario>>,
    parts: &Bound<'_, PyAny>,
) -> PyResult<PyGoal> {
    let text: String = parts.get_item(0)?.extract()?;
    let formula = formula_from(&parts.get_item(1)?)?;
    let max_dnf_terms: usize = parts.get_item(2)?.extract()?;
    match scen {
        Some(s) => {
            let checked = s
                .goal_from_formula(&text, formula.clone(), max_dnf_terms)
                .map_err(|e| errors::goal_error(py, &text, &e))?;
            Ok(PyGoal {
                text,
                formula,
                checked: Some((s, checked)),
                raw_dnf: None,
                max_dnf_terms,
            })
        }
        None => PyGoal::unchecked(py, &text, max_dnf_terms),
    }
}

fn goal_scenario_state(py: Python<'_>, g: &PyGoal) -> PyResult<Option<Py<PyTuple>>> {
    g.checked
        .as_ref()
        .map(|(s, _)| scenario_state(py, s))
        .transpose()
}

fn tree_json(root: &Node, scen: &sc::Scenario) -> PyResult<String> {
    serde_json::to_string(&obtea_export::to_document(root, scen)).map_err(errors::json_error)
}

fn tree_from_json(py: Python<'_>, scen: &sc::Scenario, json: &str) -> PyResult<Node> {
    obtea_export::from_json("<pickle>", json, scen).map_err(|e| errors::tree_import_error(py, e))
}

// ---------------------------------------------------------------- the reduce side

type Reduced<'py> = (Bound<'py, PyAny>, (&'static str, Bound<'py, PyAny>));

fn reduced<'py>(
    py: Python<'py>,
    kind: &'static str,
    state: impl IntoPyObject<'py>,
) -> PyResult<Reduced<'py>> {
    let f = py.import("obtea_rs._obtea_rs")?.getattr("_unpickle")?;
    let state = state.into_bound_py_any(py)?;
    Ok((f, (kind, state)))
}

fn status_name(s: PyStatus) -> &'static str {
    match s {
        PyStatus::Success => "success",
        PyStatus::Failure => "failure",
        PyStatus::Running => "running",
    }
}

fn status_from(name: &str) -> PyResult<PyStatus> {
    match name {
        "success" => Ok(PyStatus::Success),
        "failure" => Ok(PyStatus::Failure),
        "running" => Ok(PyStatus::Running),
        _ => Err(PyValueError::new_err(format!("unknown status {name:?}"))),
    }
}

/// One of `options` equal to `s` (the classes keep such fields as `&'static str`).
fn one_of(s: &str, options: &[&'static str]) -> PyResult<&'static str> {
    options
        .iter()
        .find(|o| **o == s)
        .copied()
        .ok_or_else(|| PyValueError::new_err(format!("unexpected value {s:?}")))
}

#[pymethods]
impl PyScenario {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        reduced(py, "Scenario", scenario_state(py, &self.inner)?)
    }
}

#[pymethods]
impl PyPredicate {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        reduced(py, "Predicate", (&self.name, &self.params))
    }
}

#[pymethods]
impl PyAction {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let state = (
            &self.name,
            &self.schema,
            &self.args,
            &self.pre,
            &self.add,
            &self.delete,
            self.cost,
        );
        reduced(py, "Action", state)
    }
}

#[pymethods]
impl PyGoal {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        reduced(
            py,
            "Goal",
            (goal_scenario_state(py, self)?, goal_parts(py, self)?),
        )
    }
}

#[pymethods]
impl PyBenchmarkGoal {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let state = (self.id, &self.goal, &self.optimal_actions, self.line);
        reduced(py, "BenchmarkGoal", state)
    }
}

#[pymethods]
impl PyDiagnostic {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let state = (&self.file, self.line, self.column, &self.message);
        reduced(py, "Diagnostic", state)
    }
}

#[pymethods]
impl PyGoalIssue {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let state = (
            self.offset,
            self.column,
            &self.kind,
            &self.message,
            &self.suggestion,
        );
        reduced(py, "GoalIssue", state)
    }
}

#[pymethods]
impl PyStatus {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        reduced(py, "Status", status_name(*self))
    }
}

#[pymethods]
impl PyTreeNode {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let state = (
            scenario_state(py, &self.scenario)?,
            tree_json(&self.node, &self.scenario)?,
            self.depth,
        );
        reduced(py, "TreeNode", state)
    }
}

#[pymethods]
impl PyTickResult {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let state = (
            status_name(self.status),
            &self.action,
            self.state.clone_ref(py),
            self.condition_ticks,
            &self.inapplicable,
        );
        reduced(py, "TickResult", state)
    }
}

#[pymethods]
impl PySimulationResult {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let counters = (
            self.ticks,
            self.condition_ticks,
            self.condition_node_ticks,
            self.paper_condition_ticks,
            self.action_ticks,
        );
        let state = (
            self.outcome,
            &self.actions,
            self.cost,
            counters,
            self.final_state.clone_ref(py),
            &self.inapplicable,
        );
        reduced(py, "SimulationResult", state)
    }
}

#[pymethods]
impl PyRunResult {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let state = (
            status_name(self.status),
            self.ticks,
            self.condition_ticks,
            self.condition_node_ticks,
            self.action_ticks,
            &self.actions,
        );
        reduced(py, "RunResult", state)
    }
}

#[pymethods]
impl PyBehaviorTree {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let (scen, goal) = (scenario_state(py, &self.scenario)?, self.goal_names());
        let state = (scen, tree_json(&self.root, &self.scenario)?, goal);
        reduced(py, "BehaviorTree", state)
    }
}

#[pymethods]
impl PySubgoal {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let state = (
            self.index,
            &self.literals,
            self.status,
            self.cost,
            &self.path,
            self.expanded,
            self.explored,
            self.time,
        );
        reduced(py, "Subgoal", state)
    }
}

#[pymethods]
impl PyPlanResult {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let [summary, goal, tree] = self.wire(py)?;
        let scen = scenario_state(py, &self.scenario(py)?)?;
        reduced(py, "PlanResult", (scen, summary, goal, tree))
    }
}

#[pymethods]
impl PyInterpretation {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let state = (
            self.goal.clone_ref(py),
            self.rounds,
            (&self.answer, &self.instruction, &self.backend, self.grammar),
            (&self.transcript_json, &self.messages_json),
            (&self.source, self.confidence, &self.warning),
        );
        reduced(py, "Interpretation", state)
    }
}

#[pymethods]
impl PyRandomProblem {
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let state = (
            self.scenario.clone(),
            self.goal.clone(),
            self.start.clone_ref(py),
            self.seed,
            self.setting,
            (
                self.literals,
                self.reached_states,
                self.distinct_states,
                self.actions,
                self.action_predicates,
            ),
        );
        reduced(py, "RandomProblem", state)
    }
}

// ---------------------------------------------------------------- the unpickle side

/// The last scenario document tuples unpickled here, by identity, with their scenarios.
static SEEN: Mutex<Vec<(Py<PyTuple>, Arc<sc::Scenario>)>> = Mutex::new(Vec::new());
const SEEN_KEPT: usize = 4;

/// The scenario of a pickled document. One pickle stores each scenario's document once (the
/// tuple is memoised), so a chunk of results unpickles into one tuple object shared by all of
/// them: remembering the last few tuples by identity spares each result the copy and hash of
/// the document text that `scenario_of`'s lookup costs (tuples are immutable, and the kept
/// reference keeps the address from being reused). The kept scenarios stay alive, as the
/// registry's last re-grounded ones do.
fn scenario_from(state: &Bound<'_, PyAny>) -> PyResult<Arc<sc::Scenario>> {
    let Ok(tuple) = state.cast_exact::<PyTuple>() else {
        return scenario_of(state);
    };
    let lock = || SEEN.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, s)) = lock().iter().find(|(t, _)| t.as_ptr() == tuple.as_ptr()) {
        return Ok(s.clone());
    }
    let scen = scenario_of(state)?;
    let mut seen = lock();
    if seen.len() >= SEEN_KEPT {
        seen.remove(0);
    }
    seen.push((tuple.clone().unbind(), scen.clone()));
    Ok(scen)
}

/// Rebuilds an object from what its `__reduce__` returned (not for direct use).
///
/// One piece on purpose, although over 150 lines: it is the table of every pickled class, one
/// short arm per class that unpacks the tuple its `__reduce__` (in this file) packs. Kept as
/// one `match`, a class added to pickling without an arm here is visible at a glance, and each
/// arm sits next to the others it must agree with.
#[pyfunction]
#[pyo3(name = "_unpickle")]
pub fn unpickle(py: Python<'_>, kind: &str, state: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
    let item = |i: usize| state.get_item(i);
    match kind {
        "Scenario" => Ok(Py::new(py, PyScenario::new(scenario_from(state)?))?.into_any()),
        "Predicate" => {
            let (name, params) = state.extract()?;
            Ok(Py::new(py, PyPredicate { name, params })?.into_any())
        }
        "Action" => {
            let (name, schema, args, pre, add, delete, cost) = state.extract()?;
            let a = PyAction {
                name,
                schema,
                args,
                pre,
                add,
                delete,
                cost,
            };
            Ok(Py::new(py, a)?.into_any())
        }
        "Goal" => {
            let scen_state = item(0)?;
            let scen = if scen_state.is_none() {
                None
            } else {
                Some(scenario_from(&scen_state)?)
            };
            Ok(Py::new(py, goal_from_parts(py, scen, &item(1)?)?)?.into_any())
        }
        "BenchmarkGoal" => {
            let (id, goal, optimal_actions, line) = state.extract()?;
            let g = PyBenchmarkGoal {
                id,
                goal,
                optimal_actions,
                line,
            };
            Ok(Py::new(py, g)?.into_any())
        }
        "Diagnostic" => {
            let (file, line, column, message) = state.extract()?;
            let d = PyDiagnostic {
                file,
                line,
                column,
                message,
            };
            Ok(Py::new(py, d)?.into_any())
        }
        "GoalIssue" => {
            let (offset, column, kind, message, suggestion) = state.extract()?;
            let g = PyGoalIssue {
                offset,
                column,
                kind,
                message,
                suggestion,
            };
            Ok(Py::new(py, g)?.into_any())
        }
        "Status" => Ok(Py::new(py, status_from(&state.extract::<String>()?)?)?.into_any()),
        "TreeNode" => {
            let scenario = scenario_from(&item(0)?)?;
            let node = tree_from_json(py, &scenario, &item(1)?.extract::<String>()?)?;
            let depth = item(2)?.extract()?;
            let n = PyTreeNode {
                scenario,
                node,
                depth,
            };
            Ok(Py::new(py, n)?.into_any())
        }
        "TickResult" => {
            let (status, action, st, condition_ticks, inapplicable): (
                String,
                Option<String>,
                Bound<'_, PyFrozenSet>,
                u64,
                Option<String>,
            ) = state.extract()?;
            let t = PyTickResult {
                status: status_from(&status)?,
                action,
                state: st.unbind(),
                condition_ticks,
                inapplicable,
            };
            Ok(Py::new(py, t)?.into_any())
        }
        "SimulationResult" => {
            #[allow(clippy::type_complexity)]
            let (outcome, actions, cost, counters, final_state, inapplicable): (
                String,
                Vec<String>,
                u64,
                (u64, u64, u64, u64, u64),
                Bound<'_, PyFrozenSet>,
                Option<String>,
            ) = state.extract()?;
            let (ticks, condition_ticks, condition_node_ticks, paper_condition_ticks, action_ticks) =
                counters;
            let r = PySimulationResult {
                outcome: one_of(&outcome, &["success", "failure", "step_limit"])?,
                actions,
                cost,
                ticks,
                condition_ticks,
                condition_node_ticks,
                paper_condition_ticks,
                action_ticks,
                final_state: final_state.unbind(),
                inapplicable,
            };
            Ok(Py::new(py, r)?.into_any())
        }
        "RunResult" => {
            let (status, ticks, condition_ticks, condition_node_ticks, action_ticks, actions): (
                String,
                u64,
                u64,
                u64,
                u64,
                Vec<String>,
            ) = state.extract()?;
            let r = PyRunResult {
                status: status_from(&status)?,
                ticks,
                condition_ticks,
                condition_node_ticks,
                action_ticks,
                actions,
            };
            Ok(Py::new(py, r)?.into_any())
        }
        "BehaviorTree" => {
            let scenario = scenario_from(&item(0)?)?;
            let root = tree_from_json(py, &scenario, &item(1)?.extract::<String>()?)?;
            // A pickle written before trees kept their goal has two items: no goal then.
            let names = item(2).ok().map(|g| g.extract()).transpose()?.flatten();
            let t = PyBehaviorTree::with_goal_names(scenario, root, names)?;
            Ok(Py::new(py, t)?.into_any())
        }
        "Subgoal" => {
            #[allow(clippy::type_complexity)]
            let (index, literals, status, cost, path, expanded, explored, time): (
                usize,
                Vec<String>,
                String,
                Option<u64>,
                Vec<String>,
                usize,
                usize,
                f64,
            ) = state.extract()?;
            let s = PySubgoal {
                index,
                literals,
                status: one_of(&status, &["already_true", "planned", "unreachable"])?,
                cost,
                path,
                expanded,
                explored,
                time,
            };
            Ok(Py::new(py, s)?.into_any())
        }
        "PlanResult" => {
            let (scen, summary, goal, tree): (
                Bound<'_, PyAny>,
                Bound<'_, PyBytes>,
                Py<PyBytes>,
                Py<PyBytes>,
            ) = state.extract()?;
            let r = PyPlanResult::from_wire(scenario_from(&scen)?, summary.as_bytes(), goal, tree)?;
            Ok(Py::new(py, r)?.into_any())
        }
        "Interpretation" => {
            #[allow(clippy::type_complexity)]
            let (
                goal,
                rounds,
                (answer, instruction, backend, grammar),
                (tj, mj),
                (source, confidence, warning),
            ): (
                Py<PyGoal>,
                usize,
                (String, String, String, bool),
                (String, String),
                (String, f64, Option<String>),
            ) = state.extract()?;
            let i = PyInterpretation {
                goal,
                rounds,
                answer,
                instruction,
                backend,
                grammar,
                source,
                confidence,
                warning,
                transcript_json: tj,
                messages_json: mj,
            };
            Ok(Py::new(py, i)?.into_any())
        }
        "RandomProblem" => {
            #[allow(clippy::type_complexity)]
            let (scenario, goal, start, seed, setting, counts): (
                PyScenario,
                PyGoal,
                Bound<'_, PyFrozenSet>,
                u64,
                (usize, usize, usize, usize, usize),
                (usize, usize, usize, usize, usize),
            ) = state.extract()?;
            let (literals, reached_states, distinct_states, actions, action_predicates) = counts;
            let p = PyRandomProblem {
                scenario,
                goal,
                start: start.unbind(),
                seed,
                setting,
                literals,
                reached_states,
                distinct_states,
                actions,
                action_predicates,
            };
            Ok(Py::new(py, p)?.into_any())
        }
        other => Err(PyTypeError::new_err(format!(
            "_unpickle: unknown kind {other:?}"
        ))),
    }
}
