//! Forward A* over a projection's states with LM-cut: the optimal cost C* from the start and
//! one plan with that cost, for the sub-goals whose backward expansion grows too large (see
//! the "switch to forward" part of `backward/mod.rs`).
//!
//! States are packed (`packing.rs`: one field per group of mutually exclusive atoms), stored
//! once each, flat in one arena of words, and referred to by u32 ids; a hash table of ids
//! over their words finds a state again, and the queue holds node ids only
//! ([`StateRegistry`]). LM-cut is admissible but not consistent, so a state reached again
//! more cheaply is re-opened (a new node on the same state id; the stale queue entry is
//! skipped when popped: it is not the state's best node); the goal test is made when a state
//! is popped. With an
//! admissible estimate that makes the first goal state popped an optimal one. Actions are
//! found by a successor index: each action is filed under one of its positive preconditions
//! (or in a list of always-candidates), so a state only tests actions one of whose
//! preconditions it holds. A state's LM-cut is computed when it is first popped, not when it
//! is generated (see [`forward_astar`]), incrementally from its parent's landmarks
//! (`analysis/lmcut.rs`) while those are kept (`landmarks.rs`); [`FreshRule`] decides per task whether
//! an expanded state also gets a fresh LM-cut.
//! Path costs add saturating and a sum at `u64::MAX` ends the search
//! with `Overflow`.

use super::landmarks::{LandmarkStore, NO_ENTRY};
use super::packing::Packing;
use crate::analysis::lmcut::{Landmarks, LmCut};
use crate::bits::ones;
use crate::budget::{Charge, Halt};
use crate::context::Projection;
use crate::hashing::hash_words;
use crate::types::Limit;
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
    /// Distinct states stored, and the bytes of one packed state; read by the tests.
    #[cfg_attr(not(test), allow(dead_code))]
    pub states: usize,
    #[cfg_attr(not(test), allow(dead_code))]
    pub state_bytes: usize,
    /// LM-cut estimates computed (the start's included); read by the tests.
    #[cfg_attr(not(test), allow(dead_code))]
    pub evaluated: usize,
}

/// At most this many bytes of landmarks are kept for the successors' incremental estimates.
const LANDMARK_BYTES: usize = 64 << 20;

/// A node's h is only a bound from its parent.
const BOUND: u8 = 0;
/// Its LM-cut was computed from its parent's landmarks (or fresh, if those were gone).
const CHAINED: u8 = 1;
/// A fresh LM-cut of it was computed too (or instead), so no other is worth computing.
const FRESH: u8 = 2;

/// What follows a popped node's estimate.
enum Next {
    /// A dead end.
    Drop,
    /// Its f rose: queued again with this (f, h).
    Requeue((u64, u64)),
    /// Its f stands.
    Expand,
}

/// The states met, each stored once: packed words in one arena, found again by a hash table
/// of state ids, with the node that reached it most cheaply.
struct StateRegistry {
    /// Words of a packed state.
    words: usize,
    packed: Vec<u64>,
    /// Per state id: its best node.
    best: Vec<u32>,
    table: HashTable<u32>,
}

impl StateRegistry {
    fn new(words: usize) -> Self {
        StateRegistry {
            words,
            packed: Vec::new(),
            best: Vec::new(),
            table: HashTable::new(),
        }
    }

    fn get(&self, id: u32) -> &[u64] {
        let s = id as usize * self.words;
        &self.packed[s..s + self.words]
    }

    /// The id of the state `packed` if stored, else stores it (best node: `node`) and gives
    /// its new id as `Err`.
    fn find_or_insert(&mut self, packed: &[u64], node: u32) -> Result<u32, u32> {
        let (w, arena) = (self.words, &self.packed);
        let words = |i: u32| &arena[i as usize * w..i as usize * w + w];
        let hk = hash_words(packed);
        if let Some(&id) = self.table.find(hk, |&i| words(i) == packed) {
            return Ok(id);
        }
        let id = self.best.len() as u32;
        self.table.insert_unique(hk, id, |&i| hash_words(words(i)));
        self.packed.extend_from_slice(packed);
        self.best.push(node);
        Err(id)
    }

