//! Declarative clauses: a clause in the indicative that says how things are, not how they should
//! be. Its subject is a thing of the scenario ("the microwave is not plugged in", "my apple is over
//! on the kitchen table", "the cutlets have been left out on the table"), "there is/are" ("there is
//! no coffee made yet"), or someone who left it so ("someone left the fridge open"), and no
//! request cue comes before it in its sentence (a verb, "could you", "please", "I want/need").
//! Its state is never the goal: alone it is what the speaker wants undone, when that is clear (a
//! negated state, something left so, "still", a reason after it), else a question; beside a
//! request it is context (its mentions stay what a pronoun stands for).
//!
//! A location said of a thing ("{x} on {y}") is never undone by a guess: "not on the table" says
//! nowhere the thing should go, so alone it is a question.
//!
//! A negated state is wanted ("the hall light still isn't on", "the AC isn't even on"); a thing
//! not at a place is wanted there only when awaited ("the chips never arrived at table 1"). A
//! thing that did something or had it done ("my coffee hasn't come to table 3", "the AC is set
//! far too low": a setting verb in the passive is the copula) and a part of a thing ("the lid of
//! the bin is open") are said of the thing, so they are statements too.
//!
//! A concessive clause after the state ("the AC is running but it is still too warm") says the
//! state is not what is wrong: it is no complaint about that state either.

use crate::items::{It, Item};
use crate::lexicon::Lexicon;
use crate::statements::described_state;
use crate::vocab::{is_participle, is_past, Function, NARRATING_SUBJECTS};

/// Forms of "be" and "have" that make a clause about a thing a statement.
const AUX: &[&str] = &[
    "is", "are", "was", "were", "has", "have", "had", "been", "be",
];

/// Words between the subject and its state that keep the clause a statement: auxiliaries,
/// negation, "left", adverbs of place and time, and of degree ("the AC is way too low", "the
/// light isn't even on").
const LINKING: &[&str] = &[
    "is", "are", "was", "were", "has", "have", "had", "been", "be", "not", "never", "left",
    "still", "already", "now", "again", "just", "all", "over", "out", "back", "up", "down",
    "there", "here", "sitting", "lying", "standing", "hanging", "wide", "got", "gotten", "far",
    "way", "much", "so", "very", "really", "even", "quite", "rather", "pretty", "totally",
];

/// Words that open a clause without asking anything ("so", "oh", "and").
const OPENERS: &[&str] = &[
    "and", "but", "so", "oh", "hey", "well", "also", "look", "um", "uh", "hmm", "now",
];

/// Words that say the speaker only reports what follows ("I see the chips are on table 3").
const EVIDENTIALS: &[&[&str]] = &[
    &["i", "see"],
    &["i", "can", "see"],
    &["i", "noticed"],
    &["i", "notice"],
    &["i", "think"],
    &["i", "believe"],
    &["it", "looks", "like"],
    &["looks", "like"],
    &["it", "seems"],
    &["seems", "like"],
    &["apparently"],
    &["just", "so", "you", "know"],
    &["fyi"],
];

/// Words that make the sentence a request when they come before the state.
const REQUEST_WORDS: &[&str] = &[
    "please",
    "could",
    "can",
    "would",
    "will",
    "want",
    "need",
    "needs",
    "like",
    "must",
    "should",
    "let",
    "make sure",
    "ensure",
    "sure",
    "kindly",
    "wish",
    "hope",
    "to",
];

/// Subjects that leave a thing in a state besides the narrating ones ("you left it on").
const AGENTS: &[&str] = &["you", "everyone", "somebody", "someone", "the kids"];

/// Words after "but" that make its clause concessive: the state said before did not help.
const CONCESSIVE: &[&str] = &["still", "even"];

/// Words that make a statement a complaint about the state.
const COMPLAINT_WORDS: &[&str] = &["still", "again", "yet", "left"];

/// Words that make a negated statement say the state is awaited: wanted, not yet so.
const PENDING_WORDS: &[&str] = &["still", "yet", "never", "even"];

fn word(x: &Item) -> String {
    x.text.to_lowercase()
}

