//! Clause structure: the scanned items become frames — one per phrase cue, each with the
//! mentions it governs and the connective that joins it to the previous frame. A cue takes
//! the mentions written right before it ("the floor is clean"), mentions before any cue wait
//! for the sentence's first cue, a negation belongs to the next cue (or, with no cue left,
//! to the mentions after it: "but not on the bar"), and "if there is no X" marks the frames
//! after it as alternatives to X.

use crate::items::{It, Item};
use crate::lexicon::Lexicon;
use crate::particles::particles_distributed;
use crate::statements::{described_by_unknown_verb, is_condition, narrates, state_condition_end};
use crate::vocab::Function;
use obtea_scenario::ObjectId;
use std::ops::Range;

/// How a unit is joined to the one before it, loosest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Default)]
pub(crate) enum Join {
    /// Between sentences, or `, and` / `then` / `also`.
    Then,
    /// `if not`, `otherwise`: an alternative to everything before.
    Otherwise,
    Or,
    #[default]
    And,
}

/// Connectives seen since the last content word.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Conns {
    and: bool,
    or: bool,
    comma: bool,
    then: bool,
    stop: bool,
    otherwise: bool,
}

impl Conns {
    pub fn any(&self) -> bool {
        self.and || self.or || self.comma || self.then || self.stop || self.otherwise
    }
    /// Whether these separate two items of one coordination ("A, B or C"), not two clauses.
    pub fn is_list(&self) -> bool {
        !(self.then || self.stop || self.otherwise)
    }
    pub fn join(&self) -> Join {
        if self.otherwise {
            Join::Otherwise
        } else if self.or {
            Join::Or
        } else if self.stop || self.then || (self.comma && self.and) {
            Join::Then
        } else {
            Join::And
        }
    }
    pub fn is_or(&self) -> bool {
        self.or || self.otherwise
    }
    /// An `and` (commas aside) and no `or`.
    pub fn is_and(&self) -> bool {
        self.and && !self.is_or()
    }
    /// An `and` and no `or` (an `otherwise` aside).
    pub fn and_without_or(&self) -> bool {
        self.and && !self.or
    }
    /// Only `and` between (no comma, stop or other connective): one clause's coordination.
    pub fn is_plain_and(&self) -> bool {
        self.and && !(self.or || self.comma || self.then || self.stop || self.otherwise)
    }
}

#[derive(Clone, Debug)]
pub(crate) struct Arg {
    pub ids: Vec<ObjectId>,
    pub located: bool,
    pub pronoun: bool,
    pub conns: Conns,
    pub either: bool,
    pub span: Range<usize>,
    /// Written with `all`/`both`/`every`/`each`: a name several objects share means all of
    /// them ("turn off both lights"), not a question which one.
    pub every: bool,
    /// After `from`, `off` or `out of`: where something comes from ("the milk from the fridge"), which
    /// fills a slot only of a pattern written with that preposition ("remove {x} from {y}").
    pub source: bool,
}

#[derive(Clone, Debug, Default)]
pub(crate) struct Frame {
    /// Phrase cues `(phrase, pattern, slot first)`; empty for a frame of mentions without a cue.
    pub senses: Vec<(usize, usize, bool)>,
    pub cue_span: Option<Range<usize>>,
    /// Words after the cue, up to the next frame (keys), to pick among patterns.
    pub words: Vec<String>,
    /// Per word of `words`, how many arguments the frame had when it was written.
    pub words_at: Vec<usize>,
    pub neg: bool,
    pub either: bool,
    pub conns: Conns,
    pub args: Vec<Arg>,
    /// Objects this frame is an alternative to ("if there is no yogurt, coffee is fine").
    pub instead_of: Option<Vec<ObjectId>>,
    /// A later cue took all its mentions: it says nothing of its own.
    pub merged: bool,
    /// A verb in the past after a subject ("I dropped my cup"): it tells what happened and
    /// asks for nothing; its mentions stay antecedents of later pronouns ("… pick it up").
    pub narrated: bool,
    /// Whether mentions after the cue are its own ("turn on {x}"), or start a new clause
    /// ("the light is off, or the AC …").
    pub takes_after: bool,
    /// A sentence that states a state of its subject ("The microwave is still open."), not a
    /// request: `Some(complaint)`, where `complaint` says the speaker gave a sign the state is
    /// unwanted ("still", "again", or a reason after it: "… and I can't read").
    pub described: Option<bool>,
}

