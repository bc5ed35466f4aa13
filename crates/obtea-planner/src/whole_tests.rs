//! A tiny scenario analysed whole (`Projection::whole`) must plan exactly as the goal's
//! relevant projection does: same costs, paths, expansion counts and trees, for every planner,
//! with and without an early switch to the forward search (which then re-plans on the relevant
//! projection). Checked on random small problems with negative preconditions and goals.

use crate::backward::{search_with, SearchOutcome, SubgoalSearch};
use crate::budget::Budget;
use crate::context::PlanningContext;
use crate::random_tasks::{random_task, Shape};
use crate::types::{Algorithm, PlannerConfig};
use obtea_bt::Node;
use rand::{Rng, SeedableRng};

/// Up to 23 actions over up to 11 atoms: at most 64 of each, so the whole analysis applies.
const SHAPE: Shape = Shape {
    actions: 2..24,
    pre: 0..4,
    pre_positive: 0.7,
    add: 1..3,
    del: 0..3,
    init: 0..4,
    goal: 1..5,
    goal_positive: 0.8,
};

/// Cost, path and tree of a found plan.
type Found = (u64, Vec<u32>, Node);

/// What must agree: cost, path and tree when found, and the counts.
fn summary(s: SubgoalSearch) -> (Option<Found>, usize, usize) {
    let found = match s.outcome {
        SearchOutcome::Found {
            cost, path, tree, ..
        } => Some((cost, path, tree)),
        _ => None,
    };
    (found, s.expanded, s.explored)
}

#[test]
fn a_whole_tiny_scenario_plans_as_its_relevant_projection() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    let mut compared = 0;
    for case in 0..400 {
        let atoms = rng.gen_range(2..12);
        let Some((sc, goal)) = random_task(&mut rng, atoms, &SHAPE) else {
            continue;
        };
        let ctx = PlanningContext::per_goal(&sc, &sc.initial_state);
        for g in goal.subgoals(sc.n_atoms()) {
            for algorithm in [
                Algorithm::Obtea,
                Algorithm::ObteaAstar,
                Algorithm::BtExpansion,
                Algorithm::ObteaForward,
            ] {
                let cfg = PlannerConfig {
                    algorithm,
                    ..Default::default()
                };
                for forward_after in [1, 3, crate::backward::FORWARD_SWITCH] {
                    let run = |whole_ok| {
                        let budget = Budget::new(None, None);
                        summary(search_with(
                            &sc,
                            &ctx,
                            &g,
                            &cfg,
                            &budget,
                            forward_after,
                            whole_ok,
                        ))
                    };
                    assert_eq!(
                        run(true),
                        run(false),
                        "case {case}, {algorithm}, switch after {forward_after}"
                    );
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 1000, "only {compared} comparisons");
}
