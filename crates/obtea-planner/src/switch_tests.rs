//! Trees built after the switch to the forward search (backward conditions plus the regression
//! chain of the forward plan): forced after very few backward expansions, they must still be
//! optimal from the start, list conditions in ascending cost-to-goal, and be reactive from
//! states where any of their conditions holds. Checked on the café's 210 benchmark goals and
//! on random small problems against the exact forward search.

use crate::context::PlanningContext;
use crate::plan::plan_subgoals;
use crate::random_tasks::{random_task, Shape};
use crate::reference::optimal_forward;
use crate::types::{Algorithm, PlannerConfig};
use obtea_bt::{simulate, Node, SimOutcome};
use obtea_scenario::{datasets, Scenario, State};
use rand::{Rng, SeedableRng};
use std::path::PathBuf;

/// The random problems' predicates.
const ATOMS: i32 = 7;
/// 3 to 13 actions over them, goals of mostly positive literals.
const SHAPE: Shape = Shape {
    actions: 3..14,
    pre: 0..3,
    pre_positive: 0.8,
    add: 1..3,
    del: 0..2,
    init: 0..3,
    goal: 1..4,
    goal_positive: 0.9,
};

fn cafe() -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/cafe.toml");
    Scenario::from_file(p).unwrap_or_else(|e| panic!("{e}"))
}

/// The costs the tree's Fallback children carry, in tree order (compaction off: one child per
/// condition; an empty condition leaves its action alone, with no cost, and is skipped).
fn child_costs(tree: &Node) -> Vec<u64> {
    match tree {
        Node::Fallback { children, .. } => children[1..]
            .iter()
            .filter_map(|c| match c {
                Node::Sequence { cost: Some(k), .. } => Some(*k),
                Node::Action(_) => None,
                other => panic!("unexpected child {other:?}"),
            })
            .collect(),
        _ => vec![],
    }
}

/// From `samples` random states, each satisfying one of the tree's conditions, the tree
/// reaches a state where the goal holds.
fn assert_reactive(
    sc: &Scenario,
    tree: &Node,
    goal_holds: impl Fn(&State) -> bool,
    rng: &mut impl Rng,
    samples: usize,
    name: &str,
) {
    let conds: Vec<Vec<obtea_scenario::Literal>> =
        tree.conditions().iter().map(|c| c.to_vec()).collect();
    for _ in 0..samples {
        let c = &conds[rng.gen_range(0..conds.len())];
        let mut s = sc.initial_state.clone();
        for a in 0..sc.n_atoms() {
            s.0.set(a, rng.gen_bool(0.1));
        }
        for l in c {
            s.0.set(l.atom as usize, l.positive);
        }
        let sim = simulate(tree, sc, s, 1000);
        assert_eq!(
            sim.outcome,
            SimOutcome::Success,
            "{name}: from a condition state"
        );
        assert!(goal_holds(&sim.final_state), "{name}: goal not reached");
    }
}

/// The tree costs `want` as reported and as executed from the start, lists each sub-goal's
/// conditions in ascending cost-to-goal, and is reactive.
fn assert_good_tree(
    sc: &Scenario,
    r: &crate::types::PlanResult,
    goal: &obtea_scenario::Goal,
    want: u64,
    rng: &mut impl Rng,
    name: &str,
) {
    assert_eq!(r.cost, want, "{name}: reported cost");
    let sim = simulate(&r.tree, sc, sc.initial_state.clone(), 1000);
    assert_eq!(sim.outcome, SimOutcome::Success, "{name}");
    assert_eq!(sim.cost, want, "{name}: executed cost");
    for t in (0..r.subgoals.len()).filter_map(|i| r.subgoal_tree(i)) {
        let costs = child_costs(t);
        assert!(
            costs.windows(2).all(|w| w[0] <= w[1]),
            "{name}: order {costs:?}"
        );
    }
    assert_reactive(
        sc,
        &r.tree,
        |s| goal.dnf.eval(|&a| s.contains(a)),
        rng,
        3,
        name,
    );
}

#[test]
fn forward_switch_keeps_rw_goals_optimal_ordered_and_reactive() {
    let sc = cafe();
    let ctx = PlanningContext::new(&sc, &sc.initial_state);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut switched = 0;
    for (id, g) in datasets::btpg_goals(&datasets::default_dir(), "RW").unwrap() {
        let goal = sc.parse_goal(&g.goal).unwrap();
        let subgoals = goal.subgoals(sc.n_atoms());
        let want = optimal_forward(&sc, &subgoals, &sc.initial_state, 1_000_000)
            .optimal_cost()
            .unwrap();
        for algorithm in Algorithm::OPTIMAL {
            let cfg = PlannerConfig {
                algorithm,
                compaction_depth: 0,
                ..Default::default()
            };
            let name = format!("{id} ({algorithm})");
            for forward_after in [1, 3] {
                let r = plan_subgoals(&sc, &ctx, &subgoals, &cfg, forward_after)
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
                switched += usize::from(r.expanded > forward_after);
                assert_good_tree(&sc, &r, &goal, want, &mut rng, &name);
            }
        }
    }
    assert!(
        switched > 100,
        "the forward search ran on {switched} plans only"
    );
}

#[test]
fn forward_switch_matches_the_exact_optimum_on_random_problems() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let mut planned = 0;
    for case in 0..300 {
        let Some((sc, goal)) = random_task(&mut rng, ATOMS, &SHAPE) else {
            continue;
        };
        let subgoals = goal.subgoals(sc.n_atoms());
        if subgoals.is_empty() {
            continue;
        }
        let forward = optimal_forward(&sc, &subgoals, &sc.initial_state, 100_000);
        let ctx = PlanningContext::per_goal(&sc, &sc.initial_state);
        for algorithm in Algorithm::OPTIMAL {
            let cfg = PlannerConfig {
                algorithm,
                compaction_depth: 0,
                ..Default::default()
            };
            let r = plan_subgoals(&sc, &ctx, &subgoals, &cfg, 1);
            match (forward.optimal_cost(), r) {
                (Some(want), Ok(r)) => {
                    planned += 1;
                    assert_good_tree(
                        &sc,
                        &r,
                        &goal,
                        want,
                        &mut rng,
                        &format!("case {case} {algorithm}"),
                    );
                }
                (None, Err(crate::types::PlanError::Unreachable { .. })) => {}
                (f, r) => panic!(
                    "case {case} {algorithm}: forward {f:?}, planner {:?}",
                    r.map(|r| r.cost)
                ),
            }
        }
    }
    assert!(planned > 100, "only {planned} plannable cases");
}
