//! `obtea bench compaction`: the compaction-depth ablation, every goal of a goal file planned
//! at depths 0..=N on one scenario (condition ticks, cost, tree size, time per depth).

use crate::args::{LimitArgs, DEFAULT_MAX_STEPS};
use crate::exit::{CliError, CliResult, Code};
use crate::input::{parse_goal_entry, Inputs};
use crate::output::{check_out_names, f1, note, write_outputs, write_stdout, Table};
use crate::progress;
use clap::Args;
use obtea_bt::simulate;
use obtea_planner::{plan, Algorithm};
use obtea_random::experiment::paper_condition_ticks;
use std::path::PathBuf;

#[derive(Args)]
pub struct CompactionArgs {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Goals: a BTPG `*_processed_data.txt` file, or one goal formula per line.
    #[arg(long)]
    pub goals: PathBuf,
    /// Largest compaction depth to run (from 0).
    #[arg(long, default_value_t = 15)]
    pub max_depth: usize,
    #[command(flatten)]
    pub limits: LimitArgs,
    /// Also write the table here: `.csv`, `.json` or `.md` by extension (repeatable).
    #[arg(long)]
    pub out: Vec<PathBuf>,
    /// No progress bar, no notes on skipped goals.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Default, Clone, serde::Serialize)]
struct DepthRow {
    depth: usize,
    goals: usize,
    paper_condition_ticks: f64,
    condition_ticks: f64,
    condition_node_ticks: f64,
    cost: f64,
    tree_nodes: f64,
    time_ms: f64,
    failures: usize,
}

pub fn run(a: CompactionArgs, inputs: &Inputs) -> CliResult {
    check_out_names(&a.out)?;
    let sc = inputs.scenario(&a.scenario)?;
    let mut goals = Vec::new();
    let mut skipped = 0;
    for e in inputs.goal_file(&a.goals)? {
        match parse_goal_entry(&sc, &a.goals, &e, &a.limits.dnf_limits()) {
            Ok(g) => goals.push(g),
            Err(err) => {
                skipped += 1;
                if !a.quiet {
                    let first = err.to_string();
                    note(format!("skipped: {}", first.lines().next().unwrap_or("")));
                }
            }
        }
    }
    if goals.is_empty() {
        return Err(CliError::new(
            Code::InvalidInput,
            format!("{}: no usable goal", a.goals.display()),
        ));
    }
    let mut rows: Vec<DepthRow> = Vec::new();
    // Per goal, the cost at depth 0: compaction must not change it.
    let mut base_cost: Vec<Option<u64>> = vec![None; goals.len()];
    let mut cost_changes = 0;
    let bar = progress::bar("compaction", (a.max_depth + 1) * goals.len(), a.quiet);
    for depth in 0..=a.max_depth {
        let mut row = DepthRow {
            depth,
            ..Default::default()
        };
        let cfg = a.limits.config(Algorithm::Obtea, depth);
        for (gi, g) in goals.iter().enumerate() {
            bar.set_position((depth * goals.len() + gi) as u64);
            let subgoals = g.subgoals(sc.n_atoms());
            let Ok(r) = plan(&sc, &subgoals, &sc.initial_state, &cfg) else {
                row.failures += 1;
                continue;
            };
            let sim = simulate(&r.tree, &sc, sc.initial_state.clone(), DEFAULT_MAX_STEPS);
            if !g.dnf.eval(|&x| sim.final_state.contains(x)) {
                row.failures += 1;
                continue;
            }
            let (paper, _) =
                paper_condition_ticks(&r.tree, &sc, &sc.initial_state, DEFAULT_MAX_STEPS);
            match base_cost[gi] {
                None => base_cost[gi] = Some(sim.cost),
                Some(c) if c != sim.cost => cost_changes += 1,
                _ => {}
            }
            row.goals += 1;
            row.paper_condition_ticks += paper as f64;
            row.condition_ticks += sim.counters.condition_ticks as f64;
            row.condition_node_ticks += sim.counters.condition_node_ticks as f64;
            row.cost += sim.cost as f64;
            row.tree_nodes += r.tree.counts().nodes as f64;
            row.time_ms += r.time.as_secs_f64() * 1e3;
        }
        let n = row.goals.max(1) as f64;
        for x in [
            &mut row.paper_condition_ticks,
            &mut row.condition_ticks,
            &mut row.condition_node_ticks,
            &mut row.cost,
            &mut row.tree_nodes,
            &mut row.time_ms,
        ] {
            *x /= n;
        }
        rows.push(row);
    }
    bar.finish_and_clear();
    let table = depth_table(&rows);
    write_stdout(&format!(
        "{}\n{} goal(s) of {} on {} ({} skipped as unusable); means per goal, executed from the initial state. \
Cost changed with depth on {cost_changes} goal-depth pair(s).\n",
        table.markdown(),
        goals.len(),
        a.goals.display(),
        a.scenario.display(),
        skipped
    ))?;
    let json = serde_json::json!({
        "command": std::env::args().collect::<Vec<_>>().join(" "),
        "scenario": a.scenario.display().to_string(), "goals_file": a.goals.display().to_string(),
        "goals": goals.len(), "skipped": skipped, "cost_changes": cost_changes, "rows": rows,
    });
    write_outputs(&a.out, &table, &json)?;
    if cost_changes > 0 {
        return Err(CliError::new(
            Code::SimulationFailed,
            format!("compaction changed the executed cost on {cost_changes} goal-depth pair(s)"),
        ));
    }
    Ok(())
}

fn depth_table(rows: &[DepthRow]) -> Table {
    Table {
        header: [
            "depth",
            "goals",
            "cond. ticks (paper)",
            "literals evaluated",
            "cond. nodes ticked",
            "cost",
            "tree nodes",
            "time (ms)",
            "failed",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: rows
            .iter()
            .map(|r| {
                vec![
                    r.depth.to_string(),
                    r.goals.to_string(),
                    f1(r.paper_condition_ticks),
                    f1(r.condition_ticks),
                    f1(r.condition_node_ticks),
                    f1(r.cost),
                    f1(r.tree_nodes),
                    format!("{:.3}", r.time_ms),
                    r.failures.to_string(),
                ]
            })
            .collect(),
    }
}
