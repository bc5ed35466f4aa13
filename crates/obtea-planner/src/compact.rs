//! Compaction: adjacent sequences `Sequence(c1, b1)`, `Sequence(c2, b2)` that share literals
//! `i = c1 ∩ c2` become `Sequence(i, Fallback(Sequence(c1 \ i, b1), Sequence(c2 \ i, b2)))`.
//! Both tick identically — the shared literals are checked once instead of twice — so the
//! number of literals evaluated falls while actions, costs and reactivity stay the same. A
//! merged group keeps merging with the next sequence, up to `max_depth` merges (the bound of
//! the authors' code; 0 disables compaction).
//!
//! The merging is written once over [`Conjunction`], so the search can compact its conditions
//! in their packed projection form (no scenario-wide bitset per condition and per merge) and
//! callers with scenario conditions use the same code.

use crate::bits::{for_ones, words_of, Words};
use obtea_bt::Node;
use obtea_scenario::{Condition, Literal};

/// What compaction needs of a condition.
pub(crate) trait Conjunction: Sized {
    /// The literals both require.
    fn meet(&self, other: &Self) -> Self;
    /// The literals of `self` that `other` lacks.
    fn minus(&self, other: &Self) -> Self;
    fn is_empty(&self) -> bool;
    /// The condition node's literals: sorted by atom, positive before negative.
    fn literals(&self) -> Vec<Literal>;
}

impl Conjunction for Condition {
    fn meet(&self, other: &Self) -> Self {
        let mut pos = self.pos.clone();
        pos.intersect_with(&other.pos);
        let mut neg = self.neg.clone();
        neg.intersect_with(&other.neg);
        Condition { pos, neg }
    }
    fn minus(&self, other: &Self) -> Self {
        let mut r = self.clone();
        r.pos.difference_with(&other.pos);
        r.neg.difference_with(&other.neg);
        r
    }
    fn is_empty(&self) -> bool {
        Condition::is_empty(self)
    }
    fn literals(&self) -> Vec<Literal> {
        Condition::literals(self)
    }
}

/// A condition in a projection's packed form: `w` required-true words, then `w` required-false
/// words, over compact atoms that `atoms` maps (ascending) to scenario atoms.
pub(crate) struct Packed<'a> {
    pub words: Words,
    pub atoms: &'a [u32],
}

impl Packed<'_> {
    fn with(&self, f: impl Fn(u64, u64) -> u64, other: &Self) -> Self {
        // Copied, then combined in place: cheaper than collecting an iterator into a SmallVec.
        let mut words = words_of(&self.words);
        for (a, &b) in words.iter_mut().zip(&other.words) {
            *a = f(*a, b);
        }
        Packed {
            words,
            atoms: self.atoms,
        }
    }
}

impl Conjunction for Packed<'_> {
    fn meet(&self, other: &Self) -> Self {
        self.with(|a, b| a & b, other)
    }
    fn minus(&self, other: &Self) -> Self {
        self.with(|a, b| a & !b, other)
    }
    fn is_empty(&self) -> bool {
        self.words.iter().all(|&x| x == 0)
    }
    fn literals(&self) -> Vec<Literal> {
        let w = self.words.len() / 2;
        let (pos, neg) = self.words.split_at(w);
        let mut v = Vec::with_capacity(self.words.iter().map(|x| x.count_ones() as usize).sum());
        // Compact atoms are ordered as scenario atoms, so walking both halves word by word gives
        // `Condition::literals`' order (by atom, positive first) without a sort.
        for (k, (&p, &n)) in pos.iter().zip(neg).enumerate() {
            for_ones(&[p | n], |b| {
                let atom = self.atoms[k * 64 + b];
                for (half, positive) in [(p, true), (n, false)] {
                    if half >> b & 1 == 1 {
                        v.push(Literal { atom, positive });
                    }
                }
            });
        }
        v
    }
}

/// Turns `(condition, body, cost-to-goal)` items, in tree order, into Fallback children.
pub fn compact(items: Vec<(Condition, Node, u64)>, max_depth: usize) -> Vec<Node> {
    let mut out = Vec::with_capacity(items.len());
    compact_into(items, max_depth, &mut out);
    out
}

/// [`compact`] over any [`Conjunction`], appending the children to `out`. Only the last group
/// can still merge, so it alone is held back; every earlier one is final and goes straight to
/// `out` (no list of groups).
pub(crate) fn compact_into<C: Conjunction>(
    items: impl IntoIterator<Item = (C, Node, u64)>,
    max_depth: usize,
    out: &mut Vec<Node>,
) {
    // (shared condition, body, cost of the group's first item, merges so far)
    let mut last: Option<(C, Node, u64, usize)> = None;
    for (c2, b2, cost2) in items {
        if let Some((c1, b1, cost1, depth)) = last.take() {
            let inter = (depth < max_depth).then(|| c1.meet(&c2));
            match inter {
                Some(inter) if !inter.is_empty() => {
                    let s1 = guarded(c1.minus(&inter), b1, cost1);
                    let s2 = guarded(c2.minus(&inter), b2, cost2);
                    // Fallback(Fallback(x, y), z) ticks as Fallback(x, y, z): keep the tree flat.
                    let children = match s1 {
                        Node::Fallback {
                            mut children,
                            cost: None,
                        } => {
                            children.push(s2);
                            children
                        }
                        s1 => vec![s1, s2],
                    };
                    let body = Node::Fallback {
                        children,
                        cost: None,
                    };
                    last = Some((inter, body, cost1, depth + 1));
                    continue;
                }
                _ => out.push(guarded(c1, b1, cost1)),
            }
        }
        last = Some((c2, b2, cost2, 0));
    }
    if let Some((c, b, cost, _)) = last {
        out.push(guarded(c, b, cost));
    }
}

/// `Sequence(c, body)`, or `body` alone when `c` is empty (it always holds).
fn guarded<C: Conjunction>(c: C, body: Node, cost: u64) -> Node {
    if c.is_empty() {
        body
    } else {
        Node::Sequence {
            children: vec![Node::Condition(c.literals()), body],
            cost: Some(cost),
        }
    }
}
