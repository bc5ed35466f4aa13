//! Mention detection: the instruction's tokens become a sequence of [`Item`]s — object
//! mentions, phrase cues, connectives, negations, conditions, pronouns — by longest match over
//! the scenario lexicon and the scenario-independent vocabulary. Bare numbers after a numbered
//! mention ("tables 1 and 3") are resolved against the same head word. Words that match
//! nothing are kept as unknown, with whether they sit where an object name would ("a pizza").

use crate::items::{mention_follows, mention_group_end, It, Item};
use crate::lexicon::{CueSense, Lexicon, Sense, MOTION_PREPOSITIONS};
use crate::light_verbs::{carry_with, light_verbs, plain_verbs};
use crate::marks::{
    classify_unknowns, compound_nouns, copula_get_ignored, mark_located, mark_measures,
    time_gerunds_ignored, time_mentions_ignored, verbs_spelled_like_names,
};
use crate::trace::{run_passes, Pass};
use crate::vocab::{function_at, is_participle, Function};
use crate::words::{cardinal_value, key, Token};
use obtea_scenario::ObjectId;

/// The items of `tokens`: the longest match, then every pass of [`PASSES`] in order.
pub(crate) fn scan(lex: &Lexicon, tokens: &[Token]) -> Vec<Item> {
    let tokens = &plain_verbs(lex, tokens);
    let items = longest_match(lex, tokens);
    run_passes(lex, tokens, items, PASSES)
}

/// The items of `tokens` by longest match over the lexicon and the vocabulary, before any
/// pass (what each pass of [`PASSES`] can be tested on alone).
pub(crate) fn longest_match(lex: &Lexicon, tokens: &[Token]) -> Vec<Item> {
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    let mut items: Vec<Item> = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let t = &tokens[i];
        if t.text == "." || t.text == "," {
            items.push(Item {
                it: if t.text == "." { It::Stop } else { It::Comma },
                span: t.span.clone(),
                text: t.text.clone(),
            });
            i += 1;
            continue;
        }
        let forms = lex.longest(&keys[i..]);
        let lex_len = forms.first().map_or(0, |f| f.keys.len());
        let func = function_at(&raws[i..]);
        let func_len = func.map_or(0, |(_, n)| n);
        let (it, n) = if lex_len > 0 && lex_len >= func_len {
            let objects: Vec<ObjectId> = forms
                .iter()
                .filter_map(|f| match &f.sense {
                    Sense::Objects { ids, .. } => Some(ids.clone()),
                    _ => None,
                })
                .flatten()
                .collect();
            let cue = forms.iter().find_map(|f| match &f.sense {
                Sense::Cue(v) => Some(v.clone()),
                _ => None,
            });
            let numbered = forms.iter().find_map(|f| match &f.sense {
                Sense::Objects { numbered, .. } => numbered.clone(),
                _ => None,
            });
            // A word that is both (e.g. "clean" the verb and an object "clean"): the cue wins
            // unless an object-only reading is longer, which `longest` already decided.
            // A shortened cue ("head" of "head to {x}") is one only when a motion preposition
            // follows in the clause: "would be great" is not "be at {x}".
            let was_cue = cue.is_some();
            let cue = cue
                .map(|c| {
                    detached_senses_dropped(lex, &keys[i..i + lex_len], &keys[i + lex_len..], c)
                })
                .map(|mut c| {
                    if !is_participle(raws[i]) {
                        c.retain(|&(p, pat, _)| !lex.phrases[p].passive[pat]);
                    }
                    c
                })
                .filter(|c| !c.is_empty());
            // After a determiner a word that is both is the name: "put the paper in the bin".
            let after_det = matches!(items.last().map(|x| &x.it), Some(It::Func(Function::Det)));
            match cue {
                Some(_) if after_det && !objects.is_empty() => (
                    It::Mention {
                        ids: objects,
                        numbered,
                        located: false,
                    },
                    lex_len,
                ),
                Some(c) => (It::Cue(c), lex_len),
                // A shortened cue that is none here, and names nothing: a word without content.
                None if was_cue && objects.is_empty() => (It::Ignored, lex_len),
                None => (
                    It::Mention {
                        ids: objects,
                        numbered,
                        located: false,
                    },
                    lex_len,
                ),
            }
        } else if let Some((f, n)) = func {
            (It::Func(f), n)
        } else if lex.ignore.contains(&keys[i]) {
            (It::Ignored, 1)
        } else if let Some(n) = cardinal_value(&t.text).filter(|_| {
            // Only in a list ("tables 1 and 3", "table 1, 2 or 3", "… and to 3"), not "in
            // five minutes", and not a count of the object named next ("table 3: two coffees").
            let counts_next = lex
                .longest(&keys[i + 1..])
                .iter()
                .any(|f| matches!(f.sense, Sense::Objects { .. }));
            !counts_next
                && items
                    .iter()
                    .rev()
                    .find(|x| !matches!(x.it, It::Func(Function::Prep | Function::Det)))
                    .is_some_and(|x| {
                        matches!(x.it, It::Comma | It::Func(Function::And | Function::Or))
                    })
        }) {
            // "tables 1 and 3": a bare number takes the head word of the last numbered mention.
            let head = items.iter().rev().find_map(|x| match &x.it {
                It::Mention {
                    numbered: Some(h), ..
                } => Some(h.clone()),
                _ => None,
            });
            match head.and_then(|h| lex.numbered.get(&(h.clone(), n)).map(|&o| (o, h))) {
                Some((o, h)) => (
                    It::Mention {
                        ids: vec![o],
                        numbered: Some(h),
                        located: false,
                    },
                    1,
                ),
                None => (
                    It::Unknown {
                        object: false,
                        action: false,
                    },
                    1,
                ),
            }
        } else {
            (
                It::Unknown {
                    object: false,
                    action: false,
                },
                1,
            )
        };
        let span = tokens[i].span.start..tokens[i + n - 1].span.end;
        let text = raws[i..i + n].join(" ");
        items.push(Item { it, span, text });
        i += n;
    }
    items
}

