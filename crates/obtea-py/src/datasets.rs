//! The dataset readers: BTPG goal files and LLM-OBTEA instruction pairs, from their text.

use obtea_scenario as sc;
use pyo3::prelude::*;

use crate::errors;

/// One BTPG benchmark item.
#[pyclass(frozen, module = "obtea_rs", name = "BenchmarkGoal")]
#[derive(Clone)]
pub struct PyBenchmarkGoal {
    #[pyo3(get)]
    pub(crate) id: usize,
    #[pyo3(get)]
    pub(crate) goal: String,
    /// Ground action names in the dataset form (`PickUp_Coffee`).
    #[pyo3(get)]
    pub(crate) optimal_actions: Vec<String>,
    #[pyo3(get)]
    pub(crate) line: usize,
}

#[pymethods]
impl PyBenchmarkGoal {
    fn __repr__(&self) -> String {
        format!(
            "BenchmarkGoal(id={}, goal={:?}, optimal_actions={:?})",
            self.id, self.goal, self.optimal_actions
        )
    }
}

/// Parses the text of a BTPG `*_processed_data.txt` file.
#[pyfunction]
pub fn parse_btpg_goals(text: &str) -> PyResult<Vec<PyBenchmarkGoal>> {
    sc::datasets::parse_btpg_goals(text)
        .map(|v| {
            v.into_iter()
                .map(|g| PyBenchmarkGoal {
                    id: g.id,
                    goal: g.goal,
                    optimal_actions: g.optimal_actions,
                    line: g.line,
                })
                .collect()
        })
        .map_err(errors::dataset_error)
}

/// Parses LLM-OBTEA `Instruction:` / `Goal:` blocks into `(instruction, goal)` pairs.
#[pyfunction]
pub fn parse_instruction_pairs(text: &str) -> PyResult<Vec<(String, String)>> {
    sc::datasets::parse_instruction_pairs(text)
        .map(|v| v.into_iter().map(|p| (p.instruction, p.goal)).collect())
        .map_err(errors::dataset_error)
}
