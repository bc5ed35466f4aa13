//! Lexical knowledge from data rather than rules: a word the scenario's lexicon does not know is
//! read, before scanning, as the lexicon word it stands for —
//! - a misspelling (not an English word of the word list or of WordNet) becomes the nearest
//!   word the parser knows, when that one is close and the only one that close;
//! - a noun becomes the scenario object it is a kind or a synonym of (WordNet hypernyms, at
//!   most [`MAX_KIND_STEPS`] up, from a sense about things: food, artifacts, objects,
//!   substances), when exactly one object is reached;
//! - an adjective of a state that is not so becomes the state word that undoes it ("filthy" is
//!   like "dirty", the opposite of "clean"), when the lexicon says "{x} clean";
//! - a verb becomes the cue verbs it is a synonym or a kind of, in WordNet's sense order; the
//!   parser keeps the first that gives a complete reading.
//!
//! The lexicon stays the authority: a word it knows is never rewritten. Every rewrite is a
//! [`Reading`] that says where it came from.

use crate::lexicon::{Lexicon, Sense};
use crate::vocab::{function_at, known_words, Function};
use crate::wordnet::{PartOfSpeech, Relation, WordNet};
use crate::words::{key, Token};
use obtea_scenario::{ObjectId, Scenario};
use std::collections::{BTreeSet, HashSet};
use std::path::PathBuf;
use std::sync::OnceLock;

/// How far up WordNet's kinds a noun may go to reach an object ("latte" → espresso → coffee).
pub const MAX_KIND_STEPS: usize = 2;

/// WordNet noun files about physical things (`man 5 lexnames`): artifact, food, object,
/// substance. Senses about people, acts or feelings never name a scenario object ("pop" the
/// father is no soft drink).
const THING_FILES: [u8; 4] = [6, 13, 17, 27];

/// The data the knowledge comes from, loaded once per process.
pub struct Resources {
    pub wordnet: Option<WordNet>,
    /// Lower-case English words (Debian `wamerican`).
    pub english: Option<HashSet<String>>,
    /// What could not be loaded, said once by the caller (`obtea interpret` prints it).
    pub missing: Vec<String>,
}

fn path_from_env(var: &str, default: &str) -> Option<PathBuf> {
    match std::env::var_os(var) {
        Some(v) if v.is_empty() => None,
        Some(v) => Some(PathBuf::from(v)),
        None => Some(PathBuf::from(default)),
    }
}

/// The resources at `$OBTEA_WORDNET` (default `/usr/share/wordnet`) and `$OBTEA_WORDLIST`
/// (default `/usr/share/dict/american-english`); an empty variable turns one off.
pub fn resources() -> &'static Resources {
    static R: OnceLock<Resources> = OnceLock::new();
    R.get_or_init(|| {
        let mut missing = Vec::new();
        let wordnet = match path_from_env("OBTEA_WORDNET", "/usr/share/wordnet") {
            None => None,
            Some(dir) => WordNet::load(&dir)
                .map_err(|e| missing.push(format!("WordNet 3.0 (Debian wordnet-base): {e}")))
                .ok(),
        };
        let english = match path_from_env("OBTEA_WORDLIST", "/usr/share/dict/american-english") {
            None => None,
            Some(p) => std::fs::read_to_string(&p)
                .map(|t| t.lines().map(|w| w.to_lowercase()).collect())
                .map_err(|e| {
                    missing.push(format!(
                        "English word list (Debian wamerican): {}: {e}",
                        p.display()
                    ))
                })
                .ok(),
        };
        Resources {
            wordnet,
            english,
            missing,
        }
    })
}

/// What a reading rests on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Basis {
    Spelling,
    Kind,
    Synonym,
    Opposite,
    Verb,
}

/// One word read as another, and why ("latte → coffee: a kind of coffee (WordNet)").
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Reading {
    pub said: String,
    pub read_as: String,
    pub basis: Basis,
    pub why: String,
    /// Byte range in the instruction.
    pub span: std::ops::Range<usize>,
}

