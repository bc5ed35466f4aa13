//! The TOML file as written, with spans kept for diagnostics. See `docs/scenario-format.md`.

use indexmap::IndexMap;
use serde::Deserialize;
use toml::Spanned;

pub(crate) type Name = Spanned<String>;
pub(crate) type NameList = Spanned<Vec<Name>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScenario {
    #[serde(default)]
    pub scenario: RawMeta,
    #[serde(default)]
    pub types: IndexMap<Name, NameList>,
    #[serde(default)]
    pub supertypes: IndexMap<Name, NameList>,
    #[serde(default)]
    pub aliases: IndexMap<Name, Name>,
    #[serde(default)]
    pub predicates: IndexMap<Name, NameList>,
    #[serde(default, rename = "action")]
    pub actions: Vec<RawAction>,
    #[serde(default)]
    pub initial: RawInitial,
    #[serde(default)]
    pub goal: RawGoal,
    #[serde(default, rename = "example")]
    pub examples: Vec<RawExample>,
    /// Vocabulary for instruction understanding; kept as written (see `lexicon.rs`).
    #[serde(default)]
    #[allow(dead_code)] // read by `lexicon::read`, which parses the same text
    pub lexicon: RawLexicon,
}

/// `[lexicon]`: object synonyms, words with no meaning in the scenario, phrase patterns.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLexicon {
    #[serde(default)]
    pub objects: IndexMap<Name, NameList>,
    #[serde(default)]
    pub ignore: Vec<Name>,
    #[serde(default, rename = "phrase")]
    pub phrases: Vec<RawPhrase>,
}

/// `[[lexicon.phrase]]`: a formula template over slots `{x}`, `{y}` and the ways to say it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPhrase {
    pub means: Name,
    pub say: Vec<Name>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMeta {
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub source: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawAction {
    pub signature: Name,
    pub cost: Spanned<i64>,
    #[serde(default)]
    pub pre: Vec<Name>,
    #[serde(default)]
    pub add: Vec<Name>,
    #[serde(default)]
    pub del: Vec<Name>,
    #[serde(default)]
    #[allow(dead_code)] // documentation for readers of the file
    pub comment: String,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawInitial {
    #[serde(default)]
    pub state: Vec<Name>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGoal {
    pub default: Option<Name>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawExample {
    pub instruction: Name,
    pub goal: Name,
}
