//! Kinds of clause that ask for nothing by themselves: a sentence stating its subject's state
//! ("The microwave is still open."), a subject a verb the lexicon lacks describes ("the laundry
//! is piling up"), and a condition on the state ("if the light is on, …"), told from an `if`
//! that is a complement ("check if …") or politeness ("if you could …").

use crate::items::{It, Item};
use crate::lexicon::Lexicon;
use crate::vocab::{is_past, Function, NARRATING_SUBJECTS};

/// Whether the cue at item `k` narrates, asking for nothing: a verb in the past after a
/// subject ("I dropped my cup"), or in the progressive after a subject other than the robot
/// ("the guests at table 1 are leaving soon", "we're closing soon"), or negated after a thing
/// and an auxiliary ("the TV doesn't turn on"). A person as the subject
/// can be no slot of a pattern written after its slot; a thing only of a verb-first one.
pub(crate) fn narrates(items: &[Item], k: usize, senses: &[(usize, usize, bool)]) -> bool {
    let verb = items[k].text.split(' ').next().unwrap_or_default();
    let person = k >= 2 && NARRATING_SUBJECTS.contains(&items[k - 2].text.to_lowercase().as_str());
    let thing = k >= 2
        && matches!(items[k - 2].it, It::Mention { .. } | It::Unknown { .. })
        && senses.iter().all(|&(_, _, slot_first)| !slot_first);
    let progressive = k >= 2
        && verb.ends_with("ing")
        && matches!(
            items[k - 1].text.as_str(),
            "is" | "are" | "was" | "were" | "am"
        )
        && (person || thing);
    // "the lunch rush starts soon": a verb in the third person after a noun the lexicon lacks.
    let noun = |x: &Item| matches!(x.it, It::Unknown { .. });
    let third_person = k >= 2
        && verb.ends_with('s')
        && !verb.ends_with("ss")
        && noun(&items[k - 1])
        && (noun(&items[k - 2]) || matches!(items[k - 2].it, It::Func(Function::Det)))
        && senses.iter().all(|&(_, _, slot_first)| !slot_first);
    // "the TV doesn't turn on", "it won't open": a thing (or a pronoun for one) opening its
    // clause, an auxiliary and a negation before the verb: what the thing does not do, a
    // complaint, not a request of the robot.
    let refuses = k >= 3
        && matches!(items[k - 1].it, It::Func(Function::Not))
        && crate::vocab::VOCAB
            .auxiliaries
            .iter()
            .any(|a| a == &items[k - 2].text.to_lowercase())
        && matches!(
            items[k - 3].it,
            It::Mention { .. } | It::Func(Function::Pronoun)
        )
        && (k == 3
            || matches!(
                items[k - 4].it,
                It::Stop | It::Comma | It::Func(Function::Det | Function::And)
            ));
    progressive
        || third_person
        || refuses
        || moved_there(items, k)
        || (k >= 1 && is_past(verb) && NARRATING_SUBJECTS.contains(&items[k - 1].text.as_str()))
}

/// Whether `x` is a word the lexicon lacks in the past or a past participle ("ended", "fell").
pub(crate) fn unknown_past(x: &Item) -> bool {
    let w = x.text.to_lowercase();
    matches!(x.it, It::Unknown { .. }) && (is_past(&w) || crate::vocab::is_participle(&w))
}

/// "The plate's ended up on the bed somehow", "the pillow fell on the floor": a preposition the
/// lexicon reads as a cue ("{x} on {y}") after a thing and a verb in the past the lexicon lacks
/// (particles between) says where the thing got to, not where it is to go.
fn moved_there(items: &[Item], k: usize) -> bool {
    let prep = crate::vocab::function_at(&[items[k].text.to_lowercase().as_str()])
        == Some((Function::Prep, 1));
    let mut j = k;
    while j > 0 && matches!(items[j - 1].it, It::Func(Function::Filler)) {
        j -= 1;
    }
    let past = j >= 2
        && unknown_past(&items[j - 1])
        && matches!(items[j - 2].it, It::Mention { located: false, .. });
    let opens = j < 3
        || matches!(
            items[j - 3].it,
            It::Stop | It::Comma | It::Func(Function::Det | Function::And)
        );
    prep && past && opens
}

