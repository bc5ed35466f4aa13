//! Costs and limits of a whole planning call: costs too large to add are refused (never a
//! wrapped sum that picks a costlier tree), OBTEA's executed cost equals the exact forward
//! search's optimum on random small scenarios with costs up to the documented maximum (and
//! LM-cut never exceeds it), and the time and memory limits bound the whole call, however many sub-goals it has.

use obtea_bt::{simulate, SimOutcome};
use obtea_planner::{
    optimal_forward, plan, Algorithm, ForwardOutcome, Limit, LmCutHeuristic, PlanError,
    PlannerConfig,
};
use obtea_scenario::{Condition, Scenario, ScenarioBuilder, MAX_ACTION_COST};
use proptest::prelude::*;
use std::path::PathBuf;
use std::time::Duration;

fn cafe() -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/cafe.toml");
    Scenario::from_file(p).unwrap_or_else(|e| panic!("{e}"))
}

/// The café with every `MoveTo` at `move_cost` and turning the AC on at 100 (issue 10, item 1).
fn cafe_with_move_cost(move_cost: u64) -> Scenario {
    let mut sc = cafe();
    for a in &mut sc.actions {
        if a.name.starts_with("MoveTo") {
            a.cost = move_cost;
        } else if a.name.starts_with("Turn") && a.name.contains("AC") {
            a.cost = 100;
        }
    }
    sc
}

const OVERFLOW_GOAL: &str = "On(Coffee,Table1) | Active(AC)";

#[test]
fn costs_whose_sums_overflow_are_refused_not_wrapped() {
    let sc = cafe_with_move_cost(i64::MAX as u64);
    let goal = sc.parse_goal(OVERFLOW_GOAL).unwrap();
    for algorithm in [
        Algorithm::Obtea,
        Algorithm::ObteaAstar,
        Algorithm::BtExpansion,
    ] {
        let cfg = PlannerConfig {
            algorithm,
            ..Default::default()
        };
        match plan(&sc, &goal.subgoals(sc.n_atoms()), &sc.initial_state, &cfg) {
            Err(PlanError::CostTooLarge { action, cost }) => {
                assert!(action.starts_with("MoveTo"), "{action}");
                assert_eq!(cost, i64::MAX as u64);
            }
            Err(e) => panic!("{algorithm}: wrong error {e}"),
            Ok(r) => panic!("{algorithm}: planned a tree of reported cost {}", r.cost),
        }
    }
}

#[test]
fn the_largest_accepted_cost_still_gives_the_optimal_tree() {
    let sc = cafe_with_move_cost(MAX_ACTION_COST);
    let goal = sc.parse_goal(OVERFLOW_GOAL).unwrap();
    let subgoals = goal.subgoals(sc.n_atoms());
    let want = optimal_forward(&sc, &subgoals, &sc.initial_state, 1_000_000)
        .optimal_cost()
        .expect("the forward search finds the optimum");
    for algorithm in [Algorithm::Obtea, Algorithm::ObteaAstar] {
        let cfg = PlannerConfig {
            algorithm,
            ..Default::default()
        };
        let r = plan(&sc, &subgoals, &sc.initial_state, &cfg).unwrap();
        assert_eq!(r.cost, want, "{algorithm}: reported cost");
        let sim = simulate(&r.tree, &sc, sc.initial_state.clone(), 1000);
        assert_eq!(sim.outcome, SimOutcome::Success);
        assert_eq!(sim.cost, want, "{algorithm}: executed cost");
    }
}

/// `copies` copies of a sub-goal nothing reaches (chips on a table they cannot be put on).
fn unreachable_subgoals(sc: &Scenario, copies: usize) -> Vec<Condition> {
    let g = sc.parse_goal("On(Chips,CoffeeTable)").unwrap();
    let one = g.subgoals(sc.n_atoms());
    (0..copies).flat_map(|_| one.iter().cloned()).collect()
}

