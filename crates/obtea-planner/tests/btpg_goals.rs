//! The BTPG café benchmark (210 goals with their optimal action sequences): every OBTEA tree,
//! simulated from the initial state, reaches its goal at the listed optimal cost, and stays
//! reactive from random states where one of its conditions holds.

use obtea_bt::{simulate, Node, SimOutcome, SimulationResult};
use obtea_planner::{plan, Algorithm, PlanResult, PlannerConfig};
use obtea_scenario::{datasets, Goal, Scenario, State};
use rand::{Rng, SeedableRng};
use std::path::PathBuf;

fn cafe() -> Scenario {
    scenario("cafe.toml")
}

fn scenario(file: &str) -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(file);
    Scenario::from_file(p).unwrap_or_else(|e| panic!("{e}"))
}

fn goals(prefix: &str) -> Vec<(String, datasets::BenchmarkGoal)> {
    datasets::btpg_goals(&datasets::default_dir(), prefix)
        .unwrap_or_else(|e| panic!("dataset missing: {e}"))
}

fn rw_goals() -> Vec<(String, datasets::BenchmarkGoal)> {
    let all = goals("RW");
    assert_eq!(all.len(), 210, "the three RW goal sets hold 210 goals");
    all
}

/// Cost of the dataset's optimal sequence under our model, checking it is valid and reaches the goal.
fn reference_cost(sc: &Scenario, g: &datasets::BenchmarkGoal, goal: &obtea_scenario::Goal) -> u64 {
    let ids: Vec<u32> = g
        .optimal_actions
        .iter()
        .map(|a| {
            sc.action_by_any_name(a)
                .unwrap_or_else(|| panic!("unknown action {a}"))
        })
        .collect();
    let mut s = sc.initial_state.clone();
    let cost = sc.execute_plan(&mut s, &ids).unwrap_or_else(|a| {
        panic!(
            "reference plan: {} not applicable",
            sc.actions[a as usize].name
        )
    });
    assert!(
        goal.dnf.eval(|&a| s.contains(a)),
        "reference plan does not reach {}",
        g.goal
    );
    cost
}

