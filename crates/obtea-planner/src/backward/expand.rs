//! The backward expansion's loop: pop the cheapest unexpanded condition, skip it if a cheaper
//! copy or an expanded subset covers it, stop if it holds in the start state, else regress it
//! through every action that achieves part of it and queue the new conditions.

use super::arena::{copy_words, holds, same, Buffers, Nodes, Possible, INITIAL_NODES, SCAN_NODES};
use super::{Ended, SearchOutcome, FORWARD_SWITCH_WORK};
use crate::analysis::reach::FastAction;
use crate::bits::for_ones;
use crate::budget::{Charge, Halt};
use crate::context::Projection;
use crate::hashing::hash_words;
use crate::types::{Algorithm, Limit, PlannerConfig};
use hashbrown::HashTable;

/// What the loop needs besides its buffers.
pub(super) struct Expansion<'a> {
    pub ctx: &'a Projection,
    pub cfg: &'a PlannerConfig,
    /// Backward expansions after which the forward search takes over (not for BT Expansion).
    pub forward_after: usize,
    /// Bytes of the projection charged to this search.
    pub proj_bytes: usize,
}

/// How the loop ended, and the peak bytes it measured on the way.
pub(super) struct Expanded {
    pub ended: Ended,
    pub peak: usize,
}

impl Expanded {
    fn new(ended: Ended, peak: usize) -> Self {
        Expanded { ended, peak }
    }
}

impl Expansion<'_> {
    /// Runs the loop from the goal (node 0, already pushed), with every buffer in `kit`.
    pub(super) fn run(&self, kit: &mut Buffers, charge: &mut Charge) -> Expanded {
        let (ctx, cfg) = (self.ctx, self.cfg);
        let Buffers {
            nodes,
            dom,
            table,
            queue,
            expanded,
            seen,
            candidates,
            scratch,
            current,
            ..
        } = kit;
        let w = ctx.words;
        let astar = cfg.algorithm == Algorithm::ObteaAstar;
        let fifo = cfg.algorithm == Algorithm::BtExpansion;
        // The cheapest known copy of each condition is its latest node (a copy is only added
        // when cheaper). Up to `SCAN_NODES` nodes a scan of the arena finds it; past that, a
        // hash table.
        let mut scanning = true;
        // (priority, insertion order): ties pop first-in-first-out, so runs are deterministic.
        queue.reserve(INITIAL_NODES);
        queue.push((if astar { ctx.h(&nodes.cond(0)[..w]) } else { 0 }, 0));
        expanded.reserve(INITIAL_NODES);
        dom.reset(ctx.atoms.len(), w);
        seen.clear();
        seen.resize(ctx.actions.len(), 0);
        let mut stamp = 0u32;
        scratch.clear();
        scratch.resize(2 * w, 0);
        let possible = Possible::of(ctx);
        let mut few = [0u32; 64];
        let mut peak = 0usize;
        // Candidate actions tried plus dominance candidates visited: the backward search's
        // effort.
        let mut work = 0u64;
        let aborted = |outcome| Expanded::new(Ended::Aborted(outcome), 0);
        loop {
            let Some((_, id)) = queue.pop() else {
                return Expanded::new(Ended::Exhausted, peak);
            };
            let cost = nodes.cost[id as usize];
            if !fifo && !is_cheapest_copy(nodes, table, scanning, id) {
                continue; // a cheaper copy was queued later
            }
            // Every state it covers is covered earlier in the tree (at no higher cost).
            let bound = if fifo { u64::MAX } else { cost };
            if dom.dominated(nodes.cond(id), &nodes.conds, &nodes.cost, bound, &mut work) {
                continue;
            }
            expanded.push(id);
            // A copy, since `nodes` grows below; the buffer is reused, so no allocation here.
            current.clear();
            copy_words(current, nodes.cond(id));
            let cond = current.as_slice();
            dom.insert(id, cond, cost);
            if holds(cond, &ctx.start, w) {
                return Expanded::new(Ended::Start(id), peak);
            }
            if !fifo && (expanded.len() >= self.forward_after || work >= FORWARD_SWITCH_WORK) {
                return Expanded::new(Ended::Forward, peak);
            }
            if cfg.max_expanded.is_some_and(|m| expanded.len() >= m) {
                return aborted(SearchOutcome::LimitReached(Limit::Expanded));
            }
            if expanded.len() % 64 == 1 {
                let bytes = nodes.bytes()
                    + dom.bytes()
                    + table.capacity() * 4
                    + queue.capacity() * 16
                    + self.proj_bytes;
                peak = peak.max(bytes);
                match charge.set_and_check(bytes) {
                    None => {}
                    Some(Halt::Stopped) => return aborted(SearchOutcome::Stopped),
                    Some(Halt::Limit(l)) => return aborted(SearchOutcome::LimitReached(l)),
                }
            }
            stamp += 1;
            let (pos, neg) = cond.split_at(w);
            let list = achievers(ctx, pos, neg, &mut few, candidates, seen, stamp, &mut work);
            for &a in list {
                let act = &ctx.actions[a as usize];
                let Some(consistent) = regress_into(act, pos, neg, scratch) else {
                    continue;
                };
                if !consistent || !possible.test(&scratch[..w]) {
                    continue;
                }
                let c2_cost = cost.saturating_add(act.cost);
                if c2_cost == u64::MAX {
                    return aborted(SearchOutcome::CostOverflow);
                }
                let bound = if fifo { u64::MAX } else { c2_cost };
                if dom.dominated(scratch, &nodes.conds, &nodes.cost, bound, &mut work) {
                    continue;
                }
                let h2 = if scanning { 0 } else { hash_words(scratch) };
                let existing = if scanning {
                    nodes.latest(scratch)
                } else {
                    table
                        .find(h2, |&j| same(nodes.cond(j), &scratch[..]))
                        .copied()
                };
                if let Some(j) = existing {
                    if fifo || nodes.cost[j as usize] <= c2_cost {
                        continue;
                    }
                }
                let nid = nodes.push(scratch, c2_cost, id, a);
                if scanning {
                    if nodes.len() > SCAN_NODES {
                        scanning = false;
                        index_all(nodes, table);
                    }
                } else {
                    match existing {
                        Some(j) => {
                            let slot = table.find_mut(h2, |&k| k == j).expect("found above");
                            *slot = nid;
                        }
                        None => {
                            table.insert_unique(h2, nid, |&i| hash_words(nodes.cond(i)));
                        }
                    }
                }
                let prio = if fifo {
                    0
                } else if astar {
                    c2_cost.saturating_add(ctx.h(&scratch[..w]))
                } else {
                    c2_cost
                };
                queue.push((prio, nid));
            }
        }
    }
}

