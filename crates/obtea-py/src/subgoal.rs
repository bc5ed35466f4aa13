//! `Subgoal`: what planning one DNF term gave (a data class, also carried by the
//! `Unreachable` exception, so it depends on nothing else in the crate).

use obtea_planner::{self as planner, SubgoalStatus};
use obtea_scenario as sc;
use pyo3::prelude::*;

/// What planning one DNF term (sub-goal) gave.
#[pyclass(frozen, module = "obtea_rs", name = "Subgoal")]
#[derive(Clone)]
pub struct PySubgoal {
    /// Index of the term in the goal's DNF.
    #[pyo3(get)]
    pub(crate) index: usize,
    /// The term's literals.
    #[pyo3(get)]
    pub(crate) literals: Vec<String>,
    /// 'already_true', 'planned' or 'unreachable'.
    #[pyo3(get)]
    pub(crate) status: &'static str,
    /// Cost of the tree's path from the start state; None when unreachable.
    #[pyo3(get)]
    pub(crate) cost: Option<u64>,
    /// The actions that path takes from the start state.
    #[pyo3(get)]
    pub(crate) path: Vec<String>,
    #[pyo3(get)]
    pub(crate) expanded: usize,
    #[pyo3(get)]
    pub(crate) explored: usize,
    /// Seconds.
    #[pyo3(get)]
    pub(crate) time: f64,
}

impl PySubgoal {
    pub fn new(s: &sc::Scenario, r: &planner::SubgoalReport) -> Self {
        PySubgoal {
            index: r.index,
            literals: r
                .goal
                .literals()
                .into_iter()
                .map(|l| s.literal_name(l))
                .collect(),
            status: match r.status {
                SubgoalStatus::AlreadyTrue => "already_true",
                SubgoalStatus::Planned => "planned",
                SubgoalStatus::Unreachable => "unreachable",
            },
            cost: r.cost,
            path: r
                .path
                .iter()
                .map(|&a| s.actions[a as usize].name.clone())
                .collect(),
            expanded: r.expanded,
            explored: r.explored,
            time: r.time.as_secs_f64(),
        }
    }
}

#[pymethods]
impl PySubgoal {
    #[getter]
    fn goal(&self) -> String {
        if self.literals.is_empty() {
            "True".into()
        } else {
            self.literals.join(" & ")
        }
    }
    fn __repr__(&self) -> String {
        format!(
            "Subgoal({}: {:?}, status={:?}, cost={})",
            self.index,
            self.goal(),
            self.status,
            self.cost.map_or("None".into(), |c| c.to_string())
        )
    }
}
