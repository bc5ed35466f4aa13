//! The deterministic compositional parser: tokens → items (mention detection) → frames
//! (clause structure) → per-frame formulas → one formula, checked by the scenario's goal
//! checker like any LLM answer. It never guesses: a name the scenario lacks, a slot nothing
//! fills or a mention that stays ambiguous becomes a [`Clarification`].

use crate::formula::{combine, F};
use crate::frames::{frames, Join};
use crate::items::It;
use crate::knowledge::understand;
use crate::lexicon::Lexicon;
use crate::resolve::{is_context, resolve};
use crate::scan::scan;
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

/// Parses `text` for `sc`: as said, and when that leaves a question or words unused, once more
/// with the words lexical knowledge reads ([`crate::knowledge`]). The second reading is kept
/// when it has a goal and no question, and uses more of the instruction or the first had none;
/// of several verbs knowledge offers for one word, the first that gives such a reading wins.
pub fn parse(sc: &Scenario, lex: &Lexicon, text: &str) -> Parse {
    let tokens = tokenize(text);
    let plain = parse_tokens(sc, lex, text, &tokens, true);
    if plain.complete {
        return plain;
    }
    let u = understand(lex, &tokens);
    if u.readings.is_empty() {
        return plain;
    }
    let mut variants = vec![(u.tokens.clone(), None)];
    if let Some((at, verbs)) = u.verb_choices.first() {
        for v in verbs.iter().skip(1).take(MAX_VERB_CHOICES - 1) {
            let mut t = u.tokens.clone();
            t[*at].text = v.clone();
            variants.push((t, Some((t_span(&u.tokens[*at]), v.clone()))));
        }
    }
    for (tokens, verb) in variants {
        // Knowledge writes a described state as the state that undoes it ("filthy" → "clean"):
        // that sentence is read as the request it now says.
        let mut p = parse_tokens(sc, lex, text, &tokens, false);
        let better = p.complete
            || plain.clarification.is_some()
            || plain.goal.is_none()
            || p.confidence > plain.confidence;
        if p.clarification.is_none() && p.goal.is_some() && better {
            p.readings = u.readings.clone();
            if let Some((span, v)) = verb {
                for r in p.readings.iter_mut().filter(|r| r.span == span) {
                    r.why = format!("a verb like {v} (WordNet)");
                    r.read_as = v.clone();
                }
            }
            return p;
        }
    }
    plain
}

/// How many of the verbs knowledge offers for one unknown verb are tried.
const MAX_VERB_CHOICES: usize = 4;

fn t_span(t: &crate::words::Token) -> Range<usize> {
    t.span.clone()
}

