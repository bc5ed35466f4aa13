//! The LM-cut heuristic (Helmert & Domshlak, ICAPS 2009) over a projection's actions: an
//! admissible estimate of the cost from a state to the goal's positive atoms, for the forward
//! A* search (`forward/astar.rs`).
//!
//! The relaxation drops deletes, negative preconditions and negative goal literals, each of
//! which only makes the task easier, so the estimate never exceeds the true cost. Each round
//! computes h_max under the current (reduced) costs, picks for every action its costliest
//! precondition (the precondition choice function), finds the cut between the atoms reachable
//! from the state without entering the goal zone and the goal zone itself (atoms that reach the
//! goal through zero-cost edges of the justification graph), adds the cut's cheapest cost to the
//! estimate and subtracts it from every action in the cut, until the goal costs nothing.
//!
//! The justification graph is kept by source ([`Supports`]): per atom, a doubly linked list of
//! the actions whose costliest precondition it is, an action moved in O(1) when its choice
//! changes. The cut's walk follows those lists from the reached atoms, and after the first
//! round h_max is not recomputed from scratch: lowering the cut's costs can only lower h_max
//! values, so a Dijkstra seeded at the cut's effects propagates the decreases (as Fast
//! Downward's implementation does), and an atom whose value dropped re-examines only the
//! actions it supports, not every action it is a precondition of (scanning those was most of
//! an estimate's time: snake's "cell free" atoms are preconditions of hundreds of moves and
//! support few). A cut action's support is re-maximised first, since another cut action may
//! already have lowered its costliest precondition (reading that lowered value alone gave
//! too-low h_max values, which end the loop early: a weaker estimate). The cut exploration,
//! like Fast Downward's, does not walk on through the other effects of an action that enters
//! the goal zone, which keeps cuts small.
//!
//! The values do not depend on the order in which atoms pop or lists are walked: an action's
//! costliest precondition is always the last, in its precondition list, of those with the
//! highest h_max (once an atom's value is final every action it supports is re-maximised), and
//! the zone, the reached atoms and the cut are sets determined by those choices. Atoms pop
//! from a radix heap. For the search's successors there is an incremental form
//! ([`LmCut::evaluate`], Pommerening & Helmert, ICAPS 2013): a state's cuts are kept
//! ([`Landmarks`]), a successor starts from those without the action that reached it, and the
//! rounds only cover the costs they left. All buffers live in [`LmCut`] and are reused from
//! state to state.

use super::radix::RadixHeap;
use super::reach::FastAction;
use crate::bits::IdLists;
use crate::bits::{get, ones};

const NONE: u32 = u32::MAX;
const INF: u64 = u64::MAX;

/// The relaxed task and the reusable buffers of the computation.
pub(crate) struct LmCut {
    /// Atoms of the projection, then one "p is false" fact per atom p some action requires
    /// false or the goal does (`negated`), then `TRUE` (always reached) and `GOAL`.
    n: usize,
    n_atoms: usize,
    /// The atom whose falsity fact `n_atoms + k` is.
    negated: Vec<u32>,
    pre: IdLists,
    add: IdLists,
    cost: Vec<u64>,
    /// Per action, the length of its precondition list (what `unsat` starts from).
    pre_len: Vec<u32>,
    /// Atom → actions with it as a precondition.
    pre_of: IdLists,
    /// The actions of cost 0.
    free: Vec<u32>,
    // Buffers.
    left: Vec<u64>,
    hmax: Vec<u64>,
    unsat: Vec<u32>,
    sup: Supports,
    /// Per fact, the actions adding it that have no cost left (the only ones the goal zone
    /// grows through: walking every achiever of every zone fact was a tenth of an estimate's
    /// time), and the facts whose list is not empty. An action's cost left only falls during
    /// an estimate, so each joins once.
    zero_of: Vec<Vec<u32>>,
    zero_facts: Vec<u32>,
    /// Per fact, in a round's cut computation: [`ZONE`], [`BEFORE`] or 0.
    mark: Vec<u8>,
    heap: RadixHeap<u32>,
    stack: Vec<u32>,
    cut: Vec<u32>,
    /// The state's facts and `TRUE`: where h_max and each round's walk start.
    facts: Vec<u32>,
    /// The last [`LmCut::evaluate`]'s landmarks: the cuts' actions, flat, and per cut (end in
    /// `lm_ops`, cost).
    record: bool,
    lm_ops: Vec<u32>,
    lm_ends: Vec<(u32, u64)>,
}

/// In the goal zone (reaches the goal through zero-cost justification edges).
const ZONE: u8 = 1;
/// Reached from the state without entering the zone.
const BEFORE: u8 = 2;

