//! Scenarios for behavior-tree planning: typed objects, condition predicates, action schemas and
//! an initial state, read from TOML, validated with located diagnostics, and grounded to indexed
//! atoms with bitset conditions and states.
//!
//! Invariants: loading never panics; every problem in a file is reported at once with its
//! `file:line:col`; a `Scenario` that exists is valid (every id in it resolves).

mod build;
mod builder;
pub mod datasets;
mod goal;
mod model;
mod pattern;
mod raw;
mod source;

pub use build::{closest, levenshtein, suggest};
pub use builder::ScenarioBuilder;
pub use goal::{Goal, GoalError, GoalIssue, GoalIssueKind, Located};
pub use model::*;
pub use source::{Diagnostic, Location, SourceFile};

pub const MAX_ACTION_COST: u64 = 1 << 40;

use std::path::Path;

#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("cannot read {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{}", diagnostics.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n"))]
    Invalid { diagnostics: Vec<Diagnostic> },
}

impl ScenarioError {
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match self {
            ScenarioError::Invalid { diagnostics } => diagnostics,
            ScenarioError::Io { .. } => &[],
        }
    }
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Scenario::from_toml(&path.display().to_string(), &text)
    }

    /// Validates a scenario given as TOML text; `name` is used in locations.
    pub fn from_toml(name: &str, text: &str) -> Result<Scenario, ScenarioError> {
        build::build(&SourceFile::new(name, text))
    }
}
