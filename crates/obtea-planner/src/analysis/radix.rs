//! A monotone priority queue over `u64` keys (a radix heap): pops in ascending key as long as no
//! key pushed is below the last one popped, which holds for Dijkstra-style h_max computations
//! with non-negative costs. Amortised O(log C) per item with no comparisons between items, and
//! all storage reused between runs. Among equal keys the most recently pushed pops first (like
//! Fast Downward's bucket queue), which is what LM-cut's tie-breaking sees.

pub(crate) struct RadixHeap<T: Copy> {
    /// Bucket 0: keys equal to `last`; bucket i ≥ 1: keys whose highest bit differing from
    /// `last` is bit i − 1.
    buckets: [Vec<(u64, T)>; 65],
    last: u64,
    len: usize,
}

impl<T: Copy> RadixHeap<T> {
    pub fn new() -> Self {
        RadixHeap {
            buckets: std::array::from_fn(|_| Vec::new()),
            last: 0,
            len: 0,
        }
    }

    pub fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.last = 0;
        self.len = 0;
    }

    #[inline]
    fn bucket(last: u64, key: u64) -> usize {
        (64 - (key ^ last).leading_zeros()) as usize
    }

    /// Pushes `item` with `key`, which must not be below the last key popped (checked in
    /// debug builds; in release a lower key is treated as the last one, never lost).
    #[inline]
    pub fn push(&mut self, key: u64, item: T) {
        debug_assert!(key >= self.last, "radix heap: key below the last popped");
        let key = key.max(self.last);
        self.buckets[Self::bucket(self.last, key)].push((key, item));
        self.len += 1;
    }

    #[inline]
    pub fn pop(&mut self) -> Option<(u64, T)> {
        if self.len == 0 {
            return None;
        }
        if self.buckets[0].is_empty() {
            let i = (1..65)
                .find(|&i| !self.buckets[i].is_empty())
                .expect("len > 0");
            let new_last = self.buckets[i]
                .iter()
                .map(|e| e.0)
                .min()
                .expect("non-empty");
            self.last = new_last;
            // Redistribute: every key in bucket i now falls in a lower bucket.
            let mut moved = std::mem::take(&mut self.buckets[i]);
            for &(k, it) in &moved {
                self.buckets[Self::bucket(new_last, k)].push((k, it));
            }
            moved.clear();
            self.buckets[i] = moved;
        }
        self.len -= 1;
        self.buckets[0].pop()
    }

    pub fn bytes(&self) -> usize {
        self.buckets
            .iter()
            .map(|b| b.capacity() * std::mem::size_of::<(u64, T)>())
            .sum()
    }
}