/// The justification graph by source: each reached action's costliest precondition (`of`,
/// [`NONE`]: not reached) with its h_max when chosen (`cost`: the h_max the action's effects
/// were lowered from, so an action whose support got no cheaper lowers nothing), and, per
/// fact, the actions that chose it, as a doubly linked list through `next` and `prev`
/// (unordered; an action moves between lists in O(1)).
struct Supports {
    of: Vec<u32>,
    cost: Vec<u64>,
    head: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
}

impl Supports {
    fn new(facts: usize, actions: usize) -> Self {
        Supports {
            of: vec![NONE; actions],
            cost: vec![INF; actions],
            head: vec![NONE; facts],
            next: vec![NONE; actions],
            prev: vec![NONE; actions],
        }
    }

    /// No action reached.
    fn clear(&mut self) {
        self.of.fill(NONE);
        self.head.fill(NONE);
    }

    /// Makes `p`, of h_max `c`, the costliest precondition of `a` (reached or not before).
    #[inline(always)]
    fn set(&mut self, a: u32, p: u32, c: u64) {
        self.cost[a as usize] = c;
        let old = self.of[a as usize];
        if old == p {
            return;
        }
        if old != NONE {
            let (prev, next) = (self.prev[a as usize], self.next[a as usize]);
            if prev == NONE {
                self.head[old as usize] = next;
            } else {
                self.next[prev as usize] = next;
            }
            if next != NONE {
                self.prev[next as usize] = prev;
            }
        }
        let first = self.head[p as usize];
        self.next[a as usize] = first;
        self.prev[a as usize] = NONE;
        if first != NONE {
            self.prev[first as usize] = a;
        }
        self.head[p as usize] = a;
        self.of[a as usize] = p;
    }

    fn bytes(&self) -> usize {
        (self.of.len() * 5 + self.head.len()) * 4
    }
}

/// The precondition of action `a` with the highest h_max now, the last of the tied ones in
/// its list (`from` if it has none higher), and its h_max.
#[inline(always)]
fn costliest_pre(pre: &IdLists, hmax: &[u64], a: usize, from: u32) -> (u32, u64) {
    let (mut supp, mut best) = (from, hmax[from as usize]);
    for &p in pre.get(a) {
        let v = hmax[p as usize];
        if v >= best {
            (supp, best) = (p, v);
        }
    }
    (supp, best)
}

/// Lowers the h_max of `a`'s effects to `c` where that is lower, queueing them.
#[inline]
fn lower_effects(add: &IdLists, hmax: &mut [u64], heap: &mut RadixHeap<u32>, a: usize, c: u64) {
    for &r in add.get(a) {
        if c < hmax[r as usize] {
            hmax[r as usize] = c;
            heap.push(c, r);
        }
    }
}

/// Disjunctive action landmarks with their costs, as LM-cut found them: cut `i` is
/// `ops[ends[i - 1].0..ends[i].0]` (from 0 for the first), of cost `ends[i].1`; the costs sum
/// to the estimate they gave, and no action's cuts take more than its cost.
#[derive(Clone, Copy)]
pub(crate) struct Landmarks<'a> {
    pub ops: &'a [u32],
    pub ends: &'a [(u32, u64)],
}

impl<'a> Landmarks<'a> {
    /// Each cut's actions and cost.
    pub fn iter(self) -> impl Iterator<Item = (&'a [u32], u64)> {
        let mut begin = 0usize;
        self.ends.iter().map(move |&(end, c)| {
            let cut = &self.ops[begin..end as usize];
            begin = end as usize;
            (cut, c)
        })
    }

    /// The estimate they give: the sum of their costs.
    pub fn total(self) -> u64 {
        self.ends
            .iter()
            .fold(0u64, |h, &(_, c)| h.saturating_add(c))
    }
}

