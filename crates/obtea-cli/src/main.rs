//! `obtea`: check scenarios, plan optimal reactive behavior trees, simulate them. This file
//! holds the command line's top level and the dispatch to one file per command.
//!
//! Module layers (no file imports one above it): `exit`, `args`, `input`, `output`,
//! `progress` are shared; `llm` is shared by the LLM commands; every other file is one command.

mod args;
mod bench;
mod bench_btpg;
mod bench_compaction;
mod bench_pddl;
mod bench_random;
mod check;
mod disturb;
mod eval_llm;
mod exit;
mod export_pddl;
mod input;
mod intent;
mod interpret;
mod llm;
mod output;
mod plan;
mod plan_goals;
mod progress;
mod run;
mod serve;
mod state_input;

use clap::{Parser, Subcommand};
use exit::Code;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "obtea",
    version,
    about = "Optimal, reactive behavior trees from goal formulas (OBTEA)",
    long_about = format!(
        "Plans behavior trees that reach a goal at minimal cost and stay reactive, by OBTEA \
         (Chen, Cai et al., IJCAI 2024).\n\n{}",
        Code::help_paragraph()
    )
)]
struct Cli {
    /// Largest input file accepted (scenario, PDDL, goal, dataset, demonstrations), in bytes.
    #[arg(long, global = true, value_name = "BYTES", default_value_t = input::DEFAULT_MAX_INPUT_BYTES)]
    max_input_bytes: u64,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a behavior tree for a goal and print it (optionally simulate it).
    Plan(plan::PlanArgs),
    /// Validate a scenario file and summarise it.
    Check(check::CheckArgs),
    /// Benchmarks: the paper's random-problem table, the compaction-depth ablation, BTPG goal sets.
    Bench(bench::BenchArgs),
    /// Write a scenario and goal as a PDDL domain and problem.
    ExportPddl(export_pddl::ExportPddlArgs),
    /// Turn a natural-language instruction into a checked goal formula with an LLM.
    Interpret(interpret::InterpretArgs),
    /// Evaluate the LLM stage on instruction→goal datasets (GA/IA as in the paper, strict IA, end-to-end).
    EvalLlm(eval_llm::EvalLlmArgs),
    /// Run a goal against a live world (JSON lines on stdin/stdout), replanning when the tree cannot continue.
    Run(run::RunArgs),
    /// Serve the web console and JSON API (default http://127.0.0.1:8080/).
    Serve(serve::ServeArgs),
}

fn main() -> ExitCode {
    args::mark_call_start();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { Code::Usage as u8 } else { 0 };
            // `--help`/`--version` to a full device or a closed stdout did not reach anyone.
            if e.print()
                .and_then(|()| std::io::Write::flush(&mut std::io::stdout()))
                .is_err()
                && code == 0
            {
                return ExitCode::from(Code::Internal as u8);
            }
            return ExitCode::from(code);
        }
    };
    let inputs = input::Inputs {
        max_bytes: cli.max_input_bytes,
    };
    let result = match cli.command {
        Command::Plan(a) => plan::run_plan(a, &inputs),
        Command::Check(a) => check::run_check(a, &inputs),
        Command::Bench(a) => bench::run_bench(a, &inputs),
        Command::ExportPddl(a) => export_pddl::run_export_pddl(a, &inputs),
        Command::Interpret(a) => interpret::run_interpret(a, &inputs),
        Command::EvalLlm(a) => eval_llm::run_eval_llm(a, &inputs),
        Command::Run(a) => run::run_run(a, &inputs),
        Command::Serve(a) => serve::run_serve(a, &inputs),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            output::note(format!("error: {}", e.message));
            ExitCode::from(e.code as u8)
        }
    }
}
