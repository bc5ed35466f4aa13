//! Evaluation of intent understanding: how well an instruction's goal matches a reference.
//!
//! - [`llm`]: the paper's GA-kF / IA-kF table for runs of obtea-llm's feedback loop, plus strict
//!   IA (logical equivalence) and end-to-end success.
//! - [`intent`]: the same figures for outcomes of any interpreter mode (parser, llm, hybrid),
//!   with clarification rate and latency.
//! - [`ia_paper`], [`equivalent`]: the two ways an answer can match the reference;
//!   [`end_to_end`]: plan the answer, simulate the tree, test the reference on the final state.
//!
//! This crate sits above the interpreters and the planner (obtea-intent, obtea-llm,
//! obtea-planner, obtea-bt), so that none of them depends on another only to be evaluated.

mod end_to_end;
mod equivalence;
pub mod intent;
pub mod llm;

pub use end_to_end::end_to_end;
pub use equivalence::{equivalent, ia_paper, EQUIVALENCE_BUDGET};

/// Why an evaluation step could not be carried out.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// Planning the answer's tree failed (unreachable goal, a limit).
    #[error("planning the answer failed: {0}")]
    Plan(#[from] obtea_planner::PlanError),
}