impl LmCut {
    /// The relaxation of `actions` towards the goal `goal_pos` true, `goal_neg` false
    /// (projection words). A negative precondition or goal literal "p false" is a fact of its
    /// own, true in a state without p and added by the actions that delete p (and do not add
    /// it) — the STRIPS compilation of negative conditions, which is exact, so LM-cut on it
    /// stays admissible; Fast Downward's finite-domain translation gives its LM-cut the same
    /// facts. Ignoring those literals instead let every action that needs a cell free count
    /// the freeing as done (snake, whose moves need `(not (blocked ?c))`).
    pub fn new(actions: &[FastAction], n_atoms: usize, goal_pos: &[u64], goal_neg: &[u64]) -> Self {
        let mut needed = vec![0u64; n_atoms.div_ceil(64)];
        for words in actions.iter().map(|a| &a.pre_neg[..]).chain([goal_neg]) {
            for (x, &w) in needed.iter_mut().zip(words) {
                *x |= w;
            }
        }
        let negated: Vec<u32> = ones(&needed).map(|q| q as u32).collect();
        let mut fact_of = vec![u32::MAX; n_atoms];
        for (k, &q) in negated.iter().enumerate() {
            fact_of[q as usize] = (n_atoms + k) as u32;
        }
        let falsity = |words: &[u64]| -> Vec<u32> {
            ones(words)
                .filter(|&q| q < n_atoms && fact_of[q] != u32::MAX)
                .map(|q| fact_of[q])
                .collect()
        };
        let t = (n_atoms + negated.len()) as u32; // TRUE
        let g = t + 1; // GOAL
        let n = t as usize + 2;
        let mut pre: Vec<Vec<u32>> = Vec::with_capacity(actions.len() + 1);
        let mut add: Vec<Vec<u32>> = Vec::with_capacity(actions.len() + 1);
        let mut cost = Vec::with_capacity(actions.len() + 1);
        for a in actions {
            let mut p: Vec<u32> = ones(&a.pre_pos).map(|q| q as u32).collect();
            p.extend(falsity(&a.pre_neg));
            if p.is_empty() {
                p.push(t);
            }
            pre.push(p);
            let mut e: Vec<u32> = ones(&a.add).map(|q| q as u32).collect();
            let deleted: Vec<u64> = (a.del.iter().zip(a.add.iter()))
                .map(|(&d, &ad)| d & !ad)
                .collect();
            e.extend(falsity(&deleted));
            add.push(e);
            cost.push(a.cost);
        }
        let mut gp: Vec<u32> = ones(goal_pos).map(|q| q as u32).collect();
        gp.extend(falsity(goal_neg));
        if gp.is_empty() {
            gp.push(t);
        }
        pre.push(gp);
        add.push(vec![g]);
        cost.push(0);
        let mut pre_of = vec![Vec::new(); n];
        for (i, p) in pre.iter().enumerate() {
            for &q in p {
                pre_of[q as usize].push(i as u32);
            }
        }
        let k = pre.len();
        LmCut {
            n,
            n_atoms,
            negated,
            pre_len: pre.iter().map(|p| p.len() as u32).collect(),
            pre: IdLists::from_lists(&pre),
            add: IdLists::from_lists(&add),
            pre_of: IdLists::from_lists(&pre_of),
            free: (0..k as u32).filter(|&a| cost[a as usize] == 0).collect(),
            left: vec![0; k],
            hmax: vec![INF; n],
            unsat: vec![0; k],
            sup: Supports::new(n, k),
            zero_of: vec![Vec::new(); n],
            zero_facts: Vec::new(),
            cost,
            mark: vec![0; n],
            heap: RadixHeap::new(),
            stack: Vec::new(),
            cut: Vec::new(),
            facts: Vec::new(),
            record: false,
            lm_ops: Vec::new(),
            lm_ends: Vec::new(),
        }
    }

    fn goal(&self) -> usize {
        self.n - 1
    }

    /// Approximate bytes held.
    pub fn bytes(&self) -> usize {
        self.pre.bytes()
            + self.add.bytes()
            + self.pre_of.bytes()
            + self.free.capacity() * 4
            + self
                .zero_of
                .iter()
                .map(|l| l.capacity() * 4 + 24)
                .sum::<usize>()
            + self.zero_facts.capacity() * 4
            + self.cost.len() * (8 * 2 + 4 * 2)
            + self.sup.bytes()
            + self.n * 9
            + self.facts.capacity() * 4
            + self.lm_ops.capacity() * 4
            + self.lm_ends.capacity() * 16
            + self.heap.bytes()
    }

    /// h_max from `facts` under the remaining costs `left`, with each action's costliest
    /// precondition recorded in `sup` (not reached: none).
    fn h_max(&mut self) {
        self.hmax.fill(INF);
        self.sup.clear();
        self.unsat.copy_from_slice(&self.pre_len);
        self.heap.clear();
        for &q in &self.facts {
            self.hmax[q as usize] = 0;
            self.heap.push(0, q);
        }
        while let Some((c, q)) = self.heap.pop() {
            if c > self.hmax[q as usize] {
                continue;
            }
            for &a in self.pre_of.get(q as usize) {
                let u = &mut self.unsat[a as usize];
                *u -= 1;
                if *u != 0 {
                    continue;
                }
                // Atoms pop in ascending h_max, so q is a costliest precondition; among tied
                // ones the last in the action's list is taken, as after every cut.
                let (supp, _) = costliest_pre(&self.pre, &self.hmax, a as usize, q);
                self.sup.set(a, supp, c);
                let c2 = c.saturating_add(self.left[a as usize]);
                lower_effects(&self.add, &mut self.hmax, &mut self.heap, a as usize, c2);
            }
        }
    }

