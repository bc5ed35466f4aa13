//! The one error type of the scenario loaders: unreadable, invalid (every diagnostic), or
//! stopped by a grounding limit.

use crate::ground::GroundingLimit;
use crate::read::ReadError;
use crate::source::{Diagnostic, Location};

#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read: I/O error, not a regular file, over the size cap, not UTF-8.
    #[error(transparent)]
    Read(#[from] ReadError),
    #[error("{}", diagnostics.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n"))]
    Invalid { diagnostics: Vec<Diagnostic> },
    /// Grounding reached one of its limits at `location` (the predicate or action schema being
    /// grounded); nothing after it was checked.
    #[error("{location}: {limit}")]
    Limit {
        location: Location,
        limit: GroundingLimit,
    },
}

impl ScenarioError {
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match self {
            ScenarioError::Invalid { diagnostics } => diagnostics,
            ScenarioError::Read(_) | ScenarioError::Limit { .. } => &[],
        }
    }

    /// True when a resource limit stopped the load (the file size cap or a grounding limit),
    /// rather than the file being unreadable or invalid.
    pub fn is_limit(&self) -> bool {
        matches!(self, ScenarioError::Limit { .. })
            || matches!(self, ScenarioError::Read(e) if e.is_limit()
            )
    }
}
