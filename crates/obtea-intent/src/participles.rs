//! Participle requests: "we need coffee made and the chips taken over to the second bar", "the
//! cutlets put in the fridge". A past participle right after a mention, whose verb has a pattern
//! with two slots ("take {x} to {y}") and whose preposition follows in the clause, is that
//! request said in the passive: the cue of the pattern, written after its first slot. The
//! lexicon derives passives of one-slot verbs itself ("{x} wiped"); for two-slot ones the
//! participle's verb is found through WordNet's verb forms ("taken" → take), so without WordNet
//! the word stays unknown, as before.

use crate::items::{It, Item};
use crate::lexicon::{CueSense, Lexicon, Sense};
use crate::vocab::{is_participle, Function};
use crate::wordnet::PartOfSpeech;
use crate::words::key;

/// Makes each unknown past participle right after a mention the cue of its verb's two-slot
/// patterns whose words after the first slot come next in the clause.
pub(crate) fn participle_requests(lex: &Lexicon, items: &mut [Item]) {
    for k in 1..items.len() {
        let word = items[k].text.to_lowercase();
        if !matches!(items[k].it, It::Unknown { .. })
            || !matches!(items[k - 1].it, It::Mention { .. })
            || !is_participle(&word)
        {
            continue;
        }
        // The words after it in its clause, up to the next mention.
        let next: Vec<String> = items[k + 1..]
            .iter()
            .take_while(|x| {
                matches!(
                    x.it,
                    It::Func(Function::Prep | Function::Filler | Function::Det) | It::Cue(_)
                )
            })
            .map(|x| key(&x.text))
            .collect();
        if next.is_empty() {
            continue;
        }
        let Some(wn) = crate::knowledge::resources().wordnet.as_ref() else {
            return;
        };
        let mut senses: Vec<CueSense> = Vec::new();
        for base in wn.base_forms(PartOfSpeech::Verb, &word) {
            let keys = [key(&base)];
            for f in lex.longest(&keys) {
                let Sense::Cue(v) = &f.sense else { continue };
                if f.keys.len() != 1 {
                    continue;
                }
                for &(p, pat, first) in v {
                    let ph = &lex.phrases[p];
                    let two = ph.slot_objects.len() == 2 && ph.open_after[pat] && !first;
                    let said = !ph.trailing[pat].is_empty()
                        && ph.trailing[pat].iter().all(|w| next.contains(w));
                    if two && said && !senses.contains(&(p, pat, true)) {
                        senses.push((p, pat, true));
                    }
                }
            }
        }
        if !senses.is_empty() {
            items[k].it = It::Cue(senses);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::test_support::{goal, parser, wordnet};

    #[test]
    fn a_participle_phrase_is_a_request_of_its_own() {
        if !wordnet() {
            return;
        }
        let cafe = parser("cafe");
        let g = goal(
            &cafe,
            "We need a dessert made and the yogurt taken over to table 3.",
        );
        assert_eq!(g.as_deref(), Some("Exists(Dessert) & On(Yogurt,Table3)"));
        let g = goal(&cafe, "Coffee made, and the water given to table 1.");
        assert_eq!(g.as_deref(), Some("Exists(Coffee) & On(Water,Table1)"));
        let home = parser("virtualhome");
        let g = goal(&home, "I'd like the cutlets thrown into the garbage can.");
        assert!(g.is_some_and(|g| g.contains("IsIn(cutlets,garbagecan)")));
    }
}