/// The rewrite passes after the longest-match scan, in the order they run, by name. The order
/// matters: a later pass reads what an earlier one decided (modifiers pick objects before the
/// unwanted mentions are dropped; light verbs see the cues that survived; unknown words are
/// classified once every other rule had its say; part-of-name mentions come last).
pub(crate) static PASSES: &[(&str, Pass)] = &[
    ("name_part_places", |lex, items| {
        name_part_places(lex, items)
    }),
    ("demote_bare_prepositions", |lex, items| {
        demote_bare_prepositions(lex, items)
    }),
    ("narrow_by_modifier", |lex, items| {
        narrow_by_modifier(lex, items)
    }),
    ("compound_nouns", |_, items| compound_nouns(items)),
    ("drop_unwanted", |_, items| drop_unwanted(items)),
    ("left_as_is", |_, items| left_as_is(items)),
    ("light_verbs", light_verbs),
    ("carry_with", carry_with),
    ("participle_requests", |lex, items| {
        crate::participles::participle_requests(lex, items)
    }),
    ("stopping_is_negation", |_, items| {
        stopping_is_negation(items)
    }),
    ("not_yet_is_pending", |_, items| not_yet_is_pending(items)),
    ("time_gerunds_ignored", |_, items| {
        time_gerunds_ignored(items)
    }),
    ("time_mentions_ignored", |_, items| {
        time_mentions_ignored(items)
    }),
    ("copula_get_ignored", |_, items| copula_get_ignored(items)),
    ("mark_located", |_, items| mark_located(items)),
    ("instrument_adjuncts", |lex, items| {
        crate::adjuncts::instrument_adjuncts(lex, items)
    }),
    ("mark_measures", |_, items| mark_measures(items)),
    ("verbs_spelled_like_names", |_, items| {
        verbs_spelled_like_names(items)
    }),
    ("classify_unknowns", |_, items| classify_unknowns(items)),
    ("failure_conditions", |_, items| {
        crate::scope::failure_conditions(items)
    }),
    ("negation_kept_in_clause", |_, items| {
        crate::scope::negation_kept_in_clause(items)
    }),
    ("time_clauses_ignored", |_, items| {
        crate::scope::time_clauses_ignored(items)
    }),
    ("people_clauses_ignored", |_, items| {
        crate::scope::people_clauses_ignored(items)
    }),
    ("ignore_beneficiaries", |_, items| {
        ignore_beneficiaries(items)
    }),
    ("name_part_mentions", |lex, items| {
        name_part_mentions(lex, items)
    }),
];