impl std::fmt::Display for Reading {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} → {}: {}", self.said, self.read_as, self.why)
    }
}

/// The words the parser knows in one scenario: what a misspelling may be corrected to.
#[derive(Clone, Debug, Default)]
pub(crate) struct KnownWords {
    words: BTreeSet<String>,
}

impl KnownWords {
    pub(crate) fn build(sc: &Scenario, lex: &Lexicon) -> KnownWords {
        let mut words: BTreeSet<String> = known_words().map(str::to_string).collect();
        for o in 0..sc.objects.len() {
            for s in lex.spoken(o as ObjectId) {
                words.extend(s.split_whitespace().map(str::to_string));
            }
        }
        for p in &sc.lexicon.phrases {
            for s in &p.say {
                words.extend(
                    s.text
                        .split_whitespace()
                        .filter(|w| !w.starts_with('{'))
                        .map(str::to_lowercase),
                );
            }
        }
        words.retain(|w| w.len() >= 2 && w.chars().all(|c| c.is_ascii_alphabetic()));
        KnownWords { words }
    }
}

/// The tokens with the words read by knowledge replaced, the readings, and per verb read by
/// knowledge (token index in the output) its other candidate verbs, best first.
pub(crate) struct Understood {
    pub tokens: Vec<Token>,
    pub readings: Vec<Reading>,
    pub verb_choices: Vec<(usize, Vec<String>)>,
}

/// Whether the parser reads `keys[i..]` without help: a lexicon form, a function word, an
/// ignored word, a number or a word of the English vocabulary the parser uses.
fn parser_knows(lex: &Lexicon, keys: &[String], raws: &[&str], i: usize) -> bool {
    !lex.longest(&keys[i..]).is_empty()
        || function_at(&raws[i..]).is_some()
        || lex.ignore.contains(&keys[i])
        || known_words().any(|w| w == raws[i])
        || !raws[i].chars().all(|c| c.is_ascii_alphabetic())
}

/// The nearest known word to the non-word `w`, when close (one edit up to five letters, two
/// beyond) and the only one that close.
fn spelling(known: &KnownWords, w: &str) -> Option<String> {
    let limit = if w.chars().count() <= 5 { 1 } else { 2 };
    let mut best: Vec<(usize, &String)> = known
        .words
        .iter()
        .map(|k| (strsim::damerau_levenshtein(w, k), k))
        .filter(|&(d, _)| d <= limit)
        .collect();
    best.sort();
    match best.as_slice() {
        [(d, k), rest @ ..] if rest.first().is_none_or(|(d2, _)| d2 > d) => Some(k.to_string()),
        _ => None,
    }
}

/// The one object of the lexicon a word of a WordNet synset names in full.
fn object_named(lex: &Lexicon, word: &str) -> Option<Vec<ObjectId>> {
    let keys: Vec<String> = word.split_whitespace().map(key).collect();
    lex.longest(&keys)
        .into_iter()
        .filter(|f| f.keys.len() == keys.len())
        .find_map(|f| match &f.sense {
            Sense::Objects { ids, .. } => Some(ids.clone()),
            _ => None,
        })
}

/// The objects `noun` is a kind or a synonym of (`towards` [`Relation::Hypernym`]), or that
/// are kinds of it ([`Relation::Hyponym`]), with the word that names each and the steps through
/// WordNet's kinds (0: a synonym).
fn kinds(
    wn: &WordNet,
    lex: &Lexicon,
    noun: &str,
    towards: Relation,
) -> Vec<(ObjectId, String, usize)> {
    let mut found: Vec<(ObjectId, String, usize)> = Vec::new();
    for base in wn.base_forms(PartOfSpeech::Noun, noun) {
        for sense in wn.senses(PartOfSpeech::Noun, &base) {
            let mut frontier = vec![sense];
            for steps in 0..=MAX_KIND_STEPS {
                let mut next = Vec::new();
                for off in frontier {
                    let Some(s) = wn.synset(PartOfSpeech::Noun, off) else {
                        continue;
                    };
                    if !THING_FILES.contains(&s.lexicographer_file) {
                        continue;
                    }
                    for w in s.words.iter().filter(|w| **w != base) {
                        for o in object_named(lex, w).into_iter().flatten() {
                            if !found.iter().any(|f| f.0 == o) {
                                found.push((o, w.clone(), steps));
                            }
                        }
                    }
                    next.extend(
                        s.pointers
                            .iter()
                            .filter(|p| p.relation == towards)
                            .map(|p| p.target.1),
                    );
                }
                frontier = next;
            }
        }
    }
    found
}

