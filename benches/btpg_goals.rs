//! OBTEA and its A* variant on the BTPG goal sets: the café (RW, 210 goals), VirtualHome (VH,
//! 300) and RobotHow-small (RHS, 300). Criterion reports time per goal set; divide by the
//! element count (shown as throughput) for time per goal.
//! `cargo bench -p obtea-benches --bench btpg_goals`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use obtea_benches::{goal_set, scenario};
use obtea_planner::{plan_with_context, Algorithm, PlannerConfig, PlanningContext};

fn family(c: &mut Criterion, file: &str, prefix: &str, algorithms: &[Algorithm]) {
    let sc = scenario(file);
    let ctx = PlanningContext::new(&sc, &sc.initial_state);
    for &algorithm in algorithms {
        let cfg = PlannerConfig {
            algorithm,
            ..Default::default()
        };
        let mut group = c.benchmark_group(format!("{prefix}_{algorithm}"));
        for set in ["single", "multi", "mix"] {
            let goals = goal_set(&sc, prefix, set);
            group.throughput(Throughput::Elements(goals.len() as u64));
            group.bench_function(set, |b| {
                b.iter(|| {
                    for g in &goals {
                        std::hint::black_box(plan_with_context(&sc, &ctx, g, &cfg).unwrap());
                    }
                })
            });
        }
        group.finish();
    }
}

fn benches(c: &mut Criterion) {
    family(
        c,
        "cafe.toml",
        "RW",
        &[
            Algorithm::Obtea,
            Algorithm::ObteaAstar,
            Algorithm::BtExpansion,
        ],
    );
    family(
        c,
        "virtualhome.toml",
        "VH",
        &[Algorithm::Obtea, Algorithm::ObteaAstar],
    );
    family(
        c,
        "robothow_small.toml",
        "RHS",
        &[Algorithm::Obtea, Algorithm::ObteaAstar],
    );
}

fn context(c: &mut Criterion) {
    let sc = scenario("virtualhome.toml");
    c.bench_function("VH_context", |b| {
        b.iter(|| PlanningContext::new(&sc, &sc.initial_state))
    });
}

criterion_group!(name = btpg; config = Criterion::default().sample_size(20); targets = benches, context);
criterion_main!(btpg);
