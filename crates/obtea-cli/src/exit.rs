//! Exit codes (documented in the README). Every failure maps to exactly one.

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Code {
    /// A bug or an environment failure (e.g. cannot write output).
    Internal = 1,
    /// Bad command line (clap uses 2 as well).
    Usage = 2,
    /// The scenario, goal, dataset or other input is malformed or names unknown things.
    InvalidInput = 3,
    /// No sub-goal can be reached from the start state.
    Unreachable = 4,
    /// An expansion, time or memory limit was reached before a tree was found.
    LimitReached = 5,
    /// A planned tree failed in simulation (a planner bug; please report it).
    SimulationFailed = 6,
    /// The LLM server could not be reached or failed (refused, timeout, HTTP errors) after retries.
    LlmUnavailable = 7,
    /// The LLM gave no valid goal within the feedback rounds.
    NoValidGoal = 8,
}

/// An error the binary reports: message (possibly several lines) and exit code.
#[derive(Debug)]
pub struct CliError {
    pub code: Code,
    pub message: String,
}

impl CliError {
    pub fn new(code: Code, message: impl Into<String>) -> Self {
        CliError {
            code,
            message: message.into(),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<obtea_scenario::ScenarioError> for CliError {
    /// An unreadable file and an invalid one are both invalid input.
    fn from(e: obtea_scenario::ScenarioError) -> Self {
        CliError::new(Code::InvalidInput, e.to_string())
    }
}

impl From<obtea_planner::PlanError> for CliError {
    fn from(e: obtea_planner::PlanError) -> Self {
        let code = match e {
            obtea_planner::PlanError::Unreachable { .. } => Code::Unreachable,
            obtea_planner::PlanError::LimitReached { .. } => Code::LimitReached,
            obtea_planner::PlanError::EmptyGoal
            | obtea_planner::PlanError::CostTooLarge { .. }
            | obtea_planner::PlanError::CostOverflow { .. } => Code::InvalidInput,
        };
        CliError::new(code, e.to_string())
    }
}
