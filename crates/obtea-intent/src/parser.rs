//! The deterministic compositional parser: tokens → items (mention detection) → frames
//! (clause structure) → per-frame formulas → one formula, checked by the scenario's goal
//! checker like any LLM answer. It never guesses: a name the scenario lacks, a slot nothing
//! fills or a mention that stays ambiguous becomes a [`Clarification`].

use crate::formula::{combine, F};
use crate::frames::{frames, Join};
use crate::items::It;
use crate::lexicon::Lexicon;
use crate::resolve::{is_context, resolve};
use crate::scan::scan;
use crate::steps::drop_steps;
use crate::unread::{
    clause_of, clause_of_span, not_understood, opens_clause, said_by_goal, survey_items,
    unknown_object_question, Survey,
};
use crate::vocab::Function;
use crate::words::tokenize;
use obtea_scenario::{AtomId, Goal, ObjectId, Scenario};
use std::collections::BTreeSet;
use std::ops::Range;

/// Why the parser asks instead of answering.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ClarifyReason {
    /// The instruction names something the scenario does not have.
    UnknownObject,
    /// A request lacks an object ("bring me a coffee": where to?).
    MissingArgument,
    /// A name fits several objects ("the table").
    Ambiguous,
    /// Nothing in the instruction maps to a goal.
    NoGoal,
}

/// A question back to the user, with the closest options the scenario offers.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Clarification {
    pub reason: ClarifyReason,
    pub question: String,
    /// Object names (or goal literals) to choose from, closest first.
    pub options: Vec<String>,
    /// Where in the instruction the problem is (byte range).
    pub span: Option<Range<usize>>,
}

/// What the parser made of an instruction.
#[derive(Clone, Debug)]
pub struct Parse {
    /// The goal text (call form), when the parser found one and has no question.
    pub goal_text: Option<String>,
    /// The checked goal (`goal_text` through the scenario's checker).
    pub goal: Option<Goal>,
    pub clarification: Option<Clarification>,
    /// Share of the instruction's content words the parse used, 0–1.
    pub confidence: f64,
    /// Spans of words the parse did not use (byte ranges into the instruction).
    pub unaccounted: Vec<Range<usize>>,
    /// The parts of the instruction the goal does not cover, one phrase per clause (byte
    /// ranges): each unused word with the words between it and the clause's other unused
    /// ones, and a negation right before them ("don't make it too cold").
    pub not_understood: Vec<Range<usize>>,
    /// Whether the parse accounts for the whole request: no question, no unused mention, no
    /// unknown word in an object or action position.
    pub complete: bool,
    /// Objects the instruction mentions (for candidate atoms and the "names none" feedback).
    pub mentioned: Vec<ObjectId>,
    /// Predicates of the phrases the instruction uses.
    pub cued_atoms: Vec<AtomId>,
    /// Words read through lexical knowledge (spelling, WordNet), with why.
    pub readings: Vec<crate::knowledge::Reading>,
}

impl Parse {
    /// A parse that is the checked `goal` (written `text`) and nothing else: a meaning the
    /// user chose in answer to a question.
    pub fn of_goal(text: String, goal: Goal) -> Parse {
        Parse {
            goal_text: Some(text),
            goal: Some(goal),
            clarification: None,
            confidence: 1.0,
            unaccounted: Vec::new(),
            not_understood: Vec::new(),
            complete: true,
            mentioned: Vec::new(),
            cued_atoms: Vec::new(),
            readings: Vec::new(),
        }
    }
}

/// Parses `text` for `sc`: a described state as the goal that undoes it, else as said, and when
/// that leaves a question or words unused, once more with the words lexical knowledge reads
/// ([`crate::reread`]).
pub fn parse(sc: &Scenario, lex: &Lexicon, text: &str) -> Parse {
    let mut tokens = crate::compounds::join_split_words(lex, text, tokenize(text));
    if let Some(wn) = &crate::knowledge::resources().wordnet {
        tokens = crate::compounds::join_other_compounds(wn, lex, tokens);
    }
    let read = |t: &[crate::words::Token]| read_tokens(sc, lex, text, t);
    crate::real_words::reread_real_words(lex, &tokens, read(&tokens), read)
}