/// Whether the words from `from` on, up to the sentence end, say that the state before them is
/// not what is wrong: "but" followed in its clause by "still" or "even", or "although"/"though".
pub(crate) fn concessive(words: &[&str], from: usize) -> bool {
    let rest: Vec<&str> = words[from.min(words.len())..]
        .iter()
        .copied()
        .take_while(|w| *w != ".")
        .collect();
    rest.iter().enumerate().any(|(i, w)| {
        (*w == "but"
            && rest[i + 1..]
                .iter()
                .take_while(|w| **w != "," && **w != "but")
                .any(|w| CONCESSIVE.contains(w)))
            || *w == "although"
            || *w == "though"
    })
}

/// Whether the words from `from` on, up to the sentence end, say the state before them is
/// wanted as it is: the speaker uses the thing now ("the TV is on and I'm watching it": a use
/// verb, [`crate::uses`]) or asks to leave it so ("the window is open, leave it").
pub(crate) fn kept(words: &[&str], from: usize) -> bool {
    let rest: Vec<&str> = words[from.min(words.len())..]
        .iter()
        .copied()
        .take_while(|w| *w != ".")
        .collect();
    let using = |i: usize| {
        matches!(rest[i], "i" | "we")
            && rest[i + 1..]
                .iter()
                .find(|w| !matches!(**w, "am" | "are" | "m" | "re" | "still" | "just"))
                .is_some_and(|v| {
                    v.ends_with("ing")
                        && crate::knowledge::resources()
                            .wordnet
                            .as_ref()
                            .is_some_and(|wn| crate::uses::is_use(wn, v))
                })
    };
    let leave = |i: usize| {
        matches!(rest[i], "leave" | "keep") && matches!(rest.get(i + 1), Some(&"it" | &"them"))
    };
    (0..rest.len()).any(|i| using(i) || leave(i))
}

/// Whether the cue at item `k` states a state (see the module doc): `Some(complaint)` as
/// [`crate::frames::Frame::described`], else `None`. The sentence-opening statements of
/// [`described_state`] first, then the other declarative clauses.
pub(crate) fn described(lex: &Lexicon, items: &[Item], k: usize) -> Option<bool> {
    let words: Vec<String> = items.iter().map(word).collect();
    let words: Vec<&str> = words.iter().map(String::as_str).collect();
    let conceded = concessive(&words, k + 1) || kept(&words, k + 1);
    described_state(lex, items, k)
        .or_else(|| declared(lex, items, k))
        .or_else(|| done_by_someone(items, k))
        .map(|complaint| complaint && !conceded)
}

/// "Someone has switched the TV on", "you have opened the fridge": a verb cue in the present
/// perfect after a person says what was done, not what to do; whether it is unwanted is not
/// said, so it is no complaint (a question when alone). The simple past narrates already
/// ([`crate::statements::narrates`]).
fn done_by_someone(items: &[Item], k: usize) -> Option<bool> {
    let verb = word(&items[k]);
    let verb = verb.split(' ').next().unwrap_or_default();
    if !(is_participle(verb) || is_past(verb)) || k < 2 {
        return None;
    }
    let clause = items[..k]
        .iter()
        .rposition(|x| matches!(x.it, It::Stop | It::Comma))
        .map_or(0, |p| p + 1);
    let mut a = clause;
    while a < k && OPENERS.contains(&word(&items[a]).as_str()) {
        a += 1;
    }
    let before: Vec<String> = items[a..k].iter().map(word).collect();
    let person = |w: &str| NARRATING_SUBJECTS.contains(&w) || AGENTS.contains(&w);
    match before.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        [who, "has" | "have" | "had"] if person(who) => Some(false),
        _ => None,
    }
}

/// Whether `x` asks for something: a request word, or a cue (a verb: "make sure", "bring").
fn requests(x: &Item) -> bool {
    REQUEST_WORDS.contains(&word(x).as_str()) || matches!(x.it, It::Cue(_))
}

