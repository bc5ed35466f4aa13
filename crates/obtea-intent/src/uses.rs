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
use crate::vocab::{discourse, Discourse};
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

/// Words after which a clause of its own begins ("nobody is watching the TV but it's on").
const CLAUSE_OPENERS: &[&str] = &["but", "and", "so", "yet", "."];

/// Adverbs between "nobody is" and the use ("nobody is even watching").
const USE_ADVERBS: &[&str] = &["even", "really", "actually", "currently", "still"];

/// Whether `verb`'s commonest sense is a use.
pub(crate) fn is_use(wn: &WordNet, verb: &str) -> bool {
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
    if crate::words::several_sentences(&raws) || raws.contains(&",") {
        return None;
    }
    let opens = |list: &[&[&str]]| {
        list.iter()
            .find(|w| raws.len() > w.len() && raws[..w.len()] == w[..])
            .map(|w| w.len())
    };
    let nobody = Discourse::at(&discourse().no_use, &raws);
    let (mut at, state) = match (opens(WISHES), nobody) {
        (Some(n), _) => (n, "on"),
        (None, Some(n)) => (n, "off"),
        _ => return None,
    };
    while state == "off" && raws.get(at).is_some_and(|w| USE_ADVERBS.contains(w)) {
        at += 1;
    }
    let verb = *raws.get(at)?;
    if !is_use(wn, verb) {
        return None;
    }
    // The one object the rest of the sentence names.
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let mut objects: Vec<ObjectId> = Vec::new();
    let mut i = at + 1;
    // The end of a use may be followed by the state it leaves ("… but it's still on").
    let clause_end = raws[i..]
        .iter()
        .position(|w| CLAUSE_OPENERS.contains(w))
        .map_or(raws.len(), |p| i + p);
    let rest = if state == "off" && !tokens[clause_end..].iter().all(Token::is_punct) {
        &tokens[clause_end..]
    } else {
        &[]
    };
    let tokens = &tokens[..tokens.len() - rest.len()];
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
    let used = crate::states::state_phrases(lex, &[key(other)], &[o]);
    if used.is_empty() || !(rest.is_empty() || leaves_on(lex, rest, o, &used)) {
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

/// Whether `rest`, the clause after the end of a use, says only that `o` is still in one of
/// the states of `used` ("but it's still on", "and the TV is on"), the state the goal undoes.
fn leaves_on(lex: &Lexicon, rest: &[Token], o: ObjectId, used: &[usize]) -> bool {
    let keys: Vec<String> = rest.iter().map(|t| key(&t.text)).collect();
    let raws: Vec<&str> = rest.iter().map(|t| t.text.as_str()).collect();
    let mut i = 0;
    while raws.get(i).is_some_and(|w| CLAUSE_OPENERS.contains(w)) {
        i += 1;
    }
    let named = |i: usize| {
        lex.longest(&keys[i..]).iter().find_map(|f| match &f.sense {
            Sense::Objects { ids, .. } if ids[..] == [o] => Some(f.keys.len()),
            _ => None,
        })
    };
    match raws.get(i) {
        Some(&"it" | &"they") => i += 1,
        Some(_) => match named(i) {
            Some(n) => i += n,
            None => return false,
        },
        None => return false,
    }
    let persists = |i: usize| Discourse::at(&discourse().persistence, &raws[i..]);
    let mut copula = false;
    while let Some(w) = raws.get(i) {
        if matches!(*w, "is" | "are" | "was" | "were" | "been" | "has" | "have") {
            copula = true;
            i += 1;
        } else if let Some(n) = persists(i) {
            i += n;
        } else {
            break;
        }
    }
    let Some(state) = keys.get(i) else {
        return false;
    };
    let said = crate::states::state_phrases(lex, std::slice::from_ref(state), &[o]);
    copula && said.iter().any(|p| used.contains(p)) && rest[i + 1..].iter().all(Token::is_punct)
}

/// Subjects and auxiliaries before a want ("i am dying for", "we really need").
const WANTERS: &[&str] = &[
    "i", "we", "am", "are", "really", "so", "just", "would", "d", "m",
];

/// Words between the want and the thing ("a coffee", "some fresh air").
const THING_LEADS: &[&str] = &[
    "a", "an", "some", "the", "more", "fresh", "little", "bit", "of", "cup", "nice", "hot", "cold",
];

/// A need said as a want of a thing the scenario does not have ("I'm dying for a coffee",
/// "we need some fresh air"): the one appliance whose names or WordNet definition name the
/// thing ("coffee maker: a kitchen appliance for brewing coffee"; "window: … to admit light
/// or air") in its working state, the first of `[discourse] working_states` the lexicon says
/// of it ("on", "open"). The clause may follow another that names nothing of the scenario
/// ("it smells of burnt toast in here, we need some fresh air").
pub(crate) fn wanted_goal(
    sc: &Scenario,
    lex: &Lexicon,
    wn: &WordNet,
    tokens: &[Token],
) -> Option<Parse> {
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    // Nothing of the scenario is named: a thing it has is the parser's to read.
    if (0..keys.len()).any(|i| {
        lex.longest(&keys[i..])
            .iter()
            .any(|f| matches!(f.sense, Sense::Objects { .. }))
    }) {
        return None;
    }
    let d = discourse();
    let clause_start =
        |i: usize| i == 0 || matches!(raws[i - 1], "." | "," | ";" | "and" | "but" | "so");
    let (at, thing) = (0..raws.len()).find_map(|i| {
        if !clause_start(i) || !matches!(raws[i], "i" | "we") {
            return None;
        }
        let mut j = i + 1;
        while raws.get(j).is_some_and(|w| WANTERS.contains(w)) {
            j += 1;
        }
        let n = Discourse::at(&d.wants, &raws[j..])?;
        let mut t = j + n;
        while raws.get(t).is_some_and(|w| THING_LEADS.contains(w)) {
            t += 1;
        }
        let thing = *raws.get(t)?;
        let ends = raws.get(t + 1).is_none_or(|w| *w == "." || *w == ",");
        (ends && !wn.senses(PartOfSpeech::Noun, thing).is_empty()).then_some((t, thing))
    })?;
    let state = |o: ObjectId| {
        d.working_states.iter().find_map(|w| {
            let w = &w[0];
            crate::states::state_phrases(lex, &[key(w)], &[o])
                .first()
                .and_then(|&p| crate::resolve::instantiate(sc, &lex.phrases[p].template, &[o]))
                .map(|f| (f, w.clone()))
        })
    };
    let makers: Vec<(ObjectId, crate::formula::F, String)> = (0..lex.spoken.len() as ObjectId)
        .filter(|&o| {
            crate::ambient::words_of_purpose(wn, lex, o, 3)
                .iter()
                .any(|w| w == thing)
        })
        .filter_map(|o| state(o).map(|(f, w)| (o, f, w)))
        .collect();
    let [(o, f, w)] = &makers[..] else {
        return None;
    };
    let goal_text = f.text(sc);
    let goal = sc.parse_goal(&goal_text).ok()?;
    let mut parse = Parse::of_goal(goal_text, goal);
    parse.readings.push(Reading {
        said: thing.to_string(),
        read_as: w.clone(),
        basis: Basis::Verb,
        why: format!(
            "a want of {thing}: the {} gives it, {w} (its names and WordNet definition)",
            lex.spoken(*o)[0]
        ),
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
        let wn = crate::test_support::installed_wordnet();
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
        // The state it leaves may follow; another request may not.
        assert_eq!(
            goal("Nobody's watching the TV but it's still on.").as_deref(),
            Some("IsSwitchedOff(tv)")
        );
        assert_eq!(
            goal("Nobody is watching the TV but put it on the desk."),
            None
        );
    }

    #[test]
    fn a_want_of_what_an_appliance_gives_is_it_working() {
        let p = crate::test_support::parser("virtualhome");
        let Some(wn) = crate::knowledge::resources().wordnet.as_ref() else {
            return;
        };
        let want = |p: &crate::interpreter::Parser, text: &str| {
            wanted_goal(p.scenario, &p.lexicon, wn, &tokenize(text)).and_then(|p| p.goal_text)
        };
        // "coffee maker: a kitchen appliance for brewing coffee automatically".
        assert_eq!(
            want(&p, "I'm dying for a coffee.").as_deref(),
            Some("IsSwitchedOn(coffeemaker)")
        );
        assert_eq!(want(&p, "I'm dying for a sandwich."), None);
        // A thing of the scenario is the parser's to read.
        assert_eq!(want(&p, "I need a plate."), None);
        // "window: … to admit light or air": open.
        let home = crate::test_support::parser("robothow_small");
        assert_eq!(
            want(
                &home,
                "It smells of burnt toast in here, we need some fresh air."
            )
            .as_deref(),
            Some("IsOpen(window)")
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
