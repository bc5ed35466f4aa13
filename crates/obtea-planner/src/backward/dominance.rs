//! The backward search's dominance test: is some expanded condition a subset of a new one at
//! no higher cost (then every state the new one covers is covered earlier in the tree)? Each
//! expanded condition is filed under its rarest literal, so a query visits only the conditions
//! filed under its own literals instead of scanning them all.

use super::pool::RETAIN_BYTES;
use crate::bits::ones;

#[inline]
fn is_subset(a: &[u64], b: &[u64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x & !y == 0)
}

/// Literal ids of a condition over `n` atoms of `w` words: atom p true = p, false = n + p.
fn literal_ids(n: usize, w: usize, cond: &[u64]) -> impl Iterator<Item = usize> + '_ {
    ones(&cond[..w]).chain(ones(&cond[w..]).map(move |p| n + p))
}

/// Expanded conditions filed under their rarest literal (literal ids: atom p true = p,
/// false = n + p), with a mask of the literals whose list is not empty, laid out as a condition
/// (`w` words of atoms true, then `w` of atoms false): a query visits only the non-empty lists
/// of its literals, in the same order and with the same visit count as walking all of them.
#[derive(Default)]
pub(crate) struct Dominance {
    lists: Vec<Vec<u32>>,
    /// Bytes of capacity of all `lists`, kept as they grow (no walk over them per look).
    list_bytes: usize,
    freq: Vec<u32>,
    filed: Vec<u64>,
    /// An expanded empty condition (it holds everywhere), with its cost.
    empty: Option<u64>,
    n: usize,
    w: usize,
}

impl Dominance {
    /// Empty, over `n` atoms of `w` words, in the buffers it has (a search's pooled kit).
    pub fn reset(&mut self, n: usize, w: usize) {
        if self.lists.len() < 2 * n {
            self.lists.resize_with(2 * n, Vec::new);
        }
        // Only the lists this search files under; `recycle` bounds what the others hold.
        self.lists[..2 * n].iter_mut().for_each(Vec::clear);
        self.freq.clear();
        self.freq.resize(2 * n, 0);
        self.filed.clear();
        self.filed.resize(2 * w, 0);
        self.empty = None;
        self.n = n;
        self.w = w;
    }

    /// Keeps the buffers for the next search, or frees them if they grew past
    /// [`RETAIN_BYTES`].
    pub fn recycle(&mut self) {
        if self.bytes() + self.lists.capacity() * 24 > RETAIN_BYTES {
            *self = Dominance::default();
        }
    }

    /// The literal id of bit `b` of word `k` of a condition.
    #[inline]
    fn literal(&self, k: usize, b: usize) -> usize {
        if k < self.w {
            k * 64 + b
        } else {
            self.n + (k - self.w) * 64 + b
        }
    }

    /// Files expanded condition `id` (`cond`, of cost `cost`) under its rarest literal: the
    /// first of least frequency, atoms true before atoms false.
    pub fn insert(&mut self, id: u32, cond: &[u64], cost: u64) {
        if let &[pos, neg] = cond {
            return self.insert_one_word(id, pos, neg, cost);
        }
        self.insert_words(id, cond, cost);
    }

    /// [`Dominance::insert`] for conditions of any width.
    fn insert_words(&mut self, id: u32, cond: &[u64], cost: u64) {
        match literal_ids(self.n, self.w, cond).min_by_key(|&l| self.freq[l]) {
            Some(key) => {
                self.file(key, id);
                let (k, b) = if key < self.n {
                    (key / 64, key % 64)
                } else {
                    (self.w + (key - self.n) / 64, (key - self.n) % 64)
                };
                self.filed[k] |= 1 << b;
            }
            None => self.empty = Some(self.empty.map_or(cost, |c| c.min(cost))),
        }
        for l in literal_ids(self.n, self.w, cond) {
            self.freq[l] += 1;
        }
    }

    /// [`Dominance::insert`] for a condition of one word per half: the same key (the first
    /// literal of least frequency, atoms true before atoms false) by scalar loops.
    fn insert_one_word(&mut self, id: u32, pos: u64, neg: u64, cost: u64) {
        let n = self.n;
        let freq = &mut self.freq[..2 * n];
        // (frequency, literal id, word of the filed mask, bit)
        let mut best: Option<(u32, usize, usize, usize)> = None;
        for (half, bits, base) in [(0, pos, 0), (1, neg, n)] {
            let mut x = bits;
            while x != 0 {
                let b = x.trailing_zeros() as usize;
                x &= x - 1;
                let l = base + b;
                let f = freq[l];
                if !matches!(best, Some((bf, ..)) if f >= bf) {
                    best = Some((f, l, half, b));
                }
                freq[l] = f + 1;
            }
        }
        match best {
            Some((_, key, k, b)) => {
                self.file(key, id);
                self.filed[k] |= 1 << b;
            }
            None => self.empty = Some(self.empty.map_or(cost, |c| c.min(cost))),
        }
    }

