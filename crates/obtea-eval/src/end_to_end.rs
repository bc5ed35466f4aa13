//! End-to-end success: the answer's planned tree, simulated from the scenario's initial state,
//! ends in a state that satisfies the reference goal.

use crate::EvalError;
use obtea_scenario::{Goal, Scenario};
use std::time::Duration;

/// Plans a tree for `answer`, simulates it from the initial state and tells whether the final
/// state satisfies `reference`. A planning failure (unreachable, a limit) is an
/// [`EvalError::Plan`]; the scores count it as `false`.
pub fn end_to_end(sc: &Scenario, answer: &Goal, reference: &Goal) -> Result<bool, EvalError> {
    let cfg = obtea_planner::PlannerConfig {
        max_expanded: Some(200_000),
        timeout: Some(Duration::from_secs(20)),
        ..Default::default()
    };
    let result = obtea_planner::plan(sc, &answer.subgoals(sc.n_atoms()), &sc.initial_state, &cfg)
        .map_err(EvalError::Plan)?;
    let sim = obtea_bt::simulate(&result.tree, sc, sc.initial_state.clone(), 1000);
    Ok(reference.dnf.eval(|&a| sim.final_state.contains(a)))
}