    /// The LM-cut estimate from `state` (projection words), or `None` when the goal's positive
    /// atoms are unreachable even ignoring deletes (a dead end).
    pub fn estimate(&mut self, state: &[u64]) -> Option<u64> {
        self.reset_costs();
        self.record = false;
        self.cuts_from(state, 0)
    }

    /// [`LmCut::cuts`] from `state` with its falsity facts added.
    fn cuts_from(&mut self, state: &[u64], h: u64) -> Option<u64> {
        self.facts.clear();
        self.facts.extend(ones(state).map(|q| q as u32));
        for (k, &q) in self.negated.iter().enumerate() {
            if !get(state, q as usize) {
                self.facts.push((self.n_atoms + k) as u32);
            }
        }
        self.facts.push((self.n - 2) as u32); // TRUE
        self.cuts(h)
    }

    /// An admissible estimate for `state` that keeps the landmarks it rests on (disjunctive
    /// action landmarks of `state`, each with the cost it took; [`LmCut::landmarks`]), so the
    /// state's successors can start from them. With `from` = (the landmarks of a parent state,
    /// the action `via` that leads from it to `state`) it is incremental LM-cut (Pommerening &
    /// Helmert, ICAPS 2013): every plan from `state` prefixed by `via` is a plan from the
    /// parent, so each parent landmark without `via` is still a landmark here. Their costs are
    /// kept (a cost partitioning: LM-cut took each from every action of its cut, never more than
    /// the action had, and kept landmarks of kept landmarks still are one), and LM-cut's rounds
    /// on the costs left add what the move changed. Fewer rounds than a fresh estimate; the
    /// value may differ from it either way. The landmarks kept are those of the result: the
    /// parent's kept ones, then the new cuts.
    pub fn evaluate(&mut self, state: &[u64], from: Option<(Landmarks<'_>, u32)>) -> Option<u64> {
        self.reset_costs();
        self.lm_ops.clear();
        self.lm_ends.clear();
        let mut h = 0u64;
        if let Some((parent, via)) = from {
            for (ops, c) in parent.iter() {
                if ops.contains(&via) {
                    continue;
                }
                for &o in ops {
                    self.left[o as usize] -= c;
                    if self.left[o as usize] == 0 {
                        self.now_free(o);
                    }
                }
                self.lm_ops.extend_from_slice(ops);
                self.lm_ends.push((self.lm_ops.len() as u32, c));
                h += c;
            }
        }
        self.record = true;
        let h = self.cuts_from(state, h);
        self.record = false;
        h
    }

    /// Every action's cost left back to its cost.
    fn reset_costs(&mut self) {
        self.left.copy_from_slice(&self.cost);
        for &r in &self.zero_facts {
            self.zero_of[r as usize].clear();
        }
        self.zero_facts.clear();
        for i in 0..self.free.len() {
            self.now_free(self.free[i]);
        }
    }

    /// Files action `a`, whose cost left just became 0, under its effects.
    #[inline]
    fn now_free(&mut self, a: u32) {
        for &r in self.add.get(a as usize) {
            let list = &mut self.zero_of[r as usize];
            if list.is_empty() {
                self.zero_facts.push(r);
            }
            list.push(a);
        }
    }

    /// The landmarks of the last [`LmCut::evaluate`] that found an estimate.
    pub fn landmarks(&self) -> Landmarks<'_> {
        Landmarks {
            ops: &self.lm_ops,
            ends: &self.lm_ends,
        }
    }

    /// LM-cut's rounds from `facts` under the costs in `left`, adding each cut's cost to `h`.
    fn cuts(&mut self, mut h: u64) -> Option<u64> {
        let goal = self.goal();
        self.h_max();
        loop {
            match self.hmax[goal] {
                INF => return None,
                0 => return Some(h),
                _ => {}
            }
            self.mark.fill(0);
            self.goal_zone();
            self.find_cut();
            let m = self
                .cut
                .iter()
                .map(|&a| self.left[a as usize])
                .min()
                .unwrap_or(0);
            for i in 0..self.cut.len() {
                let a = self.cut[i];
                self.left[a as usize] -= m;
                if self.left[a as usize] == 0 && m > 0 {
                    self.now_free(a);
                }
            }
            if self.record && m > 0 {
                self.lm_ops.extend_from_slice(&self.cut);
                self.lm_ends.push((self.lm_ops.len() as u32, m));
            }
            if m == 0 {
                // Cannot happen (the zone holds every zero-cost way in); never loop on it.
                return Some(h);
            }
            h = h.saturating_add(m);
            self.lower_h_max();
            #[cfg(test)]
            self.assert_h_max_fresh();
        }
    }