    fn len(&self) -> usize {
        self.best.len()
    }

    fn bytes(&self) -> usize {
        self.packed.capacity() * 8 + self.best.capacity() * 4 + self.table.capacity() * 5
    }
}

/// The per-node arrays (index: node id; a state reached again more cheaply is a new node on
/// the same state).
#[derive(Default)]
struct Nodes {
    /// The state's id in the [`StateRegistry`].
    state: Vec<u32>,
    g: Vec<u64>,
    /// The estimate once evaluated, else an admissible bound from the parent.
    h: Vec<u64>,
    /// What is known of the state: [`BOUND`], [`CHAINED`] or [`FRESH`].
    known: Vec<u8>,
    /// The state's landmarks in the store ([`NO_ENTRY`]: none).
    lms: Vec<u32>,
    parent: Vec<u32>,
    action: Vec<u32>,
}

impl Nodes {
    fn push(&mut self, state: u32, g: u64, h: u64, known: u8, lms: u32, from: (u32, u32)) -> u32 {
        let id = self.g.len() as u32;
        self.state.push(state);
        self.g.push(g);
        self.h.push(h);
        self.known.push(known);
        self.lms.push(lms);
        self.parent.push(from.0);
        self.action.push(from.1);
        id
    }

    fn len(&self) -> usize {
        self.g.len()
    }

    /// Records the estimate `h` of node `i`, popped with key `f` (the bound it had is kept if
    /// higher), and says what comes next. A dead end (`None`) gets cost 0, so that no path to
    /// it is queued again.
    fn estimated(&mut self, i: usize, h: Option<u64>, f: u64) -> Next {
        let Some(h) = h else {
            (self.g[i], self.h[i]) = (0, u64::MAX);
            return Next::Drop;
        };
        let h = self.h[i].max(h);
        self.h[i] = h;
        let f2 = self.g[i].saturating_add(h);
        if f2 > f {
            Next::Requeue((f2, h))
        } else {
            Next::Expand
        }
    }

    /// The estimate of popped state `i` (f-value `f`, words `cur`) where it has only a bound,
    /// from its parent's landmarks while those are kept; then a fresh LM-cut where the
    /// [`FreshRule`] says one for an expanded state is worth its cost. Counts the evaluations.
    #[allow(clippy::too_many_arguments)] // the search's state, borrowed apart
    fn evaluate(
        &mut self,
        i: usize,
        f: u64,
        cur: &[u64],
        lmcut: &mut LmCut,
        store: &mut LandmarkStore,
        rule: &mut FreshRule,
        evaluated: &mut usize,
    ) -> Next {
        let mut step = Next::Expand;
        if self.known[i] == BOUND {
            // First popped: its estimate, from its parent's landmarks while those are kept.
            let from = store
                .get(self.lms[self.parent[i] as usize])
                .map(|lms| (lms, self.action[i]));
            self.known[i] = if from.is_some() { CHAINED } else { FRESH };
            *evaluated += 1;
            let h = lmcut.evaluate(cur, from);
            if h.is_some() {
                // Kept even if it is queued again: a state whose f rose is often expanded later.
                self.lms[i] = store.put(lmcut.landmarks());
            }
            step = self.estimated(i, h, f);
        }
        // Its successors start from its landmarks, and from a fresh LM-cut's where that is
        // higher, when the rule says computing one for an expanded state is worth its cost.
        if matches!(step, Next::Expand) && self.known[i] == CHAINED && rule.wanted() {
            self.known[i] = FRESH;
            *evaluated += 1;
            let kept = store.get(self.lms[i]).map_or(self.h[i], |l| l.total());
            let h = lmcut.evaluate(cur, None);
            if let Some(h) = h {
                rule.record(h > kept);
                // On a tie the chained landmarks stay while the rule is sampling from chains
                // (handed down, they often grow stronger), the fresh ones once it is on.
                if h > kept || (h == kept && rule.on) {
                    self.lms[i] = store.put(lmcut.landmarks());
                }
            }
            step = self.estimated(i, h, f);
        }
        step
    }

