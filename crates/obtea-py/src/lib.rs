//! The Python module `obtea_rs._obtea_rs` (re-exported by the `obtea_rs` package in `python/`).
//! Errors are mapped to Python exceptions in `errors.rs` only.

mod build_names;
mod datasets;
mod dialogue;
mod errors;
mod executor;
mod llm;
mod packed;
mod pickle;
mod planning;
mod random;
mod scenario;
mod scenario_document;
mod seconds;
mod state;
mod subgoal;
mod tree;
mod tree_export;

use pyo3::prelude::*;

#[pymodule]
fn _obtea_rs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<scenario::PyPredicate>()?;
    m.add_class::<scenario::PyAction>()?;
    m.add_class::<scenario::PyGoal>()?;
    m.add_class::<datasets::PyBenchmarkGoal>()?;
    m.add_function(wrap_pyfunction!(scenario::parse_goal, m)?)?;
    m.add_function(wrap_pyfunction!(datasets::parse_btpg_goals, m)?)?;
    m.add_function(wrap_pyfunction!(datasets::parse_instruction_pairs, m)?)?;
    m.add_class::<tree::PyStatus>()?;
    m.add_class::<tree::PyTreeNode>()?;
    m.add_class::<tree::PyTickResult>()?;
    m.add_class::<tree::PySimulationResult>()?;
    m.add_class::<tree::PyRunResult>()?;
    m.add_class::<tree::PyBehaviorTree>()?;
    m.add_class::<planning::PySubgoal>()?;
    m.add_class::<planning::PyPlanResult>()?;
    m.add_function(wrap_pyfunction!(planning::plan, m)?)?;
    m.add_function(wrap_pyfunction!(planning::plan_for_transfer, m)?)?;
    m.add_class::<llm::PyInterpretation>()?;
    m.add_function(wrap_pyfunction!(llm::interpret, m)?)?;
    m.add_class::<dialogue::PyDialogue>()?;
    m.add_class::<random::PyRandomProblem>()?;
    m.add_function(wrap_pyfunction!(random::random_problems, m)?)?;
    m.add_function(wrap_pyfunction!(random::paper_settings, m)?)?;
    m.add_function(wrap_pyfunction!(pickle::unpickle, m)?)?;
    m.add_class::<executor::PyExecutor>()?;
    Ok(())
}
