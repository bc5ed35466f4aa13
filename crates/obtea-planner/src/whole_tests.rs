//! A tiny scenario analysed whole (`Projection::whole`) must plan exactly as the goal's
//! relevant projection does: same costs, paths, expansion counts and trees, for every planner,
//! with and without an early switch to the forward search (which then re-plans on the relevant
//! projection). Checked on random small problems with negative preconditions and goals.

use crate::budget::Budget;
use crate::search::{search_with, SearchOutcome, SubgoalSearch};
use crate::{Algorithm, PlannerConfig, PlanningContext};
use obtea_bt::Node;
use obtea_scenario::ScenarioBuilder;
use rand::{Rng, SeedableRng};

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

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn a_whole_tiny_scenario_plans_as_its_relevant_projection() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    let mut compared = 0;
    for case in 0..400 {
        let atoms = rng.gen_range(2..12);
        let mut b = ScenarioBuilder::new("tiny");
        b.add_type("T", &["x"]);
        for i in 0..atoms {
            b.add_predicate(&format!("P{i}"), &["T"]);
        }
        let lit = |rng: &mut rand_chacha::ChaCha8Rng, pos: f64| {
            let p = rng.gen_range(0..atoms);
            format!("{}P{p}(x)", if rng.gen_bool(pos) { "" } else { "~" })
        };
        let atom = |rng: &mut rand_chacha::ChaCha8Rng| format!("P{}(x)", rng.gen_range(0..atoms));
        for k in 0..rng.gen_range(2..24) {
            let pre: Vec<String> = (0..rng.gen_range(0..4))
                .map(|_| lit(&mut rng, 0.7))
                .collect();
            let add: Vec<String> = (0..rng.gen_range(1..3)).map(|_| atom(&mut rng)).collect();
            let del: Vec<String> = (0..rng.gen_range(0..3)).map(|_| atom(&mut rng)).collect();
            b.add_action(
                &format!("A{k}(x)"),
                &strs(&pre),
                &strs(&add),
                &strs(&del),
                rng.gen_range(0..6),
            );
        }
        let init: Vec<String> = (0..rng.gen_range(0..4)).map(|_| atom(&mut rng)).collect();
        b.initial(&init.iter().map(String::as_str).collect::<Vec<_>>());
        let Ok(sc) = b.finish() else { continue };
        let text: Vec<String> = (0..rng.gen_range(1..5))
            .map(|_| lit(&mut rng, 0.8))
            .collect();
        let Ok(goal) = sc.parse_goal(&text.join(" & ")) else {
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
                for forward_after in [1, 3, crate::search::FORWARD_SWITCH] {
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