    /// The actions from the start state to state `id`.
    fn plan_to(&self, id: u32) -> Vec<u32> {
        let mut plan = Vec::new();
        let mut at = id;
        while self.parent[at as usize] != u32::MAX {
            plan.push(self.action[at as usize]);
            at = self.parent[at as usize];
        }
        plan.reverse();
        plan
    }

    fn bytes(&self) -> usize {
        self.state.capacity() * 4
            + (self.g.capacity() + self.h.capacity()) * 8
            + self.known.capacity()
            + (self.lms.capacity() + self.parent.capacity() + self.action.capacity()) * 4
    }
}

/// Adds each landmark's cost to `in_cuts` of the actions in it; gives the landmarks' total.
fn add_cut_costs(lms: Landmarks<'_>, in_cuts: &mut [u64]) -> u64 {
    for (ops, c) in lms.iter() {
        for &o in ops {
            in_cuts[o as usize] += c;
        }
    }
    lms.total()
}

/// Successor index: each action under its first positive precondition, and the actions with
/// none.
fn successor_index(proj: &Projection) -> (Vec<Vec<u32>>, Vec<u32>) {
    let mut by_pre: Vec<Vec<u32>> = vec![Vec::new(); proj.atoms.len()];
    let mut always: Vec<u32> = Vec::new();
    for (i, a) in proj.actions.iter().enumerate() {
        match ones(&a.pre_pos).next() {
            Some(p) => by_pre[p].push(i as u32),
            None => always.push(i as u32),
        }
    }
    (by_pre, always)
}

/// A* from `proj.start` to a state satisfying `goal` (projection words: positive, then
/// negative). `max_expanded` bounds the expansions of this search.
///
/// Evaluation is deferred: a successor is queued with an admissible bound instead of its
/// LM-cut, which is computed when it is popped, and if that raises its f it is queued again.
/// On the instances with few expansions and many successors most successors are never popped,
/// and a state evaluated late starts from its parent's landmarks (incremental LM-cut, chained
/// from state to state), so unless [`FreshRule`] says otherwise no state's LM-cut is computed
/// twice (the eager search computed the expanded state's again to have its landmarks). The
/// bound of a successor `s'` of `s` by `a`: the cost of the landmarks of `s` without `a` (still
/// landmarks of `s'`, with a cost partitioning), and h(s) − c(a) (h*(s') ≥ h*(s) − c(a)),
/// whichever is larger.
pub(crate) fn forward_astar(
    proj: &Projection,
    goal: &[u64],
    max_expanded: Option<usize>,
    charge: &mut Charge<'_>,
    charged_before: usize,
) -> ForwardStats {
    let packing = Packing::new(proj);
    match search(proj, &packing, goal, max_expanded, charge, charged_before) {
        Some(stats) => stats,
        // A state broke a mutex group (never, while h² is sound): one bit an atom instead.
        None => {
            let identity = Packing::identity(proj.atoms.len());
            search(proj, &identity, goal, max_expanded, charge, charged_before)
                .unwrap_or_else(unreachable_without_groups)
        }
    }
}

/// The identity packing has no group of two atoms, so it never refuses a state.
fn unreachable_without_groups() -> ForwardStats {
    ForwardStats {
        outcome: ForwardSearch::Unreachable,
        expanded: 0,
        generated: 0,
        peak_bytes: 0,
        states: 0,
        state_bytes: 0,
        evaluated: 0,
    }
}