/// The declarative clauses [`described_state`] does not read: the cue at item `k`, written after
/// its slot, with its subject and the words between them.
fn declared(lex: &Lexicon, items: &[Item], k: usize) -> Option<bool> {
    let It::Cue(senses) = &items[k].it else {
        return None;
    };
    let after_slot = senses
        .iter()
        .any(|&(p, _, first)| first && !lex.phrases[p].slot_objects.is_empty());
    if !after_slot {
        return verb_of_a_thing(items, k);
    }
    let boundary = |x: &Item| matches!(x.it, It::Stop | It::Comma);
    let sentence = items[..k]
        .iter()
        .rposition(|x| matches!(x.it, It::Stop))
        .map_or(0, |p| p + 1);
    let clause = items[..k].iter().rposition(boundary).map_or(0, |p| p + 1);
    let end = items[k + 1..]
        .iter()
        .position(boundary)
        .map_or(items.len(), |p| k + 1 + p);
    let sentence_end = items[k + 1..]
        .iter()
        .position(|x| matches!(x.it, It::Stop))
        .map_or(items.len(), |p| k + 1 + p);
    // "the floor is not clean yet": the scan made it a request of what is still wanted.
    let pending = items[clause..end]
        .iter()
        .any(|x| matches!(x.it, It::Ignored) && matches!(word(x).as_str(), "not" | "no"));
    if pending || items[clause..end].iter().any(|x| word(x) == "please") {
        return None;
    }
    // The words between the subject and the state.
    let linking = |x: &Item| {
        !matches!(x.it, It::Mention { .. }) && LINKING.contains(&word(x).as_str())
            || matches!(x.it, It::Func(Function::Not))
    };
    // A verb that sets the state, in the passive, is its copula: "the temperature is set far
    // too low", "the AC was turned way up".
    let setting = |i: usize| {
        i > clause
            && matches!(items[i].it, It::Cue(_))
            && matches!(
                word(&items[i - 1]).as_str(),
                "is" | "are" | "was" | "were" | "been"
            )
    };
    let mut j = k;
    while j > clause && (linking(&items[j - 1]) || setting(j - 1)) {
        j -= 1;
    }
    let linked = &items[j..k];
    // The subject: a mention, with unknown words of its name after it ("the fridge door").
    let mut s = j;
    while s > clause && matches!(items[s - 1].it, It::Unknown { .. }) {
        s -= 1;
    }
    if s == clause || !matches!(items[s - 1].it, It::Mention { .. }) {
        return None;
    }
    let (agent, about_thing) = subject(items, sentence, clause, s - 1)?;
    // A request before the subject's verb ("someone, please …") was ruled out; a verb cue between
    // the subject and the state makes it no statement ("the fridge needs to be …").
    // The copula may be the cue's first word ("{x} is on {y}").
    let cue_be = AUX.contains(&word(&items[k]).split(' ').next().unwrap_or_default());
    let aux = cue_be || linked.iter().any(|x| AUX.contains(&word(x).as_str()));
    if about_thing && !aux {
        return None;
    }
    if (j..k).any(|i| {
        matches!(items[i].it, It::Cue(_)) && !AUX.contains(&word(&items[i]).as_str()) && !setting(i)
    }) {
        return None;
    }
    let located = items[k + 1..end]
        .iter()
        .find(|x| !matches!(x.it, It::Func(Function::Det)))
        .is_some_and(|x| matches!(x.it, It::Mention { .. } | It::Func(Function::Pronoun)));
    let negated = linked
        .iter()
        .chain(&items[clause..s])
        .any(|x| matches!(x.it, It::Func(Function::Not)));
    let said = items[clause..end]
        .iter()
        .any(|x| word(x).split(' ').any(|w| COMPLAINT_WORDS.contains(&w)));
    let reason = items[end..sentence_end].iter().any(|x| {
        !matches!(
            x.it,
            It::Func(Function::Filler | Function::Det) | It::Ignored | It::Comma
        )
    });
    Some(!located && (agent || negated || said || reason))
}

