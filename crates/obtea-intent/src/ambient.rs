//! Ambient states: "It's freezing in here.", "It's way too dark in here." say how the place
//! is, name no object and ask for nothing; the goal is what the scenario offers against it.
//! The adjective is read in its commonest sense; a participle that is no adjective is read as
//! the adjective its verb is defined by ("freeze: be very cold").
//!
//! What an appliance is for comes from WordNet: the words of its names and the glosses of
//! their senses about artifacts ("air conditioner: a system that keeps air cool and dry";
//! "lamp: an artificial source of visible illumination"). The adjective said is widened to its
//! head: the head it is similar to ("freezing" → cold) and the clusters that head refers to
//! ("cold" also see "cool"); its opposite is the antonym head's cluster with its satellites
//! ("dark" → light, lit, illuminated). An appliance whose words meet the opposite counters
//! the state: switched on ("dark" → the lights on, any one of them). One whose words meet the
//! state said makes it: switched off ("freezing" → the AC off), only when it is the only one
//! (several would be a guess which). Only appliances the lexicon says "{x} on" and "{x} off"
//! of are considered; anything else, or both at once, is no reading (the question stands).

use crate::knowledge::{Basis, Reading};
use crate::lexicon::Lexicon;
use crate::parser::Parse;
use crate::wordnet::{PartOfSpeech, Relation, WordNet};
use crate::words::{key, Token};
use obtea_scenario::{ObjectId, Scenario};
use std::collections::HashSet;

/// Words between "it is" and the adjective ("it's getting way too cold").
const DEGREE: &[&str] = &[
    "too",
    "so",
    "very",
    "really",
    "way",
    "getting",
    "quite",
    "pretty",
    "bit",
    "a",
    "little",
    "rather",
    "awfully",
    "terribly",
    "super",
    "extremely",
    "all",
    "kind",
    "of",
    "sort",
    "far",
    "much",
    "become",
    "becoming",
    "still",
];

/// Words after the adjective that keep the sentence about the place ("in here", "to read").
const PLACE_ENDS: &[&str] = &[
    "in", "here", "there", "inside", "now", "today", "tonight", "to",
];

/// WordNet's lexicographer file of artifacts (`noun.artifact`).
const ARTIFACT_FILE: u8 = 6;

/// The adjective of an instruction that is one ambient sentence: "it is", degree words, the
/// adjective, then the place or a purpose ("in here", "to read"), then the end.
fn ambient_adjective(tokens: &[Token]) -> Option<(usize, &str)> {
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    if raws.iter().filter(|w| **w == ".").count() > 1
        || raws.contains(&",")
        || raws.first() != Some(&"it")
        || !matches!(raws.get(1), Some(&"is" | &"was" | &"gets" | &"feels"))
    {
        return None;
    }
    let mut i = 2;
    while raws.get(i).is_some_and(|w| DEGREE.contains(w)) {
        i += 1;
    }
    let adj = *raws.get(i)?;
    let rest = &raws[i + 1..];
    let ends = rest
        .first()
        .is_none_or(|w| *w == "." || PLACE_ENDS.contains(w));
    ends.then_some((i, adj))
}

/// WordNet's lexicographer files of verbs of bodily states, stative verbs and weather
/// (`verb.body`, `verb.stative`, `verb.weather`).
const STATE_VERB_FILES: [u8; 3] = [29, 42, 43];

/// The adjective a stative verb is defined by ("freeze: be very cold" for "it's freezing",
/// "swelter: be uncomfortably hot"), of its first sense WordNet defines so.
fn adjective_of_verb(wn: &WordNet, verb: &str) -> Option<String> {
    for base in wn.base_forms(PartOfSpeech::Verb, verb) {
        for sense in wn.senses(PartOfSpeech::Verb, &base) {
            let Some(s) = wn.synset(PartOfSpeech::Verb, sense) else {
                continue;
            };
            // A state of the body, of the weather, or a stative verb: "boil: be agitated", of
            // the motion of water, says nothing about the place.
            if !STATE_VERB_FILES.contains(&s.lexicographer_file) {
                continue;
            }
            let definition = s.gloss.trim_start_matches('(');
            let definition = definition.split([';', ',', ')']).next().unwrap_or("");
            let mut words = definition.split_whitespace();
            if words.next() != Some("be") {
                continue;
            }
            let adj = words.find(|w| !DEGREE.contains(w) && !w.ends_with("ly"))?;
            if !wn.senses(PartOfSpeech::Adjective, adj).is_empty() {
                return Some(adj.to_string());
            }
        }
    }
    None
}

