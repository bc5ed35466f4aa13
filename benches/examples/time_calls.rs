//! Time per `plan()` call on a busy machine (docs/performance.md, "Small problems"): plans each
//! of the 200 generated problems of one random setting once per pass, times every pass, and
//! prints the fastest pass's and the median pass's mean per call. Another job taking the core
//! slows some passes, not all, so the fastest pass is close to the idle figure where
//! criterion's mean over samples is not. The result is dropped inside the timing, as in the
//! `small` bench. `cargo build --release -p obtea-benches --example time_calls`, then
//! `target/release/examples/time_calls O PC PA MAC [PASSES]` (defaults: 1 10 20 0, 500
//! passes); `OBTEA_PLANNER=obtea-astar` (or another planner name) plans with that planner, and
//! `OBTEA_PROBLEMS=N` cycles N problems instead of 200 (fewer problems: their data stay in
//! cache and their branches get learnt, which shows how much of a call's time those take).

use obtea_planner::plan;
use obtea_random::{generate_many, RandomSetting};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let (args, cfg) = obtea_benches::call_args("time_calls [O PC PA MAC [PASSES]]");
    let arg = |i: usize, default: usize| args.get(i).copied().unwrap_or(default);
    let setting = RandomSetting::new(arg(0, 1), arg(1, 10), arg(2, 20), arg(3, 0));
    let count = std::env::var("OBTEA_PROBLEMS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200)
        .max(1);
    let problems = generate_many(&setting, count, 1);
    let mut per_call: Vec<f64> = (0..arg(4, 500).max(1))
        .map(|_| {
            let t0 = Instant::now();
            for p in &problems {
                let r = plan(&p.scenario, std::slice::from_ref(&p.goal), &p.start, &cfg);
                black_box(r.map(|r| r.cost).ok());
            }
            t0.elapsed().as_secs_f64() * 1e6 / problems.len() as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    println!(
        "{setting} {}: {} passes of {} calls, fastest pass {:.3} us per call, median pass {:.3} us",
        cfg.algorithm,
        per_call.len(),
        problems.len(),
        per_call[0],
        per_call[per_call.len() / 2]
    );
}
