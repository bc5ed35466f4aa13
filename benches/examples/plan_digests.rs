//! One digest per benchmark set and planner, so that two builds can be checked to plan every
//! set to identical trees (`scripts/plan-digests.sh` runs it). Sets: the BTPG goal files of the
//! café (RW), VirtualHome (VH) and RoboHow-small (RHS) scenarios, 100 random problems of
//! several settings, and every IPC instance under `<datasets>/ipc`. Each digest hashes, per
//! planning call, the tree, its cost, the expansion counts and every sub-goal's status, cost
//! and path, or the error's kind (never its text: a limit error holds the elapsed time).
//!
//! `plan_digests [EXPANSION_CAP [SECONDS]]`: each sub-goal search is capped at EXPANSION_CAP
//! expanded conditions or states (default 5 000: deterministic, and past the 4 096 after which
//! the backward planners switch to the forward search) and each call at SECONDS of wall-clock
//! time (default 30, a safety net). A call stopped by the clock is named on stderr: its digest
//! line is then only comparable if the same calls time out in both builds.

use obtea_planner::{plan, Algorithm, PlanError, PlanResult, PlannerConfig};
use obtea_random::{generate_many, RandomSetting};
use obtea_scenario::{datasets, Condition, Scenario, State};
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::time::Duration;

/// The digest of one set planned by one planner.
struct SetDigest {
    calls: usize,
    total_cost: u64,
    timed_out: usize,
    hasher: DefaultHasher,
}

impl SetDigest {
    fn new() -> Self {
        SetDigest {
            calls: 0,
            total_cost: 0,
            timed_out: 0,
            hasher: DefaultHasher::new(),
        }
    }

    fn add(&mut self, name: &str, outcome: &Result<PlanResult, PlanError>) {
        self.calls += 1;
        match outcome {
            Ok(r) => {
                self.total_cost += r.cost;
                (0u8, &r.tree, r.cost, r.expanded, r.explored).hash(&mut self.hasher);
                for s in &r.subgoals {
                    (
                        format!("{:?}", s.status),
                        s.cost,
                        &s.path,
                        s.expanded,
                        s.explored,
                    )
                        .hash(&mut self.hasher);
                }
            }
            Err(e) => {
                if let PlanError::LimitReached {
                    limit: obtea_planner::Limit::Time,
                    ..
                } = e
                {
                    self.timed_out += 1;
                    eprintln!("{name}: stopped by the clock");
                }
                (1u8, error_kind(e)).hash(&mut self.hasher);
            }
        }
    }

    fn print(&self, set: &str, algorithm: Algorithm) {
        println!(
            "{set:<24} {:<13} calls {:>4} cost {:>8} timed-out {} digest {:016x}",
            algorithm.to_string(),
            self.calls,
            self.total_cost,
            self.timed_out,
            self.hasher.finish()
        );
    }
}

/// What an error says, without the elapsed time a limit error carries.
fn error_kind(e: &PlanError) -> String {
    match e {
        PlanError::LimitReached { limit, subgoal, .. } => format!("limit {limit:?} at {subgoal}"),
        PlanError::Unreachable { subgoals } => {
            let statuses: Vec<String> = subgoals
                .iter()
                .map(|s| format!("{:?}/{}", s.status, s.expanded))
                .collect();
            format!("unreachable {statuses:?}")
        }
        other => other.to_string(),
    }
}

/// Plans every problem of one set with every planner and prints a line per planner.
fn digest_set(
    set: &str,
    problems: &[(String, &Scenario, Vec<Condition>, State)],
    base: &PlannerConfig,
) {
    for algorithm in Algorithm::ALL {
        let cfg = PlannerConfig {
            algorithm,
            ..base.clone()
        };
        let mut d = SetDigest::new();
        for (name, sc, subgoals, start) in problems {
            d.add(
                &format!("{set} {name} {algorithm}"),
                &plan(sc, subgoals, start, &cfg),
            );
        }
        d.print(set, algorithm);
    }
}

fn btpg_sets(base: &PlannerConfig) {
    for (prefix, file) in [
        ("RW", "cafe.toml"),
        ("VH", "virtualhome.toml"),
        ("RHS", "robothow_small.toml"),
    ] {
        let sc = obtea_benches::scenario(file);
        for set in ["single", "multi", "mix"] {
            let problems: Vec<_> = obtea_benches::goal_set(&sc, prefix, set)
                .into_iter()
                .enumerate()
                .map(|(i, g)| (format!("#{i}"), &sc, g, sc.initial_state.clone()))
                .collect();
            digest_set(&format!("btpg {prefix}_{set}"), &problems, base);
        }
    }
}

fn random_sets(base: &PlannerConfig) {
    for setting in [
        RandomSetting::new(1, 10, 20, 0),
        RandomSetting::new(1, 50, 210, 0),
        RandomSetting::new(100, 10, 10, 0),
        RandomSetting::new(100, 50, 10, 5),
    ] {
        let generated = generate_many(&setting, 100, 1);
        let problems: Vec<_> = generated
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let subgoals = vec![p.goal.clone()];
                (format!("#{i}"), &p.scenario, subgoals, p.start.clone())
            })
            .collect();
        digest_set(&format!("random {setting}"), &problems, base);
    }
}

fn ipc_sets(base: &PlannerConfig) {
    let root = datasets::default_dir().join("ipc");
    let mut domains: Vec<_> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("{}: {e}", root.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("domain.pddl").is_file())
        .collect();
    domains.sort();
    for dir in domains {
        let mut instances: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "pddl") && !p.ends_with("domain.pddl"))
            .collect();
        instances.sort();
        let tasks: Vec<(String, Scenario, Vec<Condition>)> = instances
            .iter()
            .map(|p| {
                let t = obtea_pddl::from_files(&dir.join("domain.pddl"), p)
                    .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                let subgoals = t.goal.subgoals(t.scenario.n_atoms());
                let name = p.file_stem().unwrap().to_string_lossy().into_owned();
                (name, t.scenario, subgoals)
            })
            .collect();
        let problems: Vec<_> = tasks
            .iter()
            .map(|(n, sc, g)| (n.clone(), sc, g.clone(), sc.initial_state.clone()))
            .collect();
        let domain = dir.file_name().unwrap().to_string_lossy();
        digest_set(&format!("ipc {domain}"), &problems, base);
    }
}

fn main() {
    let (args, _) = obtea_benches::call_args("plan_digests [EXPANSION_CAP [SECONDS]]");
    let base = PlannerConfig {
        max_expanded: Some(args.first().copied().unwrap_or(5_000)),
        timeout: Some(Duration::from_secs(
            args.get(1).copied().unwrap_or(30) as u64
        )),
        ..Default::default()
    };
    btpg_sets(&base);
    random_sets(&base);
    ipc_sets(&base);
}