/// Plans `goal` with `cfg` from the initial state, panicking with `name` on error.
fn plan_goal(sc: &Scenario, goal: &Goal, cfg: &PlannerConfig, name: &str) -> PlanResult {
    plan(sc, &goal.subgoals(sc.n_atoms()), &sc.initial_state, cfg)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Simulates `tree` from `start`; asserts it succeeds with the goal true.
fn assert_reaches(
    sc: &Scenario,
    tree: &Node,
    goal: &Goal,
    start: State,
    name: &str,
) -> SimulationResult {
    let sim = simulate(tree, sc, start, 1000);
    assert_eq!(sim.outcome, SimOutcome::Success, "{name}: simulation");
    assert!(
        goal.dnf.eval(|&a| sim.final_state.contains(a)),
        "{name}: goal not reached"
    );
    sim
}

/// From `samples` random states, each satisfying a random condition of `conditions_of`,
/// `tree` reaches the goal.
fn assert_reactive(
    sc: &Scenario,
    tree: &Node,
    conditions_of: &Node,
    goal: &Goal,
    rng: &mut impl Rng,
    samples: usize,
    name: &str,
) {
    let conds: Vec<Vec<obtea_scenario::Literal>> = conditions_of
        .conditions()
        .iter()
        .map(|c| c.to_vec())
        .collect();
    for _ in 0..samples {
        let c = &conds[rng.gen_range(0..conds.len())];
        let s = random_state_satisfying(sc, c, rng);
        let from = format!("{name} from {:?}", sc.state_names(&s));
        assert_reaches(sc, tree, goal, s, &from);
    }
}

#[test]
fn obtea_trees_reach_every_rw_goal_at_the_optimal_cost() {
    let sc = cafe();
    for (name, g) in rw_goals() {
        let goal = sc
            .parse_goal(&g.goal)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let want = reference_cost(&sc, &g, &goal);
        let r = plan_goal(&sc, &goal, &PlannerConfig::default(), &name);
        assert_eq!(r.cost, want, "{name}: planned cost");
        let sim = assert_reaches(&sc, &r.tree, &goal, sc.initial_state.clone(), &name);
        assert_eq!(sim.cost, want, "{name}: executed cost");
    }
}

#[test]
fn bt_expansion_trees_reach_every_rw_goal_at_no_less_than_the_optimal_cost() {
    let sc = cafe();
    let cfg = PlannerConfig {
        algorithm: Algorithm::BtExpansion,
        ..Default::default()
    };
    let mut worse = 0;
    for (name, g) in rw_goals() {
        let goal = sc.parse_goal(&g.goal).unwrap();
        let want = reference_cost(&sc, &g, &goal);
        let r = plan_goal(&sc, &goal, &cfg, &name);
        let sim = assert_reaches(&sc, &r.tree, &goal, sc.initial_state.clone(), &name);
        assert!(sim.cost >= want, "{name}: baseline beat the optimum");
        worse += usize::from(sim.cost > want);
    }
    eprintln!("baseline above optimum on {worse} of 210 goals");
}

/// A random state in which the given condition holds (other atoms random).
fn random_state_satisfying(
    sc: &Scenario,
    lits: &[obtea_scenario::Literal],
    rng: &mut impl Rng,
) -> State {
    let mut s = sc.initial_state.clone();
    for a in 0..sc.n_atoms() {
        s.0.set(a, rng.gen_bool(0.1));
    }
    for l in lits {
        s.0.set(l.atom as usize, l.positive);
    }
    s
}

#[test]
fn trees_are_reactive_from_random_states_where_a_condition_holds() {
    let sc = cafe();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for depth in [0, 4] {
        let cfg = PlannerConfig {
            compaction_depth: depth,
            ..Default::default()
        };
        for (name, g) in rw_goals() {
            let goal = sc.parse_goal(&g.goal).unwrap();
            let r = plan_goal(&sc, &goal, &cfg, &name);
            // Conditions of the uncompacted tree are the expanded ones: sample among those.
            let flat = plan_goal(
                &sc,
                &goal,
                &PlannerConfig {
                    compaction_depth: 0,
                    ..cfg.clone()
                },
                &name,
            );
            assert_reactive(
                &sc,
                &r.tree,
                &flat.tree,
                &goal,
                &mut rng,
                20,
                &format!("{name} (depth {depth})"),
            );
        }
    }
}

#[test]
fn compaction_keeps_behavior_and_never_adds_condition_ticks() {
    let sc = cafe();
    for (name, g) in rw_goals() {
        let goal = sc.parse_goal(&g.goal).unwrap();
        let sub = goal.subgoals(sc.n_atoms());
        let flat = plan(
            &sc,
            &sub,
            &sc.initial_state,
            &PlannerConfig {
                compaction_depth: 0,
                ..Default::default()
            },
        )
        .unwrap();
        let a = simulate(&flat.tree, &sc, sc.initial_state.clone(), 1000);
        for depth in [1, 2, 4, 15] {
            let r = plan(
                &sc,
                &sub,
                &sc.initial_state,
                &PlannerConfig {
                    compaction_depth: depth,
                    ..Default::default()
                },
            )
            .unwrap();
            let b = simulate(&r.tree, &sc, sc.initial_state.clone(), 1000);
            assert_eq!(
                a.actions, b.actions,
                "{name}: depth {depth} changed the actions"
            );
            assert!(
                b.counters.condition_ticks <= a.counters.condition_ticks,
                "{name}: depth {depth} added ticks"
            );
        }
    }
}

#[test]
fn disjunctive_goals_are_planned_per_subgoal_cheapest_first() {
    let sc = cafe();
    // Water must be made (5) before it can be carried; yogurt exists already.
    for text in [
        "On(Water,Table2) | On(Yogurt,Table2)",
        "(On(Water,Table2) | On(Yogurt,Table2)) & Active(AC)",
    ] {
        let goal = sc.parse_goal(text).unwrap();
        assert_eq!(goal.dnf.terms.len(), 2);
        let r = plan_goal(&sc, &goal, &PlannerConfig::default(), "goal");
        assert_eq!(r.subgoals.len(), 2);
        let costs: Vec<u64> = r.subgoals.iter().map(|s| s.cost.unwrap()).collect();
        let Node::Fallback { children, .. } = &r.tree else {
            panic!("root must be a Fallback")
        };
        assert_eq!(children.len(), 2);
        // The first child is the cheaper sub-goal's tree: its first node is that sub-goal's condition.
        let cheapest = r.subgoals.iter().min_by_key(|s| s.cost).unwrap();
        assert_eq!(
            children[0].children()[0],
            Node::Condition(cheapest.goal.literals()),
            "{text}"
        );
        assert_eq!(r.cost, *costs.iter().min().unwrap());
        let sim = simulate(&r.tree, &sc, sc.initial_state.clone(), 100);
        assert_eq!(sim.cost, r.cost);
    }
}

#[test]
fn goal_already_true_gives_a_trivial_tree() {
    let sc = cafe();
    let goal = sc.parse_goal("RobotNear(Bar) & Holding(Nothing)").unwrap();
    let r = plan_goal(&sc, &goal, &PlannerConfig::default(), "goal");
    assert_eq!(r.cost, 0);
    assert!(matches!(r.tree, Node::Condition(_)));
}

#[test]
fn unreachable_subgoals_are_reported_and_the_others_planned() {
    let sc = cafe();
    // Nothing makes chips appear on a table they cannot be put down at (CoffeeTable is no ServingPlace).
    let goal = sc
        .parse_goal("On(Chips,CoffeeTable) | On(Chips,Table1)")
        .unwrap();
    let r = plan_goal(&sc, &goal, &PlannerConfig::default(), "goal");
    let statuses: Vec<_> = r.subgoals.iter().map(|s| s.status.clone()).collect();
    assert_eq!(
        statuses,
        vec![
            obtea_planner::SubgoalStatus::Unreachable,
            obtea_planner::SubgoalStatus::Planned
        ]
    );
    let only = sc.parse_goal("On(Chips,CoffeeTable)").unwrap();
    let e = plan(
        &sc,
        &only.subgoals(sc.n_atoms()),
        &sc.initial_state,
        &PlannerConfig::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, obtea_planner::PlanError::Unreachable { .. }),
        "{e}"
    );
}

