//! The reach of a clause's words: what one clause says does not leak into another. A negation
//! said of a verb the lexicon lacks stays with that verb ("my computer isn't responding, plug
//! the mouse in": the mouse plugged in, not unplugged); a clause of time with a subject of its
//! own ("before you go to bed", "once you're done") says when, and its verb and things are no
//! request and no place of the request beside it.
//!
//! Both passes run after `classify_unknowns`: the words they set aside are unknown words outside
//! every slot, so they are reported as not understood and block nothing.

use crate::items::{phrase_at, It, Item};
use crate::vocab::{discourse, Function};

/// Whether `x` ends the clause a negation or a clause of time is in.
pub(crate) fn ends_clause(x: &Item) -> bool {
    matches!(
        x.it,
        It::Stop
            | It::Comma
            | It::Func(Function::And | Function::Or | Function::Then | Function::Otherwise)
    )
}

/// Where the clause that item `from` is in ends (the boundary's index, or the end).
fn clause_end(items: &[Item], from: usize) -> usize {
    items[from..]
        .iter()
        .position(ends_clause)
        .map_or(items.len(), |p| from + p)
}

/// "if it won't fit there, the desk will do", "if that doesn't work, …": an `if` clause that
/// says the request before it fails — a negation right before a verb the lexicon lacks, no cue
/// and no mention, a comma after it — offers what follows as an alternative, as "if not" does.
/// It becomes that `otherwise`; its negation is not the alternative's.
pub(crate) fn failure_conditions(items: &mut [Item]) {
    for k in 0..items.len() {
        let is_if = matches!(items[k].it, It::Func(Function::If))
            && items[k].text.eq_ignore_ascii_case("if");
        if !is_if {
            continue;
        }
        let end = clause_end(items, k + 1);
        if !matches!(items.get(end).map(|x| &x.it), Some(It::Comma)) {
            continue;
        }
        let cond = &items[k + 1..end];
        let content = cond
            .iter()
            .any(|x| matches!(x.it, It::Cue(_) | It::Mention { .. }));
        let fails = cond.windows(2).any(|w| {
            matches!(w[0].it, It::Func(Function::Not))
                && matches!(w[1].it, It::Unknown { .. } | It::Ignored)
        });
        let thing = |x: &Item| matches!(x.it, It::Cue(_) | It::Mention { .. });
        let request_before = items[..k].iter().any(thing);
        let alternative_after = items[end..]
            .iter()
            .take_while(|x| !matches!(x.it, It::Stop))
            .any(|x| matches!(x.it, It::Mention { .. }));
        if !content && fails && request_before && alternative_after {
            items[k].it = It::Func(Function::Otherwise);
            for x in &mut items[k + 1..end] {
                x.it = It::Ignored;
            }
        }
    }
}

/// "My computer isn't responding, can you plug the mouse in?", "I can't see, turn on the
/// light", "never mind, …": a negation whose clause has no cue, mention or pronoun after it
/// negates what its own clause says (a verb the scenario has no phrase for, or nothing: "no,
/// …"); another clause follows, which the negation must not reach. It is set aside.
pub(crate) fn negation_kept_in_clause(items: &mut [Item]) {
    for k in 0..items.len() {
        if !matches!(items[k].it, It::Func(Function::Not)) {
            continue;
        }
        let end = clause_end(items, k + 1);
        let own = &items[k + 1..end];
        let governs = own.iter().any(|x| {
            matches!(
                x.it,
                It::Cue(_) | It::Mention { .. } | It::Func(Function::Pronoun)
            )
        });
        let more = items[end..]
            .iter()
            .take_while(|x| !matches!(x.it, It::Stop))
            .any(|x| matches!(x.it, It::Cue(_) | It::Mention { .. }));
        if !governs && more {
            items[k].it = It::Ignored;
        }
    }
}

