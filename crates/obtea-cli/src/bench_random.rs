//! `obtea bench random`: the paper's random-problem table (baseline vs OBTEA per setting).

use crate::exit::{CliError, CliResult, Code};
use crate::output::{check_out_names, f1, note, write_outputs, write_stdout, Table};
use crate::progress;
use clap::{Args, ValueEnum};
use obtea_random::experiment::{run_problem, ExperimentConfig, ProblemResult, SettingSummary};
use obtea_random::{generate, problem_seed, RandomSetting};
use std::path::PathBuf;
use std::time::Instant;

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

pub fn run(a: RandomArgs) -> CliResult {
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
        let bar = progress::bar(&s.to_string(), a.problems, a.quiet);
        let mut results: Vec<ProblemResult> = Vec::with_capacity(a.problems);
        let mut gen_time = 0.0;
        for i in 0..a.problems {
            bar.set_position(i as u64);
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
        bar.finish_and_clear();
        summaries.push(SettingSummary::from_results(
            s,
            &results,
            gen_time * 1e3 / a.problems.max(1) as f64,
        ));
    }
    let table = random_table(&summaries, cfg.forward_max_expanded > 0);
    write_stdout(&format!(
        "{}\n{} problem(s) per setting, seed {}. Cost: executed from the start state. Ticks: literals of every condition \
node ticked during execution (the authors' measure). Optimal: executed cost = exact optimum (forward search).\n",
        table.markdown(),
        a.problems,
        a.seed
    ))?;
    let json = serde_json::json!({
        "command": std::env::args().collect::<Vec<_>>().join(" "),
        "problems": a.problems, "seed": a.seed, "compaction_depth": a.compaction_depth,
        "exact_limit": a.exact_limit, "settings": summaries, "violations": violations,
    });
    write_outputs(&a.out, &table, &json)?;
    if !violations.is_empty() {
        for v in violations.iter().take(20) {
            note(format!("violation: {v}"));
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
