//! Loading a scenario file: the capped read, then validation and grounding within
//! [`LoadLimits`].

use crate::error::ScenarioError;
use crate::ground::GroundingLimits;
use crate::model::Scenario;
use crate::read::{read_file_capped, DEFAULT_MAX_FILE_BYTES};
use crate::source::SourceFile;
use crate::validate;
use std::path::Path;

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
        let file = SourceFile::new(name, text);
        let mut sc = validate::validate(&file, limits)?;
        // The `[lexicon]` table is vocabulary for obtea-intent, kept with its locations.
        sc.lexicon = crate::lexicon::read(&file);
        Ok(sc)
    }
}
