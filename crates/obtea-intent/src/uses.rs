//! Uses of a thing: "I want to watch TV.", "I'd like to use the computer." say what the
//! speaker will do with an appliance, not what the robot should do; the goal is the state that
//! use needs, the appliance on. "Nobody is watching the TV." says the use is over: off.
//!
//! A use is a verb whose commonest WordNet sense is one of perceiving, knowing or consuming
//! (`verb.perception`, `verb.cognition`, `verb.consumption`: watch, listen, check, read, use),
//! with the one object the sentence names; only an object the lexicon says "{x} on" and
//! "{x} off" of is switched. Anything else is no reading (the parser's question stands).

use crate::knowledge::{Basis, Reading};
use crate::lexicon::{Lexicon, Sense};
use crate::parser::Parse;
use crate::wordnet::{PartOfSpeech, WordNet};
use crate::words::{key, Token};
use obtea_scenario::{ObjectId, Scenario};

/// WordNet's lexicographer files of verbs of knowing, consuming and perceiving
/// (`verb.cognition`, `verb.consumption`, `verb.perception`).
const USE_VERB_FILES: [u8; 3] = [31, 34, 39];

/// How a wish to use something opens ("i want to", "i would like to", "i need to").
const WISHES: &[&[&str]] = &[
    &["i", "want", "to"],
    &["i", "wanna"],
    &["i", "need", "to"],
    &["i", "would", "like", "to"],
    &["i", "would", "love", "to"],
    &["i", "like", "to"],
    &["we", "want", "to"],
    &["we", "need", "to"],
    &["we", "would", "like", "to"],
];

/// How the end of a use is said ("nobody is watching", "no one is using").
const NOBODY: &[&[&str]] = &[&["nobody", "is"], &["no", "one", "is"], &["nobody", "s"]];

/// Whether `verb`'s commonest sense is a use.
fn is_use(wn: &WordNet, verb: &str) -> bool {
    wn.base_forms(PartOfSpeech::Verb, verb)
        .first()
        .and_then(|b| wn.senses(PartOfSpeech::Verb, b).first().copied())
        .and_then(|s| wn.synset(PartOfSpeech::Verb, s))
        .is_some_and(|s| USE_VERB_FILES.contains(&s.lexicographer_file))
}

/// The goal that a use of one appliance needs (on), or its end (off).
pub(crate) fn use_goal(
    sc: &Scenario,
    lex: &Lexicon,
    wn: &WordNet,
    tokens: &[Token],
) -> Option<Parse> {
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    if raws.iter().filter(|w| **w == ".").count() > 1 || raws.contains(&",") {
        return None;
    }
    let opens = |list: &[&[&str]]| {
        list.iter()
            .find(|w| raws.len() > w.len() && raws[..w.len()] == w[..])
            .map(|w| w.len())
    };
    let (at, state) = match (opens(WISHES), opens(NOBODY)) {
        (Some(n), _) => (n, "on"),
        (None, Some(n)) => (n, "off"),
        _ => return None,
    };
    let verb = raws[at];
    if !is_use(wn, verb) {
        return None;
    }
    // The one object the rest of the sentence names.
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let mut objects: Vec<ObjectId> = Vec::new();
    let mut i = at + 1;
    while i < tokens.len() {
        let forms = lex.longest(&keys[i..]);
        let mut n = 1;
        for f in &forms {
            match &f.sense {
                Sense::Objects { ids, .. } => {
                    objects.extend(ids);
                    n = f.keys.len();
                }
                // A cue after the verb makes it a request of its own: not only a use.
                Sense::Cue(_) => return None,
            }
        }
        i += n;
    }
    objects.dedup();
    let [o] = objects[..] else { return None };
    let p = crate::states::state_phrases(lex, &[key(state)], &[o]);
    let other = if state == "on" { "off" } else { "on" };
    if crate::states::state_phrases(lex, &[key(other)], &[o]).is_empty() {
        return None;
    }
    let f = crate::resolve::instantiate(sc, &lex.phrases[*p.first()?].template, &[o])?;
    let goal_text = f.text(sc);
    let goal = sc.parse_goal(&goal_text).ok()?;
    let mut parse = Parse::of_goal(goal_text, goal);
    let why = if state == "on" {
        format!(
            "a use of the {}: it must be on (\"{verb}\", WordNet)",
            lex.spoken(o)[0]
        )
    } else {
        format!(
            "nobody uses the {}: off (\"{verb}\", WordNet)",
            lex.spoken(o)[0]
        )
    };
    parse.readings.push(Reading {
        said: verb.to_string(),
        read_as: state.to_string(),
        basis: Basis::Verb,
        why,
        span: tokens[at].span.clone(),
    });
    Some(parse)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::words::tokenize;

    fn goal(text: &str) -> Option<String> {
        let p = crate::test_support::parser("virtualhome");
        let wn = crate::knowledge::resources()
            .wordnet
            .as_ref()
            .expect("WordNet installed (scripts/test.sh)");
        use_goal(p.scenario, &p.lexicon, wn, &tokenize(text)).and_then(|p| p.goal_text)
    }

    #[test]
    fn a_use_of_an_appliance_needs_it_on_and_its_end_off() {
        assert_eq!(
            goal("I need to use the computer.").as_deref(),
            Some("IsSwitchedOn(computer)")
        );
        assert_eq!(
            goal("We want to see the telly").as_deref(),
            Some("IsSwitchedOn(tv)")
        );
        assert_eq!(
            goal("No one is using the computer.").as_deref(),
            Some("IsSwitchedOff(computer)")
        );
    }

    #[test]
    fn anything_else_is_left_to_the_parser() {
        // A book is not switched; "put" is a request of its own; "buy" is no use.
        assert_eq!(goal("I want to read the book."), None);
        assert_eq!(goal("I want to put the book on the desk."), None);
        assert_eq!(goal("I would like to buy a TV."), None);
    }
}
