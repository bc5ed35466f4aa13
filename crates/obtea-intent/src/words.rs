//! Words: the tokenizer (lower case, contractions and CamelCase/digit boundaries split, byte
//! spans kept), the matching key of a word (plural and -ing/-ed endings removed, so "chairs",
//! "cleaning" and "closed" meet "chair", "clean", "close"), and number words and ordinals.

use std::ops::Range;

/// One word or punctuation mark of an instruction.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Token {
    /// Lower-case text (`,` and `.` for punctuation; `.` stands for any sentence end).
    pub text: String,
    /// Byte range in the instruction.
    pub span: Range<usize>,
}

impl Token {
    pub fn is_punct(&self) -> bool {
        self.text == "," || self.text == "."
    }
}

/// Splits a name the way people say it: `VacuumCup` → `vacuum cup`, `Table3` → `table 3`,
/// `NFCJuice` → `nfc juice`, `bar2` → `bar 2`.
pub fn split_name(name: &str) -> Vec<String> {
    let chars: Vec<char> = name.chars().collect();
    let mut words: Vec<String> = Vec::new();
    let mut cur = String::new();
    for (i, &c) in chars.iter().enumerate() {
        if !c.is_alphanumeric() {
            if !cur.is_empty() {
                words.push(std::mem::take(&mut cur));
            }
            continue;
        }
        if let Some(&p) = cur.chars().last().as_ref() {
            let next_lower = chars.get(i + 1).is_some_and(|n| n.is_lowercase());
            let boundary = (p.is_ascii_digit() != c.is_ascii_digit())
                || (p.is_lowercase() && c.is_uppercase())
                || (p.is_uppercase() && c.is_uppercase() && next_lower);
            if boundary {
                words.push(std::mem::take(&mut cur));
            }
        }
        cur.push(c);
    }
    if !cur.is_empty() {
        words.push(cur);
    }
    words.into_iter().map(|w| w.to_lowercase()).collect()
}

/// Tokens of an instruction. Contractions become words (`don't` → `do not`, `there's` →
/// `there is`, `the floor's a mess` → `the floor is a mess` but `yesterday's paper` → `yesterday
/// paper`), `’` counts as `'`, ordinals like `3rd` stay one token, `?`, `!` and `;` are
/// sentence ends like `.` (but not the `.` of `No. 6`), other symbols are dropped.
pub fn tokenize(text: &str) -> Vec<Token> {
    let mut out = Vec::new();
    let mut chunk_start: Option<usize> = None;
    let flush = |out: &mut Vec<Token>, start: usize, end: usize| {
        let raw = &text[start..end];
        push_word(out, raw, start);
    };
    let mut iter = text.char_indices().peekable();
    while let Some((i, c)) = iter.next() {
        let is_word = c.is_alphanumeric() || ((c == '\'' || c == '’') && chunk_start.is_some());
        if is_word {
            if chunk_start.is_none() {
                chunk_start = Some(i);
            }
            continue;
        }
        if let Some(s) = chunk_start.take() {
            flush(&mut out, s, i);
        }
        match c {
            ',' | ':' => out.push(Token {
                text: ",".into(),
                span: i..i + 1,
            }),
            '.' | '?' | '!' | ';' => {
                let abbrev = out
                    .last()
                    .is_some_and(|t: &Token| t.text == "no" || t.text == "nr");
                let next_is_digit = iter.peek().is_some_and(|&(_, n)| n.is_ascii_digit());
                if !(c == '.' && (abbrev || next_is_digit)) {
                    out.push(Token {
                        text: ".".into(),
                        span: i..i + c.len_utf8(),
                    });
                }
            }
            _ => {}
        }
    }
    if let Some(s) = chunk_start {
        flush(&mut out, s, text.len());
    }
    resolve_s(out)
}

fn push_word(out: &mut Vec<Token>, raw: &str, start: usize) {
    let norm = raw.replace('’', "'");
    let (stem, suffix) = match norm.find('\'') {
        Some(p) => (&norm[..p], &norm[p + 1..]),
        None => (norm.as_str(), ""),
    };
    let lower_stem = stem.to_lowercase();
    let push = |t: &str, out: &mut Vec<Token>| {
        out.push(Token {
            text: t.to_string(),
            span: start..start + raw.len(),
        })
    };
    // Contractions.
    let suffix = suffix.to_lowercase();
    if suffix == "t" && lower_stem.ends_with('n') {
        let base = match lower_stem.as_str() {
            "won" => "will",
            "can" => "can",
            "don" => "do",
            "shan" => "shall",
            s => &s[..s.len() - 1],
        };
        push(base, out);
        push("not", out);
        return;
    }
    // Words with inner capitals or digits (`CoffeeStation`, `Table2`, `3rd`).
    if ordinal_value(&lower_stem).is_some() {
        push(&lower_stem, out);
    } else {
        for p in split_name(stem) {
            push(&p, out);
        }
    }
    match suffix.as_str() {
        "s" if lower_stem == "there"
            || lower_stem == "it"
            || lower_stem == "that"
            || lower_stem == "what" =>
        {
            push("is", out)
        }
        "re" => push("are", out),
        "m" => push("am", out),
        // "the floor's" is a possessive or "the floor is": the next word decides (`resolve_s`).
        "s" => push(MAYBE_IS, out),
        _ => {}
    }
}

