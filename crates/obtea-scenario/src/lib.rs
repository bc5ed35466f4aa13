//! Scenarios for behavior-tree planning: typed objects, condition predicates, action schemas and
//! an initial state, read from TOML, validated with located diagnostics, and grounded to indexed
//! atoms with bitset conditions and states.
//!
//! Invariants: loading never panics; every problem in a file is reported at once with its
//! `file:line:col`; a `Scenario` that exists is valid (every id in it resolves); reading and
//! grounding are bounded (file size cap, [`GroundingLimits`]), and an error that quotes user
//! text escapes control characters and caps the quote ([`echo`], [`excerpt`]).

mod builder;
pub mod datasets;
mod goal;
mod ground;
mod model;
mod pattern;
mod raw;
mod read;
mod source;
mod suggest;
mod validate;

pub use builder::{BuildError, BuildIssue, ScenarioBuilder};
pub use goal::{Goal, GoalError, GoalIssue, GoalIssueKind, Located};
pub use ground::{
    GroundingLimit, GroundingLimits, DEFAULT_MAX_ATOMS, DEFAULT_MAX_GROUNDING_BYTES,
    DEFAULT_MAX_GROUND_ACTIONS,
};
pub use model::*;
pub use obtea_logic::{echo, excerpt, DnfLimits, Excerpt, MAX_ECHO_CHARS};
pub use read::{read_file_capped, ReadError, DEFAULT_MAX_FILE_BYTES};
pub use source::{Diagnostic, Location, SourceFile};
pub use suggest::{closest, levenshtein, suggest};

use std::path::Path;

/// The largest action cost accepted anywhere (TOML, `ScenarioBuilder`, PDDL import): 2^40.
/// A plan's cost is a sum of action costs, and sums of up to 2^23 such costs still fit in a
/// `u64`, so no realistic plan can overflow; beyond that the planner uses checked arithmetic.
pub const MAX_ACTION_COST: u64 = 1 << 40;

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
        matches!(
            self,
            ScenarioError::Limit { .. } | ScenarioError::Read(ReadError::TooLarge { .. })
        )
    }
}

/// Bounds on loading one scenario file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoadLimits {
    /// Size cap of the file. Default [`DEFAULT_MAX_FILE_BYTES`].
    pub max_file_bytes: u64,
    pub grounding: GroundingLimits,
}

impl Default for LoadLimits {
    fn default() -> Self {
        LoadLimits {
            max_file_bytes: DEFAULT_MAX_FILE_BYTES,
            grounding: GroundingLimits::default(),
        }
    }
}

impl Scenario {
    /// Reads and validates a scenario file within the default [`LoadLimits`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        Scenario::from_file_with(path, &LoadLimits::default())
    }

    /// Reads and validates a scenario file within `limits`.
    pub fn from_file_with(
        path: impl AsRef<Path>,
        limits: &LoadLimits,
    ) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let text = read_file_capped(path, limits.max_file_bytes)?;
        Scenario::from_toml_with(&path.display().to_string(), &text, &limits.grounding)
    }

    /// Validates a scenario given as TOML text; `name` is used in locations.
    pub fn from_toml(name: &str, text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::from_toml_with(name, text, &GroundingLimits::default())
    }

    /// Validates a scenario given as TOML text, grounding it within `limits`.
    pub fn from_toml_with(
        name: &str,
        text: &str,
        limits: &GroundingLimits,
    ) -> Result<Scenario, ScenarioError> {
        validate::validate(&SourceFile::new(name, text), limits)
    }
}
