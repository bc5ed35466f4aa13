//! `POST /api/interpret`: an instruction through obtea-intent's offline parser — goal, DNF,
//! confidence, the words it did not account for, or a clarification with options.
//!
//! An `answer` continues a clarification. It must be one of the question's options (the page
//! offers them as buttons), by number (1-based) or by text (case and spaces ignored); the
//! option then goes through obtea-intent's dialogue (`continue_with_answer_in`, the CLI's and
//! Python's too): an option that is a goal formula is the goal, an object is put into the
//! instruction where the parser reads it as a goal. The rewritten instruction is returned
//! beside its interpretation — a goal, or the next question.

use crate::error::{ApiError, Span};
use crate::state::{App, Loaded};
use axum::extract::State;
use axum::response::{IntoResponse, Response};
use obtea_intent::{continue_with_answer_in, parse, Clarification, Parse};
use obtea_scenario::Scenario;
use serde::Deserialize;
use serde_json::{json, Value};
use std::sync::Arc;
use std::time::{Duration, Instant};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterpretRequest {
    pub scenario: String,
    pub instruction: String,
    /// The answer to the clarification this instruction gave: an option's number or text.
    pub answer: Option<String>,
}

fn norm(s: &str) -> String {
    s.chars()
        .filter(|c| !c.is_whitespace())
        .flat_map(char::to_lowercase)
        .collect()
}

/// The option `answer` picks: a number from 1, or an option's text.
fn chosen_option(c: &Clarification, answer: &str) -> Result<usize, ApiError> {
    let n = c.options.len();
    if let Ok(k) = answer.trim().parse::<usize>() {
        if (1..=n).contains(&k) {
            return Ok(k - 1);
        }
    }
    c.options
        .iter()
        .position(|o| norm(o) == norm(answer))
        .ok_or_else(|| ApiError::InvalidField {
            field: "answer".into(),
            message: format!(
                "`{answer}` is not an option of the question; give a number from 1 to {n} or one of: {}",
                c.options.join(", ")
            ),
        })
}

/// The parse the chosen option leads to, and the instruction it was read from: obtea-intent's
/// dialogue, given the option's number.
fn answered(
    loaded: &Loaded,
    text: &str,
    c: &Clarification,
    option: usize,
) -> Result<(String, Parse), ApiError> {
    let number = (option + 1).to_string();
    let next = continue_with_answer_in(&loaded.scenario, &loaded.lexicon, text, c, &number)
        .map_err(|e| ApiError::InvalidField {
            field: "answer".into(),
            message: e.to_string(),
        })?;
    Ok((next.instruction, next.parse))
}

fn parse_json(sc: &Scenario, text: &str, p: &Parse) -> Value {
    let not_understood: Vec<Value> = p
        .unaccounted
        .iter()
        .filter_map(|r| {
            let t = text.get(r.clone())?;
            Some(json!({"start": r.start, "end": r.end, "text": t}))
        })
        .collect();
    let clarification = p.clarification.as_ref().map(|c| {
        json!({"reason": c.reason, "question": c.question, "options": c.options,
            "span": c.span.as_ref().map(|r| Span::range("instruction", r.start, r.end))})
    });
    json!({
        "instruction": text,
        "goal": p.goal.as_ref().map(|g| g.formula.to_string()),
        "dnf": p.goal.as_ref().map(|g| crate::planning::dnf_names(sc, g)),
        "confidence": p.confidence,
        "not_understood": not_understood,
        "clarification": clarification,
    })
}

fn interpret_blocking(loaded: &Loaded, req: &InterpretRequest) -> Result<Value, ApiError> {
    let sc = &loaded.scenario;
    let first = parse(sc, &loaded.lexicon, &req.instruction);
    let (Some(answer), Some(c)) = (&req.answer, &first.clarification) else {
        return Ok(parse_json(sc, &req.instruction, &first));
    };
    let option = chosen_option(c, answer)?;
    let (text, p) = answered(loaded, &req.instruction, c, option)?;
    let mut out = parse_json(sc, &text, &p);
    out["answered"] = json!({"option": c.options[option], "question": c.question,
        "original_instruction": req.instruction});
    Ok(out)
}

pub async fn interpret(
    State(app): State<Arc<App>>,
    crate::request::JsonBody(req): crate::request::JsonBody<InterpretRequest>,
) -> Result<Response, ApiError> {
    let loaded = app.scenario(&req.scenario)?;
    let chars = req.instruction.chars().count();
    if chars > app.config.max_instruction_chars {
        return Err(ApiError::OverLimit {
            what: format!("an instruction of {chars} characters"),
            limit: "max_instruction_chars",
            limit_value: app.config.max_instruction_chars as u64,
        });
    }
    let deadline = Instant::now() + app.config.timeout.min(Duration::from_secs(30));
    let out = app
        .run_blocking(deadline, move || interpret_blocking(&loaded, &req))
        .await?;
    Ok(axum::Json(out).into_response())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_option_is_chosen_by_number_or_text_and_nothing_else() {
        let c = Clarification {
            reason: obtea_intent::ClarifyReason::Ambiguous,
            question: "Which one?".into(),
            options: vec!["Table1".into(), "Table2".into()],
            span: None,
        };
        assert_eq!(chosen_option(&c, "2").unwrap(), 1);
        assert_eq!(chosen_option(&c, " table1 ").unwrap(), 0);
        assert!(chosen_option(&c, "3").is_err());
        assert!(chosen_option(&c, "Table").is_err());
    }
}