/// The words of the adjective heads of `adj`'s commonest sense and the clusters they refer
/// to (the said state), and of their antonyms' clusters with satellites (its opposite).
fn clusters(wn: &WordNet, adj: &str) -> (HashSet<String>, HashSet<String>) {
    let mut same: HashSet<String> = HashSet::new();
    let mut opposite: HashSet<String> = HashSet::new();
    // With its satellites ("dark" → light, lit, illuminated), or only the head and the
    // clusters it refers to ("cold" → cool): an appliance that makes the state said must say
    // so plainly ("baking", a satellite of hot, is what an oven is used for, not its heat).
    let cluster = |head: u32, out: &mut HashSet<String>, satellites: bool| {
        let Some(h) = wn.synset(PartOfSpeech::Adjective, head) else {
            return;
        };
        out.extend(h.words.iter().cloned());
        for p in &h.pointers {
            if p.relation == Relation::AlsoSee || (satellites && p.relation == Relation::Similar) {
                if let Some(s) = wn.synset(PartOfSpeech::Adjective, p.target.1) {
                    out.extend(s.words);
                }
            }
        }
    };
    for base in wn.base_forms(PartOfSpeech::Adjective, adj) {
        // The commonest sense only: "hot" has 21, "stolen" and "sexy" among them.
        for sense in wn
            .senses(PartOfSpeech::Adjective, &base)
            .into_iter()
            .take(1)
        {
            let Some(s) = wn.synset(PartOfSpeech::Adjective, sense) else {
                continue;
            };
            // A head has an antonym ("hot" vs "cold"); a satellite points to its head
            // ("freezing" → cold), a head to its satellites.
            let head = s.pointers.iter().any(|p| p.relation == Relation::Antonym);
            let heads: Vec<u32> = if head {
                vec![sense]
            } else {
                s.pointers
                    .iter()
                    .filter(|p| p.relation == Relation::Similar)
                    .map(|p| p.target.1)
                    .collect()
            };
            for h in heads {
                cluster(h, &mut same, false);
                let Some(head) = wn.synset(PartOfSpeech::Adjective, h) else {
                    continue;
                };
                for p in head
                    .pointers
                    .iter()
                    .filter(|p| p.relation == Relation::Antonym)
                {
                    cluster(p.target.1, &mut opposite, true);
                }
            }
        }
    }
    (same, opposite)
}

/// The words that say what object `o` is and does: those of its names, and of the definition
/// of each name's commonest sense about artifacts.
fn purpose_words(wn: &WordNet, lex: &Lexicon, o: ObjectId) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for name in lex.spoken(o) {
        out.extend(name.split_whitespace().map(str::to_string));
        for base in wn.base_forms(PartOfSpeech::Noun, name) {
            // The commonest sense about artifacts: "tap" the faucet, not the tool for cutting
            // threads.
            let artifact = wn
                .senses(PartOfSpeech::Noun, &base)
                .into_iter()
                .filter_map(|sense| wn.synset(PartOfSpeech::Noun, sense))
                .find(|s| s.lexicographer_file == ARTIFACT_FILE);
            if let Some(s) = artifact {
                let definition = s.gloss.split(';').next().unwrap_or("");
                out.extend(
                    definition
                        .split(|c: char| !c.is_ascii_alphabetic())
                        .filter(|w| w.len() >= 4)
                        .map(str::to_lowercase),
                );
            }
        }
    }
    out
}

/// Endings that leave a word's meaning ("illuminat-ed", "illuminat-ion", "light-ed").
const ENDINGS: &[&str] = &[
    "", "e", "s", "es", "ed", "d", "ing", "ion", "ation", "er", "y",
];

/// Whether two words are one word or inflections of one stem of five letters or more
/// ("illuminated", "illumination"; "light", "lighted"; never "overhead", "overheated").
fn same_stem(a: &str, b: &str) -> bool {
    if a == b {
        return true;
    }
    let common = a.bytes().zip(b.bytes()).take_while(|(x, y)| x == y).count();
    let ending = |w: &str| w.get(common..).is_some_and(|e| ENDINGS.contains(&e));
    common >= 5 && ending(a) && ending(b)
}

fn meets(words: &[String], cluster: &HashSet<String>) -> Option<String> {
    words
        .iter()
        .find(|w| cluster.iter().any(|c| !c.contains(' ') && same_stem(w, c)))
        .cloned()
}