/// [`forward_astar`] with states packed by `packing`; `None` if a state does not fit it.
///
/// One piece (about 170 lines), and why: the loop's state — node arrays, registry, queue,
/// landmark store, per-action cut costs, stamps — is borrowed mutably by popping, evaluating
/// and generating alike; the evaluation, the plan, the index and the budget check are
/// functions, and splitting the successor loop off would pass ten of those borrows to it.
fn search(
    proj: &Projection,
    packing: &Packing,
    goal: &[u64],
    max_expanded: Option<usize>,
    charge: &mut Charge<'_>,
    charged_before: usize,
) -> Option<ForwardStats> {
    let w = proj.words;
    let (goal_pos, goal_neg) = goal.split_at(w);
    let mut lmcut = LmCut::new(&proj.actions, proj.atoms.len(), goal_pos, goal_neg);
    let mut store = LandmarkStore::new(LANDMARK_BYTES);
    let (by_pre, always) = successor_index(proj);
    let mut nodes = Nodes::default();
    let mut states = StateRegistry::new(packing.words);
    // (f, h, id): ties on f pop the lower h first, then the older node.
    let mut queue: BinaryHeap<Reverse<(u64, u64, u32)>> = BinaryHeap::new();
    let mut evaluated = 1usize;
    let state_bytes = packing.words * 8;
    let stats = |outcome, expanded, nodes: &Nodes, states: &StateRegistry, peak, evaluated| {
        Some(ForwardStats {
            outcome,
            expanded,
            generated: nodes.len(),
            peak_bytes: peak,
            states: states.len(),
            state_bytes,
            evaluated,
        })
    };
    let Some(h0) = lmcut.evaluate(&proj.start, None) else {
        let peak = lmcut.bytes();
        return stats(ForwardSearch::Unreachable, 0, &nodes, &states, peak, 1);
    };
    let lms0 = store.put(lmcut.landmarks());
    let mut packed = vec![0u64; packing.words];
    if !packing.pack(&proj.start, &mut packed) {
        return None;
    }
    let _ = states.find_or_insert(&packed, 0);
    nodes.push(0, 0, h0, FRESH, lms0, (u32::MAX, u32::MAX));
    queue.push(Reverse((h0, h0, 0)));
    let mut expanded = 0usize;
    let mut popped = 0usize;
    let mut peak = 0usize;
    let mut cur = vec![0u64; w];
    let mut next = vec![0u64; w];
    let mut seen = vec![0u32; proj.actions.len()];
    // Per action, the cost the expanded state's landmarks that hold it took (0 between uses).
    let mut in_cuts = vec![0u64; proj.actions.len() + 1];
    let mut stamp = 0u32;
    let mut rule = FreshRule::default();
    while let Some(Reverse((f, _, id))) = queue.pop() {
        let sid = nodes.state[id as usize];
        if states.best[sid as usize] != id {
            continue; // reached again more cheaply later
        }
        packing.unpack(states.get(sid), &mut cur);
        popped += 1;
        if popped % 64 == 1 {
            let bytes = nodes.bytes()
                + states.bytes()
                + queue.capacity() * 24
                + lmcut.bytes()
                + store.bytes()
                + packing.bytes()
                + in_cuts.len() * 8;
            peak = peak.max(bytes);
            if let Some(halt) = charge.set_and_check(charged_before + bytes) {
                let outcome = match halt {
                    Halt::Stopped => ForwardSearch::Stopped,
                    Halt::Limit(l) => ForwardSearch::LimitReached(l),
                };
                return stats(outcome, expanded, &nodes, &states, peak, evaluated);
            }
        }
        let cost = nodes.g[id as usize];
        // A goal state needs no estimate: its bound is at most h* = 0, so f = g is the least.
        let holds = (0..w).all(|k| goal_pos[k] & !cur[k] == 0 && goal_neg[k] & cur[k] == 0);
        if holds {
            let plan = nodes.plan_to(id);
            let outcome = ForwardSearch::Found { cost, plan };
            return stats(outcome, expanded, &nodes, &states, peak, evaluated);
        }
        let i = id as usize;
        let step = nodes.evaluate(
            i,
            f,
            &cur,
            &mut lmcut,
            &mut store,
            &mut rule,
            &mut evaluated,
        );
        match step {
            Next::Expand => {}
            Next::Drop => continue,
            Next::Requeue(key) => {
                queue.push(Reverse((key.0, key.1, id)));
                continue;
            }
        }
        expanded += 1;
        if max_expanded.is_some_and(|m| expanded >= m) {
            let outcome = ForwardSearch::LimitReached(Limit::Expanded);
            return stats(outcome, expanded, &nodes, &states, peak, evaluated);
        }
        let h_here = nodes.h[i];
        // The cost of this state's landmarks without the successor's action, from the sum of
        // all and the part of the ones with it.
        let lms = store.get(nodes.lms[i]);
        let lm_total = lms.map_or(0, |l| add_cut_costs(l, &mut in_cuts));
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
                let outcome = ForwardSearch::Overflow;
                return stats(outcome, expanded, &nodes, &states, peak, evaluated);
            }
            let bound = h_here
                .saturating_sub(act.cost)
                .max(lm_total.saturating_sub(in_cuts[a as usize]));
            if !packing.pack(&next, &mut packed) {
                return None;
            }
            let nid = nodes.len() as u32;
            // A state queued before keeps what is known of it: its estimate, or the larger
            // bound.
            let (sid, h, known, lms) = match states.find_or_insert(&packed, nid) {
                Ok(sid) => {
                    let j = states.best[sid as usize] as usize;
                    if nodes.g[j] <= c2 {
                        continue;
                    }
                    states.best[sid as usize] = nid;
                    (sid, nodes.h[j].max(bound), nodes.known[j], nodes.lms[j])
                }
                Err(sid) => (sid, bound, BOUND, NO_ENTRY),
            };
            nodes.push(sid, c2, h, known, lms, (id, a));
            queue.push(Reverse((c2.saturating_add(h), h, nid)));
        }
        if let Some(l) = lms {
            for &o in l.ops {
                in_cuts[o as usize] = 0;
            }
        }
    }
    let outcome = ForwardSearch::Unreachable;
    stats(outcome, expanded, &nodes, &states, peak, evaluated)
}