/// [`parse`] of the tokens after the compounds are joined: a described state, else as said,
/// else with knowledge.
fn read_tokens(sc: &Scenario, lex: &Lexicon, text: &str, tokens: &[crate::words::Token]) -> Parse {
    let tokens = tokens.to_vec();
    if let Some(p) = crate::reread::described_state(sc, lex, text, &tokens) {
        return p;
    }
    let plain = parse_tokens(sc, lex, text, &tokens, true);
    // A sentence about the place alone ("it's freezing in here"): what the scenario offers
    // against it ([`crate::ambient`]).
    // A use of an appliance the parse asks about ("I want to watch TV"): it on; a want of
    // what one gives ("I'm dying for a coffee"): it on ([`crate::uses`]).
    if plain.goal.is_none() || plain.clarification.is_some() {
        if let Some(wn) = &crate::knowledge::resources().wordnet {
            let read = crate::ambient::ambient_goal(sc, lex, wn, &tokens)
                .or_else(|| crate::uses::use_goal(sc, lex, wn, &tokens))
                .or_else(|| crate::uses::wanted_goal(sc, lex, wn, &tokens))
                .or_else(|| crate::ambient::through_goal(sc, lex, wn, &tokens));
            if let Some(p) = read {
                return p;
            }
        }
    }
    if plain.complete {
        return crate::reread::respelled(sc, lex, text, &tokens, plain);
    }
    let read = crate::reread::with_knowledge(sc, lex, text, &tokens, plain);
    // A soiled surface knowledge left a question ("the table is covered in crumbs"): it clean
    // ([`crate::soiling`]).
    if read.goal.is_none() || read.clarification.is_some() {
        if let Some(wn) = &crate::knowledge::resources().wordnet {
            if let Some(p) = crate::soiling::soiled_goal(sc, lex, wn, &tokens) {
                return p;
            }
        }
    }
    read
}

/// Parses the (possibly rewritten) `tokens` of `text`: the items' unknown words and
/// mentions, each frame's resolved formula, the alternatives folded in, then the goal checked.
/// `stated`: whether a sentence stating a state is read as such (not after knowledge rewrote a
/// described state into the request it says).
pub(crate) fn parse_tokens(
    sc: &Scenario,
    lex: &Lexicon,
    text: &str,
    tokens: &[crate::words::Token],
    stated: bool,
) -> Parse {
    let items = scan(lex, tokens);
    let mut fr = frames(lex, &items);
    if !stated {
        fr.iter_mut().for_each(|f| f.described = None);
    }
    let mut survey = survey_items(sc, lex, &items);
    let mut units = resolve_frames(sc, lex, text, &fr, &mut survey);
    let mut goal_formula = if units.requests.is_empty() {
        None
    } else {
        Some(combine(drop_steps(sc, std::mem::take(&mut units.requests))))
    };
    for (x, own, alt) in units.alternatives {
        goal_formula = Some(match goal_formula {
            None => alt,
            Some(g) => widen_by_alternative(sc, g, &x, &own, &alt),
        });
    }
    let Survey {
        mentioned,
        mut unaccounted,
        mut clarification,
        fallback,
        content,
        blocking,
    } = survey;
    if clarification.is_none() {
        let guessed = |k: usize| {
            let clause = clause_of(&items, k);
            units
                .guessed
                .iter()
                .any(|span| clause_of_span(&items, span) == Some(clause.clone()))
        };
        clarification = fallback
            .iter()
            .find(|&&k| goal_formula.is_none() || guessed(k))
            .map(|&k| unknown_object_question(sc, lex, &items, k));
    }
    if goal_formula.is_none() && clarification.is_none() {
        clarification = Some(Clarification {
            reason: ClarifyReason::NoGoal,
            question: "I could not find a goal in this instruction. What should the robot achieve?"
                .into(),
            options: mentioned
                .iter()
                .map(|&o| sc.objects[o as usize].name.clone())
                .collect(),
            span: None,
        });
    }
    let (goal_text, goal) = match (&goal_formula, &clarification) {
        (Some(f), None) => {
            let t = f.text(sc);
            let g = sc.parse_goal(&t).ok();
            (Some(t), g)
        }
        _ => (None, None),
    };
    if goal_text.is_some() && goal.is_none() && clarification.is_none() {
        clarification = Some(Clarification {
            reason: ClarifyReason::NoGoal,
            question: "The request contradicts itself. What should the robot achieve?".into(),
            options: vec![],
            span: None,
        });
    }
    let accounted = content.saturating_sub(unaccounted.len()).min(content);
    let confidence = if content == 0 {
        0.0
    } else {
        accounted as f64 / content as f64
    };
    unaccounted.sort_by_key(|r| r.start);
    unaccounted.dedup();
    // A word the goal does say after all is understood: a mention of an object in it ("I'm
    // done with the computer, turn it off"), a cue split from its particle whose predicate is
    // in it ("switch it off").
    let in_goal = goal_formula.as_ref().map_or_else(Vec::new, |f| {
        let mut v = Vec::new();
        f.atoms(&mut v);
        v
    });
    let said = |x: &crate::items::Item| said_by_goal(sc, lex, &in_goal, x);
    let not_understood = not_understood(&items, &unaccounted, &said);
    // "… and pop it on table 1": an imperative whose verb is unknown and whose objects went
    // into no goal is a request not understood, not a scene word: ask rather than plan the rest.
    if clarification.is_none() && goal.is_some() {
        let unread_request = not_understood.iter().find(|r| {
            let inside = |x: &crate::items::Item| r.start <= x.span.start && x.span.end <= r.end;
            let verb = items.iter().enumerate().any(|(k, x)| {
                inside(x)
                    && matches!(x.it, It::Unknown { action: true, .. })
                    && !crate::vocab::is_past(&x.text.to_lowercase())
                    && opens_clause(&items, k)
            });
            let object = items.iter().any(|x| {
                inside(x) && matches!(x.it, It::Mention { .. } | It::Func(Function::Pronoun))
            });
            verb && object
        });
        if let Some(r) = unread_request {
            clarification = Some(not_understood_question(
                text,
                r.clone(),
                "I do not know what \"{}\" asks for.",
            ));
        }
    }
    // "Sweep the floors, and the chairs need doing too": a thing a request names that the goal
    // does not use is a request not understood; ask rather than plan the rest. (A described
    // state read as the request that undoes it, `!stated`, says the other things as its
    // setting: "the bar is empty now but the AC is still on".)
    if stated && clarification.is_none() && goal.is_some() {
        let lost = crate::unread::lost_thing(sc, &items, &units.unused, &in_goal);
        if let Some(r) = lost {
            clarification = Some(not_understood_question(
                text,
                r,
                "I do not know what to do with \"{}\".",
            ));
        }
    }
    let complete =
        clarification.is_none() && goal.is_some() && units.unused_count == 0 && !blocking;
    Parse {
        goal: if clarification.is_none() { goal } else { None },
        goal_text,
        clarification,
        confidence,
        unaccounted,
        not_understood,
        complete,
        mentioned,
        cued_atoms: units.cued_atoms,
        readings: Vec::new(),
    }
}