/// "My coffee still hasn't come to table 3", "the chips have gone to table 1": a verb cue whose
/// slots follow it, in the perfect or the passive, after a thing of the scenario as its subject,
/// says what the thing did or had done to it, not what to do. What is wanted of it is not said:
/// a question (`Some(false)`).
fn verb_of_a_thing(items: &[Item], k: usize) -> Option<bool> {
    let verb = word(&items[k]);
    let verb = verb.split(' ').next().unwrap_or_default();
    let sentence = items[..k]
        .iter()
        .rposition(|x| matches!(x.it, It::Stop))
        .map_or(0, |p| p + 1);
    let clause = items[..k]
        .iter()
        .rposition(|x| matches!(x.it, It::Stop | It::Comma))
        .map_or(0, |p| p + 1);
    let linking = |x: &Item| {
        !matches!(x.it, It::Mention { .. }) && LINKING.contains(&word(x).as_str())
            || matches!(x.it, It::Func(Function::Not))
    };
    let mut j = k;
    while j > clause && linking(&items[j - 1]) {
        j -= 1;
    }
    // The perfect takes any verb ("has come": a participle spelled like the verb), the passive
    // a participle.
    let perfect = items[j..k]
        .iter()
        .any(|x| matches!(word(x).as_str(), "has" | "have" | "had"));
    let aux = items[j..k].iter().any(|x| AUX.contains(&word(x).as_str()));
    let verb_form = perfect || is_participle(verb) || is_past(verb);
    if !aux || !verb_form || j == clause || !matches!(items[j - 1].it, It::Mention { .. }) {
        return None;
    }
    match subject(items, sentence, clause, j - 1)? {
        (false, true) => Some(false),
        _ => None,
    }
}

/// Who or what the clause from item `clause` (in the sentence from `sentence`) is about, its
/// subject's mention at item `m`: `(agent, thing)`, whether someone left the thing so ("someone
/// left the fridge open") and whether the mention is the subject itself ("the microwave is …";
/// neither: "there is no coffee …"). `None` when the clause is no statement of that shape or a
/// request comes before it.
fn subject(items: &[Item], sentence: usize, clause: usize, m: usize) -> Option<(bool, bool)> {
    subject_from(items, sentence, clause, m).or_else(|| {
        // "It's boiling in here and the aircon isn't even on": a statement after "and"/"but",
        // when what comes before it asks nothing.
        let and = items[clause..m]
            .iter()
            .rposition(|x| matches!(x.it, It::Func(Function::And)))
            .map(|p| clause + p + 1)?;
        (and > clause)
            .then(|| subject_from(items, sentence, and, m))
            .flatten()
    })
}

/// [`subject`] of the clause from item `clause` as given.
fn subject_from(items: &[Item], sentence: usize, clause: usize, m: usize) -> Option<(bool, bool)> {
    let mut b = m;
    while b > clause && matches!(items[b - 1].it, It::Func(Function::Det | Function::Not)) {
        b -= 1;
    }
    let mut a = clause;
    while a < b && OPENERS.contains(&word(&items[a]).as_str()) {
        a += 1;
    }
    if items[sentence..a].iter().any(requests) {
        return None;
    }
    // "I see (that) …": what is reported is still a statement.
    let said: Vec<String> = items[a..b].iter().map(word).collect();
    if let Some(e) = EVIDENTIALS.iter().find(|e| {
        said.len() >= e.len() && said[..e.len()].iter().zip(e.iter()).all(|(w, v)| w == v)
    }) {
        a += e.len();
        if a < b && word(&items[a]) == "that" {
            a += 1;
        }
    }
    let a = a + part_of(&items[a..b]);
    let before: Vec<String> = items[a..b].iter().map(word).collect();
    let person = |w: &str| NARRATING_SUBJECTS.contains(&w) || AGENTS.contains(&w);
    let past = |w: &str| is_past(w) || is_participle(w);
    match before.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        // "the microwave is not plugged in"
        [] => Some((false, true)),
        // "there is no coffee made yet"
        ["there", be] if AUX.contains(&be) => Some((false, false)),
        // "someone left the fridge open", "you have left the light on"
        [who, verb] if person(who) && past(verb) => Some((true, false)),
        [who, have, verb] if person(who) && AUX.contains(&have) && past(verb) => {
            Some((true, false))
        }
        _ => None,
    }
}

