//! h_max over a [`CondTask`] with conditional effects: each (action, effect, condition term)
//! is a relaxed operator whose precondition is the action's positive precondition plus the
//! term's positive literals, adding the effect's adds at the action's cost. Negative literals
//! are ignored (a relaxation). Operators with the same precondition and cost are merged.
//!
//! Evaluated by Dijkstra from the state's atoms: an operator fires when its last precondition
//! is popped, at that cost plus its own; the estimate is the cost at which the first goal term
//! has all its atoms popped (the cheapest term's maximum), or a dead end if none does. Only
//! operators from which a goal atom is reachable backwards are kept, with their relevant adds:
//! the others never lower a goal term's cost. A goal formula (`CondTask::goal_formula`) is
//! read over all atoms' costs: max over a conjunction, min over a disjunction.

use super::{CondTask, GoalExpr, State};
use crate::analysis::radix::RadixHeap;
use std::collections::HashMap;

/// A relaxed operator's precondition atoms and cost (its adds are the value).
type OpKey = (Vec<u32>, u64);

pub(crate) struct Hmax {
    op_cost: Vec<u64>,
    op_npre: Vec<u32>,
    /// Operator `o` adds `op_add[op_add_at[o]..op_add_at[o + 1]]`.
    op_add_at: Vec<u32>,
    op_add: Vec<u32>,
    /// Atom `a` is a precondition of `pre_of[pre_of_at[a]..pre_of_at[a + 1]]`.
    pre_of_at: Vec<u32>,
    pre_of: Vec<u32>,
    term_len: Vec<u32>,
    /// Atom `a` is in the goal terms `term_of[term_of_at[a]..term_of_at[a + 1]]`.
    term_of_at: Vec<u32>,
    term_of: Vec<u32>,
    free_ops: Vec<u32>,
    cost: Vec<u64>,
    popped: Vec<bool>,
    waiting: Vec<u32>,
    term_waiting: Vec<u32>,
    heap: RadixHeap<u32>,
    /// A goal formula instead of DNF terms: every atom's cost is computed, then the formula
    /// is read as max over a conjunction, min over a disjunction, 0 for a negative literal.
    formula: Option<GoalExpr>,
}

fn mark_positive(f: &GoalExpr, out: &mut [bool]) {
    match f {
        GoalExpr::Lit((a, v)) => out[*a as usize] |= *v,
        GoalExpr::And(x) | GoalExpr::Or(x) => x.iter().for_each(|y| mark_positive(y, out)),
    }
}

fn formula_cost(f: &GoalExpr, cost: &[u64]) -> u64 {
    match f {
        GoalExpr::Lit((a, true)) => cost[*a as usize],
        GoalExpr::Lit((_, false)) => 0,
        GoalExpr::And(x) => x.iter().map(|y| formula_cost(y, cost)).max().unwrap_or(0),
        GoalExpr::Or(x) => x
            .iter()
            .map(|y| formula_cost(y, cost))
            .min()
            .unwrap_or(u64::MAX),
    }
}

/// Compressed rows: `rows[i]` as one flat list with offsets.
fn csr(n: usize, rows: impl Iterator<Item = (u32, u32)>) -> (Vec<u32>, Vec<u32>) {
    let pairs: Vec<(u32, u32)> = rows.collect();
    let mut at = vec![0u32; n + 1];
    for &(r, _) in &pairs {
        at[r as usize + 1] += 1;
    }
    for i in 0..n {
        at[i + 1] += at[i];
    }
    let mut fill = at.clone();
    let mut flat = vec![0u32; pairs.len()];
    for (r, v) in pairs {
        flat[fill[r as usize] as usize] = v;
        fill[r as usize] += 1;
    }
    (at, flat)
}