/// The question for the part `r` of `text` a request did not make understood: `what` with
/// that part in place of its `{}`, then what the robot should achieve.
fn not_understood_question(text: &str, r: Range<usize>, what: &str) -> Clarification {
    let said = obtea_logic::echo(&text[r.clone()]);
    Clarification {
        reason: ClarifyReason::NoGoal,
        question: format!(
            "{} What should the robot achieve?",
            what.replacen("{}", &said, 1)
        ),
        options: vec![],
        span: Some(r),
    }
}

/// The frames' formulas: requests with their joins, alternatives ("if there is no X, Y": the
/// objects replaced, the alternative's own objects, its formula), the atoms cued, and how many
/// mentions fit no slot.
struct Resolution {
    requests: Vec<(Join, bool, F)>,
    alternatives: Vec<(Vec<ObjectId>, Vec<ObjectId>, F)>,
    cued_atoms: Vec<AtomId>,
    unused_count: usize,
    /// Spans of the mentions of request frames with a cue that fit none of its slots.
    unused: Vec<Range<usize>>,
    /// Spans of the mentions of frames without a cue that gave a formula: readings guessed
    /// from the mentions alone.
    guessed: Vec<Range<usize>>,
}

/// Resolves every frame that asks for something; a frame's question (ambiguous meaning or
/// object, missing argument) goes to `survey.clarification` unless one is there already.
fn resolve_frames(
    sc: &Scenario,
    lex: &Lexicon,
    text: &str,
    fr: &[crate::frames::Frame],
    survey: &mut Survey,
) -> Resolution {
    let mut out = Resolution {
        requests: Vec::new(),
        alternatives: Vec::new(),
        cued_atoms: Vec::new(),
        unused_count: 0,
        unused: Vec::new(),
        guessed: Vec::new(),
    };
    // A stated state ("The microwave is still open.") beside a request is its setting; alone,
    // it is what the speaker wants undone (or, with no sign it is unwanted, a question).
    let requests = |f: &crate::frames::Frame| {
        !(f.merged || f.narrated || is_context(f) || f.described.is_some())
            && !(f.senses.is_empty() && f.args.is_empty() && !f.neg)
    };
    let alone = !fr.iter().any(requests);
    // The join of a frame that says nothing passes to the next one ("…, or the AC isn't set
    // low": the `or` was written before the frame that took no meaning).
    let mut carry = Join::And;
    for (fi, f) in fr.iter().enumerate() {
        if f.described.is_some() && !alone {
            continue;
        }
        carry = carry.min(f.conns.join());
        // "I'm at table 6": a place with no request is context (kept for ellipsis).
        let context = is_context(f) || (f.senses.is_empty() && f.args.is_empty() && !f.neg);
        if f.merged || f.narrated || context {
            continue;
        }
        let mut r = resolve(sc, lex, fr, fi);
        if r.formula.is_none() && f.instead_of.as_ref().is_some_and(|x| !x.is_empty()) {
            // An alternative whose words read as a cue its objects do not fit ("if you're out
            // of yogurt, coffee works"): the alternative is its objects alone.
            let mut bare = fr.to_vec();
            bare[fi].senses.clear();
            bare[fi].cue_span = None;
            let rb = resolve(sc, lex, &bare, fi);
            if rb.formula.is_some() {
                r = rb;
            }
        }
        out.unused_count += r.unused.len();
        if !f.senses.is_empty() {
            out.unused.extend(r.unused.iter().cloned());
        }
        survey.unaccounted.extend(r.unused.iter().cloned());
        if r.empty {
            if let Some(s) = &f.cue_span {
                survey.unaccounted.push(s.clone());
            }
            continue;
        }
        if survey.clarification.is_none() && f.instead_of.is_none() {
            survey.clarification = frame_question(sc, text, f, &r);
        }
        let Some(formula) = r.formula else {
            // A request whose objects fit none of its meanings ("clean it" where "it" is the
            // yogurt) is reported as not understood rather than dropped unseen. It does not
            // make the parse incomplete: such cue words are often incidental ("it looks like
            // it could use …", "keep it tidy").
            if let Some(s) = &f.cue_span {
                survey.unaccounted.push(s.clone());
            }
            continue;
        };
        let formula = match f.described {
            None => formula,
            Some(complaint) => {
                let undone = crate::formula::undo(sc, &formula);
                match undone {
                    Some(u) if complaint => u,
                    _ => {
                        if survey.clarification.is_none() {
                            survey.clarification = Some(Clarification {
                                reason: ClarifyReason::Ambiguous,
                                question: format!(
                                    "You said \"{}\". Should the robot change that?",
                                    obtea_logic::echo(stated_text(text, f))
                                ),
                                options: undone
                                    .iter()
                                    .chain([&formula])
                                    .map(|g| g.text(sc))
                                    .collect(),
                                span: f.cue_span.clone(),
                            });
                        }
                        continue;
                    }
                }
            }
        };
        formula.atoms(&mut out.cued_atoms);
        if f.senses.is_empty() {
            out.guessed.extend(f.args.iter().map(|a| a.span.clone()));
        }
        match &f.instead_of {
            Some(x) if !x.is_empty() => {
                let own: Vec<ObjectId> = f.args.iter().flat_map(|a| a.ids.clone()).collect();
                out.alternatives.push((x.clone(), own, formula));
            }
            _ => {
                let join = if out.requests.is_empty() {
                    Join::And
                } else {
                    carry
                };
                carry = Join::And;
                out.requests.push((join, f.either, formula));
            }
        }
    }
    out
}

