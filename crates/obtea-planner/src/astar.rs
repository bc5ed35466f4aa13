//! Forward A* over a projection's states with LM-cut: the optimal cost C* from the start and
//! one plan with that cost, for the sub-goals whose backward expansion grows too large (see
//! the "switch to forward" part of `search.rs`).
//!
//! States are the projection's atom words, stored flat in one arena and indexed by a hash
//! table over slices, like the backward search's conditions. LM-cut is admissible but not
//! consistent, so a state reached again more cheaply is re-opened (a new node; the stale
//! queue entry is skipped when popped); the goal test is made when a state is popped. With an
//! admissible estimate that makes the first goal state popped an optimal one. Actions are
//! found by a successor index: each action is filed under one of its positive preconditions
//! (or in a list of always-candidates), so a state only tests actions one of whose
//! preconditions it holds. A new state's estimate is either a fresh LM-cut or the incremental
//! one from its parent (the expanded state's landmarks computed once at expansion, each
//! successor keeping those its action is not in: `lmcut.rs`); [`EstimateMode`] picks the one
//! that costs less LM-cut work per successor on this task, from short alternating samples.
//! Path costs add saturating and a sum at `u64::MAX` ends the search
//! with `Overflow`.

use crate::budget::{Budget, Charge};
use crate::context::{ones, Projection};
use crate::hashing::hash_words;
use crate::lmcut::LmCut;
use crate::Limit;
use hashbrown::HashTable;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

pub(crate) enum ForwardSearch {
    /// The optimal cost and a plan with it (projection action indices, in execution order).
    Found {
        cost: u64,
        plan: Vec<u32>,
    },
    Unreachable,
    LimitReached(Limit),
    Stopped,
    Overflow,
}

pub(crate) struct ForwardStats {
    pub outcome: ForwardSearch,
    pub expanded: usize,
    pub generated: usize,
    pub peak_bytes: usize,
}

/// A* from `proj.start` to a state satisfying `goal` (projection words: positive, then
/// negative). `max_expanded` bounds the expansions of this search.
pub(crate) fn forward_astar(
    proj: &Projection,
    goal: &[u64],
    max_expanded: Option<usize>,
    budget: &Budget,
    charge: &mut Charge<'_>,
    charged_before: usize,
) -> ForwardStats {
    let w = proj.words;
    let (goal_pos, goal_neg) = goal.split_at(w);
    let mut lmcut = LmCut::new(&proj.actions, proj.atoms.len(), goal_pos);
    // Successor index: each action under its first positive precondition.
    let mut by_pre: Vec<Vec<u32>> = vec![Vec::new(); proj.atoms.len()];
    let mut always: Vec<u32> = Vec::new();
    for (i, a) in proj.actions.iter().enumerate() {
        match ones(&a.pre_pos).next() {
            Some(p) => by_pre[p].push(i as u32),
            None => always.push(i as u32),
        }
    }
    let mut states: Vec<u64> = Vec::new();
    let mut g: Vec<u64> = Vec::new();
    let mut hval: Vec<u64> = Vec::new();
    let mut parent: Vec<u32> = Vec::new();
    let mut action: Vec<u32> = Vec::new();
    let mut table: HashTable<u32> = HashTable::new();
    let mut queue: BinaryHeap<Reverse<(u64, u64, u32)>> = BinaryHeap::new();
    let state = |_: &Vec<u64>, i: u32| -> std::ops::Range<usize> {
        let s = i as usize * w;
        s..s + w
    };
    let stats = |outcome, expanded, states: &Vec<u64>, peak: usize| ForwardStats {
        outcome,
        expanded,
        generated: states.len() / w,
        peak_bytes: peak,
    };
    let Some(h0) = lmcut.estimate(&proj.start) else {
        return stats(ForwardSearch::Unreachable, 0, &states, lmcut.bytes());
    };
    states.extend_from_slice(&proj.start);
    g.push(0);
    hval.push(h0);
    parent.push(u32::MAX);
    action.push(u32::MAX);
    table.insert_unique(hash_words(&proj.start), 0, |&i| {
        hash_words(&states[state(&states, i)])
    });
    queue.push(Reverse((h0, h0, 0)));
    let mut expanded = 0usize;
    let mut peak = 0usize;
    let mut cur = vec![0u64; w];
    let mut next = vec![0u64; w];
    let mut seen = vec![0u32; proj.actions.len()];
    let mut stamp = 0u32;
    let mut mode = EstimateMode::default();
    while let Some(Reverse((_, _, id))) = queue.pop() {
        cur.copy_from_slice(&states[state(&states, id)]);
        let best = *table
            .find(hash_words(&cur), |&j| states[state(&states, j)] == cur[..])
            .expect("queued states are in the table");
        if best != id {
            continue; // reached again more cheaply later
        }
        let cost = g[id as usize];
        let holds = (0..w).all(|k| goal_pos[k] & !cur[k] == 0 && goal_neg[k] & cur[k] == 0);
        if holds {
            let mut plan = Vec::new();
            let mut at = id;
            while parent[at as usize] != u32::MAX {
                plan.push(action[at as usize]);
                at = parent[at as usize];
            }
            plan.reverse();
            return stats(ForwardSearch::Found { cost, plan }, expanded, &states, peak);
        }
        expanded += 1;
        if max_expanded.is_some_and(|m| expanded >= m) {
            return stats(
                ForwardSearch::LimitReached(Limit::Expanded),
                expanded,
                &states,
                peak,
            );
        }
        if expanded % 64 == 1 {
            let bytes = states.capacity() * 8
                + (g.capacity() + hval.capacity()) * 8
                + (parent.capacity() + action.capacity()) * 4
                + table.capacity() * 4
                + queue.capacity() * 24
                + lmcut.bytes();
            peak = peak.max(bytes);
            charge.set(charged_before + bytes);
            if budget.stopped() {
                return stats(ForwardSearch::Stopped, expanded, &states, peak);
            }
            if let Some(limit) = budget.exceeded() {
                budget.stop();
                return stats(ForwardSearch::LimitReached(limit), expanded, &states, peak);
            }
        }
        let incremental = mode.at(expanded);
        let work_before = lmcut.work;
        let mut estimated = 0u64;
        if incremental {
            // The parent's landmarks, for the successors' incremental estimates.
            lmcut.estimate_parent(&cur);
        }
        stamp += 1;
        let candidates = ones(&cur)
            .flat_map(|p| by_pre[p].iter())
            .chain(always.iter());
        for &a in candidates {
            if seen[a as usize] == stamp {
                continue;
            }
            seen[a as usize] = stamp;
            let act = &proj.actions[a as usize];
            let applicable =
                (0..w).all(|k| act.pre_pos[k] & !cur[k] == 0 && act.pre_neg[k] & cur[k] == 0);
            if !applicable {
                continue;
            }
            for k in 0..w {
                next[k] = (cur[k] & !act.del[k]) | act.add[k];
            }
            let c2 = cost.saturating_add(act.cost);
            if c2 == u64::MAX {
                return stats(ForwardSearch::Overflow, expanded, &states, peak);
            }
            let hk = hash_words(&next);
            let existing = table
                .find(hk, |&j| states[state(&states, j)] == next[..])
                .copied();
            let h = match existing {
                Some(j) if g[j as usize] <= c2 => continue,
                Some(j) => hval[j as usize],
                None => {
                    estimated += 1;
                    let estimate = if incremental {
                        lmcut.estimate_child(&next, a)
                    } else {
                        lmcut.estimate(&next)
                    };
                    match estimate {
                        Some(h) => h,
                        None => {
                            // A dead end: remembered at cost 0 so it is never estimated again.
                            let nid = (states.len() / w) as u32;
                            states.extend_from_slice(&next);
                            g.push(0);
                            hval.push(u64::MAX);
                            parent.push(u32::MAX);
                            action.push(u32::MAX);
                            table.insert_unique(hk, nid, |&i| {
                                hash_words(&states[state(&states, i)])
                            });
                            continue;
                        }
                    }
                }
            };
            let nid = (states.len() / w) as u32;
            states.extend_from_slice(&next);
            g.push(c2);
            hval.push(h);
            parent.push(id);
            action.push(a);
            match table.find_mut(hk, |&j| states[state(&states, j)] == next[..]) {
                Some(slot) => *slot = nid,
                None => {
                    table.insert_unique(hk, nid, |&i| hash_words(&states[state(&states, i)]));
                }
            }
            queue.push(Reverse((c2.saturating_add(h), h, nid)));
        }
        mode.record(incremental, lmcut.work - work_before, estimated);
    }
    stats(ForwardSearch::Unreachable, expanded, &states, peak)
}

