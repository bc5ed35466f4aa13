//! Packed bitsets over a projection's atoms as `u64` words, and the loops over them the
//! analyses and searches share: rows of a pair matrix, bit tests, iteration over ones, and
//! per-item id lists stored flat.

/// Fixed-width bitset rows over atoms, stored flat.
#[derive(Clone, Debug, Default)]
pub(crate) struct BitRows {
    pub words: usize,
    pub data: Vec<u64>,
}

impl BitRows {
    /// `rows` zeroed rows of `words` words, in the buffer it has.
    pub fn reset(&mut self, rows: usize, words: usize) {
        self.words = words;
        self.data.clear();
        self.data.resize(rows * words, 0);
    }
    #[inline]
    pub fn row(&self, r: usize) -> &[u64] {
        &self.data[r * self.words..(r + 1) * self.words]
    }
    #[inline]
    pub fn row_mut(&mut self, r: usize) -> &mut [u64] {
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

/// Calls `f` on every one of a word slice, ascending: the loop form of [`ones`], for the
/// analyses' inner loops (no iterator adapters to step through).
#[inline]
pub(crate) fn for_ones(bits: &[u64], mut f: impl FnMut(usize)) {
    for (w, &word) in bits.iter().enumerate() {
        let mut x = word;
        while x != 0 {
            f(w * 64 + x.trailing_zeros() as usize);
            x &= x - 1;
        }
    }
}

/// Calls `f` on every atom of a scenario bitset, in ascending order, walking its blocks
/// directly: the analyses read every action's four sets, and this is the one place that knows
/// how a scenario stores them. `f` may be called again with an atom it was just called with
/// (see [`Atoms::each_atom`]): every caller marks or ORs, so a repeat changes nothing.
#[inline]
pub(crate) fn for_atoms(bits: &impl Atoms, f: impl FnMut(usize)) {
    bits.each_atom(f)
}

/// A set of atom ids: the scenario's dense bitsets (states, goals) and its sparse lists (ground
/// actions' preconditions and effects).
pub(crate) trait Atoms {
    /// Calls `f` on every atom, ascending; a list of at most four atoms is walked four times
    /// long, its last atom repeated: a loop of the list's own length ends at a different point
    /// for each of the many short lists a call reads, a mispredicted branch each time, which
    /// cost a tiny task more time than the repeats.
    fn each_atom(&self, f: impl FnMut(usize));
}

impl Atoms for fixedbitset::FixedBitSet {
    fn each_atom(&self, mut f: impl FnMut(usize)) {
        const BITS: usize = fixedbitset::Block::BITS as usize;
        for (w, &block) in self.as_slice().iter().enumerate() {
            let mut x = block;
            while x != 0 {
                f(w * BITS + x.trailing_zeros() as usize);
                x &= x - 1;
            }
        }
    }
}

/// Atom lists up to this long are walked this long (see [`Atoms::each_atom`]).
const SHORT_LIST: usize = 4;

impl Atoms for obtea_scenario::AtomSet {
    fn each_atom(&self, mut f: impl FnMut(usize)) {
        let s = self.as_slice();
        if let Some(last) = s.len().checked_sub(1) {
            if last < SHORT_LIST {
                for k in 0..SHORT_LIST {
                    f(s[k.min(last)] as usize);
                }
                return;
            }
        }
        for &a in s {
            f(a as usize);
        }
    }
}

/// The words of one bitset over a projection's atoms. Inline up to 128 atoms: a small
/// projection's actions then cost no allocation at all (a `plan()` call on a tiny task would
/// otherwise spend most of its time in the allocator), larger ones spill to the heap.
pub(crate) type Words = smallvec::SmallVec<[u64; 2]>;

/// The words of a slice as [`Words`]: inline without `SmallVec`'s general copy for the one-
/// and two-word sets of small projections.
#[inline]
pub(crate) fn words_of(x: &[u64]) -> Words {
    match *x {
        [a] => Words::from_buf_and_len([a, 0], 1),
        [a, b] => Words::from_buf([a, b]),
        _ => Words::from_slice(x),
    }
}

/// Lists of ids stored flat (offsets into one vector): two allocations instead of one per
/// list, and cache-friendly walks.
#[derive(Clone, Debug, Default)]
pub(crate) struct IdLists {
    start: Vec<u32>,
    items: Vec<u32>,
}

impl IdLists {
    /// `n` lists: list `l` holds, ascending, every `i` whose `sets[i]` contains `l` (no
    /// intermediate vector per list: one pass counts, one fills), in the buffers `self` has.
    pub fn fill_inverse<'a>(&mut self, n: usize, sets: impl Iterator<Item = &'a [u64]> + Clone) {
        let (start, items) = (&mut self.start, &mut self.items);
        start.clear();
        start.resize(n + 2, 0);
        for set in sets.clone() {
            for_ones(set, |l| start[l + 2] += 1);
        }
        for l in 2..n + 2 {
            start[l] += start[l - 1];
        }
        // start[l + 1] is list l's write cursor; once filled it is list l's end.
        items.clear();
        items.resize(start[n + 1] as usize, 0);
        for (i, set) in sets.enumerate() {
            for_ones(set, |l| {
                items[start[l + 1] as usize] = i as u32;
                start[l + 1] += 1;
            });
        }
        start.pop();
    }
    /// [`IdLists::fill_inverse`] for sets of one word (`n` ≤ 64 lists): counts and cursors in
    /// a local array, each set a scalar.
    pub fn fill_inverse_word(&mut self, n: usize, sets: impl Iterator<Item = u64> + Clone) {
        assert!(n <= 64, "one word holds at most 64 lists");
        // cur[l + 1] counts list l; after the prefix sum cur[l] is where list l begins.
        let mut cur = [0u32; 65];
        for x in sets.clone() {
            for_ones(&[x], |l| cur[l + 1] += 1);
        }
        for l in 1..65 {
            cur[l] += cur[l - 1];
        }
        self.start.clear();
        self.start.extend_from_slice(&cur[..=n]);
        let items = &mut self.items;
        items.clear();
        items.resize(cur[64] as usize, 0);
        for (i, x) in sets.enumerate() {
            for_ones(&[x], |l| {
                items[cur[l] as usize] = i as u32;
                cur[l] += 1;
            });
        }
    }
    /// The lists as given, in order (exact capacity, so `bytes` counts what they hold).
    pub fn from_lists(lists: &[Vec<u32>]) -> Self {
        let mut start = Vec::with_capacity(lists.len() + 1);
        let mut items = Vec::with_capacity(lists.iter().map(Vec::len).sum());
        start.push(0);
        for l in lists {
            items.extend_from_slice(l);
            start.push(items.len() as u32);
        }
        IdLists { start, items }
    }
    #[inline]
    pub fn get(&self, i: usize) -> &[u32] {
        &self.items[self.start[i] as usize..self.start[i + 1] as usize]
    }
    pub fn bytes(&self) -> usize {
        (self.start.capacity() + self.items.capacity()) * 4
    }
}

/// Atoms × actions up to which [`Achievers::fill`] moves every bit without testing it.
const BRANCHLESS_BITS: usize = 512;

/// The compact actions that add (or delete) each compact atom, ascending. A projection of at
/// most 64 actions keeps one word per atom (bit i: action i), cheaper to build and to walk than
/// lists; larger ones keep flat lists.
#[derive(Clone, Default)]
pub(crate) struct Achievers {
    lists: IdLists,
    /// One word per atom, when `small`.
    masks: Vec<u64>,
    small: bool,
}

impl Achievers {
    /// Over `n` atoms, from the `count` actions' sets (add or delete) of `words` words each.
    pub fn fill<'a>(
        &mut self,
        n: usize,
        words: usize,
        count: usize,
        sets: impl Iterator<Item = &'a [u64]> + Clone,
    ) {
        self.small = count <= 64;
        if self.small && words == 1 && n * count <= BRANCHLESS_BITS {
            // Few atoms and actions: every (atom, action) bit moved without a test, in loops
            // whose lengths are the same for every action. Walking each set's ones instead
            // ends a loop of a different length per set, a mispredicted branch each time,
            // which on a tiny task cost more time than the extra bit moves.
            self.masks.clear();
            self.masks.resize(n, 0);
            let masks = &mut self.masks[..n];
            for (i, set) in sets.enumerate() {
                let x = set[0];
                for (p, m) in masks.iter_mut().enumerate() {
                    *m |= (x >> p & 1) << i;
                }
            }
        } else if self.small && words == 1 {
            // One word of atoms too (n ≤ 64): the masks in a local array, each set a scalar,
            // no bounds check per bit.
            let mut local = [0u64; 64];
            for (i, set) in sets.enumerate() {
                let mut x = set[0];
                while x != 0 {
                    local[x.trailing_zeros() as usize & 63] |= 1 << i;
                    x &= x - 1;
                }
            }
            self.masks.clear();
            self.masks.extend_from_slice(&local[..n]);
        } else if self.small {
            let masks = &mut self.masks;
            masks.clear();
            masks.resize(n, 0);
            for (i, set) in sets.enumerate() {
                for_ones(set, |p| masks[p] |= 1 << i);
            }
        } else if words == 1 {
            self.lists.fill_inverse_word(n, sets.map(|s| s[0]));
        } else {
            self.lists.fill_inverse(n, sets);
        }
    }

    /// The achievers as one word per atom, when there are at most 64 actions.
    #[inline]
    pub fn masks(&self) -> Option<&[u64]> {
        self.small.then_some(&self.masks[..])
    }

    /// The achievers of `p`, ascending, when [`Achievers::masks`] is `None`.
    #[inline]
    pub fn list(&self, p: usize) -> &[u32] {
        self.lists.get(p)
    }

    pub fn bytes(&self) -> usize {
        self.lists.bytes() + self.masks.capacity() * 8
    }
}
