//! `obtea bench disturb`: every goal of one or more goal files run by the executor in seeded
//! disturbed worlds (obtea-exec's `run_disturbed`); one table row per goal file with the
//! success rate, ticks, replans, replan latency and the optimality of the cost executed after
//! the last disturbance (checked by exact forward search).

use crate::exit::{CliError, CliResult, Code};
use crate::input::{parse_goal_entry, Inputs};
use crate::output::{check_out_names, write_outputs, write_stdout, Table};
use crate::progress;
use clap::Args;
use obtea_exec::{run_disturbed, DisturbConfig, DisturbedRun, Finish};
use serde_json::json;
use std::path::PathBuf;
use std::time::Duration;

#[derive(Args)]
pub struct DisturbArgs {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Goal files (BTPG `Goals:` entries, or one formula per line); one table row each.
    #[arg(long, required = true, num_args = 1..)]
    pub goals: Vec<PathBuf>,
    /// Probability of an exogenous event after each action.
    #[arg(long, default_value_t = 0.1)]
    pub event_rate: f64,
    /// Probability that an action fails.
    #[arg(long, default_value_t = 0.1)]
    pub failure_rate: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Runs (seeds) per goal.
    #[arg(long, default_value_t = 1)]
    pub runs: u64,
    /// Disturbances (events and failures) per run at most.
    #[arg(long, default_value_t = 20)]
    pub max_disturbances: usize,
    #[command(flatten)]
    pub exec: crate::args::ExecArgs,
    /// Expansion bound of the exact forward search that checks optimality.
    #[arg(long, default_value_t = 2_000_000)]
    pub forward_limit: usize,
    /// Write the table also as .md, .csv or .json (repeatable).
    #[arg(long)]
    pub out: Vec<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Default, serde::Serialize)]
struct SetRow {
    set: String,
    goals: usize,
    runs: usize,
    /// Runs where the goal was reachable after the last disturbance.
    reachable: usize,
    /// Reachable runs that reached the goal.
    success: usize,
    /// Runs where the forward search gave up (reachability unknown).
    unknown: usize,
    /// Runs that ended by a bound (ticks, replans, time, planner limit).
    bounded: usize,
    /// Successful runs whose cost after the last disturbance was checked, and those optimal.
    optimal_checked: usize,
    optimal: usize,
    mean_disturbances: f64,
    mean_ticks: f64,
    mean_replans: f64,
    replans_no_condition: u64,
    replans_action_failed: u64,
    /// Replan latencies the figures below rest on (every failure-caused replan of the set).
    replan_latency_samples: usize,
    /// `None` when there was no replan (not 0 ms); p99 also when fewer than
    /// [`MIN_P99_SAMPLES`] replans, where it would only be the maximum again.
    replan_latency_mean_ms: Option<f64>,
    replan_latency_p50_ms: Option<f64>,
    replan_latency_p99_ms: Option<f64>,
    replan_latency_max_ms: Option<f64>,
}

/// Fewest samples a p99 is reported for: with fewer, the 99th percentile is the maximum.
const MIN_P99_SAMPLES: usize = 100;

fn percentile(sorted: &[Duration], q: f64) -> Duration {
    if sorted.is_empty() {
        return Duration::ZERO;
    }
    let i = ((sorted.len() as f64 * q).ceil() as usize).clamp(1, sorted.len()) - 1;
    sorted[i]
}

fn summarise(set: String, goals: usize, runs: &[DisturbedRun]) -> SetRow {
    let n = runs.len().max(1) as f64;
    let mut lat: Vec<Duration> = runs
        .iter()
        .flat_map(|r| r.replan_latencies.iter().copied())
        .collect();
    lat.sort();
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    SetRow {
        set,
        goals,
        runs: runs.len(),
        reachable: runs.iter().filter(|r| r.reachable() == Some(true)).count(),
        success: runs
            .iter()
            .filter(|r| r.reachable() == Some(true) && r.finish == Finish::Success)
            .count(),
        unknown: runs.iter().filter(|r| r.reachable().is_none()).count(),
        bounded: runs
            .iter()
            .filter(|r| !matches!(r.finish, Finish::Success | Finish::Unreachable))
            .count(),
        optimal_checked: runs.iter().filter(|r| r.optimal().is_some()).count(),
        optimal: runs.iter().filter(|r| r.optimal() == Some(true)).count(),
        mean_disturbances: runs.iter().map(|r| r.disturbances.len()).sum::<usize>() as f64 / n,
        mean_ticks: runs.iter().map(|r| r.ticks).sum::<u64>() as f64 / n,
        mean_replans: runs.iter().map(|r| r.replans as u64).sum::<u64>() as f64 / n,
        replans_no_condition: runs.iter().map(|r| r.replans_no_condition as u64).sum(),
        replans_action_failed: runs.iter().map(|r| r.replans_action_failed as u64).sum(),
        replan_latency_samples: lat.len(),
        replan_latency_mean_ms: (!lat.is_empty())
            .then(|| ms(lat.iter().sum::<Duration>()) / lat.len() as f64),
        replan_latency_p50_ms: (!lat.is_empty()).then(|| ms(percentile(&lat, 0.5))),
        replan_latency_p99_ms: (lat.len() >= MIN_P99_SAMPLES).then(|| ms(percentile(&lat, 0.99))),
        replan_latency_max_ms: lat.last().map(|&d| ms(d)),
    }
}

