//! What the scan's rewrite passes ([`crate::scan::PASSES`]) did to one instruction, for
//! `obtea interpret --explain` and for whoever changes a pass: [`explain_parse`] parses under
//! `trace.rs`'s recorder and names the recorded items.

use crate::items::{It, Item};
use crate::lexicon::Lexicon;
use crate::parser::Parse;
use crate::template::Template;
use crate::trace::{recorded, same_items};
use crate::Parser;
use obtea_scenario::Scenario;
use serde::Serialize;

/// What one pass changed in one scan: the items from position `at` that it rewrote, as they
/// were and as they are (the items before `at` and after the window are the same).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PassChange {
    /// The pass's name in [`crate::scan::PASSES`].
    pub pass: &'static str,
    /// Where the rewritten items start (0-based).
    pub at: usize,
    pub before: Vec<String>,
    pub after: Vec<String>,
    /// How many items the whole sequence had before the pass and after it.
    pub items_before: usize,
    pub items_after: usize,
}

/// One scan of an instruction's words: the items the longest match made, and each pass that
/// changed them, in the order the passes ran. A parse scans the words as said, and again when
/// lexical knowledge read some of them otherwise, so one instruction may have several scans.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScanTrace {
    /// The words scanned (after lexical knowledge's rewrites, if any), separated by spaces.
    pub words: String,
    /// The items before the first pass.
    pub scanned: Vec<String>,
    /// Only the passes that changed something.
    pub changes: Vec<PassChange>,
}

/// Parses `text` with `parser` as [`Parser::parse`] does, recording every scan of the parse
/// and what each pass changed in it.
pub fn explain_parse(parser: &Parser, text: &str) -> (Parse, Vec<ScanTrace>) {
    let (parse, scans) = recorded(|| parser.parse(text));
    let (sc, lex) = (parser.scenario, &parser.lexicon);
    let traces = scans
        .into_iter()
        .map(|r| ScanTrace {
            words: r.words,
            scanned: r.scanned.iter().map(|x| describe(sc, lex, x)).collect(),
            changes: r
                .changes
                .iter()
                .map(|(pass, before, after)| change(sc, lex, pass, before, after))
                .collect(),
        })
        .collect();
    (parse, traces)
}

/// The window of `before` that `pass` rewrote into `after`: what lies between their common
/// start and their common end.
fn change(
    sc: &Scenario,
    lex: &Lexicon,
    pass: &'static str,
    before: &[Item],
    after: &[Item],
) -> PassChange {
    let same = |x: &Item, y: &Item| same_items(std::slice::from_ref(x), std::slice::from_ref(y));
    let shorter = before.len().min(after.len());
    let head = (0..shorter)
        .take_while(|&i| same(&before[i], &after[i]))
        .count();
    let tail = (0..shorter - head)
        .take_while(|&i| same(&before[before.len() - 1 - i], &after[after.len() - 1 - i]))
        .count();
    let show = |items: &[Item]| items.iter().map(|x| describe(sc, lex, x)).collect();
    PassChange {
        pass,
        at: head,
        before: show(&before[head..before.len() - tail]),
        after: show(&after[head..after.len() - tail]),
        items_before: before.len(),
        items_after: after.len(),
    }
}

/// One item as `[words: what]`: the objects a mention may be, the predicates a cue's phrases
/// mean, a connective's function, an unknown word's position.
pub(crate) fn describe(sc: &Scenario, lex: &Lexicon, x: &Item) -> String {
    let what = match &x.it {
        It::Stop | It::Comma => return format!("[{}]", x.text),
        It::Mention { ids, located, .. } => {
            let names: Vec<&str> = ids
                .iter()
                .map(|&o| {
                    sc.objects
                        .get(o as usize)
                        .map_or("?", |ob| ob.name.as_str())
                })
                .collect();
            format!(
                "{}{}",
                names.join("|"),
                if *located { ", located" } else { "" }
            )
        }
        It::Cue(senses) => {
            let mut preds: Vec<&str> = Vec::new();
            for &(p, _, _) in senses {
                if let Some(ph) = lex.phrases.get(p) {
                    heads(sc, &ph.template, &mut preds);
                }
            }
            format!("cue {}", preds.join("|"))
        }
        It::Func(f) => format!("{f:?}"),
        It::Unknown { object, action } => match (object, action) {
            (true, _) => "unknown, object position".into(),
            (false, true) => "unknown, action position".into(),
            (false, false) => "unknown".into(),
        },
        It::Ignored => "ignored".into(),
    };
    format!("[{}: {what}]", x.text)
}

/// The predicates `t` is about, each once.
fn heads<'s>(sc: &'s Scenario, t: &Template, out: &mut Vec<&'s str>) {
    match t {
        Template::Atom(p, _) => {
            if let Some(pr) = sc.predicates.get(*p as usize) {
                if !out.contains(&pr.name.as_str()) {
                    out.push(&pr.name);
                }
            }
        }
        Template::Not(inner) => heads(sc, inner, out),
        Template::And(ts) | Template::Or(ts) => {
            for t in ts {
                heads(sc, t, out);
            }
        }
    }
}