/// "… for my friend", "for the lady": an unknown noun after `for` is who the request is for,
/// not something to fetch; it asks nothing.
fn ignore_beneficiaries(items: &mut [Item]) {
    for k in 0..items.len() {
        if !matches!(items[k].it, It::Unknown { object: true, .. }) {
            continue;
        }
        let mut j = k;
        while j > 0
            && matches!(
                items[j - 1].it,
                It::Func(Function::Det) | It::Unknown { .. }
            )
        {
            j -= 1;
        }
        if j > 0 && items[j - 1].text.eq_ignore_ascii_case("for") {
            for x in &mut items[j..=k] {
                if matches!(x.it, It::Unknown { .. }) {
                    x.it = It::Ignored;
                }
            }
        }
    }
}

/// "light up the hall", "turn on the tube": an unknown word in a noun position right after a
/// cue names the one object that fits the cue's slots and has the word in its spoken name.
fn name_part_mentions(lex: &Lexicon, items: &mut [Item]) {
    for k in 0..items.len() {
        if !matches!(items[k].it, It::Unknown { object: true, .. }) {
            continue;
        }
        let Some(It::Cue(senses)) = items[..k]
            .iter()
            .rev()
            .find(|x| !matches!(x.it, It::Func(Function::Det)))
            .map(|x| &x.it)
        else {
            continue;
        };
        let fitting: Vec<ObjectId> = senses
            .iter()
            .flat_map(|&(p, _, _)| lex.phrases[p].slot_objects.iter().flatten().copied())
            .collect();
        name_by_part(lex, &mut items[k], fitting.into_iter());
    }
}

/// "not on the counter": an unknown last word of a noun group right after a preposition names
/// the one object of the scenario with that word in its spoken name. Done before prepositions
/// are told from cues, which needs to know whether a mention follows.
fn name_part_places(lex: &Lexicon, items: &mut [Item]) {
    for k in 1..items.len() {
        let head = !matches!(
            items.get(k + 1).map(|x| &x.it),
            Some(It::Unknown { .. } | It::Mention { .. } | It::Cue(_))
        );
        if !matches!(items[k].it, It::Unknown { .. }) || !head {
            continue;
        }
        let Some(p) = (0..k)
            .rev()
            .find(|&j| !matches!(items[j].it, It::Func(Function::Det)))
        else {
            continue;
        };
        let after_prep = matches!(items[p].it, It::Func(Function::Prep) | It::Cue(_))
            && function_at(&[items[p].text.as_str()]) == Some((Function::Prep, 1));
        // "the lights in the hall": there the word tells which of the lights (a modifier).
        let modifies =
            p > 0 && matches!(&items[p - 1].it, It::Mention { ids, .. } if ids.len() > 1);
        if after_prep && !modifies {
            name_by_part(lex, &mut items[k], 0..lex.spoken.len() as ObjectId);
        }
    }
}

