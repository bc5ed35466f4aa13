//! Unknown words and unread clauses: which unknown word stands in an object slot (and asks)
//! and which is a word of the scene (reported), and the "not understood" report — one phrase
//! per clause the goal does not cover.

use crate::items::{It, Item};
use crate::lexicon::Lexicon;
use crate::parser::{closest_objects, Clarification, ClarifyReason};
use crate::vocab::Function;
use obtea_scenario::{AtomId, ObjectId, Scenario};
use std::collections::BTreeSet;
use std::ops::Range;

/// What the items say before any frame is resolved: the objects mentioned, the unknown words
/// (unaccounted), a question about an unknown word in an object slot, how many content items
/// there are.
pub(crate) struct Survey {
    pub(crate) mentioned: Vec<ObjectId>,
    pub(crate) unaccounted: Vec<Range<usize>>,
    pub(crate) clarification: Option<Clarification>,
    /// Unknown object words outside every slot of a cue, in a clause that asks for something:
    /// asked about when the instruction gives no goal, or when their clause's reading is only
    /// guessed from its mentions (no cue).
    pub(crate) fallback: Vec<usize>,
    pub(crate) content: usize,
    /// An unknown word stands where the action goes: the parse is not complete.
    pub(crate) blocking: bool,
}

pub(crate) fn survey_items(sc: &Scenario, lex: &Lexicon, items: &[Item]) -> Survey {
    let mut out = Survey {
        mentioned: Vec::new(),
        unaccounted: Vec::new(),
        clarification: None,
        fallback: Vec::new(),
        content: 0,
        blocking: false,
    };
    let in_slot = unknowns_in_slots(items);
    for (k, x) in items.iter().enumerate() {
        match &x.it {
            It::Mention { ids, .. } => {
                out.content += 1;
                for &o in ids {
                    if !out.mentioned.contains(&o) {
                        out.mentioned.push(o);
                    }
                }
            }
            It::Cue(_) => out.content += 1,
            It::Unknown { object, action } => {
                out.content += 1;
                out.unaccounted.push(x.span.clone());
                if *action {
                    out.blocking = true;
                }
                // Only a word where an object of a request goes asks ("bring me a pizza"); a
                // word of the scene around a request ("my friend just arrived at table 2,
                // bring her a coffee") is reported as not understood and the reading stands.
                // When the instruction gives no goal at all, the first unknown word in a clause
                // that asks for something is what to ask about.
                let slot = in_slot[k];
                if slot && !*object && out.clarification.is_none() {
                    out.clarification = modifier_question(sc, lex, items, k);
                }
                let fallback = !slot && *object && requests_in_clause(items, k);
                if slot && *object && out.clarification.is_none() {
                    out.clarification = Some(unknown_object_question(sc, lex, items, k));
                } else if fallback {
                    out.fallback.push(k);
                }
            }
            _ => {}
        }
    }
    out
}

/// "the secnd bar": an unknown modifier in an object slot, before a name that other objects'
/// names end with too ("second bar", "bar"), may pick any of them: which one?
fn modifier_question(
    sc: &Scenario,
    lex: &Lexicon,
    items: &[Item],
    k: usize,
) -> Option<Clarification> {
    let next = items.get(k + 1)?;
    let It::Mention {
        ids,
        numbered: None,
        ..
    } = &next.it
    else {
        return None;
    };
    let head = format!(" {}", next.text.to_lowercase());
    let mut options: Vec<ObjectId> = ids.clone();
    for o in 0..sc.objects.len() as ObjectId {
        if !options.contains(&o) && lex.spoken(o).iter().any(|f| f.ends_with(&head)) {
            options.push(o);
        }
    }
    (options.len() > 1).then(|| Clarification {
        reason: ClarifyReason::Ambiguous,
        question: format!(
            "Which one is \"{} {}\"?",
            obtea_logic::echo(&items[k].text),
            obtea_logic::echo(&next.text)
        ),
        options: options
            .iter()
            .map(|&o| sc.objects[o as usize].name.clone())
            .collect(),
        span: Some(items[k].span.start..next.span.end),
    })
}