/// The one object `noun` names by WordNet: the only object it is a kind or a synonym of, when
/// no other object is a kind of it ("poultry" is no cutlet when there is chicken).
fn object_by_kind(wn: &WordNet, lex: &Lexicon, noun: &str) -> Option<(ObjectId, String, usize)> {
    let up = kinds(wn, lex, noun, Relation::Hypernym);
    let ids: BTreeSet<ObjectId> = up.iter().map(|f| f.0).collect();
    if ids.len() != 1 {
        return None;
    }
    let down = kinds(wn, lex, noun, Relation::Hyponym);
    if down.iter().any(|f| !ids.contains(&f.0)) {
        return None;
    }
    up.into_iter().next()
}

/// The state words of the lexicon ("{x} clean") opposite to the adjective `adj`, directly or
/// through the head adjective it is similar to, with that head.
fn opposites(wn: &WordNet, lex: &Lexicon, adj: &str) -> Vec<(String, String)> {
    let is_state = |w: &str| {
        let keys = vec![key(w)];
        lex.longest(&keys).iter().any(|f| {
            f.keys.len() == 1 && matches!(&f.sense, Sense::Cue(v) if v.iter().any(|c| c.2))
        })
    };
    let mut out: Vec<(String, String)> = Vec::new();
    for base in wn.base_forms(PartOfSpeech::Adjective, adj) {
        for sense in wn.senses(PartOfSpeech::Adjective, &base) {
            let Some(s) = wn.synset(PartOfSpeech::Adjective, sense) else {
                continue;
            };
            let heads: Vec<u32> = std::iter::once(sense)
                .chain(
                    s.pointers
                        .iter()
                        .filter(|p| p.relation == Relation::Similar)
                        .map(|p| p.target.1),
                )
                .collect();
            for h in heads {
                let Some(head) = wn.synset(PartOfSpeech::Adjective, h) else {
                    continue;
                };
                for p in head
                    .pointers
                    .iter()
                    .filter(|p| p.relation == Relation::Antonym)
                {
                    let Some(anti) = wn.synset(PartOfSpeech::Adjective, p.target.1) else {
                        continue;
                    };
                    for a in anti.words.iter().filter(|a| is_state(a)) {
                        if !out.iter().any(|(x, _)| x == a) {
                            out.push((a.clone(), head.words[0].clone()));
                        }
                    }
                }
            }
        }
    }
    out
}

/// The cue verbs of the lexicon that `verb` is a synonym (first) or a kind of, in WordNet's
/// sense order.
fn cue_verbs(wn: &WordNet, lex: &Lexicon, verb: &str) -> Vec<String> {
    let is_cue = |w: &str| {
        !w.contains(' ')
            && lex
                .forms
                .get(&key(w))
                .is_some_and(|fs| fs.iter().any(|f| matches!(f.sense, Sense::Cue(_))))
    };
    let mut out: Vec<String> = Vec::new();
    for base in wn.base_forms(PartOfSpeech::Verb, verb) {
        for sense in wn.senses(PartOfSpeech::Verb, &base) {
            let Some(s) = wn.synset(PartOfSpeech::Verb, sense) else {
                continue;
            };
            let mut words: Vec<String> = s.words.clone();
            for p in s
                .pointers
                .iter()
                .filter(|p| p.relation == Relation::Hypernym)
            {
                if let Some(h) = wn.synset(PartOfSpeech::Verb, p.target.1) {
                    words.extend(h.words);
                }
            }
            for w in words {
                if w != base && is_cue(&w) && !out.contains(&w) {
                    out.push(w);
                }
            }
        }
    }
    out
}

