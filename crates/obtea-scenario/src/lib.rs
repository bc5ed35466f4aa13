//! Scenarios for behavior-tree planning: typed objects, condition predicates, action schemas and
//! an initial state, read from TOML, validated with located diagnostics, and grounded to indexed
//! atoms: ground actions with sorted atom lists, goal conditions and states as bitsets.
//!
//! Invariants: loading never panics; every problem in a file is reported at once with its
//! `file:line:col`; a `Scenario` that exists is valid (every id in it resolves); reading and
//! grounding are bounded (file size cap, [`GroundingLimits`]), and an error that quotes user
//! text escapes control characters and caps the quote ([`echo`], [`excerpt`]).

mod builder;
pub mod datasets;
mod error;
mod goal;
mod ground;
mod held;
mod lexicon;
mod literals;
mod load;
mod model;
mod names;
mod pattern;
mod raw;
mod read;
mod source;
mod sparse;
mod spec;
mod suggest;
mod validate;

pub use builder::{ActionSpec, BuildError, BuildIssue, ScenarioBuilder};
pub use error::ScenarioError;
pub use goal::{Goal, GoalError, GoalIssue, GoalIssueKind, Located};
pub use ground::{
    GroundingLimit, GroundingLimits, DEFAULT_MAX_ATOMS, DEFAULT_MAX_GROUNDING_BYTES,
    DEFAULT_MAX_GROUND_ACTIONS,
};
pub use lexicon::{LexiconEntries, LexiconObject, LexiconPhrase, Spelled};
pub use load::LoadLimits;
pub use model::*;
pub use names::{name_error, NameKind};
pub use obtea_logic::{echo, excerpt, DnfLimits, Excerpt, MAX_ECHO_CHARS};
pub use read::{read_file_capped, ReadError, DEFAULT_MAX_FILE_BYTES};
pub use source::{Diagnostic, Location, SourceFile};
pub use spec::{SpecError, BUILDER_SCHEMA, BUILDER_VERSION};
pub use suggest::{closest, levenshtein, suggest};

/// The largest action cost accepted anywhere (TOML, `ScenarioBuilder`, PDDL import): 2^40.
/// A plan's cost is a sum of action costs, and sums of up to 2^23 such costs still fit in a
/// `u64`, so no realistic plan can overflow; beyond that the planner uses checked arithmetic.
pub const MAX_ACTION_COST: u64 = 1 << 40;
