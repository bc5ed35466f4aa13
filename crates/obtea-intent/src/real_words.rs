//! Real words as slips for scenario words: "turn of the tube light" (off), "the hal light"
//! (hall), "swich off the hall lite" (light). A word of the English word list is never read as
//! another by [`crate::spelling`]; here it is, and only when all of this holds —
//! - the sentence, read with everything else knowledge reads, has no goal or asks;
//! - the word is one the parse left unread (any word, when the parse found no goal at all) and
//!   no lexicon form reads as written ("too" of "{x} too low"), not
//!   a one-word name of an object and not a noun WordNet knows: a noun in an object's place names a
//!   thing, and a thing the scenario lacks is asked about ("house" never becomes "mouse"); a
//!   noun in a verb's place (opening its clause, a particle and a determiner after it: "tun on
//!   the tube light") is no thing named, and may be a verb the lexicon says with that particle;
//! - the scenario word is one edit from a word WordNet lacks (only a doubled letter for a short
//!   one) or a variant spelling WordNet files with the word
//!   ([`crate::spelling::real_word_candidates`]);
//! - every such correction that gives a complete reading (a goal, no question, no request or
//!   mention unused) gives the same goal.
//!
//! The reading says it read a real word, so the user sees it.

use crate::knowledge::{Basis, Reading, Resources};
use crate::lexicon::Lexicon;
use crate::parser::Parse;
use crate::wordnet::PartOfSpeech;
use crate::words::{key, Token};

/// How many real words of one instruction are tried, and how many scenario words for each.
const MAX_WORDS: usize = 8;
const MAX_CANDIDATES: usize = 6;

/// Whether the parse has no reading: no goal, or a question.
fn unread(p: &Parse) -> bool {
    p.goal.is_none() || p.clarification.is_some()
}

/// The tokens (index) that may be real-word slips in `tokens` read as `plain`.
fn suspects(lex: &Lexicon, r: &Resources, tokens: &[Token], plain: &Parse) -> Vec<usize> {
    let (Some(english), Some(wn)) = (&r.english, &r.wordnet) else {
        return Vec::new();
    };
    let no_goal = plain.goal_text.is_none()
        && plain
            .clarification
            .as_ref()
            .is_none_or(|c| c.reason == crate::parser::ClarifyReason::NoGoal);
    let within = |t: &Token| {
        let overlaps = |s: &std::ops::Range<usize>| s.start < t.span.end && t.span.start < s.end;
        no_goal
            || plain.unaccounted.iter().any(overlaps)
            || plain.not_understood.iter().any(overlaps)
            || plain
                .clarification
                .as_ref()
                .and_then(|c| c.span.as_ref())
                .is_some_and(overlaps)
    };
    // A word a lexicon form reads as written ("too" of "{x} too low") is read, no slip; one it
    // reads only through its stem ("lite" as "lit") may be.
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let mut read_as_written = vec![false; tokens.len()];
    for j in 0..tokens.len() {
        for f in lex.longest(&keys[j..]) {
            for (k, r) in read_as_written
                .iter_mut()
                .enumerate()
                .skip(j)
                .take(f.keys.len())
            {
                *r |= keys[k] == tokens[k].text;
            }
        }
    }
    (0..tokens.len())
        .filter(|&i| {
            let w = tokens[i].text.as_str();
            w.len() >= 2
                && w.chars().all(|c| c.is_ascii_lowercase())
                && (english.contains(w) || wn.knows(w))
                && !read_as_written[i]
                && !lex.known_words.names_alone(w)
                && (wn.base_forms(PartOfSpeech::Noun, w).is_empty() || in_verb_place(tokens, i))
                && within(&tokens[i])
        })
        .take(MAX_WORDS)
        .collect()
}

/// Whether token `i` stands where an imperative's verb does, so a noun there is no thing
/// named: it opens its clause and a particle and a determiner follow ("tun on the tube light":
/// a cask cannot be "on the tube light" as a request). Its correction must still give the one
/// complete reading.
fn in_verb_place(tokens: &[Token], i: usize) -> bool {
    use crate::vocab::{function_at, Function};
    let is = |j: usize, f: Function| {
        tokens
            .get(j)
            .is_some_and(|t| matches!(function_at(&[t.text.as_str()]), Some((g, 1)) if g == f))
    };
    let opens = i == 0 || matches!(tokens[i - 1].text.as_str(), "." | "," | "and" | "then");
    let particle = tokens
        .get(i + 1)
        .is_some_and(|t| matches!(t.text.as_str(), "on" | "off" | "up" | "down" | "out"));
    opens && particle && is(i + 2, Function::Det)
}

