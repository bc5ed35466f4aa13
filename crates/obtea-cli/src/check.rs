//! `obtea check`: validates a scenario file and summarises it.

use crate::exit::CliResult;
use crate::input::Inputs;
use crate::output::{pretty_json, write_stdout, ReportFormat};
use clap::Args;
use obtea_scenario::Scenario;
use serde_json::json;
use std::fmt::Write;
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct CheckArgs {
    /// Scenario file to validate.
    pub scenario: PathBuf,
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
}

pub fn run_check(a: CheckArgs, inputs: &Inputs) -> CliResult {
    let sc = inputs.scenario(&a.scenario)?;
    crate::intent::check_lexicon(&sc)?;
    // One pass over the ground actions (they may be millions).
    let mut per_schema = vec![0usize; sc.schemas.len()];
    for a in &sc.actions {
        per_schema[a.schema] += 1;
    }
    let text = match a.format {
        ReportFormat::Json => pretty_json(&summary_json(&sc, &per_schema)) + "\n",
        ReportFormat::Text => summary_text(&a.scenario, &sc, &per_schema)?,
    };
    write_stdout(&text)?;
    Ok(())
}

fn summary_json(sc: &Scenario, per_schema: &[usize]) -> serde_json::Value {
    json!({
        "name": sc.name, "valid": true,
        "types": sc.types.iter().map(|t| json!({"name": t.name, "objects": t.objects.iter().map(|&o| &sc.objects[o as usize].name).collect::<Vec<_>>()})).collect::<Vec<_>>(),
        "objects": sc.objects.len(),
        "predicates": sc.predicates.iter().map(|p| format!("{}({})", p.name, p.params.iter().map(|&t| sc.types[t as usize].name.as_str()).collect::<Vec<_>>().join(", "))).collect::<Vec<_>>(),
        "action_schemas": sc.schemas.iter().zip(per_schema).map(|(s, n)| json!({"signature": s.signature, "cost": s.cost, "ground_actions": n})).collect::<Vec<_>>(),
        "ground_actions": sc.actions.len(), "atoms": sc.n_atoms(),
        "initial_state": sc.state_names(&sc.initial_state), "default_goal": sc.default_goal,
    })
}

fn summary_text(
    path: &Path,
    sc: &Scenario,
    per_schema: &[usize],
) -> Result<String, std::fmt::Error> {
    let mut o = String::new();
    writeln!(o, "{}: valid scenario `{}`", path.display(), sc.name)?;
    if !sc.description.is_empty() {
        writeln!(o, "  {}", sc.description)?;
    }
    writeln!(o, "Types ({}):", sc.types.len())?;
    for t in &sc.types {
        writeln!(o, "  {:<14} {} object(s)", t.name, t.objects.len())?;
    }
    writeln!(o, "Objects: {}", sc.objects.len())?;
    writeln!(o, "Condition predicates ({}):", sc.predicates.len())?;
    for p in &sc.predicates {
        let params: Vec<&str> = p
            .params
            .iter()
            .map(|&t| sc.types[t as usize].name.as_str())
            .collect();
        writeln!(o, "  {}({})", p.name, params.join(", "))?;
    }
    writeln!(o, "Action schemas ({}):", sc.schemas.len())?;
    for (s, n) in sc.schemas.iter().zip(per_schema) {
        writeln!(
            o,
            "  {:<36} cost {:>3}  → {n} ground action(s)",
            s.signature, s.cost
        )?;
    }
    writeln!(o, "Ground actions: {}", sc.actions.len())?;
    writeln!(o, "Atoms: {}", sc.n_atoms())?;
    writeln!(
        o,
        "Initial state ({} atoms): {}",
        sc.initial_state.atoms().count(),
        sc.state_names(&sc.initial_state).join(", ")
    )?;
    if let Some(g) = &sc.default_goal {
        writeln!(o, "Default goal: {g}")?;
    }
    Ok(o)
}
