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
        if sc.is_type_correct(p, &args) && held.insert((p, args)) && held.len() > limits.max_atoms {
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

#[cfg(test)]
mod tests {
    use crate::{GoalError, ScenarioBuilder};

    fn lamps(held: bool) -> crate::Scenario {
        let mut b = ScenarioBuilder::new("lamps");
        b.add_type("Lamp", &["L1", "L2", "L3"]);
        b.add_type("Room", &["R1", "R2"]);
        b.add_predicate("On", &["Lamp"]);
        b.add_predicate("In", &["Lamp", "Room"]);
        b.add_action("TurnOn(L3)", &["~On(L3)", "In(L3,R2)"], &["On(L3)"], &[], 1);
        b.add_action("TurnOn(L1)", &["~On(L1)"], &["On(L1)"], &[], 1);
        b.initial(&["In(L3,R2)", "In(L1,R1)"]);
        if held {
            b.hold_named_atoms(&["On(L2)"]);
        }
        b.finish().unwrap()
    }

    #[test]
    fn held_atoms_keep_the_dense_order_and_the_rest_is_never_true() {
        let (dense, held) = (lamps(false), lamps(true));
        assert_eq!(dense.n_atoms(), 3 + 6);
        let names: Vec<&str> = held.atoms.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(
            names,
            ["On(L1)", "On(L2)", "On(L3)", "In(L1,R1)", "In(L3,R2)"]
        );
        let rank = |sc: &crate::Scenario, n: &str| sc.atom_by_name(n).unwrap();
        for w in names.windows(2) {
            assert!(rank(&dense, w[0]) < rank(&dense, w[1]), "{w:?}");
        }
        let (p, args) = held.parse_atom_name("In(L2,R1)").unwrap();
        assert!(held.is_never_true(p, &args) && !dense.is_never_true(p, &args));
        // Held but added by nothing: the planner's to answer, so the goal checks.
        assert!(held.parse_goal("On(L2)").is_ok());
        assert!(matches!(
            held.parse_goal("In(L2,R1) | In(L1,R2)"),
            Err(GoalError::NeverTrue(v)) if v == ["In(L2,R1)", "In(L1,R2)"]
        ));
        let g = held.parse_goal("On(L3) & ~In(L2,R1)").unwrap();
        assert_eq!(
            held.condition_text(&g.subgoals(held.n_atoms())[0]),
            "On(L3)"
        );
        // Absorption after the never-true literal is gone: `On(L1)` is contained in `On(L1) & On(L3)`.
        let g = held
            .parse_goal("(On(L1) & ~In(L2,R1)) | (On(L1) & On(L3))")
            .unwrap();
        assert_eq!(g.dnf.terms.len(), 1);
        let g = dense
            .parse_goal("(On(L1) & ~In(L2,R1)) | (On(L1) & On(L3))")
            .unwrap();
        assert_eq!(g.dnf.terms.len(), 2);
    }
}