/// "This scenario has nothing called …": the question about the unknown word at item `k`.
pub(crate) fn unknown_object_question(
    sc: &Scenario,
    lex: &Lexicon,
    items: &[Item],
    k: usize,
) -> Clarification {
    let x = &items[k];
    let mut options = closest_objects(sc, lex, &x.text, cue_objects(lex, &items[..k]).as_ref(), 5);
    // "the hall lite": an object named with the word said beside it, and one like it, fits best.
    let partners = compound_partners(sc, lex, items, k);
    options.retain(|o| !partners.contains(o));
    options.splice(0..0, partners);
    options.truncate(5);
    Clarification {
        reason: ClarifyReason::UnknownObject,
        question: format!(
            "This scenario has nothing called \"{}\". Which of these did you mean?",
            obtea_logic::echo(&x.text)
        ),
        options,
        span: Some(x.span.clone()),
    }
}

/// The objects (names) one of whose two-word spoken names has the word said right before or
/// after the unknown item `k` and, in the unknown word's place, a word spelled like it ("hall
/// lite": the hall light; a "ceiling fan" is no ceiling light), in order.
fn compound_partners(sc: &Scenario, lex: &Lexicon, items: &[Item], k: usize) -> Vec<String> {
    let said = items[k].text.to_lowercase();
    let word = |j: Option<usize>| {
        j.and_then(|j| items.get(j))
            .filter(|y| matches!(y.it, It::Unknown { .. }) && !y.text.contains(' '))
            .map(|y| y.text.to_lowercase())
    };
    let (before, after) = (word(k.checked_sub(1)), word(Some(k + 1)));
    let like = |w: &str| strsim::damerau_levenshtein(w, &said) <= 3;
    (0..sc.objects.len())
        .filter(|&o| {
            lex.spoken(o as ObjectId)
                .iter()
                .any(|s| match s.split(' ').collect::<Vec<_>>()[..] {
                    [a, h] => {
                        (before.as_deref() == Some(a) && like(h))
                            || (after.as_deref() == Some(h) && like(a))
                    }
                    _ => false,
                })
        })
        .map(|o| sc.objects[o].name.clone())
        .collect()
}

/// One phrase per clause (between sentence ends, commas and "but") that has unaccounted
/// words: from its first unaccounted item to its last, with a negation (and the "do" of
/// "don't") right before it.
pub(crate) fn not_understood(
    items: &[Item],
    unaccounted: &[Range<usize>],
    said: &dyn Fn(&Item) -> bool,
) -> Vec<Range<usize>> {
    let unused = |x: &Item| {
        !said(x)
            && unaccounted
                .iter()
                .any(|u| u.start <= x.span.start && x.span.end <= u.end)
    };
    let boundary =
        |x: &Item| matches!(x.it, It::Stop | It::Comma) || x.text.eq_ignore_ascii_case("but");
    let mut out: Vec<Range<usize>> = Vec::new();
    for run in crate::items::clauses(items, boundary) {
        let clause = &items[run];
        if let (Some(a), Some(b)) = (
            clause.iter().position(unused),
            clause.iter().rposition(unused),
        ) {
            let mut a = a;
            let negation = |x: &Item| matches!(x.it, It::Func(Function::Not));
            let auxiliary =
                |x: &Item| matches!(x.text.to_lowercase().as_str(), "do" | "does" | "did");
            // "not too high": a negation before the words that qualify the unused one.
            let mut q = a;
            while q > 0 && matches!(clause[q - 1].it, It::Func(Function::Filler | Function::Det)) {
                q -= 1;
            }
            if q > 0 && negation(&clause[q - 1]) {
                a = q;
            }
            while a > 0
                && (negation(&clause[a - 1]) || (auxiliary(&clause[a - 1]) && negation(&clause[a])))
            {
                a -= 1;
            }
            out.push(clause[a].span.start..clause[b].span.end);
        }
    }
    out
}