/// Whether a mention with objects `ids` fits the slot a cue's patterns write before the cue.
fn fits(lex: &Lexicon, senses: &[(usize, usize, bool)], ids: &[ObjectId]) -> bool {
    senses.iter().any(|&(p, pat, _)| {
        let ph = &lex.phrases[p];
        ph.pre_slot[pat].is_some_and(|s| ids.iter().any(|o| ph.slot_objects[s].contains(o)))
    })
}

struct Builder<'l> {
    lex: &'l Lexicon,
    frames: Vec<Frame>,
    cur: Option<usize>,
    conns: Conns,
    neg: bool,
    either: bool,
    /// Mentions not yet given to a frame, and the frame they would continue (after "and also").
    pending: Vec<Arg>,
    pending_conns: Conns,
    continues: Option<usize>,
    /// Objects the frames from here on are alternatives to ("if there is no yogurt, …").
    condition: Option<Vec<ObjectId>>,
    /// The objects of the latest mention not after a preposition: what "it" in "if it is sold
    /// out" stands for.
    last_thing: Vec<ObjectId>,
    /// A condition on the state being read: the first of its frames, and the item it ends at.
    state_condition: Option<(usize, usize)>,
}

impl Builder<'_> {
    /// "Could I get a coffee": the speaker asks for themself; kept as the word "i" of the cue's
    /// frame (at item `k`) for the resolver (a place they said they are at is where it goes).
    fn mark_speaker(&mut self, items: &[Item], k: usize) {
        let speaker = items[..k]
            .iter()
            .rev()
            .take_while(|y| !matches!(y.it, It::Stop | It::Cue(_)))
            .any(|y| matches!(y.text.as_str(), "i" | "we"));
        if let (true, Some(c)) = (speaker, self.cur) {
            let f = &mut self.frames[c];
            f.words.push("i".into());
            f.words_at.push(f.args.len());
        }
    }

    /// A comma at item `k`. "The laundry is piling up, put the clothes …": mentions that a
    /// verb the lexicon lacks describes are a clause of their own, not the next cue's objects.
    fn comma(&mut self, items: &[Item], k: usize) {
        if !self.pending.is_empty()
            && (described_by_unknown_verb(items, k)
                || crate::declaratives::locates_before_comma(items, k))
        {
            let before = self.frames.len();
            self.flush();
            if self.frames.len() > before {
                self.frames[before].narrated = true;
            }
            self.cur = None;
        }
        self.conns.comma = true;
    }

    /// Ends a condition on the state: its frames narrate (they ask for nothing) and what follows
    /// is a clause of its own.
    fn end_state_condition(&mut self) {
        self.flush();
        if let Some((from, _)) = self.state_condition.take() {
            for f in &mut self.frames[from..] {
                f.narrated = true;
            }
        }
        self.cur = None;
        self.neg = false;
    }

    /// Gives the pending mentions a home: the frame they continue, or a frame of their own.
    fn flush(&mut self) {
        if self.pending.is_empty() {
            self.continues = None;
            return;
        }
        let args = std::mem::take(&mut self.pending);
        match self.continues.take() {
            Some(c) if !self.neg => {
                let mut args = args;
                args[0].conns = self.pending_conns;
                self.frames[c].args.extend(args);
            }
            _ => {
                if args.iter().all(|a| a.pronoun) {
                    return; // "appreciate it": a pronoun without a request
                }
                self.frames.push(Frame {
                    neg: std::mem::take(&mut self.neg),
                    conns: self.pending_conns,
                    args,
                    instead_of: self.condition.clone(),
                    ..Default::default()
                });
                self.cur = Some(self.frames.len() - 1);
            }
        }
    }

    fn arg(&mut self, arg: Arg) {
        let starts_clause = matches!(arg.conns.join(), Join::Then | Join::Otherwise);
        match self.cur {
            _ if !self.pending.is_empty() && !starts_clause => self.pending.push(arg),
            _ if !self.pending.is_empty() => {
                // A new clause: what waited before it goes home first.
                self.flush();
                self.arg(arg);
            }
            // "… is available but not on the bar": a negation no cue took starts a frame.
            Some(c) if self.neg && !self.frames[c].neg && !self.frames[c].args.is_empty() => {
                self.pending_conns = arg.conns;
                let mut arg = arg;
                arg.conns = Conns::default();
                self.pending.push(arg);
            }
            // After "and also" the mentions may start a new clause or continue this one.
            Some(c)
                if starts_clause
                    || (!self.frames[c].takes_after && !self.frames[c].args.is_empty()) =>
            {
                self.pending_conns = arg.conns;
                let mut arg = arg;
                arg.conns = Conns::default();
                self.pending.push(arg);
                self.continues = Some(c);
                self.cur = None;
            }
            Some(c) => self.frames[c].args.push(arg),
            None => {
                self.pending_conns = arg.conns;
                let mut arg = arg;
                arg.conns = Conns::default();
                self.pending.push(arg);
            }
        }
    }

    /// A condition clause ("if there is no yogurt", "if it is sold out"): the objects it is
    /// about — its mentions, or for a pronoun or "none left" the latest thing mentioned —
    /// are what the following frames are alternatives to. A trailing condition right after
    /// a mention ("…, coffee if there is no yogurt") makes that mention the alternative,
    /// when the condition's objects were asked for earlier.
    fn condition_clause(&mut self, window: &[Item], trailing: bool) {
        let mut about: Vec<ObjectId> = window
            .iter()
            .filter_map(|w| match &w.it {
                It::Mention { ids, .. } => Some(ids.clone()),
                _ => None,
            })
            .flatten()
            .collect();
        if about.is_empty() {
            about = self.last_thing.clone();
        }
        if trailing && !self.conns.any() {
            if let Some(alt) = self.take_trailing_alternative(&about) {
                self.flush();
                self.frames.push(Frame {
                    conns: alt.conns,
                    args: vec![Arg {
                        conns: Conns::default(),
                        ..alt
                    }],
                    instead_of: Some(about),
                    ..Default::default()
                });
                self.cur = None;
                return;
            }
        }
        self.flush();
        // What follows the condition is a clause of its own, not more of the current frame.
        self.cur = None;
        self.condition = Some(about);
    }

    /// Removes and returns the mention written last (pending, or the current frame's last
    /// argument) when it is not about `about` and an earlier mention is.
    fn take_trailing_alternative(&mut self, about: &[ObjectId]) -> Option<Arg> {
        let mentions = |a: &Arg| a.ids.iter().any(|o| about.contains(o));
        let earlier = |args: &[Arg]| args.iter().any(mentions);
        let in_frames = |frames: &[Frame]| frames.iter().any(|f| earlier(&f.args));
        let ok = |a: &Arg| !a.pronoun && !a.located && !mentions(a);
        if let Some(last) = self.pending.last() {
            let before = &self.pending[..self.pending.len() - 1];
            if ok(last) && (earlier(before) || in_frames(&self.frames)) {
                return self.pending.pop();
            }
            return None;
        }
        let c = self.cur?;
        let args = &self.frames[c].args;
        let last = args.last()?;
        if ok(last)
            && args.len() > 1
            && (earlier(&args[..args.len() - 1]) || in_frames(&self.frames[..c]))
        {
            return self.frames[c].args.pop();
        }
        None
    }

    fn cue(&mut self, senses: &[(usize, usize, bool)], span: Range<usize>) {
        let slot_first = senses.iter().any(|s| s.2);
        let mut f = Frame {
            senses: senses.to_vec(),
            cue_span: Some(span),
            either: std::mem::take(&mut self.either),
            instead_of: self.condition.clone(),
            ..Default::default()
        };
        let adjacent = !self.conns.any();
        let weak = adjacent
            || (self.conns.comma && self.conns.is_list() && !self.conns.and && !self.conns.or);
        if !self.pending.is_empty() && weak {
            // Mentions before the clause's cue belong to it ("the floor is clean"); a negation
            // said before them and a comma does not ("no TV tonight: make sure it's off").
            let neg = std::mem::take(&mut self.neg);
            f.neg = neg && !self.conns.comma;
            f.conns = self.pending_conns;
            f.args = std::mem::take(&mut self.pending);
            self.continues = None;
            f.either |= f.args[0].either;
        } else {
            self.flush();
            f.neg = std::mem::take(&mut self.neg);
            f.conns = std::mem::take(&mut self.conns);
            if let (Some(c), true) = (self.cur, adjacent) {
                let lex = self.lex;
                let prev = &mut self.frames[c];
                // A cue written after its object ("… and the tube light is on") takes the
                // coordinated mentions right before it that fit it.
                if slot_first {
                    let mut start = prev.args.len();
                    while start > 0 {
                        let a = &prev.args[start - 1];
                        let before_cue = prev
                            .cue_span
                            .as_ref()
                            .is_some_and(|c| a.span.start < c.start);
                        // A pronoun right before the cue is its object too ("put it on the
                        // desk"); its antecedent is found when the frame is resolved.
                        let pronoun_here = a.pronoun && start == prev.args.len();
                        if before_cue
                            || (a.pronoun && !pronoun_here)
                            || (!a.pronoun && !fits(lex, senses, &a.ids))
                        {
                            break;
                        }
                        start -= 1;
                        if a.pronoun {
                            break;
                        }
                        if a.conns.any() && !a.conns.is_list() {
                            break;
                        }
                    }
                    if start < prev.args.len() {
                        let mut taken: Vec<Arg> = prev.args.drain(start..).collect();
                        f.conns = if start == 0 {
                            prev.conns
                        } else {
                            taken[0].conns
                        };
                        f.either |= taken[0].either || (start == 0 && prev.either);
                        taken[0].conns = Conns::default();
                        f.args = taken;
                        if prev.args.is_empty() {
                            prev.merged = true;
                        }
                    }
                }
                // One clause, one negation: "don't set the temperature too low".
                if prev.neg && !f.neg {
                    f.neg = true;
                }
            }
        }
        let lex = self.lex;
        let before = f.args.iter().any(|a| !a.pronoun);
        // A cue with nothing before it that opens its clause (not joined by `and`/`or` to a
        // coordinated one, "… plugged in and switched on") is an imperative ("…, then go wait
        // by the coffee table"), whose subject is the robot: a pattern whose slot comes before
        // the cue ("{x} waiting at {y}") would take its subject from another clause.
        let opens = !(f.conns.and || f.conns.or);
        if opens && f.args.is_empty() && f.senses.iter().any(|s| !s.2) {
            f.senses.retain(|s| !s.2);
        }
        f.takes_after = senses
            .iter()
            .any(|&(p, pat, first)| lex.phrases[p].open_after[pat] && (first || !before));
        self.conns = Conns::default();
        self.frames.push(f);
        self.cur = Some(self.frames.len() - 1);
    }
}

