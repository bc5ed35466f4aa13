//! `obtea bench random` (the paper's random-problem table) and `obtea bench compaction` (the
//! compaction-depth ablation on a scenario and a goal set).

use crate::exit::{CliError, Code};
use crate::progress::Progress;
use crate::CliResult;
use clap::{Args, Subcommand, ValueEnum};
use obtea_bt::simulate;
use obtea_planner::{plan, Algorithm, PlannerConfig};
use obtea_random::experiment::{
    paper_condition_ticks, run_problem, ExperimentConfig, ProblemResult, SettingSummary,
};
use obtea_random::{generate, problem_seed, RandomSetting};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub what: BenchCommand,
}

#[derive(Subcommand)]
pub enum BenchCommand {
    /// Random problems as in the paper's experiment: baseline vs OBTEA, one table row per setting.
    Random(RandomArgs),
    /// Compaction-depth ablation: every goal at depths 0..=N on one scenario.
    Compaction(CompactionArgs),
    /// BTPG goal sets: planning time, expansions, tree size, memory and optimality per set.
    Btpg(crate::btpg::BtpgArgs),
    /// PDDL instances (each in a child process, timed, memory-measured, plan validated), beside
    /// Fast Downward when it is installed.
    Pddl(crate::bench_pddl::BenchPddlArgs),
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Cases {
    /// The ten settings of the paper's table.
    Paper,
}

#[derive(Args)]
pub struct RandomArgs {
    /// |O|: objects.
    #[arg(long, default_value_t = 100)]
    pub objects: usize,
    /// |Pc|: condition predicates.
    #[arg(long, default_value_t = 10)]
    pub cond_preds: usize,
    /// |Pa|: action predicates, the main path's included.
    #[arg(long, default_value_t = 10)]
    pub action_preds: usize,
    /// MAC: maximum extra copies of each main-path action.
    #[arg(long, default_value_t = 0)]
    pub mac: usize,
    /// Depth of the main path.
    #[arg(long, default_value_t = 10)]
    pub depth: usize,
    /// Run the paper's ten settings instead of the one given by the options above.
    #[arg(long, value_enum)]
    pub cases: Option<Cases>,
    /// Problems per setting.
    #[arg(long, short = 'n', default_value_t = 1000)]
    pub problems: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// OBTEA's compaction depth.
    #[arg(long, default_value_t = obtea_planner::DEFAULT_COMPACTION_DEPTH)]
    pub compaction_depth: usize,
    /// Expansion bound of the exact forward search (0 = skip the optimality check).
    #[arg(long, default_value_t = 200_000)]
    pub exact_limit: usize,
    /// Also write the table here: `.csv`, `.json` or `.md` by extension (repeatable).
    #[arg(long)]
    pub out: Vec<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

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
    #[arg(long, default_value_t = 1_000_000)]
    pub max_expanded: usize,
    /// Also write the table here: `.csv`, `.json` or `.md` by extension (repeatable).
    #[arg(long)]
    pub out: Vec<PathBuf>,
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn run_bench(a: BenchArgs) -> CliResult {
    match a.what {
        BenchCommand::Random(r) => run_random(r),
        BenchCommand::Compaction(c) => run_compaction(c),
        BenchCommand::Btpg(b) => crate::btpg::run_bench_btpg(b),
        BenchCommand::Pddl(p) => crate::bench_pddl::run_bench_pddl(p),
    }
}

pub(crate) fn internal(e: impl std::fmt::Display) -> CliError {
    CliError::new(Code::Internal, e.to_string())
}

/// A table: header and rows of cells.
pub(crate) struct Table {
    pub(crate) header: Vec<String>,
    pub(crate) rows: Vec<Vec<String>>,
}

impl Table {
    pub(crate) fn markdown(&self) -> String {
        let mut s = format!(
            "| {} |\n|{}\n",
            self.header.join(" | "),
            "---|".repeat(self.header.len())
        );
        for r in &self.rows {
            s.push_str(&format!("| {} |\n", r.join(" | ")));
        }
        s
    }
    fn csv(&self) -> String {
        let q = |c: &String| {
            if c.contains(',') || c.contains('"') {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.clone()
            }
        };
        let mut s = self.header.iter().map(q).collect::<Vec<_>>().join(",") + "\n";
        for r in &self.rows {
            s.push_str(&(r.iter().map(q).collect::<Vec<_>>().join(",") + "\n"));
        }
        s
    }
}

pub(crate) fn write_outputs(
    outs: &[PathBuf],
    table: &Table,
    json: &serde_json::Value,
) -> CliResult {
    for p in outs {
        let text = match p.extension().and_then(|e| e.to_str()) {
            Some("csv") => table.csv(),
            Some("json") => serde_json::to_string_pretty(json).map_err(internal)? + "\n",
            Some("md") => table.markdown(),
            _ => {
                return Err(CliError::new(
                    Code::Usage,
                    format!("--out {}: use a .csv, .json or .md file name", p.display()),
                ))
            }
        };
        std::fs::write(p, text).map_err(|e| {
            CliError::new(Code::Internal, format!("cannot write {}: {e}", p.display()))
        })?;
    }
    Ok(())
}

fn f1(x: f64) -> String {
    format!("{x:.1}")
}

pub(crate) fn check_out_names(outs: &[PathBuf]) -> CliResult {
    for p in outs {
        if !matches!(
            p.extension().and_then(|e| e.to_str()),
            Some("csv" | "json" | "md")
        ) {
            return Err(CliError::new(
                Code::Usage,
                format!("--out {}: use a .csv, .json or .md file name", p.display()),
            ));
        }
    }
    Ok(())
}

pub fn run_random(a: RandomArgs) -> CliResult {
    check_out_names(&a.out)?;
    let settings = match a.cases {
        Some(Cases::Paper) => RandomSetting::paper_cases(),
        None => vec![RandomSetting {
            objects: a.objects,
            cond_predicates: a.cond_preds,
            action_predicates: a.action_preds,
            max_action_copies: a.mac,
            depth: a.depth,
        }],
    };
    for s in &settings {
        s.validate()
            .map_err(|e| CliError::new(Code::Usage, format!("setting {s}: {e}")))?;
    }
    let cfg = ExperimentConfig {
        compaction_depth: a.compaction_depth,
        forward_max_expanded: a.exact_limit,
        ..Default::default()
    };
    let mut summaries = Vec::new();
    let mut violations: Vec<String> = Vec::new();
    for s in &settings {
        let mut progress = Progress::new(format!("{s}"), a.problems, a.quiet);
        let mut results: Vec<ProblemResult> = Vec::with_capacity(a.problems);
        let mut gen_time = 0.0;
        for i in 0..a.problems {
            progress.update(i);
            let t = Instant::now();
            let p = generate(s, problem_seed(a.seed, i));
            gen_time += t.elapsed().as_secs_f64();
            let r = run_problem(&p, &cfg);
            for v in &r.violations {
                violations.push(format!(
                    "setting {s}, problem {i} (seed {:#x}): {v}",
                    r.seed
                ));
            }
            results.push(r);
        }
        progress.update(a.problems);
        progress.finish();
        summaries.push(SettingSummary::from_results(
            s,
            &results,
            gen_time * 1e3 / a.problems.max(1) as f64,
        ));
    }
    let table = random_table(&summaries, cfg.forward_max_expanded > 0);
    print!("{}", table.markdown());
    println!(
        "\n{} problem(s) per setting, seed {}. Cost: executed from the start state. Ticks: literals of every condition \
node ticked during execution (the authors' measure). Optimal: executed cost = exact optimum (forward search).",
        a.problems, a.seed
    );
    let json = serde_json::json!({
        "command": std::env::args().collect::<Vec<_>>().join(" "),
        "problems": a.problems, "seed": a.seed, "compaction_depth": a.compaction_depth,
        "exact_limit": a.exact_limit, "settings": summaries, "violations": violations,
    });
    write_outputs(&a.out, &table, &json)?;
    if !violations.is_empty() {
        for v in violations.iter().take(20) {
            eprintln!("violation: {v}");
        }
        return Err(CliError::new(
            Code::SimulationFailed,
            format!("{} property violation(s); see above", violations.len()),
        ));
    }
    Ok(())
}

fn random_table(sums: &[SettingSummary], exact: bool) -> Table {
    let header = [
        "(|O|,|Pc|,|Pa|,MAC)",
        "problems",
        "literals",
        "states",
        "actions",
        "cost BL",
        "cost OBTEA",
        "ticks BL",
        "ticks OBTEA",
        "ticks OBTEA-NC",
        "time BL (ms)",
        "time OBTEA (ms)",
        "optimal BL",
        "optimal OBTEA",
        "exact gave up",
    ];
    let rows = sums
        .iter()
        .map(|s| {
            let opt = |k: usize| if exact { k.to_string() } else { "-".into() };
            vec![
                format!("{}", s.setting),
                s.problems.to_string(),
                f1(s.literals),
                f1(s.states),
                f1(s.actions),
                f1(s.cost_baseline),
                f1(s.cost_obtea),
                f1(s.ticks_baseline),
                f1(s.ticks_obtea),
                f1(s.ticks_obtea_nc),
                format!("{:.3}", s.time_ms_baseline),
                format!("{:.3}", s.time_ms_obtea),
                opt(s.optimal_baseline),
                opt(s.optimal_obtea),
                opt(s.forward_gave_up),
            ]
        })
        .collect();
    Table {
        header: header.iter().map(|h| h.to_string()).collect(),
        rows,
    }
}

/// Goals from a BTPG processed-data file, or one formula per line (`#` starts a comment).
fn read_goals(path: &Path) -> CliResult<Vec<String>> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        CliError::new(
            Code::InvalidInput,
            format!("cannot read {}: {e}", path.display()),
        )
    })?;
    if text.contains("Goals:") {
        let items = obtea_scenario::datasets::parse_btpg_goals(&text)
            .map_err(|e| CliError::new(Code::InvalidInput, format!("{}: {e}", path.display())))?;
        return Ok(items.into_iter().map(|g| g.goal).collect());
    }
    Ok(text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(String::from)
        .collect())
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