/// Whether the goal's atoms (`in_goal`) say what item `x` says: an object it mentions, or the
/// predicate of one of its cue's phrases.
pub(crate) fn said_by_goal(sc: &Scenario, lex: &Lexicon, in_goal: &[AtomId], x: &Item) -> bool {
    match &x.it {
        It::Mention { ids, .. } => in_goal
            .iter()
            .any(|&a| sc.atoms[a as usize].args.iter().any(|o| ids.contains(o))),
        It::Cue(senses) => senses.iter().any(|&(p, _, _)| {
            let mut preds = Vec::new();
            lex.phrases[p].template.predicates(&mut preds);
            in_goal
                .iter()
                .any(|&a| preds.contains(&sc.atoms[a as usize].predicate))
        }),
        _ => false,
    }
}

/// The first of the `unused` mention spans (mentions of request frames with a cue that fit none
/// of its slots) that
/// names a thing, not a place ("the chairs" of "…, and the chairs need doing too"), and that
/// the goal's atoms `in_goal` do not say: neither the thing nor a setting named after it
/// ("the air con" of `Low(ACTemperature)`: a goal object whose name is the thing's name and
/// another word).
pub(crate) fn lost_thing(
    sc: &Scenario,
    items: &[Item],
    unused: &[Range<usize>],
    in_goal: &[AtomId],
) -> Option<Range<usize>> {
    let goal_objects: Vec<&str> = in_goal
        .iter()
        .flat_map(|&a| sc.atoms[a as usize].args.iter())
        .map(|&o| sc.objects[o as usize].name.as_str())
        .collect();
    let setting_of = |name: &str| {
        goal_objects.iter().any(|g| {
            g.len() > name.len()
                && g.starts_with(name)
                && g[name.len()..].starts_with(|c: char| c.is_uppercase())
        })
    };
    unused
        .iter()
        .find(|span| {
            items
                .iter()
                .find(|x| x.span == **span)
                .is_some_and(|x| match &x.it {
                    It::Mention {
                        ids,
                        located: false,
                        ..
                    } => ids.iter().all(|&o| {
                        let in_it = in_goal
                            .iter()
                            .any(|&a| sc.atoms[a as usize].args.contains(&o));
                        !in_it && !setting_of(&sc.objects[o as usize].name)
                    }),
                    _ => false,
                })
        })
        .cloned()
}

/// Whether item `k` opens an imperative clause: only fillers and ignored words before it
/// since the last sentence end, comma, `and` or `then`, and none of them a subject other than
/// the robot ("I think the fridge …" states).
pub(crate) fn opens_clause(items: &[Item], k: usize) -> bool {
    let before = items[..k].iter().rev().take_while(|x| {
        !matches!(
            x.it,
            It::Stop | It::Comma | It::Func(Function::And | Function::Then)
        )
    });
    let mut before = before.peekable();
    let subject = |x: &Item| {
        matches!(
            x.text.to_lowercase().as_str(),
            "i" | "we" | "he" | "she" | "they" | "it"
        )
    };
    before.all(|x| matches!(x.it, It::Func(Function::Filler) | It::Ignored) && !subject(x))
}

/// The items of the clause of item `k`: between sentence ends and commas.
pub(crate) fn clause_of(items: &[Item], k: usize) -> Range<usize> {
    let boundary = |x: &Item| matches!(x.it, It::Stop | It::Comma);
    let start = items[..k].iter().rposition(boundary).map_or(0, |p| p + 1);
    let end = items[k..]
        .iter()
        .position(boundary)
        .map_or(items.len(), |p| k + p);
    start..end
}

/// The clause of the item that starts at `span`'s start.
pub(crate) fn clause_of_span(items: &[Item], span: &Range<usize>) -> Option<Range<usize>> {
    let k = items.iter().position(|x| x.span.start == span.start)?;
    Some(clause_of(items, k))
}