/// Whether node `id` is the cheapest known copy of its condition (its latest one).
#[inline]
fn is_cheapest_copy(nodes: &Nodes, table: &HashTable<u32>, scanning: bool, id: u32) -> bool {
    let best = if scanning {
        nodes
            .latest(nodes.cond(id))
            .expect("a queued condition is its own copy")
    } else {
        let h = hash_words(nodes.cond(id));
        *table
            .find(h, |&j| j == id || same(nodes.cond(j), nodes.cond(id)))
            .expect("queued conditions are in the table")
    };
    best == id
}

/// Too many nodes to scan: indexes every node, each condition by its latest copy.
fn index_all(nodes: &Nodes, table: &mut HashTable<u32>) {
    table.reserve(2 * nodes.len(), |&i| hash_words(nodes.cond(i)));
    for i in 0..nodes.len() as u32 {
        let h = hash_words(nodes.cond(i));
        match table.find_mut(h, |&k| same(nodes.cond(k), nodes.cond(i))) {
            Some(slot) => *slot = i,
            None => {
                table.insert_unique(h, i, |&k| hash_words(nodes.cond(k)));
            }
        }
    }
}

/// The actions that add a required atom (of `pos`) or delete a forbidden one (of `neg`), each
/// once, in the order first met (atoms true ascending, then atoms false); every one met counts
/// as `work`. With one word of actions per atom (≤ 64 actions) the list is built in `few`, on
/// the stack; else in `candidates`, with `seen` (stamped `stamp`) dropping repeats.
#[allow(clippy::too_many_arguments)] // the loop's buffers, borrowed apart
#[inline]
fn achievers<'b>(
    ctx: &Projection,
    pos: &[u64],
    neg: &[u64],
    few: &'b mut [u32; 64],
    candidates: &'b mut Vec<u32>,
    seen: &mut [u32],
    stamp: u32,
    work: &mut u64,
) -> &'b [u32] {
    match (ctx.adders.masks(), ctx.deleters.masks()) {
        (Some(adds), Some(dels)) => {
            let (mut met, mut len) = (0u64, 0usize); // the actions already met
            for (bits, masks) in [(pos, adds), (neg, dels)] {
                for_ones(bits, |p| {
                    let m = masks[p];
                    *work += u64::from(m.count_ones());
                    let mut new = m & !met;
                    met |= new;
                    while new != 0 {
                        few[len & 63] = new.trailing_zeros();
                        len += 1;
                        new &= new - 1;
                    }
                });
            }
            &few[..len]
        }
        _ => {
            candidates.clear();
            for (bits, by) in [(pos, &ctx.adders), (neg, &ctx.deleters)] {
                for_ones(bits, |p| {
                    let list = by.list(p);
                    *work += list.len() as u64;
                    for &a in list {
                        if seen[a as usize] != stamp {
                            seen[a as usize] = stamp;
                            candidates.push(a);
                        }
                    }
                });
            }
            candidates
        }
    }
}

/// Regresses the condition (`pos`, `neg`) through `act` into `scratch`:
/// `c' = pre(a) ∪ (c \ effects(a))`. `None` when the action contradicts the condition
/// (deletes a required atom or adds a forbidden one); else whether `c'` is consistent.
#[inline]
fn regress_into(act: &FastAction, pos: &[u64], neg: &[u64], scratch: &mut [u64]) -> Option<bool> {
    let w = pos.len();
    // Each set looked up once (a small vector checks where it lives on every index).
    let (add, del) = (act.add.as_slice(), act.del.as_slice());
    let (pre_pos, pre_neg) = (act.pre_pos.as_slice(), act.pre_neg.as_slice());
    if let (&[p], &[n]) = (pos, neg) {
        // One word: the same tests on scalars.
        if del[0] & p != 0 || add[0] & n != 0 {
            return None;
        }
        let p2 = (p & !add[0]) | pre_pos[0];
        let n2 = (n & !del[0]) | pre_neg[0];
        scratch[0] = p2;
        scratch[1] = n2;
        return Some(p2 & n2 == 0);
    }
    if (0..w).any(|k| del[k] & pos[k] != 0 || add[k] & neg[k] != 0) {
        return None;
    }
    let mut bad = false;
    for k in 0..w {
        let p2 = (pos[k] & !add[k]) | pre_pos[k];
        let n2 = (neg[k] & !del[k]) | pre_neg[k];
        bad |= p2 & n2 != 0;
        scratch[k] = p2;
        scratch[w + k] = n2;
    }
    Some(!bad)
}