/// "Put the candle out before you go to bed", "when you're done, …", "wait here until I get
/// back": a word of time (`[discourse] time_clauses`) followed by a subject (`clause_subjects`)
/// and more words opens a clause that says when. Up to its end (a comma, the sentence's end or
/// a connective) its cues, mentions and pronouns are unknown words outside every slot and its
/// negation, conditions and connectives within are set aside: none is a request, a place or a
/// thing of another clause.
pub(crate) fn time_clauses_ignored(items: &mut [Item]) {
    let d = discourse();
    let mut k = 0;
    while k < items.len() {
        let Some(n) = phrase_at(items, k, &d.time_clauses) else {
            k += 1;
            continue;
        };
        let subject = k + n;
        let is_subject = subject < items.len()
            && phrase_at(items, subject, &d.clause_subjects) == Some(1)
            && !matches!(items[subject].it, It::Mention { .. } | It::Cue(_));
        let end = clause_end(items, subject.min(items.len()));
        if !is_subject || end <= subject + 1 {
            k += 1;
            continue;
        }
        set_aside(&mut items[subject..end]);
        k = end;
    }
}

/// The words of a clause that asks nothing: its cues, mentions and pronouns become unknown words
/// outside every slot, its negation, conditions and connectives are set aside.
fn set_aside(clause: &mut [Item]) {
    for x in clause {
        match x.it {
            It::Cue(_) | It::Mention { .. } | It::Func(Function::Pronoun) | It::Unknown { .. } => {
                x.it = It::Unknown {
                    object: false,
                    action: false,
                }
            }
            It::Func(Function::Det | Function::Prep | Function::Filler) | It::Ignored => {}
            It::Func(_) => x.it = It::Ignored,
            It::Stop | It::Comma => {}
        }
    }
}

/// "We open in five minutes, so turn on all the lights", "turn on the light, I can't read the
/// menu": a clause that opens with a person other than the robot as its subject
/// (`[discourse] people_subjects`), then only auxiliaries, negation or adverbs
/// (`people_auxiliaries`), then a verb (a cue, or a negated verb the lexicon lacks), and no
/// thing of the scenario, says what people do. When a request stands in another clause of the
/// sentence, the clause is set aside as a clause of time is: its verb and negation are none of
/// the request's. A want ("I need …", "I'd like …") is no cue and stays.
pub(crate) fn people_clauses_ignored(items: &mut [Item]) {
    let d = discourse();
    let mut k = 0;
    while k < items.len() {
        // Only openers before the subject: an auxiliary there asks ("can I get a coffee").
        let opens = items[..k]
            .iter()
            .enumerate()
            .rev()
            .take_while(|(_, x)| !ends_clause(x))
            .all(|(i, x)| {
                matches!(x.it, It::Func(Function::Filler))
                    && phrase_at(items, i, &d.people_auxiliaries).is_none()
            });
        if !opens
            || phrase_at(items, k, &d.people_subjects) != Some(1)
            || matches!(items[k].it, It::Mention { .. } | It::Cue(_))
        {
            k += 1;
            continue;
        }
        let mut verb = k + 1;
        while let Some(n) = phrase_at(items, verb, &d.people_auxiliaries) {
            verb += n;
        }
        // A cue of the lexicon, or a negated verb it lacks ("I can't read").
        let negated = items[k + 1..verb]
            .iter()
            .any(|x| matches!(x.it, It::Func(Function::Not)));
        let is_verb = items.get(verb).is_some_and(|x| match x.it {
            It::Cue(_) => true,
            It::Unknown { .. } => negated,
            _ => false,
        });
        let end = clause_end(items, k);
        // A thing of the scenario in it stays what a pronoun or a place may stand for ("I
        // dropped my thermos, pick it up", "I'm sitting at table three").
        let things = items[k..end]
            .iter()
            .any(|x| matches!(x.it, It::Mention { .. }));
        let start = items[..k]
            .iter()
            .rposition(|x| matches!(x.it, It::Stop))
            .map_or(0, |p| p + 1);
        let stop = items[end..]
            .iter()
            .position(|x| matches!(x.it, It::Stop))
            .map_or(items.len(), |p| end + p);
        let request_elsewhere = items[start..k]
            .iter()
            .chain(&items[end..stop])
            .any(|x| matches!(x.it, It::Cue(_) | It::Mention { .. }));
        if is_verb && verb < end && !things && request_elsewhere {
            set_aside(&mut items[k..end]);
        }
        k = end.max(k + 1);
    }
}
