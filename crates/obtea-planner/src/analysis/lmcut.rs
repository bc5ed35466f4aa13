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
//! estimate and subtracts it from every action in the cut, until the goal costs nothing. The
//! justification graph is never built: its edges are `pcf(a) → add(a)`, walked through the
//! per-atom action lists. After the first round h_max is not recomputed from scratch: lowering
//! the cut's costs can only lower h_max values, so a Dijkstra seeded at the cut's effects
//! propagates the decreases (as Fast Downward's implementation does); a cut action's support is
//! re-maximised first, since another cut action may already have lowered its costliest
//! precondition (reading that lowered value alone gave too-low h_max values, which end the loop
//! early: a weaker estimate). The cut exploration, like Fast Downward's, does not walk on through
//! the other effects of an action that enters the goal zone, which keeps cuts small. Atoms pop
//! from a radix heap, last pushed first among equal costs, the tie-breaking of Fast Downward's
//! bucket queue (LM-cut's values depend on which tied precondition becomes the support). The
//! cut's walk reads the justification graph by source: each round files the actions under
//! their costliest precondition (a counting sort), so each action is met once, not once per
//! precondition. For the search's successors there is an incremental form
//! ([`LmCut::evaluate`], Pommerening & Helmert, ICAPS 2013): a state's cuts are kept
//! ([`Landmarks`]), a successor starts from those without the action that reached it, and the
//! rounds only cover the costs they left. All buffers live in [`LmCut`] and are reused from
//! state to state.

