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

use crate::kinds::{object_by_kind, KindReading};
use crate::lexicon::{Lexicon, Sense};
use crate::spelling::correct_spelling;
use crate::vocab::{function_at, known_words, Function};
use crate::wordnet::{PartOfSpeech, Relation, Synset, WordNet};
use crate::words::{key, Token};
use obtea_scenario::{ObjectId, Scenario};
use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::OnceLock;

pub use crate::kinds::MAX_KIND_STEPS;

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
    /// A part noun read as the object it is a part of.
    Part,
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

/// The tokens with the words read by knowledge replaced, the readings, per verb read by
/// knowledge (token index in the output) its other candidate verbs, best first, and per word
/// knowledge is unsure of (byte range) the objects it may name, nearest first.
pub(crate) struct Understood {
    pub tokens: Vec<Token>,
    pub readings: Vec<Reading>,
    pub verb_choices: Vec<(usize, Vec<String>)>,
    pub offers: Vec<(std::ops::Range<usize>, Vec<ObjectId>)>,
    /// Per non-word as close to several lexicon words (index in the tokens given), those words.
    pub spelling_choices: Vec<(usize, Vec<String>)>,
}

/// Whether WordNet has `word` (lower case) as a verb or an inflection of one; true when WordNet
/// is not installed, so a reading that needs "not a verb" is not made without it.
pub(crate) fn may_be_verb(word: &str) -> bool {
    match &resources().wordnet {
        Some(wn) => !wn
            .base_forms(PartOfSpeech::Verb, &word.to_lowercase())
            .is_empty(),
        None => true,
    }
}

/// Whether WordNet has `word` as a noun or an inflection of one; true when WordNet is not
/// installed, so a reading that needs "no English noun" is not made without it. WordNet's lemmas are ASCII: a loanword's accents ("rosé", "café") are looked up without them.
pub(crate) fn may_be_noun(word: &str) -> bool {
    let plain: String = word.to_lowercase().chars().map(without_accent).collect();
    match &resources().wordnet {
        Some(wn) => !wn.base_forms(PartOfSpeech::Noun, &plain).is_empty(),
        None => true,
    }
}

/// A Latin letter without its accent ("é" → "e"); any other character as it is.
fn without_accent(c: char) -> char {
    match c {
        'à' | 'á' | 'â' | 'ã' | 'ä' | 'å' => 'a',
        'ç' => 'c',
        'è' | 'é' | 'ê' | 'ë' => 'e',
        'ì' | 'í' | 'î' | 'ï' => 'i',
        'ñ' => 'n',
        'ò' | 'ó' | 'ô' | 'õ' | 'ö' => 'o',
        'ù' | 'ú' | 'û' | 'ü' => 'u',
        'ý' | 'ÿ' => 'y',
        c => c,
    }
}

/// Whether WordNet has `first second` (or an inflection of it) as one noun ("cereal bowl",
/// "coffee bar"); false without WordNet.
pub(crate) fn is_compound_noun(first: &str, second: &str) -> bool {
    // Spaces as the word list and the exception files have them; the index lookup turns
    // them into WordNet's underscores.
    let lemma = format!("{first} {second}").to_lowercase();
    resources()
        .wordnet
        .as_ref()
        .is_some_and(|wn| !wn.base_forms(PartOfSpeech::Noun, &lemma).is_empty())
}

/// Whether the parser reads `keys[i..]` without help: a lexicon form, a function word, an
/// ignored word, a number or a word of the English vocabulary the parser uses.
pub(crate) fn parser_knows(lex: &Lexicon, keys: &[String], raws: &[&str], i: usize) -> bool {
    !lex.longest(&keys[i..]).is_empty()
        || function_at(&raws[i..]).is_some()
        || lex.ignore.contains(&keys[i])
        || known_words().any(|w| w == raws[i])
        || !raws[i].chars().all(|c| c.is_ascii_alphabetic())
}

