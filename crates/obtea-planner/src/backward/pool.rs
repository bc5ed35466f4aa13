//! Per-thread spares of the backward search's buffers (condition arena, tables, queue, index
//! lists). On a tiny task a `plan()` call is a few expansions, and allocating and freeing a
//! dozen vectors and tables per search cost more than the search; taking a dozen buffers from
//! per-kind pools one by one still cost a thread-local look-up and a borrow each way per
//! buffer. So a search's buffers travel together as one [`Recycle`] kit: taken from its
//! thread's spare in one step (or made empty) and given back in one step by a [`Pooled`] guard,
//! on every exit path. Buffers that grew past [`RETAIN_BYTES`] are freed instead of kept, so a
//! large search never leaves memory pinned in a thread; a thread keeps one kit.

use hashbrown::HashTable;
use std::cell::Cell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::thread::LocalKey;

/// Largest buffer (bytes of capacity) a thread keeps for its next search.
pub(crate) const RETAIN_BYTES: usize = 256 << 10;

/// The backward search's priority queue of (priority, insertion order): pops the least pair.
/// Up to [`FEW`] items it is an unsorted list popped by a scan (a tiny task's search queues a
/// dozen conditions, where a binary heap's sift costs more than the scan); past that, a binary
/// heap. The two are never both non-empty, and both pop the least pair, so the order is the
/// same whichever holds the items.
#[derive(Default)]
pub(crate) struct Queue {
    few: Vec<(u64, u32)>,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
}

/// Items the scanned list holds before they move to the heap.
const FEW: usize = 16;

impl Queue {
    #[inline]
    pub fn push(&mut self, item: (u64, u32)) {
        if self.heap.is_empty() && self.few.len() < FEW {
            self.few.push(item);
        } else {
            self.heap.extend(self.few.drain(..).map(Reverse));
            self.heap.push(Reverse(item));
        }
    }

    #[inline]
    pub fn pop(&mut self) -> Option<(u64, u32)> {
        if self.few.is_empty() {
            return self.heap.pop().map(|Reverse(x)| x);
        }
        let mut best = 0;
        for (i, x) in self.few.iter().enumerate().skip(1) {
            if *x < self.few[best] {
                best = i;
            }
        }
        Some(self.few.swap_remove(best))
    }

    pub fn reserve(&mut self, n: usize) {
        self.few.reserve(n.min(FEW));
    }

    pub fn capacity(&self) -> usize {
        self.few.capacity() + self.heap.capacity()
    }
}

/// A buffer a kit holds.
pub(crate) trait Poolable: Default {
    /// Empties it, keeping its capacity.
    fn reset(&mut self);
    /// Approximate bytes of capacity held.
    fn bytes(&self) -> usize;
    /// Emptied for the next search, or freed if it grew past [`RETAIN_BYTES`].
    fn keep_or_free(&mut self) {
        if self.bytes() > RETAIN_BYTES {
            *self = Self::default();
        } else {
            self.reset();
        }
    }
}

impl<T> Poolable for Vec<T> {
    fn reset(&mut self) {
        self.clear();
    }
    fn bytes(&self) -> usize {
        self.capacity() * std::mem::size_of::<T>()
    }
}

impl Poolable for HashTable<u32> {
    fn reset(&mut self) {
        self.clear();
    }
    fn bytes(&self) -> usize {
        self.capacity() * 5
    }
}

impl Poolable for Queue {
    fn reset(&mut self) {
        self.few.clear();
        self.heap.clear();
    }
    fn bytes(&self) -> usize {
        self.capacity() * 16
    }
}

/// A set of buffers one search uses together, with its thread's spare.
pub(crate) trait Recycle: Default + 'static {
    /// The thread's spare kit.
    fn spare() -> &'static LocalKey<Cell<Option<Box<Self>>>>;
    /// Empties (or frees, past [`RETAIN_BYTES`]) every buffer, for the next search.
    fn recycle(&mut self);
}

/// A kit from the thread's spare (or a new one), given back to it on drop.
pub(crate) struct Pooled<T: Recycle>(Option<Box<T>>);

impl<T: Recycle> Pooled<T> {
    pub fn take() -> Self {
        // A thread being torn down, or a spare already taken (a nested search), just gives a
        // new kit.
        let spare = T::spare().try_with(Cell::take).ok().flatten();
        Pooled(Some(spare.unwrap_or_default()))
    }
}

impl<T: Recycle> std::ops::Deref for Pooled<T> {
    type Target = T;
    fn deref(&self) -> &T {
        self.0.as_ref().expect("taken only on drop")
    }
}

impl<T: Recycle> std::ops::DerefMut for Pooled<T> {
    fn deref_mut(&mut self) -> &mut T {
        self.0.as_mut().expect("taken only on drop")
    }
}

impl<T: Recycle> Drop for Pooled<T> {
    fn drop(&mut self) {
        if let Some(mut kit) = self.0.take() {
            kit.recycle();
            let _ = T::spare().try_with(|s| s.set(Some(kit)));
        }
    }
}