/// The scenario's verbs one edit from `w` that the lexicon says with `particle` ("tun" before
/// "on": "turn", of "turn on"), for a word in a verb's place.
fn verbs_with_particle(lex: &Lexicon, w: &str, particle: &str) -> Vec<String> {
    let mut near: Vec<String> = lex
        .known_words
        .scenario
        .iter()
        .filter(|k| k.as_str() != w && strsim::damerau_levenshtein(w, k) == 1)
        .filter(|k| {
            let keys = [key(k), key(particle)];
            lex.longest(&keys)
                .iter()
                .any(|f| f.keys.len() == 2 && matches!(f.sense, crate::lexicon::Sense::Cue(_)))
        })
        .cloned()
        .collect();
    near.sort();
    near
}

/// `plain` (the parse of `tokens` with everything else knowledge reads), or the one reading
/// that correcting a real word gives; `read` parses a variant of the tokens as `plain` was.
pub(crate) fn reread_real_words(
    lex: &Lexicon,
    tokens: &[Token],
    plain: Parse,
    read: impl Fn(&[Token]) -> Parse,
) -> Parse {
    // A question the parser means to ask (which object of several, whether to undo a state
    // said) is no failure to read.
    let failed = plain.clarification.as_ref().is_none_or(|c| {
        matches!(
            c.reason,
            crate::parser::ClarifyReason::UnknownObject | crate::parser::ClarifyReason::NoGoal
        )
    });
    if !unread(&plain) || !failed {
        return plain;
    }
    let r = crate::knowledge::resources();
    let Some(wn) = &r.wordnet else {
        return plain;
    };
    let mut found: Vec<(usize, String, Parse)> = Vec::new();
    for i in suspects(lex, r, tokens, &plain) {
        let w = &tokens[i].text;
        let mut candidates = crate::spelling::real_word_candidates(&lex.known_words, wn, w);
        if candidates.is_empty() && in_verb_place(tokens, i) {
            candidates = verbs_with_particle(lex, w, &tokens[i + 1].text);
        }
        for c in candidates.into_iter().take(MAX_CANDIDATES) {
            let mut t = tokens.to_vec();
            t[i].text = c.clone();
            // The whole request read: a slip corrected leaves nothing of the sentence unused
            // ("set to low and we're freezing" is no reading of "set too low …").
            let p = read(&t);
            if !unread(&p) && p.complete {
                found.push((i, c, p));
            }
        }
    }
    let same = found
        .windows(2)
        .all(|w| w[0].2.goal_text == w[1].2.goal_text);
    match found.into_iter().next() {
        Some((i, c, mut p)) if same => {
            let said = &tokens[i];
            p.readings.push(Reading {
                said: said.text.clone(),
                read_as: c,
                basis: Basis::Spelling,
                why: format!(
                    "\"{}\" is a word, but the only known word this close to it that gives a reading (spelling)",
                    said.text
                ),
                span: said.span.clone(),
            });
            p.readings.sort_by_key(|r| r.span.start);
            p
        }
        _ => plain,
    }
}

#[cfg(test)]
mod tests {
    use crate::test_support::{goal, parser, wordnet};

    #[test]
    fn a_real_word_is_read_as_the_one_slip_that_gives_a_reading() {
        if !wordnet() {
            return;
        }
        let cafe = parser("cafe");
        // A noun where the verb stands, a particle and a determiner after it: the verb the
        // lexicon says with that particle.
        assert_eq!(
            goal(&cafe, "tun on the tube light").as_deref(),
            Some("Active(TubeLight)")
        );
        assert_eq!(
            goal(&cafe, "turn of the tube ligth").as_deref(),
            Some("~Active(TubeLight)")
        );
        assert_eq!(
            goal(&cafe, "can u swich on the hal light").as_deref(),
            Some("Active(HallLight)")
        );
        let p = cafe.parse("can u swich on the hal light");
        assert!(p
            .readings
            .iter()
            .any(|r| r.said == "hal" && r.read_as == "hall"));
    }

    #[test]
    fn a_noun_the_scenario_lacks_still_asks() {
        if !wordnet() {
            return;
        }
        let cafe = parser("cafe");
        // "house" is one edit from "mouse", but a noun names a thing: asked about.
        assert_eq!(goal(&cafe, "Bring the house to table 2."), None);
        assert_eq!(goal(&cafe, "Turn on the lamb."), None);
    }
}