/// Parses the (possibly rewritten) `tokens` of `text`: the items' unknown words and
/// mentions, each frame's resolved formula, the alternatives folded in, then the goal checked.
fn parse_tokens(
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
            clarification = Some(Clarification {
                reason: ClarifyReason::NoGoal,
                question: format!(
                    "I do not know what \"{}\" asks for. What should the robot achieve?",
                    obtea_logic::echo(&text[r.clone()])
                ),
                options: vec![],
                span: Some(r.clone()),
            });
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

/// What the items say before any frame is resolved: the objects mentioned, the unknown words
/// (unaccounted), a question about an unknown word in an object slot, how many content items
/// there are.
struct Survey {
    mentioned: Vec<ObjectId>,
    unaccounted: Vec<Range<usize>>,
    clarification: Option<Clarification>,
    /// Unknown object words outside every slot of a cue, in a clause that asks for something:
    /// asked about when the instruction gives no goal, or when their clause's reading is only
    /// guessed from its mentions (no cue).
    fallback: Vec<usize>,
    content: usize,
    /// An unknown word stands where the action goes: the parse is not complete.
    blocking: bool,
}

fn survey_items(sc: &Scenario, lex: &Lexicon, items: &[crate::items::Item]) -> Survey {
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
    items: &[crate::items::Item],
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
fn unknown_object_question(
    sc: &Scenario,
    lex: &Lexicon,
    items: &[crate::items::Item],
    k: usize,
) -> Clarification {
    let x = &items[k];
    Clarification {
        reason: ClarifyReason::UnknownObject,
        question: format!(
            "This scenario has nothing called \"{}\". Which of these did you mean?",
            obtea_logic::echo(&x.text)
        ),
        options: closest_objects(sc, lex, &x.text, cue_objects(lex, &items[..k]).as_ref(), 5),
        span: Some(x.span.clone()),
    }
}

/// One phrase per clause (between sentence ends, commas and "but") that has unaccounted
/// words: from its first unaccounted item to its last, with a negation (and the "do" of
/// "don't") right before it.
fn not_understood(
    items: &[crate::items::Item],
    unaccounted: &[Range<usize>],
    said: &dyn Fn(&crate::items::Item) -> bool,
) -> Vec<Range<usize>> {
    let unused = |x: &crate::items::Item| {
        !said(x)
            && unaccounted
                .iter()
                .any(|u| u.start <= x.span.start && x.span.end <= u.end)
    };
    let boundary = |x: &crate::items::Item| {
        matches!(x.it, It::Stop | It::Comma) || x.text.eq_ignore_ascii_case("but")
    };
    let mut out: Vec<Range<usize>> = Vec::new();
    let mut start = 0;
    while start < items.len() {
        let end = items[start..]
            .iter()
            .position(boundary)
            .map_or(items.len(), |p| start + p);
        let clause = &items[start..end];
        if let (Some(a), Some(b)) = (
            clause.iter().position(unused),
            clause.iter().rposition(unused),
        ) {
            let mut a = a;
            let negation = |x: &crate::items::Item| matches!(x.it, It::Func(Function::Not));
            let auxiliary = |x: &crate::items::Item| {
                matches!(x.text.to_lowercase().as_str(), "do" | "does" | "did")
            };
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
        start = end + 1;
    }
    out
}

/// Whether the goal's atoms (`in_goal`) say what item `x` says: an object it mentions, or the
/// predicate of one of its cue's phrases.
fn said_by_goal(sc: &Scenario, lex: &Lexicon, in_goal: &[AtomId], x: &crate::items::Item) -> bool {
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

/// Whether item `k` opens an imperative clause: only fillers and ignored words before it
/// since the last sentence end, comma, `and` or `then`, and none of them a subject other than
/// the robot ("I think the fridge …" states).
fn opens_clause(items: &[crate::items::Item], k: usize) -> bool {
    let before = items[..k].iter().rev().take_while(|x| {
        !matches!(
            x.it,
            It::Stop | It::Comma | It::Func(Function::And | Function::Then)
        )
    });
    let mut before = before.peekable();
    let subject = |x: &crate::items::Item| {
        matches!(
            x.text.to_lowercase().as_str(),
            "i" | "we" | "he" | "she" | "they" | "it"
        )
    };
    before.all(|x| matches!(x.it, It::Func(Function::Filler) | It::Ignored) && !subject(x))
}

/// The items of the clause of item `k`: between sentence ends and commas.
fn clause_of(items: &[crate::items::Item], k: usize) -> Range<usize> {
    let boundary = |x: &crate::items::Item| matches!(x.it, It::Stop | It::Comma);
    let start = items[..k].iter().rposition(boundary).map_or(0, |p| p + 1);
    let end = items[k..]
        .iter()
        .position(boundary)
        .map_or(items.len(), |p| k + p);
    start..end
}

/// The clause of the item that starts at `span`'s start.
fn clause_of_span(items: &[crate::items::Item], span: &Range<usize>) -> Option<Range<usize>> {
    let k = items.iter().position(|x| x.span.start == span.start)?;
    Some(clause_of(items, k))
}

/// Which unknown words stand where an object of a request goes: in the noun phrases that
/// follow a cue (after its determiners and words like "me", "over"), joined by determiners,
/// prepositions, "of" and list connectives ("bring a croissant and a coffee", "a cup of tea at
/// table 3", "a coffee to the patio"); and in a clause without a cue that is only such noun
/// phrases up to its end ("A pizza and a coffee for table 2."). An unknown word that is the
/// subject of a clause ("the sun is in my eyes", "the guests at table 1 are leaving") is none.
fn unknowns_in_slots(items: &[crate::items::Item]) -> Vec<bool> {
    let mut in_slot = vec![false; items.len()];
    let boundary = |x: &crate::items::Item| matches!(x.it, It::Stop | It::Comma);
    let passable = |x: &crate::items::Item| match &x.it {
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

/// The frames' formulas: requests with their joins, alternatives ("if there is no X, Y": the
/// objects replaced, the alternative's own objects, its formula), the atoms cued, and how many
/// mentions fit no slot.
struct Resolution {
    requests: Vec<(Join, bool, F)>,
    alternatives: Vec<(Vec<ObjectId>, Vec<ObjectId>, F)>,
    cued_atoms: Vec<AtomId>,
    unused_count: usize,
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

/// Drops requests that are steps towards a later one: a unit of positive literals that every
/// way of making a later literal true needs and uses up ("grab the water and put it on table
/// 2": putting it down needs holding it and ends it, so holding is the way, not the goal).
fn drop_steps(sc: &Scenario, units: Vec<(Join, bool, F)>) -> Vec<(Join, bool, F)> {
    let as_lit = |f: &F| match f {
        F::Lit(a) => Some(*a),
        _ => None,
    };
    // A unit of positive literals: one, or a disjunction of them ("in the left or right hand").
    let positive = |f: &F| -> Option<Vec<AtomId>> {
        match f {
            F::Or(v) => v.iter().map(as_lit).collect(),
            f => as_lit(f).map(|a| vec![a]),
        }
    };
    // The positive literals a unit asks for together.
    let literals = |f: &F| -> Vec<AtomId> {
        match f {
            F::And(v) => v.iter().filter_map(as_lit).collect(),
            f => as_lit(f).into_iter().collect(),
        }
    };
    let achievers = |b: AtomId| sc.actions.iter().filter(move |a| a.add.contains(b));
    // Every way of making `c` true ends `e` (and `c` does not hold at the start).
    let always_ends = |c: AtomId, e: AtomId| {
        !sc.initial_state.contains(c)
            && achievers(c).next().is_some()
            && achievers(c).all(|x| x.del.contains(e))
    };
    let consumed_by = |earlier: &[AtomId], later: AtomId| {
        let direct = achievers(later).next().is_some()
            && achievers(later).all(|a| {
                earlier
                    .iter()
                    .any(|&e| a.pre.pos.contains(e) && a.del.contains(e))
            });
        // One step further, for a literal about objects of the later one: "make a coffee and take it
        // to table 2" — taking it needs holding it, and picking it up ends its being there.
        let shares_object = |e: AtomId| {
            let b = &sc.atoms[later as usize].args;
            sc.atoms[e as usize].args.iter().all(|o| b.contains(o))
        };
        direct
            || earlier.iter().any(|&e| {
                shares_object(e)
                    && achievers(later).next().is_some()
                    && achievers(later)
                        .all(|a| a.del.contains(e) || a.pre.pos.iter().any(|c| always_ends(c, e)))
            })
    };
    let sequential = |j: &Join| matches!(j, Join::And | Join::Then);
    let step: Vec<bool> = (0..units.len())
        .map(|i| {
            let Some(earlier) = positive(&units[i].2) else {
                return false;
            };
            (i + 1..units.len())
                .take_while(|&j| sequential(&units[j].0))
                .any(|j| {
                    literals(&units[j].2)
                        .into_iter()
                        .any(|b| consumed_by(&earlier, b))
                })
        })
        .collect();
    if step.iter().all(|&s| s) {
        return units;
    }
    let mut out: Vec<(Join, bool, F)> = Vec::new();
    let mut carry: Option<Join> = None;
    for (u, s) in units.into_iter().zip(step) {
        if s {
            // The dropped unit's join passes to the next one, like a frame that says nothing.
            carry = Some(carry.map_or(u.0, |c| c.min(u.0)));
            continue;
        }
        let join = carry.take().map_or(u.0, |c| c.min(u.0));
        out.push((if out.is_empty() { Join::And } else { join }, u.1, u.2));
    }
    out
}

/// Whether the clause of item `k` (between sentence ends and commas) has a cue, a mention, a
/// verb the lexicon lacks ("water the plants"), or a connective joining it to a request
/// ("…. Also a pizza.").
fn requests_in_clause(items: &[crate::items::Item], k: usize) -> bool {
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

/// The objects the slots of the sentence's latest cue before an unknown word can take (the
/// options worth offering for "bring me a pizza": items, not places).
fn cue_objects(lex: &Lexicon, before: &[crate::items::Item]) -> Option<BTreeSet<ObjectId>> {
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
