//! `obtea interpret`: a natural-language instruction turned into a checked goal formula by the
//! interpreter chosen with `--interpreter` (parser, LLM or hybrid; see `intent.rs`), printed
//! with its DNF, or a clarification question (exit 9). `--explain` first shows what each
//! rewrite pass of the parser's scan changed.

use crate::exit::CliResult;
use crate::input::Inputs;
use crate::llm::LlmGoalArgs;
use crate::output::ReportFormat;
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct InterpretArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// The instruction, e.g. "Bring a coffee to table 3 and switch the AC off".
    #[arg(long, short)]
    pub instruction: String,
    #[command(flatten)]
    pub llm: LlmGoalArgs,
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
    /// Also show how the parser read the instruction: the items its scan found and what each
    /// rewrite pass changed (only the passes that changed something), before the reading and
    /// its sources.
    #[arg(long)]
    pub explain: bool,
}

pub fn run_interpret(a: InterpretArgs, inputs: &Inputs) -> CliResult {
    let sc = inputs.scenario(&a.scenario)?;
    crate::intent::run_interpret(
        &sc,
        inputs,
        &a.instruction,
        &a.llm,
        a.format == ReportFormat::Json,
        a.explain,
    )
}
