//! `obtea export-pddl`: a scenario and goal written as a PDDL domain and problem.

use crate::exit::{CliError, CliResult, Code};
use crate::input::{parse_goal, Inputs};
use crate::output::{note, write_file, write_stdout};
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct ExportPddlArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Goal of the problem; defaults to the scenario's [goal] default.
    #[arg(long, short)]
    pub goal: Option<String>,
    /// Write `<name>-domain.pddl` and `<name>-problem.pddl` into this directory instead of printing
    /// both to standard output.
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// Refuse goals whose DNF has more terms than this.
    #[arg(long, default_value_t = obtea_logic::DEFAULT_MAX_DNF_TERMS)]
    pub max_dnf_terms: usize,
}

pub fn run_export_pddl(a: ExportPddlArgs, inputs: &Inputs) -> CliResult {
    let sc = inputs.scenario(&a.scenario)?;
    let (text, source) = match (&a.goal, &sc.default_goal) {
        (Some(g), _) => (g.clone(), "--goal".to_string()),
        (None, Some(g)) => (
            g.clone(),
            format!("{} [goal] default", a.scenario.display()),
        ),
        (None, None) => {
            return Err(CliError::new(
                Code::InvalidInput,
                format!(
                    "no goal: pass --goal, or give {} a [goal] default",
                    a.scenario.display()
                ),
            ))
        }
    };
    let goal = parse_goal(
        &sc,
        &text,
        &source,
        &obtea_logic::DnfLimits::terms(a.max_dnf_terms),
    )?;
    let (domain, problem) = obtea_pddl::scenario_to_pddl(&sc, &goal.dnf);
    let Some(dir) = &a.out_dir else {
        write_stdout(&format!("{domain}\n{problem}"))?;
        return Ok(());
    };
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::new(
            Code::Internal,
            format!("cannot create {}: {e}", dir.display()),
        )
    })?;
    let stem = obtea_export::bt_ident(&sc.name);
    for (kind, body) in [("domain", &domain), ("problem", &problem)] {
        let p = dir.join(format!("{stem}-{kind}.pddl"));
        write_file(&p, body)?;
        note(format!("wrote {}", p.display()));
    }
    Ok(())
}