use super::radix::RadixHeap;
use super::reach::FastAction;
use crate::bits::IdLists;
use crate::bits::{get, ones, set};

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
    /// A state with its falsity facts (when there are any).
    ext: Vec<u64>,
    pre: IdLists,
    add: IdLists,
    cost: Vec<u64>,
    /// Atom → actions with it as a precondition / as an effect.
    pre_of: IdLists,
    add_of: IdLists,
    // Buffers.
    left: Vec<u64>,
    hmax: Vec<u64>,
    unsat: Vec<u32>,
    pcf: Vec<u32>,
    zone: Vec<bool>,
    reached: Vec<bool>,
    in_cut: Vec<bool>,
    heap: RadixHeap<u32>,
    stack: Vec<u32>,
    cut: Vec<u32>,
    /// The justification graph's edges by source: the actions whose costliest precondition is
    /// atom p are `sup_items[sup_start[p + 1]..sup_start[p + 2]]`, ascending (rebuilt each round).
    sup_start: Vec<u32>,
    sup_items: Vec<u32>,
    /// The last [`LmCut::evaluate`]'s landmarks: the cuts' actions, flat, and per cut (end in
    /// `lm_ops`, cost).
    record: bool,
    lm_ops: Vec<u32>,
    lm_ends: Vec<(u32, u64)>,
    /// Items visited (list entries walked), a machine-independent measure of the work done,
    /// which the search reads to choose between fresh and incremental estimates.
    pub work: u64,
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
        let mut add_of = vec![Vec::new(); n];
        for (i, (p, e)) in pre.iter().zip(&add).enumerate() {
            for &q in p {
                pre_of[q as usize].push(i as u32);
            }
            for &q in e {
                add_of[q as usize].push(i as u32);
            }
        }
        let k = pre.len();
        LmCut {
            n,
            n_atoms,
            ext: vec![
                0;
                if negated.is_empty() {
                    0
                } else {
                    (n - 2).div_ceil(64)
                }
            ],
            negated,
            pre: IdLists::from_lists(&pre),
            add: IdLists::from_lists(&add),
            cost,
            pre_of: IdLists::from_lists(&pre_of),
            add_of: IdLists::from_lists(&add_of),
            left: vec![0; k],
            hmax: vec![INF; n],
            unsat: vec![0; k],
            pcf: vec![NONE; k],
            zone: vec![false; n],
            reached: vec![false; n],
            in_cut: vec![false; k],
            heap: RadixHeap::new(),
            stack: Vec::new(),
            cut: Vec::new(),
            sup_start: vec![0; n + 2],
            sup_items: vec![0; k],
            record: false,
            lm_ops: Vec::new(),
            lm_ends: Vec::new(),
            work: 0,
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
            + self.add_of.bytes()
            + self.cost.len() * 8 * 2
            + self.n * 11
            + self.unsat.len() * 13
            + self.n * 4
            + self.lm_ops.capacity() * 4
            + self.lm_ends.capacity() * 16
            + self.heap.bytes()
    }

    /// h_max from `state` under the remaining costs `left`, with each action's costliest
    /// precondition recorded in `pcf` (`NONE`: not reached).
    fn h_max(&mut self, state: &[u64]) {
        self.hmax.fill(INF);
        self.pcf.fill(NONE);
        for (a, u) in self.unsat.iter_mut().enumerate() {
            *u = self.pre.get(a).len() as u32;
        }
        self.heap.clear();
        let t = (self.n - 2) as u32;
        for q in ones(state).map(|q| q as u32).chain([t]) {
            self.hmax[q as usize] = 0;
            self.heap.push(0, q);
        }
        while let Some((c, q)) = self.heap.pop() {
            if c > self.hmax[q as usize] {
                continue;
            }
            self.work += self.pre_of.get(q as usize).len() as u64;
            for &a in self.pre_of.get(q as usize) {
                let u = &mut self.unsat[a as usize];
                *u -= 1;
                if *u != 0 {
                    continue;
                }
                // Atoms pop in ascending h_max, so q is a costliest precondition; among tied
                // ones the last in the action's list is taken, as after every cut.
                let supp = self.costliest_pre(a as usize, q);
                self.pcf[a as usize] = supp;
                let c2 = c.saturating_add(self.left[a as usize]);
                for &r in self.add.get(a as usize) {
                    if c2 < self.hmax[r as usize] {
                        self.hmax[r as usize] = c2;
                        self.heap.push(c2, r);
                    }
                }
            }
        }
    }

    /// The LM-cut estimate from `state` (projection words), or `None` when the goal's positive
    /// atoms are unreachable even ignoring deletes (a dead end).
    pub fn estimate(&mut self, state: &[u64]) -> Option<u64> {
        self.left.copy_from_slice(&self.cost);
        self.record = false;
        self.cuts_from(state, 0)
    }

    /// [`LmCut::cuts`] from `state` with its falsity facts added.
    fn cuts_from(&mut self, state: &[u64], h: u64) -> Option<u64> {
        if self.negated.is_empty() {
            return self.cuts(state, h);
        }
        let mut ext = std::mem::take(&mut self.ext);
        ext.fill(0);
        for (x, &w) in ext.iter_mut().zip(state) {
            *x = w;
        }
        for (k, &q) in self.negated.iter().enumerate() {
            if !get(state, q as usize) {
                set(&mut ext, self.n_atoms + k);
            }
        }
        let h = self.cuts(&ext, h);
        self.ext = ext;
        h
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
        self.left.copy_from_slice(&self.cost);
        self.lm_ops.clear();
        self.lm_ends.clear();
        let mut h = 0u64;
        if let Some((parent, via)) = from {
            self.work += parent.ops.len() as u64;
            for (ops, c) in parent.iter() {
                if ops.contains(&via) {
                    continue;
                }
                for &o in ops {
                    self.left[o as usize] -= c;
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

    /// The landmarks of the last [`LmCut::evaluate`] that found an estimate.
    pub fn landmarks(&self) -> Landmarks<'_> {
        Landmarks {
            ops: &self.lm_ops,
            ends: &self.lm_ends,
        }
    }

    /// LM-cut's rounds from `state` under the costs in `left`, adding each cut's cost to `h`.
    fn cuts(&mut self, state: &[u64], mut h: u64) -> Option<u64> {
        let goal = self.goal();
        self.h_max(state);
        loop {
            match self.hmax[goal] {
                INF => return None,
                0 => return Some(h),
                _ => {}
            }
            // Goal zone: atoms reaching the goal through zero-cost justification edges.
            self.zone.fill(false);
            self.zone[goal] = true;
            self.stack.clear();
            self.stack.push(goal as u32);
            while let Some(q) = self.stack.pop() {
                for &a in self.add_of.get(q as usize) {
                    let p = self.pcf[a as usize];
                    if p != NONE && self.left[a as usize] == 0 && !self.zone[p as usize] {
                        self.zone[p as usize] = true;
                        self.stack.push(p);
                    }
                }
            }
            // Atoms reachable from the state without entering the zone; the cut is every
            // justification edge from them into the zone.
            self.reached.fill(false);
            self.cut.clear();
            let t = (self.n - 2) as u32;
            self.stack.clear();
            for q in ones(state).map(|q| q as u32).chain([t]) {
                if !self.reached[q as usize] {
                    self.reached[q as usize] = true;
                    self.stack.push(q);
                }
            }
            self.index_supports();
            while let Some(q) = self.stack.pop() {
                let q = q as usize;
                let (from, to) = (self.sup_start[q + 1], self.sup_start[q + 2]);
                self.work += u64::from(to - from);
                for i in from..to {
                    let a = self.sup_items[i as usize];
                    let effects = self.add.get(a as usize);
                    if effects.iter().any(|&r| self.zone[r as usize]) {
                        if !self.in_cut[a as usize] {
                            self.in_cut[a as usize] = true;
                            self.cut.push(a);
                        }
                        continue;
                    }
                    for &r in effects {
                        if !self.reached[r as usize] {
                            self.reached[r as usize] = true;
                            self.stack.push(r);
                        }
                    }
                }
            }
            let m = self
                .cut
                .iter()
                .map(|&a| self.left[a as usize])
                .min()
                .unwrap_or(0);
            for &a in &self.cut {
                self.left[a as usize] -= m;
                self.in_cut[a as usize] = false;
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
            self.assert_h_max_fresh(state);
        }
    }

    /// Files every reached action under its costliest precondition (a counting sort over
    /// `pcf`), so the cut's walk visits each action once, from its support, instead of testing
    /// every action of every reached atom: that test was most of an estimate's time.
    fn index_supports(&mut self) {
        self.work += self.pcf.len() as u64;
        let start = &mut self.sup_start;
        start.fill(0);
        for &p in &self.pcf {
            if p != NONE {
                start[p as usize + 1] += 1;
            }
        }
        for i in 1..start.len() {
            start[i] += start[i - 1];
        }
        // start[p + 1] is now the end of p's range; filling backwards moves it to p's beginning
        // (start[p + 2] stays p's end), and each list stays ascending, the order in which the
        // atom's precondition list would meet the actions.
        for (a, &p) in self.pcf.iter().enumerate().rev() {
            if p != NONE {
                let slot = &mut start[p as usize + 1];
                *slot -= 1;
                self.sup_items[*slot as usize] = a as u32;
            }
        }
    }

    /// h_max after the cut's costs were lowered: the cut's effects may get cheaper, and so may
    /// every action whose costliest precondition got cheaper, and so on.
    fn lower_h_max(&mut self) {
        self.heap.clear();
        for i in 0..self.cut.len() {
            let a = self.cut[i] as usize;
            // An earlier cut action may already have lowered this one's costliest precondition:
            // take the costliest one now, or the sum would rest on a too-cheap support.
            let supp = self.costliest_pre(a, self.pcf[a]);
            self.pcf[a] = supp;
            let c = self.hmax[supp as usize].saturating_add(self.left[a]);
            for &r in self.add.get(a) {
                if c < self.hmax[r as usize] {
                    self.hmax[r as usize] = c;
                    self.heap.push(c, r);
                }
            }
        }
        while let Some((c, q)) = self.heap.pop() {
            if c > self.hmax[q as usize] {
                continue;
            }
            self.work += self.pre_of.get(q as usize).len() as u64;
            for &a in self.pre_of.get(q as usize) {
                if self.pcf[a as usize] != q {
                    continue; // its costliest precondition is another one, unchanged
                }
                // The costliest precondition now (q got cheaper; another may be costlier).
                let supp = self.costliest_pre(a as usize, q);
                self.pcf[a as usize] = supp;
                let c2 = self.hmax[supp as usize].saturating_add(self.left[a as usize]);
                for &r in self.add.get(a as usize) {
                    if c2 < self.hmax[r as usize] {
                        self.hmax[r as usize] = c2;
                        self.heap.push(c2, r);
                    }
                }
            }
        }
    }

    /// The precondition of action `a` with the highest h_max now, the last of the tied ones in
    /// its list (`from` if it has none).
    #[inline]
    fn costliest_pre(&self, a: usize, from: u32) -> u32 {
        let mut supp = from;
        for &p in self.pre.get(a) {
            if self.hmax[p as usize] >= self.hmax[supp as usize] {
                supp = p;
            }
        }
        supp
    }

    /// Tests: the incrementally lowered h_max equals h_max recomputed from scratch under the
    /// same remaining costs (a too-low value would end the cut loop early: a weaker estimate).
    #[cfg(test)]
    fn assert_h_max_fresh(&mut self, state: &[u64]) {
        let (hmax, pcf, unsat) = (self.hmax.clone(), self.pcf.clone(), self.unsat.clone());
        self.h_max(state);
        assert_eq!(
            hmax, self.hmax,
            "incremental h_max differs from a fresh one"
        );
        (self.hmax, self.pcf, self.unsat) = (hmax, pcf, unsat);
    }
}

#[cfg(test)]
#[path = "lmcut_tests.rs"]
mod tests;
