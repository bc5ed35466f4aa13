//! Nouns read as the scenario object they are a kind or a synonym of, through WordNet's
//! hypernyms: "latte" → espresso → coffee, "root beer" → soft drink.
//!
//! The nearest object wins, and only with a margin: an object is read when it is reached in
//! fewer steps than any other object, by a word that names it alone. When two objects are about
//! as near (reached in as many steps, or by a head word several objects share: "drink"), when
//! the word is more general than another object ("poultry" where there is chicken), or when it
//! is a sibling of the object rather than a kind of it ("saucepan" reaches "pan", a word of the
//! frying pan's name), the reading is uncertain: a question with those objects first, never
//! a guess.

use crate::lexicon::{Lexicon, Sense};
use crate::wordnet::{PartOfSpeech, Relation, WordNet};
use crate::words::key;
use obtea_scenario::ObjectId;
use std::collections::HashSet;

/// How far up WordNet's kinds a noun may go to reach an object ("latte" → espresso → coffee).
pub const MAX_KIND_STEPS: usize = 2;

/// WordNet noun files about physical things (`man 5 lexnames`): artifact, food, object,
/// substance. Senses about people, acts or feelings never name a scenario object ("pop" the
/// father is no soft drink).
pub(crate) const THING_FILES: [u8; 4] = [6, 13, 17, 27];

/// What WordNet makes of a noun the lexicon does not know.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum KindReading {
    /// The one object nearest, by the word that names it, in this many steps (0: a synonym).
    One(ObjectId, String, usize),
    /// Objects about as near, nearest first: worth offering, not worth a guess.
    Uncertain(Vec<ObjectId>),
    /// No object within [`MAX_KIND_STEPS`].
    Nothing,
}

/// An object reached from a noun: by which word, in how many steps, and whether that word
/// names other objects too (a head word: "drink" of "soft drink" and "milk drink").
#[derive(Clone, Debug)]
struct Reach {
    object: ObjectId,
    via: String,
    steps: usize,
    shared: bool,
    /// Reached through a sense of its word that is not the kind of thing the object is
    /// ([`crate::kind_senses`]).
    remote: bool,
}

/// The objects of the lexicon a word of a WordNet synset names in full: one of their spoken
/// forms, its plural or singular ("blind" of "blinds"), or its last word ("drink" of "milk
/// drink"); the matching keys alone would make a "pane" a "pan".
fn objects_named(lex: &Lexicon, word: &str) -> Vec<ObjectId> {
    let keys: Vec<String> = word.split_whitespace().map(key).collect();
    let said = |o: &ObjectId| {
        lex.spoken(*o).iter().any(|s| {
            let head = s.rsplit(' ').next().unwrap_or(s);
            [s.as_str(), head].iter().any(|s| {
                *s == word || s.strip_suffix('s') == Some(word) || word.strip_suffix('s') == Some(s)
            })
        })
    };
    lex.longest(&keys)
        .into_iter()
        .filter(|f| f.keys.len() == keys.len())
        .find_map(|f| match &f.sense {
            Sense::Objects { ids, .. } => Some(ids.iter().copied().filter(said).collect()),
            _ => None,
        })
        .unwrap_or_default()
}

/// A word of the lexicon names its object in its commonest noun senses only (WordNet's first
/// three, by frequency): "dish" the antenna, its fifth sense, is no dish bowl, while "paper" the
/// newspaper, its third, is paper.
const MAX_VIA_SENSES: usize = 3;

