//! What the search precomputes once per (scenario, start state): which actions achieve which
//! literals, which atoms and atom pairs any reachable state can contain (h¹/h² reachability),
//! and h_max costs for the A* variant. All of it is sound: it only ever rules out conditions no
//! state reachable from the start satisfies, so optimal costs are kept.

use obtea_scenario::{ActionId, Scenario, State};

/// Fixed-width bitset rows over atoms, stored flat.
#[derive(Clone, Debug)]
pub(crate) struct BitRows {
    pub words: usize,
    pub data: Vec<u64>,
}

impl BitRows {
    fn new(rows: usize, words: usize) -> Self {
        BitRows { words, data: vec![0; rows * words] }
    }
    #[inline]
    pub fn row(&self, r: usize) -> &[u64] {
        &self.data[r * self.words..(r + 1) * self.words]
    }
    #[inline]
    fn row_mut(&mut self, r: usize) -> &mut [u64] {
        &mut self.data[r * self.words..(r + 1) * self.words]
    }
}

#[inline]
pub(crate) fn get(bits: &[u64], i: usize) -> bool {
    bits[i / 64] >> (i % 64) & 1 == 1
}
#[inline]
pub(crate) fn set(bits: &mut [u64], i: usize) {
    bits[i / 64] |= 1 << (i % 64);
}

/// Ones of a word slice, ascending.
#[inline]
pub(crate) fn ones(bits: &[u64]) -> impl Iterator<Item = usize> + '_ {
    bits.iter().enumerate().flat_map(|(w, &word)| {
        let mut x = word;
        std::iter::from_fn(move || {
            if x == 0 {
                return None;
            }
            let t = x.trailing_zeros() as usize;
            x &= x - 1;
            Some(w * 64 + t)
        })
    })
}

/// A ground action as word slices (pre+, pre−, add, del), for the hot loop.
#[derive(Clone, Debug)]
pub(crate) struct FastAction {
    pub pre_pos: Vec<u64>,
    pub pre_neg: Vec<u64>,
    pub add: Vec<u64>,
    pub del: Vec<u64>,
    pub cost: u64,
}

/// Precomputed per (scenario, start state). Reuse it to plan many goals from the same start.
pub struct PlanningContext {
    pub(crate) words: usize,
    pub(crate) actions: Vec<FastAction>,
    /// Actions that add atom p / delete atom p, restricted to actions executable from the start.
    pub(crate) adders: Vec<Vec<ActionId>>,
    pub(crate) deleters: Vec<Vec<ActionId>>,
    /// Atoms true in some reachable state (h¹).
    pub(crate) reachable: Vec<u64>,
    /// Row p: atoms q such that p and q are true together in no reachable state (h²).
    pub(crate) mutex: BitRows,
    /// h_max cost from the start of each atom (u64::MAX: unreachable).
    pub(crate) hmax: Vec<u64>,
    pub(crate) start: Vec<u64>,
    pub(crate) n_atoms: usize,
    /// Executable actions.
    pub(crate) live_actions: usize,
}

pub(crate) fn words_of(bits: &fixedbitset::FixedBitSet, words: usize) -> Vec<u64> {
    let mut v = vec![0u64; words];
    for i in bits.ones() {
        set(&mut v, i);
    }
    v
}

impl PlanningContext {
    pub fn new(sc: &Scenario, start: &State) -> Self {
        let n = sc.n_atoms();
        let words = n.div_ceil(64).max(1);
        let actions: Vec<FastAction> = sc
            .actions
            .iter()
            .map(|a| FastAction {
                pre_pos: words_of(&a.pre.pos, words),
                pre_neg: words_of(&a.pre.neg, words),
                add: words_of(&a.add, words),
                del: words_of(&a.del, words),
                cost: a.cost,
            })
            .collect();
        let start_w = words_of(&start.0, words);
        let (reachable, mutex, executable) = reachability(&actions, &start_w, n, words);
        let hmax = h_max(&actions, &start_w, n);
        let mut adders = vec![Vec::new(); n];
        let mut deleters = vec![Vec::new(); n];
        for (i, a) in actions.iter().enumerate() {
            if !executable[i] {
                continue; // its preconditions never hold together: it can never run
            }
            for p in ones(&a.add) {
                adders[p].push(i as ActionId);
            }
            for p in ones(&a.del) {
                deleters[p].push(i as ActionId);
            }
        }
        let live_actions = executable.iter().filter(|&&e| e).count();
        PlanningContext { words, actions, adders, deleters, reachable, mutex, hmax, start: start_w, n_atoms: n, live_actions }
    }

