//! Ground actions whose preconditions can never hold together, found by single-predicate
//! invariants, so that grounding drops them as Fast Downward's translator drops operators with
//! mutex preconditions.
//!
//! An invariant here is a predicate `p` with one *counted* argument position (or all positions
//! counted): in every reachable state, at most one true atom of `p` has given values at the other
//! positions. Scanalyzer's `(on ?car ?segment)` is one (a car is on one segment), and
//! `analyze-2(s1, s2, c, c)` — the same car on two segments — is never applicable. Without it the
//! relaxed task the heuristics see has such actions, which weakens them.
//!
//! The invariants are proved by induction over the ground actions relaxed reachability found
//! (a superset of the actions applicable in a reachable state): a candidate holds in the initial
//! state, and every action whose preconditions agree with all candidates kept adds, per group,
//! at most one atom it did not require, and only while deleting the group's required atom. The
//! candidates are refined to a greatest fixpoint (dropping one may make more actions applicable),
//! so the set kept is inductive as a whole. Invariants spanning several predicates (a package is
//! `at` a place or `in` a truck) are beyond this check; it only ever drops actions that no
//! reachable state allows, so plans and their costs are unchanged.

use crate::objects::ObjId;
use std::collections::HashMap;

/// A ground action's atoms as ids of reached facts.
pub(crate) struct ActAtoms {
    /// Positive preconditions.
    pub pre: Vec<u32>,
    pub add: Vec<u32>,
    /// Deletes (an atom that is also added stays true: an add wins).
    pub del: Vec<u32>,
}

/// A candidate invariant: a predicate and its counted position (`None`: all positions).
#[derive(Clone, Copy, PartialEq, Eq)]
struct Cand {
    pred: u32,
    counted: Option<usize>,
}

impl Cand {
    /// The group an atom of the predicate belongs to: its arguments outside the counted position.
    fn key(self, args: &[ObjId]) -> Vec<ObjId> {
        match self.counted {
            None => vec![],
            Some(c) => args
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != c)
                .map(|(_, &a)| a)
                .collect(),
        }
    }
}

/// Per ground action, whether its preconditions agree with the invariants found (see the module
/// doc); `atoms` are the reached facts, of which the first `n_init` are the initial state.
pub(crate) fn consistent(
    atoms: &[(u32, Box<[ObjId]>)],
    n_init: usize,
    acts: &[ActAtoms],
) -> Vec<bool> {
    // Candidates per fluent predicate (one added by some action), each with a flag: still kept.
    let mut cands: HashMap<u32, Vec<(Cand, bool)>> = HashMap::new();
    for a in acts {
        for &x in &a.add {
            let (pred, args) = &atoms[x as usize];
            cands.entry(*pred).or_insert_with(|| {
                std::iter::once(None)
                    .chain((0..args.len()).map(Some))
                    .map(|counted| {
                        let c = Cand {
                            pred: *pred,
                            counted,
                        };
                        (c, holds_initially(c, &atoms[..n_init]))
                    })
                    .collect()
            });
        }
    }
    loop {
        let mut dropped = false;
        let applicable: Vec<&ActAtoms> = acts.iter().filter(|a| agrees(a, atoms, &cands)).collect();
        for a in applicable {
            let mut preds: Vec<u32> = a.add.iter().map(|&x| atoms[x as usize].0).collect();
            preds.sort_unstable();
            preds.dedup();
            for p in preds {
                for (c, kept) in cands.get_mut(&p).into_iter().flatten() {
                    if *kept && !preserves(a, atoms, *c) {
                        *kept = false;
                        dropped = true;
                    }
                }
            }
        }
        if !dropped {
            break;
        }
    }
    acts.iter().map(|a| agrees(a, atoms, &cands)).collect()
}

fn holds_initially(c: Cand, init: &[(u32, Box<[ObjId]>)]) -> bool {
    let mut seen = std::collections::HashSet::new();
    init.iter()
        .filter(|(p, _)| *p == c.pred)
        .all(|(_, args)| seen.insert(c.key(args)))
}

/// Whether no two distinct required atoms fall in one group of a kept candidate.
fn agrees(
    a: &ActAtoms,
    atoms: &[(u32, Box<[ObjId]>)],
    cands: &HashMap<u32, Vec<(Cand, bool)>>,
) -> bool {
    a.pre.iter().enumerate().all(|(i, &x)| {
        let (p, xa) = &atoms[x as usize];
        a.pre[i + 1..].iter().all(|&y| {
            let (q, ya) = &atoms[y as usize];
            p != q
                || x == y
                || cands
                    .get(p)
                    .into_iter()
                    .flatten()
                    .all(|&(c, kept)| !kept || c.key(xa) != c.key(ya))
        })
    })
}

/// Whether the action (its preconditions agreeing with the invariants) keeps at most one atom
/// per group of `c` true.
fn preserves(a: &ActAtoms, atoms: &[(u32, Box<[ObjId]>)], c: Cand) -> bool {
    let of_pred = |x: &u32| atoms[*x as usize].0 == c.pred;
    let mut new_keys: Vec<Vec<ObjId>> = Vec::new();
    for x in a.add.iter().filter(|x| of_pred(x) && !a.pre.contains(x)) {
        let key = c.key(&atoms[*x as usize].1);
        if new_keys.contains(&key) {
            return false;
        }
        // The group's one true atom must be required and really deleted (not added again).
        let freed = a.pre.iter().filter(|y| of_pred(y)).any(|y| {
            c.key(&atoms[*y as usize].1) == key && a.del.contains(y) && !a.add.contains(y)
        });
        if !freed {
            return false;
        }
        new_keys.push(key);
    }
    true
}
