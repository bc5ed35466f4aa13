//! Loading (validation + grounding) at scale, issue 12's representation bar: `n` objects of one
//! type with one unary action, and the café with `n` more items, from TOML text to a grounded
//! `Scenario`. Time only; peak memory is measured on `obtea check` (docs/performance.md,
//! "Memory"). `cargo bench -p obtea-benches --bench grounding`

use criterion::{criterion_group, criterion_main, Criterion};
use obtea_benches::{repo_root, scale};
use obtea_scenario::Scenario;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let cafe = std::fs::read_to_string(repo_root().join("scenarios/cafe.toml"))
        .unwrap_or_else(|e| panic!("scenarios/cafe.toml: {e}"));
    let mut g = c.benchmark_group("grounding");
    g.sample_size(10);
    let inputs = [
        ("unary", 10_000, scale::one_unary_action_toml(10_000)),
        ("unary", 100_000, scale::one_unary_action_toml(100_000)),
        ("cafe", 100, scale::cafe_with_items_toml(&cafe, 100)),
        ("cafe", 1_000, scale::cafe_with_items_toml(&cafe, 1_000)),
    ];
    for (name, n, text) in &inputs {
        g.bench_function(format!("{name}/{n}"), |b| {
            b.iter(|| {
                let sc = Scenario::from_toml("scale.toml", black_box(text))
                    .unwrap_or_else(|e| panic!("{e}"));
                black_box(sc.actions.len())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
