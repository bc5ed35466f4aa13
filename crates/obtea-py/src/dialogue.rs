//! The dialogue of `interpret` in Python: a `NeedsClarification` raised by `interpret` carries
//! `.answer(text)`, which reads the answer (an option's number or free words) with
//! obtea-intent's `continue_with_answer` — the same dialogue as the CLI's — and returns the
//! next Interpretation or raises the next NeedsClarification. The state travels in a small
//! `_Dialogue` object, which pickles with its scenario so the exception still crosses process
//! boundaries (obtea_rs.parallel).

use std::sync::Arc;

use obtea_intent::{Clarification, ClarifyReason};
use obtea_scenario as sc;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors;
use crate::llm::parser_interpretation;
use crate::scenario::PyScenario;

/// A question `interpret` asked about `instruction`, and what an answer continues.
#[pyclass(frozen, module = "obtea_rs._obtea_rs", name = "_Dialogue")]
pub struct PyDialogue {
    scenario: Arc<sc::Scenario>,
    instruction: String,
    clarification: Clarification,
}

/// The names `NeedsClarification.reason` uses.
const REASONS: [(ClarifyReason, &str); 4] = [
    (ClarifyReason::UnknownObject, "unknown_object"),
    (ClarifyReason::MissingArgument, "missing_argument"),
    (ClarifyReason::Ambiguous, "ambiguous"),
    (ClarifyReason::NoGoal, "no_goal"),
];

pub(crate) fn reason_name(r: ClarifyReason) -> &'static str {
    REASONS
        .iter()
        .find(|(x, _)| *x == r)
        .map_or("no_goal", |(_, n)| n)
}

impl PyDialogue {
    /// `c`, asked about `instruction`, as the NeedsClarification `interpret` raises: with
    /// `.instruction` and `.answer(...)` besides the question's attributes.
    pub(crate) fn raise(
        py: Python<'_>,
        scenario: Arc<sc::Scenario>,
        instruction: String,
        c: &Clarification,
    ) -> PyErr {
        let build = || -> PyResult<PyErr> {
            let text = instruction.clone().into_pyobject(py)?.into_any();
            let d = Bound::new(
                py,
                PyDialogue {
                    scenario,
                    instruction,
                    clarification: c.clone(),
                },
            )?;
            let answer = d.getattr("answer")?;
            Ok(errors::clarification(
                py,
                c,
                &[("instruction", text), ("answer", answer)],
            ))
        };
        build().unwrap_or_else(|e| e)
    }
}

#[pymethods]
impl PyDialogue {
    /// Rebuilds a dialogue (what unpickling calls).
    #[new]
    #[pyo3(signature = (scenario, instruction, reason, question, options, span))]
    fn new(
        scenario: &Bound<'_, PyScenario>,
        instruction: String,
        reason: &str,
        question: String,
        options: Vec<String>,
        span: Option<(usize, usize)>,
    ) -> PyResult<Self> {
        let reason = REASONS
            .iter()
            .find(|(_, n)| *n == reason)
            .map(|(r, _)| *r)
            .ok_or_else(|| errors::unknown_name(format!("unknown reason {reason:?}")))?;
        Ok(PyDialogue {
            scenario: scenario.get().inner.clone(),
            instruction,
            clarification: Clarification {
                reason,
                question,
                options,
                span: span.map(|(a, b)| a..b),
            },
        })
    }

    /// The interpretation once `answer` is given: an option's number ("2") or words ("the
    /// yogurt"), read by the offline parser. Returns an Interpretation, or raises the next
    /// NeedsClarification (answer it the same way); ValueError for an empty answer or a
    /// number no option has.
    fn answer(&self, py: Python<'_>, answer: &str) -> PyResult<crate::llm::PyInterpretation> {
        let next = py.detach(|| {
            let parser = obtea_intent::Parser::new(&self.scenario);
            obtea_intent::continue_with_answer(
                &parser,
                &self.instruction,
                &self.clarification,
                answer,
            )
        });
        let next = next.map_err(errors::answer_error)?;
        let p = next.parse;
        if let Some(c) = &p.clarification {
            return Err(PyDialogue::raise(
                py,
                self.scenario.clone(),
                next.instruction,
                c,
            ));
        }
        match p.goal {
            Some(goal) => {
                parser_interpretation(py, &self.scenario, goal, next.instruction, p.confidence)
            }
            None => Err(errors::no_goal(py)),
        }
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let c = &self.clarification;
        let args = (
            Py::new(py, PyScenario::new(self.scenario.clone()))?,
            &self.instruction,
            reason_name(c.reason),
            &c.question,
            &c.options,
            c.span.as_ref().map(|s| (s.start, s.end)),
        );
        (py.get_type::<PyDialogue>(), args).into_pyobject(py)
    }
}
