//! `obtea bench btpg`: per-goal-set planning statistics on the BTPG benchmark files (time,
//! expansions, tree size, search memory, and whether the cost equals the listed optimum).

use crate::args::{parse_algorithm, SearchArgs, DEFAULT_MAX_STEPS};
use crate::exit::{CliError, CliResult, Code};
use crate::input::{parse_goal_entry, GoalFileEntry, Inputs};
use crate::output::{check_out_names, note, write_outputs, write_stdout, Table};
use crate::progress;
use clap::Args;
use obtea_bt::simulate;
use obtea_planner::{plan_with_context, Algorithm, PlanningContext};
use obtea_scenario::{Goal, Scenario};
use serde_json::json;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args)]
pub struct BtpgArgs {
    /// Scenario file.
    pub scenario: PathBuf,
    /// BTPG goal files (`*_processed_data.txt`: `Goals:` and `Optimal Actions:` entries).
    #[arg(long, required = true, num_args = 1..)]
    pub goals: Vec<PathBuf>,
    /// Planners to run (repeat the flag): obtea, obtea-astar, bt-expansion.
    #[arg(long = "planner", default_values_t = [Algorithm::Obtea, Algorithm::ObteaAstar], value_parser = parse_algorithm)]
    pub planners: Vec<Algorithm>,
    /// Per-goal search options and limits.
    #[command(flatten)]
    pub search: SearchArgs,
    /// Time each goal this many times and keep the fastest (less noise on busy machines).
    #[arg(long, default_value_t = 1)]
    pub repeat: usize,
    /// Time each goal as a single `plan()` call does, including the per-goal relevance and
    /// reachability analysis (default: one analysis of the whole scenario, shared by all goals
    /// and not timed).
    #[arg(long)]
    pub one_shot: bool,
    /// Write the table also as .md, .csv or .json (repeatable).
    #[arg(long)]
    pub out: Vec<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Cost of the file's optimal action sequence under the scenario, checked to reach the goal.
fn reference_cost(
    sc: &Scenario,
    path: &Path,
    e: &GoalFileEntry,
    goal: &Goal,
) -> CliResult<Option<u64>> {
    let Some(actions) = &e.optimal_actions else {
        return Ok(None);
    };
    let bad = |m: String| {
        CliError::new(
            Code::InvalidInput,
            format!("{}:{}: {m}", path.display(), e.line),
        )
    };
    let ids: Vec<u32> = actions
        .iter()
        .map(|a| {
            sc.action_by_any_name(a)
                .ok_or_else(|| bad(format!("unknown action `{a}`")))
        })
        .collect::<CliResult<_>>()?;
    let mut s = sc.initial_state.clone();
    let cost = sc.execute_plan(&mut s, &ids).map_err(|a| {
        bad(format!(
            "listed plan: `{}` is not applicable",
            sc.actions[a as usize].name
        ))
    })?;
    if !goal.dnf.eval(|&a| s.contains(a)) {
        return Err(bad(
            "the listed optimal actions do not reach the goal".into()
        ));
    }
    Ok(Some(cost))
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// Peak resident memory of this process so far (Linux), in MiB.
fn peak_rss_mib() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let kb: f64 = s
        .lines()
        .find(|l| l.starts_with("VmHWM:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()?;
    Some(kb / 1024.0)
}

/// A goal file's checked goals, each with the cost of its listed optimal plan (if any).
type GoalSet = (String, Vec<(Goal, Option<u64>)>);

fn load_sets(a: &BtpgArgs, sc: &Scenario, inputs: &Inputs) -> CliResult<Vec<GoalSet>> {
    let mut sets = Vec::new();
    for p in &a.goals {
        let entries = inputs.goal_file(p)?;
        let mut parsed = Vec::new();
        for e in &entries {
            let g = parse_goal_entry(sc, p, e, &a.search.limits.dnf_limits())?;
            let want = reference_cost(sc, p, e, &g)?;
            parsed.push((g, want));
        }
        sets.push((
            p.file_name().map_or_else(
                || p.display().to_string(),
                |f| f.to_string_lossy().into_owned(),
            ),
            parsed,
        ));
    }
    Ok(sets)
}

/// What one planner did on one goal set: the table row, its JSON object, and every goal not
/// planned at the listed optimum (pushed to `failures`).
fn bench_set(
    a: &BtpgArgs,
    sc: &Scenario,
    ctx: &PlanningContext,
    (name, goals): &GoalSet,
    planner: Algorithm,
    failures: &mut Vec<String>,
    mut tick: impl FnMut(),
) -> (Vec<String>, serde_json::Value) {
    let cfg = a.search.config(planner);
    let (mut times, mut expanded, mut nodes, mut peak) =
        (Vec::new(), Vec::new(), Vec::new(), 0usize);
    let (mut solved, mut optimal, mut with_ref) = (0, 0, 0);
    for (i, (g, want)) in goals.iter().enumerate() {
        let sub = g.subgoals(sc.n_atoms());
        let mut best = f64::INFINITY;
        let mut result = None;
        for _ in 0..a.repeat {
            let t = Instant::now();
            let r = if a.one_shot {
                plan_with_context(
                    sc,
                    &PlanningContext::per_goal(sc, &sc.initial_state),
                    &sub,
                    &cfg,
                )
            } else {
                plan_with_context(sc, ctx, &sub, &cfg)
            };
            best = best.min(t.elapsed().as_secs_f64());
            result = Some(r);
        }
        times.push(best * 1e3);
        match result.expect("repeat >= 1") {
            Ok(r) => {
                solved += 1;
                expanded.push(r.expanded);
                nodes.push(r.tree.counts().nodes);
                peak = peak.max(r.subgoals.iter().map(|s| s.peak_bytes).max().unwrap_or(0));
                let sim = simulate(&r.tree, sc, sc.initial_state.clone(), DEFAULT_MAX_STEPS);
                if let Some(w) = want {
                    with_ref += 1;
                    if sim.cost == *w && g.dnf.eval(|&x| sim.final_state.contains(x)) {
                        optimal += 1;
                    } else {
                        failures.push(format!(
                            "{name} #{} ({planner}): simulated cost {} vs listed {w}",
                            i + 1,
                            sim.cost
                        ));
                    }
                }
            }
            Err(e) => failures.push(format!("{name} #{} ({planner}): {e}", i + 1)),
        }
        tick();
    }
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let mean = |v: &[usize]| {
        if v.is_empty() {
            0.0
        } else {
            v.iter().sum::<usize>() as f64 / v.len() as f64
        }
    };
    let mean_ms = sorted.iter().sum::<f64>() / sorted.len().max(1) as f64;
    let row = vec![
        name.clone(),
        planner.to_string(),
        goals.len().to_string(),
        solved.to_string(),
        if with_ref > 0 {
            format!("{optimal}/{with_ref}")
        } else {
            "n/a".into()
        },
        format!("{mean_ms:.3}"),
        format!("{:.3}", percentile(&sorted, 0.5)),
        format!("{:.3}", sorted.last().copied().unwrap_or(0.0)),
        format!("{:.1}", mean(&expanded)),
        expanded.iter().max().copied().unwrap_or(0).to_string(),
        format!("{:.1}", mean(&nodes)),
        format!("{:.2}", peak as f64 / (1 << 20) as f64),
    ];
    let json = json!({"goal_set": name, "planner": planner.to_string(), "goals": goals.len(), "solved": solved,
        "optimal": optimal, "with_reference": with_ref, "mean_ms": mean_ms, "median_ms": percentile(&sorted, 0.5),
        "max_ms": sorted.last(), "mean_expanded": mean(&expanded), "mean_tree_nodes": mean(&nodes), "max_search_bytes": peak, "times_ms": times});
    (row, json)
}

pub fn run(a: BtpgArgs, inputs: &Inputs) -> CliResult {
    check_out_names(&a.out)?;
    if a.repeat == 0 {
        return Err(CliError::new(Code::Usage, "--repeat must be at least 1"));
    }
    let sc = inputs.scenario(&a.scenario)?;
    let ctx_t = Instant::now();
    let ctx = PlanningContext::new(&sc, &sc.initial_state);
    let ctx_ms = ctx_t.elapsed().as_secs_f64() * 1e3;
    let sets = load_sets(&a, &sc, inputs)?;
    let total: usize = sets.iter().map(|(_, g)| g.len()).sum::<usize>() * a.planners.len();
    let bar = progress::bar("planning", total, a.quiet);
    let mut done = 0u64;
    let mut table = Table {
        header: [
            "goal set",
            "planner",
            "goals",
            "solved",
            "cost = listed optimum",
            "mean ms",
            "median ms",
            "max ms",
            "mean expanded",
            "max expanded",
            "mean tree nodes",
            "max search MiB",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![],
    };
    let mut json_rows = Vec::new();
    let mut failures = Vec::new();
    for set in &sets {
        for &planner in &a.planners {
            let (row, json) = bench_set(&a, &sc, &ctx, set, planner, &mut failures, || {
                done += 1;
                bar.set_position(done);
            });
            json_rows.push(json);
            table.rows.push(row);
        }
    }
    bar.finish_and_clear();
    let executable = ctx
        .executable_actions()
        .map_or_else(String::new, |n| format!(" ({n} executable from the start)"));
    let timing = if a.one_shot {
        "per-goal analysis included in the times".to_string()
    } else {
        format!("shared analysis built in {ctx_ms:.2} ms, once, not in the per-goal times")
    };
    let mut text = format!(
        "Scenario {}: {} ground actions{executable}, {} atoms; {timing}\n{}",
        sc.name,
        sc.actions.len(),
        sc.n_atoms(),
        table.markdown()
    );
    if let Some(rss) = peak_rss_mib() {
        writeln!(text, "Peak resident memory of the whole run: {rss:.1} MiB")?;
    }
    write_stdout(&text)?;
    let json =
        json!({"scenario": sc.name, "context_ms": ctx_ms, "rows": json_rows, "failures": failures});
    write_outputs(&a.out, &table, &json)?;
    if !failures.is_empty() {
        for f in &failures {
            note(format!("  {f}"));
        }
        return Err(CliError::new(
            Code::SimulationFailed,
            format!(
                "{} goal(s) not planned at the listed optimal cost",
                failures.len()
            ),
        ));
    }
    Ok(())
}