/// The question a resolved frame leaves: several meanings, an ambiguous object, or a slot
/// nothing filled.
fn frame_question(
    sc: &Scenario,
    text: &str,
    f: &crate::frames::Frame,
    r: &crate::resolve::Resolved,
) -> Option<Clarification> {
    let names_of = |ids: &[ObjectId]| -> Vec<String> {
        ids.iter()
            .map(|&o| sc.objects[o as usize].name.clone())
            .collect()
    };
    if r.meanings.len() > 1 {
        let mut names: Vec<&str> = Vec::new();
        for &o in &r.used_objects {
            let name = sc.objects[o as usize].name.as_str();
            if !names.contains(&name) {
                names.push(name);
            }
        }
        return Some(Clarification {
            reason: ClarifyReason::Ambiguous,
            question: format!("What should be done with {}?", names.join(" and ")),
            options: r.meanings.iter().map(|m| m.text(sc)).collect(),
            span: f.args.first().map(|a| a.span.clone()),
        });
    }
    if let Some(ids) = &r.ambiguous {
        return Some(Clarification {
            reason: ClarifyReason::Ambiguous,
            question: "Which one do you mean?".into(),
            options: names_of(ids),
            span: f.args.first().map(|a| a.span.clone()),
        });
    }
    if let (Some(ids), None) = (&r.missing, &r.formula) {
        return Some(Clarification {
            reason: ClarifyReason::MissingArgument,
            question: format!(
                "Part of the request (\"{}\") lacks an object. Which one?",
                obtea_logic::echo(span_text(text, f))
            ),
            options: names_of(ids),
            span: f.cue_span.clone(),
        });
    }
    None
}

