//! Frames → formulas. For each frame, every candidate phrase is tried: mentions take the slots
//! their objects fit (a mention after a preposition prefers the last slot), consecutive
//! mentions of one slot form a coordination ("chips or fries"), a slot already taken starts a
//! new segment ("chips to table one and milk to table two"), and a slot left empty is filled
//! from a neighbouring segment, a pronoun's antecedent, an earlier mention, or the only object
//! that fits it. The best-filled candidate wins; a negated frame negates each of its literals.

use crate::formula::F;
use crate::frames::{Arg, Frame, Join};
use crate::lexicon::{Lexicon, Phrase};
use crate::template::{Arg as TArg, Template};
use obtea_scenario::{ObjectId, Scenario};
use std::collections::BTreeSet;

/// Pattern words that say where something comes from (keys).
const SOURCE_WORDS: &[&str] = &["from", "out", "off"];

/// One slot filling: objects joined by `or` (true) or `and`.
#[derive(Clone, Debug)]
struct Group {
    ids: Vec<ObjectId>,
    or: bool,
}

#[derive(Clone, Debug)]
struct Segment {
    slots: Vec<Option<Group>>,
    join: Join,
    either: bool,
}

/// What resolving a frame gave.
#[derive(Clone, Debug, Default)]
pub(crate) struct Resolved {
    pub formula: Option<F>,
    /// Mentions that fit no slot of the chosen phrase.
    pub unused: Vec<std::ops::Range<usize>>,
    /// A slot nothing filled: the objects it could be.
    pub missing: Option<Vec<ObjectId>>,
    /// A mention that stays ambiguous in its slot: the objects it could be.
    pub ambiguous: Option<Vec<ObjectId>>,
    /// A frame without a cue that several meanings fit equally well ("coffee": make it, hold
    /// it, …): each of them, to offer as options.
    pub meanings: Vec<F>,
    /// The frame has a cue but no mention, pronoun or fixed meaning: it asked for nothing.
    pub empty: bool,
    pub used_objects: Vec<ObjectId>,
}

struct Attempt {
    score: (bool, usize, usize, usize, i64, i64),
    resolved: Resolved,
}

/// The slot an argument takes in `p`, by type; a located mention prefers the last fitting slot.
fn slot_of(p: &Phrase, a: &Arg) -> Option<usize> {
    let fits: Vec<usize> = (0..p.slot_objects.len())
        .filter(|&s| a.ids.iter().any(|o| p.slot_objects[s].contains(o)))
        .collect();
    if fits.is_empty() {
        return None;
    }
    Some(if a.located {
        *fits.last().unwrap()
    } else {
        fits[0]
    })
}

/// Resolves `frame` (index `fi` of `all`) with the lexicon.
pub(crate) fn resolve(sc: &Scenario, lex: &Lexicon, all: &[Frame], fi: usize) -> Resolved {
    let frame = &all[fi];
    let candidates: Vec<(usize, Option<usize>)> = if frame.senses.is_empty() {
        (0..lex.phrases.len()).map(|p| (p, None)).collect()
    } else {
        frame
            .senses
            .iter()
            .map(|&(p, pat, _)| (p, Some(pat)))
            .collect()
    };
    let mut best: Option<Attempt> = None;
    let mut seen_templates: Vec<&Template> = Vec::new();
    for (pi, pat) in candidates {
        let p = &lex.phrases[pi];
        if frame.senses.is_empty() {
            // Without a cue, only plain positive meanings are guessed, each once, and only
            // those with a slot for the mentions ("candle" is not a request to stand up).
            if !matches!(p.template, Template::Atom(..))
                || p.slot_objects.is_empty()
                || seen_templates.contains(&&p.template)
            {
                continue;
            }
            seen_templates.push(&p.template);
        }
        let Some(at) = attempt(sc, all, fi, p, pat) else {
            continue;
        };
        if frame.senses.is_empty() && (!at.score.0 || at.score.1 == 0) {
            continue;
        }
        if best.as_ref().is_none_or(|b| at.score > b.score) {
            best = Some(at);
        } else if frame.senses.is_empty() && best.as_ref().is_some_and(|b| at.score == b.score) {
            // Two meanings fit the mentions equally well: ask.
            if let Some(b) = best.as_mut() {
                b.resolved
                    .ambiguous
                    .get_or_insert_with(|| b.resolved.used_objects.clone());
                if b.resolved.meanings.is_empty() {
                    b.resolved.meanings.extend(b.resolved.formula.clone());
                }
                b.resolved.meanings.extend(at.resolved.formula);
            }
        }
    }
    match best {
        Some(b) => b.resolved,
        None => Resolved {
            unused: frame
                .args
                .iter()
                .filter(|a| !a.pronoun)
                .map(|a| a.span.clone())
                .collect(),
            empty: frame.args.is_empty(),
            ..Default::default()
        },
    }
}