/// Makes `item` a mention of the one object among `candidates` whose spoken name has its word.
fn name_by_part(lex: &Lexicon, item: &mut Item, candidates: impl Iterator<Item = ObjectId>) {
    let word = [key(&item.text)];
    // A part WordNet files as another thing ("oven" of "microwave oven") does not name it.
    let wn = || crate::knowledge::resources().wordnet.as_ref();
    let other = |o: ObjectId| {
        wn().is_some_and(|wn| crate::compounds::names_other_thing(wn, lex, o, &item.text, true))
    };
    let mut fitting: Vec<ObjectId> = candidates
        .filter(|&o| lex.spoken_has(o, &word) && !other(o))
        .collect();
    fitting.sort_unstable();
    fitting.dedup();
    if let [o] = fitting[..] {
        item.it = It::Mention {
            ids: vec![o],
            numbered: None,
            located: false,
        };
    }
}

/// `senses` without the shortened ones of cue `cue` ("head" of "head to {x}") when no motion
/// preposition follows in `rest` before the clause ends (sentence end or comma): "would be
/// great" is not "be at {x}", but "head over to the bar" and "wait by the door" are.
fn detached_senses_dropped(
    lex: &Lexicon,
    cue: &[String],
    rest: &[String],
    senses: Vec<CueSense>,
) -> Vec<CueSense> {
    let Some(short) = lex.shortened.get(cue) else {
        return senses;
    };
    // Close after the verb ("head over to", "come right back to"), not anywhere in the
    // clause: "would it be too much trouble to ask for water at table one" is no "be at".
    let moves = rest
        .iter()
        .take_while(|k| *k != "." && *k != ",")
        .take(3)
        .any(|k| MOTION_PREPOSITIONS.contains(&k.as_str()));
    if moves {
        return senses;
    }
    senses.into_iter().filter(|s| !short.contains(s)).collect()
}

/// A cue that is only a preposition ("{x} on {y}") needs a mention after it; otherwise the
/// word is the particle of another phrase ("keep the toaster on"). It is also only a
/// preposition when the verb cue before it in the clause has a pattern written with it and no
/// other preposition came between ("heat {x} in {y}": "heat the chicken in the microwave").
fn demote_bare_prepositions(lex: &Lexicon, items: &mut [Item]) {
    for k in 0..items.len() {
        if !matches!(items[k].it, It::Cue(_))
            || function_at(&[items[k].text.as_str()]) != Some((Function::Prep, 1))
        {
            continue;
        }
        // "the lamp on the desk": after an object that cannot be its subject, the preposition
        // says where that object is.
        let It::Cue(senses) = &items[k].it else {
            continue;
        };
        // With a mention after it, only its patterns with a slot after it count ("{x} on
        // {y}", not "{x} on").
        let follows = mention_follows(items, k);
        let open: Vec<CueSense> = senses
            .iter()
            .copied()
            .filter(|&(p, pat, _)| lex.phrases[p].open_after[pat])
            .collect();
        let relevant: &[CueSense] = if follows && !open.is_empty() {
            &open
        } else {
            senses
        };
        let locates_before = k > 0
            && matches!(&items[k - 1].it, It::Mention { ids, .. }
                if !ids.iter().any(|&o| takes_before(lex, relevant, o)));
        // "TV off, lamp on": right after its object, with no verb in the clause that has it as
        // a particle, a pattern written "{x} on" is a request of its own — unless a
        // determiner follows: "switch off the hall light on your way past" says where, not on.
        let word = key(&items[k].text);
        let det_after = matches!(
            items.get(k + 1).map(|x| &x.it),
            Some(It::Func(Function::Det))
        );
        let own = k > 0
            && matches!(items[k - 1].it, It::Mention { .. })
            && !locates_before
            && !det_after
            && senses
                .iter()
                .any(|&(p, pat, first)| first && !lex.phrases[p].open_after[pat])
            && !verb_has_particle(lex, &items[..k], &word);
        if (!follows && !own)
            || verb_takes_preposition(lex, &items[..k], &word, true)
            || locates_before
        {
            items[k].it = It::Func(Function::Prep);
        } else if follows && !open.is_empty() {
            // "… the book on the desk" puts the book there; it does not switch the book, or
            // the TV before it, on.
            items[k].it = It::Cue(open);
        }
    }
    // A one-word cue written after its slot ("{x} off") with a mention right after it is a
    // preposition: "get the pan off the stove" does not switch the stove off. So is one the
    // clause's verb has a pattern with: "drop the coffee off at table 2".
    for k in 0..items.len() {
        if !particle_like(lex, &items[k]) {
            continue;
        }
        let word = key(&items[k].text);
        if mention_follows(items, k)
            || verb_takes_preposition(lex, &items[..k], &word, false)
            || verb_has_particle(lex, &items[..k], &word)
        {
            items[k].it = It::Func(Function::Prep);
        }
    }
}

