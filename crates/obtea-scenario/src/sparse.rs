//! Sparse atom sets for ground actions: a ground action touches a handful of atoms, so its
//! preconditions and effects are sorted atom lists, not bitsets over every atom (which made
//! memory actions × atoms: 100 000 objects with one unary action took 5 GB). States and goal
//! conditions stay bitsets (one per state or goal, atoms bits each); these lists are read
//! against them.

use fixedbitset::FixedBitSet;

/// An atom's index in `Scenario::atoms` (defined here, the lowest layer; `model.rs` re-exports it).
pub type AtomId = u32;

type Literal = obtea_logic::Literal<AtomId>;

/// A set of atoms as a sorted list without duplicates.
#[derive(
    Clone,
    Debug,
    Default,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(transparent)]
pub struct AtomSet(Vec<AtomId>);

impl AtomSet {
    pub fn new() -> Self {
        AtomSet(Vec::new())
    }

    /// The set of the given atoms (any order, duplicates allowed).
    pub fn from_atoms(atoms: impl IntoIterator<Item = AtomId>) -> Self {
        let mut v: Vec<AtomId> = atoms.into_iter().collect();
        v.sort_unstable();
        v.dedup();
        v.shrink_to_fit();
        AtomSet(v)
    }

    /// The atoms of a bitset.
    pub fn from_bitset(bits: &FixedBitSet) -> Self {
        AtomSet(bits.ones().map(|a| a as AtomId).collect())
    }

    /// The set as a bitset over `n_atoms` atoms.
    pub fn to_bitset(&self, n_atoms: usize) -> FixedBitSet {
        let mut b = FixedBitSet::with_capacity(n_atoms);
        self.insert_into(&mut b);
        b
    }

    /// The atoms, ascending.
    pub fn as_slice(&self) -> &[AtomId] {
        &self.0
    }

    /// The atoms, ascending.
    pub fn iter(&self) -> std::iter::Copied<std::slice::Iter<'_, AtomId>> {
        self.0.iter().copied()
    }

    /// The atoms as indices, ascending (the same shape as `FixedBitSet::ones`, so code that
    /// walks an action's atoms reads either form alike).
    pub fn ones(&self) -> impl Iterator<Item = usize> + '_ {
        self.0.iter().map(|&a| a as usize)
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// No atom in the set (`FixedBitSet::is_clear`'s name, for the same reason as `ones`).
    pub fn is_clear(&self) -> bool {
        self.0.is_empty()
    }

    pub fn contains(&self, atom: AtomId) -> bool {
        self.0.binary_search(&atom).is_ok()
    }

    /// Some atom of the set is in `bits`.
    pub fn intersects_bits(&self, bits: &FixedBitSet) -> bool {
        self.ones().any(|a| bits.contains(a))
    }

    /// Every atom of the set is in `bits`.
    pub fn is_subset_of_bits(&self, bits: &FixedBitSet) -> bool {
        self.ones().all(|a| bits.contains(a))
    }

    /// Both sets share an atom (a merge of the two sorted lists).
    pub fn intersects(&self, other: &AtomSet) -> bool {
        let (mut i, mut j) = (0, 0);
        while i < self.0.len() && j < other.0.len() {
            match self.0[i].cmp(&other.0[j]) {
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
                std::cmp::Ordering::Equal => return true,
            }
        }
        false
    }

    /// The atoms of the set that are not in `other`.
    pub fn difference(&self, other: &AtomSet) -> AtomSet {
        AtomSet(self.iter().filter(|&a| !other.contains(a)).collect())
    }

    /// Adds the set's atoms to `bits` (growing it if an atom is beyond its length).
    pub fn insert_into(&self, bits: &mut FixedBitSet) {
        if let Some(&last) = self.0.last() {
            bits.grow(last as usize + 1);
        }
        for a in self.ones() {
            bits.insert(a);
        }
    }

    /// Removes the set's atoms from `bits`.
    pub fn remove_from(&self, bits: &mut FixedBitSet) {
        for a in self.ones() {
            if a < bits.len() {
                bits.set(a, false);
            }
        }
    }
}

impl FromIterator<AtomId> for AtomSet {
    fn from_iter<I: IntoIterator<Item = AtomId>>(iter: I) -> Self {
        AtomSet::from_atoms(iter)
    }
}

impl<'a> IntoIterator for &'a AtomSet {
    type Item = AtomId;
    type IntoIter = std::iter::Copied<std::slice::Iter<'a, AtomId>>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// A conjunction of literals as two sorted atom lists (what must be true, what must be false):
/// a ground action's precondition.
#[derive(
    Clone,
    Debug,
    Default,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    serde::Serialize,
    serde::Deserialize,
)]
pub struct SparseCondition {
    pub pos: AtomSet,
    pub neg: AtomSet,
}

impl SparseCondition {
    pub fn from_literals(literals: &[Literal]) -> Self {
        SparseCondition {
            pos: literals
                .iter()
                .filter(|l| l.positive)
                .map(|l| l.atom)
                .collect(),
            neg: literals
                .iter()
                .filter(|l| !l.positive)
                .map(|l| l.atom)
                .collect(),
        }
    }

    /// Literals sorted by atom, positive before negative for the same atom.
    pub fn literals(&self) -> Vec<Literal> {
        let mut v: Vec<Literal> = self
            .pos
            .iter()
            .map(|atom| Literal {
                atom,
                positive: true,
            })
            .chain(self.neg.iter().map(|atom| Literal {
                atom,
                positive: false,
            }))
            .collect();
        v.sort_by_key(|l| (l.atom, !l.positive));
        v
    }

    pub fn len(&self) -> usize {
        self.pos.len() + self.neg.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pos.is_empty() && self.neg.is_empty()
    }

    /// p and ~p both required.
    pub fn is_contradictory(&self) -> bool {
        self.pos.intersects(&self.neg)
    }

    /// Holds in the state whose true atoms are `state`.
    pub fn holds_in_bits(&self, state: &FixedBitSet) -> bool {
        self.pos.is_subset_of_bits(state) && !self.neg.intersects_bits(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_are_sorted_and_deduplicated() {
        let s = AtomSet::from_atoms([5, 1, 5, 3]);
        assert_eq!(s.as_slice(), &[1, 3, 5]);
        assert!(s.contains(3) && !s.contains(2));
        assert!(s.intersects(&AtomSet::from_atoms([0, 5])));
        assert!(!s.intersects(&AtomSet::from_atoms([0, 2, 4, 6])));
        assert_eq!(s.difference(&AtomSet::from_atoms([3])).as_slice(), &[1, 5]);
    }

    #[test]
    fn bitset_round_trip_and_state_reads() {
        let s = AtomSet::from_atoms([2, 7]);
        let b = s.to_bitset(10);
        assert_eq!(AtomSet::from_bitset(&b), s);
        let mut state = FixedBitSet::with_capacity(4);
        s.insert_into(&mut state);
        assert!(state.len() >= 8 && state.contains(7));
        s.remove_from(&mut state);
        assert!(state.is_clear());
        let c = SparseCondition {
            pos: AtomSet::from_atoms([1]),
            neg: AtomSet::from_atoms([2]),
        };
        let mut st = FixedBitSet::with_capacity(4);
        st.insert(1);
        assert!(c.holds_in_bits(&st));
        st.insert(2);
        assert!(!c.holds_in_bits(&st));
        assert!(!c.is_contradictory());
        assert_eq!(c.literals().len(), 2);
        assert!(SparseCondition::from_literals(&c.literals()) == c);
    }
}