/// One reading of `frame` with phrase `p` (pattern `pat`, `None` without a cue): the mentions'
/// slots, their segments, empty slots filled, then the formula and the score that ranks it
/// among the frame's other readings.
fn attempt(
    sc: &Scenario,
    all: &[Frame],
    fi: usize,
    p: &Phrase,
    pat: Option<usize>,
) -> Option<Attempt> {
    let frame = &all[fi];
    if let Some(pi) = pat {
        if !p.particles[pi].iter().all(|w| frame.words.contains(w)) {
            return None;
        }
    }
    // A pattern written with its object's name ("pick up knife"), said with a determiner or
    // another name of it: the mention of that object is the pattern's word, said.
    let fixed = match pat.and_then(|pi| p.fixed[pi]) {
        Some(o) => Some(
            frame
                .args
                .iter()
                .find(|a| !a.pronoun && a.ids == [o])?
                .span
                .clone(),
        ),
        None => None,
    };
    let n = p.slot_objects.len();
    let mut resolved = Resolved::default();
    let (mut roles, pronoun_groups) = roles(all, fi, p, pat);
    let seg = segments(frame, p, pat, &mut roles, &pronoun_groups, &mut resolved);
    if let Some(span) = &fixed {
        resolved.unused.retain(|u| u != span);
    }
    let Segmented {
        mut segments,
        used,
        splits,
    } = seg;
    let fill = fill_empty_slots(all, fi, p, pat, &mut segments, used, &mut resolved);
    let mut complete = fill.complete;
    // A mention after a preposition in the last of several slots ("not on the bar").
    let located_last = frame
        .args
        .iter()
        .zip(&roles)
        .filter(|(a, r)| a.located && n >= 2 && **r == Some(n - 1))
        .count();
    let trailing_hits = pat.map_or(0, |pi| {
        p.trailing[pi]
            .iter()
            .filter(|w| frame.words.contains(w))
            .count()
    }) + fixed.is_some() as usize;
    // An ellipsis is a guess, so a reading without one is preferred; but objects named with no
    // request of their own before a request without a cue ("I'm at table 1. A coffee, please")
    // were said for it: there the reading that uses them is preferred.
    let ellipsis_score =
        if (frame.senses.is_empty() || for_speaker(frame)) && all[..fi].iter().any(is_context) {
            fill.ellipsis
        } else {
            -fill.ellipsis
        } + fill.spoken_place as i64;
    if used == 0 && n > 0 && takes_none_named(sc, frame, p) {
        complete = false;
    }
    if !complete {
        resolved.empty = used == 0 && frame.args.iter().all(|a| !a.pronoun);
        let score = (false, used, trailing_hits, 0, -fill.ellipsis, -splits);
        return Some(Attempt { score, resolved });
    }
    let denial = pat.is_some_and(|pi| p.denies[pi]);
    let formula = instantiate_segments(sc, frame, p, denial, &segments, &mut resolved)?;
    resolved.formula = Some(formula);
    let fixed = if n > 0 { 0 } else { 1 };
    Some(Attempt {
        score: (
            true,
            used + fixed,
            trailing_hits,
            located_last,
            ellipsis_score,
            -splits,
        ),
        resolved,
    })
}

/// The slot each argument of frame `fi` takes in `p` (`None`: none), and for a pronoun that
/// takes one, its antecedent group.
fn roles(
    all: &[Frame],
    fi: usize,
    p: &Phrase,
    pat: Option<usize>,
) -> (Vec<Option<usize>>, Vec<Option<Group>>) {
    let frame = &all[fi];
    let n = p.slot_objects.len();
    let says_source = says_source(p, pat);
    let mut roles: Vec<Option<usize>> = frame
        .args
        .iter()
        .map(|a| {
            if a.pronoun || (a.source && !says_source) {
                None
            } else {
                slot_of(p, a)
            }
        })
        .collect();
    let explicit: BTreeSet<usize> = roles.iter().flatten().copied().collect();
    // A pronoun takes the first slot no mention filled; its antecedent is the latest earlier
    // mention group that fits.
    let mut pronoun_groups: Vec<Option<Group>> = vec![None; frame.args.len()];
    for (k, a) in frame.args.iter().enumerate() {
        if !a.pronoun {
            continue;
        }
        let free = (0..n).find(|s| !explicit.contains(s) && p.slot_objects[*s].len() > 1);
        if let Some(s) = free {
            if let Some(g) = antecedent(all, fi, k, &p.slot_objects[s]) {
                roles[k] = Some(s);
                pronoun_groups[k] = Some(g);
            }
        }
    }
    (roles, pronoun_groups)
}

