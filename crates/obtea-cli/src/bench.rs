//! `obtea bench`: the subcommand dispatch only; each benchmark is its own file.

use crate::exit::CliResult;
use crate::input::Inputs;
use clap::{Args, Subcommand};

#[derive(Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub what: BenchCommand,
}

#[derive(Subcommand)]
pub enum BenchCommand {
    /// Random problems as in the paper's experiment: baseline vs OBTEA, one table row per setting.
    Random(crate::bench_random::RandomArgs),
    /// Compaction-depth ablation: every goal at depths 0..=N on one scenario.
    Compaction(crate::bench_compaction::CompactionArgs),
    /// BTPG goal sets: planning time, expansions, tree size, memory and optimality per set.
    Btpg(crate::bench_btpg::BtpgArgs),
    /// Disturbances: goals run by the executor in seeded disturbed worlds (success, replans, optimality).
    Disturb(crate::disturb::DisturbArgs),
    /// PDDL instances (each in a child process, timed, memory-measured, plan validated), beside
    /// Fast Downward when it is installed.
    Pddl(crate::bench_pddl::BenchPddlArgs),
}

pub fn run_bench(a: BenchArgs, inputs: &Inputs) -> CliResult {
    match a.what {
        BenchCommand::Random(r) => crate::bench_random::run(r),
        BenchCommand::Compaction(c) => crate::bench_compaction::run(c, inputs),
        BenchCommand::Btpg(b) => crate::bench_btpg::run(b, inputs),
        BenchCommand::Disturb(d) => crate::disturb::run_bench_disturb(d, inputs),
        BenchCommand::Pddl(p) => crate::bench_pddl::run_bench_pddl(p, inputs),
    }
}
