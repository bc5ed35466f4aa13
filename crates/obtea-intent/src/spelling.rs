//! Misspellings: a word that is neither English (Debian `wamerican`, WordNet's lemmas) nor known
//! to the parser is read as the known word nearest to it by edit distance (`strsim`'s
//! Damerau–Levenshtein: a swap of two letters is one edit), when that one is close and unique;
//! of words as far, one that differs by a doubled letter only is nearer ("papper" paper, not
//! pepper).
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
use crate::wordnet::{PartOfSpeech, WordNet};
use crate::words::{key, Token};
use obtea_scenario::{ObjectId, Scenario};
use std::collections::BTreeSet;

/// The words the parser knows in one scenario: what a misspelling may be corrected to, the
/// scenario's own words apart from the parser's function words.
#[derive(Clone, Debug, Default)]
pub(crate) struct KnownWords {
    /// The words of the scenario's names and phrases.
    pub(crate) scenario: BTreeSet<String>,
    function: BTreeSet<String>,
    /// The one-word names of the objects.
    alone: BTreeSet<String>,
    /// The verbs of patterns that open with one word and a slot ("unplug {x}").
    opening_verbs: BTreeSet<String>,
}

fn spellable(w: &str) -> bool {
    w.len() >= 2 && w.chars().all(|c| c.is_ascii_alphabetic())
}

impl KnownWords {
    pub(crate) fn build(sc: &Scenario, lex: &Lexicon) -> KnownWords {
        let mut scenario: BTreeSet<String> = BTreeSet::new();
        let mut alone: BTreeSet<String> = BTreeSet::new();
        let mut opening_verbs: BTreeSet<String> = BTreeSet::new();
        for o in 0..sc.objects.len() {
            for s in lex.spoken(o as ObjectId) {
                scenario.extend(s.split_whitespace().map(str::to_string));
                if !s.contains(' ') {
                    alone.insert(s.clone());
                }
            }
        }
        for p in &sc.lexicon.phrases {
            for s in &p.say {
                let words = s
                    .text
                    .split_whitespace()
                    .filter(|w| !w.starts_with('{'))
                    .map(str::to_lowercase);
                scenario.extend(words);
                let said: Vec<&str> = s.text.split_whitespace().collect();
                if let [v, slot, ..] = said[..] {
                    if !v.starts_with('{') && slot.starts_with('{') {
                        opening_verbs.insert(v.to_lowercase());
                    }
                }
            }
        }
        scenario.retain(|w| spellable(w));
        let mut function: BTreeSet<String> = known_words().map(str::to_string).collect();
        function.retain(|w| spellable(w) && !scenario.contains(w));
        KnownWords {
            scenario,
            function,
            alone,
            opening_verbs,
        }
    }

    /// The verbs of patterns that open with one word and a slot ("unplug {x}").
    pub(crate) fn opening_verbs(&self) -> impl Iterator<Item = &String> {
        self.opening_verbs.iter()
    }

    /// Whether `w` is a one-word name of an object.
    pub(crate) fn names_alone(&self, w: &str) -> bool {
        self.alone.contains(w)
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

/// Whether `a` and `b` differ by one letter doubled or undoubled ("papper" paper, "hal" hall):
/// the commonest slip of all, nearer than another one-letter edit ("papper" pepper).
pub(crate) fn doubling(a: &str, b: &str) -> bool {
    let (long, short) = if a.len() > b.len() { (a, b) } else { (b, a) };
    let l = long.as_bytes();
    long.is_ascii()
        && long.len() == short.len() + 1
        && (1..l.len())
            .any(|i| l[i] == l[i - 1] && format!("{}{}", &long[..i], &long[i + 1..]) == short)
}

/// The words of the scenario a real English word `w` may be a slip for. A word WordNet does not
/// know (a name, "hal"; a function word, "of") may be one edit from the word meant (a doubled
/// letter first), and a word of three letters or fewer only by a doubled letter ("of" off,
/// "hal" hall: a two-letter word is one edit from too many). A word WordNet knows is a slip
/// only for a variant spelling WordNet files in one synset with it ("lite" light: same first
/// letter, at most three edits, not one of its own base forms). Only [`crate::real_words`]
/// tries them, when nothing else reads the sentence.
pub(crate) fn real_word_candidates(known: &KnownWords, wn: &WordNet, w: &str) -> Vec<String> {
    const POS: [PartOfSpeech; 3] = [
        PartOfSpeech::Noun,
        PartOfSpeech::Verb,
        PartOfSpeech::Adjective,
    ];
    if !wn.knows(w) {
        let short = w.chars().count() <= 3;
        let mut near: Vec<(bool, &String)> = known
            .scenario
            .iter()
            .filter(|k| k.as_str() != w && strsim::damerau_levenshtein(w, k) == 1)
            .map(|k| (!doubling(w, k), k))
            .filter(|(other, _)| !(short && *other))
            .collect();
        near.sort();
        return near.into_iter().map(|(_, k)| k.clone()).collect();
    }
    // Inflections and their lemmas are the word itself ("opened", open).
    let lemmas =
        |x: &str| -> Vec<String> { POS.iter().flat_map(|&p| wn.base_forms(p, x)).collect() };
    let own = lemmas(w);
    let mut out: Vec<String> = Vec::new();
    for pos in POS {
        let bases = wn.base_forms(pos, w);
        for base in &bases {
            for s in wn
                .senses(pos, base)
                .into_iter()
                .filter_map(|o| wn.synset(pos, o))
            {
                for v in s.words {
                    let variant = v != w
                        && !own.contains(&v)
                        && !lemmas(&v).iter().any(|l| own.contains(l))
                        && v.chars().next() == w.chars().next()
                        && strsim::damerau_levenshtein(w, &v) <= 3
                        && known.scenario.contains(&v);
                    if variant && !out.contains(&v) {
                        out.push(v);
                    }
                }
            }
        }
    }
    out
}

/// The nearest known word(s) to the non-word `w`, within [`edit_limit`]: the scenario's words
/// first, the function words when none of those is as close.
pub(crate) fn spelling(known: &KnownWords, w: &str) -> Spelled {
    let limit = edit_limit(w);
    let nearest = |words: &BTreeSet<String>| -> (usize, Vec<String>) {
        let mut best = ((limit + 1, true), Vec::new());
        for k in words {
            let d = (strsim::damerau_levenshtein(w, k), !doubling(w, k));
            if d < best.0 {
                best = (d, vec![k.clone()]);
            } else if d == best.0 {
                best.1.push(k.clone());
            }
        }
        (best.0 .0, best.1)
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
            alone: BTreeSet::new(),
            opening_verbs: BTreeSet::new(),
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