/// Marks the frames without a cue whose clause narrates what a person did with a verb the
/// lexicon lacks ("someone spilled coffee on table 2", "I knocked the cup over"): their
/// mentions are no request guessed from the mentions alone.
pub(crate) fn narrated_without_cue(items: &[Item], frames: &mut [crate::frames::Frame]) {
    for f in frames.iter_mut().filter(|f| f.senses.is_empty()) {
        let Some(first) = f.args.first() else {
            continue;
        };
        let Some(m) = items.iter().position(|x| x.span == first.span) else {
            continue;
        };
        let clause = items[..m]
            .iter()
            .rposition(|x| matches!(x.it, It::Stop | It::Comma | It::Func(Function::And)))
            .map_or(0, |p| p + 1);
        let said = &items[clause..m];
        let narrates = said.len() >= 2
            && NARRATING_SUBJECTS.contains(&said[0].text.to_lowercase().as_str())
            && matches!(said[1].it, It::Unknown { .. })
            && is_past(&said[1].text.to_lowercase())
            && said[2..]
                .iter()
                .all(|x| matches!(x.it, It::Func(Function::Det)));
        if narrates {
            f.narrated = true;
        }
    }
}

/// Words between a subject and its state that keep the sentence a statement of the state:
/// the copula (the first four) and adverbs of time.
const STATE_COPULA: &[&str] = &[
    "is", "are", "was", "were", "still", "already", "now", "again",
];

/// Adverbs of place between a verb of position and its place ("sitting out on the table",
/// "lying around on the floor").
const STATE_PLACE_ADVERBS: &[&str] = &["out", "around", "about", "there", "here"];

/// Adverbs that say a stated state should not be so.
const STILL_WORDS: &[&str] = &["still", "again"];

/// Whether the cue at item `k` states a state of the sentence's subject: a pattern written
/// after its slot ("{x} open", "{x} unplugged", "{x} is on", "{x} sitting on {y}") and no
/// object right after the cue but the place of a two-slot one, its subject a mention at
/// the start of the sentence, only the copula and adverbs of time between them, and no cue
/// before it in the sentence. `Some(complaint)` (see [`Frame::described`]), else `None`.
pub(crate) fn described_state(lex: &Lexicon, items: &[Item], k: usize) -> Option<bool> {
    let It::Cue(senses) = &items[k].it else {
        return None;
    };
    let one_slot_after = senses
        .iter()
        .any(|&(p, _, slot_first)| slot_first && !lex.phrases[p].slot_objects.is_empty());
    let object_follows = items[k + 1..]
        .iter()
        .find(|x| !matches!(x.it, It::Func(Function::Det)))
        .is_some_and(|x| matches!(x.it, It::Mention { .. } | It::Func(Function::Pronoun)));
    // "{x} is on {y}": where its subject is, the place after the cue ("the milk is sitting
    // on the kitchen table").
    let place_after = senses
        .iter()
        .any(|&(p, _, slot_first)| slot_first && lex.phrases[p].slot_objects.len() >= 2);
    if !one_slot_after || (object_follows && !place_after) {
        return None;
    }
    // The copula, adverbs of time, and a verb the lexicon lacks in the progressive ("is
    // hanging open").
    let linking = |x: &Item| {
        let w = x.text.to_lowercase();
        STATE_COPULA.contains(&w.as_str())
            || (matches!(x.it, It::Unknown { .. } | It::Ignored) && w.ends_with("ing"))
            || STATE_PLACE_ADVERBS.contains(&w.as_str())
    };
    let mut j = k;
    while j > 0 && linking(&items[j - 1]) {
        j -= 1;
    }
    let copula = items[j..k]
        .iter()
        .any(|x| STATE_COPULA[..4].contains(&x.text.to_lowercase().as_str()));
    let copula_in_cue = items[k].text.starts_with("is ") || items[k].text.starts_with("are ");
    if !(copula || copula_in_cue) {
        return None;
    }
    // The subject: a mention (and unknown words of its name, "the fridge door"), first in the
    // sentence after determiners.
    let mut s = j;
    while s > 0 && matches!(items[s - 1].it, It::Unknown { .. }) {
        s -= 1;
    }
    if s == 0 || !matches!(items[s - 1].it, It::Mention { .. }) {
        return None;
    }
    let mut start = s - 1;
    while start > 0 && matches!(items[start - 1].it, It::Func(Function::Det)) {
        start -= 1;
    }
    // A part of the thing may come first: "the lid of the bin is open".
    let sentence = items[..start]
        .iter()
        .rposition(|x| matches!(x.it, It::Stop))
        .map_or(0, |p| p + 1);
    if start > sentence && crate::declaratives::part_of(&items[sentence..start]) != start - sentence
    {
        return None;
    }
    let still = items[j..k]
        .iter()
        .any(|x| STILL_WORDS.contains(&x.text.to_lowercase().as_str()));
    let reason = items[k + 1..]
        .iter()
        .take_while(|x| !matches!(x.it, It::Stop))
        .any(|x| {
            !matches!(
                x.it,
                It::Func(Function::Filler | Function::Det) | It::Ignored
            )
        });
    Some(still || reason)
}

