//! The reflective feedback loop. One conversation per instruction: the model's every answer
//! stays in it, and each rejected answer is followed by a user message naming its errors and the
//! cumulative blacklists, so the model sees its own history (the authors' released script
//! rebuilt the message list each round, so its feedback never reached the model).

use crate::check::{answer_errors, check_answer, feedback_message, AnswerError, Blacklists};
use crate::client::{ChatBackend, ChatMessage, LlmError};
use crate::prompt::user_prompt;
use obtea_scenario::{Goal, Scenario};
use serde::Serialize;

/// Default number of feedback rounds.
pub const DEFAULT_MAX_FEEDBACK: usize = 5;

#[derive(Clone, Debug)]
pub struct LoopOptions {
    /// Feedback rounds after the first answer (so at most `max_feedback + 1` answers).
    pub max_feedback: usize,
    /// GBNF grammar sent with every request.
    pub grammar: Option<String>,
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
    pub raw_answer: String,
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
/// `opts.max_feedback` rounds. `system` is the system message (see [`crate::system_prompt`]).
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
    let mut last: Option<(String, String)> = None;
    for round in 0..=opts.max_feedback {
        let resp = match backend.complete(&messages, opts.grammar.as_deref()) {
            Ok(r) => r,
            Err(e) => {
                let t = transcript(messages, rounds, None, Some(e.to_string()));
                return Interpretation {
                    result: Err(e),
                    transcript: t,
                };
            }
        };
        let raw = backend.redact(&resp.content);
        messages.push(ChatMessage::assistant(raw.trim()));
        let checked = check_answer(sc, &raw);
        let mut rec = Round {
            round,
            raw_answer: raw.clone(),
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
                let summary = errors
                    .iter()
                    .map(|x| x.message.as_str())
                    .collect::<Vec<_>>()
                    .join("; ");
                last = Some((checked.cleaned.clone(), summary));
                if round < opts.max_feedback {
                    let fb = feedback_message(&checked.cleaned, &errors, &blacklists);
                    messages.push(ChatMessage::user(fb.clone()));
                    rec.feedback = Some(fb);
                }
                rec.errors = errors;
                rounds.push(rec);
            }
        }
    }
    let (last_answer, last_error) = last.unwrap_or_default();
    let err = LlmError::NoValidGoal {
        rounds: opts.max_feedback,
        last_answer,
        last_error,
    };
    let t = transcript(messages, rounds, None, Some(err.to_string()));
    Interpretation {
        result: Err(err),
        transcript: t,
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
