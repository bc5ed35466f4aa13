//! The landmarks LM-cut found for the states the forward A* evaluated (`astar.rs`), kept so
//! that a successor evaluated later can start from its parent's (incremental LM-cut) and be
//! queued with the bound they give before it is evaluated.
//!
//! Bounded: entries go into two arenas of at most half the bound each; when the one written
//! fills up, the other (the older entries) is emptied and written next. So the most recent
//! evaluations' landmarks are the ones kept, and a successor whose parent's entry is gone is
//! estimated from scratch (admissible either way: only its cost may differ).
//!
//! The bound counts each entry at its decoded size (4 bytes an action, 16 a cut), so which
//! entries are kept does not depend on the encoding; an entry is stored compressed, which is
//! what most of a long search's memory was (hiking p04: 82 MB of 78 MB peak RSS's search
//! bytes were landmarks, about 1 KB a state). Each cut is its length and cost, then its actions
//! sorted, as LEB128 varints of the differences: about one byte an action where cuts are
//! dense in the actions, instead of four. The cuts are sets for every reader (LM-cut takes
//! each cut's cost from each of its actions, the search sums them per action), so the order
//! of the actions inside a cut is not kept.

use crate::analysis::lmcut::Landmarks;

/// No entry (a state not evaluated, or one whose landmarks were too large to keep).
pub(crate) const NO_ENTRY: u32 = u32::MAX;

pub(crate) struct LandmarkStore {
    /// Encoded entries, one arena per generation parity.
    arenas: [Vec<u8>; 2],
    /// Decoded bytes written into each arena: what the bound is measured in.
    used: [usize; 2],
    /// The generation written now, into `arenas[generation % 2]`; an entry is kept while its
    /// generation is this one or the one before.
    generation: u32,
    half_bytes: usize,
    entries: Vec<Entry>,
    /// The last entry [`LandmarkStore::get`] decoded, and a cut being sorted.
    ops: Vec<u32>,
    ends: Vec<(u32, u64)>,
    sorted: Vec<u32>,
}

#[derive(Clone, Copy)]
struct Entry {
    generation: u32,
    /// Its first byte in its arena.
    start: u32,
}

impl LandmarkStore {
    /// A store holding at most about `max_bytes` of landmarks, counted decoded (plus 8 bytes
    /// per entry made).
    pub fn new(max_bytes: usize) -> Self {
        LandmarkStore {
            arenas: [Vec::new(), Vec::new()],
            used: [0, 0],
            generation: 0,
            half_bytes: max_bytes / 2,
            entries: Vec::new(),
            ops: Vec::new(),
            ends: Vec::new(),
            sorted: Vec::new(),
        }
    }

    /// Keeps `lms`; returns the entry's id, or [`NO_ENTRY`] if they alone fill half the bound.
    pub fn put(&mut self, lms: Landmarks<'_>) -> u32 {
        let need = lms.ops.len() * 4 + lms.ends.len() * 16;
        if need > self.half_bytes || self.entries.len() >= NO_ENTRY as usize {
            return NO_ENTRY;
        }
        if self.used[self.generation as usize % 2] + need > self.half_bytes {
            // The other arena holds the generation before the one written: drop it.
            self.generation += 1;
            let k = self.generation as usize % 2;
            self.arenas[k].clear();
            self.used[k] = 0;
        }
        let k = self.generation as usize % 2;
        let arena = &mut self.arenas[k];
        // Offsets are u32: an arena past 4 GiB (far over any bound this search uses) keeps no
        // more.
        let Ok(start) = u32::try_from(arena.len()) else {
            return NO_ENTRY;
        };
        self.used[k] += need;
        let entry = Entry {
            generation: self.generation,
            start,
        };
        // Grown by doubling, but never past what half the bound can hold (unless it needs it).
        let room = need + 10;
        if arena.len() + room > arena.capacity() {
            let want = (2 * arena.capacity())
                .min(self.half_bytes)
                .max(arena.len() + room);
            arena.reserve_exact(want - arena.len());
        }
        put_varint(arena, lms.ends.len() as u64);
        for (ops, cost) in lms.iter() {
            put_varint(arena, ops.len() as u64);
            put_varint(arena, cost);
            self.sorted.clear();
            self.sorted.extend_from_slice(ops);
            self.sorted.sort_unstable();
            let mut last = 0u32;
            for &o in &self.sorted {
                put_varint(arena, u64::from(o - last));
                last = o;
            }
        }
        self.entries.push(entry);
        (self.entries.len() - 1) as u32
    }

