//! The last rule family of the scan: marks on items (located mentions, measures), names spelled
//! like verbs, words that ask nothing (time gerunds, "get" after "be"), and unknown words
//! classified by their position.

use crate::items::{mention_follows, It, Item};
use crate::vocab::{function_at, Function};

/// A mention right after a preposition (determiners and unknown modifiers between) names a
/// place or container.
pub(crate) fn mark_located(items: &mut [Item]) {
    let mut after_prep = false;
    for x in items.iter_mut() {
        // A cue that is a bare preposition ("{x} on {y}") locates what follows like one.
        let prep_cue = matches!(x.it, It::Cue(_))
            && function_at(&[x.text.as_str()]) == Some((Function::Prep, 1));
        match &mut x.it {
            It::Func(Function::Prep | Function::OutOf) => after_prep = true,
            It::Cue(_) if prep_cue => after_prep = true,
            It::Func(Function::Det) | It::Unknown { .. } | It::Ignored => {}
            It::Mention { located, .. } => {
                *located = after_prep;
                after_prep = false;
            }
            _ => after_prep = false,
        }
    }
}

/// "a cup of coffee", "a glass of water": a mention followed by `of` and another mention is a
/// measure of the second; it is dropped. Unknown measure words ("a bag of") are fillers.
/// A name before `of` and an unknown word ("a cup of tea") is the measure or container of
/// what is asked for, which the scenario lacks: the name is dropped and `of` stands as a
/// determiner, so the unknown word is where the object goes and is asked about; so is an
/// unknown word before `of` and a word no English noun ("a glass of OJ").
pub(crate) fn mark_measures(items: &mut [Item]) {
    for k in 0..items.len().saturating_sub(2) {
        let of = items[k + 1].text == "of";
        let next_is_mention = mention_follows(items, k + 1);
        if of && next_is_mention && matches!(items[k].it, It::Mention { .. } | It::Unknown { .. }) {
            items[k].it = It::Ignored;
        }
        let unknown_head = matches!(items[k + 2].it, It::Unknown { .. })
            && !matches!(
                items.get(k + 3).map(|x| &x.it),
                Some(It::Unknown { .. } | It::Mention { .. })
            );
        // The measure word may be one the lexicon lacks too ("a glass of OJ"): when what it
        // holds is no English noun (an abbreviation, a brand), the container's word says
        // nothing of which thing it is (not the water a name part "glass" may give); the word
        // after `of` is asked about. An English noun ("a bottle of red") is left to the name
        // parts and to knowledge.
        let unknown_measure = matches!(items[k].it, It::Unknown { .. })
            && !crate::knowledge::may_be_noun(&items[k + 2].text);
        if of && unknown_head && (matches!(items[k].it, It::Mention { .. }) || unknown_measure) {
            items[k].it = It::Ignored;
            items[k + 1].it = It::Func(Function::Det);
        }
    }
}

/// A one-word name that opens a clause and is followed by a determiner or a pronoun stands
/// where a verb does ("Pop a dessert over to table 6", "Water the plants", "… and pop it on
/// table 1"): it is an unknown word there (so
/// an action, if anything), not the object it spells. Numbered names ("Table 2 a coffee") and
/// names of several words are left as they are.
pub(crate) fn verbs_spelled_like_names(items: &mut [Item]) {
    for k in 0..items.len() {
        let one_word = matches!(
            &items[k].it,
            It::Mention {
                numbered: None,
                located: false,
                ..
            }
        ) && !items[k].text.contains(' ');
        if !one_word
            || !matches!(
                items.get(k + 1).map(|x| &x.it),
                Some(It::Func(Function::Det | Function::Pronoun))
            )
        {
            continue;
        }
        let before = items[..k]
            .iter()
            .rev()
            .find(|x| !matches!(x.it, It::Func(Function::Filler) | It::Ignored));
        let opens = matches!(
            before.map(|x| &x.it),
            None | Some(It::Stop | It::Comma | It::Func(Function::Then | Function::And))
        );
        if opens {
            items[k].it = It::Unknown {
                object: false,
                action: true,
            };
        }
    }
}

/// "wipe the chairs before opening", "after closing": a gerund with no object after a word
/// of time says when, not what (opening time, not the curtain). With an object ("before
/// opening the curtain") it is a request like any other.
pub(crate) fn time_gerunds_ignored(items: &mut [Item]) {
    for k in 1..items.len() {
        let when = matches!(
            items[k - 1].text.as_str(),
            "before" | "after" | "until" | "till"
        );
        let gerund = matches!(items[k].it, It::Cue(_))
            && !items[k].text.contains(' ')
            && items[k].text.ends_with("ing");
        let bare = matches!(
            items.get(k + 1).map(|x| &x.it),
            None | Some(
                It::Stop | It::Comma | It::Func(Function::And | Function::Or | Function::Then)
            )
        );
        if when && gerund && bare {
            items[k].it = It::Ignored;
            items[k - 1].it = It::Ignored;
        }
    }
}

