//! Glue between the CLI and the export crates: tree formats for `obtea plan --format …`,
//! `--domain/--problem` PDDL input, and `obtea export-pddl`.

use crate::exit::{CliError, Code};
use crate::plan::Format;
use crate::CliResult;
use clap::Args;
use obtea_bt::Node;
use obtea_scenario::Scenario;
use std::path::{Path, PathBuf};

/// Whether `format` is one of the tree exports handled here.
pub fn is_tree_export(format: Format) -> bool {
    matches!(
        format,
        Format::Btcpp | Format::PyTrees | Format::Dot | Format::Svg | Format::TreeJson
    )
}

/// The exported text of `tree` in `format` (one of [`is_tree_export`]).
pub fn render_tree(format: Format, tree: &Node, sc: &Scenario) -> CliResult<String> {
    Ok(match format {
        Format::Btcpp => obtea_export::to_btcpp_xml(tree, sc, &sc.name),
        Format::PyTrees => obtea_export::to_py_trees_module(tree, sc),
        Format::Dot => obtea_export::to_dot(tree, sc),
        Format::Svg => obtea_export::render_svg(&obtea_export::to_dot(tree, sc)).map_err(|e| {
            let code = match e {
                obtea_export::ExportError::DotNotFound => Code::Usage,
                _ => Code::Internal,
            };
            CliError::new(code, e.to_string())
        })?,
        Format::TreeJson => obtea_export::to_json_string(tree, sc),
        other => {
            return Err(CliError::new(
                Code::Internal,
                format!("format {other:?} is not a tree export"),
            ))
        }
    })
}

/// A scenario read from PDDL, with the problem's goal (also the scenario's default goal).
pub fn load_pddl(
    domain: &Path,
    problem: &Path,
    max_dnf_terms: usize,
) -> CliResult<(Scenario, obtea_scenario::Goal)> {
    let opt = obtea_pddl::GroundOptions {
        max_dnf_terms,
        ..Default::default()
    };
    let imported = obtea_pddl::from_files_with(domain, problem, &opt)?;
    Ok((imported.scenario, imported.goal))
}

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
}

pub fn run_export_pddl(a: ExportPddlArgs) -> CliResult {
    let sc = crate::plan::load(&a.scenario)?;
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
    let goal = crate::plan::parse_goal(&sc, &text, &source, obtea_logic::DEFAULT_MAX_DNF_TERMS)?;
    let (domain, problem) = obtea_pddl::scenario_to_pddl(&sc, &goal.dnf);
    match &a.out_dir {
        None => print!("{domain}\n{problem}"),
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| {
                CliError::new(
                    Code::Internal,
                    format!("cannot create {}: {e}", dir.display()),
                )
            })?;
            let stem = obtea_export::bt_ident(&sc.name);
            for (kind, body) in [("domain", &domain), ("problem", &problem)] {
                let p = dir.join(format!("{stem}-{kind}.pddl"));
                std::fs::write(&p, body).map_err(|e| {
                    CliError::new(Code::Internal, format!("cannot write {}: {e}", p.display()))
                })?;
                eprintln!("wrote {}", p.display());
            }
        }
    }
    Ok(())
}
