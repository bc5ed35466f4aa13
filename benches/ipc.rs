//! IPC instances (`../shared/datasets/ipc`): one whole `plan()` call per instance with OBTEA, its
//! A* variant (both switch to the forward LM-cut search on large tasks) and obtea-forward (that
//! search from the start, the default on PDDL input), and the LM-cut
//! heuristic alone from the start state. Instances are small ones that every variant solves in
//! well under a second; compare rows within one run.
//! `cargo bench -p obtea-benches --bench ipc`

use criterion::{criterion_group, criterion_main, Criterion};
use obtea_planner::{plan, Algorithm, LmCutHeuristic, PlannerConfig};
use obtea_scenario::{datasets, Condition, Scenario};
use std::hint::black_box;

/// The scenario and sub-goals of `<domain>/<instance>.pddl`.
fn instance(domain: &str, problem: &str) -> (Scenario, Vec<Condition>) {
    let dir = datasets::default_dir().join("ipc").join(domain);
    let imported = obtea_pddl::from_files(
        &dir.join("domain.pddl"),
        &dir.join(format!("{problem}.pddl")),
    )
    .unwrap_or_else(|e| panic!("{domain}/{problem}: {e}"));
    // The problem's goal comes checked with the scenario.
    let sc = imported.scenario;
    let subgoals = imported.goal.subgoals(sc.n_atoms());
    (sc, subgoals)
}

const INSTANCES: [(&str, &str); 5] = [
    ("blocks", "p9"),
    ("gripper", "p2"),
    ("logistics", "p3"),
    ("satellite04", "p2"),
    ("transport08", "p2"),
];

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("ipc_plan");
    g.sample_size(10);
    for (d, p) in INSTANCES {
        let (sc, subgoals) = instance(d, p);
        for algorithm in Algorithm::OPTIMAL {
            let cfg = PlannerConfig {
                algorithm,
                ..Default::default()
            };
            g.bench_function(format!("{algorithm}/{d}-{p}"), |b| {
                b.iter(|| black_box(plan(&sc, &subgoals, &sc.initial_state, &cfg).unwrap().cost))
            });
        }
    }
    g.finish();
    let mut g = c.benchmark_group("lmcut_start");
    for (d, p) in INSTANCES {
        let (sc, subgoals) = instance(d, p);
        let mut h = LmCutHeuristic::new(&sc, &sc.initial_state, &subgoals[0]);
        g.bench_function(format!("{d}-{p}"), |b| {
            b.iter(|| black_box(h.estimate(&sc.initial_state)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