/// Whether pattern `pat` of `p` says where something comes from: a source ("from the fridge")
/// fills a slot only of such a pattern.
fn says_source(p: &Phrase, pat: Option<usize>) -> bool {
    pat.is_some_and(|pi| {
        p.trailing[pi]
            .iter()
            .chain(&p.particles[pi])
            .any(|w| SOURCE_WORDS.contains(&w.as_str()))
    })
}

/// The arguments grouped into segments (one request each), with how many took a slot and how
/// many segments started with nothing between the mentions to mark them.
struct Segmented {
    segments: Vec<Segment>,
    used: usize,
    splits: i64,
}

/// Groups of consecutive arguments with the same slot, then segments; arguments that take no
/// slot go to `resolved.unused` (a source the pattern does not take is understood, not unused).
fn segments(
    frame: &Frame,
    p: &Phrase,
    pat: Option<usize>,
    roles: &mut [Option<usize>],
    pronoun_groups: &[Option<Group>],
    resolved: &mut Resolved,
) -> Segmented {
    let n = p.slot_objects.len();
    let says_source = says_source(p, pat);
    let stray_source = |a: &Arg| a.source && !says_source;
    let mut segments: Vec<Segment> = Vec::new();
    let mut used = 0;
    let mut last_role: Option<usize> = None;
    let mut splits = 0i64;
    for (k, a) in frame.args.iter().enumerate() {
        // A place after a preposition whose slot is already filled, with no `and`/`or` before
        // it, is not a second request ("leave the magazine on the sofa" is not "leave the
        // magazine" and "leave the sofa"): it stays unused.
        if let Some(s) = roles[k] {
            let taken = segments.last().is_some_and(|seg| seg.slots[s].is_some());
            if a.located && taken && !a.conns.any() && pronoun_groups[k].is_none() {
                roles[k] = None;
            }
        }
        let Some(s) = roles[k] else {
            // A source no slot takes is where things come from: understood, asks nothing.
            if !a.pronoun && !stray_source(a) {
                resolved.unused.push(a.span.clone());
            }
            continue;
        };
        used += 1;
        let ids: Vec<ObjectId> = match &pronoun_groups[k] {
            Some(g) => g.ids.clone(),
            None => a
                .ids
                .iter()
                .copied()
                .filter(|o| p.slot_objects[s].contains(o))
                .collect(),
        };
        if ids.len() > 1 && pronoun_groups[k].is_none() && !a.every {
            resolved.ambiguous = Some(ids.clone());
        }
        let ids = if pronoun_groups[k].is_none() && !a.every {
            ids.into_iter().take(1).collect()
        } else {
            ids
        };
        let or = pronoun_groups[k].as_ref().is_some_and(|g| g.or);
        let listed =
            last_role == Some(s) && a.conns.any() && a.conns.is_list() && !segments.is_empty();
        // "a dessert plus either a yogurt or a coffee": "either" opens a coordination of its
        // own; "either the TV or the computer, plus the lamp": an `and` after an `or` list
        // ends it. Either way a new segment, joined by the connective.
        let or_group = segments
            .last()
            .and_then(|seg| seg.slots[s].as_ref())
            .is_some_and(|g| g.or);
        let opens = listed && (a.either || (or_group && a.conns.is_and()));
        let same_group = listed && !opens;
        if opens {
            let mut slots = vec![None; n];
            slots[s] = Some(Group { ids, or });
            segments.push(Segment {
                slots,
                join: a.conns.join(),
                either: a.either,
            });
        } else if same_group {
            let g = segments.last_mut().unwrap().slots[s].as_mut().unwrap();
            g.ids.extend(ids);
            g.or |= a.conns.is_or();
        } else if segments
            .last()
            .is_none_or(|seg| seg.slots[s].is_some() || a.conns.join() == Join::Then)
        {
            // A new request with nothing between the mentions to mark it ("a coffee for
            // table 3" read as "coffee" and "table 3"): the reading that relates them wins.
            if !segments.is_empty() && !a.conns.any() {
                splits += 1;
            }
            let mut slots = vec![None; n];
            slots[s] = Some(Group { ids, or });
            segments.push(Segment {
                slots,
                join: if segments.is_empty() {
                    Join::And
                } else {
                    a.conns.join()
                },
                either: a.either,
            });
        } else {
            let seg = segments.last_mut().unwrap();
            seg.slots[s] = Some(Group { ids, or });
            seg.either |= a.either;
        }
        last_role = Some(s);
    }
    if segments.is_empty() {
        segments.push(Segment {
            slots: vec![None; n],
            join: Join::And,
            either: false,
        });
    }
    Segmented {
        segments,
        used,
        splits,
    }
}

