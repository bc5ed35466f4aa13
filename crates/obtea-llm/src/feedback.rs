//! The reflective feedback loop. One conversation per instruction: the model's every answer
//! stays in it, and each rejected answer is followed by a user message naming its errors and the
//! cumulative blacklists, so the model sees its own history (the authors' released script
//! rebuilt the message list each round, so its feedback never reached the model).
//!
//! The loop's work is bounded: every answer is cut to [`LoopOptions::max_answer_bytes`] as it
//! arrives (before it is cleaned, checked, quoted or stored), and [`LoopOptions::deadline`]
//! bounds all rounds and all retries together.

use crate::check::{answer_errors, check_answer, feedback_message, AnswerError, Blacklists};
use crate::client::{ChatBackend, ChatMessage, LlmError};
use crate::config::Deadline;
use crate::prompt::user_prompt;
use crate::safe_text::{excerpt, prefix_within};
use obtea_scenario::{Goal, Scenario};
use serde::Serialize;
use std::time::Duration;

/// Default number of feedback rounds.
pub const DEFAULT_MAX_FEEDBACK: usize = 5;
/// Default [`LoopOptions::max_answer_bytes`]: 4 KiB, far longer than any goal formula of a
/// scenario (a grammar-constrained answer is at most [`crate::Grammar::max_chars`]).
pub const DEFAULT_MAX_ANSWER_BYTES: usize = 4096;
/// Default [`LoopOptions::deadline`]: 45 s for the whole interpretation.
pub const DEFAULT_DEADLINE: Duration = Duration::from_secs(45);
/// Longest excerpt of an answer quoted in an error.
const MAX_QUOTED_ANSWER_CHARS: usize = 200;
/// Most errors of the last answer named in [`LlmError::NoValidGoal`].
const MAX_SUMMARISED_ERRORS: usize = 3;

#[derive(Clone, Debug)]
pub struct LoopOptions {
    /// Feedback rounds after the first answer (so at most `max_feedback + 1` answers).
    pub max_feedback: usize,
    /// GBNF grammar sent with every request.
    pub grammar: Option<String>,
    /// Overall deadline of the interpretation: every round and every transport retry, on top
    /// of the client's per-request timeout (which shrinks to the time left). When it passes the
    /// loop stops with [`LlmError::NoValidGoal`] if the model answered at least once, else with
    /// [`LlmError::Transport`]. `None`: no overall deadline. Default [`DEFAULT_DEADLINE`].
    pub deadline: Option<Duration>,
    /// Answers longer than this many bytes are cut (at a character boundary) right after they
    /// arrive; the feedback then says so. Default [`DEFAULT_MAX_ANSWER_BYTES`].
    pub max_answer_bytes: usize,
    /// When not empty, an answer naming none of these objects is sent back as feedback.
    pub must_mention: Vec<obtea_scenario::ObjectId>,
    /// Atoms the answer must keep (e.g. a rule-based reading's); an answer leaving one out is
    /// sent back as feedback.
    pub must_keep: Vec<obtea_scenario::AtomId>,
}

impl Default for LoopOptions {
    fn default() -> Self {
        LoopOptions {
            max_feedback: DEFAULT_MAX_FEEDBACK,
            grammar: None,
            deadline: Some(DEFAULT_DEADLINE),
            max_answer_bytes: DEFAULT_MAX_ANSWER_BYTES,
            must_mention: Vec::new(),
            must_keep: Vec::new(),
        }
    }
}

/// One answer of the model and what the checker said.
#[derive(Clone, Debug, Serialize)]
pub struct Round {
    /// 0 for the first answer, `r` for the answer after the `r`-th feedback.
    pub round: usize,
    /// The answer as kept: secrets redacted, cut to [`LoopOptions::max_answer_bytes`].
    pub raw_answer: String,
    /// The answer's length in bytes when it was cut, else absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub truncated_from: Option<usize>,
    pub cleaned: String,
    pub finish_reason: Option<String>,
    /// HTTP attempts (transport retries + 1).
    pub attempts: u32,
    pub elapsed_s: f64,
    pub valid: bool,
    pub errors: Vec<AnswerError>,
    /// The feedback sent after this answer (none for the accepted or the last one).
    pub feedback: Option<String>,
    pub blacklists: Blacklists,
}