/// Expansions before the rule first samples: a small search never pays for the samples.
const WARMUP: u32 = 256;
/// Expansions of each sample, and how often one starts.
const SAMPLE: u32 = 128;
const PERIOD: u32 = 8192;

/// Whether an expanded state whose estimate came from its parent's landmarks gets a fresh
/// LM-cut too (its successors then start from the higher of the two). Chained landmarks are
/// often better than fresh ones (depots p3: 9 164 expansions with chains alone, 32 997 with
/// fresh estimates alone), but on some tasks they fall well behind (satellite p7: 128 553
/// against 35 575 with a fresh LM-cut at each expansion), and the fresh LM-cut costs as much as
/// several incremental ones. So after `WARMUP` expansions, the first `SAMPLE` of every `PERIOD`
/// compute it and count how often it is higher; when it was higher in at least half of them,
/// it is computed at every expansion from then on (with one in four it also turned on where it
/// costs more than it saves: tidybot p02 3.4 → 11.1 s, floortile p3 slower). Once on, samples would compare fresh
/// estimates with chains that start from fresh landmarks, which says little, so it stays on
/// (satellite p7: 113 of the first 128 higher, then about 1 in 6). Both estimates are
/// admissible: the rule only changes how fast the search is, never its result.
#[derive(Default)]
struct FreshRule {
    asked: u32,
    on: bool,
    sampled: u32,
    higher: u32,
}

impl FreshRule {
    fn wanted(&mut self) -> bool {
        if self.on {
            return true;
        }
        self.asked = self.asked.saturating_add(1);
        let Some(k) = self.asked.checked_sub(WARMUP + 1) else {
            return false;
        };
        let phase = k % PERIOD;
        if phase == 0 {
            (self.sampled, self.higher) = (0, 0);
        }
        if phase < SAMPLE {
            return true;
        }
        if phase == SAMPLE {
            self.on = self.sampled > 0 && 2 * self.higher >= self.sampled;
        }
        self.on
    }

