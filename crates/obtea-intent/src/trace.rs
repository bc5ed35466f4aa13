//! The recorder of the scan's rewrite passes: [`run_passes`] runs [`crate::scan::PASSES`] and,
//! only inside [`recorded`] (what `explain.rs` calls), keeps a copy of the items after each
//! pass that changed them. Otherwise the scan reads one flag per instruction and copies
//! nothing. A leaf module: it knows items, not the parser.

use crate::items::Item;
use crate::lexicon::Lexicon;
use crate::words::Token;
use std::cell::{Cell, RefCell};

/// One of the scan's rewrite passes (`scan::PASSES` lists them by name).
pub(crate) type Pass = fn(&Lexicon, &mut Vec<Item>);

/// `items` (scanned from `tokens`) through `passes` (`scan::PASSES`) in order; recorded, pass
/// by pass, only inside [`recorded`].
pub(crate) fn run_passes(
    lex: &Lexicon,
    tokens: &[Token],
    mut items: Vec<Item>,
    passes: &[(&'static str, Pass)],
) -> Vec<Item> {
    let mut recording = Recording::start(tokens, &items);
    for &(name, pass) in passes {
        match recording.as_mut() {
            None => pass(lex, &mut items),
            Some(r) => {
                let before = items.clone();
                pass(lex, &mut items);
                r.pass(name, before, &items);
            }
        }
    }
    if let Some(r) = recording {
        r.finish();
    }
    items
}

/// A scan being recorded: items kept as they are, named once the parse is over.
pub(crate) struct Recording {
    /// The words scanned, separated by spaces.
    pub(crate) words: String,
    /// The items before the first pass.
    pub(crate) scanned: Vec<Item>,
    /// Per pass that changed something: its name, the items before it and after it.
    pub(crate) changes: Vec<(&'static str, Vec<Item>, Vec<Item>)>,
}

thread_local! {
    static RECORDING: Cell<bool> = const { Cell::new(false) };
    static SCANS: RefCell<Vec<Recording>> = const { RefCell::new(Vec::new()) };
}

impl Recording {
    /// A recording of the scan of `tokens`, which the longest match made `items` of; `None`
    /// (and nothing copied) unless [`recorded`] is running on this thread.
    fn start(tokens: &[Token], items: &[Item]) -> Option<Recording> {
        RECORDING.get().then(|| Recording {
            words: tokens
                .iter()
                .map(|t| t.text.as_str())
                .collect::<Vec<_>>()
                .join(" "),
            scanned: items.to_vec(),
            changes: Vec::new(),
        })
    }

    /// Notes what pass `name` made of `before` (kept only when it changed something).
    fn pass(&mut self, name: &'static str, before: Vec<Item>, after: &[Item]) {
        if !same_items(&before, after) {
            self.changes.push((name, before, after.to_vec()));
        }
    }

    /// Keeps the finished recording for [`recorded`].
    fn finish(self) {
        SCANS.with_borrow_mut(|s| s.push(self));
    }
}

/// Whether two item sequences are the same (kind, span and words of each item).
pub(crate) fn same_items(a: &[Item], b: &[Item]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.it == y.it && x.span == y.span && x.text == y.text)
}

/// `f()`, with every scan it runs on this thread recorded (nested calls keep theirs apart).
pub(crate) fn recorded<T>(f: impl FnOnce() -> T) -> (T, Vec<Recording>) {
    let outer = RECORDING.replace(true);
    let kept = SCANS.take();
    let out = f();
    RECORDING.set(outer);
    (out, SCANS.replace(kept))
}
