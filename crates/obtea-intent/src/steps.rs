//! Requests that are steps towards a later one, decided from the scenario's actions.

use crate::formula::F;
use crate::frames::Join;
use obtea_scenario::{AtomId, Scenario};

/// Drops requests that are steps towards a later one: a unit of positive literals that every
/// way of making a later literal true needs and uses up ("grab the water and put it on table
/// 2": putting it down needs holding it and ends it, so holding is the way, not the goal).
pub(crate) fn drop_steps(sc: &Scenario, units: Vec<(Join, bool, F)>) -> Vec<(Join, bool, F)> {
    let as_lit = |f: &F| match f {
        F::Lit(a) => Some(*a),
        _ => None,
    };
    // A unit of positive literals: one, or a disjunction of them ("in the left or right hand").
    let positive = |f: &F| -> Option<Vec<AtomId>> {
        match f {
            F::Or(v) => v.iter().map(as_lit).collect(),
            f => as_lit(f).map(|a| vec![a]),
        }
    };
    // The positive literals a unit asks for together.
    let literals = |f: &F| -> Vec<AtomId> {
        match f {
            F::And(v) => v.iter().filter_map(as_lit).collect(),
            f => as_lit(f).into_iter().collect(),
        }
    };
    let achievers = |b: AtomId| sc.actions.iter().filter(move |a| a.add.contains(b));
    // Every way of making `c` true ends `e` (and `c` does not hold at the start).
    let always_ends = |c: AtomId, e: AtomId| {
        !sc.initial_state.contains(c)
            && achievers(c).next().is_some()
            && achievers(c).all(|x| x.del.contains(e))
    };
    let consumed_by = |earlier: &[AtomId], later: AtomId| {
        let direct = achievers(later).next().is_some()
            && achievers(later).all(|a| {
                earlier
                    .iter()
                    .any(|&e| a.pre.pos.contains(e) && a.del.contains(e))
            });
        // One step further, for a literal about objects of the later one: "make a coffee and take it
        // to table 2" — taking it needs holding it, and picking it up ends its being there.
        let shares_object = |e: AtomId| {
            let b = &sc.atoms[later as usize].args;
            sc.atoms[e as usize].args.iter().all(|o| b.contains(o))
        };
        direct
            || earlier.iter().any(|&e| {
                shares_object(e)
                    && achievers(later).next().is_some()
                    && achievers(later)
                        .all(|a| a.del.contains(e) || a.pre.pos.iter().any(|c| always_ends(c, e)))
            })
    };
    let sequential = |j: &Join| matches!(j, Join::And | Join::Then);
    let step: Vec<bool> = (0..units.len())
        .map(|i| {
            let Some(earlier) = positive(&units[i].2) else {
                return false;
            };
            (i + 1..units.len())
                .take_while(|&j| sequential(&units[j].0))
                .any(|j| {
                    literals(&units[j].2)
                        .into_iter()
                        .any(|b| consumed_by(&earlier, b))
                })
        })
        .collect();
    if step.iter().all(|&s| s) {
        return units;
    }
    let mut out: Vec<(Join, bool, F)> = Vec::new();
    let mut carry: Option<Join> = None;
    for (u, s) in units.into_iter().zip(step) {
        if s {
            // The dropped unit's join passes to the next one, like a frame that says nothing.
            carry = Some(carry.map_or(u.0, |c| c.min(u.0)));
            continue;
        }
        let join = carry.take().map_or(u.0, |c| c.min(u.0));
        out.push((if out.is_empty() { Join::And } else { join }, u.1, u.2));
    }
    out
}
