//! Compound nouns and name parts that name another thing than the object whose word they
//! share: a "hot chocolate" is a drink, not the café's chocolate bar; the "oven" is not the
//! "microwave oven" (WordNet files the microwave oven as a kitchen appliance, not as an oven),
//! while the "table" is the kitchen table (a kitchen table is a kind of table) and the "pan"
//! the frying pan.
//!
//! The senses of an object are those of its multi-word spoken names WordNet knows ("chocolate
//! bar", "microwave oven") with the senses of its one-word names related to them ("chocolate"
//! the food, not the drink), or, when no name pins the sense so, every sense of every name. A
//! word or compound said names the object when one of its senses is one of those, a kind they
//! belong to or a kind of them, within [`MAX_COMPOUND_STEPS`] hypernym steps. A name part said
//! alone is judged only as the head of a multi-word name WordNet knows: otherwise it names the
//! object as before ("hall" of "hall light").
//!
//! A compound that names none of the objects its words name is joined into one word, unknown
//! to the lexicon: in an object's place it asks, never a guess.

use crate::lexicon::{Lexicon, Sense};
use crate::wordnet::{PartOfSpeech, Relation, WordNet};
use crate::words::{key, Token};
use obtea_scenario::ObjectId;
use std::collections::HashSet;

/// How many hypernym steps may separate a compound from the object it names ("orange juice"
/// → fruit juice → juice).
pub(crate) const MAX_COMPOUND_STEPS: usize = 3;

/// The noun senses of `phrase` (words separated by spaces), by its base forms.
fn noun_senses(wn: &WordNet, phrase: &str) -> Vec<u32> {
    wn.base_forms(PartOfSpeech::Noun, phrase)
        .iter()
        .flat_map(|b| wn.senses(PartOfSpeech::Noun, b))
        .collect()
}

/// The senses of `o`'s names: those of its multi-word names WordNet knows ("chocolate bar"),
/// with the senses of its one-word names related to them ("chocolate" the food, not the
/// drink); when none is related (the "wine bottle" is no wine), every sense of every name.
fn object_senses(wn: &WordNet, lex: &Lexicon, o: ObjectId) -> Vec<u32> {
    let (multi, single): (Vec<&String>, Vec<&String>) =
        lex.spoken(o).iter().partition(|s| s.contains(' '));
    let multi: Vec<u32> = multi.iter().flat_map(|s| noun_senses(wn, s)).collect();
    let single: Vec<u32> = single.iter().flat_map(|s| noun_senses(wn, s)).collect();
    let up_multi = with_kinds(wn, &multi, MAX_COMPOUND_STEPS);
    let pinned: Vec<u32> = single
        .iter()
        .copied()
        .filter(|&s| {
            up_multi.contains(&s) || {
                let up = with_kinds(wn, &[s], MAX_COMPOUND_STEPS);
                multi.iter().any(|m| up.contains(m))
            }
        })
        .collect();
    if pinned.is_empty() {
        [single, multi].concat()
    } else {
        [pinned, multi].concat()
    }
}

/// The synsets `from` and the kinds they belong to, up to `steps` hypernym steps.
fn with_kinds(wn: &WordNet, from: &[u32], steps: usize) -> HashSet<u32> {
    let mut seen: HashSet<u32> = from.iter().copied().collect();
    let mut frontier: Vec<u32> = from.to_vec();
    for _ in 0..steps {
        let mut next = Vec::new();
        for off in frontier {
            let Some(s) = wn.synset(PartOfSpeech::Noun, off) else {
                continue;
            };
            for p in s
                .pointers
                .iter()
                .filter(|p| p.relation == Relation::Hypernym)
            {
                if seen.insert(p.target.1) {
                    next.push(p.target.1);
                }
            }
        }
        frontier = next;
    }
    seen
}