/// Where a condition clause starting at `from` ends: at the next comma, sentence end, cue,
/// clause connective or condition.
fn condition_end(items: &[Item], from: usize) -> usize {
    items[from..]
        .iter()
        .position(|x| {
            matches!(
                x.it,
                It::Stop
                    | It::Comma
                    | It::Cue(_)
                    | It::Func(
                        Function::Then | Function::Otherwise | Function::If | Function::IfNo
                    )
            )
        })
        .map_or(items.len(), |p| from + p)
}

/// Where a condition of courtesy after `if` at `from - 1` ends (its comma): "if it's not too
/// much trouble, …", "if you don't mind, …" — function words only up to a comma (no word the
/// lexicon ignores either: it may be a verb the scenario lacks), so it names no thing, state or
/// action.
fn courtesy_end(items: &[Item], from: usize) -> Option<usize> {
    let comma = from
        + items[from..]
            .iter()
            .position(|x| !matches!(x.it, It::Func(_)))?;
    let courteous = matches!(items[comma].it, It::Comma)
        && comma > from
        && !items[from..comma].iter().any(|x| {
            matches!(
                x.it,
                It::Func(
                    Function::Unavailable
                        | Function::OutOf
                        | Function::Then
                        | Function::Otherwise
                        | Function::If
                        | Function::IfNo
                )
            )
        });
    courteous.then_some(comma)
}

