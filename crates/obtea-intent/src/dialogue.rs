//! The answer to a clarification question: an option's number or free words, read with the
//! same parser. An object chosen for the word asked about takes that word's place in the
//! instruction; a meaning chosen (a goal, for "What should be done with the TV?") is the goal;
//! words for a missing object are said after the instruction.

use crate::interpreter::Parser;
use crate::parser::{Clarification, ClarifyReason, Parse};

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

/// The interpretation of `instruction` once `answer` is given to `clarification` (asked
/// about that instruction): a goal, or the next question.
pub fn continue_with_answer(
    parser: &Parser,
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
    let sc = parser.scenario;
    // A meaning chosen among several ("IsSwitchedOn(tv)") is the goal itself.
    if chosen.contains('(') {
        if let Ok(goal) = sc.parse_goal(&chosen) {
            return Ok(Answered {
                instruction: instruction.to_string(),
                parse: Parse::of_goal(chosen, goal),
            });
        }
    }
    let words = match sc.object_id(&chosen) {
        Some(o) => parser
            .lexicon
            .spoken(o)
            .first()
            .cloned()
            .unwrap_or(chosen.clone()),
        None => chosen.clone(),
    };
    let text = match (&clarification.span, clarification.reason) {
        (Some(span), ClarifyReason::UnknownObject | ClarifyReason::Ambiguous)
            if instruction.get(span.clone()).is_some() =>
        {
            format!(
                "{}{words}{}",
                &instruction[..span.start],
                &instruction[span.end..]
            )
        }
        _ => format!(
            "{} {words}",
            instruction.trim_end_matches(['.', '!', '?', ' '])
        ),
    };
    Ok(Answered {
        parse: parser.parse(&text),
        instruction: text,
    })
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
}