    fn record(&mut self, higher: bool) {
        self.sampled += 1;
        self.higher += u32::from(higher);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::budget::Budget;
    use crate::context::PlanningContext;
    use crate::random_tasks::{random_task, Shape};
    use crate::reference::optimal_forward;
    use rand::SeedableRng;

    /// Larger than the switch tests' tasks, with zero-cost actions and deletes, so that
    /// successors are re-opened, evaluated and queued again, and dead ends are met.
    const SHAPE: Shape = Shape {
        actions: 6..30,
        pre: 0..4,
        pre_positive: 0.85,
        add: 1..3,
        del: 0..3,
        init: 0..4,
        goal: 1..5,
        goal_positive: 0.9,
    };

    #[test]
    fn deferred_evaluation_finds_the_exact_optimum_on_random_tasks() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
        let (mut found, mut deferred, mut raised) = (0, 0, 0);
        let (mut evaluated, mut generated) = (0, 0);
        for case in 0..400 {
            let Some((sc, goal)) = random_task(&mut rng, 10, &SHAPE) else {
                continue;
            };
            let ctx = PlanningContext::per_goal(&sc, &sc.initial_state);
            let budget = Budget::new(None, None);
            for sub in goal.subgoals(sc.n_atoms()) {
                let want =
                    optimal_forward(&sc, std::slice::from_ref(&sub), &sc.initial_state, 1 << 20)
                        .optimal_cost();
                let proj = ctx
                    .projection_for(&sc, &sub, false, false, &budget)
                    .expect("no limit")
                    .into_owned();
                let goal_words = proj.project(&sub).expect("the goal's atoms are held");
                let mut charge = Charge::new(&budget);
                let fw = forward_astar(&proj, &goal_words, None, &mut charge, 0);
                match (&fw.outcome, want) {
                    (ForwardSearch::Found { cost, plan }, Some(want)) => {
                        assert_eq!(*cost, want, "case {case}: deferred A* cost");
                        // The plan runs from the start to the goal at that cost.
                        let (w, mut s, mut paid) = (proj.words, proj.start.clone(), 0);
                        for &a in plan {
                            let act = &proj.actions[a as usize];
                            assert!(
                                (0..w)
                                    .all(|k| act.pre_pos[k] & !s[k] == 0
                                        && act.pre_neg[k] & s[k] == 0),
                                "case {case}: inapplicable"
                            );
                            for (k, x) in s.iter_mut().enumerate() {
                                *x = (*x & !act.del[k]) | act.add[k];
                            }
                            paid += act.cost;
                        }
                        let (pos, neg) = goal_words.split_at(w);
                        assert!((0..w).all(|k| pos[k] & !s[k] == 0 && neg[k] & s[k] == 0));
                        assert_eq!(paid, want, "case {case}: the plan's cost");
                        found += 1;
                    }
                    (ForwardSearch::Unreachable, None) => {}
                    (_, want) => panic!("case {case}: deferred A* disagrees with h* {want:?}"),
                }
                evaluated += fw.evaluated;
                generated += fw.generated;
                // Each state stored once, packed into no more words than its bitset.
                assert!(fw.states <= fw.generated && fw.state_bytes <= 8 * proj.words);
                deferred += usize::from(fw.evaluated < fw.generated);
                // Evaluated but never expanded: queued again with a higher f, or a dead end.
                raised += usize::from(fw.evaluated > fw.expanded);
            }
        }
        assert!(found > 150, "only {found} plans");
        assert!(
            deferred > 50 && raised > 20,
            "{deferred} deferred, {raised} raised"
        );
        assert!(
            evaluated < generated,
            "{evaluated} estimates for {generated} states"
        );
    }
}