/// Whether one of a cue's slot-first patterns can take `o` in the slot written before it.
fn takes_before(lex: &Lexicon, senses: &[CueSense], o: ObjectId) -> bool {
    senses.iter().any(|&(p, q, first)| {
        let ph = &lex.phrases[p];
        first && ph.pre_slot[q].is_some_and(|s| ph.slot_objects[s].contains(&o))
    })
}

/// Whether the latest cue in `before` (in the same clause, with only mentions, determiners
/// and unknown words after it) has a pattern with the word `prep` after its first slot.
fn verb_takes_preposition(
    lex: &Lexicon,
    before: &[Item],
    prep: &str,
    across_pronouns: bool,
) -> bool {
    for x in before.iter().rev() {
        match &x.it {
            It::Cue(senses) => {
                if function_at(&[x.text.as_str()]) == Some((Function::Prep, 1)) {
                    return false;
                }
                return senses
                    .iter()
                    .any(|&(p, pat, _)| lex.phrases[p].trailing[pat].iter().any(|w| w == prep));
            }
            It::Mention { .. } | It::Unknown { .. } | It::Func(Function::Det) | It::Ignored => {}
            // "put it back in the fridge"
            It::Func(Function::Pronoun | Function::Filler) if across_pronouns => {}
            _ => return false,
        }
    }
    false
}

/// Whether `x` is a one-word cue written only after its slot ("{x} off"), which may as well be
/// a particle or a preposition.
fn particle_like(lex: &Lexicon, x: &Item) -> bool {
    let It::Cue(senses) = &x.it else {
        return false;
    };
    !x.text.contains(' ')
        && senses
            .iter()
            .all(|&(p, pat, first)| first && !lex.phrases[p].open_after[pat])
}

/// Whether the latest cue in `before`, past coordinated objects with their particles ("turn
/// the faucet off and the TV …"), has a pattern ending in the particle `word` ("turn {x} on").
fn verb_has_particle(lex: &Lexicon, before: &[Item], word: &str) -> bool {
    for x in before.iter().rev() {
        match &x.it {
            // Another particle-like cue ("… the faucet off and the TV on"): look past it.
            It::Cue(_) if particle_like(lex, x) => {}
            It::Cue(senses) => {
                return senses
                    .iter()
                    .any(|&(p, pat, _)| lex.phrases[p].particles[pat].iter().any(|w| w == word));
            }
            It::Mention { .. }
            | It::Func(Function::Det | Function::Prep | Function::And)
            | It::Ignored => {}
            _ => return false,
        }
    }
    false
}