    /// Marks the goal zone: the facts reaching the goal through zero-cost justification edges.
    fn goal_zone(&mut self) {
        let goal = self.goal() as u32;
        self.mark[goal as usize] = ZONE;
        self.stack.clear();
        self.stack.push(goal);
        while let Some(q) = self.stack.pop() {
            for &a in &self.zero_of[q as usize] {
                let p = self.sup.of[a as usize];
                if p != NONE && self.mark[p as usize] != ZONE {
                    self.mark[p as usize] = ZONE;
                    self.stack.push(p);
                }
            }
        }
    }

    /// The cut: every justification edge into the zone from the facts reachable from the state
    /// without entering it. Each action is met once, from its costliest precondition's list,
    /// and each fact is pushed once, so no action enters the cut twice.
    fn find_cut(&mut self) {
        self.cut.clear();
        self.stack.clear();
        for &q in &self.facts {
            self.mark[q as usize] = BEFORE;
            self.stack.push(q);
        }
        while let Some(q) = self.stack.pop() {
            let mut a = self.sup.head[q as usize];
            while a != NONE {
                let effects = self.add.get(a as usize);
                if effects.iter().any(|&r| self.mark[r as usize] == ZONE) {
                    self.cut.push(a);
                } else {
                    for &r in effects {
                        if self.mark[r as usize] == 0 {
                            self.mark[r as usize] = BEFORE;
                            self.stack.push(r);
                        }
                    }
                }
                a = self.sup.next[a as usize];
            }
        }
    }

    /// h_max after the cut's costs were lowered: the cut's effects may get cheaper, and so may
    /// every action whose costliest precondition got cheaper, and so on.
    fn lower_h_max(&mut self) {
        self.heap.clear();
        for &a in &self.cut {
            // An earlier cut action may already have lowered this one's costliest precondition:
            // take the costliest one now, or the sum would rest on a too-cheap support.
            let from = self.sup.of[a as usize];
            let (supp, v) = costliest_pre(&self.pre, &self.hmax, a as usize, from);
            self.sup.set(a, supp, v);
            let c = v.saturating_add(self.left[a as usize]);
            lower_effects(&self.add, &mut self.hmax, &mut self.heap, a as usize, c);
        }
        while let Some((c, q)) = self.heap.pop() {
            if c > self.hmax[q as usize] {
                continue;
            }
            // Only the actions q supports can get cheaper (another precondition being the
            // costliest, unchanged, for the others). An action may leave q's list on the way.
            let mut a = self.sup.head[q as usize];
            while a != NONE {
                let next = self.sup.next[a as usize];
                // The costliest precondition now (q got cheaper; another may be costlier). If it
                // is no cheaper than the one the effects were lowered from, they stay.
                let (supp, v) = costliest_pre(&self.pre, &self.hmax, a as usize, q);
                let before = self.sup.cost[a as usize];
                self.sup.set(a, supp, v);
                if v < before {
                    let c2 = v.saturating_add(self.left[a as usize]);
                    lower_effects(&self.add, &mut self.hmax, &mut self.heap, a as usize, c2);
                }
                a = next;
            }
        }
    }

    /// Tests: the incrementally lowered h_max equals h_max recomputed from scratch under the
    /// same remaining costs (a too-low value would end the cut loop early: a weaker estimate),
    /// and so do the costliest preconditions.
    #[cfg(test)]
    fn assert_h_max_fresh(&mut self) {
        let (hmax, of, cost) = (
            self.hmax.clone(),
            self.sup.of.clone(),
            self.sup.cost.clone(),
        );
        let (head, next, prev) = (
            self.sup.head.clone(),
            self.sup.next.clone(),
            self.sup.prev.clone(),
        );
        self.h_max();
        assert_eq!(
            hmax, self.hmax,
            "incremental h_max differs from a fresh one"
        );
        assert_eq!(
            of, self.sup.of,
            "costliest preconditions differ from fresh ones"
        );
        assert_eq!(cost, self.sup.cost, "their h_max is not the one recorded");
        self.hmax = hmax;
        (self.sup.of, self.sup.cost) = (of, cost);
        (self.sup.head, self.sup.next, self.sup.prev) = (head, next, prev);
    }
}

#[cfg(test)]
#[path = "lmcut_tests.rs"]
mod tests;