#[test]
fn a_passed_deadline_is_a_time_limit_even_when_sub_goals_are_unreachable() {
    let sc = cafe();
    let subgoals = unreachable_subgoals(&sc, 5000);
    let unbounded = plan(&sc, &subgoals, &sc.initial_state, &PlannerConfig::default());
    assert!(matches!(unbounded, Err(PlanError::Unreachable { .. })));
    let cfg = PlannerConfig {
        timeout: Some(Duration::ZERO),
        ..Default::default()
    };
    match plan(&sc, &subgoals, &sc.initial_state, &cfg) {
        Err(e @ PlanError::LimitReached { limit, subgoal, .. }) => {
            assert_eq!(limit, Limit::Time);
            assert_eq!(
                subgoal, 0,
                "the first sub-goal already starts past the deadline"
            );
            assert!(
                e.to_string().contains("sub-goal 1 "),
                "numbered from 1: {e}"
            );
        }
        other => panic!("expected a time limit, got {:?}", other.map(|r| r.cost)),
    }
}

#[test]
fn the_memory_bound_covers_the_whole_call_not_one_sub_goal() {
    let sc = cafe();
    // Each search alone is tiny (refused by reachability at once); their list is not.
    let subgoals = unreachable_subgoals(&sc, 5000);
    let cfg = PlannerConfig {
        max_memory: Some(64 << 10),
        ..Default::default()
    };
    match plan(&sc, &subgoals, &sc.initial_state, &cfg) {
        Err(PlanError::LimitReached { limit, .. }) => assert_eq!(limit, Limit::Memory),
        other => panic!("expected a memory limit, got {:?}", other.map(|r| r.cost)),
    }
    // Trees found for many sub-goals count too: 2000 copies of a plannable goal.
    let g = sc
        .parse_goal("On(Coffee,Table1)")
        .unwrap()
        .subgoals(sc.n_atoms());
    let many: Vec<Condition> = (0..2000).flat_map(|_| g.iter().cloned()).collect();
    let one = plan(&sc, &g, &sc.initial_state, &PlannerConfig::default()).unwrap();
    let tree_bytes = one.subgoals[0].peak_bytes.max(1);
    let cfg = PlannerConfig {
        max_memory: Some(100 * tree_bytes),
        ..Default::default()
    };
    assert!(
        plan(&sc, &g, &sc.initial_state, &cfg).is_ok(),
        "one copy fits"
    );
    match plan(&sc, &many, &sc.initial_state, &cfg) {
        Err(PlanError::LimitReached { limit, .. }) => assert_eq!(limit, Limit::Memory),
        other => panic!("expected a memory limit, got {:?}", other.map(|r| r.cost)),
    }
}

/// Preconditions (atom, positive), adds, deletes, cost.
type RandomAction = (Vec<(usize, bool)>, Vec<usize>, Vec<usize>, u64);

/// A random small problem: atoms `P0(x)…P5(x)`, actions with random literals and costs
/// (small ones and ones at the documented maximum), a random start and a random goal.
#[derive(Debug, Clone)]
struct Problem {
    actions: Vec<RandomAction>,
    initial: Vec<usize>,
    goal: Vec<Vec<(usize, bool)>>,
}

const ATOMS: usize = 6;

fn literal() -> impl Strategy<Value = (usize, bool)> {
    (0..ATOMS, prop::bool::weighted(0.75))
}

fn goal_literal() -> impl Strategy<Value = (usize, bool)> {
    (0..ATOMS, prop::bool::weighted(0.9))
}

fn cost() -> impl Strategy<Value = u64> {
    prop_oneof![
        1..5u64,
        Just(MAX_ACTION_COST),
        (MAX_ACTION_COST - 3)..=MAX_ACTION_COST
    ]
}

