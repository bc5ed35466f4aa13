//! OBTEA and the BT Expansion baseline on three of the paper's random settings, plus the
//! propositional settings the authors' Python timings are quoted for.
//! `cargo bench -p obtea-benches --bench random`

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use obtea_planner::{plan, Algorithm, PlannerConfig};
use obtea_random::{generate_many, RandomSetting};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let settings = [
        RandomSetting::new(100, 10, 10, 0),
        RandomSetting::new(100, 50, 10, 5),
        RandomSetting::new(300, 50, 50, 5),
        RandomSetting::new(1, 10, 20, 0),
        RandomSetting::new(1, 50, 210, 0),
    ];
    let mut g = c.benchmark_group("random");
    g.sample_size(20);
    for s in &settings {
        let problems = generate_many(s, 8, 1);
        for alg in [Algorithm::BtExpansion, Algorithm::Obtea] {
            let depth = if alg == Algorithm::Obtea {
                obtea_planner::DEFAULT_COMPACTION_DEPTH
            } else {
                0
            };
            let cfg = PlannerConfig {
                algorithm: alg,
                compaction_depth: depth,
                ..Default::default()
            };
            let mut i = 0;
            g.bench_function(format!("{alg}/{s}"), |b| {
                b.iter_batched(
                    || {
                        i = (i + 1) % problems.len();
                        &problems[i]
                    },
                    |p| {
                        black_box(
                            plan(&p.scenario, std::slice::from_ref(&p.goal), &p.start, &cfg)
                                .unwrap()
                                .cost,
                        )
                    },
                    BatchSize::SmallInput,
                )
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
