//! `obtea`: check scenarios, plan optimal reactive behavior trees, simulate them.

mod bench;
mod btpg;
mod exit;
mod export;
mod intent;
mod llm;
mod plan;
mod progress;

use clap::{Parser, Subcommand};
use exit::{CliError, Code};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "obtea",
    version,
    about = "Optimal, reactive behavior trees from goal formulas (OBTEA)",
    long_about = "Plans behavior trees that reach a goal at minimal cost and stay reactive, by OBTEA \
(Chen, Cai et al., IJCAI 2024).\n\nExit codes: 0 ok, 1 internal error, 2 bad command line, 3 invalid input \
(scenario, goal, file), 4 goal unreachable, 5 limit reached, 6 simulation failed, 7 LLM server unreachable or failing, 8 no valid goal \
from the LLM within the feedback rounds, 9 the instruction needs clarification."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a behavior tree for a goal and print it (optionally simulate it).
    Plan(plan::PlanArgs),
    /// Validate a scenario file and summarise it.
    Check(plan::CheckArgs),
    /// Benchmarks: the paper's random-problem table, the compaction-depth ablation.
    Bench(bench::BenchArgs),
    /// Write a scenario and goal as a PDDL domain and problem.
    ExportPddl(export::ExportPddlArgs),
    /// Turn a natural-language instruction into a checked goal formula with an LLM.
    Interpret(llm::InterpretArgs),
    /// Evaluate the LLM stage on instruction→goal datasets (GA/IA as in the paper, strict IA, end-to-end).
    EvalLlm(llm::EvalLlmArgs),
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so writing to a closed pipe (`obtea plan … | head`) would make
    // println! panic; with the default action the process ends quietly, like other Unix tools.
    #[cfg(unix)]
    // SAFETY: called once at start-up, before any thread exists; SIG_DFL is a valid handler.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { Code::Usage as u8 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Plan(a) => plan::run_plan(a),
        Command::Check(a) => plan::run_check(a),
        Command::Bench(a) => bench::run_bench(a),
        Command::ExportPddl(a) => export::run_export_pddl(a),
        Command::Interpret(a) => llm::run_interpret(a),
        Command::EvalLlm(a) => llm::run_eval_llm(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.message);
            ExitCode::from(e.code as u8)
        }
    }
}

pub(crate) type CliResult<T = ()> = Result<T, CliError>;