/// "the lights in the hall": a mention several objects share, followed by a preposition and
/// words the lexicon does not know, is the one object whose spoken name has those words
/// ("hall light"); the modifier's words are then accounted for.
fn narrow_by_modifier(lex: &Lexicon, items: &mut [Item]) {
    for k in 0..items.len() {
        let It::Mention { ids, .. } = &items[k].it else {
            continue;
        };
        // A one-word cue may stand between: "lights off in the hall".
        let gap = usize::from(
            matches!(items.get(k + 1).map(|x| &x.it), Some(It::Cue(_)))
                && !items[k + 1].text.contains(' '),
        );
        if ids.len() < 2
            || !matches!(
                items.get(k + 1 + gap).map(|x| &x.it),
                Some(It::Func(Function::Prep))
            )
        {
            continue;
        }
        let mut end = k + 2 + gap;
        while matches!(items.get(end).map(|x| &x.it), Some(It::Func(Function::Det))) {
            end += 1;
        }
        let start = end;
        // Unknown words, or a name part of the same objects ("hall" of the hall light).
        let head = ids.clone();
        while match items.get(end).map(|x| &x.it) {
            Some(It::Unknown { .. }) => true,
            Some(It::Mention { ids: part, .. }) => part.iter().all(|o| head.contains(o)),
            _ => false,
        } {
            end += 1;
        }
        if start == end {
            continue;
        }
        let words: Vec<String> = items[start..end].iter().map(|x| key(&x.text)).collect();
        let fitting: Vec<ObjectId> = ids
            .iter()
            .copied()
            .filter(|&o| lex.spoken_has(o, &words))
            .collect();
        if fitting.len() != 1 {
            continue;
        }
        if let It::Mention { ids, .. } = &mut items[k].it {
            *ids = fitting;
        }
        for x in &mut items[k + 1 + gap..end] {
            x.it = It::Ignored;
        }
    }
}

/// "leave the fridge alone", "leave the hall light as it is", "let it be", "the window is
/// open, leave it": a verb of leaving (`[discourse] leaving`), its object, and what says the
/// thing stays as it is (`left_as_is`) or, for a pronoun, nothing more in the clause. The
/// clause asks nothing of the thing — not to move away from it, not its state negated — so its
/// items are [`It::Ignored`], as a request taken back is.
fn left_as_is(items: &mut [Item]) {
    let d = crate::vocab::discourse();
    let ends = |x: Option<&Item>| {
        x.is_none_or(|x| {
            matches!(
                x.it,
                It::Stop
                    | It::Comma
                    | It::Func(Function::And | Function::Then | Function::Or | Function::Otherwise)
            )
        })
    };
    for k in 0..items.len() {
        if crate::items::phrase_at(items, k, &d.leaving) != Some(1) {
            continue;
        }
        let pronoun = matches!(
            items.get(k + 1).map(|x| &x.it),
            Some(It::Func(Function::Pronoun))
        );
        // The object: a pronoun, or the mentions of a noun group (unknown words in it may be
        // a part the scenario lacks, "the fridge door", or the word that says "as it is").
        let group = if pronoun {
            k + 2
        } else {
            mention_group_end(items, k + 1)
        };
        let Some(last) = items[k + 1..group]
            .iter()
            .rposition(|x| matches!(x.it, It::Mention { .. } | It::Func(Function::Pronoun)))
            .map(|p| k + 1 + p)
        else {
            continue;
        };
        let as_is = (last + 1..=group).find_map(|j| {
            crate::items::phrase_at(items, j, &d.left_as_is)
                .map(|n| j + n)
                .filter(|&e| ends(items.get(e)))
        });
        let end = match as_is {
            Some(e) => e,
            None if pronoun && ends(items.get(group)) => group,
            None => continue,
        };
        for x in &mut items[k..end] {
            x.it = It::Ignored;
        }
    }
}