/// The state words of the lexicon ("{x} clean", as written: no passive derived from a verb)
/// opposite to the adjective `adj`, directly or through the head adjective it is similar to,
/// with that head; one word per phrase they say ("shut" and "closed" are one).
pub(crate) fn opposites(wn: &WordNet, lex: &Lexicon, adj: &str) -> Vec<(String, String)> {
    let state_phrases = |w: &str| -> Vec<usize> {
        let keys = vec![key(w)];
        let mut ps: Vec<usize> = Vec::new();
        for f in lex.longest(&keys).iter().filter(|f| f.keys.len() == 1) {
            if let Sense::Cue(v) = &f.sense {
                ps.extend(
                    v.iter()
                        .filter(|&&(p, pi, first)| first && !lex.phrases[p].passive[pi])
                        .map(|c| c.0),
                );
            }
        }
        ps.sort_unstable();
        ps.dedup();
        ps
    };
    let mut said: Vec<Vec<usize>> = Vec::new();
    let mut is_state = |w: &str| {
        let ps = state_phrases(w);
        let new = !ps.is_empty() && !said.contains(&ps);
        if new {
            said.push(ps);
        }
        new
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

/// The cue verbs of the lexicon that `verb` is a synonym (first, in any of its senses) or a kind
/// of (one step up, then two when `deep`: "snatch" → seize → take), in WordNet's sense order.
fn cue_verbs(wn: &WordNet, lex: &Lexicon, verb: &str, deep: bool) -> Vec<String> {
    // A phrasal verb WordNet files as one lemma ("switch off", the kind "kill" the engine is)
    // is a cue when the lexicon has its words as one cue.
    let is_cue = |w: &str| {
        let keys: Vec<String> = w.split(' ').map(key).collect();
        lex.forms.get(&keys[0]).is_some_and(|fs| {
            fs.iter()
                .any(|f| f.keys == keys && matches!(f.sense, Sense::Cue(_)))
        })
    };
    let mut out: Vec<String> = Vec::new();
    // Synonyms and the kinds one step up first, in sense order; then two steps up.
    let mut further: Vec<String> = Vec::new();
    let mut synonyms: Vec<String> = Vec::new();
    for base in wn.base_forms(PartOfSpeech::Verb, verb) {
        for sense in wn.senses(PartOfSpeech::Verb, &base) {
            let Some(s) = wn.synset(PartOfSpeech::Verb, sense) else {
                continue;
            };
            synonyms.extend(s.words.iter().cloned());
            let mut words: Vec<String> = s.words.clone();
            // Microwaving is cooking in a microwave: without one, a request to "nuke" is not
            // just cooking.
            let lacks_instrument = deep && crate::instruments::lacks_instrument(wn, lex, &s);
            let up: Vec<Synset> = s
                .pointers
                .iter()
                .filter(|p| p.relation == Relation::Hypernym && !lacks_instrument)
                .filter_map(|p| wn.synset(PartOfSpeech::Verb, p.target.1))
                .collect();
            for h in &up {
                words.extend(h.words.iter().cloned());
                for p in h
                    .pointers
                    .iter()
                    .filter(|p| p.relation == Relation::Hypernym)
                {
                    if let Some(h2) = wn.synset(PartOfSpeech::Verb, p.target.1) {
                        further.extend(h2.words);
                    }
                }
            }
            // "warm up" is "warm" itself with its particle, no other verb.
            for w in words {
                let own = w.split(' ').any(|x| x == base);
                if own || !is_cue(&w) {
                    continue;
                }
                // A verb made of an instrument's noun ("microwave", "nuke"): the cue verb in it.
                let with = crate::instruments::with_instrument(wn, lex, &s, &w);
                for w in with.into_iter().chain([w]) {
                    if !out.contains(&w) {
                        out.push(w);
                    }
                }
            }
        }
    }
    // A synonym in any sense before a kind in an earlier one ("fix" a meal is "make" it before
    // "fix" anything is a kind of "take"); sense order within each.
    out.sort_by_key(|w| !synonyms.contains(w));
    for w in further.into_iter().filter(|_| deep) {
        if !w.split(' ').any(|x| x == verb) && is_cue(&w) && !out.contains(&w) {
            out.push(w);
        }
    }
    out
}

pub(crate) fn replaced(t: &Token, with: &str) -> Vec<Token> {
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

/// Words between a copula and a noun that says how something is ("is a total mess", "is a bit
/// of a mess", "is such a mess").
const NOUN_STATE_LEADS: &[&str] = &[
    "a", "an", "total", "complete", "real", "right", "big", "huge", "bit", "of", "such",
    "absolute", "proper",
];

/// Whether the noun at `i` says how something is: after a copula, "a" and degree words.
fn describes_by_noun(raws: &[&str], i: usize) -> bool {
    let mut j = i;
    let mut article = false;
    while j > 0 && NOUN_STATE_LEADS.contains(&raws[j - 1]) {
        article |= matches!(raws[j - 1], "a" | "an");
        j -= 1;
    }
    article && j > 0 && matches!(raws[j - 1], "is" | "are" | "was" | "were")
}

/// The adjectives English makes of a noun with -y: mess → messy, dirt → dirty, grime → grimy,
/// mud → muddy.
pub(crate) fn adjectives_of(noun: &str) -> Vec<String> {
    let mut out = vec![format!("{noun}y")];
    if let Some(stem) = noun.strip_suffix('e') {
        out.push(format!("{stem}y"));
    }
    if let Some(last) = noun.chars().last() {
        out.push(format!("{noun}{last}y"));
    }
    out
}

/// The one object whose spoken form ends with `word` ("counter" of "bathroom counter"), which
/// names it better than any kind WordNet knows.
fn head_of_form(
    wn: &WordNet,
    lex: &Lexicon,
    word: &str,
    said_in_full: impl Fn(&str) -> bool,
) -> Option<(ObjectId, String)> {
    let mut found: Option<(ObjectId, String)> = None;
    for o in 0..lex.spoken.len() {
        for s in lex.spoken(o as ObjectId) {
            // "oven" of "microwave oven" names another thing (crate::compounds).
            if s.contains(' ')
                && s.rsplit(' ').next() == Some(word)
                && !said_in_full(s)
                && !crate::compounds::names_other_thing(wn, lex, o as ObjectId, word, true)
            {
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
    /// Left as said (`n` tokens), with the objects it may name, nearest first: the options a
    /// question about it offers first.
    Offer { n: usize, objects: Vec<ObjectId> },
    /// Left out, one token: a part said right after the name of its `whole` ("chicken breast").
    Drop { whole: String, why: String },
    /// Read as `with` (words), covering `n` tokens; a verb also lists its other candidates.
    Read {
        n: usize,
        with: String,
        basis: Basis,
        why: String,
        verbs: Vec<String>,
    },
}

/// Particles that make a phrasal verb with the verb before them ("rustle up", "hook up").
const PARTICLES: &[&str] = &["up", "down", "out", "off", "away", "over", "back"];

/// The word at `i` (with the next, for a phrasal verb WordNet knows: "snuff out", "hook up")
/// read as the cue verbs it is like, best first. Two steps up WordNet's verb kinds only where a
/// request opens (`deep`): elsewhere a verb is more often the scene's ("the customer ordered").
fn verb_at(
    wn: &WordNet,
    lex: &Lexicon,
    tokens: &[Token],
    raws: &[&str],
    i: usize,
    deep: bool,
) -> Option<Step> {
    // A phrasal verb WordNet knows first ("snuff out", "hook up").
    let pair = (i + 1 < tokens.len() && !tokens[i + 1].is_punct())
        .then(|| format!("{} {}", raws[i], raws[i + 1]))
        .filter(|p| !wn.senses(PartOfSpeech::Verb, p).is_empty());
    // "rustle up a dessert": a particle after the verb that WordNet has no phrasal verb for
    // makes a verb of its own ("rustle up" is to make); the bare verb's senses ("rustle"
    // cattle, so take them) are not it.
    let particle = raws
        .get(i + 1)
        .is_some_and(|w| PARTICLES.contains(&w.to_lowercase().as_str()));
    let bare = pair.is_some() || !particle;
    let said: Vec<(String, usize)> = pair
        .into_iter()
        .map(|p| (p, 2))
        .chain(bare.then(|| (raws[i].to_string(), 1)))
        .collect();
    for (verb, n) in said {
        // A request says its verb in the plain form: "ordered", "arrives" narrate.
        if wn.senses(PartOfSpeech::Verb, &verb).is_empty() {
            continue;
        }
        let verbs = cue_verbs(wn, lex, &verb, deep);
        if let Some(first) = verbs.first() {
            return Some(Step::Read {
                n,
                with: first.clone(),
                basis: Basis::Verb,
                why: format!("a verb like {first} (WordNet)"),
                verbs,
            });
        }
    }
    None
}

/// Words after which an imperative verb starts a request ("please dust the TV").
const REQUEST_OPENERS: &[&str] = &["please", "pls", "plz", "and", "then", "now", "just", "also"];

/// What knowledge makes of the word at `i` (which the parser does not know).
fn step_at(wn: &WordNet, lex: &Lexicon, tokens: &[Token], raws: &[&str], i: usize) -> Step {
    // "air conditioning" said in full is no head said alone.
    let said_in_full = |form: &str| {
        let words: Vec<&str> = form.split(' ').collect();
        i + 1 >= words.len() && raws[i + 1 - words.len()..=i] == words[..]
    };
    // A part of an object ("chicken breast", "shut the door" of the fridge just named).
    if let Some((o, adjacent)) = crate::parts::whole_of_part(wn, lex, raws, i) {
        let whole = lex.spoken(o)[0].clone();
        let why = format!(
            "a {} is a part of a thing (WordNet): the {whole}'s",
            raws[i]
        );
        // Right after the whole's name, the part adds nothing to it.
        if adjacent {
            return Step::Drop { whole, why };
        }
        return Step::Read {
            n: 1,
            with: whole,
            basis: Basis::Part,
            why,
            verbs: Vec::new(),
        };
    }
    if let Some((o, form)) = head_of_form(wn, lex, raws[i], said_in_full) {
        return Step::Read {
            n: 1,
            with: lex.spoken(o)[0].clone(),
            basis: Basis::Synonym,
            why: format!("the last word of \"{form}\" (lexicon)"),
            verbs: Vec::new(),
        };
    }
    // Opening a request, a word is its verb before it is a noun ("dust the TV").
    let opens = i == 0 || tokens[i - 1].is_punct() || REQUEST_OPENERS.contains(&raws[i - 1]);
    if opens {
        // "pull the plug on": the words a verb of the lexicon is defined with.
        if let Some((v, n, def)) = crate::glosses::defined_verb(wn, lex, raws, i) {
            return Step::Read {
                n,
                with: v.clone(),
                basis: Basis::Verb,
                why: format!("{v} is to \"{def} …\" (WordNet)"),
                verbs: Vec::new(),
            };
        }
        if let Some(read) = verb_at(wn, lex, tokens, raws, i, true) {
            return read;
        }
    }
    let mut offer: Option<Step> = None;
    // A two-word noun first ("soda pop", "window blinds").
    let pair = (i + 1 < tokens.len() && !tokens[i + 1].is_punct())
        .then(|| format!("{} {}", raws[i], raws[i + 1]));
    for (noun, n) in pair.iter().map(|p| (p.as_str(), 2)).chain([(raws[i], 1)]) {
        match object_by_kind(wn, lex, noun) {
            KindReading::One(o, via, steps) => {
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
                }
            }
            // A compound is one thing; a word alone may still be a verb ("dust the TV").
            KindReading::Uncertain(objects) if n == 2 => return Step::Offer { n, objects },
            KindReading::Uncertain(objects) => offer = Some(Step::Offer { n, objects }),
            KindReading::Nothing => {}
        }
        // A compound noun WordNet knows ("washing machine") is one thing: its words are not
        // read one by one.
        if n == 2 && !wn.base_forms(PartOfSpeech::Noun, noun).is_empty() {
            return Step::Keep(2);
        }
    }
    // "The floor's a total mess": a state said with a noun, through its adjective (messy).
    if describes_by_noun(raws, i) {
        for adj in adjectives_of(raws[i]) {
            if let [(state, head)] = opposites(wn, lex, &adj).as_slice() {
                return Step::Read {
                    n: 1,
                    with: state.clone(),
                    basis: Basis::Opposite,
                    why: format!(
                        "a {} is {adj}; {state} is the opposite of {head}: the goal undoes it (WordNet)",
                        raws[i]
                    ),
                    verbs: Vec::new(),
                };
            }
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
    // has no verb "desert", "the customer ordered" narrates; nor inside the noun phrase a
    // determiner opens ("make me a cheese sandwich": no verb "sandwich").
    let after_det = in_noun_phrase(wn, lex, tokens, raws, i);
    let kept = || offer.unwrap_or(Step::Keep(1));
    if after_det {
        return kept();
    }
    // Opening a request the verb was read above, with more kinds than here.
    if !opens {
        if let Some(read) = verb_at(wn, lex, tokens, raws, i, false) {
            return read;
        }
    }
    kept()
}

/// Content words a determiner's noun phrase may hold before its head ("a cheese sandwich",
/// "the big red mug").
const NOUN_PHRASE_MODIFIERS: usize = 3;

/// Whether the word at `i` follows a determiner with only modifiers between (at most
/// [`NOUN_PHRASE_MODIFIERS`]): it is in the noun phrase the determiner opens, not a verb. A
/// modifier is a word the parser does not know that is an adjective or a noun in the
/// singular, as English noun modifiers are ("a cheese sandwich"); a plural noun ends the
/// phrase, so the next word may be its verb ("the guests arrive"), and a word the lexicon
/// reads ("the mop bucket") leaves the word to the rules that read it with it.
fn in_noun_phrase(wn: &WordNet, lex: &Lexicon, tokens: &[Token], raws: &[&str], i: usize) -> bool {
    for j in (i.saturating_sub(NOUN_PHRASE_MODIFIERS + 1)..i).rev() {
        if tokens[j].is_punct() {
            return false;
        }
        match function_at(&raws[j..]) {
            Some((Function::Det, _)) => return true,
            Some(_) => return false,
            None => {}
        }
        if !lex.longest(&[key(raws[j])]).is_empty() {
            return false;
        }
        // As said, not as the lexicon's key (which takes a plural to its singular).
        let w = raws[j].to_lowercase();
        let adjective = !wn.senses(PartOfSpeech::Adjective, &w).is_empty();
        let singular_noun = wn.base_forms(PartOfSpeech::Noun, &w).first() == Some(&w);
        if !adjective && !singular_noun {
            return false;
        }
    }
    false
}

/// The tokens with every word the parser would not know read through knowledge.
pub(crate) fn understand(lex: &Lexicon, tokens: &[Token]) -> Understood {
    let r = resources();
    let (tokens, mut readings, spelling_choices) = correct_spelling(lex, r, tokens);
    let Some(wn) = &r.wordnet else {
        return Understood {
            tokens,
            readings,
            verb_choices: Vec::new(),
            offers: Vec::new(),
            spelling_choices,
        };
    };
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    let mut out: Vec<Token> = Vec::with_capacity(tokens.len());
    let mut verb_choices = Vec::new();
    let mut offers = Vec::new();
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
            Step::Drop { whole, why } => {
                readings.push(Reading {
                    said: raws[i].to_string(),
                    read_as: whole,
                    basis: Basis::Part,
                    why,
                    span: tokens[i].span.clone(),
                });
                i += 1;
            }
            Step::Offer { n, objects } => {
                offers.push((tokens[i].span.start..tokens[i + n - 1].span.end, objects));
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
        offers,
        spelling_choices,
    }
}

/// A question about a word knowledge is unsure of offers the objects it may name first
/// ("saucepan": the frying pan, then the closest names).
pub(crate) fn offer_first(
    sc: &Scenario,
    p: &mut crate::parser::Parse,
    offers: &[(std::ops::Range<usize>, Vec<ObjectId>)],
) {
    let Some(c) = p.clarification.as_mut() else {
        return;
    };
    let Some(at) = c.span.clone() else {
        return;
    };
    let Some((_, objects)) = offers
        .iter()
        .find(|(s, _)| s.start < at.end && at.start < s.end)
    else {
        return;
    };
    let mut options: Vec<String> = objects
        .iter()
        .map(|&o| sc.objects[o as usize].name.clone())
        .collect();
    let keep = c.options.len().max(options.len()).min(5);
    for n in c.options.drain(..) {
        if !options.contains(&n) {
            options.push(n);
        }
    }
    options.truncate(keep);
    c.options = options;
}