    /// The landmarks of entry `id`, unless it is [`NO_ENTRY`] or was dropped (each cut's
    /// actions in ascending order).
    pub fn get(&mut self, id: u32) -> Option<Landmarks<'_>> {
        let e = *self.entries.get(id as usize)?;
        if e.generation + 1 < self.generation {
            return None;
        }
        let arena = &self.arenas[e.generation as usize % 2];
        let mut at = e.start as usize;
        self.ops.clear();
        self.ends.clear();
        let cuts = get_varint(arena, &mut at);
        for _ in 0..cuts {
            let len = get_varint(arena, &mut at);
            let cost = get_varint(arena, &mut at);
            let mut op = 0u64;
            for _ in 0..len {
                op += get_varint(arena, &mut at);
                self.ops.push(op as u32);
            }
            self.ends.push((self.ops.len() as u32, cost));
        }
        Some(Landmarks {
            ops: &self.ops,
            ends: &self.ends,
        })
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.arenas[0].capacity()
            + self.arenas[1].capacity()
            + self.entries.capacity() * 8
            + (self.ops.capacity() + self.sorted.capacity()) * 4
            + self.ends.capacity() * 16
    }
}

/// Appends `x` as an LEB128 varint (7 bits a byte, low first, high bit: more follow).
fn put_varint(out: &mut Vec<u8>, mut x: u64) {
    while x >= 0x80 {
        out.push((x as u8) | 0x80);
        x >>= 7;
    }
    out.push(x as u8);
}

/// The varint at `*at` in `bytes` (written by [`put_varint`]); moves `*at` past it.
fn get_varint(bytes: &[u8], at: &mut usize) -> u64 {
    let mut x = 0u64;
    let mut shift = 0;
    while let Some(&b) = bytes.get(*at) {
        *at += 1;
        x |= u64::from(b & 0x7f) << shift;
        if b & 0x80 == 0 {
            break;
        }
        shift += 7;
    }
    x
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

    #[test]
    fn entries_come_back_as_sets_of_the_same_cuts_and_costs() {
        // Unsorted cuts, actions past one and two varint bytes, costs past u32, an empty
        // entry (a goal state's) between.
        let ops = [900u32, 3, 70_000, 5, 1 << 30, 0, 128];
        let ends = [(3u32, 1u64), (4, u64::MAX / 3), (7, 1)];
        let mut store = LandmarkStore::new(1 << 20);
        let a = store.put(Landmarks {
            ops: &ops,
            ends: &ends,
        });
        let none = store.put(Landmarks {
            ops: &[],
            ends: &[],
        });
        let got = store.get(a).expect("kept");
        let cuts: Vec<(Vec<u32>, u64)> = got.iter().map(|(o, c)| (o.to_vec(), c)).collect();
        assert_eq!(
            cuts,
            vec![
                (vec![3, 900, 70_000], 1),
                (vec![5], u64::MAX / 3),
                (vec![0, 128, 1 << 30], 1)
            ]
        );
        assert_eq!(got.total(), 2 + u64::MAX / 3);
        let empty = store.get(none).expect("kept");
        assert!(empty.ops.is_empty() && empty.ends.is_empty());
        // Dense cuts (a cut's actions close together) take about a byte an action.
        let dense: Vec<u32> = (0..400).map(|i| 2 * i + 1000).collect();
        let ends = [(200u32, 1u64), (400, 1)];
        let before = store.arenas[0].len();
        store.put(Landmarks {
            ops: &dense,
            ends: &ends,
        });
        assert!(store.arenas[0].len() - before < 420);
    }
}
