//! The backward search's working memory: its node arena (`Nodes`: each condition's words,
//! cost, parent and action), the kit of buffers one search uses and a thread keeps for its next
//! search (`Buffers`, through `pool.rs`), and the small word tests of its inner loop (the
//! one-word h² test, equality and copy of conditions, "holds in the start state").

use super::dominance::Dominance;
use super::pool::{Poolable, Queue, Recycle};
use crate::context::Projection;
use hashbrown::HashTable;
use obtea_scenario::ActionId;

/// The parent of the goal's node.
pub(crate) const ROOT: u32 = u32::MAX;

/// The search's conditions: one flat arena of words, with each node's cost, parent and action.
#[derive(Default)]
pub(crate) struct Nodes {
    /// Words per condition: `w` required-true words, then `w` required-false words.
    pub stride: usize,
    pub w: usize,
    pub conds: Vec<u64>,
    pub cost: Vec<u64>,
    pub parent: Vec<u32>,
    pub action: Vec<ActionId>,
}

impl Nodes {
    /// Empty, for conditions of `w` words per half, with room for a small search up front:
    /// on tiny tasks growing these vectors one doubling at a time costs more than the search.
    pub fn reset(&mut self, w: usize) {
        self.w = w;
        self.stride = 2 * w;
        for v in [&mut self.conds, &mut self.cost] {
            v.clear();
        }
        self.conds.reserve(INITIAL_NODES * self.stride);
        self.cost.reserve(INITIAL_NODES);
        for v in [&mut self.parent, &mut self.action] {
            v.clear();
            v.reserve(INITIAL_NODES);
        }
    }
    #[inline]
    pub fn cond(&self, i: u32) -> &[u64] {
        let s = i as usize * self.stride;
        &self.conds[s..s + self.stride]
    }
    #[inline(always)]
    pub fn push(&mut self, cond: &[u64], cost: u64, parent: u32, action: ActionId) -> u32 {
        copy_words(&mut self.conds, cond);
        self.cost.push(cost);
        self.parent.push(parent);
        self.action.push(action);
        (self.cost.len() - 1) as u32
    }
    pub fn len(&self) -> usize {
        self.cost.len()
    }
    /// The latest node whose condition is `c`, by a scan down the arena.
    #[inline]
    pub fn latest(&self, c: &[u64]) -> Option<u32> {
        let found = if let &[p, n] = c {
            self.conds
                .chunks_exact(2)
                .rposition(|x| x[0] == p && x[1] == n)
        } else {
            self.conds.chunks_exact(self.stride).rposition(|x| x == c)
        };
        found.map(|i| i as u32)
    }
    pub fn bytes(&self) -> usize {
        self.conds.capacity() * 8
            + self.cost.capacity() * 8
            + self.parent.capacity() * 4
            + self.action.capacity() * 4
    }
}

/// Nodes up to which a condition's copies are found by a scan of the arena: on a tiny task's
/// dozen conditions that costs less than hashing and probing a table.
pub(crate) const SCAN_NODES: usize = 32;

/// Conditions the search's vectors and tables have room for before they first grow.
pub(crate) const INITIAL_NODES: usize = 32;

/// The buffers of one backward search, kept per thread between searches (`pool.rs`).
#[derive(Default)]
pub(crate) struct Buffers {
    pub nodes: Nodes,
    pub dom: Dominance,
    /// Cheapest known copy of each condition, by node id.
    pub table: HashTable<u32>,
    /// (priority, insertion order): ties pop first-in-first-out, so runs are deterministic.
    pub queue: Queue,
    pub expanded: Vec<u32>,
    /// Per action, the expansion that last met it (lists of achievers only).
    pub seen: Vec<u32>,
    pub candidates: Vec<u32>,
    pub scratch: Vec<u64>,
    /// A copy of the condition being expanded.
    pub current: Vec<u64>,
    /// The tree's conditions (node ids) in tree order.
    pub order: Vec<u32>,
}

thread_local! {
    static SPARE_BUFFERS: std::cell::Cell<Option<Box<Buffers>>> =
        const { std::cell::Cell::new(None) };
}

impl Recycle for Buffers {
    fn spare() -> &'static std::thread::LocalKey<std::cell::Cell<Option<Box<Self>>>> {
        &SPARE_BUFFERS
    }
    fn recycle(&mut self) {
        let n = &mut self.nodes;
        n.conds.keep_or_free();
        n.cost.keep_or_free();
        n.parent.keep_or_free();
        n.action.keep_or_free();
        self.dom.recycle();
        self.table.keep_or_free();
        self.queue.keep_or_free();
        self.expanded.keep_or_free();
        self.seen.keep_or_free();
        self.candidates.keep_or_free();
        self.scratch.keep_or_free();
        self.current.keep_or_free();
        self.order.keep_or_free();
    }
}

/// Atoms up to which the one-word h² test visits every mutex row instead of x's ones.
const FEW_ATOMS: usize = 32;

/// [`Projection::pos_possible`], with the one-word case's reachable atoms and mutex rows
/// looked up once per search instead of once per generated condition.
pub(crate) enum Possible<'a> {
    OneWord { reach: u64, mutex: &'a [u64] },
    Any(&'a Projection),
}

impl<'a> Possible<'a> {
    pub fn of(ctx: &'a Projection) -> Self {
        match (&ctx.reachable[..], &ctx.mutex) {
            (&[reach], Some(m)) if ctx.words == 1 => Possible::OneWord {
                reach,
                mutex: &m.data,
            },
            _ => Possible::Any(ctx),
        }
    }

    #[inline(always)]
    pub fn test(&self, pos: &[u64]) -> bool {
        match *self {
            Possible::OneWord { reach, mutex } => {
                let x = pos[0];
                if x & !reach != 0 {
                    return false;
                }
                if mutex.len() <= FEW_ATOMS {
                    // Every row looked at, without a test per atom of x: a loop over x's ones
                    // ends at a different length each time, a mispredicted branch.
                    let mut clash = 0u64;
                    for (p, &row) in mutex.iter().enumerate() {
                        clash |= row & x & 0u64.wrapping_sub(x >> p & 1);
                    }
                    return clash == 0;
                }
                let mut y = x;
                while y != 0 {
                    if mutex[y.trailing_zeros() as usize] & x != 0 {
                        return false;
                    }
                    y &= y - 1;
                }
                true
            }
            Possible::Any(p) => p.pos_possible(pos),
        }
    }
}

/// Whether two conditions are equal: word by word, not through `memcmp` (a call costs more
/// than comparing the two or four words of a small task's conditions).
#[inline]
pub(crate) fn same(a: &[u64], b: &[u64]) -> bool {
    match (a, b) {
        ([a0, a1], [b0, b1]) => a0 == b0 && a1 == b1,
        _ => a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x == y),
    }
}

/// Appends `words` to `v`: one by one for a small condition, where a `memcpy` call costs more.
#[inline]
pub(crate) fn copy_words(v: &mut Vec<u64>, words: &[u64]) {
    if let &[a, b] = words {
        v.reserve(2);
        v.push(a);
        v.push(b);
    } else {
        v.extend_from_slice(words);
    }
}

#[inline]
pub(crate) fn holds(cond: &[u64], state: &[u64], w: usize) -> bool {
    (0..w).all(|k| cond[k] & !state[k] == 0 && cond[w + k] & state[k] == 0)
}