pub fn run_compaction(a: CompactionArgs) -> CliResult {
    check_out_names(&a.out)?;
    let sc = crate::plan::load(&a.scenario)?;
    let texts = read_goals(&a.goals)?;
    let mut goals = Vec::new();
    let mut skipped = 0;
    for (i, t) in texts.iter().enumerate() {
        match crate::plan::parse_goal(
            &sc,
            t,
            &format!("{}: goal {}", a.goals.display(), i + 1),
            obtea_logic::DEFAULT_MAX_DNF_TERMS,
        ) {
            Ok(g) => goals.push(g),
            Err(e) => {
                skipped += 1;
                if !a.quiet {
                    eprintln!("skipped: {}", e.message.lines().next().unwrap_or(""));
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
    let mut progress = Progress::new("compaction", (a.max_depth + 1) * goals.len(), a.quiet);
    for depth in 0..=a.max_depth {
        let mut row = DepthRow {
            depth,
            ..Default::default()
        };
        for (gi, g) in goals.iter().enumerate() {
            progress.update(depth * goals.len() + gi);
            let cfg = PlannerConfig {
                algorithm: Algorithm::Obtea,
                compaction_depth: depth,
                max_expanded: Some(a.max_expanded),
                timeout: None,
                ..Default::default()
            };
            let subgoals = g.subgoals(sc.n_atoms());
            let Ok(r) = plan(&sc, &subgoals, &sc.initial_state, &cfg) else {
                row.failures += 1;
                continue;
            };
            let sim = simulate(&r.tree, &sc, sc.initial_state.clone(), 10_000);
            let reached = g.dnf.eval(|&x| sim.final_state.contains(x));
            if !reached {
                row.failures += 1;
                continue;
            }
            let (paper, _) = paper_condition_ticks(&r.tree, &sc, &sc.initial_state, 10_000);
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
    progress.finish();
    let table = Table {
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
    };
    print!("{}", table.markdown());
    println!(
        "\n{} goal(s) of {} on {} ({} skipped as unusable); means per goal, executed from the initial state. \
Cost changed with depth on {cost_changes} goal-depth pair(s).",
        goals.len(), a.goals.display(), a.scenario.display(), skipped
    );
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
