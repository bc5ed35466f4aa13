//! Packed states for the forward A* (`astar.rs`): the projection's atoms split into groups of
//! which at most one is true in any state reachable from the start, each group one field of
//! ⌈log₂(k + 1)⌉ bits (0: none of its k atoms, j: its j-th) — Fast Downward's finite-domain
//! variables, found here as a greedy clique cover of the h² mutexes the projection already
//! proves (`analysis/reach.rs`). A group of one atom is one bit, so without mutexes (or where
//! there are none) the packed state is the bitset itself, in as many words or fewer.
//!
//! Fields never straddle a word, so reading one is a shift and a mask. The h² mutexes are
//! sound for the states the search generates (all reachable from the projection's start); if
//! a state ever held two atoms of one group, [`Packing::pack`] says so instead of writing a
//! wrong state, and the search starts again with one bit an atom ([`Packing::identity`]).

use crate::bits::{get, ones, set};
use crate::context::Projection;

/// One group's field.
#[derive(Clone, Copy)]
struct Field {
    word: u32,
    shift: u32,
    mask: u64,
    /// Its atoms: `members[first..first + len]`, the j-th coded j + 1.
    first: u32,
}

pub(crate) struct Packing {
    /// Words of a packed state.
    pub words: usize,
    fields: Vec<Field>,
    members: Vec<u32>,
    /// Per atom: its field and its code in it.
    at: Vec<(u32, u64)>,
}

impl Packing {
    /// The packing of `proj`'s states: a greedy clique cover of its h² mutexes among the atoms
    /// h¹ reaches (each other atom, never true, is a group of its own), in atom order.
    pub fn new(proj: &Projection) -> Self {
        let n = proj.atoms.len();
        let Some(mutex) = &proj.mutex else {
            return Self::identity(n);
        };
        let mut groups: Vec<Vec<u32>> = Vec::new();
        let mut free = vec![0u64; n.div_ceil(64)];
        for p in 0..n {
            if get(&proj.reachable, p) {
                set(&mut free, p);
            }
        }
        let mut cand = vec![0u64; free.len()];
        for p in 0..n {
            if !get(&free, p) {
                if !get(&proj.reachable, p) {
                    groups.push(vec![p as u32]);
                }
                continue;
            }
            free[p / 64] &= !(1 << (p % 64));
            let mut group = vec![p as u32];
            cand.fill(0);
            for ((c, f), m) in cand.iter_mut().zip(&free).zip(mutex.row(p)) {
                *c = f & m;
            }
            loop {
                let Some(q) = ones(&cand).next() else {
                    break;
                };
                group.push(q as u32);
                free[q / 64] &= !(1 << (q % 64));
                for (c, m) in cand.iter_mut().zip(mutex.row(q)) {
                    *c &= m;
                }
                cand[q / 64] &= !(1 << (q % 64));
            }
            groups.push(group);
        }
        Self::from_groups(n, &groups)
    }

    /// One bit an atom.
    pub fn identity(n: usize) -> Self {
        let groups: Vec<Vec<u32>> = (0..n as u32).map(|p| vec![p]).collect();
        Self::from_groups(n, &groups)
    }

    fn from_groups(n: usize, groups: &[Vec<u32>]) -> Self {
        let mut fields = Vec::with_capacity(groups.len());
        let mut members = Vec::with_capacity(n);
        let mut at = vec![(0u32, 0u64); n];
        let (mut word, mut shift) = (0u32, 0u32);
        for g in groups {
            // k atoms and "none": k + 1 codes (k < 2³²: fits in at most 33 bits).
            let bits = 64 - (g.len() as u64).leading_zeros();
            if shift + bits > 64 {
                (word, shift) = (word + 1, 0);
            }
            let f = fields.len() as u32;
            for (j, &p) in g.iter().enumerate() {
                at[p as usize] = (f, j as u64 + 1);
            }
            fields.push(Field {
                word,
                shift,
                mask: u64::MAX >> (64 - bits),
                first: members.len() as u32,
            });
            members.extend_from_slice(g);
            shift += bits;
        }
        let words = if shift == 0 { word } else { word + 1 } as usize;
        Packing {
            words: words.max(1),
            fields,
            members,
            at,
        }
    }

    /// Writes `state` (projection words) packed into `out` (`self.words` words); false if two
    /// of its atoms share a field (then `out` is not a state).
    pub fn pack(&self, state: &[u64], out: &mut [u64]) -> bool {
        out.fill(0);
        for p in ones(state) {
            let (f, code) = self.at[p];
            let field = self.fields[f as usize];
            let w = &mut out[field.word as usize];
            if *w >> field.shift & field.mask != 0 {
                return false;
            }
            *w |= code << field.shift;
        }
        true
    }

    /// Writes the state `packed` into `out` (projection words).
    pub fn unpack(&self, packed: &[u64], out: &mut [u64]) {
        out.fill(0);
        for field in &self.fields {
            let code = packed[field.word as usize] >> field.shift & field.mask;
            if code != 0 {
                let p = self.members[(field.first as u64 + code - 1) as usize];
                set(out, p as usize);
            }
        }
    }

    pub fn bytes(&self) -> usize {
        self.fields.capacity() * std::mem::size_of::<Field>()
            + self.members.capacity() * 4
            + self.at.capacity() * 16
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_pack_into_their_fields_and_back() {
        // Atoms 0–2 one group (3 atoms + none: 2 bits), 3 alone, 4–68 a group of 65 (7
        // bits), 69 alone: 12 bits, one word.
        let n = 70;
        let mut groups = vec![vec![0, 1, 2], vec![3], (4..69).collect::<Vec<u32>>()];
        groups.push(vec![69]);
        let p = Packing::from_groups(n, &groups);
        assert_eq!(p.words, 1);
        let mut state = vec![0u64; 2];
        let (mut packed, mut back) = (vec![0u64; 1], vec![0u64; 2]);
        for atoms in [vec![], vec![2, 3, 68, 69], vec![0, 4], vec![1, 40]] {
            state.fill(0);
            for &a in &atoms {
                set(&mut state, a);
            }
            assert!(p.pack(&state, &mut packed));
            p.unpack(&packed, &mut back);
            assert_eq!(back, state, "{atoms:?}");
        }
        // Two atoms of one group: refused.
        set(&mut state, 0);
        assert!(!p.pack(&state, &mut packed));
        // One bit an atom: 130 atoms take three words, every subset packs.
        let id = Packing::identity(130);
        assert_eq!(id.words, 3);
        let all = vec![u64::MAX, u64::MAX, 3];
        let mut packed = vec![0u64; 3];
        assert!(id.pack(&all, &mut packed));
        let mut back = vec![0u64; 3];
        id.unpack(&packed, &mut back);
        assert_eq!(back, all);
    }

    #[test]
    fn fields_do_not_straddle_words() {
        // 21 groups of 7 atoms (3 bits each): 21 fit in a word (63 bits), the 22nd opens the
        // next.
        let groups: Vec<Vec<u32>> = (0..22).map(|g| (7 * g..7 * g + 7).collect()).collect();
        let p = Packing::from_groups(154, &groups);
        assert_eq!(p.words, 2);
        let mut state = vec![0u64; 3];
        for g in 0..22 {
            set(&mut state, 7 * g + 6);
        }
        let (mut packed, mut back) = (vec![0u64; 2], vec![0u64; 3]);
        assert!(p.pack(&state, &mut packed));
        p.unpack(&packed, &mut back);
        assert_eq!(back, state);
    }
}
