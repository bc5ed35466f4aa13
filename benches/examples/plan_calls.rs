//! A fixed workload of `plan()` calls for instruction counts (docs/performance.md, "Small
//! problems"): plans each of the 200 generated problems of one random setting once per pass,
//! so two builds count the same calls (criterion's profile mode runs a time, not a number of
//! calls). `cargo build --release -p obtea-benches --example plan_calls`, then
//! `valgrind --tool=callgrind --toggle-collect='obtea_planner::plan' target/release/examples/plan_calls O PC PA MAC [PASSES]`
//! (defaults: 1 10 20 0, 5 passes); prints the calls made and the sum of the costs.

use obtea_planner::{plan, PlannerConfig};
use obtea_random::{generate_many, RandomSetting};

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| {
            a.parse().unwrap_or_else(|e| {
                eprintln!("usage: plan_calls [O PC PA MAC [PASSES]]: `{a}`: {e}");
                std::process::exit(2)
            })
        })
        .collect();
    let arg = |i: usize, default: usize| args.get(i).copied().unwrap_or(default);
    let setting = RandomSetting::new(arg(0, 1), arg(1, 10), arg(2, 20), arg(3, 0));
    let problems = generate_many(&setting, 200, 1);
    let cfg = PlannerConfig::default();
    let (mut calls, mut total) = (0usize, 0u64);
    for _ in 0..arg(4, 5) {
        for p in &problems {
            match plan(&p.scenario, std::slice::from_ref(&p.goal), &p.start, &cfg) {
                Ok(r) => total += r.cost,
                Err(e) => eprintln!("{setting}: {e}"),
            }
            calls += 1;
        }
    }
    println!("{setting}: {calls} calls, total cost {total}");
}