fn replaced(t: &Token, with: &str) -> Vec<Token> {
    with.split_whitespace()
        .map(|w| Token {
            text: w.to_string(),
            span: t.span.clone(),
        })
        .collect()
}

/// Words after which an adjective describes how something is ("the window is filthy", "it's
/// getting warm", "so dusty"); elsewhere it may be a verb ("warm it up") or a modifier.
const STATE_LEADS: &[&str] = &[
    "is",
    "are",
    "was",
    "were",
    "be",
    "been",
    "being",
    "looks",
    "look",
    "seems",
    "seem",
    "feels",
    "feel",
    "getting",
    "gets",
    "get",
    "got",
    "so",
    "too",
    "very",
    "really",
    "totally",
    "pretty",
    "quite",
    "all",
    "still",
    "bit",
    "completely",
    "rather",
];

/// Whether the adjective at `i` describes a state that holds: after a copula or a degree
/// word, and not denied ("not dirty" describes nothing to undo).
fn describes_state(raws: &[&str], i: usize) -> bool {
    i > 0
        && STATE_LEADS.contains(&raws[i - 1])
        && !(i > 1 && matches!(raws[i - 2], "not" | "no" | "never" | "hardly"))
        && !matches!(raws[i - 1], "not" | "no" | "never")
}

/// The one object whose spoken form ends with `word` ("counter" of "bathroom counter"), which
/// names it better than any kind WordNet knows.
fn head_of_form(
    lex: &Lexicon,
    word: &str,
    said_in_full: impl Fn(&str) -> bool,
) -> Option<(ObjectId, String)> {
    let mut found: Option<(ObjectId, String)> = None;
    for o in 0..lex.spoken.len() {
        for s in lex.spoken(o as ObjectId) {
            if s.contains(' ') && s.rsplit(' ').next() == Some(word) && !said_in_full(s) {
                match &found {
                    Some((p, _)) if *p != o as ObjectId => return None,
                    Some(_) => {}
                    None => found = Some((o as ObjectId, s.clone())),
                }
            }
        }
    }
    found
}

/// What knowledge makes of the words at one position.
enum Step {
    /// Left as said, this many tokens.
    Keep(usize),
    /// Read as `with` (words), covering `n` tokens; a verb also lists its other candidates.
    Read {
        n: usize,
        with: String,
        basis: Basis,
        why: String,
        verbs: Vec<String>,
    },
}

