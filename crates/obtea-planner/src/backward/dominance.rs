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

    pub fn insert(&mut self, id: u32, cond: &[u64], cost: u64) {
        if let &[pos, neg] = cond {
            return self.insert_one_word(id, pos, neg, cost);
        }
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
