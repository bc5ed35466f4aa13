//! Which sense of a scenario word a kind reading reached. The scenario's words for an object name
//! it in one sense: "dish" of the plate is the crockery, not the food ("schnitzel" is a dish of
//! food), "salt" of the condiment shaker the shaker's salt, not the chemical compound ("soda",
//! sodium carbonate, is a salt). The kind of thing an object is, is what most of its words name
//! in their commonest sense about things (WordNet's lexicographer file: artifact, food,
//! substance, …); a reading that reaches one of its words through a sense of another kind came
//! through a minor or remote sense, and [`crate::kinds`] asks instead of deciding.

use crate::kinds::THING_FILES;
use crate::lexicon::Lexicon;
use crate::wordnet::{PartOfSpeech, WordNet};
use obtea_scenario::ObjectId;

/// WordNet's lexicographer files of living beings (`noun.animal`, `noun.person`).
const LIVING_FILES: [u8; 2] = [5, 18];

/// `word`, then its base forms as nouns: where its senses are looked up.
fn noun_lemmas(wn: &WordNet, word: &str) -> Vec<String> {
    let mut lemmas = vec![word.to_string()];
    lemmas.extend(wn.base_forms(PartOfSpeech::Noun, word));
    lemmas
}

/// The lexicographer file of the commonest sense about things of `word` (or of its base form).
fn first_thing_file(wn: &WordNet, word: &str) -> Option<u8> {
    noun_lemmas(wn, word).iter().find_map(|w| {
        wn.senses(PartOfSpeech::Noun, w)
            .into_iter()
            .filter_map(|s| wn.synset(PartOfSpeech::Noun, s))
            .map(|s| s.lexicographer_file)
            .find(|f| THING_FILES.contains(f))
    })
}

/// Whether every noun sense of `noun` (or of its first base form that is a lemma) that
/// WordNet's tagged texts saw is a living being, and there is one ("dog": the animal; its
/// fifth sense, the frankfurter, was never seen). A reading through such a word reaches a
/// thing only through a sense nobody uses.
pub(crate) fn mostly_living(wn: &WordNet, noun: &str) -> bool {
    let Some((senses, tagged)) = noun_lemmas(wn, noun)
        .iter()
        .map(|w| wn.senses_tagged(PartOfSpeech::Noun, w))
        .find(|(senses, _)| !senses.is_empty())
    else {
        return false;
    };
    tagged > 0
        && senses.iter().take(tagged).all(|&off| {
            wn.synset(PartOfSpeech::Noun, off)
                .is_some_and(|s| LIVING_FILES.contains(&s.lexicographer_file))
        })
}

/// The kind of thing object `o` is: the lexicographer file most of its spoken forms name in their
/// commonest sense about things (the first such form's on a tie); `None` when WordNet knows none.
fn object_file(wn: &WordNet, lex: &Lexicon, o: ObjectId) -> Option<u8> {
    let files: Vec<u8> = lex
        .spoken(o)
        .iter()
        .filter_map(|w| first_thing_file(wn, w))
        .collect();
    let count = |f: u8| files.iter().filter(|&&g| g == f).count();
    files
        .iter()
        .copied()
        .fold(None, |best: Option<u8>, f| match best {
            Some(b) if count(b) >= count(f) => Some(b),
            _ => Some(f),
        })
}

/// Whether the synset at `offset`, where a kind reading found a word of object `o`, is of the kind
/// of thing `o` is (true when WordNet cannot tell).
pub(crate) fn meant(wn: &WordNet, lex: &Lexicon, o: ObjectId, offset: u32) -> bool {
    let Some(s) = wn.synset(PartOfSpeech::Noun, offset) else {
        return true;
    };
    object_file(wn, lex, o).is_none_or(|f| f == s.lexicographer_file)
}

#[cfg(test)]
mod tests {
    use crate::interpreter::Parser;
    use crate::test_support::{parser, wordnet};

    /// The goal, or the question's options.
    fn answer(p: &Parser, text: &str) -> Result<String, Vec<String>> {
        let parse = p.parse(text);
        match (parse.clarification, parse.goal_text) {
            (None, Some(g)) => Ok(g),
            (Some(c), _) => Err(c.options),
            (None, None) => Err(vec![]),
        }
    }

    #[test]
    fn a_remote_sense_asks_with_the_candidate_first() {
        if !wordnet() {
            return;
        }
        let home = parser("virtualhome");
        // soda (sodium carbonate) is a salt, but not the shaker's salt.
        let a = answer(&home, "Put a soda on the kitchen table.");
        assert!(a.is_err(), "{a:?}");
        let small = parser("robothow_small");
        // a schnitzel is a dish of food, not the crockery.
        let a = answer(&small, "Can you grab the schnitzels?");
        assert!(a.is_err(), "{a:?}");
        let a = answer(&small, "Put the goulash on the kitchen table.");
        assert!(a.is_err(), "{a:?}");
    }

    #[test]
    fn a_kind_in_the_words_sense_is_read() {
        if !wordnet() {
            return;
        }
        let cafe = parser("cafe");
        assert_eq!(
            answer(&cafe, "A cappuccino at table 2, please."),
            Ok("On(Coffee,Table2)".into())
        );
        let small = parser("robothow_small");
        assert_eq!(
            answer(&small, "Put the steak in the fridge."),
            Ok("IsIn(cutlets,fridge)".into())
        );
    }
}