/// Whether the clause before the comma at item `k` is its subject mention, a form of "be" and a
/// verb the lexicon lacks ("the laundry is piling up").
pub(crate) fn described_by_unknown_verb(items: &[Item], k: usize) -> bool {
    let Some(m) = items[..k]
        .iter()
        .rposition(|x| matches!(x.it, It::Mention { .. }))
    else {
        return false;
    };
    let tail = &items[m + 1..k];
    let be = tail.iter().position(|x| {
        matches!(
            x.text.to_lowercase().as_str(),
            "is" | "are" | "was" | "were"
        )
    });
    be.is_some_and(|b| {
        tail[b + 1..]
            .iter()
            .any(|x| matches!(x.it, It::Unknown { .. }))
            && tail
                .iter()
                .all(|x| !matches!(x.it, It::Cue(_) | It::Func(Function::Pronoun)))
    })
}

/// Modals that make "if you …" a polite request ("I'd appreciate it if you could deliver …").
const POLITE_MODALS: &[&str] = &["could", "would", "can", "will", "might", "mind"];

/// Whether the `if` at item `k` opens a condition: after the start of a clause, a connective,
/// or the end of a request (its object, or a particle after it), not after a verb ("check if the
/// AC is on", "see if there is dessert": a complement); and not a polite request ("… if you
/// could bring …").
pub(crate) fn is_condition(items: &[Item], k: usize) -> bool {
    let opens = k == 0
        || matches!(
            items[k - 1].it,
            It::Stop
                | It::Comma
                | It::Mention { .. }
                | It::Func(
                    Function::And
                        | Function::Then
                        | Function::Otherwise
                        | Function::Or
                        | Function::Pronoun
                        | Function::Prep
                )
        );
    // A particle after the request's object ("put the chips down if …").
    let particle = k >= 2
        && matches!(items[k - 1].it, It::Func(Function::Filler))
        && matches!(
            items[k - 2].it,
            It::Mention { .. } | It::Func(Function::Pronoun)
        );
    let opens = opens || particle;
    let word = |i: usize| items.get(i).map(|x| x.text.to_lowercase());
    let polite = word(k + 1).as_deref() == Some("you")
        && word(k + 2).is_some_and(|w| POLITE_MODALS.contains(&w.as_str()));
    opens && !polite
}

/// Where the state condition opened by the `if` before item `from` ends: the first sentence
/// end, comma or `then` after it, when a request follows it there (a leading condition) or one
/// came before it (`after_request`: a trailing one). `None` for an `if` that conditions
/// nothing ("if you can, …" has no object).
pub(crate) fn state_condition_end(
    items: &[Item],
    from: usize,
    after_request: bool,
) -> Option<usize> {
    let end = items[from..]
        .iter()
        .position(|x| {
            matches!(
                x.it,
                It::Stop | It::Comma | It::Func(Function::Then | Function::Otherwise)
            )
        })
        .map_or(items.len(), |p| from + p);
    let window = &items[from..end];
    let about = window
        .iter()
        .any(|w| matches!(w.it, It::Mention { .. } | It::Func(Function::Pronoun)));
    let states = window.iter().any(|w| matches!(w.it, It::Cue(_)));
    let leading = items[end..]
        .iter()
        .take_while(|x| !matches!(x.it, It::Stop))
        .any(|x| matches!(x.it, It::Cue(_)));
    let at_sentence_end = end == items.len() || matches!(items[end].it, It::Stop);
    (about && states && (leading || (after_request && at_sentence_end))).then_some(end)
}

#[cfg(test)]
mod tests {
    use crate::test_support::parser;

    fn goal(text: &str) -> Option<String> {
        crate::test_support::goal(&parser("virtualhome"), text)
    }

    /// Where a thing is, said before a request, is the request's setting, not a second one.
    #[test]
    fn a_stated_place_beside_a_request_is_its_setting() {
        assert_eq!(
            goal("The plate is on the kitchen table, put it in the dishwasher.").as_deref(),
            Some("IsIn(plate,dishwasher)")
        );
        assert_eq!(
            goal("The chicken is lying around on the kitchen table; put it in the fridge.")
                .as_deref(),
            Some("IsIn(chicken,fridge)")
        );
        // A verb in the third person after a noun narrates: the request stands alone.
        assert_eq!(
            goal("The show starts soon, please switch on the TV.").as_deref(),
            Some("IsSwitchedOn(tv)")
        );
        // What a person did with a verb the lexicon lacks narrates: no guessed request.
        assert_eq!(goal("Someone spilled milk on the kitchen table."), None);
        // A request to put it there stays one.
        assert_eq!(
            goal("Put the plate on the kitchen table.").as_deref(),
            Some("IsOn(plate,kitchentable)")
        );
    }
}
