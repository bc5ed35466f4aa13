//! The answer to a clarification question: an option's number or free words, read with the
//! same parser. A meaning chosen (a goal, for "What should be done with the TV?") is the goal.
//! Otherwise the answer's words are put into the instruction, by the first rewrite the parser
//! reads as a goal with no question of its own (that mentions the object, when the answer
//! names one), tried in this order: in the place of the words asked about; in the place of
//! the words an object's spoken names share ("the table" for "table 2"); after the
//! instruction, bare or with a preposition; with a preposition after each word; in the place
//! of any other run of one to three words. When no rewrite reads so, the first one is parsed
//! and its question is the next one. The CLI's terminal dialogue, Python's
//! `NeedsClarification.answer` and the console's `answer` all go through here.

use crate::interpreter::Parser;
use crate::lexicon::Lexicon;
use crate::parser::{parse, Clarification, ClarifyReason, Parse};
use obtea_scenario::{ObjectId, Scenario};
use std::ops::Range;

/// Why an answer cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AnswerError {
    #[error("the answer is empty")]
    Empty,
    #[error("there is no option {number}: the question has {count} option(s)")]
    NoSuchOption { number: usize, count: usize },
}

/// The instruction as the answer completes it, and its interpretation.
#[derive(Debug, Clone)]
pub struct Answered {
    /// The instruction with the answer in it (unchanged when a meaning was chosen): what a
    /// further answer continues.
    pub instruction: String,
    /// A goal, or the next question.
    pub parse: Parse,
}

/// Longest run of words an answer may replace.
const MAX_REPLACED_WORDS: usize = 3;
/// Words of an instruction searched for a place to put an answer.
const MAX_SEARCHED_WORDS: usize = 64;
/// Rewrites parsed at most for one answer: the parser takes well under a millisecond an
/// instruction, so an answer that fits nowhere costs a bounded fraction of a second.
const MAX_REWRITES: usize = 256;
/// Prepositions an answered object may be added with, where the instruction left it out.
const PREPOSITIONS: [&str; 5] = ["to", "on", "in", "at", "into"];

/// The interpretation of `instruction` once `answer` is given to `clarification` (asked
/// about that instruction): a goal, or the next question.
pub fn continue_with_answer(
    parser: &Parser,
    instruction: &str,
    clarification: &Clarification,
    answer: &str,
) -> Result<Answered, AnswerError> {
    continue_with_answer_in(
        parser.scenario,
        &parser.lexicon,
        instruction,
        clarification,
        answer,
    )
}

/// [`continue_with_answer`] with the scenario and its lexicon apart (a server keeps them so).
pub fn continue_with_answer_in(
    sc: &Scenario,
    lex: &Lexicon,
    instruction: &str,
    clarification: &Clarification,
    answer: &str,
) -> Result<Answered, AnswerError> {
    let answer = answer.trim();
    if answer.is_empty() {
        return Err(AnswerError::Empty);
    }
    let chosen = match answer.parse::<usize>() {
        Ok(number) => clarification
            .options
            .get(number.wrapping_sub(1))
            .cloned()
            .ok_or(AnswerError::NoSuchOption {
                number,
                count: clarification.options.len(),
            })?,
        Err(_) => answer.to_string(),
    };
    // A meaning chosen among several ("IsSwitchedOn(tv)") is the goal itself.
    if chosen.contains('(') {
        if let Ok(goal) = sc.parse_goal(&chosen) {
            return Ok(Answered {
                instruction: instruction.to_string(),
                parse: Parse::of_goal(chosen, goal),
            });
        }
    }
    let object = sc.object_id(&chosen);
    let spoken: Vec<String> = match object {
        Some(o) => lex.spoken(o).to_vec(),
        None => Vec::new(),
    };
    let words = spoken.first().cloned().unwrap_or(chosen);
    let candidates = rewrites(instruction, clarification, &words, &spoken);
    let reads = |p: &Parse| {
        p.goal.is_some()
            && p.clarification.is_none()
            && object.is_none_or(|o: ObjectId| p.mentioned.contains(&o))
    };
    for text in candidates.iter().take(MAX_REWRITES) {
        let p = parse(sc, lex, text);
        if reads(&p) {
            return Ok(Answered {
                instruction: text.clone(),
                parse: p,
            });
        }
    }
    // Nothing reads as a goal: the first rewrite's question is the next one.
    let text = candidates.into_iter().next().unwrap_or_default();
    Ok(Answered {
        parse: parse(sc, lex, &text),
        instruction: text,
    })
}

/// Byte ranges of the words of `text`.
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

