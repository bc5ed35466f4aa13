//! The ADL instances of `../shared/datasets/ipc-adl` that plan in well under a second here:
//! each is imported (quantifiers, disjunctions, conditional effects and derived predicates
//! compiled), planned with the default planner on PDDL input, and the tree simulated from the
//! start state must be a plan of the original task (`validate_plan`, ADL semantics) at Fast
//! Downward's optimal cost from `fd_reference.json`.

use obtea_bt::simulate;
use obtea_pddl::*;
use obtea_planner::{plan, Algorithm, PlannerConfig};
use std::path::PathBuf;

/// Instances (domain directory, number) whose import and search take < 1 s in a release build.
const FAST: &[(&str, &[u32])] = &[
    ("maintenance", &[1, 2, 3, 4, 5]),
    ("miconic-fulladl", &[1, 2, 3, 4, 5, 6]),
    ("miconic-simpleadl", &[5, 6, 7, 8]),
    ("movie98-adl", &[1, 2, 3, 4, 5]),
    ("openstacks06-adl", &[1, 2, 3, 4]),
    ("pathways", &[1, 2, 3, 4]),
    ("psr-middle", &[2, 9]),
    ("schedule", &[1, 2, 3, 4, 5, 6]),
];

fn dataset() -> PathBuf {
    let dir = obtea_scenario::datasets::default_dir().join("ipc-adl");
    assert!(
        dir.is_dir(),
        "{} not found: the tests expect shared/datasets beside the checkout",
        dir.display()
    );
    dir
}

#[test]
fn fast_adl_instances_plan_at_fast_downwards_cost() {
    let dir = dataset();
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("fd_reference.json")).unwrap())
            .unwrap();
    let mut n = 0;
    for &(domain, numbers) in FAST {
        for &k in numbers {
            let inst = format!("{domain}/{k}");
            let read = |f: String| {
                let p = dir.join(domain).join(f);
                (
                    p.display().to_string(),
                    std::fs::read_to_string(&p).unwrap(),
                )
            };
            let (dn, dt) = read(format!("d{k}.pddl"));
            let (pn, pt) = read(format!("p{k}.pddl"));
            let d = parse_domain(&dn, &dt).unwrap();
            let pr = parse_problem(&pn, &pt).unwrap();
            let imp = to_scenario(&d, &pr).unwrap_or_else(|e| panic!("{inst}: {e}"));
            let sc = &imp.scenario;
            let cfg = PlannerConfig {
                algorithm: Algorithm::PDDL_DEFAULT,
                ..Default::default()
            };
            let subgoals = imp.goal.subgoals(sc.n_atoms());
            let r = plan(sc, &subgoals, &sc.initial_state, &cfg)
                .unwrap_or_else(|e| panic!("{inst}: {e}"));
            let sim = simulate(&r.tree, sc, sc.initial_state.clone(), 10_000);
            let actions: Vec<String> = sim
                .actions
                .iter()
                .map(|&a| sc.actions[a as usize].name.clone())
                .collect();
            let cost = validate_plan(&d, &pr, &actions).unwrap_or_else(|e| panic!("{inst}: {e}"));
            let want = reference[&inst]["fd_cost"].as_u64().unwrap();
            assert_eq!((cost, sim.cost, r.cost), (want, want, want), "{inst}");
            n += 1;
        }
    }
    assert_eq!(n, 36);
}