/// Whether some synset of `a` is one of `b`, a kind of one or one of its kinds.
fn related(wn: &WordNet, a: &[u32], b: &[u32]) -> bool {
    let up_a = with_kinds(wn, a, MAX_COMPOUND_STEPS);
    let up_b = with_kinds(wn, b, MAX_COMPOUND_STEPS);
    b.iter().any(|s| up_a.contains(s)) || a.iter().any(|s| up_b.contains(s))
}

/// Whether `said` (one word or a compound, spaces between words) names another thing than
/// `o`, by WordNet: none of its senses is related to `o`'s ([`object_senses`]). A word said
/// alone (`part`: a word of one of `o`'s names) is judged only when it is the head of a
/// multi-word name WordNet knows ("oven" of "microwave oven"): otherwise the name part names
/// `o` as before ("hall" of "hall light", "window" of "window seat"). False when WordNet does not know `said`.
pub(crate) fn names_other_thing(
    wn: &WordNet,
    lex: &Lexicon,
    o: ObjectId,
    said: &str,
    part: bool,
) -> bool {
    // A part said alone is judged as the head of a compound name WordNet knows ("oven" of
    // "microwave oven"); "window" of "window seat" or "table by the window" is not one.
    let head_of_known = || {
        lex.spoken(o).iter().any(|s| {
            s.contains(' ') && s.rsplit(' ').next() == Some(said) && !noun_senses(wn, s).is_empty()
        })
    };
    if part && !head_of_known() {
        return false;
    }
    // Only a thing names another thing: "chicken breast" the deformity of the chest is none.
    let said_senses: Vec<u32> = noun_senses(wn, said)
        .into_iter()
        .filter(|&s| {
            wn.synset(PartOfSpeech::Noun, s)
                .is_some_and(|s| crate::kinds::THING_FILES.contains(&s.lexicographer_file))
        })
        .collect();
    if said_senses.is_empty() {
        return false;
    }
    let all = lex.object_senses.get_or_init(|| {
        (0..lex.spoken.len() as ObjectId)
            .map(|o| object_senses(wn, lex, o))
            .collect()
    });
    let own = &all[o as usize];
    if own.is_empty() {
        return false;
    }
    !related(wn, &said_senses, own)
}

/// The tokens with the pieces of one written word split at its capitals joined again ("MacBook",
/// "mac" and "book": one word the lexicon does not know), unless the lexicon reads them as one
/// of its forms ("VacuumCup", "NFCJuice"): an unknown capitalised word before a known noun is
/// no reason to read the noun inside it.
pub(crate) fn join_split_words(lex: &Lexicon, text: &str, tokens: Vec<Token>) -> Vec<Token> {
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let mut out: Vec<Token> = Vec::with_capacity(tokens.len());
    let mut i = 0;
    while i < tokens.len() {
        // The tokenizer gives the pieces of one written word that word's span.
        let mut j = i + 1;
        while j < tokens.len() && tokens[j].span == tokens[i].span {
            j += 1;
        }
        let joined: String = tokens[i..j].iter().map(|t| t.text.as_str()).collect();
        // Only letters split at capitals: no contraction ("do not" of "don't").
        let split = j - i > 1
            && joined.chars().all(|c| c.is_ascii_alphabetic())
            && text
                .get(tokens[i].span.clone())
                .is_some_and(|w| w.eq_ignore_ascii_case(&joined));
        let read_whole = lex
            .longest(&keys[i..j])
            .iter()
            .any(|f| f.keys.len() >= j - i);
        if split && !read_whole && lex.longest(&keys[i..i + 1]).is_empty() {
            out.push(Token {
                text: joined,
                span: tokens[i].span.clone(),
            });
        } else {
            out.extend(tokens[i..j].iter().cloned());
        }
        i = j;
    }
    out
}