/// The rewrites of `text` that put `words` (an object's first spoken name, or the answer as
/// said) in it, most likely first (see the module's documentation), without repeats.
fn rewrites(text: &str, c: &Clarification, words: &str, spoken: &[String]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut push = |t: String| {
        if !out.contains(&t) {
            out.push(t);
        }
    };
    let replaced = |r: &Range<usize>| format!("{}{words}{}", &text[..r.start], &text[r.end..]);
    if let (Some(span), ClarifyReason::UnknownObject | ClarifyReason::Ambiguous) =
        (&c.span, c.reason)
    {
        if text.get(span.clone()).is_some() {
            push(replaced(span));
        }
    }
    let ranges: Vec<Range<usize>> = word_ranges(text)
        .into_iter()
        .take(MAX_SEARCHED_WORDS)
        .collect();
    let shared: Vec<String> = spoken
        .iter()
        .flat_map(|s| s.split_whitespace().map(str::to_lowercase))
        .collect();
    let mut runs: Vec<(bool, Range<usize>)> = Vec::new();
    for len in 1..=MAX_REPLACED_WORDS {
        for w in ranges.windows(len) {
            let all_shared = w
                .iter()
                .all(|r| shared.contains(&text[r.clone()].to_lowercase()));
            runs.push((all_shared, w[0].start..w[len - 1].end));
        }
    }
    for (_, r) in runs.iter().filter(|(s, _)| *s) {
        push(replaced(r));
    }
    let bare = text.trim_end_matches(['.', '!', '?', ' ']);
    push(format!("{bare} {words}"));
    for p in PREPOSITIONS {
        push(format!("{bare} {p} {words}"));
    }
    for w in &ranges {
        for p in PREPOSITIONS {
            push(format!("{} {p} {words}{}", &text[..w.end], &text[w.end..]));
        }
    }
    for (_, r) in runs.iter().filter(|(s, _)| !*s) {
        push(replaced(r));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use obtea_scenario::Scenario;

    fn cafe() -> Scenario {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/cafe.toml");
        Scenario::from_file(path).expect("scenario")
    }

    /// The parse after answering `text`'s question with `answer`; `Err(option)` answers with
    /// the number of that option.
    fn answered(text: &str, answer: Result<&str, &str>) -> Parse {
        let sc = cafe();
        let p = Parser::new(&sc);
        let c = p.parse(text).clarification.expect("a question");
        let words = match answer {
            Ok(w) => w.to_string(),
            Err(option) => {
                let n = c.options.iter().position(|o| o == option).expect("offered");
                (n + 1).to_string()
            }
        };
        continue_with_answer(&p, text, &c, &words).unwrap().parse
    }

    #[test]
    fn an_option_number_puts_that_object_where_the_question_was() {
        let next = answered("Bring me a pizza to table 2.", Err("Dessert"));
        assert_eq!(next.goal_text.as_deref(), Some("On(Dessert,Table2)"));
    }

    #[test]
    fn free_words_are_parsed_in_the_place_of_the_word_asked_about() {
        let next = answered("Bring me a pizza to table 2.", Ok("a yoghurt"));
        assert_eq!(next.goal_text.as_deref(), Some("On(Yogurt,Table2)"));
    }

    #[test]
    fn a_chosen_meaning_is_the_goal() {
        let next = answered("Table one.", Err("IsClean(Table1)"));
        assert_eq!(next.goal_text.as_deref(), Some("IsClean(Table1)"));
        assert!(next.clarification.is_none());
    }

    #[test]
    fn an_answer_out_of_range_or_empty_is_an_error() {
        let sc = cafe();
        let p = Parser::new(&sc);
        let c = p
            .parse("Bring me a pizza.")
            .clarification
            .expect("a question");
        let count = c.options.len();
        assert_eq!(
            continue_with_answer(&p, "Bring me a pizza.", &c, "99").err(),
            Some(AnswerError::NoSuchOption { number: 99, count })
        );
        assert_eq!(
            continue_with_answer(&p, "Bring me a pizza.", &c, "  ").err(),
            Some(AnswerError::Empty)
        );
    }

    #[test]
    fn a_place_left_out_is_added_with_a_preposition() {
        let next = answered("Bring a coffee.", Err("Bar"));
        assert_eq!(next.goal_text.as_deref(), Some("On(Coffee,Bar)"));
    }

    #[test]
    fn an_ambiguous_mention_is_replaced_by_the_chosen_object() {
        for table in ["Table1", "Table2", "Table3"] {
            let next = answered("Bring a coffee to the table.", Err(table));
            assert_eq!(
                next.goal_text.as_deref(),
                Some(format!("On(Coffee,{table})").as_str())
            );
        }
    }

    #[test]
    fn an_answer_that_fits_nowhere_asks_about_itself_in_the_place_asked_about() {
        let sc = cafe();
        let p = Parser::new(&sc);
        let text = "bring a pizza to table 2";
        let c = p.parse(text).clarification.expect("a question");
        let next = continue_with_answer(&p, text, &c, "burger").unwrap();
        assert_eq!(next.instruction, "bring a burger to table 2");
        let again = next
            .parse
            .clarification
            .expect("a question about the burger");
        assert!(again.question.contains("burger"), "{}", again.question);
    }

    #[test]
    fn rewrites_keep_the_text_around_them() {
        let c = Clarification {
            reason: ClarifyReason::MissingArgument,
            question: String::new(),
            options: Vec::new(),
            span: None,
        };
        let r = rewrites("Bring it to the table.", &c, "table 1", &["table 1".into()]);
        assert_eq!(r[0], "Bring it to the table 1.");
        assert!(r.contains(&"Bring it to the table table 1".to_string()));
        assert!(r.contains(&"Bring it to the table to table 1".to_string()));
        assert!(r.contains(&"Bring it to table 1.".to_string()));
        let distinct: std::collections::HashSet<&String> = r.iter().collect();
        assert_eq!(distinct.len(), r.len());
    }
}