/// Expansions of each sampling window, and how often a window starts.
const SAMPLE: usize = 128;
const PERIOD: usize = 8192;

/// Fresh or incremental successor estimates, chosen by what they cost here: the incremental
/// one pays a full LM-cut of the expanded state and saves rounds on each successor, which wins
/// where states have many successors that keep many landmarks (depots, satellite) and loses
/// where LM-cut is cheap and successors few (gripper). The first `SAMPLE` expansions of every
/// `PERIOD` alternate the two and count LM-cut's work (list entries walked) per successor
/// estimated; the cheaper one, the incremental one on a tie (its values are often higher),
/// holds until the next window. Both are admissible, so the choice never changes the optimum.
struct EstimateMode {
    incremental: bool,
    /// Work and successors estimated in the current window: fresh, incremental.
    work: [u64; 2],
    estimated: [u64; 2],
}

impl Default for EstimateMode {
    fn default() -> Self {
        EstimateMode {
            incremental: true,
            work: [0; 2],
            estimated: [0; 2],
        }
    }
}

impl EstimateMode {
    /// Whether expansion number `expanded` (from 1) estimates incrementally.
    fn at(&mut self, expanded: usize) -> bool {
        let k = (expanded - 1) % PERIOD;
        if k == 0 {
            (self.work, self.estimated) = ([0; 2], [0; 2]);
        }
        if k < SAMPLE {
            return k % 2 == 1;
        }
        if k == SAMPLE {
            let [wf, wi] = self.work;
            let [ef, ei] = self.estimated;
            if ef > 0 && ei > 0 {
                // wi / ei <= wf / ef, in integers.
                self.incremental =
                    u128::from(wi) * u128::from(ef) <= u128::from(wf) * u128::from(ei);
            }
        }
        self.incremental
    }

    fn record(&mut self, incremental: bool, work: u64, estimated: u64) {
        let i = usize::from(incremental);
        self.work[i] += work;
        self.estimated[i] += estimated;
    }
}