/// How the empty slots were filled: all of them (`complete`), by how many ellipses, and how
/// many with the place the speaker said they are at.
struct Filled {
    complete: bool,
    ellipsis: i64,
    spoken_place: usize,
}

/// Fills empty slots: from a neighbouring segment, the only object that fits, an earlier
/// mention (ellipsis) or the speaker's place. A slot left empty after a mention took another
/// one is reported in `resolved.missing`.
fn fill_empty_slots(
    all: &[Frame],
    fi: usize,
    p: &Phrase,
    pat: Option<usize>,
    segments: &mut [Segment],
    used: usize,
    resolved: &mut Resolved,
) -> Filled {
    let frame = &all[fi];
    let n = p.slot_objects.len();
    let mut out = Filled {
        complete: true,
        ellipsis: 0,
        spoken_place: 0,
    };
    let elided_subject = |s: usize| {
        frame.args.is_empty()
            && frame.conns.is_plain_and()
            && pat.is_some_and(|pi| p.pre_slot[pi] == Some(s))
    };
    for si in 0..segments.len() {
        for s in 0..n {
            if segments[si].slots[s].is_some() {
                continue;
            }
            let from_prev = (0..si).rev().find_map(|j| segments[j].slots[s].clone());
            let from_next = (si + 1..segments.len()).find_map(|j| segments[j].slots[s].clone());
            let fill = from_prev.or(from_next).or_else(|| {
                (p.slot_objects[s].len() == 1).then(|| Group {
                    ids: p.slot_objects[s].iter().copied().collect(),
                    or: false,
                })
            });
            let fill = match fill {
                Some(g) => Some(g),
                // "get the TV plugged in and switched on": the subject of the second
                // participle is the object of the first.
                None if used > 0 || elided_subject(s) => {
                    match antecedent(all, fi, 0, &p.slot_objects[s]) {
                        Some(g) => {
                            out.ellipsis += 1;
                            Some(g)
                        }
                        None => {
                            let g = speaker_place(all, fi, &p.slot_objects[s]);
                            out.spoken_place += usize::from(g.is_some());
                            g
                        }
                    }
                }
                None => None,
            };
            match fill {
                Some(g) => segments[si].slots[s] = Some(g),
                None => {
                    out.complete = false;
                    if used > 0 {
                        resolved.missing = Some(p.slot_objects[s].iter().copied().collect());
                    }
                }
            }
        }
    }
    out
}

/// A reading that takes none of the objects the request names, and fills its slots only with
/// the one object that fits them, is not what was asked ("move close the water table" is not
/// "close the curtain") unless that object is named after one of them, as a part or setting of
/// it ("turn the air conditioning down": the AC's temperature).
fn takes_none_named(sc: &Scenario, frame: &Frame, p: &Phrase) -> bool {
    if !frame.args.iter().any(|a| !a.pronoun && !a.source) {
        return false;
    }
    let name = |o: ObjectId| sc.objects[o as usize].name.to_lowercase();
    let named_after = p.slot_objects.iter().flatten().any(|&d| {
        frame
            .args
            .iter()
            .flat_map(|a| &a.ids)
            .any(|&o| o != d && name(d).contains(&name(o)))
    });
    !named_after
}

/// The formula of the filled segments: each instantiated and combined by its join; a negated
/// frame or a denying pattern ("I won't need …") negates each combination. `None` when no
/// combination instantiates.
fn instantiate_segments(
    sc: &Scenario,
    frame: &Frame,
    p: &Phrase,
    denial: bool,
    segments: &[Segment],
    resolved: &mut Resolved,
) -> Option<F> {
    let mut units: Vec<(Join, bool, F)> = Vec::new();
    let mut negated: Vec<F> = Vec::new();
    for seg in segments {
        let groups: Vec<Group> = seg.slots.iter().map(|g| g.clone().unwrap()).collect();
        for g in &groups {
            resolved.used_objects.extend(g.ids.iter().copied());
        }
        if frame.neg || denial {
            // "Don't bring A or B", "I won't need A or B": neither.
            for combo in combinations(&groups) {
                if let Some(f) = instantiate(sc, &p.template, &combo) {
                    negated.push(if frame.neg { F::not(f) } else { f });
                }
            }
        } else if let Some(f) = expand(sc, &p.template, &groups, 0, &mut Vec::new()) {
            units.push((seg.join, seg.either, f));
        }
    }
    let formula = if frame.neg || denial {
        F::and(negated)
    } else {
        crate::formula::combine(units)
    };
    (!formula.is_empty()).then_some(formula)
}