/// What the speaker takes back is not a request: "water instead of coffee" / "rather than
/// coffee" (the mentions after it), "tea, I mean coffee" (the mention before it), and a
/// sentence that starts by rejecting things before its request ("Not the chips, bring the
/// yogurt"). Those items become [`It::Ignored`], so they are accounted for but ask nothing.
fn drop_unwanted(items: &mut [Item]) {
    let mut k = 0;
    while k < items.len() {
        match items[k].it {
            It::Func(Function::Instead) => {
                let end = mention_group_end(items, k + 1);
                for x in &mut items[k..end] {
                    x.it = It::Ignored;
                }
                k = end.max(k + 1);
                continue;
            }
            // "the hall light doesn't need to be on": said of its subject, it is a negation of
            // what follows ("no need to close the curtain" withdraws a request instead).
            It::Func(Function::Unneeded)
                if k > 0 && matches!(items[k - 1].it, It::Mention { .. }) =>
            {
                items[k].it = It::Func(Function::Not);
                k += 1;
                continue;
            }
            It::Func(Function::Unneeded) => {
                // Up to the clause's end, or to an `and`/`then` that starts another request.
                let mut end = k + 1;
                while end < items.len() {
                    match (&items[end].it, items.get(end + 1).map(|x| &x.it)) {
                        (It::Stop | It::Comma | It::Func(Function::Then), _) => break,
                        (It::Func(Function::And), Some(It::Cue(_))) => break,
                        _ => end += 1,
                    }
                }
                for x in &mut items[k..end] {
                    x.it = It::Ignored;
                }
                k = end;
                continue;
            }
            It::Func(Function::Correction) => {
                // The noun group right before (a comma may sit between).
                let mut j = k;
                while j > 0 && matches!(items[j - 1].it, It::Comma) {
                    j -= 1;
                }
                let mut start = j;
                while start > 0
                    && matches!(
                        items[start - 1].it,
                        It::Mention { .. } | It::Unknown { .. } | It::Func(Function::Det)
                    )
                {
                    start -= 1;
                }
                let corrects = items[start..j]
                    .iter()
                    .any(|x| matches!(x.it, It::Mention { .. } | It::Unknown { .. }));
                let from = if corrects { start } else { k };
                for x in &mut items[from..=k] {
                    x.it = It::Ignored;
                }
            }
            It::Func(Function::Not)
                if items[k].text == "not" && (k == 0 || matches!(items[k - 1].it, It::Stop)) =>
            {
                // "Not the chips, …", "Not on the bar, …".
                let mut from = k + 1;
                while matches!(
                    items.get(from).map(|x| &x.it),
                    Some(It::Func(Function::Prep))
                ) {
                    from += 1;
                }
                let end = mention_group_end(items, from);
                if end > from && matches!(items.get(end).map(|x| &x.it), Some(It::Comma)) {
                    for x in &mut items[k..end] {
                        x.it = It::Ignored;
                    }
                    k = end;
                    continue;
                }
            }
            _ => {}
        }
        k += 1;
    }
}

/// "stop holding the chips", "quit running the AC": a verb of stopping right before another cue
/// negates it (it is not a request of its own).
fn stopping_is_negation(items: &mut [Item]) {
    for k in 0..items.len().saturating_sub(1) {
        let stops = matches!(items[k].text.as_str(), "stop" | "quit" | "cease");
        if stops && matches!(items[k + 1].it, It::Cue(_)) {
            items[k].it = It::Func(Function::Not);
        }
    }
}

/// "table one hasn't got its dessert yet", "the floor isn't clean yet": what is not so *yet*
/// is still wanted, so the statement asks for it, not against it.
fn not_yet_is_pending(items: &mut [Item]) {
    let boundary = |x: &Item| matches!(x.it, It::Stop | It::Comma);
    for run in crate::items::clauses(items, boundary) {
        let (start, end) = (run.start, run.end);
        let yet = items[start..end].iter().rposition(|x| x.text == "yet");
        if let Some(y) = yet {
            let nots: Vec<usize> = (start..start + y)
                .filter(|&k| matches!(items[k].it, It::Func(Function::Not)))
                .collect();
            // Only in a statement about something ("the floor isn't …"), not in a command
            // ("don't turn the AC on yet").
            let said_of = nots.first().is_some_and(|&n| {
                items[start..n]
                    .iter()
                    .any(|x| matches!(x.it, It::Mention { .. } | It::Func(Function::Pronoun)))
            });
            if nots.len() == 1 && said_of {
                items[nots[0]].it = It::Ignored;
            }
        }
    }
}
