//! Quick look at one setting: `cargo run --release -p obtea-random --example probe -- 100 10 10 0 20`.
use obtea_random::experiment::{run_problem, ExperimentConfig, SettingSummary};
use obtea_random::{generate, problem_seed, RandomSetting};
use std::time::Instant;

fn main() {
    let a: Vec<usize> = std::env::args()
        .skip(1)
        .map(|x| x.parse().expect("number"))
        .collect();
    let s = RandomSetting::new(a[0], a[1], a[2], a[3]);
    let n = a.get(4).copied().unwrap_or(20);
    let cfg = ExperimentConfig::default();
    let mut rs = Vec::new();
    let mut gen = 0.0;
    for i in 0..n {
        let t = Instant::now();
        let p = generate(&s, problem_seed(1, i));
        gen += t.elapsed().as_secs_f64();
        let r = run_problem(&p, &cfg);
        if !r.violations.is_empty() {
            eprintln!("problem {i}: {:?}", r.violations);
        }
        rs.push(r);
    }
    let sum = SettingSummary::from_results(&s, &rs, gen * 1e3 / n as f64);
    println!("{sum:#?}");
}
