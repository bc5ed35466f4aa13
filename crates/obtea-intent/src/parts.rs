//! Parts of things the scenario names whole: "the chicken breast" is (some of) the chicken,
//! "the TV screen" the TV; "put it in the fridge and shut the door": the fridge's door. WordNet
//! files a part noun with the wholes it is a part of (`#p`, part holonyms: a breast of a
//! chicken, a handle of a cup); the scenario has objects, not their parts, so a part noun the
//! lexicon lacks stands for the object it belongs to —
//! - right after a name of one object ("chicken breast"): that object;
//! - after a verb and "the", the object named last before it in the instruction when the verb
//!   takes it ("… in the fridge and shut the door": shutting takes the fridge), whose part it
//!   is most likely to be; a part after a preposition ("on the floor") is a place of its own.
//!
//! The reading is a candidate like any other of [`crate::knowledge`]: kept only when the parse
//! with it is complete, so a part whose object does not take the verb ("shut the door" after
//! "the wine" alone) still asks.

use crate::kinds::THING_FILES;
use crate::lexicon::{Lexicon, Sense};
use crate::wordnet::{PartOfSpeech, Relation, WordNet};
use crate::words::key;
use obtea_scenario::ObjectId;

/// Whether `noun` (or its base form) has a sense about things that WordNet files as a part of
/// some whole.
pub(crate) fn is_part_noun(wn: &WordNet, noun: &str) -> bool {
    wn.base_forms(PartOfSpeech::Noun, noun).iter().any(|b| {
        wn.senses(PartOfSpeech::Noun, b)
            .into_iter()
            .filter_map(|s| wn.synset(PartOfSpeech::Noun, s))
            .any(|s| {
                THING_FILES.contains(&s.lexicographer_file)
                    && s.pointers.iter().any(|p| p.relation == Relation::PartOf)
            })
    })
}

/// The one object the lexicon form starting at `keys[0]` names, and how many keys it has.
fn one_object_at(lex: &Lexicon, keys: &[String]) -> Option<(ObjectId, usize)> {
    lex.longest(keys).into_iter().find_map(|f| match &f.sense {
        Sense::Objects { ids, .. } if ids.len() == 1 => Some((ids[0], f.keys.len())),
        _ => None,
    })
}

/// The object whose part the word at `i` names, and whether it was named right before it.
pub(crate) fn whole_of_part(
    wn: &WordNet,
    lex: &Lexicon,
    raws: &[&str],
    i: usize,
) -> Option<(ObjectId, bool)> {
    if !is_part_noun(wn, raws[i]) {
        return None;
    }
    let keys: Vec<String> = raws.iter().map(|w| key(w)).collect();
    // The names before the word, by where they end.
    let mut last: Option<(ObjectId, usize)> = None;
    let mut j = 0;
    while j < i {
        match one_object_at(lex, &keys[j..i]) {
            Some((o, n)) => {
                last = Some((o, j + n));
                j += n;
            }
            None => j += 1,
        }
    }
    let (o, end) = last?;
    if end == i {
        return Some((o, true));
    }
    let the = i > 0 && raws[i - 1] == "the";
    (the && verb_takes(lex, &keys[..i - 1], o)).then_some((o, false))
}

/// Whether `keys` end with the cue words of a pattern that opens with them and whose first
/// slot takes `o` ("shut {x}" takes the fridge): the part is that slot's, so its whole's.
fn verb_takes(lex: &Lexicon, keys: &[String], o: ObjectId) -> bool {
    (1..=keys.len().min(3)).any(|n| {
        let from = keys.len() - n;
        lex.longest(&keys[from..]).into_iter().any(|f| {
            let Sense::Cue(v) = &f.sense else {
                return false;
            };
            f.keys.len() == n
                && v.iter().any(|&(p, _, first)| {
                    !first
                        && lex.phrases[p]
                            .slot_objects
                            .first()
                            .is_some_and(|s| s.contains(&o))
                })
        })
    })
}

#[cfg(test)]
mod tests {
    use crate::test_support::{goal, parser, wordnet};

    #[test]
    fn a_part_stands_for_its_whole() {
        if !wordnet() {
            return;
        }
        let home = parser("virtualhome");
        assert_eq!(
            goal(&home, "Put the chicken breast in the fridge.").as_deref(),
            Some("IsIn(chicken,fridge)")
        );
        let small = parser("robothow_small");
        assert_eq!(
            goal(
                &small,
                "Could you put the wine in the fridge and shut the door afterwards?"
            )
            .as_deref(),
            Some("IsIn(wine,fridge) & IsClose(fridge)")
        );
    }

    #[test]
    fn a_part_of_nothing_named_asks() {
        if !wordnet() {
            return;
        }
        let small = parser("robothow_small");
        assert_eq!(goal(&small, "Shut the door."), None);
        // A part after a preposition is a place of its own, not the pillow's.
        let home = parser("virtualhome");
        assert_eq!(
            goal(
                &home,
                "The pillow fell on the floor, put it back on the bed."
            ),
            None
        );
    }
}
