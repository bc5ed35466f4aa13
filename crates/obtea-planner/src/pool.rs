//! Per-thread pools of the backward search's buffers (condition arena, tables, queue, index
//! lists). On a tiny task a `plan()` call is a few expansions, and allocating and freeing a
//! dozen vectors and tables per search cost more than the search; a [`Reused`] buffer is taken
//! from its thread's pool (or made empty) and given back, cleared, when dropped, on every exit
//! path. Buffers that grew past [`RETAIN_BYTES`] are freed instead, so a large search never
//! leaves memory pinned in a thread; each pool keeps at most [`PER_KIND`] buffers.

use hashbrown::HashTable;
use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Largest buffer (bytes of capacity) a thread keeps for its next search.
const RETAIN_BYTES: usize = 256 << 10;
/// Buffers of one kind a thread keeps.
const PER_KIND: usize = 8;

/// A priority queue of (priority, insertion order), as the searches use.
pub(crate) type Queue = BinaryHeap<Reverse<(u64, u32)>>;

#[derive(Default)]
pub(crate) struct Pools {
    u64s: Vec<Vec<u64>>,
    u32s: Vec<Vec<u32>>,
    lists: Vec<Vec<Vec<u32>>>,
    tables: Vec<HashTable<u32>>,
    queues: Vec<Queue>,
}

thread_local! {
    static POOLS: RefCell<Pools> = RefCell::new(Pools::default());
}

/// A buffer kind a pool holds.
pub(crate) trait Poolable: Default {
    fn slot(pools: &mut Pools) -> &mut Vec<Self>;
    /// Empties it, keeping its capacity.
    fn reset(&mut self);
    /// Approximate bytes of capacity held.
    fn bytes(&self) -> usize;
}

impl Poolable for Vec<u64> {
    fn slot(pools: &mut Pools) -> &mut Vec<Self> {
        &mut pools.u64s
    }
    fn reset(&mut self) {
        self.clear();
    }
    fn bytes(&self) -> usize {
        self.capacity() * 8
    }
}

impl Poolable for Vec<u32> {
    fn slot(pools: &mut Pools) -> &mut Vec<Self> {
        &mut pools.u32s
    }
    fn reset(&mut self) {
        self.clear();
    }
    fn bytes(&self) -> usize {
        self.capacity() * 4
    }
}

/// Lists of ids: the lists themselves stay (emptied), so their buffers are reused too.
impl Poolable for Vec<Vec<u32>> {
    fn slot(pools: &mut Pools) -> &mut Vec<Self> {
        &mut pools.lists
    }
    fn reset(&mut self) {
        self.iter_mut().for_each(Vec::clear);
    }
    fn bytes(&self) -> usize {
        self.capacity() * 24 + self.iter().map(|l| l.capacity() * 4).sum::<usize>()
    }
}

impl Poolable for HashTable<u32> {
    fn slot(pools: &mut Pools) -> &mut Vec<Self> {
        &mut pools.tables
    }
    fn reset(&mut self) {
        self.clear();
    }
    fn bytes(&self) -> usize {
        self.capacity() * 5
    }
}

impl Poolable for Queue {
    fn slot(pools: &mut Pools) -> &mut Vec<Self> {
        &mut pools.queues
    }
    fn reset(&mut self) {
        self.clear();
    }
    fn bytes(&self) -> usize {
        self.capacity() * 16
    }
}

/// A buffer from the thread's pool, empty, returned to it on drop.
pub(crate) struct Reused<T: Poolable>(T);

impl<T: Poolable> Reused<T> {
    pub fn take() -> Self {
        // A thread being torn down, or a pool already borrowed, just gives a new buffer.
        let pooled = POOLS
            .try_with(|p| {
                p.try_borrow_mut()
                    .ok()
                    .and_then(|mut p| T::slot(&mut p).pop())
            })
            .ok()
            .flatten();
        Reused(pooled.unwrap_or_default())
    }
}

impl<T: Poolable> std::ops::Deref for Reused<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.0
    }
}

impl<T: Poolable> std::ops::DerefMut for Reused<T> {
    fn deref_mut(&mut self) -> &mut T {
        &mut self.0
    }
}

impl<T: Poolable> Drop for Reused<T> {
    fn drop(&mut self) {
        let mut v = std::mem::take(&mut self.0);
        if v.bytes() > RETAIN_BYTES {
            return;
        }
        v.reset();
        let _ = POOLS.try_with(|p| {
            if let Ok(mut p) = p.try_borrow_mut() {
                let slot = T::slot(&mut p);
                if slot.len() < PER_KIND {
                    slot.push(v);
                }
            }
        });
    }
}