/// Which unknown words stand where an object of a request goes: in the noun phrases that
/// follow a cue (after its determiners and words like "me", "over"), joined by determiners,
/// prepositions, "of" and list connectives ("bring a croissant and a coffee", "a cup of tea at
/// table 3", "a coffee to the patio"); and in a clause without a cue that is only such noun
/// phrases up to its end ("A pizza and a coffee for table 2."). An unknown word that is the
/// subject of a clause ("the sun is in my eyes", "the guests at table 1 are leaving") is none.
fn unknowns_in_slots(items: &[Item]) -> Vec<bool> {
    let mut in_slot = vec![false; items.len()];
    let boundary = |x: &Item| matches!(x.it, It::Stop | It::Comma);
    let passable = |x: &Item| match &x.it {
        It::Mention { .. } | It::Unknown { .. } | It::Ignored => true,
        // "but" starts a clause of its own ("… but the guests are cold").
        It::Func(Function::And) => !x.text.eq_ignore_ascii_case("but"),
        It::Func(Function::Det | Function::Prep | Function::Or | Function::Either) => true,
        _ => false,
    };
    // The noun phrases from `from`: the unknown object words in them, and where they end.
    let chain = |from: usize| -> (Vec<usize>, usize) {
        let mut found = Vec::new();
        let mut j = from;
        while j < items.len() && passable(&items[j]) {
            if matches!(items[j].it, It::Unknown { .. }) {
                found.push(j);
            }
            j += 1;
        }
        (found, j)
    };
    let mut clause_start = 0;
    let mut clause_has_cue = false;
    for k in 0..items.len() {
        if boundary(&items[k]) {
            clause_start = k + 1;
            clause_has_cue = false;
            continue;
        }
        if matches!(items[k].it, It::Cue(_)) {
            clause_has_cue = true;
            let mut j = k + 1;
            while j < items.len()
                && matches!(
                    items[j].it,
                    It::Func(Function::Det | Function::Filler) | It::Ignored
                )
            {
                j += 1;
            }
            for u in chain(j).0 {
                in_slot[u] = true;
            }
        }
        if k == clause_start {
            // A clause of noun phrases only, without a cue anywhere in it.
            let (found, end) = chain(k);
            let ends_clause = end == items.len() || boundary(&items[end]);
            let cue_in_clause = items[k..]
                .iter()
                .take_while(|x| !boundary(x))
                .any(|x| matches!(x.it, It::Cue(_)));
            if ends_clause && !cue_in_clause && !clause_has_cue {
                for u in found {
                    in_slot[u] = true;
                }
            }
        }
    }
    in_slot
}

/// Whether the clause of item `k` (between sentence ends and commas) has a cue, a mention, a
/// verb the lexicon lacks ("water the plants"), or a connective joining it to a request
/// ("…. Also a pizza.").
fn requests_in_clause(items: &[Item], k: usize) -> bool {
    items[clause_of(items, k)].iter().any(|x| {
        matches!(
            x.it,
            It::Cue(_)
                | It::Mention { .. }
                | It::Unknown { action: true, .. }
                | It::Func(Function::And | Function::Or | Function::Then | Function::Otherwise)
        )
    })
}

/// The objects the slots of the sentence's latest cue before an unknown word can take (the
/// options worth offering for "bring me a pizza": items, not places).
fn cue_objects(lex: &Lexicon, before: &[Item]) -> Option<BTreeSet<ObjectId>> {
    let senses = before
        .iter()
        .rev()
        .take_while(|x| !matches!(x.it, It::Stop))
        .find_map(|x| match &x.it {
            It::Cue(s) => Some(s),
            _ => None,
        })?;
    let first: BTreeSet<ObjectId> = senses
        .iter()
        .filter_map(|&(p, _, _)| lex.phrases[p].slot_objects.first())
        .flatten()
        .copied()
        .collect();
    (!first.is_empty()).then_some(first)
}

#[cfg(test)]
mod tests {
    use crate::test_support::parser;

    #[test]
    fn an_unknown_word_beside_a_word_of_a_name_offers_that_object_first() {
        let cafe = parser("cafe");
        let p = cafe.parse("switch off the hall lint");
        let c = p.clarification.expect("asks about the lint");
        assert_eq!(c.options.first().map(String::as_str), Some("HallLight"));
        // A word unlike the name's other word gets no such preference.
        let p = cafe.parse("Could you turn on the ceiling fan?");
        let c = p.clarification.expect("asks about the fan");
        assert_eq!(c.options.first().map(String::as_str), Some("AC"));
    }
}