    /// Whether some reachable state could satisfy the positive part `pos` (h² test).
    #[inline]
    pub(crate) fn pos_possible(&self, pos: &[u64]) -> bool {
        for (w, &x) in pos.iter().enumerate() {
            if x & !self.reachable[w] != 0 {
                return false;
            }
        }
        for p in ones(pos) {
            let row = self.mutex.row(p);
            if row.iter().zip(pos).any(|(m, x)| m & x != 0) {
                return false;
            }
        }
        true
    }

    /// h_max of a condition: the costliest of its positive atoms to reach from the start.
    #[inline]
    pub(crate) fn h(&self, pos: &[u64]) -> u64 {
        ones(pos).map(|p| self.hmax[p]).max().unwrap_or(0)
    }

    /// Number of ground actions that can ever run from the start.
    pub fn executable_actions(&self) -> usize {
        self.live_actions
    }
}

/// h¹ and h² reachability (Haslum & Geffner), ignoring negative preconditions, which only
/// over-approximates what is reachable and so keeps every conclusion sound. Returns the
/// reachable atoms, the mutex rows, and which actions can ever execute.
fn reachability(actions: &[FastAction], start: &[u64], n: usize, words: usize) -> (Vec<u64>, BitRows, Vec<bool>) {
    let mut reach = start.to_vec();
    let mut pair = BitRows::new(n, words);
    for p in ones(start) {
        pair.row_mut(p).copy_from_slice(start);
    }
    let mut executable = vec![false; actions.len()];
    let pres: Vec<Vec<usize>> = actions.iter().map(|a| ones(&a.pre_pos).collect()).collect();
    let mut q = vec![0u64; words];
    let mut fresh = vec![0u64; words];
    loop {
        let mut changed = false;
        for (i, a) in actions.iter().enumerate() {
            // Applicable in the relaxation: every precondition atom and pair reachable.
            if a.pre_pos.iter().zip(&reach).any(|(p, r)| p & !r != 0) {
                continue;
            }
            let pre = &pres[i];
            if pre.iter().any(|&p| a.pre_pos.iter().zip(pair.row(p)).any(|(x, r)| x & !r != 0)) {
                continue;
            }
            executable[i] = true;
            // Atoms that can still hold after the action: reachable together with all of pre,
            // and neither deleted nor added by it.
            q.copy_from_slice(&reach);
            for &p in pre {
                for (qw, rw) in q.iter_mut().zip(pair.row(p)) {
                    *qw &= rw;
                }
            }
            for w in 0..words {
                q[w] = (q[w] & !a.del[w] & !a.add[w]) | a.add[w];
            }
            for p in ones(&a.add) {
                if !get(&reach, p) {
                    set(&mut reach, p);
                    changed = true;
                }
                // Only pairs not known yet are written, both ways: total work ~ number of pairs.
                let row = pair.row_mut(p);
                let mut any = false;
                for w in 0..words {
                    fresh[w] = q[w] & !row[w];
                    row[w] |= q[w];
                    any |= fresh[w] != 0;
                }
                if any {
                    changed = true;
                    for r in ones(&fresh) {
                        set(pair.row_mut(r), p);
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    // Mutex: reachable atoms p, q never reachable together (p with itself is fine when p is reachable).
    let mut mutex = BitRows::new(n, words);
    for p in 0..n {
        if !get(&reach, p) {
            continue;
        }
        let pr = pair.row(p).to_vec();
        let row = mutex.row_mut(p);
        for w in 0..words {
            row[w] = reach[w] & !pr[w];
        }
        row[p / 64] &= !(1 << (p % 64));
    }
    (reach, mutex, executable)
}

/// h_max from the start: cost of an atom = cheapest action adding it plus the costliest of that
/// action's preconditions. Admissible and consistent for the backward search.
fn h_max(actions: &[FastAction], start: &[u64], n: usize) -> Vec<u64> {
    let mut h = vec![u64::MAX; n];
    for p in ones(start) {
        h[p] = 0;
    }
    loop {
        let mut changed = false;
        for a in actions {
            let mut base = 0u64;
            let mut ok = true;
            for p in ones(&a.pre_pos) {
                if h[p] == u64::MAX {
                    ok = false;
                    break;
                }
                base = base.max(h[p]);
            }
            if !ok {
                continue;
            }
            let c = base + a.cost;
            for p in ones(&a.add) {
                if c < h[p] {
                    h[p] = c;
                    changed = true;
                }
            }
        }
        if !changed {
            return h;
        }
    }
}
