//! `obtea interpret`: a natural-language instruction turned into a checked goal formula by an
//! LLM, printed with its DNF and the feedback rounds it took.

use crate::exit::CliResult;
use crate::input::Inputs;
use crate::llm::{run_one, LlmGoalArgs};
use crate::output::{pretty_json, write_stdout, ReportFormat};
use clap::Args;
use obtea_scenario::{Goal, Scenario};
use serde_json::json;
use std::fmt::Write;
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
}

fn dnf_text(sc: &Scenario, g: &Goal) -> Vec<Vec<String>> {
    g.dnf
        .terms
        .iter()
        .map(|t| t.iter().map(|&l| sc.literal_name(l)).collect())
        .collect()
}

pub fn run_interpret(a: InterpretArgs, inputs: &Inputs) -> CliResult {
    let sc = inputs.scenario(&a.scenario)?;
    let (out, client) = run_one(&sc, inputs, &a.instruction, &a.llm)?;
    let backend = obtea_llm::ChatBackend::describe(&client);
    let acc = match out.result {
        Ok(acc) => acc,
        Err(e) => {
            if a.format == ReportFormat::Json {
                let v = json!({"instruction": a.instruction, "backend": backend, "error": e.to_string(),
                    "rounds": out.transcript.rounds.len().saturating_sub(1), "answers": out.transcript.rounds.iter().map(|r| &r.raw_answer).collect::<Vec<_>>()});
                write_stdout(&(pretty_json(&v) + "\n"))?;
            }
            return Err(e.into());
        }
    };
    let text = match a.format {
        ReportFormat::Json => {
            let v = json!({
                "instruction": a.instruction, "backend": backend, "answer": acc.answer,
                "goal": acc.goal.formula.to_string(), "dnf": dnf_text(&sc, &acc.goal), "rounds": acc.rounds,
                "grammar": a.llm.grammar, "shots": a.llm.shots,
            });
            pretty_json(&v) + "\n"
        }
        ReportFormat::Text => {
            let terms = dnf_text(&sc, &acc.goal);
            let dnf = terms
                .iter()
                .map(|lits| {
                    if terms.len() > 1 && lits.len() > 1 {
                        format!("({})", lits.join(" & "))
                    } else {
                        lits.join(" & ")
                    }
                })
                .collect::<Vec<_>>()
                .join(" | ");
            let mut o = String::new();
            writeln!(o, "Instruction: {}", a.instruction)?;
            writeln!(o, "Model: {backend}")?;
            writeln!(o, "Answer: {}", acc.answer)?;
            writeln!(o, "Goal: {}", acc.goal.formula)?;
            writeln!(o, "DNF: {dnf}")?;
            writeln!(
                o,
                "Rounds: {} feedback round(s), {} answer(s)",
                acc.rounds,
                acc.rounds + 1
            )?;
            o
        }
    };
    write_stdout(&text)?;
    Ok(())
}