/// The limit a plan of `goal` under `cfg` hits (panics if it hits none).
fn limit_hit(goal: &str, cfg: PlannerConfig) -> (obtea_planner::Limit, usize) {
    let sc = cafe();
    let goal = sc.parse_goal(goal).unwrap();
    match plan(&sc, &goal.subgoals(sc.n_atoms()), &sc.initial_state, &cfg) {
        Err(obtea_planner::PlanError::LimitReached {
            limit, expanded, ..
        }) => (limit, expanded),
        other => panic!("expected a limit, got {:?}", other.map(|r| r.cost)),
    }
}

#[test]
fn limits_give_limit_reached() {
    use obtea_planner::Limit;
    let goal = "On(Coffee,Table1) & On(Water,Table2) & On(Dessert,Table3)";
    assert_eq!(
        limit_hit(
            goal,
            PlannerConfig {
                max_expanded: Some(10),
                ..Default::default()
            }
        ),
        (Limit::Expanded, 10)
    );
    let zero = PlannerConfig {
        timeout: Some(std::time::Duration::ZERO),
        ..Default::default()
    };
    assert_eq!(limit_hit(goal, zero).0, Limit::Time);
    assert_eq!(
        limit_hit(
            goal,
            PlannerConfig {
                max_memory: Some(1),
                ..Default::default()
            }
        )
        .0,
        Limit::Memory
    );
}

/// Issue 7: VirtualHome (with the SwitchOn fix) and RobotHow-small, 600 goals, and the café,
/// with both exact planners: the tree reaches the goal at the dataset's optimal cost.
#[test]
fn every_benchmark_goal_is_planned_optimally_by_every_exact_variant() {
    for (file, prefix, n) in [
        ("cafe.toml", "RW", 210),
        ("virtualhome.toml", "VH", 300),
        ("robothow_small.toml", "RHS", 300),
    ] {
        let sc = scenario(file);
        let ctx = obtea_planner::PlanningContext::new(&sc, &sc.initial_state);
        let all = goals(prefix);
        assert_eq!(all.len(), n);
        for algorithm in [Algorithm::Obtea, Algorithm::ObteaAstar] {
            let cfg = PlannerConfig {
                algorithm,
                ..Default::default()
            };
            let mut expanded = 0;
            for (name, g) in &all {
                let goal = sc
                    .parse_goal(&g.goal)
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
                let want = reference_cost(&sc, g, &goal);
                let r =
                    obtea_planner::plan_with_context(&sc, &ctx, &goal.subgoals(sc.n_atoms()), &cfg)
                        .unwrap_or_else(|e| panic!("{name} ({algorithm}): {e}"));
                assert_eq!(r.cost, want, "{name} ({algorithm}): planned cost");
                let label = format!("{name} ({algorithm})");
                let sim = assert_reaches(&sc, &r.tree, &goal, sc.initial_state.clone(), &label);
                assert_eq!(sim.cost, want, "{label}: executed cost");
                expanded += r.expanded;
            }
            eprintln!("{prefix} {algorithm}: {expanded} conditions expanded over {n} goals");
        }
    }
}

/// The A* variant's trees are reactive too: from random states where one of its conditions
/// holds they reach the goal.
#[test]
fn astar_trees_are_reactive() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for (file, prefix) in [
        ("cafe.toml", "RW"),
        ("robothow_small.toml", "RHS"),
        ("virtualhome.toml", "VH"),
    ] {
        let sc = scenario(file);
        let cfg = PlannerConfig {
            algorithm: Algorithm::ObteaAstar,
            ..Default::default()
        };
        for (name, g) in goals(prefix).iter().step_by(3) {
            let goal = sc.parse_goal(&g.goal).unwrap();
            let r = plan_goal(
                &sc,
                &goal,
                &PlannerConfig {
                    compaction_depth: 0,
                    ..cfg.clone()
                },
                name,
            );
            assert_reactive(&sc, &r.tree, &r.tree, &goal, &mut rng, 5, name);
        }
    }
}