/// A frame of places only, without a cue or negation ("I'm at table 6"): context, not a request.
pub(crate) fn is_context(f: &Frame) -> bool {
    f.senses.is_empty() && !f.neg && !f.args.is_empty() && f.args.iter().all(|a| a.located)
}

/// The latest mention group before argument `k` of frame `fi` (this frame's earlier arguments
/// first, then earlier frames) whose objects fit `fits`.
fn antecedent(all: &[Frame], fi: usize, k: usize, fits: &BTreeSet<ObjectId>) -> Option<Group> {
    let mut args: Vec<&Arg> = all[..fi].iter().flat_map(|f| f.args.iter()).collect();
    args.extend(all[fi].args[..k].iter());
    let mut group: Vec<ObjectId> = Vec::new();
    let mut or = false;
    for a in args.iter().rev() {
        if a.pronoun {
            continue;
        }
        let ids: Vec<ObjectId> = a.ids.iter().copied().filter(|o| fits.contains(o)).collect();
        if ids.len() == 1 {
            group.insert(0, ids[0]);
            or |= a.conns.is_or();
            if !(a.conns.any() && a.conns.is_list()) {
                break;
            }
        } else if !group.is_empty() {
            break;
        }
    }
    (!group.is_empty()).then_some(Group { ids: group, or })
}

/// Whether the request is made for the speaker: "bring me …", "fetch us …", "could I get …"
/// (`frames` keeps a speaker subject as the word "i").
fn for_speaker(f: &Frame) -> bool {
    f.words
        .iter()
        .any(|w| matches!(w.as_str(), "i" | "me" | "us"))
}

/// Where the speaker said they are, for a request made to them ("fetch me a coffee") with no
/// place of its own or before it: the one place of the first later sentence of places only
/// ("… I'm at table 3").
fn speaker_place(all: &[Frame], fi: usize, fits: &BTreeSet<ObjectId>) -> Option<Group> {
    if !for_speaker(&all[fi]) {
        return None;
    }
    let f = all[fi + 1..].iter().find(|f| is_context(f))?;
    let [a] = f.args.as_slice() else { return None };
    let ids: Vec<ObjectId> = a.ids.iter().copied().filter(|o| fits.contains(o)).collect();
    (ids.len() == 1).then_some(Group { ids, or: false })
}

fn combinations(groups: &[Group]) -> Vec<Vec<ObjectId>> {
    let mut out: Vec<Vec<ObjectId>> = vec![vec![]];
    for g in groups {
        out = out
            .into_iter()
            .flat_map(|c| {
                g.ids.iter().map(move |&o| {
                    let mut c = c.clone();
                    c.push(o);
                    c
                })
            })
            .collect();
    }
    out
}

/// The template with each slot ranging over its group (slot 0 outermost).
fn expand(
    sc: &Scenario,
    t: &Template,
    groups: &[Group],
    s: usize,
    fixed: &mut Vec<ObjectId>,
) -> Option<F> {
    if s == groups.len() {
        return instantiate(sc, t, fixed);
    }
    let mut parts = Vec::new();
    for &o in &groups[s].ids {
        fixed.push(o);
        if let Some(f) = expand(sc, t, groups, s + 1, fixed) {
            parts.push(f);
        }
        fixed.pop();
    }
    match parts.len() {
        0 => None,
        1 => parts.pop(),
        _ if groups[s].or => Some(F::or(parts)),
        _ => Some(F::and(parts)),
    }
}

pub(crate) fn instantiate(sc: &Scenario, t: &Template, objs: &[ObjectId]) -> Option<F> {
    Some(match t {
        Template::Atom(p, args) => {
            let ids: Vec<ObjectId> = args
                .iter()
                .map(|a| match a {
                    TArg::Slot(i) => objs[*i],
                    TArg::Object(o) => *o,
                })
                .collect();
            F::Lit(sc.atom_id(*p, &ids)?)
        }
        Template::Not(x) => F::not(instantiate(sc, x, objs)?),
        Template::And(v) => F::and(
            v.iter()
                .map(|x| instantiate(sc, x, objs))
                .collect::<Option<Vec<_>>>()?,
        ),
        Template::Or(v) => F::or(
            v.iter()
                .map(|x| instantiate(sc, x, objs))
                .collect::<Option<Vec<_>>>()?,
        ),
    })
}
