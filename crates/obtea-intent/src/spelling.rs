//! Misspellings: a word that is neither English (Debian `wamerican`, WordNet's lemmas) nor known
//! to the parser is read as the known word nearest to it by edit distance (`strsim`'s
//! Damerau–Levenshtein: a swap of two letters is one edit), when that one is close and unique.
//!
//! The words of the scenario's lexicon (its objects and phrases) come before the parser's
//! function words: "flor" is the floor before it is "for", "wien" the wine before "when". Two
//! lexicon words as close ("trun": turn, run; "toastr": toaster, toast) are a choice the parser
//! settles by meaning ([`crate::reread`]): it is kept only when every candidate that gives a
//! reading gives the same goal. A real English word is never corrected ("house" never becomes
//! "mouse"), and without the word list nothing is.

use crate::knowledge::{parser_knows, replaced, Basis, Reading, Resources};
use crate::lexicon::Lexicon;
use crate::vocab::known_words;
use crate::words::{key, Token};
use obtea_scenario::{ObjectId, Scenario};
use std::collections::BTreeSet;

/// The words the parser knows in one scenario: what a misspelling may be corrected to, the
/// scenario's own words apart from the parser's function words.
#[derive(Clone, Debug, Default)]
pub(crate) struct KnownWords {
    scenario: BTreeSet<String>,
    function: BTreeSet<String>,
}

fn spellable(w: &str) -> bool {
    w.len() >= 2 && w.chars().all(|c| c.is_ascii_alphabetic())
}

impl KnownWords {
    pub(crate) fn build(sc: &Scenario, lex: &Lexicon) -> KnownWords {
        let mut scenario: BTreeSet<String> = BTreeSet::new();
        for o in 0..sc.objects.len() {
            for s in lex.spoken(o as ObjectId) {
                scenario.extend(s.split_whitespace().map(str::to_string));
            }
        }
        for p in &sc.lexicon.phrases {
            for s in &p.say {
                scenario.extend(
                    s.text
                        .split_whitespace()
                        .filter(|w| !w.starts_with('{'))
                        .map(str::to_lowercase),
                );
            }
        }
        scenario.retain(|w| spellable(w));
        let mut function: BTreeSet<String> = known_words().map(str::to_string).collect();
        function.retain(|w| spellable(w) && !scenario.contains(w));
        KnownWords { scenario, function }
    }
}

/// The words a non-word may stand for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Spelled {
    One(String),
    /// Lexicon words as close as each other, in order.
    Several(Vec<String>),
    Nothing,
}

/// How many edits a misspelling of `w` may have: one up to five letters, two beyond.
fn edit_limit(w: &str) -> usize {
    if w.chars().count() <= 5 {
        1
    } else {
        2
    }
}

/// The nearest known word(s) to the non-word `w`, within [`edit_limit`]: the scenario's words
/// first, the function words when none of those is as close.
pub(crate) fn spelling(known: &KnownWords, w: &str) -> Spelled {
    let limit = edit_limit(w);
    let nearest = |words: &BTreeSet<String>| -> (usize, Vec<String>) {
        let mut best = (limit + 1, Vec::new());
        for k in words {
            let d = strsim::damerau_levenshtein(w, k);
            if d < best.0 {
                best = (d, vec![k.clone()]);
            } else if d == best.0 {
                best.1.push(k.clone());
            }
        }
        best
    };
    let (ds, scenario) = nearest(&known.scenario);
    let (df, function) = nearest(&known.function);
    let found = if ds <= limit && ds <= df {
        scenario
    } else if df <= limit {
        function
    } else {
        Vec::new()
    };
    match found.len() {
        0 => Spelled::Nothing,
        1 => Spelled::One(found[0].clone()),
        _ if ds <= df && ds <= limit => Spelled::Several(found),
        _ => Spelled::Nothing,
    }
}

/// Tokens with each non-word corrected, the readings, and per non-word with several candidates
/// (token index) those candidates.
pub(crate) type Corrected = (Vec<Token>, Vec<Reading>, Vec<(usize, Vec<String>)>);

/// The tokens with each non-word corrected to the one known word close to it, the readings,
/// and per non-word with several candidates (token index) those candidates.
pub(crate) fn correct_spelling(lex: &Lexicon, r: &Resources, tokens: &[Token]) -> Corrected {
    let mut readings = Vec::new();
    let mut choices = Vec::new();
    // Without a word list nothing tells a misspelling from a rare word: correct nothing.
    let Some(english) = &r.english else {
        return (tokens.to_vec(), readings, choices);
    };
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    let mut out = Vec::with_capacity(tokens.len());
    for (i, t) in tokens.iter().enumerate() {
        let w = raws[i];
        let non_word = !t.is_punct()
            && w.len() >= 3
            && !english.contains(w)
            && !r.wordnet.as_ref().is_some_and(|wn| wn.knows(w))
            && !parser_knows(lex, &keys, &raws, i);
        let fix = if non_word {
            spelling(&lex.known_words, w)
        } else {
            Spelled::Nothing
        };
        match fix {
            Spelled::One(k) => {
                readings.push(Reading {
                    said: w.to_string(),
                    read_as: k.clone(),
                    basis: Basis::Spelling,
                    why: format!("the only known word this close to \"{w}\" (spelling)"),
                    span: t.span.clone(),
                });
                out.extend(replaced(t, &k));
            }
            Spelled::Several(ks) => {
                choices.push((out.len(), ks));
                out.push(t.clone());
            }
            Spelled::Nothing => out.push(t.clone()),
        }
    }
    (out, readings, choices)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn known(scenario: &[&str], function: &[&str]) -> KnownWords {
        KnownWords {
            scenario: scenario.iter().map(|s| s.to_string()).collect(),
            function: function.iter().map(|s| s.to_string()).collect(),
        }
    }

    #[test]
    fn the_scenario_words_come_before_function_words() {
        let k = known(&["floor", "wine", "turn", "run"], &["for", "when"]);
        assert_eq!(spelling(&k, "flor"), Spelled::One("floor".into()));
        assert_eq!(spelling(&k, "wien"), Spelled::One("wine".into()));
        assert_eq!(
            spelling(&k, "trun"),
            Spelled::Several(vec!["run".into(), "turn".into()])
        );
        assert_eq!(spelling(&k, "fro"), Spelled::One("for".into()));
    }

    #[test]
    fn a_far_word_is_no_misspelling() {
        let k = known(&["floor"], &[]);
        assert_eq!(spelling(&k, "flaaar"), Spelled::Nothing);
        assert_eq!(spelling(&k, "fl"), Spelled::Nothing);
    }
}
