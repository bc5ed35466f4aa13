//! The landmarks LM-cut found for the states the forward A* evaluated (`astar.rs`), kept so
//! that a successor evaluated later can start from its parent's (incremental LM-cut) and be
//! queued with the bound they give before it is evaluated.
//!
//! Bounded: entries go into two arenas of at most half the bound each; when the one written
//! fills up, the other (the older entries) is emptied and written next. So the most recent
//! evaluations' landmarks are the ones kept, and a successor whose parent's entry is gone is
//! estimated from scratch (admissible either way: only its cost may differ).

use crate::analysis::lmcut::Landmarks;

/// No entry (a state not evaluated, or one whose landmarks were too large to keep).
pub(crate) const NO_ENTRY: u32 = u32::MAX;

pub(crate) struct LandmarkStore {
    arenas: [Arena; 2],
    /// The generation written now, into `arenas[generation % 2]`; an entry is kept while its
    /// generation is this one or the one before.
    generation: u32,
    half_bytes: usize,
    entries: Vec<Entry>,
}

#[derive(Default)]
struct Arena {
    ops: Vec<u32>,
    /// Per cut: end (relative to its entry's first op) and cost, as [`Landmarks::ends`].
    ends: Vec<(u32, u64)>,
}

impl Arena {
    fn bytes(&self) -> usize {
        self.ops.capacity() * 4 + self.ends.capacity() * 16
    }
}

#[derive(Clone, Copy)]
struct Entry {
    generation: u32,
    ops: u32,
    ends: u32,
    cuts: u32,
}

impl LandmarkStore {
    /// A store holding at most about `max_bytes` of landmarks (plus 16 bytes per entry made).
    pub fn new(max_bytes: usize) -> Self {
        LandmarkStore {
            arenas: [Arena::default(), Arena::default()],
            generation: 0,
            half_bytes: max_bytes / 2,
            entries: Vec::new(),
        }
    }

    /// Keeps `lms`; returns the entry's id, or [`NO_ENTRY`] if they alone fill half the bound.
    pub fn put(&mut self, lms: Landmarks<'_>) -> u32 {
        let need = lms.ops.len() * 4 + lms.ends.len() * 16;
        if need > self.half_bytes || self.entries.len() >= NO_ENTRY as usize {
            return NO_ENTRY;
        }
        let written = &self.arenas[self.generation as usize % 2];
        let used = written.ops.len() * 4 + written.ends.len() * 16;
        if used + need > self.half_bytes {
            // The other arena holds the generation before the one written: drop it.
            self.generation += 1;
            let next = &mut self.arenas[self.generation as usize % 2];
            next.ops.clear();
            next.ends.clear();
        }
        let arena = &mut self.arenas[self.generation as usize % 2];
        let entry = Entry {
            generation: self.generation,
            ops: arena.ops.len() as u32,
            ends: arena.ends.len() as u32,
            cuts: lms.ends.len() as u32,
        };
        // Grown by doubling, but never past what half the bound can hold.
        grow_within(&mut arena.ops, lms.ops.len(), self.half_bytes / 4);
        grow_within(&mut arena.ends, lms.ends.len(), self.half_bytes / 16);
        arena.ops.extend_from_slice(lms.ops);
        arena.ends.extend_from_slice(lms.ends);
        self.entries.push(entry);
        (self.entries.len() - 1) as u32
    }

    /// The landmarks of entry `id`, unless it is [`NO_ENTRY`] or was dropped.
    pub fn get(&self, id: u32) -> Option<Landmarks<'_>> {
        let e = *self.entries.get(id as usize)?;
        if e.generation + 1 < self.generation {
            return None;
        }
        let arena = &self.arenas[e.generation as usize % 2];
        let ends = &arena.ends[e.ends as usize..(e.ends + e.cuts) as usize];
        let len = ends.last().map_or(0, |&(end, _)| end as usize);
        Some(Landmarks {
            ops: &arena.ops[e.ops as usize..e.ops as usize + len],
            ends,
        })
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.arenas[0].bytes() + self.arenas[1].bytes() + self.entries.capacity() * 16
    }
}

/// Room in `v` for `extra` more items: double the capacity, but not past `max_len` (unless
/// the items need it).
fn grow_within<T>(v: &mut Vec<T>, extra: usize, max_len: usize) {
    let need = v.len() + extra;
    if need > v.capacity() {
        let want = (2 * v.capacity()).min(max_len).max(need);
        v.reserve_exact(want - v.len());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_two_latest_generations() {
        let ops = [1u32, 2, 3, 4];
        let ends = [(1u32, 5u64), (4, 2)];
        let lms = Landmarks {
            ops: &ops,
            ends: &ends,
        };
        // Room for two entries per arena (each is 4·4 + 2·16 = 48 bytes).
        let mut store = LandmarkStore::new(2 * 96);
        let ids: Vec<u32> = (0..7).map(|_| store.put(lms)).collect();
        // Entries 0–1 in generation 0, 2–3 in 1, 4–5 in 2, 6 in 3: 4, 5 and 6 are kept.
        for (i, &id) in ids.iter().enumerate() {
            match store.get(id) {
                Some(got) => {
                    assert!(i >= 4, "entry {i} should have been dropped");
                    assert_eq!(got.ops, &ops);
                    assert_eq!(got.ends, &ends);
                    let cuts: Vec<(&[u32], u64)> = got.iter().collect();
                    assert_eq!(cuts, vec![(&ops[..1], 5), (&ops[1..], 2)]);
                    assert_eq!(got.total(), 7);
                }
                None => assert!(i < 4, "entry {i} should be kept"),
            }
        }
        assert!(store.get(NO_ENTRY).is_none());
        // Too large for half the bound: not kept.
        let mut small = LandmarkStore::new(40);
        assert_eq!(small.put(lms), NO_ENTRY);
    }
}