    /// Some expanded `e ⊆ cond` whose cost is at most `max_cost`, condition `e` being
    /// `conds[e * s..(e + 1) * s]` (`s = cond.len()`) and its cost `costs[e]`. Adds the number
    /// of candidates visited to `work`. Inlined: on tiny tasks it is called for every
    /// generated condition and usually finds no list to visit, so the call itself cost most.
    #[inline(always)]
    pub fn dominated(
        &self,
        cond: &[u64],
        conds: &[u64],
        costs: &[u64],
        max_cost: u64,
        work: &mut u64,
    ) -> bool {
        if self.empty.is_some_and(|c| c <= max_cost) {
            return true;
        }
        if let (&[p, n], &[filed_p, filed_n]) = (cond, &self.filed[..]) {
            // One word per half (the common small case): scalar masks and subset tests, the
            // same lists in the same order as below.
            for (mut x, base) in [(p & filed_p, 0), (n & filed_n, self.n)] {
                while x != 0 {
                    let list = &self.lists[base + x.trailing_zeros() as usize];
                    x &= x - 1;
                    *work += list.len() as u64;
                    for &e in list {
                        let e = e as usize;
                        if costs[e] <= max_cost
                            && conds[2 * e] & !p == 0
                            && conds[2 * e + 1] & !n == 0
                        {
                            return true;
                        }
                    }
                }
            }
            return false;
        }
        self.dominated_words(cond, conds, costs, max_cost, work)
    }

    /// [`Dominance::dominated`] for conditions of any width.
    #[inline(never)]
    fn dominated_words(
        &self,
        cond: &[u64],
        conds: &[u64],
        costs: &[u64],
        max_cost: u64,
        work: &mut u64,
    ) -> bool {
        let s = cond.len();
        let cond_of = |e: u32| &conds[e as usize * s..(e as usize + 1) * s];
        for (k, (&x, &f)) in cond.iter().zip(self.filed.iter()).enumerate() {
            let mut x = x & f;
            while x != 0 {
                let list = &self.lists[self.literal(k, x.trailing_zeros() as usize)];
                x &= x - 1;
                *work += list.len() as u64;
                if list
                    .iter()
                    .any(|&e| costs[e as usize] <= max_cost && is_subset(cond_of(e), cond))
                {
                    return true;
                }
            }
        }
        false
    }

    /// Files `id` under literal `key`.
    #[inline]
    fn file(&mut self, key: usize, id: u32) {
        let list = &mut self.lists[key];
        let before = list.capacity();
        list.push(id);
        self.list_bytes += (list.capacity() - before) * 4;
    }

    pub fn bytes(&self) -> usize {
        debug_assert_eq!(
            self.list_bytes,
            self.lists.iter().map(|l| l.capacity() * 4).sum::<usize>()
        );
        self.list_bytes + self.freq.capacity() * 4 + self.filed.capacity() * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A condition over `n` atoms (one word per half) and a cost: sparse, so that subsets
    /// occur, with its halves disjoint.
    fn condition(n: usize) -> impl Strategy<Value = Cond> {
        let mask = if n == 64 { u64::MAX } else { (1u64 << n) - 1 };
        let sparse = || (any::<u64>(), any::<u64>()).prop_map(move |(a, b)| a & b & mask);
        (sparse(), sparse(), 0u64..8).prop_map(|(pos, neg, cost)| (pos, neg & !pos, cost))
    }

    /// (true atoms, false atoms, cost) of one condition.
    type Cond = (u64, u64, u64);

    /// Atoms, the conditions inserted in turn, the queries asked before each insertion.
    fn task() -> impl Strategy<Value = (usize, Vec<Cond>, Vec<Cond>)> {
        prop_oneof![1usize..=8, 1usize..=64].prop_flat_map(|n| {
            let c = || proptest::collection::vec(condition(n), 1..32);
            (Just(n), c(), c())
        })
    }

    proptest! {
        /// The one-word fast paths (`insert_one_word`, the scalar loop of `dominated`) file
        /// every condition under the same literal as the general paths, and answer every query
        /// as they do and as a scan of all expanded conditions does, visiting as many
        /// candidates.
        #[test]
        fn one_word_fast_path_agrees_with_the_general_path((n, inserted, queries) in task()) {
            let (mut fast, mut general) = (Dominance::default(), Dominance::default());
            fast.reset(n, 1);
            general.reset(n, 1);
            let (mut conds, mut costs) = (Vec::new(), Vec::new());
            for (i, &(pos, neg, cost)) in inserted.iter().enumerate() {
                for &(qp, qn, max_cost) in &queries {
                    let q = [qp, qn];
                    let (mut fast_work, mut general_work) = (0, 0);
                    let by_fast = fast.dominated(&q, &conds, &costs, max_cost, &mut fast_work);
                    let by_general = general.empty.is_some_and(|c| c <= max_cost)
                        || general.dominated_words(&q, &conds, &costs, max_cost, &mut general_work);
                    let by_scan = (0..costs.len()).any(|e| {
                        costs[e] <= max_cost && conds[2 * e] & !qp == 0 && conds[2 * e + 1] & !qn == 0
                    });
                    prop_assert_eq!(by_fast, by_scan);
                    prop_assert_eq!(by_general, by_scan);
                    prop_assert_eq!(fast_work, general_work);
                }
                fast.insert(i as u32, &[pos, neg], cost);
                general.insert_words(i as u32, &[pos, neg], cost);
                conds.extend([pos, neg]);
                costs.push(cost);
                prop_assert_eq!(&fast.lists, &general.lists);
                prop_assert_eq!(&fast.filed, &general.filed);
                prop_assert_eq!(&fast.freq, &general.freq);
                prop_assert_eq!(fast.empty, general.empty);
            }
        }
    }
}