/// How many items a part of the thing named before it takes ("the lid of the bin", "the door
/// of the fridge"): determiners, a noun that names no object of the scenario, "of". Its state
/// is the thing's. 0 when `before` (the words before the mention) ends otherwise.
pub(crate) fn part_of(before: &[Item]) -> usize {
    let n = before.len();
    let noun = |x: &Item| matches!(x.it, It::Unknown { .. } | It::Ignored) && !is_past(&word(x));
    if n < 2 || word(&before[n - 1]) != "of" || !noun(&before[n - 2]) {
        return 0;
    }
    let mut a = n - 2;
    while a > 0 && matches!(before[a - 1].it, It::Func(Function::Det)) {
        a -= 1;
    }
    if a == 0 {
        n
    } else {
        0
    }
}

/// Whether the clause before the comma at item `k` locates a thing in a statement and asks
/// nothing ("there are chips on table 1, please take them …", "my cup is over on the bar, …",
/// "the apple rolled onto the bed, …"): its subject (a thing with a form of "be" or a verb in
/// the past, or "there is/are"), then only linking words, prepositions and the place. Its mentions are then a clause of their own, not the next cue's.
pub(crate) fn locates_before_comma(items: &[Item], k: usize) -> bool {
    let clause = items[..k]
        .iter()
        .rposition(|x| matches!(x.it, It::Stop | It::Comma))
        .map_or(0, |p| p + 1);
    let sentence = items[..k]
        .iter()
        .rposition(|x| matches!(x.it, It::Stop))
        .map_or(0, |p| p + 1);
    let Some(m) = (clause..k).find(|&i| matches!(items[i].it, It::Mention { .. })) else {
        return false;
    };
    let Some((false, thing)) = subject(items, sentence, clause, m) else {
        return false;
    };
    let rest = &items[m + 1..k];
    // "the apple rolled onto the bed, …": a verb in the past the lexicon lacks says how the
    // thing got there (statements::narrates reads it before a preposition the lexicon has as a
    // cue), and words the lexicon lacks after the place say how or when ("… somehow").
    let moved = crate::statements::unknown_past;
    let place_at = rest
        .iter()
        .position(|x| matches!(x.it, It::Mention { located: true, .. }));
    let fits = rest.iter().enumerate().all(|(i, x)| match &x.it {
        It::Mention { located, .. } => *located,
        It::Func(Function::Prep | Function::Det | Function::Not) => true,
        It::Unknown { .. } if place_at.is_some_and(|p| i > p) => true,
        _ => LINKING.contains(&word(x).as_str()) || moved(x),
    });
    let aux = !thing
        || rest
            .iter()
            .any(|x| AUX.contains(&word(x).as_str()) || moved(x));
    fits && place_at.is_some() && aux
}

/// Whether the place at item `l` is where the speaker says they are: its clause opens with a
/// narrating subject ("I", "we") and has only words of no request between it and the place
/// ("I've been sitting at table 3", "we are at table 2").
fn speaker_at(items: &[Item], l: usize) -> bool {
    let clause = items[..l]
        .iter()
        .rposition(|x| matches!(x.it, It::Stop | It::Comma | It::Func(Function::And)))
        .map_or(0, |p| p + 1);
    let Some(who) = items.get(clause) else {
        return false;
    };
    NARRATING_SUBJECTS.contains(&word(who).as_str())
        && items[clause + 1..l].iter().all(|x| {
            matches!(
                x.it,
                It::Func(Function::Filler | Function::Prep | Function::Det) | It::Unknown { .. }
            )
        })
}

