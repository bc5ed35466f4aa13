//! Verbs made of an instrument's noun: "microwave the leftovers", "nuke the chicken" (WordNet:
//! cook or heat in a microwave oven). A verb sense WordNet derives from a noun (`+` pointers)
//! that names exactly one scenario object, reaching a cue verb whose phrase has a place slot
//! that object fits ("cook {x} in {y}"), is read as that cue with the object in its place:
//! "cook in the microwave". The reading is one of the verb's candidates
//! ([`crate::knowledge`]); the parse with it must still be complete to be kept.

use crate::lexicon::{Lexicon, Sense};
use crate::wordnet::{PartOfSpeech, Relation, Synset, WordNet};
use crate::words::key;
use obtea_scenario::ObjectId;

/// Whether the verb sense `s` is an instrument's noun used as a verb ("microwave": WordNet derives
/// it from the artifact with one of its words) that names no object of the scenario: then the
/// kinds it belongs to are not what it says (without a microwave, "nuke" is no "cook").
pub(crate) fn lacks_instrument(wn: &WordNet, lex: &Lexicon, s: &Synset) -> bool {
    let mut instrument = false;
    for noun in derived_nouns(wn, s) {
        if noun.words.iter().any(|w| !named(lex, w).is_empty()) {
            return false;
        }
        instrument |=
            noun.lexicographer_file == ARTIFACT && noun.words.iter().any(|w| s.words.contains(w));
    }
    instrument
}

/// WordNet's noun file of artifacts (`man 5 lexnames`).
const ARTIFACT: u8 = 6;

/// The noun synsets WordNet derives the verb sense `s` from, or from it.
fn derived_nouns(wn: &WordNet, s: &Synset) -> Vec<Synset> {
    s.pointers
        .iter()
        .filter(|p| p.relation == Relation::Derivation && p.target.0 == PartOfSpeech::Noun)
        .filter_map(|p| wn.synset(PartOfSpeech::Noun, p.target.1))
        .collect()
}

/// The objects one word names in full (a spoken form of theirs).
fn named(lex: &Lexicon, word: &str) -> Vec<ObjectId> {
    let keys: Vec<String> = word.split_whitespace().map(key).collect();
    lex.longest(&keys)
        .into_iter()
        .filter(|f| f.keys.len() == keys.len())
        .find_map(|f| match &f.sense {
            Sense::Objects { ids, .. } => Some(ids.clone()),
            _ => None,
        })
        .unwrap_or_default()
}

/// `cue` with its place filled ("cook in the microwave") when the verb sense `s` is derived
/// from a noun naming one object that a place slot of a `cue` pattern takes.
pub(crate) fn with_instrument(
    wn: &WordNet,
    lex: &Lexicon,
    s: &Synset,
    cue: &str,
) -> Option<String> {
    let mut objects: Vec<ObjectId> = Vec::new();
    for noun in derived_nouns(wn, s) {
        for w in &noun.words {
            for o in named(lex, w) {
                if !objects.contains(&o) {
                    objects.push(o);
                }
            }
        }
    }
    let [y] = objects.as_slice() else {
        return None;
    };
    let keys: Vec<String> = cue.split(' ').map(key).collect();
    let forms = lex.forms.get(&keys[0])?;
    forms.iter().filter(|f| f.keys == keys).find_map(|f| {
        let Sense::Cue(v) = &f.sense else {
            return None;
        };
        v.iter().find_map(|&(p, pat, first)| {
            let ph = &lex.phrases[p];
            let place = ph.slot_objects.len() >= 2
                && ph.slot_objects.iter().skip(1).any(|s| s.contains(y))
                && !ph.trailing[pat].is_empty();
            (place && !first).then(|| {
                format!(
                    "{cue} {} the {}",
                    ph.trailing[pat].join(" "),
                    lex.spoken(*y)[0]
                )
            })
        })
    })
}

#[cfg(test)]
mod tests {
    use crate::test_support::{goal, parser, wordnet};

    #[test]
    fn a_verb_of_an_instrument_puts_it_to_use() {
        if !wordnet() {
            return;
        }
        let home = parser("virtualhome");
        assert_eq!(
            goal(&home, "Nuke the chicken for a couple of minutes.").as_deref(),
            Some("IsIn(chicken,microwave) & IsSwitchedOn(microwave)")
        );
        // No microwave in the café: "nuke" is no "cook" there, a question.
        let cafe = parser("cafe");
        assert_eq!(goal(&cafe, "Nuke the coffee."), None);
    }
}
