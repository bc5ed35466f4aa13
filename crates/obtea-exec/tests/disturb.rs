//! The disturbance experiment, bounded: every café goal and a sample of VirtualHome goals run in
//! seeded disturbed worlds (events at 0.2 per action, failures at 0.1). Whenever the goal is
//! reachable after the last disturbance the run succeeds and the cost executed after it is the
//! exact optimum from that state; every replan has a failure reason. Both optimal planners are
//! run (obtea, and obtea-astar, the fast replanning option). No timing is asserted.

use obtea_exec::{run_disturbed, DisturbConfig, ExecConfig, Finish, OptimalityCheck};
use obtea_planner::{Algorithm, PlannerConfig};
use obtea_scenario::{datasets, Goal, Scenario};
use std::path::PathBuf;

fn scenario(file: &str) -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(file);
    Scenario::from_file(p).unwrap_or_else(|e| panic!("{e}"))
}

fn goals(sc: &Scenario, prefix: &str) -> Vec<(String, Goal)> {
    datasets::btpg_goals(&datasets::default_dir(), prefix)
        .unwrap_or_else(|e| panic!("dataset missing: {e}"))
        .into_iter()
        .map(|(name, g)| (name, sc.parse_goal(&g.goal).unwrap()))
        .collect()
}

fn exec_config(algorithm: Algorithm) -> ExecConfig {
    ExecConfig {
        planner: PlannerConfig {
            algorithm,
            ..Default::default()
        },
        ..Default::default()
    }
}

/// Runs every goal with `seeds` seeds; asserts success, optimality and counts what was checked.
fn check(
    sc: &Scenario,
    goals: &[(String, Goal)],
    seeds: u64,
    algorithm: Algorithm,
) -> (usize, usize) {
    let dcfg = DisturbConfig {
        event_rate: 0.2,
        failure_rate: 0.1,
        max_disturbances: 10,
    };
    let (mut checked, mut disturbed) = (0, 0);
    for (name, goal) in goals {
        for seed in 0..seeds {
            let r =
                run_disturbed(sc, goal, &exec_config(algorithm), dcfg, seed, 2_000_000).unwrap();
            assert!(
                r.inapplicable == 0,
                "{name} seed {seed}: the tree ran an inapplicable action"
            );
            match r.check {
                OptimalityCheck::Checked { executed, optimal } => {
                    assert_eq!(r.finish, Finish::Success, "{name} seed {seed}: {r:?}");
                    assert_eq!(
                        executed, optimal,
                        "{name} seed {seed}: cost after the last disturbance is not optimal: {:?}",
                        r.disturbances
                    );
                    checked += 1;
                }
                OptimalityCheck::Unreachable => {
                    assert_eq!(r.finish, Finish::Unreachable, "{name} seed {seed}: {r:?}")
                }
                OptimalityCheck::GaveUp => {}
            }
            assert_eq!(
                r.replans,
                r.replans_no_condition + r.replans_action_failed,
                "{name}: a replan without a failure reason"
            );
            disturbed += usize::from(!r.disturbances.is_empty());
        }
    }
    (checked, disturbed)
}

#[test]
fn cafe_goals_survive_disturbances_optimally() {
    let sc = scenario("cafe.toml");
    let goals = goals(&sc, "RW");
    assert_eq!(goals.len(), 210);
    for algorithm in [Algorithm::Obtea, Algorithm::ObteaAstar] {
        let (checked, disturbed) = check(&sc, &goals, 2, algorithm);
        // The check must have had something to check.
        assert!(checked >= goals.len(), "only {checked} runs checked");
        assert!(
            disturbed >= goals.len() / 2,
            "only {disturbed} runs disturbed"
        );
    }
}

#[test]
fn virtualhome_sample_survives_disturbances_optimally() {
    let sc = scenario("virtualhome.toml");
    let all = goals(&sc, "VH");
    assert_eq!(all.len(), 300);
    let sample: Vec<_> = all.into_iter().step_by(10).collect();
    for algorithm in [Algorithm::Obtea, Algorithm::ObteaAstar] {
        let (checked, disturbed) = check(&sc, &sample, 2, algorithm);
        assert!(checked >= sample.len(), "only {checked} runs checked");
        assert!(
            disturbed >= sample.len() / 2,
            "only {disturbed} runs disturbed"
        );
    }
}
