//! Described states: "The hall light is still on.", "The dishwasher is open.", "The fridge is
//! unplugged." say how a thing is, not how it should be. A sentence that opens with an object,
//! a copula and a state word of the lexicon (`{x} on`), and asks nothing else of that object,
//! describes the state; the goal is the one that undoes it: the opposite state word, found by
//! WordNet's adjective antonyms ("on" vs "off", "open" vs "closed"), or by the English negative
//! prefixes "un-" and "dis-" ("unplugged", "plugged") where WordNet has none, among the other
//! one-slot state phrases of the lexicon that fit the object. The phrase's other state words are
//! tried when the said one has no antonym ("running" is the phrase of "on").
//!
//! A part of the object may come between ("the fridge door is hanging open").
//!
//! Inside a request ("make sure the light is on", "either the chairs are clean or …") the state
//! is what is asked for, not described: only a sentence that starts with the object is read so.

use crate::knowledge::{Basis, Reading};
use crate::lexicon::{Lexicon, Sense};
use crate::vocab::{discourse, Discourse};
use crate::wordnet::{PartOfSpeech, Relation, WordNet};
use crate::words::{key, Token};
use obtea_scenario::ObjectId;

const COPULAS: &[&str] = &["is", "are", "was", "were"];

/// Words between the copula and the state that keep it a description: "still on", "wide open",
/// "left open", "already off".
const STATE_ADVERBS: &[&str] = &[
    "still",
    "hanging",
    "sitting",
    "standing",
    "lying",
    "already",
    "wide",
    "left",
    "now",
    "all",
    "completely",
    "totally",
    "just",
    "again",
    "been",
];

/// Words after the state that end its clause ("… is on and nobody is watching").
const CLAUSE_ENDS: &[&str] = &["and", "but", "so", "again", "now", "still", "already"];

/// The state phrases of one slot: per phrase, the cue keys of its slot-first patterns.
fn state_words(lex: &Lexicon, phrase: usize) -> Vec<Vec<String>> {
    let mut out: Vec<Vec<String>> = Vec::new();
    for forms in lex.forms.values() {
        for f in forms {
            if let Sense::Cue(v) = &f.sense {
                let written = v
                    .iter()
                    .any(|&(p, pi, first)| p == phrase && first && !lex.phrases[p].passive[pi]);
                if written && !out.contains(&f.keys) {
                    out.push(f.keys.clone());
                }
            }
        }
    }
    out
}

/// The one-slot state phrases whose slot all `objects` fit and one of whose slot-first cues (as written,
/// not derived passives) is `keys`.
pub(crate) fn state_phrases(lex: &Lexicon, keys: &[String], objects: &[ObjectId]) -> Vec<usize> {
    let mut out = Vec::new();
    for f in lex.longest(keys) {
        if f.keys.len() != keys.len() {
            continue;
        }
        if let Sense::Cue(v) = &f.sense {
            for &(p, pattern, first) in v {
                let ph = &lex.phrases[p];
                // A passive derived from a verb ("{x} stand by") is no state word.
                if first
                    && !ph.passive[pattern]
                    && ph.slot_objects.len() == 1
                    && objects.iter().all(|o| ph.slot_objects[0].contains(o))
                    && !out.contains(&p)
                {
                    out.push(p);
                }
            }
        }
    }
    out
}