/// The latency figures with the number of replans they rest on; "no replans" instead of a
/// 0 ms that was never measured, and no p99 over fewer than [`MIN_P99_SAMPLES`] replans.
fn latency_cell(r: &SetRow) -> String {
    let f = |x: Option<f64>| x.map_or("–".to_string(), |v| format!("{v:.3}"));
    match r.replan_latency_samples {
        0 => "no replans".to_string(),
        n => format!(
            "n={n}: {} / {} / {} / {}",
            f(r.replan_latency_mean_ms),
            f(r.replan_latency_p50_ms),
            f(r.replan_latency_p99_ms),
            f(r.replan_latency_max_ms)
        ),
    }
}

fn table(rows: &[SetRow]) -> Table {
    let header = [
        "goal set",
        "runs",
        "reachable",
        "success",
        "optimal after last disturbance",
        "disturbances/run",
        "ticks/run",
        "replans/run",
        "replans (no condition / action failed)",
        "replan ms: n, mean / p50 / p99 / max",
    ];
    Table {
        header: header.iter().map(|h| h.to_string()).collect(),
        rows: rows
            .iter()
            .map(|r| {
                vec![
                    r.set.clone(),
                    r.runs.to_string(),
                    format!(
                        "{}{}",
                        r.reachable,
                        if r.unknown > 0 {
                            format!(" (+{} unknown)", r.unknown)
                        } else {
                            String::new()
                        }
                    ),
                    format!(
                        "{}/{} ({:.1} %)",
                        r.success,
                        r.reachable,
                        100.0 * r.success as f64 / r.reachable.max(1) as f64
                    ),
                    format!("{}/{}", r.optimal, r.optimal_checked),
                    format!("{:.2}", r.mean_disturbances),
                    format!("{:.1}", r.mean_ticks),
                    format!("{:.2}", r.mean_replans),
                    format!("{} / {}", r.replans_no_condition, r.replans_action_failed),
                    latency_cell(r),
                ]
            })
            .collect(),
    }
}

pub fn run_bench_disturb(a: DisturbArgs, inputs: &Inputs) -> CliResult {
    check_out_names(&a.out)?;
    for (flag, p) in [
        ("--event-rate", a.event_rate),
        ("--failure-rate", a.failure_rate),
    ] {
        if !(0.0..=1.0).contains(&p) {
            return Err(CliError::new(
                Code::Usage,
                format!("{flag} must be a probability in [0, 1], not {p}"),
            ));
        }
    }
    if a.runs == 0 {
        return Err(CliError::new(Code::Usage, "--runs must be at least 1"));
    }
    let sc = inputs.scenario(&a.scenario)?;
    let limits = obtea_logic::DnfLimits::default();
    let mut sets = Vec::new();
    for path in &a.goals {
        let entries = inputs.goal_file(path)?;
        let mut goals = Vec::new();
        for e in entries {
            goals.push(parse_goal_entry(&sc, path, &e, &limits)?);
        }
        let name = path
            .file_stem()
            .map(|s| {
                s.to_string_lossy()
                    .trim_end_matches("_processed_data")
                    .to_string()
            })
            .unwrap_or_default();
        sets.push((name, goals));
    }
    let exec = a.exec.config(None);
    let dcfg = DisturbConfig {
        event_rate: a.event_rate,
        failure_rate: a.failure_rate,
        max_disturbances: a.max_disturbances,
    };
    let total: usize = sets.iter().map(|(_, g)| g.len()).sum::<usize>() * a.runs as usize;
    let bar = progress::bar("disturb", total, a.quiet);
    let mut rows = Vec::new();
    for (name, goals) in &sets {
        let mut runs = Vec::new();
        for (gi, goal) in goals.iter().enumerate() {
            for k in 0..a.runs {
                // One seed per (run, goal), derived from --seed, so sets and runs are independent.
                let seed = a
                    .seed
                    .wrapping_mul(1_000_003)
                    .wrapping_add(k * 100_003 + gi as u64);
                let r = run_disturbed(&sc, goal, &exec, dcfg, seed, a.forward_limit)
                    .map_err(|e| CliError::new(Code::Internal, e.to_string()))?;
                runs.push(r);
                bar.set_message(name.clone());
                bar.inc(1);
            }
        }
        rows.push(summarise(name.clone(), goals.len(), &runs));
    }
    bar.finish_and_clear();
    let t = table(&rows);
    write_stdout(&t.markdown())?;
    let doc = json!({
        "scenario": sc.name,
        "event_rate": a.event_rate,
        "failure_rate": a.failure_rate,
        "seed": a.seed,
        "runs_per_goal": a.runs,
        "max_disturbances": a.max_disturbances,
        "retry_bound": a.exec.retry_bound,
        "planner": a.exec.planner.to_string(),
        "sets": rows,
    });
    Ok(write_outputs(&a.out, &t, &doc)?)
}
