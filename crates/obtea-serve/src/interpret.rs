//! `POST /api/interpret`: an instruction through obtea-intent's offline parser — goal, DNF,
//! confidence, the words it did not account for, or a clarification with options.
//!
//! An `answer` continues a clarification. obtea-intent has no dialogue API yet, so the answer
//! is resolved here: it must be one of the question's options, by number (1-based) or by text
//! (case and spaces ignored). An option that is itself a goal formula is the goal. An object
//! option is put into the instruction: its spoken form replaces a run of one to three words
//! (runs of words the option's spoken forms share — the mention that was ambiguous — first,
//! then every other run in order), or is added after a word with a preposition; the first
//! rewrite the parser reads as a complete goal that mentions the object, with no question of
//! its own, is the answer, and the rewritten instruction is returned beside it.

use crate::error::{ApiError, Span};
use crate::state::{App, Loaded};
use axum::extract::State;
use axum::response::{IntoResponse, Response};
use obtea_intent::{parse, Clarification, Parse};
use obtea_scenario::Scenario;
use serde::Deserialize;
use serde_json::{json, Value};
use std::ops::Range;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Longest run of words an object option may replace.
const MAX_REPLACED_WORDS: usize = 3;
/// Words of an instruction searched for a place to put an answer (bounds the parses).
const MAX_SEARCHED_WORDS: usize = 64;
/// Prepositions an answered object may be added with, where the instruction left it out.
const PREPOSITIONS: [&str; 5] = ["to", "on", "in", "at", "into"];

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

/// Byte ranges of the instruction's words.
fn word_ranges(text: &str) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, ch) in text.char_indices() {
        let inside = ch.is_alphanumeric() || ch == '\'' || ch == '-';
        match (inside, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push(s..i);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push(s..text.len());
    }
    out
}

/// The rewrites of `text` that put `spoken` in it, most likely first.
fn rewrites(text: &str, spoken: &[String]) -> Vec<String> {
    let words: Vec<Range<usize>> = word_ranges(text)
        .into_iter()
        .take(MAX_SEARCHED_WORDS)
        .collect();
    let said = spoken.first().map(String::as_str).unwrap_or_default();
    let shared: Vec<String> = spoken
        .iter()
        .flat_map(|s| s.split_whitespace().map(str::to_lowercase))
        .collect();
    let mut runs: Vec<(bool, Range<usize>)> = Vec::new();
    for len in 1..=MAX_REPLACED_WORDS {
        for w in words.windows(len) {
            let all_shared = w
                .iter()
                .all(|r| shared.contains(&text[r.clone()].to_lowercase()));
            runs.push((!all_shared, w[0].start..w[len - 1].end));
        }
    }
    // Stable: within each group, shorter runs and earlier ones first.
    runs.sort_by_key(|(other, _)| *other);
    let mut out: Vec<String> = runs
        .into_iter()
        .map(|(_, r)| format!("{}{said}{}", &text[..r.start], &text[r.end..]))
        .collect();
    for w in &words {
        for p in PREPOSITIONS {
            out.push(format!("{} {p} {said}{}", &text[..w.end], &text[w.end..]));
        }
    }
    out
}

/// The parse an answer leads to, and the instruction it was read from.
fn answered(
    loaded: &Loaded,
    text: &str,
    c: &Clarification,
    option: usize,
    deadline: Instant,
) -> Result<(String, Parse), ApiError> {
    let sc = &loaded.scenario;
    let chosen = &c.options[option];
    if let Ok(goal) = sc.parse_goal(chosen) {
        let mut p = parse(sc, &loaded.lexicon, text);
        p.goal_text = Some(goal.formula.to_string());
        p.goal = Some(goal);
        p.clarification = None;
        return Ok((text.to_string(), p));
    }
    let not_found = || ApiError::InvalidField {
        field: "answer".into(),
        message: format!("cannot place `{chosen}` in the instruction; rephrase it instead"),
    };
    let object = sc.object_id(chosen).ok_or_else(not_found)?;
    for candidate in rewrites(text, loaded.lexicon.spoken(object)) {
        if Instant::now() > deadline {
            break;
        }
        let p = parse(sc, &loaded.lexicon, &candidate);
        if p.goal.is_some() && p.clarification.is_none() && p.mentioned.contains(&object) {
            return Ok((candidate, p));
        }
    }
    Err(not_found())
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

fn interpret_blocking(
    loaded: &Loaded,
    req: &InterpretRequest,
    deadline: Instant,
) -> Result<Value, ApiError> {
    let sc = &loaded.scenario;
    let first = parse(sc, &loaded.lexicon, &req.instruction);
    let (Some(answer), Some(c)) = (&req.answer, &first.clarification) else {
        return Ok(parse_json(sc, &req.instruction, &first));
    };
    let option = chosen_option(c, answer)?;
    let (text, p) = answered(loaded, &req.instruction, c, option, deadline)?;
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
        .run_blocking(deadline, move || {
            interpret_blocking(&loaded, &req, deadline)
        })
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

    #[test]
    fn words_and_rewrites_keep_the_text_around_them() {
        let t = "Bring it to the table.";
        let w: Vec<&str> = word_ranges(t).into_iter().map(|r| &t[r]).collect();
        assert_eq!(w, ["Bring", "it", "to", "the", "table"]);
        let r = rewrites(t, &["table 1".into()]);
        assert_eq!(r[0], "Bring it to the table 1.");
        assert!(r.contains(&"Bring it to table 1.".to_string()));
    }
}