/// The opposites of the adjective `w`: WordNet's antonyms of its senses and of the heads they
/// are similar to, then the word with or without a negative prefix.
fn antonyms(wn: Option<&WordNet>, w: &str) -> Vec<(String, &'static str)> {
    let mut out: Vec<(String, &'static str)> = Vec::new();
    if let Some(wn) = wn {
        for sense in wn.senses(PartOfSpeech::Adjective, w) {
            let Some(s) = wn.synset(PartOfSpeech::Adjective, sense) else {
                continue;
            };
            for p in s
                .pointers
                .iter()
                .filter(|p| p.relation == Relation::Antonym)
            {
                if let Some(a) = wn.synset(PartOfSpeech::Adjective, p.target.1) {
                    out.extend(
                        a.words
                            .into_iter()
                            .filter(|a| !a.contains(' '))
                            .map(|a| (a, "WordNet")),
                    );
                }
            }
        }
    }
    for prefix in ["un", "dis"] {
        match w.strip_prefix(prefix) {
            Some(rest) if rest.len() >= 3 => out.push((rest.to_string(), "a negative prefix")),
            _ => out.push((format!("{prefix}{w}"), "a negative prefix")),
        }
    }
    out.dedup();
    out
}

/// WordNet when installed, loaded on first use (most instructions describe no state).
pub(crate) type LazyWordNet<'a> = &'a dyn Fn() -> Option<&'static WordNet>;

/// The phrase opposite to `phrase` for `o`: the state word it was reached from (the said one, or
/// else another of the phrase), the word that says the opposite and the source of the antonym.
fn opposite(
    wn: LazyWordNet,
    lex: &Lexicon,
    phrase: usize,
    said: &str,
    objects: &[ObjectId],
) -> Option<(String, String, &'static str)> {
    let from_word = |w: &str| -> Option<(String, &'static str)> {
        let mut found: Vec<(usize, String, &'static str)> = Vec::new();
        for (a, source) in antonyms(wn(), w) {
            for q in state_phrases(lex, &[key(&a)], objects) {
                if q != phrase && !found.iter().any(|f| f.0 == q) {
                    found.push((q, a.clone(), source));
                }
            }
        }
        match found.as_slice() {
            [(_, a, source)] => Some((a.clone(), *source)),
            _ => None,
        }
    };
    if let Some((a, source)) = from_word(said) {
        return Some((said.to_string(), a, source));
    }
    state_words(lex, phrase)
        .into_iter()
        .filter(|k| k.len() == 1 && k[0] != said)
        .find_map(|k| from_word(&k[0]).map(|(a, source)| (k[0].clone(), a, source)))
}

/// The one-slot state phrases (as written, no derived passive) whose slot all `objects` fit.
fn fitting_phrases(lex: &Lexicon, objects: &[ObjectId]) -> Vec<usize> {
    (0..lex.phrases.len())
        .filter(|&p| {
            let ph = &lex.phrases[p];
            ph.slot_objects.len() == 1
                && objects.iter().all(|o| ph.slot_objects[0].contains(o))
                && !state_words(lex, p).is_empty()
        })
        .collect()
}

/// WordNet's lexicographer files of verbs of perception and weather (`verb.perception`,
/// `verb.weather`).
const PERCEIVED_FILES: [u8; 2] = [39, 43];

/// The one state phrase of `objects` a word the lexicon lacks says, with a persistence cue:
/// a phrase one of whose state words WordNet defines with it ("lit: set afire or burning"
/// for "the candle is still burning"), else, for a verb in the progressive, the one phrase
/// whose state word is one of its own verbs ("{x} running" beside "run {x}": "the TV's been
/// blaring all night" says it is doing what it does).
fn read_state(wn: LazyWordNet, lex: &Lexicon, said: &str, objects: &[ObjectId]) -> Option<usize> {
    let wn = wn()?;
    let phrases = fitting_phrases(lex, objects);
    let single = |p: usize| -> Vec<String> {
        state_words(lex, p)
            .into_iter()
            .filter(|k| k.len() == 1)
            .map(|k| k[0].clone())
            .collect()
    };
    let defined_with = |w: &str| {
        wn.senses(PartOfSpeech::Adjective, w)
            .into_iter()
            .filter_map(|s| wn.synset(PartOfSpeech::Adjective, s))
            .any(|s| {
                let definition = s.gloss.split(';').next().unwrap_or("");
                definition
                    .split(|c: char| !c.is_ascii_alphabetic())
                    .any(|d| d == said)
            })
    };
    let unique = |v: Vec<usize>| match v[..] {
        [p] => Some(p),
        _ => None,
    };
    let by_definition: Vec<usize> = phrases
        .iter()
        .copied()
        .filter(|&p| single(p).iter().any(|w| defined_with(w)))
        .collect();
    if !by_definition.is_empty() {
        return unique(by_definition);
    }
    // A verb of what people perceive a working thing do: a sound, a light (`verb.perception`,
    // `verb.weather`: "blaring", "humming", "flickering"), not "the TV is still working".
    // Of its commoner senses: "work" has one of perception among its 27.
    let perceived = wn
        .base_forms(PartOfSpeech::Verb, said)
        .iter()
        .flat_map(|b| wn.senses(PartOfSpeech::Verb, b).into_iter().take(2))
        .filter_map(|s| wn.synset(PartOfSpeech::Verb, s))
        .any(|s| PERCEIVED_FILES.contains(&s.lexicographer_file));
    let progressive = said.ends_with("ing") && perceived;
    if !progressive {
        return None;
    }
    // "{x} running" beside "run {x}": a state word that is the phrase's own verb.
    let verbs = |p: usize| -> Vec<String> {
        let mut out = Vec::new();
        for forms in lex.forms.values() {
            for f in forms {
                if let Sense::Cue(v) = &f.sense {
                    if v.iter().any(|&(q, _, first)| q == p && !first) {
                        out.push(f.keys[0].clone());
                    }
                }
            }
        }
        out
    };
    unique(
        phrases
            .into_iter()
            .filter(|&p| {
                let verbs = verbs(p);
                single(p).iter().any(|w| verbs.contains(w))
            })
            .collect(),
    )
}

/// The state phrase of `o` opposite to its phrase of the state word `word` ("open" →
/// "closed", WordNet antonyms), when there is one.
pub(crate) fn opposite_phrase(
    wn: LazyWordNet,
    lex: &Lexicon,
    word: &str,
    o: ObjectId,
) -> Option<usize> {
    let &phrase = state_phrases(lex, &[key(word)], &[o]).first()?;
    let (_, anti, _) = opposite(wn, lex, phrase, word, &[o])?;
    state_phrases(lex, &[key(&anti)], &[o]).first().copied()
}

/// Words that may open a sentence before the object it describes.
const DETERMINERS: &[&str] = &[
    "the", "a", "an", "my", "your", "our", "their", "this", "that", "these", "those", "his", "her",
];

/// Whether `i` starts a sentence, maybe after determiners.
fn sentence_start(raws: &[&str], mut i: usize) -> bool {
    while i > 0 && DETERMINERS.contains(&raws[i - 1]) {
        i -= 1;
    }
    i == 0 || raws[i - 1] == "."
}

/// Whether `i` starts a clause after "but", "and" or a comma, maybe after determiners.
fn after_clause_start(raws: &[&str], mut i: usize) -> bool {
    while i > 0 && DETERMINERS.contains(&raws[i - 1]) {
        i -= 1;
    }
    i > 0 && matches!(raws[i - 1], "but" | "and" | ",")
}

/// The tokens with a described state's word replaced by its opposite, and the reading, when
/// the instruction's first sentence that opens with an object describes one.
pub(crate) fn undo_described(
    wn: LazyWordNet,
    lex: &Lexicon,
    tokens: &[Token],
) -> Option<(Vec<Token>, Reading)> {
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    for i in 0..tokens.len() {
        // A clause after "but"/"and" or a comma may describe one too, when the state is said
        // to persist: "nobody's in the hall anymore but the hall light is still on".
        let opens = sentence_start(&raws, i);
        if !opens && !after_clause_start(&raws, i) {
            continue;
        }
        // The objects described: one mention, or several joined by "and" ("the TV and the
        // lamp"); a mention may name several objects ("the lights").
        let mention = |at: usize| {
            lex.longest(&keys[at..])
                .iter()
                .find_map(|f| match &f.sense {
                    Sense::Objects { ids, .. } => Some((f.keys.len(), ids.clone())),
                    _ => None,
                })
        };
        let Some((m, mut ids)) = mention(i) else {
            continue;
        };
        let mut k = i + m;
        while raws.get(k) == Some(&"and") {
            let mut at = k + 1;
            while raws.get(at).is_some_and(|w| DETERMINERS.contains(w)) {
                at += 1;
            }
            let Some((m, more)) = (at < tokens.len()).then(|| mention(at)).flatten() else {
                break;
            };
            ids.extend(more);
            k = at + m;
        }
        // A part of the object may be named: "the fridge door is hanging open".
        let part = |w: &str| {
            lex.longest(&keys[k..=k]).is_empty()
                && wn().is_some_and(|wn| !wn.senses(PartOfSpeech::Noun, w).is_empty())
        };
        if raws.get(k + 1).is_some_and(|w| COPULAS.contains(w))
            && raws.get(k).is_some_and(|w| part(w))
        {
            k += 1;
        }
        // "has been on since this morning"
        if matches!(raws.get(k), Some(&"has" | &"have" | &"had"))
            && raws.get(k + 1) == Some(&"been")
        {
            k += 1;
        } else if !raws.get(k).is_some_and(|w| COPULAS.contains(w)) {
            continue;
        }
        k += 1;
        while raws.get(k).is_some_and(|w| STATE_ADVERBS.contains(w)) {
            k += 1;
        }
        let Some(&said) = raws.get(k) else { continue };
        // A state that has lasted ("still", "all night", "since this morning"), said anywhere
        // in the sentence.
        let sentence_end = raws[k..]
            .iter()
            .position(|w| *w == ".")
            .map_or(raws.len(), |p| k + p);
        let persists = |at: usize| Discourse::at(&discourse().persistence, &raws[at..]).is_some();
        let persistent = (i..sentence_end).any(persists);
        if !opens && !persistent {
            continue;
        }
        let ends = raws
            .get(k + 1)
            .is_none_or(|w| *w == "." || *w == "," || CLAUSE_ENDS.contains(w))
            || persists(k + 1);
        // A word the lexicon lacks is a state of the thing only when it is said to persist
        // ("the candle is still burning"), read through WordNet or the lexicon's own
        // progressive ([`read_state`]).
        let phrase = match state_phrases(lex, &keys[k..=k], &ids).first() {
            Some(&p) => p,
            // After "but"/"and" only a state the lexicon says, not negated ("… and the aircon
            // isn't even on" is the declaratives' awaited state).
            None if persistent && opens => match read_state(wn, lex, said, &ids) {
                Some(p) => p,
                None => continue,
            },
            None => continue,
        };
        if !ends
            || crate::declaratives::concessive(&raws, k + 1)
            || crate::declaratives::kept(&raws, k + 1)
        {
            continue;
        }
        let Some((via, anti, source)) = opposite(wn, lex, phrase, said, &ids) else {
            continue;
        };
        let mut out = tokens.to_vec();
        out[k].text = anti.clone();
        let like = if via == said {
            String::new()
        } else {
            format!(", like \"{via}\"")
        };
        let why = format!(
            "a described state{like}: the goal undoes it ({anti} is the opposite of {via}, {source})"
        );
        let reading = Reading {
            said: said.to_string(),
            read_as: anti,
            basis: Basis::Opposite,
            why,
            span: tokens[k].span.clone(),
        };
        return Some((out, reading));
    }
    None
}

#[cfg(test)]
mod tests {
    use crate::test_support::{goal, parser, wordnet};

    #[test]
    fn a_state_word_the_lexicon_lacks_is_read_when_it_persists() {
        if !wordnet() {
            return;
        }
        let home = parser("robothow_small");
        // WordNet: lit is "set afire or burning".
        assert_eq!(
            goal(&home, "The candle is still burning and I'm heading out.").as_deref(),
            Some("IsSwitchedOff(candle)")
        );
        // Without a persistence cue it stays a question.
        assert_eq!(goal(&home, "The candle is burning."), None);
        let vh = parser("virtualhome");
        // A progressive like the lexicon's own ("{x} running" beside "run {x}").
        assert_eq!(
            goal(
                &vh,
                "The TV's been blaring all night and nobody's even watching it."
            )
            .as_deref(),
            Some("IsSwitchedOff(tv)")
        );
        // Not a verb of what is perceived: "working" may mean it is not broken.
        assert_eq!(goal(&vh, "The TV is still working."), None);
        // A clause after "but" may describe it, when it persists.
        let cafe = parser("cafe");
        assert_eq!(
            goal(&cafe, "The bar is empty now but the AC is still on.").as_deref(),
            Some("~Active(AC)")
        );
        // The persistence may follow the state.
        assert_eq!(
            goal(&vh, "The coffee maker's still on from this morning.").as_deref(),
            Some("IsSwitchedOff(coffeemaker)")
        );
    }
}