/// "if there is no X, Y": each literal of `g` about X also accepts the same with Y's objects
/// (`own`: the objects the alternative names) in X's place.
fn widen_by_alternative(sc: &Scenario, g: F, x: &[ObjectId], own: &[ObjectId], alt: &F) -> F {
    let alt_atoms = {
        let mut v = Vec::new();
        alt.atoms(&mut v);
        v
    };
    let only_objects = alt_atoms
        .iter()
        .all(|&a| sc.atoms[a as usize].args.iter().any(|o| !x.contains(o)));
    let widen = |a: AtomId| -> Option<F> {
        let info = &sc.atoms[a as usize];
        let pos = info.args.iter().position(|o| x.contains(o))?;
        // The alternative's objects in X's place ("coffee is fine").
        let subs: Vec<F> = alt_atoms
            .iter()
            .filter_map(|&b| {
                // The alternative's object in that atom: one it names ("the milk" of
                // `IsLeftHolding(self,milk)`), else its first.
                let bi = &sc.atoms[b as usize];
                let o = bi
                    .args
                    .iter()
                    .copied()
                    .find(|o| own.contains(o))
                    .or_else(|| bi.args.first().copied())?;
                let mut args = info.args.clone();
                args[pos] = o;
                sc.atom_id(info.predicate, &args).map(F::Lit)
            })
            .collect();
        (!subs.is_empty() && only_objects).then(|| F::or(subs))
    };
    g.widen(&widen)
}

fn span_text<'a>(text: &'a str, f: &crate::frames::Frame) -> &'a str {
    let start = f
        .cue_span
        .as_ref()
        .map(|s| s.start)
        .or_else(|| f.args.first().map(|a| a.span.start))
        .unwrap_or(0);
    let end = f
        .args
        .last()
        .map(|a| a.span.end)
        .into_iter()
        .chain(f.cue_span.as_ref().map(|s| s.end))
        .max()
        .unwrap_or(text.len());
    text.get(start..end).unwrap_or(text)
}

/// The words of a stated state, from its subject to its state word ("fridge is unplugged").
fn stated_text<'a>(text: &'a str, f: &crate::frames::Frame) -> &'a str {
    let spans = f.args.iter().map(|a| &a.span).chain(f.cue_span.as_ref());
    let start = spans.clone().map(|s| s.start).min().unwrap_or(0);
    let end = spans.map(|s| s.end).max().unwrap_or(text.len());
    text.get(start..end).unwrap_or(text)
}

/// Objects whose spoken forms are closest to `word` (edit distance), closest first.
pub(crate) fn closest_objects(
    sc: &Scenario,
    lex: &Lexicon,
    word: &str,
    among: Option<&BTreeSet<ObjectId>>,
    k: usize,
) -> Vec<String> {
    let w = word.to_lowercase();
    let mut scored: Vec<(usize, String)> = (0..sc.objects.len())
        .filter(|&o| among.is_none_or(|a| a.contains(&(o as ObjectId))))
        .filter_map(|o| {
            let d = lex
                .spoken(o as ObjectId)
                .iter()
                .map(|s| obtea_scenario::levenshtein(&w, s))
                .min()?;
            Some((d, sc.objects[o].name.clone()))
        })
        .collect();
    scored.sort();
    scored.dedup_by(|a, b| a.1 == b.1);
    scored.into_iter().take(k).map(|(_, n)| n).collect()
}

/// The scanned items and frames of `text`, for debugging the parser.
#[doc(hidden)]
pub fn explain(sc: &Scenario, lex: &Lexicon, text: &str) -> String {
    let _ = sc;
    let items = scan(lex, &tokenize(text));
    let fr = frames(lex, &items);
    let mut s = String::new();
    for x in &items {
        s.push_str(&format!("{:?} {:?}\n", x.text, x.it));
    }
    for f in &fr {
        s.push_str(&format!("{f:?}\n"));
    }
    s
}
