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

/// Words that open a result clause after "so" and the adjective ("so dark I can't see").
const RESULT_SUBJECTS: &[&str] = &["i", "we", "you", "nobody", "no"];

/// Prepositions before the place a sentence is about ("dark in the hallway").
const PLACE_PREPOSITIONS: &[&str] = &["in", "inside", "at"];

/// An ambient sentence: the adjective's token and the adjective, and the token of the place it
/// names, if any ("in the hallway", "the hallway is so dark"), which must then narrow the
/// appliances when it is the sentence's subject (`subject`).
struct Ambient<'a> {
    at: usize,
    adj: &'a str,
    place: Option<usize>,
    subject: bool,
}

/// The adjective of an instruction that is one ambient sentence: "it is" (or "the {place} is"),
/// degree words, the adjective, then the place or a purpose ("in here", "to read", "in the
/// hallway"), a result clause after "so" ("so dark I can't see"), or the end.
fn ambient_adjective(tokens: &[Token]) -> Option<Ambient<'_>> {
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    if crate::words::several_sentences(&raws) || raws.contains(&",") {
        return None;
    }
    let be = |w: Option<&&str>| matches!(w, Some(&"is" | &"was" | &"gets" | &"feels"));
    let (mut i, subject) = if raws.first() == Some(&"it") && be(raws.get(1)) {
        (2, None)
    } else if raws.first() == Some(&"the") && be(raws.get(2)) {
        (3, Some(1))
    } else {
        return None;
    };
    let mut so = false;
    while raws.get(i).is_some_and(|w| DEGREE.contains(w)) {
        so |= raws[i] == "so";
        i += 1;
    }
    let adj = *raws.get(i)?;
    let rest = &raws[i + 1..];
    let ends = rest
        .first()
        .is_none_or(|w| *w == "." || PLACE_ENDS.contains(w) || (so && RESULT_SUBJECTS.contains(w)));
    if !ends {
        return None;
    }
    // "in the hallway": a noun after the preposition and determiners.
    let place = subject.or_else(|| {
        let mut j = i + 1;
        if !raws.get(j).is_some_and(|w| PLACE_PREPOSITIONS.contains(w)) {
            return None;
        }
        j += 1;
        while raws
            .get(j)
            .is_some_and(|w| matches!(*w, "the" | "this" | "that" | "my" | "our"))
        {
            j += 1;
        }
        raws.get(j)
            .is_some_and(|w| !matches!(*w, "here" | "there" | "."))
            .then_some(j)
    });
    Some(Ambient {
        at: i,
        adj,
        place,
        subject: subject.is_some(),
    })
}

/// The words of the place noun `word` and its WordNet synonyms ("hallway": hall).
fn place_words(wn: &WordNet, word: &str) -> Vec<String> {
    let mut out = vec![word.to_string()];
    for base in wn.base_forms(PartOfSpeech::Noun, word) {
        for sense in wn.senses(PartOfSpeech::Noun, &base) {
            if let Some(s) = wn.synset(PartOfSpeech::Noun, sense) {
                out.extend(s.words.into_iter().filter(|w| !w.contains(' ')));
            }
        }
    }
    out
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
    words_of_purpose(wn, lex, o, 4)
}

