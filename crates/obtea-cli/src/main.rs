//! `obtea`: check scenarios, plan optimal reactive behavior trees, simulate them.

mod exit;
mod plan;

use clap::{Parser, Subcommand};
use exit::{CliError, Code};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "obtea", version, about = "Optimal, reactive behavior trees from goal formulas (OBTEA)",
    long_about = "Plans behavior trees that reach a goal at minimal cost and stay reactive, by OBTEA \
(Chen, Cai et al., IJCAI 2024).\n\nExit codes: 0 ok, 1 internal error, 2 bad command line, 3 invalid input \
(scenario, goal, file), 4 goal unreachable, 5 limit reached, 6 simulation failed.")]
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
}

fn main() -> ExitCode {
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