/// The `'s` of a noun until the next word tells a possessive from "is".
const MAYBE_IS: &str = "'s";

/// Words that follow "is" but never a possessive: "the floor's a mess", "the TV's still on".
const AFTER_IS: &[&str] = &[
    "a",
    "an",
    "the",
    "still",
    "too",
    "so",
    "very",
    "really",
    "not",
    "all",
    "getting",
    "been",
    "being",
    "already",
    "always",
    "never",
    "just",
    "now",
    "wide",
    "quite",
    "pretty",
    "completely",
    "totally",
    "on",
    "off",
    "in",
    "at",
    "left",
    "open",
    "closed",
    "broken",
    "dirty",
    "filthy",
    "empty",
    "full",
    "cold",
    "hot",
    "dark",
];

/// Each `'s` becomes "is" before a word only "is" is followed by, and is dropped otherwise
/// ("yesterday's newspaper").
fn resolve_s(tokens: Vec<Token>) -> Vec<Token> {
    let mut out: Vec<Token> = Vec::with_capacity(tokens.len());
    for i in 0..tokens.len() {
        if tokens[i].text != MAYBE_IS {
            out.push(tokens[i].clone());
        } else if tokens
            .get(i + 1)
            .is_some_and(|n| AFTER_IS.contains(&n.text.as_str()))
            || progressive(&tokens[i + 1..])
        {
            out.push(Token {
                text: "is".into(),
                span: tokens[i].span.clone(),
            });
        }
    }
    out
}

/// A progressive after `'s`: a word in `-ing` that ends its clause or comes before a word only
/// "is" is followed by ("the door's hanging open", "the tap's dripping."), not one that names a
/// kind of thing ("grandpa's walking stick").
fn progressive(rest: &[Token]) -> bool {
    let Some(w) = rest.first() else {
        return false;
    };
    let ends = |t: Option<&Token>| {
        t.is_none_or(|n| {
            !n.text.chars().any(char::is_alphanumeric) || AFTER_IS.contains(&n.text.as_str())
        })
    };
    w.text.len() > 5 && w.text.ends_with("ing") && ends(rest.get(1))
}

/// The matching key of a word: plural `-s`/`-es`/`-ies`, then `-ing`/`-ed`, then a final
/// `-e` removed, so inflected forms meet their base. Applied to lexicon forms and to the
/// instruction alike, so it only has to be consistent, not linguistically exact.
pub fn key(word: &str) -> String {
    let k = stem(word);
    // A key never turns a word into a function word ("note" must not meet "not").
    if k != word && PROTECTED.contains(&k.as_str()) {
        word.to_string()
    } else {
        k
    }
}

const PROTECTED: &[&str] = &[
    "not", "no", "on", "in", "at", "to", "or", "and", "it", "is", "the", "a", "an", "of", "off",
    "up", "be", "do", "us",
];

fn stem(word: &str) -> String {
    let mut w = word.to_string();
    let n = w.chars().count();
    if n > 3 && w.is_ascii() {
        if w.ends_with("ies") {
            w.truncate(w.len() - 3);
            w.push('y');
        } else if ["ses", "xes", "ches", "shes"]
            .iter()
            .any(|s| w.ends_with(s))
        {
            w.truncate(w.len() - 2);
        } else if w.ends_with('s') && !w.ends_with("ss") && !w.ends_with("us") && !w.ends_with("is")
        {
            w.truncate(w.len() - 1);
        }
        if w.ends_with("ing") && w.len() >= 6 {
            w.truncate(w.len() - 3);
            if w.len() >= 2
                && w.as_bytes()[w.len() - 1] == w.as_bytes()[w.len() - 2]
                && !w.ends_with("ll")
                && !w.ends_with("ss")
            {
                w.pop(); // "mopping" → "mop"
            }
        } else if w.ends_with("ed") && w.len() >= 5 && !w.ends_with("eed") {
            w.truncate(w.len() - 2);
            if w.len() >= 2
                && w.as_bytes()[w.len() - 1] == w.as_bytes()[w.len() - 2]
                && !w.ends_with("ll")
                && !w.ends_with("ss")
            {
                w.pop(); // "mopped" → "mop"
            }
        }
        if w.len() > 3 && w.ends_with('e') && !w.ends_with("ee") {
            w.pop();
        }
    }
    w
}

