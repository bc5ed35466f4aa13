//! Adjuncts of instrument: "scrub the plate with the rag", "wipe the table using the cloth". The
//! mention after "with" or "using", when the clause already named what the verb acts on, says what
//! the action is done with, not a second object of it: it is marked like a mention after a
//! preposition, so that a slot already filled does not take it ([`crate::resolve`] leaves a place
//! after a filled slot unused, as it does for "under the tap").

use crate::items::{It, Item};
use crate::lexicon::Lexicon;
use crate::vocab::Function;

/// Words that introduce the instrument of an action.
const INSTRUMENT_WORDS: &[&str] = &["with", "using"];

/// Marks as located each mention right after an instrument word (determiners and unknown
/// modifiers between) that follows a verb cue acting on one thing and a mention or pronoun of the
/// same clause.
pub(crate) fn instrument_adjuncts(lex: &Lexicon, items: &mut [Item]) {
    for k in 0..items.len() {
        if !INSTRUMENT_WORDS.contains(&items[k].text.to_lowercase().as_str())
            || !matches!(
                items[k].it,
                It::Func(Function::Filler | Function::Prep) | It::Unknown { .. }
            )
        {
            continue;
        }
        let clause: Vec<&Item> = items[..k]
            .iter()
            .rev()
            .take_while(|x| {
                !matches!(
                    x.it,
                    It::Stop | It::Comma | It::Func(Function::And | Function::Then | Function::Or)
                )
            })
            .collect();
        // What a verb of the clause acts on was named: "scrub the plate with …", not "a coffee
        // with milk".
        // Only of a verb that acts on one thing: with a verb that takes a thing somewhere
        // ("bring a coffee with the chips to table 2") "with" brings that along too.
        let verb = clause.iter().find_map(|x| match &x.it {
            It::Cue(senses) => Some(senses),
            _ => None,
        });
        let acts_on_one = verb.is_some_and(|senses| {
            senses
                .iter()
                .all(|&(p, _, _)| lex.phrases[p].slot_objects.len() == 1)
        });
        let named_before = acts_on_one
            && clause
                .iter()
                .any(|x| matches!(x.it, It::Mention { .. } | It::Func(Function::Pronoun)));
        if !named_before {
            continue;
        }
        let mut j = k + 1;
        while matches!(
            items.get(j).map(|x| &x.it),
            Some(It::Func(Function::Det) | It::Unknown { .. })
        ) {
            j += 1;
        }
        if let Some(It::Mention { located, .. }) = items.get_mut(j).map(|x| &mut x.it) {
            *located = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::test_support::{goal, parser};

    #[test]
    fn an_instrument_is_no_second_object() {
        let home = parser("robothow_small");
        let g = goal(&home, "Give the plate a good scrub with the rag.");
        assert_eq!(g.as_deref(), Some("IsClean(plate)"));
        let g = goal(&home, "Wipe down the kitchen table using the towel.");
        assert_eq!(g.as_deref(), Some("IsClean(kitchentable)"));
        let cafe = parser("cafe");
        let g = goal(&cafe, "Please mop the floor with the mop bucket.");
        assert_eq!(g.as_deref(), Some("IsClean(Floor)"));
    }

    #[test]
    fn an_adjunct_place_is_not_an_object_either() {
        // "give" is the light verb here; knowledge does not read it again as "hold".
        let home = parser("robothow_small");
        let g = goal(&home, "Give the rag a rinse under the tap.");
        assert_eq!(g.as_deref(), Some("IsClean(rag)"));
        let g = goal(&home, "Give the knife a quick wash under the faucet.");
        assert_eq!(g.as_deref(), Some("IsClean(kitchenknife)"));
    }

    #[test]
    fn with_still_joins_what_is_brought_together() {
        let cafe = parser("cafe");
        let g = goal(&cafe, "Bring a coffee with the chips to table 2.");
        assert_eq!(g.as_deref(), Some("On(Coffee,Table2) & On(Chips,Table2)"));
        let home = parser("robothow_small");
        let g = goal(&home, "Put the apple in the fridge.");
        assert_eq!(g.as_deref(), Some("IsIn(apple,fridge)"));
    }
}
