//! The `[lexicon]` table of a scenario file, kept as written with a location for every string,
//! so that obtea-intent (which gives it meaning) can report `file:line:col`. This crate only
//! checks its shape (the TOML structure, via `raw.rs`); names and patterns are validated by
//! obtea-intent, which knows what they mean.

use crate::raw::{Name, RawLexicon};
use crate::source::{Location, SourceFile};
use serde::Deserialize;

/// A string of the scenario file and where it starts.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Spelled {
    pub text: String,
    pub at: Location,
}

/// `Name = ["synonym", ...]` under `[lexicon.objects]`.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct LexiconObject {
    pub name: Spelled,
    pub forms: Vec<Spelled>,
}

/// One `[[lexicon.phrase]]`: a formula template (`means`) and the ways to say it (`say`).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct LexiconPhrase {
    pub means: Spelled,
    pub say: Vec<Spelled>,
}

/// The whole `[lexicon]` table (empty when the file has none).
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct LexiconEntries {
    pub objects: Vec<LexiconObject>,
    /// Words that never name anything in this scenario ("robot" in the café).
    pub ignore: Vec<Spelled>,
    pub phrases: Vec<LexiconPhrase>,
}

#[derive(Deserialize)]
struct OnlyLexicon {
    #[serde(default)]
    lexicon: RawLexicon,
}

/// Reads the `[lexicon]` table of a file that already passed validation (so it parses).
pub(crate) fn read(file: &SourceFile) -> LexiconEntries {
    let Ok(raw) = toml::from_str::<OnlyLexicon>(file.text()) else {
        return LexiconEntries::default();
    };
    let spelled = |n: &Name| Spelled {
        text: n.get_ref().clone(),
        at: file.location(n.span().start + 1),
    };
    LexiconEntries {
        objects: raw
            .lexicon
            .objects
            .iter()
            .map(|(k, v)| LexiconObject {
                name: Spelled {
                    text: k.get_ref().clone(),
                    at: file.location(k.span().start),
                },
                forms: v.get_ref().iter().map(spelled).collect(),
            })
            .collect(),
        ignore: raw.lexicon.ignore.iter().map(spelled).collect(),
        phrases: raw
            .lexicon
            .phrases
            .iter()
            .map(|p| LexiconPhrase {
                means: spelled(&p.means),
                say: p.say.iter().map(spelled).collect(),
            })
            .collect(),
    }
}
