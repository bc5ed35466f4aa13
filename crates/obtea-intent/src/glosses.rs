//! Idioms a dictionary defines a cue verb with: "pull the plug on the microwave" is to unplug
//! it (WordNet: unplug, "pull the plug of (electrical appliances)"). Where a request opens with
//! words the lexicon does not know, and a verb of the lexicon's patterns ("unplug {x}") has a
//! WordNet sense whose definition begins with those words (at least three), the words are read
//! as that verb; a preposition right after them stands where the definition has one ("on" for
//! "of"). One sense only: two senses so defined ask as before.

use crate::lexicon::Lexicon;
use crate::vocab::{function_at, Function};
use crate::wordnet::{PartOfSpeech, WordNet};

/// The fewest words of a definition said to read them as its verb.
const MIN_WORDS: usize = 3;

/// The definition of a gloss (before its examples), its words lower case.
fn definition(gloss: &str) -> Vec<String> {
    gloss
        .split([';', '"'])
        .next()
        .unwrap_or("")
        .split(|c: char| !c.is_ascii_alphabetic())
        .filter(|w| !w.is_empty())
        .map(str::to_lowercase)
        .collect()
}

/// The verb whose definition the words from `i` say, and how many words they are.
pub(crate) fn defined_verb(
    wn: &WordNet,
    lex: &Lexicon,
    raws: &[&str],
    i: usize,
) -> Option<(String, usize, String)> {
    // Per synset (its verbs say one thing: "unplug", "disconnect"), the first verb.
    let mut found: Vec<(u32, (String, usize, String))> = Vec::new();
    for v in lex.known_words.opening_verbs() {
        for (o, s) in wn
            .senses(PartOfSpeech::Verb, v)
            .into_iter()
            .filter_map(|o| Some((o, wn.synset(PartOfSpeech::Verb, o)?)))
        {
            let def = definition(&s.gloss);
            let n = def
                .iter()
                .zip(&raws[i..])
                .take_while(|(d, r)| d.as_str() == **r)
                .count();
            if n < MIN_WORDS {
                continue;
            }
            // "pull the plug on": a preposition said where the definition has one.
            // ("of", a preposition the vocabulary counts as a filler).
            let prep =
                |w: &str| w == "of" || matches!(function_at(&[w]), Some((Function::Prep, 1)));
            let more = usize::from(
                def.get(n).is_some_and(|d| prep(d)) && raws.get(i + n).is_some_and(|r| prep(r)),
            );
            if !found.iter().any(|f| f.0 == o) {
                found.push((o, (v.clone(), n + more, def[..n].join(" "))));
            }
        }
    }
    match found.as_slice() {
        [(_, one)] => Some(one.clone()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use crate::test_support::{goal, parser, wordnet};

    #[test]
    fn an_idiom_a_verb_is_defined_with_is_that_verb() {
        if !wordnet() {
            return;
        }
        let small = parser("robothow_small");
        assert_eq!(
            goal(&small, "Pull the plug on the microwave.").as_deref(),
            Some("IsUnplugged(microwave)")
        );
        // Two words of a definition are no idiom: "pull the" is no unplugging.
        let p = small.parse("Pull the microwave.");
        assert!(!p
            .readings
            .iter()
            .any(|r| r.read_as == "unplug" || r.read_as == "disconnect"));
    }
}
