//! `obtea bench btpg` (per-goal-set planning statistics on the BTPG benchmark files) and
//! `obtea plan --goals FILE` (many goals planned across cores).

use crate::bench::{check_out_names, write_outputs, Table};
use crate::exit::{CliError, Code};
use crate::plan::load;
use crate::progress::Progress;
use crate::CliResult;
use clap::Args;
use obtea_bt::simulate;
use obtea_planner::{plan_batch, plan_with_context, Algorithm, PlannerConfig, PlanningContext};
use obtea_scenario::{datasets, Goal, Scenario};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(Args)]
pub struct BtpgArgs {
    /// Scenario file.
    pub scenario: PathBuf,
    /// BTPG goal files (`*_processed_data.txt`: `Goals:` and `Optimal Actions:` entries).
    #[arg(long, required = true, num_args = 1..)]
    pub goals: Vec<PathBuf>,
    /// Planners to run (repeat the flag): obtea, obtea-astar, bt-expansion.
    #[arg(long = "planner", default_values_t = [Algorithm::Obtea, Algorithm::ObteaAstar], value_parser = |s: &str| s.parse::<Algorithm>())]
    pub planners: Vec<Algorithm>,
    #[arg(long, default_value_t = obtea_planner::DEFAULT_COMPACTION_DEPTH)]
    pub compaction_depth: usize,
    /// Per-goal bound on expanded conditions.
    #[arg(long, default_value_t = 1_000_000)]
    pub max_expanded: usize,
    /// Per-goal time limit in seconds.
    #[arg(long, default_value_t = 60.0)]
    pub timeout: f64,
    /// Per-sub-goal memory bound in MiB.
    #[arg(long, default_value_t = obtea_planner::DEFAULT_MAX_MEMORY >> 20)]
    pub max_memory: usize,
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

/// Goals of a file: BTPG blocks (with optimal action sequences), or one formula per line
/// (blank lines and `#` comments skipped).
pub struct GoalFileEntry {
    pub line: usize,
    pub goal: String,
    pub optimal_actions: Option<Vec<String>>,
}

pub fn read_goal_file(path: &Path) -> CliResult<Vec<GoalFileEntry>> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        CliError::new(
            Code::InvalidInput,
            format!("cannot read {}: {e}", path.display()),
        )
    })?;
    if text.lines().any(|l| l.trim_start().starts_with("Goals:")) {
        let goals = datasets::parse_btpg_goals(&text)
            .map_err(|e| CliError::new(Code::InvalidInput, format!("{}: {e}", path.display())))?;
        return Ok(goals
            .into_iter()
            .map(|g| GoalFileEntry {
                line: g.line,
                goal: g.goal,
                optimal_actions: Some(g.optimal_actions),
            })
            .collect());
    }
    Ok(text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|(i, l)| GoalFileEntry {
            line: i + 1,
            goal: l.trim().to_string(),
            optimal_actions: None,
        })
        .collect())
}

