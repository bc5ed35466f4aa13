//! The IPC instances of `../shared/datasets/ipc`: every one parses and grounds (elevators-2008
//! included, whose `:init` lacks costs of unreachable moves), and on the small ones the planned
//! tree, executed from the start state, is a valid plan of the PDDL task at Fast Downward's
//! optimal cost (tests/pddl/ipc-fd-optimal.txt), checked by `validate_plan`.

use obtea_bt::simulate;
use obtea_pddl::*;
use obtea_planner::{plan, Algorithm, PlannerConfig};
use std::path::{Path, PathBuf};

fn ipc() -> PathBuf {
    let dir = obtea_scenario::datasets::default_dir().join("ipc");
    assert!(
        dir.is_dir(),
        "{} not found: the tests expect shared/datasets beside the checkout",
        dir.display()
    );
    dir
}

fn read(p: &Path) -> (String, String) {
    (p.display().to_string(), std::fs::read_to_string(p).unwrap())
}

fn parsed(dir: &Path, instance: &str) -> (Domain, Problem) {
    let (dn, dt) = read(&dir.join("domain.pddl"));
    let (pn, pt) = read(&dir.join(format!("{instance}.pddl")));
    (
        parse_domain(&dn, &dt).unwrap(),
        parse_problem(&pn, &pt).unwrap(),
    )
}

/// The planners the replay tests run: the library default and the default on PDDL input.
const PLANNERS: [Algorithm; 2] = [Algorithm::Obtea, Algorithm::PDDL_DEFAULT];

/// Grounds, plans with `algorithm` and executes the tree from the start state: (the executed
/// ground action names, the tree's cost, the executed cost).
fn plan_and_execute(d: &Domain, pr: &Problem, algorithm: Algorithm) -> (Vec<String>, u64, u64) {
    let imp = to_scenario(d, pr).unwrap();
    let sc = &imp.scenario;
    let subgoals = imp.goal.subgoals(sc.n_atoms());
    let cfg = PlannerConfig {
        algorithm,
        ..Default::default()
    };
    let r = plan(sc, &subgoals, &sc.initial_state, &cfg).unwrap();
    let sim = simulate(&r.tree, sc, sc.initial_state.clone(), 10_000);
    let actions = sim
        .actions
        .iter()
        .map(|&a| sc.actions[a as usize].name.clone())
        .collect();
    (actions, r.cost, sim.cost)
}

#[test]
fn every_ipc_instance_parses_and_grounds() {
    let mut n = 0;
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(ipc())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    for dir in dirs {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            let stem = p.file_stem().unwrap().to_string_lossy().to_string();
            if p.extension().is_some_and(|x| x == "pddl") && stem != "domain" {
                let (d, pr) = parsed(&dir, &stem);
                let imp = to_scenario(&d, &pr).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                assert!(imp.stats.ground_actions > 0 && imp.stats.reached_atoms >= pr.init.len());
                assert_eq!(
                    imp.scenario.default_goal.as_deref(),
                    Some(imp.goal.text.as_str())
                );
                // Goal text with `-` in names re-parses once the goal parser accepts such names.
                if obtea_logic::parse_formula("a-b(c-d)").is_ok() || !imp.goal.text.contains('-') {
                    let again = imp.scenario.parse_goal(&imp.goal.text).unwrap();
                    assert_eq!(again.dnf, imp.goal.dnf, "{}", p.display());
                }
                n += 1;
            }
        }
    }
    assert!(n >= 42, "only {n} instances");
}

#[test]
fn elevators_costs_come_from_init_and_unreachable_moves_are_dropped() {
    let (d, pr) = parsed(&ipc().join("elevators08"), "p1");
    let imp = to_scenario(&d, &pr).unwrap();
    // p1's `:init` has no `travel-slow` value for n0 → n5; no slow elevator reaches both.
    assert!(!pr
        .values
        .contains_key(&("travel-slow".to_string(), vec!["n0".into(), "n5".into()])));
    assert!(imp
        .scenario
        .actions
        .iter()
        .all(|a| !a.name.starts_with("move-up-slow(") || !a.name.ends_with(",n0,n5)")));
    for a in imp
        .scenario
        .actions
        .iter()
        .filter(|a| a.name.starts_with("move-"))
    {
        let args: Vec<String> = a.name[a.name.find('(').unwrap() + 1..a.name.len() - 1]
            .split(',')
            .map(String::from)
            .collect();
        let f = if a.name.contains("slow") {
            "travel-slow"
        } else {
            "travel-fast"
        };
        let key = if a.name.starts_with("move-up") {
            vec![args[1].clone(), args[2].clone()]
        } else {
            vec![args[2].clone(), args[1].clone()]
        };
        assert_eq!(
            a.cost.to_string(),
            pr.values[&(f.to_string(), key)].text,
            "{}",
            a.name
        );
    }
    assert!(imp
        .scenario
        .actions
        .iter()
        .any(|a| a.name.starts_with("board(")));
}

#[test]
fn planned_trees_replay_on_the_pddl_task_at_the_optimal_cost() {
    let list = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/pddl/ipc-fd-optimal.txt"),
    )
    .unwrap();
    let mut n = 0;
    for line in list
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let (inst, optimum) = line.split_once(' ').unwrap();
        let (dir, name) = inst.split_once('/').unwrap();
        let (d, pr) = parsed(&ipc().join(dir), name);
        for algorithm in PLANNERS {
            let (actions, tree_cost, sim_cost) = plan_and_execute(&d, &pr, algorithm);
            let cost = validate_plan(&d, &pr, &actions)
                .unwrap_or_else(|e| panic!("{inst} ({algorithm}): {e}"));
            assert_eq!(
                (cost, sim_cost, tree_cost),
                (optimum.parse().unwrap(), cost, cost),
                "{inst} ({algorithm})"
            );
        }
        n += 1;
    }
    assert!(n >= 10);
}

#[test]
fn the_test_domains_replay_too() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/pddl");
    for name in ["blocksworld", "gripper", "logistics", "lights", "travel"] {
        let (dn, dt) = read(&dir.join(format!("{name}-domain.pddl")));
        let (pn, pt) = read(&dir.join(format!("{name}-p1.pddl")));
        let (d, pr) = (
            parse_domain(&dn, &dt).unwrap(),
            parse_problem(&pn, &pt).unwrap(),
        );
        for algorithm in PLANNERS {
            let (actions, tree_cost, sim_cost) = plan_and_execute(&d, &pr, algorithm);
            let what = format!("{name} ({algorithm})");
            assert_eq!(validate_plan(&d, &pr, &actions), Ok(tree_cost), "{what}");
            assert_eq!(sim_cost, tree_cost, "{what}");
            // A plan missing its last step does not reach the goal.
            if let Some((_, short)) = actions.split_last() {
                assert!(validate_plan(&d, &pr, short).is_err(), "{what}");
            }
        }
    }
}
