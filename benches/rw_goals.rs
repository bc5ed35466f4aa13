//! OBTEA on the 210 BTPG café goals: time per goal set, reported per goal.
//! `cargo bench -p obtea-benches --bench rw_goals`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use obtea_benches::{goal_set, scenario};
use obtea_planner::{plan, PlannerConfig};

fn rw(c: &mut Criterion) {
    let sc = scenario("cafe.toml");
    let cfg = PlannerConfig::default();
    let mut group = c.benchmark_group("rw_obtea");
    for set in ["single", "multi", "mix"] {
        let goals = goal_set(&sc, "RW", set);
        group.throughput(Throughput::Elements(goals.len() as u64));
        group.bench_function(set, |b| {
            b.iter(|| {
                for g in &goals {
                    std::hint::black_box(plan(&sc, g, &sc.initial_state, &cfg).unwrap());
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, rw);
criterion_main!(benches);
