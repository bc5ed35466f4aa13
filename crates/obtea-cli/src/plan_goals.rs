//! `obtea plan --goals FILE`: every goal of a goal file planned in parallel, one line (or JSON
//! object) per goal in file order. A bad line is reported as `FILE:LINE:COL` and skipped; the
//! others are still planned; the exit code is the most severe failure ([`Code::severity`]).

use crate::args::PlannerArgs;
use crate::exit::{plan_error_code, CliError, CliResult, Code};
use crate::input::{parse_goal_entry, Inputs};
use crate::output::{note, write_stdout, Format};
use obtea_planner::{plan_batch, PlanningContext};
use obtea_scenario::{Goal, Scenario};
use serde_json::json;
use std::fmt::Write;
use std::path::Path;
use std::time::Instant;

/// The formats `plan --goals` writes: a line or a JSON object per goal.
const BATCH_FORMATS: [Format; 2] = [Format::Text, Format::Json];

pub fn run(
    sc: &Scenario,
    inputs: &Inputs,
    path: &Path,
    planner: &PlannerArgs,
    format: Format,
) -> CliResult {
    if !BATCH_FORMATS.contains(&format) {
        return Err(CliError::new(
            Code::Usage,
            format!(
                "--format {} cannot be used with --goals, which writes one result per goal: use {}",
                format.name(),
                BATCH_FORMATS.map(Format::name).join(" or ")
            ),
        ));
    }
    let json_out = format == Format::Json;
    let cfg = planner.config();
    let entries = inputs.goal_file(path)?;
    // The exit code of every goal that failed.
    let mut failures: Vec<Code> = Vec::new();
    // Per entry, in file order: its goal, or the report of why it is not one.
    let parsed: Vec<Result<Goal, String>> = entries
        .iter()
        .map(|e| {
            parse_goal_entry(sc, path, e, &planner.search.limits.dnf_limits())
                .map_err(|err| err.to_string())
        })
        .collect();
    let goals: Vec<&Goal> = parsed.iter().filter_map(|p| p.as_ref().ok()).collect();
    let ctx = PlanningContext::new(sc, &sc.initial_state);
    let subgoals: Vec<_> = goals.iter().map(|g| g.subgoals(sc.n_atoms())).collect();
    let t = Instant::now();
    let mut results = plan_batch(sc, &ctx, &subgoals, &cfg).into_iter();
    let wall = t.elapsed();
    let mut out = String::new();
    for (e, p) in entries.iter().zip(&parsed) {
        let line = e.line;
        let g = match p {
            Ok(g) => g,
            Err(report) => {
                note(format!("error: {report}"));
                failures.push(Code::InvalidInput);
                if json_out {
                    writeln!(out, "{}", json!({"line": line, "error": report}))?;
                }
                continue;
            }
        };
        let Some(r) = results.next() else { break };
        match &r {
            Ok(r) if json_out => writeln!(
                out,
                "{}",
                json!({"line": line, "goal": g.formula.to_string(), "cost": r.cost, "expanded": r.expanded,
                    "tree_nodes": r.tree.counts().nodes, "time_s": r.time.as_secs_f64(), "tree": obtea_export::tree_node(&r.tree, sc)})
            )?,
            Ok(r) => writeln!(
                out,
                "line {:>4}: cost {:>5}  {:>7} expanded  {:>6} nodes  {:>9.3} ms  {}",
                line,
                r.cost,
                r.expanded,
                r.tree.counts().nodes,
                r.time.as_secs_f64() * 1e3,
                g.formula
            )?,
            Err(err) => {
                failures.push(plan_error_code(err));
                if json_out {
                    writeln!(
                        out,
                        "{}",
                        json!({"line": line, "goal": g.formula.to_string(), "error": err.to_string()})
                    )?;
                } else {
                    writeln!(out, "line {line:>4}: {err}  {}", g.formula)?;
                }
            }
        }
    }
    write_stdout(&out)?;
    note(format!(
        "{} goal(s) planned in {:.1} ms wall time on {} thread(s); {} of {} failed",
        goals.len(),
        wall.as_secs_f64() * 1e3,
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        failures.len(),
        entries.len()
    ));
    match failures.iter().max_by_key(|c| c.severity()) {
        Some(&code) => Err(CliError::new(
            code,
            format!(
                "{} of {} goal(s) of {} could not be planned",
                failures.len(),
                entries.len(),
                path.display()
            ),
        )),
        None => Ok(()),
    }
}
