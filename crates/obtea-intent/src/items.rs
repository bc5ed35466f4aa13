//! The items a scan makes of an instruction's tokens, and the queries the rules ask of them.

use crate::vocab::Function;
use obtea_scenario::ObjectId;
use std::ops::Range;

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum It {
    Mention {
        ids: Vec<ObjectId>,
        numbered: Option<String>,
        located: bool,
    },
    /// `(phrase, pattern, pattern starts with a slot)` for every phrase with these cue words.
    Cue(Vec<(usize, usize, bool)>),
    Func(Function),
    /// A sentence end.
    Stop,
    Comma,
    /// A word the lexicon does not know; `object`: in a noun position ("bring me a pizza").
    Unknown {
        object: bool,
        action: bool,
    },
    Ignored,
}

#[derive(Clone, Debug)]
pub(crate) struct Item {
    pub it: It,
    pub span: Range<usize>,
    pub text: String,
}

/// The runs of `items` between the items `boundary` accepts (the boundaries left out), in
/// order, empty runs included: the clauses a rule looks at one by one.
pub(crate) fn clauses(items: &[Item], boundary: impl Fn(&Item) -> bool) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < items.len() {
        let end = items[start..]
            .iter()
            .position(&boundary)
            .map_or(items.len(), |p| start + p);
        out.push(start..end);
        start = end + 1;
    }
    out
}

/// Whether the first item after `k` that is not a determiner is a mention.
pub(crate) fn mention_follows(items: &[Item], k: usize) -> bool {
    items[k + 1..]
        .iter()
        .find(|x| !matches!(x.it, It::Func(Function::Det)))
        .is_some_and(|x| matches!(x.it, It::Mention { .. }))
}

/// The end of the mention group starting at `from` (determiners, and mentions joined by
/// `and`/`or`), or `from` if no mention starts there.
pub(crate) fn mention_group_end(items: &[Item], from: usize) -> usize {
    let mut end = from;
    let mut j = from;
    while j < items.len() {
        match items[j].it {
            It::Func(Function::Det) => {}
            It::Mention { .. } | It::Unknown { .. } => end = j + 1,
            It::Func(Function::And | Function::Or) if end > from => {}
            _ => break,
        }
        j += 1;
    }
    end
}

/// How many items from `k` spell a phrase of `list` (the longest), if any does: the phrase's
/// words are the items' words, and it ends where an item does.
pub(crate) fn phrase_at(items: &[Item], k: usize, list: &[Vec<String>]) -> Option<usize> {
    let mut words: Vec<String> = Vec::new();
    let mut ends = Vec::new();
    for x in items[k..].iter().take(6) {
        if matches!(x.it, It::Stop | It::Comma) {
            break;
        }
        words.extend(x.text.to_lowercase().split(' ').map(str::to_string));
        ends.push(words.len());
    }
    list.iter()
        .filter(|p| p.len() <= words.len() && p.iter().zip(&words).all(|(a, b)| a == b))
        .filter_map(|p| ends.iter().position(|&e| e == p.len()).map(|i| i + 1))
        .max()
}