/// What knowledge makes of the word at `i` (which the parser does not know).
fn step_at(wn: &WordNet, lex: &Lexicon, tokens: &[Token], raws: &[&str], i: usize) -> Step {
    // "air conditioning" said in full is no head said alone.
    let said_in_full = |form: &str| {
        let words: Vec<&str> = form.split(' ').collect();
        i + 1 >= words.len() && raws[i + 1 - words.len()..=i] == words[..]
    };
    if let Some((o, form)) = head_of_form(lex, raws[i], said_in_full) {
        return Step::Read {
            n: 1,
            with: lex.spoken(o)[0].clone(),
            basis: Basis::Synonym,
            why: format!("the last word of \"{form}\" (lexicon)"),
            verbs: Vec::new(),
        };
    }
    // A two-word noun first ("soda pop", "window blinds").
    let pair = (i + 1 < tokens.len() && !tokens[i + 1].is_punct())
        .then(|| format!("{} {}", raws[i], raws[i + 1]));
    for (noun, n) in pair.iter().map(|p| (p.as_str(), 2)).chain([(raws[i], 1)]) {
        if let Some((o, via, steps)) = object_by_kind(wn, lex, noun) {
            return Step::Read {
                n,
                with: lex.spoken(o)[0].clone(),
                basis: if steps == 0 {
                    Basis::Synonym
                } else {
                    Basis::Kind
                },
                why: if steps == 0 {
                    format!("another word for {via} (WordNet)")
                } else {
                    format!("a kind of {via} (WordNet)")
                },
                verbs: Vec::new(),
            };
        }
        // A compound noun WordNet knows ("washing machine") is one thing: its words are not
        // read one by one.
        if n == 2 && !wn.base_forms(PartOfSpeech::Noun, noun).is_empty() {
            return Step::Keep(2);
        }
    }
    if let [(state, head)] = opposites(wn, lex, raws[i]).as_slice() {
        if describes_state(raws, i) {
            return Step::Read {
                n: 1,
                with: state.clone(),
                basis: Basis::Opposite,
                why: format!("{state} is the opposite of {head}: the goal undoes it (WordNet)"),
                verbs: Vec::new(),
            };
        }
    }
    // A request says its verb in the plain form, not after a determiner: "deliver the desert"
    // has no verb "desert", "the customer ordered" narrates.
    let after_det = i > 0 && matches!(function_at(&raws[i - 1..]), Some((Function::Det, _)));
    if after_det || wn.senses(PartOfSpeech::Verb, raws[i]).is_empty() {
        return Step::Keep(1);
    }
    let verbs = cue_verbs(wn, lex, raws[i]);
    match verbs.first() {
        Some(first) => Step::Read {
            n: 1,
            with: first.clone(),
            basis: Basis::Verb,
            why: format!("a verb like {first} (WordNet)"),
            verbs,
        },
        None => Step::Keep(1),
    }
}

/// The tokens with every word the parser would not know read through knowledge.
pub(crate) fn understand(lex: &Lexicon, tokens: &[Token]) -> Understood {
    let r = resources();
    let (tokens, mut readings) = correct_spelling(lex, r, tokens);
    let Some(wn) = &r.wordnet else {
        return Understood {
            tokens,
            readings,
            verb_choices: Vec::new(),
        };
    };
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    let mut out: Vec<Token> = Vec::with_capacity(tokens.len());
    let mut verb_choices = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let step = if tokens[i].is_punct() || parser_knows(lex, &keys, &raws, i) {
            Step::Keep(1)
        } else {
            step_at(wn, lex, &tokens, &raws, i)
        };
        match step {
            Step::Keep(n) => {
                out.extend(tokens[i..i + n].iter().cloned());
                i += n;
            }
            Step::Read {
                n,
                with,
                basis,
                why,
                verbs,
            } => {
                let span = tokens[i].span.start..tokens[i + n - 1].span.end;
                readings.push(Reading {
                    said: raws[i..i + n].join(" "),
                    read_as: with.clone(),
                    basis,
                    why,
                    span: span.clone(),
                });
                if !verbs.is_empty() {
                    verb_choices.push((out.len(), verbs));
                }
                out.extend(replaced(
                    &Token {
                        text: with.clone(),
                        span,
                    },
                    &with,
                ));
                i += n;
            }
        }
    }
    Understood {
        tokens: out,
        readings,
        verb_choices,
    }
}

/// The tokens with each non-word corrected to the one known word close to it.
fn correct_spelling(lex: &Lexicon, r: &Resources, tokens: &[Token]) -> (Vec<Token>, Vec<Reading>) {
    let mut readings = Vec::new();
    // Without a word list nothing tells a misspelling from a rare word: correct nothing.
    let Some(english) = &r.english else {
        return (tokens.to_vec(), readings);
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
        let fix = non_word.then(|| spelling(&lex.known_words, w)).flatten();
        match fix {
            Some(k) => {
                readings.push(Reading {
                    said: w.to_string(),
                    read_as: k.clone(),
                    basis: Basis::Spelling,
                    why: format!("the only known word this close to \"{w}\" (spelling)"),
                    span: t.span.clone(),
                });
                out.extend(replaced(t, &k));
            }
            None => out.push(t.clone()),
        }
    }
    (out, readings)
}
