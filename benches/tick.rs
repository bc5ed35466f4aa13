//! Tick engine throughput: condition-node evaluations per second on a large tree (OBTEA without
//! compaction on a (100,50,50,5) random problem, ticked from the start state and from random
//! states). `cargo bench -p obtea-benches --bench tick`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use obtea_bt::{tick, SymbolicWorld, TickCounters};
use obtea_planner::{plan, PlannerConfig};
use obtea_random::{generate, RandomSetting};
use rand::{Rng, SeedableRng};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // The problem with the largest tree among the first few seeds.
    let s = RandomSetting::new(100, 50, 50, 5);
    let cfg = PlannerConfig {
        compaction_depth: 0,
        ..Default::default()
    };
    let (p, tree) = (0..20)
        .map(|seed| {
            let p = generate(&s, seed);
            let t = plan(&p.scenario, std::slice::from_ref(&p.goal), &p.start, &cfg)
                .unwrap()
                .tree;
            (p, t)
        })
        .max_by_key(|(_, t)| t.counts().nodes)
        .unwrap();
    let counts = tree.counts();
    // States: the start and random perturbations of it on the goal object's atoms.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let atoms: Vec<usize> = p.goal.pos.ones().chain(p.start.0.ones()).collect();
    let states: Vec<_> = (0..64)
        .map(|_| {
            let mut st = p.start.clone();
            for &a in &atoms {
                st.0.set(a, rng.gen_bool(0.5));
            }
            st
        })
        .collect();
    // Condition nodes ticked per pass over the states.
    let mut per_pass = TickCounters::default();
    for st in &states {
        let mut w = SymbolicWorld::new(&p.scenario, st.clone());
        tick(&tree, &mut w, &mut per_pass);
    }
    eprintln!(
        "tree: {} nodes, {} conditions, {} literals; one pass = {} condition nodes, {} literals",
        counts.nodes,
        counts.conditions,
        counts.literals,
        per_pass.condition_node_ticks,
        per_pass.condition_ticks
    );
    let mut g = c.benchmark_group("tick");
    g.throughput(Throughput::Elements(per_pass.condition_node_ticks));
    g.bench_function("condition_nodes", |b| {
        b.iter(|| {
            let mut k = TickCounters::default();
            for st in &states {
                let mut w = SymbolicWorld::new(&p.scenario, st.clone());
                black_box(tick(&tree, &mut w, &mut k));
            }
            k.condition_node_ticks
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
