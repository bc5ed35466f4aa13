//! Comparing an answer's goal with the reference: the paper's literal containment (IA) and
//! propositional equivalence over ground atoms (IA≡).

use obtea_logic::Literal;
use obtea_scenario::{AtomId, Goal};
use std::collections::BTreeSet;

type Dnf = obtea_logic::Dnf<AtomId>;

/// Reference literals ⊆ answer literals (the source repository's IA).
pub fn ia_paper(reference: &Goal, answer: &Goal) -> bool {
    let lits = |d: &Dnf| {
        d.terms
            .iter()
            .flatten()
            .copied()
            .collect::<BTreeSet<Literal<AtomId>>>()
    };
    lits(&reference.dnf).is_subset(&lits(&answer.dnf))
}

/// Logical equivalence of two DNFs, by Shannon expansion over their atoms. `None` when the
/// search exceeds `budget` recursive calls (never for goals of the dataset's size).
pub fn equivalent(a: &Dnf, b: &Dnf, budget: usize) -> Option<bool> {
    fn constant(d: &[Vec<Literal<AtomId>>]) -> Option<bool> {
        if d.is_empty() {
            Some(false)
        } else if d.iter().any(|t| t.is_empty()) {
            Some(true)
        } else {
            None
        }
    }
    fn restrict(
        d: &[Vec<Literal<AtomId>>],
        atom: AtomId,
        value: bool,
    ) -> Vec<Vec<Literal<AtomId>>> {
        d.iter()
            .filter(|t| !t.iter().any(|l| l.atom == atom && l.positive != value))
            .map(|t| t.iter().filter(|l| l.atom != atom).copied().collect())
            .collect()
    }
    fn first_atom(a: &[Vec<Literal<AtomId>>], b: &[Vec<Literal<AtomId>>]) -> Option<AtomId> {
        a.iter().chain(b).flatten().map(|l| l.atom).min()
    }
    fn go(
        a: &[Vec<Literal<AtomId>>],
        b: &[Vec<Literal<AtomId>>],
        budget: &mut usize,
    ) -> Option<bool> {
        if *budget == 0 {
            return None;
        }
        *budget -= 1;
        if let (Some(x), Some(y)) = (constant(a), constant(b)) {
            return Some(x == y);
        }
        let mut sa: Vec<Vec<Literal<AtomId>>> = a.to_vec();
        let mut sb: Vec<Vec<Literal<AtomId>>> = b.to_vec();
        sa.sort();
        sb.sort();
        if sa == sb {
            return Some(true);
        }
        let x = first_atom(a, b)?;
        for v in [false, true] {
            if !go(&restrict(a, x, v), &restrict(b, x, v), budget)? {
                return Some(false);
            }
        }
        Some(true)
    }
    let mut budget = budget;
    go(&a.terms, &b.terms, &mut budget)
}

/// Default budget of [`equivalent`].
pub const EQUIVALENCE_BUDGET: usize = 1 << 20;