impl Hmax {
    pub(crate) fn new(task: &CondTask) -> Hmax {
        let mut ops: HashMap<OpKey, Vec<u32>> = HashMap::new();
        for a in &task.actions {
            let base: Vec<u32> = a.pre.iter().filter(|l| l.1).map(|l| l.0).collect();
            for e in &a.effects {
                let adds: Vec<u32> = e.lits.iter().filter(|l| l.1).map(|l| l.0).collect();
                if adds.is_empty() {
                    continue;
                }
                for t in &e.cond {
                    let mut pre = base.clone();
                    pre.extend(t.iter().filter(|l| l.1).map(|l| l.0));
                    pre.sort_unstable();
                    pre.dedup();
                    ops.entry((pre, a.cost)).or_default().extend(&adds);
                }
            }
        }
        let mut ops: Vec<(OpKey, Vec<u32>)> = ops.into_iter().collect();
        // A fixed order, so estimates never depend on hashing.
        ops.sort_unstable();
        let n = task.atoms;
        // Only operators that may lead to a goal atom matter to the estimate.
        let mut relevant = vec![false; n];
        for t in &task.goal {
            for &(a, v) in t {
                relevant[a as usize] |= v;
            }
        }
        if let Some(f) = &task.goal_formula {
            mark_positive(f, &mut relevant);
        }
        let mut used = vec![false; ops.len()];
        let mut changed = true;
        while changed {
            changed = false;
            for (o, ((pre, _), adds)) in ops.iter().enumerate() {
                if !used[o] && adds.iter().any(|&x| relevant[x as usize]) {
                    used[o] = true;
                    changed = true;
                    for &p in pre {
                        relevant[p as usize] = true;
                    }
                }
            }
        }
        let ops: Vec<(OpKey, Vec<u32>)> = ops
            .into_iter()
            .zip(used)
            .filter(|(_, u)| *u)
            .map(|((k, adds), _)| {
                (
                    k,
                    adds.into_iter().filter(|&x| relevant[x as usize]).collect(),
                )
            })
            .collect();
        let mut op_cost = Vec::with_capacity(ops.len());
        let mut op_npre = Vec::with_capacity(ops.len());
        let mut op_add_at = vec![0u32];
        let mut op_add = Vec::new();
        let mut free_ops = Vec::new();
        let mut pre_pairs = Vec::new();
        for (o, ((pre, c), mut adds)) in ops.into_iter().enumerate() {
            adds.sort_unstable();
            adds.dedup();
            op_cost.push(c);
            op_npre.push(pre.len() as u32);
            if pre.is_empty() {
                free_ops.push(o as u32);
            }
            pre_pairs.extend(pre.iter().map(|&p| (p, o as u32)));
            op_add.extend(adds);
            op_add_at.push(op_add.len() as u32);
        }
        let (pre_of_at, pre_of) = csr(n, pre_pairs.into_iter());
        let terms: Vec<Vec<u32>> = task
            .goal
            .iter()
            .map(|t| {
                let mut v: Vec<u32> = t.iter().filter(|l| l.1).map(|l| l.0).collect();
                v.sort_unstable();
                v.dedup();
                v
            })
            .collect();
        let term_len = terms.iter().map(|t| t.len() as u32).collect();
        let (term_of_at, term_of) = csr(
            n,
            terms
                .iter()
                .enumerate()
                .flat_map(|(i, t)| t.iter().map(move |&a| (a, i as u32))),
        );
        Hmax {
            waiting: op_npre.clone(),
            op_cost,
            op_npre,
            op_add_at,
            op_add,
            pre_of_at,
            pre_of,
            term_waiting: vec![0; terms.len()],
            term_len,
            term_of_at,
            term_of,
            free_ops,
            cost: vec![u64::MAX; n],
            popped: vec![false; n],
            heap: RadixHeap::new(),
            formula: task.goal_formula.clone(),
        }
    }

    fn reach(&mut self, add_from: u32, add_to: u32, c: u64) {
        for k in add_from..add_to {
            let x = self.op_add[k as usize] as usize;
            if c < self.cost[x] {
                self.cost[x] = c;
                self.heap.push(c, x as u32);
            }
        }
    }

    /// The estimate for `s`; `None` where no goal term is relaxed-reachable (a dead end).
    pub(crate) fn eval(&mut self, s: &State) -> Option<u64> {
        if self.formula.is_none() {
            if self.term_len.contains(&0) {
                return Some(0);
            }
            if self.term_len.is_empty() {
                return None;
            }
        }
        self.cost.fill(u64::MAX);
        self.popped.fill(false);
        self.waiting.copy_from_slice(&self.op_npre);
        self.term_waiting.copy_from_slice(&self.term_len);
        self.heap.clear();
        for (w, &bits) in s.iter().enumerate() {
            let mut b = bits;
            while b != 0 {
                let x = w * 64 + b.trailing_zeros() as usize;
                b &= b - 1;
                if x < self.cost.len() {
                    self.cost[x] = 0;
                    self.heap.push(0, x as u32);
                }
            }
        }
        for i in 0..self.free_ops.len() {
            let o = self.free_ops[i] as usize;
            let c = self.op_cost[o];
            self.reach(self.op_add_at[o], self.op_add_at[o + 1], c);
        }
        while let Some((c, x)) = self.heap.pop() {
            let xi = x as usize;
            if self.popped[xi] || c > self.cost[xi] {
                continue;
            }
            self.popped[xi] = true;
            for k in self.term_of_at[xi]..self.term_of_at[xi + 1] {
                let t = self.term_of[k as usize] as usize;
                self.term_waiting[t] -= 1;
                if self.term_waiting[t] == 0 {
                    return Some(c);
                }
            }
            for k in self.pre_of_at[xi]..self.pre_of_at[xi + 1] {
                let o = self.pre_of[k as usize] as usize;
                self.waiting[o] -= 1;
                if self.waiting[o] == 0 {
                    let nc = c.saturating_add(self.op_cost[o]);
                    self.reach(self.op_add_at[o], self.op_add_at[o + 1], nc);
                }
            }
        }
        let c = formula_cost(self.formula.as_ref()?, &self.cost);
        (c != u64::MAX).then_some(c)
    }
}