/// Marks the frames without a cue that locate a thing in a statement ("my apple is over on the
/// kitchen table"): their subject, a form of "be" and a preposition before the place. Such a
/// frame is context beside a request, and a question alone (never a located goal guessed from
/// its mentions).
pub(crate) fn locating_statements(items: &[Item], frames: &mut [crate::frames::Frame]) {
    for f in frames.iter_mut() {
        // An alternative ("…, water is fine") accepts; it states nothing.
        if !f.senses.is_empty() || f.described.is_some() || f.instead_of.is_some() {
            continue;
        }
        let at = |span: &std::ops::Range<usize>| items.iter().position(|x| x.span == *span);
        // "I've been sitting at table 3 and my latte still hasn't come": the place the speaker
        // says they are at, then the thing awaited there.
        let speaker_place = match &f.args[..] {
            [place, thing] if place.located && !thing.located && !thing.pronoun => {
                at(&place.span).is_some_and(|l| speaker_at(items, l))
            }
            _ => false,
        };
        let Some(first) = f.args.get(usize::from(speaker_place)) else {
            continue;
        };
        if first.located || first.pronoun {
            continue;
        }
        let Some(owner) = at(&first.span) else {
            continue;
        };
        // "table 2's dessert still hasn't arrived": the thing said of is the one named right
        // after its owner.
        let owned = f.args.get(1).is_some_and(|a| {
            !a.located && !a.pronoun && items.get(owner + 1).is_some_and(|x| x.span == a.span)
        });
        let m = owner + usize::from(owned);
        // Up to the place; without one, up to the clause's end: "the AC has been on all day"
        // (a state word the scan read as a preposition) says its state with no cue.
        let clause_end_of = |m: usize| {
            items[m + 1..]
                .iter()
                .position(|x| matches!(x.it, It::Stop | It::Comma | It::Func(Function::And)))
                .map_or(items.len(), |p| m + 1 + p)
        };
        let l = match f.args.iter().find(|a| a.located) {
            Some(_) if speaker_place => clause_end_of(m),
            Some(place) => match at(&place.span) {
                Some(l) => l,
                None => continue,
            },
            None if f.args.len() == 1 + usize::from(owned) => clause_end_of(m),
            None => continue,
        };
        if l <= m + 1 {
            continue;
        }
        let between = &items[m + 1..l];
        // Only a plain negation says the state is not so; "does not need to" negates a request.
        let negated = f.neg
            && between.iter().any(|x| {
                matches!(x.it, It::Func(Function::Not))
                    && matches!(word(x).as_str(), "not" | "never" | "no")
            });
        // "the chips never arrived at table 1": a verb the lexicon lacks, in the past, is the
        // negated statement's own verb.
        // A verb after "has not" is its participle however spelled ("hasn't come").
        let perfect = |x: &Item| {
            let i = items.iter().position(|y| y.span == x.span).unwrap_or(0);
            i >= 2
                && matches!(word(&items[i - 1]).as_str(), "not" | "never")
                && matches!(word(&items[i - 2]).as_str(), "has" | "have" | "had")
        };
        let own_verb = |x: &Item| {
            negated
                && (matches!(x.it, It::Unknown { .. })
                    && (is_past(&word(x)) || is_participle(&word(x)))
                    || matches!(x.it, It::Unknown { .. } | It::Ignored) && perfect(x))
        };
        let linking = between.iter().all(|x| {
            LINKING.contains(&word(x).as_str())
                || own_verb(x)
                || matches!(
                    x.it,
                    It::Func(Function::Prep | Function::Det | Function::Not | Function::Filler)
                )
        });
        let aux = between
            .iter()
            .any(|x| AUX.contains(&word(x).as_str()) || own_verb(x));
        // "the light isn't on yet": the scan made it a request of what is still wanted.
        let clause_end = items[m + 1..]
            .iter()
            .position(|x| matches!(x.it, It::Stop | It::Comma))
            .map_or(items.len(), |p| m + 1 + p);
        if items[m + 1..clause_end]
            .iter()
            .any(|x| matches!(x.it, It::Ignored) && matches!(word(x).as_str(), "not" | "no"))
        {
            continue;
        }
        // "the hall light doesn't need to be on": what is negated is a request, not a state.
        if f.neg
            && (!negated
                || between
                    .iter()
                    .any(|x| REQUEST_WORDS.contains(&word(x).as_str())))
        {
            continue;
        }
        // Without a place, the state is a word the scan read as a preposition ("on").
        let placeless = !f.args.iter().any(|a| a.located);
        // Negated, a verb of its own says it too ("the dessert still hasn't arrived").
        let state_word = between
            .iter()
            .any(|x| matches!(x.it, It::Func(Function::Prep)) || own_verb(x));
        if placeless && !state_word {
            continue;
        }
        let sentence = items[..m]
            .iter()
            .rposition(|x| matches!(x.it, It::Stop))
            .map_or(0, |p| p + 1);
        let clause = items[..m]
            .iter()
            .rposition(|x| matches!(x.it, It::Stop | It::Comma))
            .map_or(0, |p| p + 1);
        // "my apple is over on the table", "there are chips on table 1"
        let Some((false, thing)) = subject(items, sentence, clause, owner) else {
            continue;
        };
        if linking && (aux || !thing) {
            // "still", "again": unwanted, so undone (a location never is, see the module doc).
            let said = between
                .iter()
                .any(|x| COMPLAINT_WORDS.contains(&word(x).as_str()));
            // Negated, its state is wanted ("the hall light still isn't on", "the AC isn't even
            // on"); a thing not at a place is wanted there only when it is awaited ("never",
            // "still", "yet": "the chips never arrived at table 1"), else a question.
            let awaited = items[m + 1..clause_end]
                .iter()
                .any(|x| PENDING_WORDS.contains(&word(x).as_str()));
            f.described = Some(if negated {
                placeless || awaited
            } else {
                placeless && said
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::interpreter::Parser;
    use crate::test_support::parser;

    /// The goal, or "ask" for a question.
    fn answer(p: &Parser, text: &str) -> String {
        let parse = p.parse(text);
        match (&parse.clarification, parse.goal_text) {
            (None, Some(g)) => g,
            _ => "ask".into(),
        }
    }

    #[test]
    fn something_left_in_a_state_is_undone() {
        let home = parser("robothow_small");
        assert_eq!(
            answer(&home, "Somebody left the fridge open again."),
            "IsClose(fridge)"
        );
        assert_eq!(
            answer(&home, "You left the microwave open."),
            "IsClose(microwave)"
        );
        let cafe = parser("cafe");
        assert_eq!(
            answer(&cafe, "Someone left the curtains open."),
            "Closed(Curtain)"
        );
    }

    #[test]
    fn a_negated_state_is_undone_by_the_state() {
        let home = parser("robothow_small");
        assert_eq!(
            answer(&home, "The fridge isn't plugged in, so nothing stays cold."),
            "IsPlugged(fridge)"
        );
        assert_eq!(
            answer(&home, "The TV hasn't been plugged in."),
            "IsPlugged(tv)"
        );
        let cafe = parser("cafe");
        assert_eq!(
            answer(&cafe, "There's no dessert made yet."),
            "Exists(Dessert)"
        );
    }

    #[test]
    fn a_located_thing_alone_asks_and_beside_a_request_is_context() {
        let home = parser("robothow_small");
        assert_eq!(
            answer(
                &home,
                "The apple has been left out on the kitchen table, it'll go brown."
            ),
            "ask"
        );
        let cafe = parser("cafe");
        let goal = answer(
            &cafe,
            "My yogurt is over on table 2; could you pick it up and hold it?",
        );
        assert_eq!(goal, "Holding(Yogurt)");
        let goal = answer(&home, "The rag is on the kitchen table. Could you grab it?");
        assert_eq!(goal, "IsLeftHolding(self,rag) | IsRightHolding(self,rag)");
    }

    #[test]
    fn a_reported_location_is_context() {
        let cafe = parser("cafe");
        assert_eq!(
            answer(
                &cafe,
                "I see the chips are on table 3; bring them back to the bar."
            ),
            "On(Chips,Bar)"
        );
        let home = parser("robothow_small");
        assert_eq!(
            answer(
                &home,
                "Looks like the apple is on the bed. Put it in the fridge."
            ),
            "IsIn(apple,fridge)"
        );
    }

    #[test]
    fn there_is_a_thing_somewhere_is_context() {
        let cafe = parser("cafe");
        assert_eq!(
            answer(
                &cafe,
                "There are chips on table 1, please take them to table 2."
            ),
            "On(Chips,Table2)"
        );
        assert_eq!(answer(&cafe, "There's a yogurt on the bar."), "ask");
    }

    #[test]
    fn what_someone_has_done_is_no_request() {
        let home = parser("robothow_small");
        assert_eq!(answer(&home, "Someone has switched the TV on."), "ask");
        assert_eq!(answer(&home, "You have opened the fridge."), "ask");
        let vh = parser("virtualhome");
        assert_eq!(
            answer(&vh, "The microwave has been left open."),
            "IsClose(microwave)"
        );
    }

    #[test]
    fn a_state_conceded_is_no_complaint() {
        let cafe = parser("cafe");
        // The AC on is not what is wrong: its setting is what is left ([`crate::ambient`]).
        assert_eq!(
            answer(&cafe, "The AC's been on all afternoon but it's still hot."),
            "Low(ACTemperature)"
        );
        assert_eq!(answer(&cafe, "The AC is on but it's still stuffy."), "ask");
        let home = parser("robothow_small");
        assert_eq!(
            answer(&home, "The TV is running but even so nobody can hear it."),
            "ask"
        );
    }

    #[test]
    fn an_awaited_delivery_is_wanted_or_asked_never_negated() {
        let cafe = parser("cafe");
        assert_eq!(
            answer(&cafe, "The chips never arrived at table 1."),
            "On(Chips,Table1)"
        );
        assert_eq!(
            answer(&cafe, "My coffee still hasn't come to table 3."),
            "ask"
        );
        assert_eq!(answer(&cafe, "My cup isn't on table 2."), "ask");
        assert_eq!(
            answer(&cafe, "Table 2's dessert still hasn't arrived."),
            "On(Dessert,Table2)"
        );
        assert_eq!(
            answer(&cafe, "Table 3's coffee never came."),
            "On(Coffee,Table3)"
        );
    }

    #[test]
    fn a_negated_state_with_a_complaint_around_it_is_wanted() {
        let cafe = parser("cafe");
        assert_eq!(answer(&cafe, "The aircon isn't even on!"), "Active(AC)");
        assert_eq!(
            answer(&cafe, "The hall light still isn't on."),
            "Active(HallLight)"
        );
        assert_eq!(
            answer(&cafe, "The tube light isn't on yet!"),
            "Active(TubeLight)"
        );
        // What is negated is a request: no state is said.
        assert_eq!(
            answer(&cafe, "The tube light doesn't need to be on."),
            "~Active(TubeLight)"
        );
    }

    #[test]
    fn a_statement_after_and_is_read_as_one() {
        let cafe = parser("cafe");
        assert_eq!(
            answer(&cafe, "It's boiling in here and the aircon isn't even on!"),
            "Active(AC)"
        );
        // The place the speaker is at, then the thing awaited there.
        assert_eq!(
            answer(
                &cafe,
                "I've been sitting at table three for ages and my coffee still hasn't come."
            ),
            "On(Coffee,Table3)"
        );
        // A clause that narrates asks nothing: the statement is alone.
        assert_eq!(
            answer(
                &cafe,
                "There's no dessert made yet and the lunch rush starts soon."
            ),
            "Exists(Dessert)"
        );
    }

    #[test]
    fn a_state_the_speaker_keeps_is_not_undone() {
        let home = parser("robothow_small");
        assert_eq!(answer(&home, "The TV is on and I'm watching it."), "ask");
        assert_eq!(
            answer(&home, "The TV is still on and nobody is watching it."),
            "IsSwitchedOff(tv)"
        );
    }

    #[test]
    fn a_state_set_too_far_is_no_request_of_it() {
        let cafe = parser("cafe");
        for text in [
            "The thermostat is set far too low, I'm shivering.",
            "The temperature is set too low and we're freezing.",
            "The aircon was turned way down, it's cold.",
            "The thermostat is way too low.",
        ] {
            let got = answer(&cafe, text);
            assert!(
                got == "ask" || got == "~Low(ACTemperature)",
                "{text}: {got}"
            );
        }
    }

    #[test]
    fn a_part_of_a_thing_says_the_things_state() {
        let home = parser("robothow_small");
        assert_eq!(
            answer(&home, "The lid of the fridge is open and it stinks."),
            "IsClose(fridge)"
        );
        assert_eq!(
            answer(&home, "The door of the fridge is still open."),
            "IsClose(fridge)"
        );
        assert_eq!(answer(&home, "The door of the microwave is open."), "ask");
    }

    #[test]
    fn a_request_stays_a_request() {
        let home = parser("robothow_small");
        assert_eq!(
            answer(&home, "Could you make sure the fridge is plugged in?"),
            "IsPlugged(fridge)"
        );
        assert_eq!(
            answer(&home, "Please leave the fridge open."),
            "IsOpen(fridge)"
        );
    }
}