/// Whether the mention after `before` follows a preposition of source (`from`, `off`, `out of`),
/// determiners and unknown modifiers between.
fn after_source(before: &[Item]) -> bool {
    before
        .iter()
        .rev()
        .find(|x| !matches!(x.it, It::Func(Function::Det) | It::Unknown { .. }))
        .is_some_and(|x| {
            matches!(x.it, It::Func(Function::OutOf))
                || (matches!(x.it, It::Func(Function::Prep))
                    && matches!(x.text.to_ascii_lowercase().as_str(), "from" | "off"))
        })
}

/// Whether the mention after `before` is quantified over everything its name fits: `all`,
/// `both`, `every`, `each`, possibly with `the`/`of` between ("all of the lights").
fn quantified(before: &[Item]) -> bool {
    before
        .iter()
        .rev()
        .find(|x| !matches!(x.text.as_str(), "the" | "of" | "these" | "those"))
        .is_some_and(|x| {
            matches!(x.it, It::Func(Function::Det))
                && matches!(x.text.as_str(), "all" | "both" | "every" | "each")
        })
}

/// Whether a mention written `text` right after `before` is a definite plural ("the lights"):
/// said of a name several objects share, it means all of them, as "all the lights" does.
fn definite_plural(before: &[Item], text: &str) -> bool {
    let last = text.rsplit(' ').next().unwrap_or(text);
    let plural = last.len() > 3 && last.ends_with('s') && crate::words::key(last) != last;
    plural
        && before
            .last()
            .is_some_and(|x| matches!(x.text.as_str(), "the" | "these" | "those"))
}