const CARDINALS: [&str; 21] = [
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
    "thirteen",
    "fourteen",
    "fifteen",
    "sixteen",
    "seventeen",
    "eighteen",
    "nineteen",
    "twenty",
];
const ORDINALS: [&str; 21] = [
    "zeroth",
    "first",
    "second",
    "third",
    "fourth",
    "fifth",
    "sixth",
    "seventh",
    "eighth",
    "ninth",
    "tenth",
    "eleventh",
    "twelfth",
    "thirteenth",
    "fourteenth",
    "fifteenth",
    "sixteenth",
    "seventeenth",
    "eighteenth",
    "nineteenth",
    "twentieth",
];

/// `3`, `three` → 3.
pub fn cardinal_value(w: &str) -> Option<u32> {
    if !w.is_empty() && w.len() <= 6 && w.bytes().all(|b| b.is_ascii_digit()) {
        return w.parse().ok();
    }
    CARDINALS.iter().position(|c| *c == w).map(|i| i as u32)
}

/// `third`, `3rd` → 3.
pub fn ordinal_value(w: &str) -> Option<u32> {
    if let Some(i) = ORDINALS.iter().position(|c| *c == w) {
        return Some(i as u32);
    }
    let digits: String = w.chars().take_while(|c| c.is_ascii_digit()).collect();
    let rest = &w[digits.len()..];
    if !digits.is_empty() && digits.len() <= 6 && ["st", "nd", "rd", "th"].contains(&rest) {
        return digits.parse().ok();
    }
    None
}

/// The spoken variants of a number: `3`, `three` (cardinal) and `third` (ordinal).
pub fn number_words(n: u32) -> (Vec<String>, Vec<String>) {
    let mut card = vec![n.to_string()];
    let mut ord = Vec::new();
    if let Some(w) = CARDINALS.get(n as usize) {
        card.push(w.to_string());
    }
    if let Some(w) = ORDINALS.get(n as usize) {
        ord.push(w.to_string());
    }
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    ord.push(format!("{n}{suffix}"));
    (card, ord)
}

/// Whether the tokens (as said) hold more than one sentence: the whole-instruction readings of
/// a described state or a use stand only for one.
pub(crate) fn several_sentences(raws: &[&str]) -> bool {
    raws.iter().filter(|w| **w == ".").count() > 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_apostrophe_s_is_is_only_before_what_follows_is() {
        let words = |t: &str| -> Vec<String> { tokenize(t).into_iter().map(|t| t.text).collect() };
        let cases: &[(&str, &[&str])] = &[
            ("the floor's a mess", &["the", "floor", "is", "a", "mess"]),
            ("the TV's still on", &["the", "tv", "is", "still", "on"]),
            ("yesterday's newspaper", &["yesterday", "newspaper"]),
            ("grandpa's", &["grandpa"]),
            ("there's", &["there", "is"]),
            // A progressive at its clause's end, or before what follows "is".
            (
                "the door's hanging open",
                &["the", "door", "is", "hanging", "open"],
            ),
            (
                "the tap's dripping.",
                &["the", "tap", "is", "dripping", "."],
            ),
            ("grandpa's walking stick", &["grandpa", "walking", "stick"]),
        ];
        for (text, expected) in cases {
            assert_eq!(words(text), *expected, "{text}");
        }
    }

    #[test]
    fn names_split_at_case_and_digits() {
        assert_eq!(split_name("VacuumCup"), ["vacuum", "cup"]);
        assert_eq!(split_name("Table3"), ["table", "3"]);
        assert_eq!(split_name("NFCJuice"), ["nfc", "juice"]);
        assert_eq!(split_name("ACTemperature"), ["ac", "temperature"]);
        assert_eq!(split_name("bar2"), ["bar", "2"]);
    }

    #[test]
    fn contractions_and_sentence_ends() {
        let t: Vec<String> = tokenize("Don’t go to table No. 6, it's late!")
            .into_iter()
            .map(|t| t.text)
            .collect();
        assert_eq!(
            t,
            ["do", "not", "go", "to", "table", "no", "6", ",", "it", "is", "late", "."]
        );
    }

    #[test]
    fn keys_meet_inflections() {
        assert_eq!(key("chairs"), key("chair"));
        assert_eq!(key("cleaning"), key("clean"));
        assert_eq!(key("closed"), key("close"));
        assert_eq!(key("curtains"), key("curtain"));
        assert_eq!(key("mopping"), key("mop"));
        assert_eq!(key("bed"), "bed");
        assert_eq!(ordinal_value("3rd"), Some(3));
        assert_eq!(cardinal_value("six"), Some(6));
    }
}
