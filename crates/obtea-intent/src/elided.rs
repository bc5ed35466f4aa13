//! Requests said without their verb, which the request before them lends: "put them on the
//! kitchen table, and the juice too" (the juice gets the same verb and place), "put them in the
//! fridge, or in the bin if the fridge is full" (the bin gets the same verb and things: an
//! alternative). A frame of mentions with no cue of its own —
//! - only things, joined by "and": the previous request's cue, with these things and its places;
//! - only places, joined by "or": the previous request's cue, with its things and these places
//!   (also a place said without its preposition, "…; if not, table 3 is fine": a mention that
//!   fits the slot the previous places fill and its things do not).
//!
//! The previous request is the nearest frame before with a cue, not negated, that asks for
//! something, and with things of its own. Anything else stays as it was (a frame without a cue
//! is then read by the meanings its mentions fit, or asked about).

use crate::frames::{Arg, Conns, Frame};
use crate::lexicon::Lexicon;
use obtea_scenario::ObjectId;

/// Whether `f` is a request with a cue whose mentions may be lent.
fn lends(f: &Frame) -> bool {
    !f.senses.is_empty()
        && !f.neg
        && !f.merged
        && !f.narrated
        && f.described.is_none()
        && f.args.iter().any(|a| !a.located)
}

/// Whether `f` has no cue and only mentions of one kind (things or places), none a pronoun.
fn bare(f: &Frame) -> bool {
    f.senses.is_empty()
        && !f.neg
        && !f.merged
        && !f.narrated
        && f.described.is_none()
        && f.instead_of.is_none()
        && !f.args.is_empty()
        && f.args.iter().all(|a| !a.pronoun && !a.source)
}

/// The frames with each verbless request given the verb of the request before it.
/// Whether every object of `f`'s mentions fits a slot of `prev`'s phrases that its places fill
/// and its things do not: "table 3" of "…; if not, table 3 is fine" is another place of "put
/// the yogurt on table 2", said without its preposition.
fn places_of(lex: &Lexicon, prev: &Frame, f: &Frame) -> bool {
    let ids = |located: bool, of: &Frame| -> Vec<ObjectId> {
        of.args
            .iter()
            .filter(|a| a.located == located)
            .flat_map(|a| a.ids.iter().copied())
            .collect()
    };
    let (places, things, own) = (ids(true, prev), ids(false, prev), ids(false, f));
    !places.is_empty()
        && prev.senses.iter().any(|&(p, _, _)| {
            lex.phrases[p].slot_objects.iter().any(|slot| {
                places.iter().all(|o| slot.contains(o))
                    && own.iter().all(|o| slot.contains(o))
                    && !things.iter().any(|o| slot.contains(o))
            })
        })
}

pub(crate) fn verbs_elided(lex: &Lexicon, mut frames: Vec<Frame>) -> Vec<Frame> {
    for k in 1..frames.len() {
        if !bare(&frames[k]) {
            continue;
        }
        let Some(j) = (0..k).rev().find(|&j| lends(&frames[j])) else {
            continue;
        };
        let (prev, f) = (&frames[j], &frames[k]);
        let things = f.args.iter().all(|a| !a.located);
        let places = f.args.iter().all(|a| a.located);
        let kept: Vec<Arg> = if things && f.conns.is_and() {
            // These things, the previous places.
            let mut args = f.args.clone();
            args.extend(prev.args.iter().filter(|a| a.located).cloned());
            args
        } else if f.conns.is_or() && (places || (things && places_of(lex, prev, f))) {
            // The previous things, these places.
            let mut args: Vec<Arg> = prev.args.iter().filter(|a| !a.located).cloned().collect();
            let mut own = f.args.clone();
            own[0].conns = Conns::default();
            own.iter_mut().for_each(|a| a.located = true);
            args.extend(own);
            args
        } else {
            continue;
        };
        let lent = Frame {
            senses: prev.senses.clone(),
            cue_span: prev.cue_span.clone(),
            words: prev.words.clone(),
            words_at: prev.words_at.clone(),
            takes_after: prev.takes_after,
            args: kept,
            ..f.clone()
        };
        frames[k] = lent;
    }
    frames
}

#[cfg(test)]
mod tests {
    use crate::test_support::{goal, parser};

    #[test]
    fn a_verbless_request_borrows_the_verb_before_it() {
        let home = parser("virtualhome");
        assert_eq!(
            goal(
                &home,
                "Put the cupcakes on the kitchen table, and the juice too."
            )
            .as_deref(),
            Some("IsOn(cupcake,kitchentable) & IsOn(juice,kitchentable)")
        );
        let small = parser("robothow_small");
        assert_eq!(
            goal(
                &small,
                "Put the cutlets in the fridge, or in the bin if the fridge is full."
            )
            .as_deref(),
            Some("IsIn(cutlets,fridge) | IsIn(cutlets,garbagecan)")
        );
        // A place said without its preposition, where only a place fits.
        assert_eq!(
            goal(
                &small,
                "Put the apple in the fridge; if not, the kitchen cabinet is fine."
            )
            .as_deref(),
            Some("IsIn(apple,fridge) | IsIn(apple,kitchencabinet)")
        );
    }
}