/// [`purpose_words`] with the definitions' words of `min` letters or more.
pub(crate) fn words_of_purpose(
    wn: &WordNet,
    lex: &Lexicon,
    o: ObjectId,
    min: usize,
) -> Vec<String> {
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
                        .filter(|w| w.len() >= min)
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
    // "The AC is running but it's still way too warm in here": the ambient sentence after a
    // concession that the appliances it names are on already.
    let (from, already) = match ambient_adjective(tokens) {
        Some(_) => (0, Vec::new()),
        None => conceded(lex, tokens)?,
    };
    let tokens = &tokens[from..];
    let Ambient {
        at,
        adj: said,
        place,
        subject,
    } = ambient_adjective(tokens)?;
    // The place as the subject must be no thing of the scenario ("the soup is cold").
    if let Some(p) = place.filter(|_| subject) {
        let k = [key(&tokens[p].text)];
        if !lex.longest(&k).is_empty() || wn.senses(PartOfSpeech::Noun, &tokens[p].text).is_empty()
        {
            return None;
        }
    }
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
    if !already.is_empty() {
        return setting_goal(sc, lex, &same, &opposite, tokens, at, adj);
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
    // A place named narrows them to the appliances whose names say it ("dark in the hallway":
    // the hall light); one named as the subject must.
    if let Some(p) = place {
        let words = place_words(wn, &tokens[p].text.to_lowercase());
        let there = |o: ObjectId| {
            lex.spoken(o)
                .iter()
                .any(|s| s.split(' ').any(|w| words.iter().any(|p| p == w)))
        };
        let (mut on_there, mut off_there) = (on.clone(), off.clone());
        on_there.retain(|x| there(x.0));
        off_there.retain(|x| there(x.0));
        if !on_there.is_empty() || !off_there.is_empty() {
            on = on_there;
            off = off_there;
        } else if subject {
            return None;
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

/// WordNet's lexicographer file of verbs of weather (`verb.weather`: shine, blow, pour).
const WEATHER_FILE: u8 = 43;

/// "The sun is shining right into my eyes through the window": weather coming in through an
/// opening, with a verb WordNet files as weather in the progressive. The goal closes what the
/// opening names: the opening itself, or the one thing whose WordNet definition says it is for
/// it ("curtain: hanging cloth used as a blind (especially for a window)"), in the state
/// opposite to its "open" (of `[discourse] working_states`). Anything else named, or no such
/// thing, is no reading.
pub(crate) fn through_goal(
    sc: &Scenario,
    lex: &Lexicon,
    wn: &WordNet,
    tokens: &[Token],
) -> Option<Parse> {
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    if crate::words::several_sentences(&raws) {
        return None;
    }
    let weather = raws.iter().any(|w| {
        w.ends_with("ing")
            && wn
                .base_forms(PartOfSpeech::Verb, w)
                .iter()
                .flat_map(|b| wn.senses(PartOfSpeech::Verb, b))
                .filter_map(|s| wn.synset(PartOfSpeech::Verb, s))
                .any(|s| s.lexicographer_file == WEATHER_FILE)
    });
    let t = raws.iter().position(|w| *w == "through")?;
    let mut at = t + 1;
    while raws
        .get(at)
        .is_some_and(|w| matches!(*w, "the" | "a" | "that" | "this" | "my"))
    {
        at += 1;
    }
    let opening = *raws.get(at)?;
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    // The opening may be a thing of the scenario; nothing else may be.
    let mut named: Vec<ObjectId> = Vec::new();
    for i in 0..keys.len() {
        for f in lex.longest(&keys[i..]) {
            if let crate::lexicon::Sense::Objects { ids, .. } = &f.sense {
                if i != at {
                    return None;
                }
                named.extend(ids);
            }
        }
    }
    if !weather {
        return None;
    }
    let lazy = || crate::knowledge::resources().wordnet.as_ref();
    let open = &crate::vocab::discourse().working_states;
    let closed = |o: ObjectId| {
        open.iter().find_map(|w| {
            let p = crate::states::opposite_phrase(&lazy, lex, &w[0], o)?;
            crate::resolve::instantiate(sc, &lex.phrases[p].template, &[o])
        })
    };
    let covers: Vec<ObjectId> = if named.is_empty() {
        (0..lex.spoken.len() as ObjectId)
            .filter(|&o| words_of_purpose(wn, lex, o, 3).iter().any(|w| w == opening))
            .filter(|&o| closed(o).is_some())
            .collect()
    } else {
        named
    };
    let [o] = covers[..] else {
        return None;
    };
    let f = closed(o)?;
    let goal_text = f.text(sc);
    let goal = sc.parse_goal(&goal_text).ok()?;
    let mut parse = Parse::of_goal(goal_text, goal);
    parse.readings.push(Reading {
        said: opening.to_string(),
        read_as: lex.spoken(o)[0].clone(),
        basis: Basis::Opposite,
        why: format!(
            "weather through the {opening}: the {} closed against it (its names and WordNet definition)",
            lex.spoken(o)[0]
        ),
        span: tokens[at].span.clone(),
    });
    Some(parse)
}

/// Where the ambient sentence after "but" starts, and the appliances the clause before it
/// says are on ("the AC is running but …"), when it says so of one at least.
fn conceded(lex: &Lexicon, tokens: &[Token]) -> Option<(usize, Vec<ObjectId>)> {
    let b = tokens.iter().position(|t| t.text == "but")?;
    ambient_adjective(&tokens[b + 1..])?;
    let keys: Vec<String> = tokens[..b].iter().map(|t| key(&t.text)).collect();
    let mut on: Vec<ObjectId> = Vec::new();
    for i in 0..keys.len() {
        for f in lex.longest(&keys[i..]) {
            if let crate::lexicon::Sense::Objects { ids, .. } = &f.sense {
                for &o in ids {
                    let phrase = crate::states::state_phrases(lex, &[key("on")], &[o]);
                    let said = keys.iter().any(|k| {
                        crate::states::state_phrases(lex, std::slice::from_ref(k), &[o])
                            .iter()
                            .any(|p| phrase.contains(p))
                    });
                    if said && !phrase.is_empty() {
                        on.push(o);
                    }
                }
            }
        }
    }
    (!on.is_empty()).then_some((b + 1, on))
}

/// With the appliances on already, what is left against the state: the one phrase of a single
/// object (a setting) whose words meet the state's opposite and not the state ("too warm" with
/// the AC on: "cool {x}", the temperature low).
fn setting_goal(
    sc: &Scenario,
    lex: &Lexicon,
    same: &HashSet<String>,
    opposite: &HashSet<String>,
    tokens: &[Token],
    at: usize,
    adj: &str,
) -> Option<Parse> {
    let keyed = |c: &HashSet<String>| -> HashSet<String> {
        c.iter()
            .filter(|w| !w.contains(' '))
            .map(|w| key(w))
            .collect()
    };
    let (same, opposite) = (keyed(same), keyed(opposite));
    let mut found: Vec<(usize, String)> = Vec::new();
    for (p, ph) in lex.phrases.iter().enumerate() {
        if ph.slot_objects.len() != 1 || ph.slot_objects[0].len() != 1 {
            continue;
        }
        let mut words: Vec<&String> = Vec::new();
        for forms in lex.forms.values() {
            for f in forms {
                if let crate::lexicon::Sense::Cue(v) = &f.sense {
                    if v.iter().any(|c| c.0 == p) {
                        words.extend(&f.keys);
                    }
                }
            }
        }
        let meets = |c: &HashSet<String>| words.iter().find(|w| c.contains(w.as_str()));
        if let (Some(w), None) = (meets(&opposite), meets(&same)) {
            found.push((p, (*w).clone()));
        }
    }
    let [(p, via)] = &found[..] else {
        return None;
    };
    let o = *lex.phrases[*p].slot_objects[0].iter().next()?;
    let f = crate::resolve::instantiate(sc, &lex.phrases[*p].template, &[o])?;
    let goal_text = f.text(sc);
    let goal = sc.parse_goal(&goal_text).ok()?;
    let mut parse = Parse::of_goal(goal_text, goal);
    parse.readings.push(Reading {
        said: tokens[at].text.clone(),
        read_as: "the setting that undoes it".to_string(),
        basis: Basis::Opposite,
        why: format!(
            "an ambient state with the appliances on already: the {} setting (\"{via}\" is like the opposite of \"{adj}\", WordNet)",
            lex.spoken(o)[0]
        ),
        span: tokens[at].span.clone(),
    });
    Some(parse)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::words::tokenize;

    fn goal(scenario: &str, text: &str) -> Option<String> {
        let p = crate::test_support::parser(scenario);
        let wn = crate::test_support::installed_wordnet();
        ambient_goal(p.scenario, &p.lexicon, wn, &tokenize(text)).and_then(|p| p.goal_text)
    }

    #[test]
    fn an_ambient_state_is_undone_by_what_the_scenario_offers() {
        // Heat: the AC keeps air cool; cold: the AC makes it, so off.
        assert_eq!(
            goal("cafe", "It's getting hot.").as_deref(),
            Some("Active(AC)")
        );
        assert_eq!(
            goal("cafe", "it is so chilly in here").as_deref(),
            Some("~Active(AC)")
        );
        // A stative verb WordNet defines by its adjective: swelter is "be uncomfortably hot".
        assert_eq!(
            goal("cafe", "It's sweltering.").as_deref(),
            Some("Active(AC)")
        );
        // Darkness: any one light.
        let dark = goal("virtualhome", "It's very dim in here.");
        assert_eq!(
            dark.as_deref(),
            Some("IsSwitchedOn(lightswitch) | IsSwitchedOn(tablelamp)")
        );
    }

    #[test]
    fn a_place_named_narrows_the_appliances() {
        // The hall light's names say the hallway (WordNet: hallway, hall); the tube light's do not.
        assert_eq!(
            goal("cafe", "It's so dark in the hallway I nearly tripped.").as_deref(),
            Some("Active(HallLight)")
        );
        assert_eq!(
            goal("cafe", "The hallway is so dark I can't see a thing.").as_deref(),
            Some("Active(HallLight)")
        );
        // A place no name says leaves them all; as the subject, no reading.
        assert_eq!(
            goal("virtualhome", "It's very dim in the kitchen.").as_deref(),
            Some("IsSwitchedOn(lightswitch) | IsSwitchedOn(tablelamp)")
        );
        assert_eq!(goal("virtualhome", "The kitchen is very dim."), None);
        assert_eq!(goal("cafe", "The coffee is so cold."), None);
    }

    #[test]
    fn weather_through_an_opening_closes_what_covers_it() {
        let through = |scenario: &str, text: &str| {
            let p = crate::test_support::parser(scenario);
            let wn = crate::knowledge::resources().wordnet.as_ref()?;
            through_goal(p.scenario, &p.lexicon, wn, &tokenize(text)).and_then(|p| p.goal_text)
        };
        assert_eq!(
            through(
                "cafe",
                "The sun is shining right into my eyes through the window."
            )
            .as_deref(),
            Some("Closed(Curtain)")
        );
        assert_eq!(
            through("robothow_small", "The sun is shining through the window.").as_deref(),
            Some("IsClose(window)")
        );
        // No weather; another thing named.
        assert_eq!(
            through("cafe", "I can see the bar through the window."),
            None
        );
    }

    #[test]
    fn with_the_appliance_on_already_its_setting_is_left() {
        assert_eq!(
            goal(
                "cafe",
                "The AC is running but it's still way too warm in here."
            )
            .as_deref(),
            Some("Low(ACTemperature)")
        );
        // Nothing said on: no concession.
        assert_eq!(goal("cafe", "The AC is broken but it's still warm."), None);
    }

    #[test]
    fn anything_but_one_ambient_sentence_is_left_to_the_parser() {
        assert_eq!(goal("cafe", "It's late."), None);
        assert_eq!(goal("cafe", "It's hot, bring me a water."), None);
        // An oven is used for "baking" (a satellite of hot): it does not make the heat.
        assert_eq!(goal("virtualhome", "It's getting hot in here."), None);
        // Nothing in RobotHow-small switches against the cold.
        assert_eq!(goal("robothow_small", "It is freezing in here."), None);
    }
}