/// The goal that undoes an ambient state the instruction alone says, with its reading.
pub(crate) fn ambient_goal(
    sc: &Scenario,
    lex: &Lexicon,
    wn: &WordNet,
    tokens: &[Token],
) -> Option<Parse> {
    let (at, said) = ambient_adjective(tokens)?;
    let adj = if wn.base_forms(PartOfSpeech::Adjective, said).is_empty() {
        adjective_of_verb(wn, said)?
    } else {
        said.to_string()
    };
    let adj = adj.as_str();
    let (same, opposite) = clusters(wn, adj);
    if same.is_empty() {
        return None;
    }
    let state = |o: ObjectId, word: &str| {
        crate::states::state_phrases(lex, &[key(word)], &[o])
            .first()
            .and_then(|&p| crate::resolve::instantiate(sc, &lex.phrases[p].template, &[o]))
    };
    let mut on = Vec::new();
    let mut off = Vec::new();
    for o in 0..lex.spoken.len() as ObjectId {
        let (Some(switched_on), Some(switched_off)) = (state(o, "on"), state(o, "off")) else {
            continue;
        };
        let words = purpose_words(wn, lex, o);
        match (meets(&words, &opposite), meets(&words, &same)) {
            (Some(w), None) => on.push((o, switched_on, w)),
            (None, Some(w)) => off.push((o, switched_off, w)),
            _ => {}
        }
    }
    let name = |o: ObjectId| lex.spoken(o)[0].clone();
    let (formula, why) = match (on.len(), off.len()) {
        (n, 0) if n > 0 => {
            let names: Vec<String> = on.iter().map(|x| name(x.0)).collect();
            let via = &on[0].2;
            let why = format!(
                "an ambient state: {} counters it (\"{via}\" is the opposite of \"{adj}\", WordNet)",
                names.join(" or ")
            );
            (
                crate::formula::F::or(on.into_iter().map(|x| x.1).collect()),
                why,
            )
        }
        (0, 1) => {
            let (o, f, via) = off.pop()?;
            let why = format!(
                "an ambient state: {} makes it (\"{via}\" is like \"{adj}\", WordNet), so off",
                name(o)
            );
            (f, why)
        }
        _ => return None,
    };
    let goal_text = formula.text(sc);
    let goal = sc.parse_goal(&goal_text).ok()?;
    let mut p = Parse::of_goal(goal_text, goal);
    p.readings.push(Reading {
        said: said.to_string(),
        read_as: "the state that undoes it".to_string(),
        basis: Basis::Opposite,
        why,
        span: tokens[at].span.clone(),
    });
    Some(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::words::tokenize;

    fn goal(scenario: &str, text: &str) -> Option<String> {
        let path = format!("{}/../../scenarios/{scenario}", env!("CARGO_MANIFEST_DIR"));
        let sc = Scenario::from_file(&path).expect("scenario");
        let lex = Lexicon::build(&sc).0;
        let wn = crate::knowledge::resources()
            .wordnet
            .as_ref()
            .expect("WordNet installed (scripts/test.sh)");
        ambient_goal(&sc, &lex, wn, &tokenize(text)).and_then(|p| p.goal_text)
    }

    #[test]
    fn an_ambient_state_is_undone_by_what_the_scenario_offers() {
        // Heat: the AC keeps air cool; cold: the AC makes it, so off.
        assert_eq!(
            goal("cafe.toml", "It's getting hot.").as_deref(),
            Some("Active(AC)")
        );
        assert_eq!(
            goal("cafe.toml", "it is so chilly in here").as_deref(),
            Some("~Active(AC)")
        );
        // A stative verb WordNet defines by its adjective: swelter is "be uncomfortably hot".
        assert_eq!(
            goal("cafe.toml", "It's sweltering.").as_deref(),
            Some("Active(AC)")
        );
        // Darkness: any one light.
        let dark = goal("virtualhome.toml", "It's very dim in here.");
        assert_eq!(
            dark.as_deref(),
            Some("IsSwitchedOn(lightswitch) | IsSwitchedOn(tablelamp)")
        );
    }

    #[test]
    fn anything_but_one_ambient_sentence_is_left_to_the_parser() {
        assert_eq!(goal("cafe.toml", "It's late."), None);
        assert_eq!(goal("cafe.toml", "It's hot, bring me a water."), None);
        // An oven is used for "baking" (a satellite of hot): it does not make the heat.
        assert_eq!(goal("virtualhome.toml", "It's getting hot in here."), None);
        // Nothing in RobotHow-small switches against the cold.
        assert_eq!(goal("robothow_small.toml", "It is freezing in here."), None);
    }
}