/// Everything that happened for one instruction. Contains no secrets.
#[derive(Clone, Debug, Serialize)]
pub struct Transcript {
    pub instruction: String,
    pub backend: String,
    pub grammar: bool,
    /// The whole conversation, the last answer included.
    pub messages: Vec<ChatMessage>,
    pub rounds: Vec<Round>,
    /// The accepted goal, canonical form (aliases resolved).
    pub goal: Option<String>,
    pub error: Option<String>,
}

/// An accepted goal.
#[derive(Clone, Debug)]
pub struct Accepted {
    pub goal: Goal,
    /// The cleaned answer that was accepted.
    pub answer: String,
    /// Feedback rounds it took (0 = the first answer was valid).
    pub rounds: usize,
}

/// The outcome and the transcript, which exists in every case.
#[derive(Clone, Debug)]
pub struct Interpretation {
    pub result: Result<Accepted, LlmError>,
    pub transcript: Transcript,
}

/// Asks for a goal for `instruction`, checks every answer and feeds errors back, up to
/// `opts.max_feedback` rounds or until `opts.deadline` passes. `system` is the system message (see [`crate::system_prompt`]).
pub fn interpret(
    backend: &dyn ChatBackend,
    sc: &Scenario,
    system: &str,
    instruction: &str,
    opts: &LoopOptions,
) -> Interpretation {
    let mut messages = vec![
        ChatMessage::system(system),
        ChatMessage::user(user_prompt(instruction)),
    ];
    let mut rounds: Vec<Round> = Vec::new();
    let mut blacklists = Blacklists::default();
    let transcript = |messages: Vec<ChatMessage>,
                      rounds: Vec<Round>,
                      goal: Option<String>,
                      error: Option<String>| Transcript {
        instruction: instruction.to_string(),
        backend: backend.describe(),
        grammar: opts.grammar.is_some(),
        messages,
        rounds,
        goal,
        error: error.map(|e| backend.redact(&e)),
    };
    let deadline = opts.deadline.and_then(Deadline::after);
    // The last rejected answer (excerpt) and what was wrong with it.
    let mut last: Option<(String, String)> = None;
    let mut answered_rounds = 0;
    let mut out_of_time: Option<Deadline> = None;
    for round in 0..=opts.max_feedback {
        if let Some(d) = deadline.filter(|d| d.passed()) {
            out_of_time = Some(d);
            break;
        }
        let resp = match backend.complete_by(&messages, opts.grammar.as_deref(), deadline) {
            Ok(r) => r,
            Err(e) => {
                if let (Some(d), true) = (deadline.filter(|d| d.passed()), last.is_some()) {
                    // The model did answer, wrongly, and time ran out waiting for the next one.
                    out_of_time = Some(d);
                    break;
                }
                let t = transcript(messages, rounds, None, Some(e.to_string()));
                return Interpretation {
                    result: Err(e),
                    transcript: t,
                };
            }
        };
        answered_rounds = round;
        let full = backend.redact(&resp.content);
        let raw = prefix_within(&full, opts.max_answer_bytes).to_string();
        let truncated_from = (raw.len() < full.len()).then_some(full.len());
        drop(full);
        messages.push(ChatMessage::assistant(raw.trim()));
        let checked = check_answer(sc, &raw);
        let mut rec = Round {
            round,
            raw_answer: raw,
            truncated_from,
            cleaned: checked.cleaned.clone(),
            finish_reason: resp.finish_reason.clone(),
            attempts: resp.attempts,
            elapsed_s: resp.elapsed.as_secs_f64(),
            valid: checked.result.is_ok(),
            errors: vec![],
            feedback: None,
            blacklists: blacklists.clone(),
        };
        let off_topic = checked.result.as_ref().ok().and_then(|g| {
            names_none(sc, g, &opts.must_mention).or_else(|| leaves_out(sc, g, &opts.must_keep))
        });
        if let Some(msg) = off_topic {
            rec.valid = false;
            last = Some((checked.cleaned.clone(), msg.clone()));
            if round < opts.max_feedback {
                rec.feedback = Some(msg.clone());
                messages.push(ChatMessage::user(msg));
            }
            rounds.push(rec);
            continue;
        }
        match checked.result {
            Ok(goal) => {
                rounds.push(rec);
                let text = goal.formula.to_string();
                let t = transcript(messages, rounds, Some(text), None);
                return Interpretation {
                    result: Ok(Accepted {
                        goal,
                        answer: checked.cleaned,
                        rounds: round,
                    }),
                    transcript: t,
                };
            }
            Err(e) => {
                let errors = answer_errors(sc, &checked.cleaned, &e);
                blacklists.add(&checked.cleaned, &e);
                rec.blacklists = blacklists.clone();
                last = Some((
                    excerpt(&checked.cleaned, MAX_QUOTED_ANSWER_CHARS),
                    summarise(&errors),
                ));
                if round < opts.max_feedback {
                    let mut fb = String::new();
                    if let Some(n) = truncated_from {
                        fb.push_str(&format!(
                            "Your answer was {n} bytes long; only its first {} bytes were read. \
                             Answer with the goal formula only.\n",
                            opts.max_answer_bytes
                        ));
                    }
                    fb.push_str(&feedback_message(&checked.cleaned, &errors, &blacklists));
                    messages.push(ChatMessage::user(fb.clone()));
                    rec.feedback = Some(fb);
                }
                rec.errors = errors;
                rounds.push(rec);
            }
        }
    }
    let err = give_up(
        backend,
        last,
        out_of_time,
        answered_rounds,
        opts.max_feedback,
    );
    let t = transcript(messages, rounds, None, Some(err.to_string()));
    Interpretation {
        result: Err(err),
        transcript: t,
    }
}

