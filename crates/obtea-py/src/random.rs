//! `random_problems(...)`: the benchmark generator of the paper's random experiment
//! (crate obtea-random), and the paper's condition-tick measure.

use std::sync::Arc;

use obtea_logic::{Dnf, Formula};
use obtea_random::{self as rnd, RandomSetting};
use obtea_scenario as sc;
use pyo3::prelude::*;
use pyo3::types::PyFrozenSet;

use crate::scenario::{PyGoal, PyScenario};
use crate::state::state_to_py;

/// One generated problem: a scenario, a conjunctive goal and a start state.
#[pyclass(frozen, module = "obtea_rs", name = "RandomProblem")]
pub struct PyRandomProblem {
    #[pyo3(get)]
    pub(crate) scenario: PyScenario,
    #[pyo3(get)]
    pub(crate) goal: PyGoal,
    #[pyo3(get)]
    pub(crate) start: Py<PyFrozenSet>,
    #[pyo3(get)]
    pub(crate) seed: u64,
    /// `(objects, cond_predicates, action_predicates, max_action_copies, depth)`.
    #[pyo3(get)]
    pub(crate) setting: (usize, usize, usize, usize, usize),
    /// Distinct ground literals in the actions (the authors' `literals_obj`).
    #[pyo3(get)]
    pub(crate) literals: usize,
    /// The authors' state count.
    #[pyo3(get)]
    pub(crate) reached_states: usize,
    #[pyo3(get)]
    pub(crate) distinct_states: usize,
    /// Ground actions.
    #[pyo3(get)]
    pub(crate) actions: usize,
    #[pyo3(get)]
    pub(crate) action_predicates: usize,
}

#[pymethods]
impl PyRandomProblem {
    fn __repr__(&self) -> String {
        let (o, c, a, m, d) = self.setting;
        format!(
            "<RandomProblem ({o},{c},{a},{m}) depth {d} seed {:#x}: {} actions>",
            self.seed, self.actions
        )
    }
}

fn goal_of(py: Python<'_>, s: &Arc<sc::Scenario>, c: &sc::Condition) -> PyResult<PyGoal> {
    let text = s.condition_text(c);
    let (formula, dnf) = if c.is_empty() {
        (
            Formula::And(vec![]),
            Dnf {
                terms: vec![vec![]],
            },
        )
    } else {
        let g = s
            .parse_goal(&text)
            .map_err(|e| crate::errors::goal_error(py, &text, &e))?;
        (g.formula, g.dnf)
    };
    let goal = sc::Goal {
        text: text.clone(),
        formula: formula.clone(),
        dnf,
    };
    Ok(PyGoal {
        text,
        formula,
        checked: Some((s.clone(), goal)),
        raw_dnf: None,
        max_dnf_terms: obtea_logic::DEFAULT_MAX_DNF_TERMS,
    })
}

/// Generates `count` seeded random problems of one setting, as in the paper's random
/// experiment; problem `i` comes from seed `problem_seed(seed, i)` so batches are reproducible.
/// `first` skips to problem `first` of the batch, so a large batch can be generated a few
/// problems at a time (large settings take ~150 MB per problem). The GIL is released while
/// generating.
#[pyfunction]
#[pyo3(signature = (objects = 100, cond_predicates = 10, action_predicates = 10, max_action_copies = 0, *, depth = 10, count = 1, seed = 0, first = 0))]
#[allow(clippy::too_many_arguments)]
pub fn random_problems(
    py: Python<'_>,
    objects: usize,
    cond_predicates: usize,
    action_predicates: usize,
    max_action_copies: usize,
    depth: usize,
    count: usize,
    seed: u64,
    first: usize,
) -> PyResult<Vec<PyRandomProblem>> {
    let setting = RandomSetting {
        objects,
        cond_predicates,
        action_predicates,
        max_action_copies,
        depth,
    };
    setting
        .validate()
        .map_err(|e| crate::errors::setting_error(&setting, e))?;
    let problems: Vec<rnd::RandomProblem> = py.detach(|| {
        (first..first + count)
            .map(|i| rnd::generate(&setting, rnd::problem_seed(seed, i)))
            .collect()
    });
    problems
        .into_iter()
        .map(|p| {
            let s = Arc::new(p.scenario);
            Ok(PyRandomProblem {
                goal: goal_of(py, &s, &p.goal)?,
                start: state_to_py(py, &s, &p.start)?.unbind(),
                scenario: PyScenario::new(s),
                seed: p.seed,
                setting: (
                    objects,
                    cond_predicates,
                    action_predicates,
                    max_action_copies,
                    depth,
                ),
                literals: p.literals,
                reached_states: p.reached_states,
                distinct_states: p.distinct_states,
                actions: p.actions,
                action_predicates: p.action_predicates,
            })
        })
        .collect()
}

/// The ten settings of the paper's table, as `(objects, cond_predicates, action_predicates,
/// max_action_copies, depth)`.
#[pyfunction]
pub fn paper_settings() -> Vec<(usize, usize, usize, usize, usize)> {
    RandomSetting::paper_cases()
        .into_iter()
        .map(|s| {
            (
                s.objects,
                s.cond_predicates,
                s.action_predicates,
                s.max_action_copies,
                s.depth,
            )
        })
        .collect()
}