fn parse_entry(sc: &Scenario, path: &Path, e: &GoalFileEntry) -> CliResult<Goal> {
    sc.parse_goal(&e.goal).map_err(|err| {
        CliError::new(
            Code::InvalidInput,
            err.report(&format!("{} line {}", path.display(), e.line), &e.goal),
        )
    })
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

pub fn run_bench_btpg(a: BtpgArgs) -> CliResult {
    check_out_names(&a.out)?;
    if a.repeat == 0 {
        return Err(CliError::new(Code::Usage, "--repeat must be at least 1"));
    }
    let sc = load(&a.scenario)?;
    let ctx_t = Instant::now();
    let ctx = PlanningContext::new(&sc, &sc.initial_state);
    let ctx_ms = ctx_t.elapsed().as_secs_f64() * 1e3;
    let mut sets = Vec::new();
    for p in &a.goals {
        let entries = read_goal_file(p)?;
        let mut parsed = Vec::new();
        for e in &entries {
            let g = parse_entry(&sc, p, e)?;
            let want = reference_cost(&sc, p, e, &g)?;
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
    let total: usize = sets.iter().map(|(_, g)| g.len()).sum::<usize>() * a.planners.len();
    let mut progress = Progress::new("planning", total, a.quiet);
    let mut done = 0;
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
    for (name, goals) in &sets {
        for &planner in &a.planners {
            let cfg = PlannerConfig {
                algorithm: planner,
                compaction_depth: a.compaction_depth,
                max_expanded: Some(a.max_expanded),
                timeout: Some(Duration::from_secs_f64(a.timeout.max(0.0))),
                max_memory: Some(a.max_memory.saturating_mul(1 << 20)),
            };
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
                            &sc,
                            &PlanningContext::per_goal(&sc, &sc.initial_state),
                            &sub,
                            &cfg,
                        )
                    } else {
                        plan_with_context(&sc, &ctx, &sub, &cfg)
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
                        let sim = simulate(&r.tree, &sc, sc.initial_state.clone(), 10_000);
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
                done += 1;
                progress.update(done);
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
            json_rows.push(json!({"goal_set": name, "planner": planner.to_string(), "goals": goals.len(), "solved": solved,
                "optimal": optimal, "with_reference": with_ref, "mean_ms": mean_ms, "median_ms": percentile(&sorted, 0.5),
                "max_ms": sorted.last(), "mean_expanded": mean(&expanded), "mean_tree_nodes": mean(&nodes), "max_search_bytes": peak, "times_ms": times}));
            table.rows.push(row);
        }
    }
    progress.finish();
    let executable = ctx
        .executable_actions()
        .map_or_else(String::new, |n| format!(" ({n} executable from the start)"));
    let timing = if a.one_shot {
        "per-goal analysis included in the times".to_string()
    } else {
        format!("shared analysis built in {ctx_ms:.2} ms, once, not in the per-goal times")
    };
    println!(
        "Scenario {}: {} ground actions{executable}, {} atoms; {timing}",
        sc.name,
        sc.actions.len(),
        sc.n_atoms()
    );
    print!("{}", table.markdown());
    if let Some(rss) = peak_rss_mib() {
        println!("Peak resident memory of the whole run: {rss:.1} MiB");
    }
    let json =
        json!({"scenario": sc.name, "context_ms": ctx_ms, "rows": json_rows, "failures": failures});
    write_outputs(&a.out, &table, &json)?;
    if !failures.is_empty() {
        for f in &failures {
            eprintln!("  {f}");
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

/// `obtea plan --goals FILE`: every goal of the file, planned in parallel; one line (or JSON
/// object) per goal, in file order.
pub fn run_plan_batch(
    sc: &Scenario,
    path: &Path,
    cfg: &PlannerConfig,
    json_out: bool,
) -> CliResult {
    let entries = read_goal_file(path)?;
    let goals: Vec<Goal> = entries
        .iter()
        .map(|e| parse_entry(sc, path, e))
        .collect::<CliResult<_>>()?;
    let ctx = PlanningContext::new(sc, &sc.initial_state);
    let subgoals: Vec<_> = goals.iter().map(|g| g.subgoals(sc.n_atoms())).collect();
    let t = Instant::now();
    let results = plan_batch(sc, &ctx, &subgoals, cfg);
    let wall = t.elapsed();
    let mut failed = 0;
    for ((e, g), r) in entries.iter().zip(&goals).zip(&results) {
        match r {
            Ok(r) => {
                if json_out {
                    println!(
                        "{}",
                        json!({"line": e.line, "goal": g.formula.to_string(), "cost": r.cost, "expanded": r.expanded,
                        "tree_nodes": r.tree.counts().nodes, "time_s": r.time.as_secs_f64(), "tree": obtea_export::tree_node(&r.tree, sc)})
                    );
                } else {
                    println!(
                        "line {:>4}: cost {:>5}  {:>7} expanded  {:>6} nodes  {:>9.3} ms  {}",
                        e.line,
                        r.cost,
                        r.expanded,
                        r.tree.counts().nodes,
                        r.time.as_secs_f64() * 1e3,
                        g.formula
                    );
                }
            }
            Err(err) => {
                failed += 1;
                if json_out {
                    println!(
                        "{}",
                        json!({"line": e.line, "goal": g.formula.to_string(), "error": err.to_string()})
                    );
                } else {
                    println!("line {:>4}: {err}  {}", e.line, g.formula);
                }
            }
        }
    }
    eprintln!(
        "{} goal(s) planned in {:.1} ms wall time on {} thread(s); {failed} failed",
        goals.len(),
        wall.as_secs_f64() * 1e3,
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    if failed > 0 {
        return Err(CliError::new(
            Code::Unreachable,
            format!("{failed} goal(s) could not be planned"),
        ));
    }
    Ok(())
}