/// The tokens with every two-word compound noun WordNet knows that names none of the objects
/// its words name joined into one word ("hot chocolate"), which the lexicon does not know.
pub(crate) fn join_other_compounds(wn: &WordNet, lex: &Lexicon, tokens: Vec<Token>) -> Vec<Token> {
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let objects_at = |i: usize| -> Option<Vec<ObjectId>> {
        lex.longest(&keys[i..]).iter().find_map(|f| match &f.sense {
            Sense::Objects { ids, .. } if f.keys.len() == 1 => Some(ids.clone()),
            _ => None,
        })
    };
    let mut out: Vec<Token> = Vec::with_capacity(tokens.len());
    let mut i = 0;
    while i < tokens.len() {
        let pair = i + 1 < tokens.len() && !tokens[i].is_punct() && !tokens[i + 1].is_punct();
        // The lexicon's own forms ("soft drink") and a number after a word ("table 2") stay.
        let covered = pair && lex.longest(&keys[i..]).iter().any(|f| f.keys.len() > 1);
        if pair && !covered {
            let said = format!("{} {}", tokens[i].text, tokens[i + 1].text);
            let named: Vec<Vec<ObjectId>> = [i, i + 1].into_iter().filter_map(objects_at).collect();
            let other = !named.is_empty()
                && named
                    .iter()
                    .flatten()
                    .all(|&o| names_other_thing(wn, lex, o, &said, false));
            if other {
                out.push(Token {
                    text: said,
                    span: tokens[i].span.start..tokens[i + 1].span.end,
                });
                i += 2;
                continue;
            }
        }
        out.push(tokens[i].clone());
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::words::tokenize;
    use obtea_scenario::Scenario;

    fn scenario(name: &str) -> (&'static Scenario, Lexicon) {
        let p = crate::test_support::parser(name);
        (p.scenario, p.lexicon)
    }

    fn wordnet() -> &'static WordNet {
        crate::test_support::installed_wordnet()
    }

    fn joined(lex: &Lexicon, text: &str) -> Vec<String> {
        join_other_compounds(wordnet(), lex, tokenize(text))
            .into_iter()
            .map(|t| t.text)
            .collect()
    }

    fn object(sc: &Scenario, name: &str) -> ObjectId {
        sc.objects.iter().position(|o| o.name == name).expect(name) as ObjectId
    }

    #[test]
    fn a_compound_of_another_kind_is_one_unknown_word() {
        let (_, lex) = scenario("cafe");
        // Cocoa, a drink, is no chocolate bar; a coffee cup is no coffee.
        assert!(joined(&lex, "a mug of hot chocolate please").contains(&"hot chocolate".into()));
        assert!(joined(&lex, "wash the coffee cups").contains(&"coffee cups".into()));
        // Iced coffee is coffee; the lexicon's own "soft drink" and "table 2" stay as said.
        assert!(!joined(&lex, "an iced coffee").contains(&"iced coffee".into()));
        assert_eq!(joined(&lex, "a soft drink to table 2").len(), 6);
    }

    #[test]
    fn a_word_split_at_its_capitals_is_one_unless_the_lexicon_reads_it() {
        let (_, lex) = scenario("virtualhome");
        let words = |text: &str| -> Vec<String> {
            join_split_words(&lex, text, tokenize(text))
                .into_iter()
                .map(|t| t.text)
                .collect()
        };
        assert!(words("Power down my MacBook.").contains(&"macbook".into()));
        let (_, cafe) = scenario("cafe");
        let split = join_split_words(&cafe, "a VacuumCup", tokenize("a VacuumCup"));
        assert_eq!(split.len(), 3);
    }

    #[test]
    fn a_name_part_names_the_object_only_when_wordnet_files_it_so() {
        let (sc, lex) = scenario("robothow_small");
        let wn = wordnet();
        // A microwave oven is a kitchen appliance, not an oven; a kitchen table is a table.
        assert!(names_other_thing(
            wn,
            &lex,
            object(sc, "microwave"),
            "oven",
            true
        ));
        assert!(!names_other_thing(
            wn,
            &lex,
            object(sc, "kitchentable"),
            "table",
            true
        ));
        // No compound name of the cutlets is in WordNet: a name part keeps naming them.
        assert!(!names_other_thing(
            wn,
            &lex,
            object(sc, "cutlets"),
            "meat",
            true
        ));
    }
}