fn problem() -> impl Strategy<Value = Problem> {
    let action = (
        prop::collection::vec(literal(), 0..3),
        prop::collection::vec(0..ATOMS, 1..3),
        prop::collection::vec(0..ATOMS, 0..2),
        cost(),
    );
    (
        prop::collection::vec(action, 3..14),
        prop::collection::vec(0..ATOMS, 0..3),
        prop::collection::vec(prop::collection::vec(goal_literal(), 1..4), 1..3),
    )
        .prop_map(|(actions, initial, goal)| Problem {
            actions,
            initial,
            goal,
        })
}

fn lit_text(&(p, positive): &(usize, bool)) -> String {
    format!("{}P{p}(x)", if positive { "" } else { "~" })
}

fn as_refs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

fn build(p: &Problem) -> Option<Scenario> {
    let mut b = ScenarioBuilder::new("random");
    b.add_type("T", &["x"]);
    for i in 0..ATOMS {
        b.add_predicate(&format!("P{i}"), &["T"]);
    }
    let atom = |i: &usize| format!("P{i}(x)");
    for (k, (pre, add, del, cost)) in p.actions.iter().enumerate() {
        let pre: Vec<String> = pre.iter().map(lit_text).collect();
        let add: Vec<String> = add.iter().map(atom).collect();
        let del: Vec<String> = del.iter().map(atom).collect();
        b.add_action(
            &format!("A{k}(x)"),
            &as_refs(&pre),
            &as_refs(&add),
            &as_refs(&del),
            *cost,
        );
    }
    let init: Vec<String> = p.initial.iter().map(atom).collect();
    b.initial(&init.iter().map(String::as_str).collect::<Vec<_>>());
    b.finish().ok()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn executed_cost_equals_the_forward_optimum(p in problem()) {
        let sc = build(&p);
        prop_assume!(sc.is_some());
        let sc = sc.unwrap();
        let text = p
            .goal
            .iter()
            .map(|t| t.iter().map(lit_text).collect::<Vec<_>>().join(" & "))
            .map(|t| format!("({t})"))
            .collect::<Vec<_>>()
            .join(" | ");
        let goal = sc.parse_goal(&text);
        prop_assume!(goal.is_ok());
        let subgoals = goal.unwrap().subgoals(sc.n_atoms());
        prop_assume!(!subgoals.is_empty());
        let forward = optimal_forward(&sc, &subgoals, &sc.initial_state, 100_000);
        // LM-cut never overestimates, and `None` (dead end) only when nothing reaches the goal.
        for g in &subgoals {
            let alone = optimal_forward(&sc, std::slice::from_ref(g), &sc.initial_state, 100_000);
            let h = LmCutHeuristic::new(&sc, &sc.initial_state, g).estimate(&sc.initial_state);
            match (h, alone.optimal_cost()) {
                (Some(h), Some(opt)) => prop_assert!(h <= opt, "LM-cut {} above the optimum {} for {}", h, opt, text),
                (None, opt) => prop_assert!(opt.is_none(), "LM-cut says dead end, optimum {:?}", opt),
                (Some(_), None) => {}
            }
        }
        for algorithm in [Algorithm::Obtea, Algorithm::ObteaAstar] {
            let cfg = PlannerConfig { algorithm, ..Default::default() };
            let result = plan(&sc, &subgoals, &sc.initial_state, &cfg);
            match (&forward.outcome, result) {
                (ForwardOutcome::Optimal { cost, .. }, Ok(r)) => {
                    prop_assert_eq!(r.cost, *cost, "{}: reported cost of {}", algorithm, text);
                    let sim = simulate(&r.tree, &sc, sc.initial_state.clone(), 1000);
                    prop_assert_eq!(&sim.outcome, &SimOutcome::Success, "{}: {}", algorithm, text);
                    prop_assert_eq!(sim.cost, *cost, "{}: executed cost of {}", algorithm, text);
                }
                (ForwardOutcome::Unreachable, Err(PlanError::Unreachable { .. })) => {}
                (f, r) => prop_assert!(false, "{}: forward {:?}, planner {:?}", algorithm, f, r.map(|r| r.cost)),
            }
        }
    }
}
