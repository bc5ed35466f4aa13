//! Benchmark (not a test): `POST /api/plan` latency against planning in-process, over the café
//! BTPG goals, and plan throughput with 2 workers beside the CLI's `plan --goals`.
//!
//! ```sh
//! cargo run --release -p obtea-serve --example api_latency -- \
//!     ../shared/datasets/btpg target/release/obtea
//! ```
//!
//! Prints the p50 and p90 of each (in-process: goal parsing and planning, what a handler does;
//! API: the whole HTTP round trip on loopback), then goals per second for 2 client connections
//! against a server with 2 workers, and for `obtea plan --goals` on the same files.

use obtea_scenario::Scenario;
use obtea_serve::{App, ServeConfig};
use serde_json::json;
use std::time::{Duration, Instant};

const ROUNDS: usize = 5;

fn percentile(mut v: Vec<Duration>, p: f64) -> Duration {
    v.sort();
    v[((v.len() - 1) as f64 * p).round() as usize]
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

#[tokio::main(flavor = "multi_thread", worker_threads = 2)]
async fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let data = std::path::PathBuf::from(args.first().map_or("../shared/datasets/btpg", |s| s));
    let cli = args.get(1).cloned();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/cafe.toml");
    let sc = Scenario::from_toml(root, &std::fs::read_to_string(root).unwrap()).unwrap();
    let files: Vec<_> = ["single", "multi", "mix"]
        .iter()
        .map(|k| data.join(format!("RW_{k}_100_processed_data.txt")))
        .collect();
    let mut goals = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        for g in obtea_scenario::datasets::parse_btpg_goals(&text).unwrap() {
            goals.push(g.goal);
        }
    }
    let cfg = obtea_planner::PlannerConfig::default();
    let mut local = Vec::new();
    for _ in 0..ROUNDS {
        for g in &goals {
            let t = Instant::now();
            let goal = sc.parse_goal(g).unwrap();
            obtea_planner::plan(&sc, &goal.subgoals(sc.n_atoms()), &sc.initial_state, &cfg)
                .unwrap();
            local.push(t.elapsed());
        }
    }
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let base = format!("http://{}/api/plan", listener.local_addr().unwrap());
    let config = ServeConfig {
        workers: 2,
        ..ServeConfig::default()
    };
    tokio::spawn(obtea_serve::serve(listener, App::new(vec![sc], config)));
    let client = reqwest::Client::new();
    let post = |c: reqwest::Client, url: String, goal: String| async move {
        let r = c
            .post(url)
            .json(&json!({"scenario": "cafe", "goal": goal}))
            .send()
            .await
            .unwrap();
        assert!(r.status().is_success(), "{}", r.text().await.unwrap());
        r.bytes().await.unwrap();
    };
    for g in goals.iter().take(20) {
        post(client.clone(), base.clone(), g.clone()).await; // warm-up
    }
    let mut remote = Vec::new();
    for _ in 0..ROUNDS {
        for g in &goals {
            let t = Instant::now();
            post(client.clone(), base.clone(), g.clone()).await;
            remote.push(t.elapsed());
        }
    }
    println!("{} café goals x {ROUNDS} rounds", goals.len());
    for (name, v) in [("in-process", local), ("API", remote)] {
        println!(
            "  {name:<10} p50 {:.3} ms  p90 {:.3} ms",
            ms(percentile(v.clone(), 0.5)),
            ms(percentile(v, 0.9))
        );
    }
    let t = Instant::now();
    let halves: Vec<Vec<String>> = [0, 1]
        .iter()
        .map(|h| goals.iter().skip(*h).step_by(2).cloned().collect())
        .collect();
    let tasks: Vec<_> = halves
        .into_iter()
        .map(|half| {
            let (c, url) = (client.clone(), base.clone());
            tokio::spawn(async move {
                for _ in 0..ROUNDS {
                    for g in &half {
                        post(c.clone(), url.clone(), g.clone()).await;
                    }
                }
            })
        })
        .collect();
    for task in tasks {
        task.await.unwrap();
    }
    let api_rate = (goals.len() * ROUNDS) as f64 / t.elapsed().as_secs_f64();
    println!("  throughput, API with 2 workers and 2 connections: {api_rate:.0} goals/s");
    if let Some(bin) = cli {
        let t = Instant::now();
        for _ in 0..ROUNDS {
            for f in &files {
                let out = std::process::Command::new(&bin)
                    .args(["plan", root, "--goals"])
                    .arg(f)
                    .output()
                    .unwrap();
                assert!(
                    out.status.success(),
                    "{}",
                    String::from_utf8_lossy(&out.stderr)
                );
            }
        }
        let rate = (goals.len() * ROUNDS) as f64 / t.elapsed().as_secs_f64();
        println!("  throughput, `obtea plan --goals` (all cores, process start included): {rate:.0} goals/s");
    }
}
