//! The sparse atom table: a scenario that holds only the atoms something names (its actions'
//! preconditions and effects, its initial state, atoms given explicitly such as a goal's) instead
//! of every type-correct grounding of every predicate, which for a predicate of arity 3 over 150
//! objects is 3.4 million atoms of which a task may reach a few hundred.
//!
//! A type-correct atom that is not held is in no initial state and no action adds it, so it is
//! false in every state the scenario can reach: the goal checker (`goal.rs`) reads a positive
//! literal on it as false and a negative one as true, without an id for it. Held atoms get dense
//! ids in the order [`crate::ground::ground_all_atoms`] would give them (predicate order, then
//! odometer order over the parameter types), so a task's atoms keep their relative order
//! whichever table holds them.

use crate::ground::{atom_name, type_positions, GroundingLimit, GroundingLimits};
use crate::model::*;
use std::collections::HashSet;
use std::time::Instant;

/// Registers every type-correct atom among `names` (literal names: a leading `~` is ignored),
/// each once, with ids assigned densely in grounding order. A name that is not a type-correct
/// atom is skipped: the builder reports it where it is used. More than `limits.max_atoms`
/// distinct atoms, or the deadline, stop it.
pub(crate) fn register_held_atoms<'a>(
    sc: &mut Scenario,
    names: impl IntoIterator<Item = &'a str>,
    limits: &GroundingLimits,
) -> Result<(), GroundingLimit> {
    let mut held: HashSet<(PredicateId, Vec<ObjectId>)> = HashSet::new();
    for (k, name) in names.into_iter().enumerate() {
        if k % 4096 == 4095 && limits.deadline.is_some_and(|d| Instant::now() >= d) {
            return Err(GroundingLimit::Deadline);
        }
        let name = name.trim();
        let name = name.strip_prefix('~').map_or(name, str::trim);
        let Some((p, args)) = sc.parse_atom_name(name) else {
            continue;
        };
        if sc.is_type_correct(p, &args) && held.insert((p, args)) && held.len() > limits.max_atoms
        {
            return Err(GroundingLimit::TooManyAtoms {
                limit: limits.max_atoms,
            });
        }
    }
    let position = type_positions(sc);
    let mut atoms: Vec<(PredicateId, Vec<ObjectId>)> = held.into_iter().collect();
    atoms.sort_by_cached_key(|(p, args)| {
        let params = &sc.predicates[*p as usize].params;
        let at: Vec<u32> = params
            .iter()
            .zip(args)
            .map(|(&t, &o)| position[&(t, o)])
            .collect();
        (*p, at)
    });
    sc.atoms.reserve(atoms.len());
    for (p, args) in atoms {
        let id = sc.atoms.len() as AtomId;
        let name = atom_name(
            &sc.predicates[p as usize].name,
            args.iter().map(|&o| sc.objects[o as usize].name.as_str()),
        );
        sc.index.atoms.insert((p, args.clone()), id);
        sc.atoms.push(AtomInfo {
            predicate: p,
            args,
            name,
        });
    }
    Ok(())
}