/// Whether nothing but words without content follow `from` in its sentence.
fn trailing(items: &[Item], from: usize) -> bool {
    items[from..]
        .iter()
        .find(|x| {
            !matches!(
                x.it,
                It::Func(Function::Det | Function::Filler | Function::Prep) | It::Ignored
            )
        })
        .is_none_or(|x| matches!(x.it, It::Stop))
}

/// The frames of an instruction.
pub(crate) fn frames(lex: &Lexicon, items: &[Item]) -> Vec<Frame> {
    let mut b = Builder {
        lex,
        frames: Vec::new(),
        cur: None,
        conns: Conns::default(),
        neg: false,
        either: false,
        pending: Vec::new(),
        pending_conns: Conns::default(),
        continues: None,
        condition: None,
        last_thing: Vec::new(),
        state_condition: None,
    };
    let mut k = 0;
    while k < items.len() {
        if b.state_condition.is_some_and(|(_, end)| k == end) {
            b.end_state_condition();
        }
        let x = &items[k];
        k += 1;
        match &x.it {
            It::Stop => {
                b.flush();
                b.cur = None;
                b.conns = Conns {
                    stop: true,
                    ..Default::default()
                };
                b.neg = false;
                b.either = false;
                b.condition = None;
            }
            It::Comma => b.comma(items, k - 1),
            It::Func(f) => match f {
                Function::And => b.conns.and = true,
                Function::Or => b.conns.or = true,
                Function::Then => b.conns.then = true,
                Function::Otherwise => b.conns.otherwise = true,
                Function::Either => b.either = true,
                Function::Neither => {
                    b.either = true;
                    b.neg = true;
                }
                Function::Not => b.neg = true,
                Function::If | Function::IfNo => {
                    let end = condition_end(items, k);
                    let window = &items[k..end];
                    let unavailable = window
                        .iter()
                        .any(|w| matches!(w.it, It::Func(Function::Unavailable | Function::OutOf)));
                    let mentions = window.iter().any(|w| matches!(w.it, It::Mention { .. }));
                    // "if it's not too much trouble", "if you don't mind": a condition of
                    // courtesy names nothing, no state and no action; its negation is not
                    // the request's.
                    if let Some(end) = courtesy_end(items, k).filter(|_| *f == Function::If) {
                        k = end;
                    } else if *f == Function::IfNo || unavailable {
                        b.condition_clause(window, trailing(items, end));
                        k = end;
                    } else if mentions && trailing(items, end) {
                        // "…, or on the desk if the nightstand is full": a condition on the
                        // state the goal language cannot say; its objects are not requests.
                        // Its unknown words stay unaccounted.
                        k = end;
                    } else if let Some(end) = state_condition_end(items, k, !b.frames.is_empty())
                        .filter(|_| is_condition(items, k - 1))
                    {
                        // "If the hall light is on, switch it off", "put them down if you're
                        // holding the chips": a condition on the state, not a request; its
                        // frames narrate, their mentions stay what "it" refers to.
                        b.flush();
                        b.cur = None;
                        b.state_condition = Some((b.frames.len(), end));
                    }
                }
                Function::Unavailable => {}
                Function::Pronoun => {
                    let arg = Arg {
                        ids: vec![],
                        located: false,
                        pronoun: true,
                        conns: std::mem::take(&mut b.conns),
                        either: std::mem::take(&mut b.either),
                        span: x.span.clone(),
                        every: false,
                        source: false,
                    };
                    b.arg(arg);
                }
                // Consumed by the scan (`scan::drop_unwanted`); left over, they say nothing.
                Function::Instead | Function::Correction | Function::Unneeded => {}
                Function::Det | Function::Prep | Function::OutOf | Function::Filler => {}
            },
            It::Mention { ids, located, .. } => {
                if !*located {
                    b.last_thing = ids.clone();
                }
                let arg = Arg {
                    ids: ids.clone(),
                    located: *located,
                    pronoun: false,
                    conns: std::mem::take(&mut b.conns),
                    either: std::mem::take(&mut b.either),
                    span: x.span.clone(),
                    every: quantified(&items[..k - 1])
                        || (ids.len() > 1 && definite_plural(&items[..k - 1], &x.text)),
                    source: after_source(&items[..k - 1]),
                };
                b.arg(arg);
            }
            // "…, to keep it tidy": a cue after the infinitive `to` starts a clause of its own;
            // the mentions before it are not its objects.
            It::Cue(senses) => {
                let infinitive = k >= 2 && items[k - 2].text.eq_ignore_ascii_case("to");
                if infinitive && !b.pending.is_empty() {
                    b.flush();
                }
                b.cue(senses, x.span.clone());
                let narrated = narrates(items, k - 1, senses);
                if let (true, Some(c)) = (narrated, b.cur) {
                    b.frames[c].narrated = true;
                }
                if let Some(c) = b.cur {
                    b.frames[c].described = crate::declaratives::described(lex, items, k - 1);
                }
                b.mark_speaker(items, k - 1);
            }
            It::Unknown { .. } | It::Ignored => {}
        }
        if let (
            Some(c),
            It::Func(Function::Prep | Function::Filler) | It::Unknown { .. } | It::Ignored,
        ) = (b.cur, &x.it)
        {
            let f = &mut b.frames[c];
            f.words.push(crate::words::key(&x.text));
            f.words_at.push(f.args.len());
        }
    }
    b.flush();
    if b.state_condition.is_some() {
        b.end_state_condition();
    }
    crate::declaratives::locating_statements(items, &mut b.frames);
    crate::statements::narrated_without_cue(items, &mut b.frames);
    crate::elided::verbs_elided(lex, particles_distributed(lex, b.frames))
}