/// The synsets `towards` from the noun senses of `noun` (about things), level by level up to
/// [`MAX_KIND_STEPS`]: per level, the words of its synsets other than `noun`'s base forms, each
/// with its synset.
fn levels(wn: &WordNet, noun: &str, towards: Relation) -> Vec<Vec<(String, u32)>> {
    let bases = wn.base_forms(PartOfSpeech::Noun, noun);
    let mut seen: HashSet<u32> = HashSet::new();
    let mut frontier: Vec<u32> = bases
        .iter()
        .flat_map(|b| wn.senses(PartOfSpeech::Noun, b))
        .collect();
    let mut out = Vec::new();
    for _ in 0..=MAX_KIND_STEPS {
        let mut words = Vec::new();
        let mut next = Vec::new();
        for off in frontier {
            if !seen.insert(off) {
                continue;
            }
            let Some(s) = wn.synset(PartOfSpeech::Noun, off) else {
                continue;
            };
            if !THING_FILES.contains(&s.lexicographer_file) {
                continue;
            }
            words.extend(
                s.words
                    .iter()
                    .filter(|w| !bases.contains(w))
                    .map(|w| (w.clone(), off)),
            );
            next.extend(
                s.pointers
                    .iter()
                    .filter(|p| p.relation == towards)
                    .map(|p| p.target.1),
            );
        }
        out.push(words);
        frontier = next;
    }
    out
}

/// Every object reached from `noun` towards its kinds ([`Relation::Hypernym`]) or the kinds of
/// it ([`Relation::Hyponym`]), at its nearest.
fn reached(wn: &WordNet, lex: &Lexicon, noun: &str, towards: Relation) -> Vec<Reach> {
    let mut found: Vec<Reach> = Vec::new();
    // A word seen only as a living being ("dog") reaches things remotely: asked about.
    let living = crate::kind_senses::mostly_living(wn, noun);
    for (steps, words) in levels(wn, noun, towards).into_iter().enumerate() {
        for (w, off) in words {
            let common = wn
                .senses(PartOfSpeech::Noun, &w)
                .iter()
                .take(MAX_VIA_SENSES)
                .any(|&s| s == off);
            if !common {
                continue;
            }
            let ids = objects_named(lex, &w);
            for &o in &ids {
                if !found.iter().any(|f| f.object == o) {
                    found.push(Reach {
                        object: o,
                        via: w.clone(),
                        steps,
                        shared: ids.len() > 1,
                        remote: living || !crate::kind_senses::meant(wn, lex, o, off),
                    });
                }
            }
        }
    }
    found
}

/// Whether `via` is a word of the object's name, so more general than the object: the frying
/// pan is one pan, and a saucepan, another kind of pan, is not it ("fryingpan" ends with "pan");
/// a bread slice is some bread, and a bagel is not it.
fn in_name(lex: &Lexicon, o: ObjectId, via: &str) -> bool {
    // Keys, so that the chairs are no kind of chair.
    let keyed = |s: &str| s.split_whitespace().map(key).collect::<String>();
    let name = lex.spoken(o).first().map_or(String::new(), |s| keyed(s));
    let via = keyed(via);
    name.len() > via.len() && name.contains(&via)
}

/// The object `noun` names by WordNet, or the objects it may name.
pub(crate) fn object_by_kind(wn: &WordNet, lex: &Lexicon, noun: &str) -> KindReading {
    let up = reached(wn, lex, noun, Relation::Hypernym);
    let Some(nearest) = up.iter().map(|r| r.steps).min() else {
        return KindReading::Nothing;
    };
    let mut ranked: Vec<&Reach> = up.iter().collect();
    ranked.sort_by_key(|r| r.steps);
    let options = |extra: &[Reach]| {
        let mut ids: Vec<ObjectId> = ranked.iter().map(|r| r.object).collect();
        for r in extra {
            if !ids.contains(&r.object) {
                ids.push(r.object);
            }
        }
        KindReading::Uncertain(ids)
    };
    let at_nearest: Vec<&Reach> = up.iter().filter(|r| r.steps == nearest).collect();
    let [best] = at_nearest.as_slice() else {
        return options(&[]);
    };
    if best.shared || best.remote {
        return options(&[]);
    }
    let down = reached(wn, lex, noun, Relation::Hyponym);
    if down.iter().any(|r| r.object != best.object) {
        return options(&down);
    }
    if best.steps > 0 && in_name(lex, best.object, &best.via) {
        return options(&[]);
    }
    // A compound WordNet files apart from the object's own compound name ("hot chocolate",
    // cocoa, reaches "chocolate" while the café's is a chocolate bar) is not it.
    if crate::compounds::names_other_thing(wn, lex, best.object, noun, false) {
        return options(&[]);
    }
    KindReading::One(best.object, best.via.clone(), best.steps)
}