/// The errors of a rejected answer in one line, at most [`MAX_SUMMARISED_ERRORS`] of them.
fn summarise(errors: &[AnswerError]) -> String {
    let mut summary = errors
        .iter()
        .take(MAX_SUMMARISED_ERRORS)
        .map(|x| x.message.as_str())
        .collect::<Vec<_>>()
        .join("; ");
    if errors.len() > MAX_SUMMARISED_ERRORS {
        let more = errors.len() - MAX_SUMMARISED_ERRORS;
        summary.push_str(&format!("; and {more} more error(s)"));
    }
    summary
}

/// Why the loop ended without an accepted goal: no answer before the deadline (a transport
/// error), or the last rejected answer and what was wrong with it.
fn give_up(
    backend: &dyn ChatBackend,
    last: Option<(String, String)>,
    out_of_time: Option<Deadline>,
    answered_rounds: usize,
    max_feedback: usize,
) -> LlmError {
    match (last, out_of_time) {
        (None, Some(d)) => LlmError::Transport {
            url: backend.describe(),
            attempts: 0,
            last: d.message("no answer yet"),
        },
        (last, out_of_time) => {
            let (last_answer, last_error) = last.unwrap_or_default();
            LlmError::NoValidGoal {
                rounds: if out_of_time.is_some() {
                    answered_rounds
                } else {
                    max_feedback
                },
                last_answer,
                last_error: match out_of_time {
                    Some(d) => d.message(&last_error),
                    None => last_error,
                },
            }
        }
    }
}

/// Feedback for a valid answer that names none of the objects the instruction mentions.
fn names_none(sc: &Scenario, g: &Goal, must: &[obtea_scenario::ObjectId]) -> Option<String> {
    if must.is_empty() {
        return None;
    }
    let named = g.formula.atoms().iter().any(|a| {
        a.args
            .iter()
            .any(|n| sc.object_id(n).is_some_and(|o| must.contains(&o)))
    });
    let names: Vec<&str> = must
        .iter()
        .map(|&o| sc.objects[o as usize].name.as_str())
        .collect();
    (!named).then(|| {
        format!(
            "Your answer names none of the objects the instruction mentions ({}). Answer with a goal formula about them, on one line.",
            names.join(", ")
        )
    })
}

/// Feedback for a valid answer that leaves out atoms it must keep.
fn leaves_out(sc: &Scenario, g: &Goal, keep: &[obtea_scenario::AtomId]) -> Option<String> {
    let has: Vec<obtea_scenario::AtomId> = g.dnf.terms.iter().flatten().map(|l| l.atom).collect();
    let missing: Vec<&str> = keep
        .iter()
        .filter(|a| !has.contains(a))
        .map(|&a| sc.atom_name(a))
        .collect();
    (!missing.is_empty()).then(|| {
        format!(
            "Your answer leaves out {}, which the instruction asks for. Answer with the whole goal formula, on one line.",
            missing.join(", ")
        )
    })
}
