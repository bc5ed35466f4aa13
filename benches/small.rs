//! The fixed cost of one `plan()` call on tiny tasks: the paper's random setting (1,10,20,0)
//! (1 goal, 10 literals, 20 actions), where the per-goal analysis, the search's tables and the
//! tree building, not the search itself, decide the time. Each iteration is one whole
//! `obtea_planner::plan()` call — what a user makes once per goal — on the next of 200
//! generated problems, so the mean is over the setting, not one instance.
//! `cargo bench -p obtea-benches --bench small`

use criterion::{criterion_group, criterion_main, Criterion};
use obtea_planner::{plan, Algorithm, PlannerConfig};
use obtea_random::{generate_many, RandomSetting};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("small");
    for s in [
        RandomSetting::new(1, 10, 20, 0),
        RandomSetting::new(1, 50, 210, 0),
    ] {
        let problems = generate_many(&s, 200, 1);
        for algorithm in [Algorithm::Obtea, Algorithm::ObteaAstar] {
            let cfg = PlannerConfig {
                algorithm,
                ..Default::default()
            };
            let mut i = 0;
            g.bench_function(format!("plan/{algorithm}/{s}"), |b| {
                b.iter(|| {
                    i = (i + 1) % problems.len();
                    let p = &problems[i];
                    black_box(
                        plan(&p.scenario, std::slice::from_ref(&p.goal), &p.start, &cfg)
                            .unwrap()
                            .cost,
                    )
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
