//! A fixed workload of `plan()` calls for instruction counts (docs/performance.md, "Small
//! problems"): plans each of the 200 generated problems of one random setting once per pass,
//! so two builds count the same calls (criterion's profile mode runs a time, not a number of
//! calls). `cargo build --release -p obtea-benches --example plan_calls`, then
//! `valgrind --tool=callgrind --toggle-collect='obtea_planner::plan' target/release/examples/plan_calls O PC PA MAC [PASSES]`
//! (defaults: 1 10 20 0, 5 passes); prints the calls made, the sum of the costs and a digest
//! of every tree, path and expansion count (so two builds can be checked to plan alike), and
//! with `OBTEA_PLANNER=obtea-astar` (or another planner name) plans with that planner.

use obtea_planner::plan;
use obtea_random::{generate_many, RandomSetting};
use std::hash::{Hash, Hasher};

fn main() {
    let (args, cfg) = obtea_benches::call_args("plan_calls [O PC PA MAC [PASSES]]");
    let arg = |i: usize, default: usize| args.get(i).copied().unwrap_or(default);
    let setting = RandomSetting::new(arg(0, 1), arg(1, 10), arg(2, 20), arg(3, 0));
    let problems = generate_many(&setting, 200, 1);
    let (mut calls, mut total) = (0usize, 0u64);
    let (mut expanded, mut explored) = (0usize, 0usize);
    let mut digest = std::collections::hash_map::DefaultHasher::new();
    for _ in 0..arg(4, 5) {
        for p in &problems {
            match plan(&p.scenario, std::slice::from_ref(&p.goal), &p.start, &cfg) {
                Ok(r) => {
                    total += r.cost;
                    (expanded, explored) = (expanded + r.expanded, explored + r.explored);
                    (&r.tree, r.expanded, r.explored).hash(&mut digest);
                    for s in &r.subgoals {
                        (&s.path, format!("{:?}", s.status), s.cost).hash(&mut digest);
                    }
                }
                Err(e) => eprintln!("{setting}: {e}"),
            }
            calls += 1;
        }
    }
    println!(
        "{setting} {}: {calls} calls, total cost {total}, mean expanded {:.2}, mean explored {:.2}, digest {:016x}",
        cfg.algorithm,
        expanded as f64 / calls.max(1) as f64,
        explored as f64 / calls.max(1) as f64,
        digest.finish()
    );
}
