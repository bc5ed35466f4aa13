//! The second reading of an instruction, with the words lexical knowledge reads
//! ([`crate::knowledge`]), when the instruction as said leaves a question or words unused.
//!
//! The second reading is kept when it has a goal and no question, and uses more of the
//! instruction or the first had none. Of several verbs knowledge offers for one word, the first
//! (in WordNet's sense order) that gives such a reading wins. Of several words a misspelling is
//! as close to, the reading is kept only when every one that gives a reading gives the same
//! goal ("trun on the hall light": turn and run both switch it on); otherwise the question stands,
//! with the objects knowledge is unsure of offered first.

use crate::knowledge::{offer_first, understand, Basis, Reading};
use crate::lexicon::Lexicon;
use crate::parser::{parse_tokens, Parse};
use crate::words::Token;
use obtea_scenario::Scenario;
use std::ops::Range;

/// The parse of an instruction that describes a state ("The stove is still on."), with the
/// state word read as its opposite ([`crate::states`]), when that gives a goal and no question.
pub(crate) fn described_state(
    sc: &Scenario,
    lex: &Lexicon,
    text: &str,
    tokens: &[Token],
) -> Option<Parse> {
    let wn = || crate::knowledge::resources().wordnet.as_ref();
    let (t, reading) = crate::states::undo_described(&wn, lex, tokens)?;
    let mut p = parse_tokens(sc, lex, text, &t, false);
    (p.goal.is_some() && p.clarification.is_none()).then(|| {
        p.readings.push(reading);
        p
    })
}

/// A complete parse that left words unused, parsed again with its misspellings corrected
/// ("to the secnd bar": the second one), kept when that uses more of the instruction, gives
/// another goal and asks nothing. Only spelling: a non-word cannot be a scene word, while a
/// noun or a verb outside the request may be one ("my guests arrive").
pub(crate) fn respelled(
    sc: &Scenario,
    lex: &Lexicon,
    text: &str,
    tokens: &[Token],
    plain: Parse,
) -> Parse {
    if plain.unaccounted.is_empty() {
        return plain;
    }
    let (t, mut readings, choices) =
        crate::spelling::correct_spelling(lex, crate::knowledge::resources(), tokens);
    // Several words as close: each is tried, and kept only when all that read give one goal.
    let mut variants: Vec<(Vec<Token>, Option<Reading>)> = Vec::new();
    match choices.first() {
        Some((at, words)) => {
            for w in words.iter().take(MAX_SPELLING_CHOICES) {
                let mut v = t.clone();
                v[*at].text = w.clone();
                let said = &tokens[*at];
                let why = format!(
                    "the known word this close to \"{}\" that gives a reading (spelling)",
                    said.text
                );
                let r = Reading {
                    said: said.text.clone(),
                    read_as: w.clone(),
                    basis: Basis::Spelling,
                    why,
                    span: said.span.clone(),
                };
                variants.push((v, Some(r)));
            }
        }
        None if !readings.is_empty() => variants.push((t, None)),
        None => return plain,
    }
    let mut found: Vec<(Parse, Option<Reading>)> = Vec::new();
    for (v, r) in variants {
        let p = parse_tokens(sc, lex, text, &v, true);
        if p.complete
            && p.clarification.is_none()
            && p.goal_text != plain.goal_text
            && p.unaccounted.len() < plain.unaccounted.len()
        {
            found.push((p, r));
        }
    }
    let same = found
        .windows(2)
        .all(|w| w[0].0.goal_text == w[1].0.goal_text);
    match found.into_iter().next() {
        Some((mut p, r)) if same => {
            readings.extend(r);
            readings.sort_by_key(|r| r.span.start);
            p.readings = readings;
            p
        }
        _ => plain,
    }
}

/// How many of the verbs knowledge offers for one unknown verb are tried.
const MAX_VERB_CHOICES: usize = 4;

/// How many of the words a misspelling is as close to are tried.
const MAX_SPELLING_CHOICES: usize = 4;