/// "Before bed, put the clock on the nightstand", "after lunch, …": a name right after a word
/// of time, ending its clause, says when, not what (bedtime, not the bed). "before the bed"
/// inside a request ("put it before the bed") is left alone: only a clause of its own.
pub(crate) fn time_mentions_ignored(items: &mut [Item]) {
    for k in 1..items.len() {
        let when = matches!(
            items[k - 1].text.to_lowercase().as_str(),
            "before" | "after" | "until" | "till" | "during"
        );
        let opens = k < 2 || matches!(items[k - 2].it, It::Stop | It::Comma);
        let ends = matches!(items.get(k + 1).map(|x| &x.it), Some(It::Comma));
        if when && opens && ends && matches!(items[k].it, It::Mention { .. }) {
            items[k].it = It::Ignored;
            items[k - 1].it = It::Ignored;
        }
    }
}

/// "it's getting warm", "the coffee is getting cold": "get" after a form of "be" links a
/// description; it is not the request "get {x}". The word after it describes, asks nothing.
pub(crate) fn copula_get_ignored(items: &mut [Item]) {
    for k in 1..items.len() {
        let prev = items[k - 1].text.as_str();
        let be = matches!(prev, "is" | "are" | "am" | "was" | "were" | "be")
            || prev.ends_with(" is")
            || prev.ends_with(" are");
        if be && matches!(items[k].it, It::Cue(_)) && items[k].text == "getting" {
            items[k].it = It::Ignored;
            if let Some(x) = items.get_mut(k + 1) {
                if matches!(x.it, It::Unknown { .. }) {
                    x.it = It::Ignored;
                }
            }
        }
    }
}

/// Unknown words in a noun position (the head after a determiner, a quantity "one", or a cue;
/// or the thing of a verbless delivery, "<x> to table 2") may name something the scenario
/// lacks; unknown words before a determiner or pronoun may be an action the lexicon lacks.
pub(crate) fn classify_unknowns(items: &mut [Item]) {
    let n = items.len();
    for k in 0..n {
        if !matches!(items[k].it, It::Unknown { .. }) {
            continue;
        }
        let mut j = k;
        while j > 0 && matches!(items[j - 1].it, It::Unknown { .. }) {
            j -= 1;
        }
        // "one" right before a noun counts it ("one tiramisu"); elsewhere it stands for a
        // mention ("bring me one").
        let quantity = |x: &Item| matches!(x.it, It::Func(Function::Pronoun)) && x.text == "one";
        let opener = j > 0
            && (matches!(items[j - 1].it, It::Func(Function::Det) | It::Cue(_))
                || quantity(&items[j - 1]));
        let opener = opener || verbless_delivery(items, j, k);
        // A modifier set aside ("cereal" of "the dirty cereal bowl") does not end the phrase.
        let next = items[k + 1..]
            .iter()
            .find(|x| !matches!(x.it, It::Ignored))
            .map(|x| &x.it);
        let head = !matches!(
            next,
            Some(It::Unknown { .. } | It::Mention { .. } | It::Cue(_))
        );
        let action = matches!(next, Some(It::Func(Function::Det | Function::Pronoun)))
            && !(j > 0 && matches!(items[j - 1].it, It::Func(Function::Det)));
        items[k].it = It::Unknown {
            object: opener && head,
            action,
        };
    }
}

/// The unknown words `j..=k` open their clause (after its determiners or a quantity), no
/// request verb is in that clause (one in the next, "espresso for table 3, then mop the
/// floor", is another request's), and "to"/"for" and a mention follow: a request said without its
/// verb, as on a menu or an order pad ("one tiramisu to table 3", "OJ for table two"), whose
/// thing the unknown words name. A word that English also uses as a verb ("hurry to table
/// 2") may be that missing verb, so it stays where it was.
fn verbless_delivery(items: &[Item], j: usize, k: usize) -> bool {
    let mut start = j;
    while start > 0
        && matches!(
            items[start - 1].it,
            It::Func(Function::Det | Function::Pronoun)
        )
    {
        start -= 1;
    }
    let opens = start == 0 || matches!(items[start - 1].it, It::Stop | It::Comma);
    let to = items
        .get(k + 1)
        .is_some_and(|x| x.text == "to" || x.text == "for");
    let place = matches!(items.get(k + 2).map(|x| &x.it), Some(It::Mention { .. }));
    // Its clause ends at a comma or connective: a request after it ("…, then mop the floor")
    // has a verb of its own.
    let clause_end = items[k..]
        .iter()
        .position(crate::scope::ends_clause)
        .map_or(items.len(), |p| k + p);
    let no_cue = !items[start..clause_end]
        .iter()
        .any(|x| matches!(x.it, It::Cue(_)));
    opens
        && to
        && place
        && no_cue
        && !(j..=k).any(|i| crate::knowledge::may_be_verb(&items[i].text))
}

/// "the cereal bowl", "a soup bowl": two mentions side by side that English joins into one
/// noun (WordNet has the compound) name one thing, the second; the first only says which kind
/// (it is not a second thing to move). Without WordNet, or for a pair that is no compound
/// ("coffee milk" said without its "and"), both stay.
pub(crate) fn compound_nouns(items: &mut [Item]) {
    for k in 0..items.len().saturating_sub(1) {
        let pair = matches!(items[k].it, It::Mention { numbered: None, .. })
            && matches!(items[k + 1].it, It::Mention { .. });
        if pair && crate::knowledge::is_compound_noun(&items[k].text, &items[k + 1].text) {
            items[k].it = It::Ignored;
        }
    }
}