/// `plain`, the parse of `tokens` as said, or a better one with the words knowledge reads.
pub(crate) fn with_knowledge(
    sc: &Scenario,
    lex: &Lexicon,
    text: &str,
    tokens: &[Token],
    mut plain: Parse,
) -> Parse {
    let u = understand(lex, tokens);
    offer_first(sc, &mut plain, &u.offers);
    if let Some(p) = reread(sc, lex, text, &u, &plain) {
        return p;
    }
    let Some((at, words)) = u.spelling_choices.first() else {
        return plain;
    };
    let mut found: Vec<(String, Parse)> = Vec::new();
    for w in words.iter().take(MAX_SPELLING_CHOICES) {
        let mut t = tokens.to_vec();
        t[*at].text = w.clone();
        let p = parse_tokens(sc, lex, text, &t, true);
        let p = if p.complete {
            Some(p)
        } else {
            reread(sc, lex, text, &understand(lex, &t), &plain)
        };
        if let Some(p) = p.filter(|p| better(p, &plain)) {
            found.push((w.clone(), p));
        }
    }
    let same = found
        .windows(2)
        .all(|w| w[0].1.goal_text == w[1].1.goal_text);
    match found.into_iter().next() {
        Some((w, mut p)) if same => {
            let said = &tokens[*at];
            p.readings.insert(
                0,
                Reading {
                    said: said.text.clone(),
                    read_as: w.clone(),
                    basis: Basis::Spelling,
                    why: format!(
                        "the known word this close to \"{}\" that gives a reading (spelling)",
                        said.text
                    ),
                    span: said.span.clone(),
                },
            );
            p
        }
        _ => plain,
    }
}

/// `tokens` with the words of `readings` put back as the instruction says them.
fn as_said(text: &str, tokens: &[Token], readings: &[&Reading]) -> Vec<Token> {
    let original = crate::words::tokenize(text);
    let within = |t: &Token, r: &Range<usize>| r.start <= t.span.start && t.span.end <= r.end;
    let mut out: Vec<Token> = Vec::with_capacity(tokens.len());
    let mut done: Vec<&Range<usize>> = Vec::new();
    for t in tokens {
        match readings.iter().map(|r| &r.span).find(|r| within(t, r)) {
            // The replacement's tokens all stand for the span: the words said, once.
            Some(r) if !done.contains(&r) => {
                done.push(r);
                out.extend(original.iter().filter(|o| within(o, r)).cloned());
            }
            Some(_) => {}
            None => out.push(t.clone()),
        }
    }
    out
}

/// Whether `p` (a reading with knowledge) is kept over `plain`.
fn better(p: &Parse, plain: &Parse) -> bool {
    p.clarification.is_none()
        && p.goal.is_some()
        && (p.complete
            || plain.clarification.is_some()
            || plain.goal.is_none()
            || p.confidence > plain.confidence)
}

/// A verb knowledge offered in place of its first choice: the word's span and the verb.
type VerbChoice = (Range<usize>, String);

/// The first reading of `u`'s tokens (and of its other verb choices) better than `plain`.
fn reread(
    sc: &Scenario,
    lex: &Lexicon,
    text: &str,
    u: &crate::knowledge::Understood,
    plain: &Parse,
) -> Option<Parse> {
    if u.readings.is_empty() {
        return None;
    }
    // Knowledge reads the words the parse as said left unused, never one a rule of the scan
    // already read ("give" of "give the rag a rinse" is the light verb, not "hold").
    let unused = |r: &Reading| {
        plain
            .unaccounted
            .iter()
            .any(|u| u.start < r.span.end && r.span.start < u.end)
    };
    // The words a rule already read keep their own form ("give"), the others are read with
    // knowledge ("icebox" of "give the icebox a wipe" is the fridge).
    let (kept, said): (Vec<&Reading>, Vec<&Reading>) = u.readings.iter().partition(|r| unused(r));
    if kept.is_empty() {
        return None;
    }
    let tokens = if said.is_empty() {
        u.tokens.clone()
    } else {
        as_said(text, &u.tokens, &said)
    };
    let mut variants: Vec<(Vec<Token>, Option<VerbChoice>)> = vec![(tokens, None)];
    // Verb choices index the tokens; with words put back as said, only the first choice.
    if let Some((at, verbs)) = u.verb_choices.first().filter(|_| said.is_empty()) {
        // The first choice may be a phrasal verb of several tokens ("switch off").
        let first = verbs.first().map_or(1, |v| v.split_whitespace().count());
        for v in verbs.iter().skip(1).take(MAX_VERB_CHOICES - 1) {
            let mut t = u.tokens.clone();
            let with = crate::knowledge::replaced(&t[*at], v);
            t.splice(*at..(*at + first).min(t.len()), with);
            variants.push((t, Some((u.tokens[*at].span.clone(), v.clone()))));
        }
    }
    // A stated state stays one unless knowledge read it as the state that undoes it.
    let stated = !u.readings.iter().any(|r| r.basis == Basis::Opposite);
    for (tokens, verb) in variants {
        let mut p = parse_tokens(sc, lex, text, &tokens, stated);
        if better(&p, plain) {
            p.readings = kept.iter().map(|r| (*r).clone()).collect();
            if let Some((span, v)) = verb {
                for r in p.readings.iter_mut().filter(|r| r.span == span) {
                    r.why = format!("a verb like {v} (WordNet)");
                    r.read_as = v.clone();
                }
            }
            return Some(p);
        }
    }
    None
}
