//! `obtea plan --goals FILE`: every goal of a goal file planned in parallel, one line (or JSON
//! object) per goal in file order. A bad line is reported as `FILE:LINE:COL` and skipped; the
//! others are still planned; the exit code is the most severe failure ([`Code::severity`]).

use crate::args::{LimitArgs, PlannerArgs};
use crate::exit::{plan_error_code, CliError, CliResult, Code};
use crate::input::{parse_goal_entry, GoalFileEntry, Inputs};
use crate::output::{note, write_stdout, Format};
use obtea_planner::{plan_batch, PlanError, PlanResult, PlanningContext};
use obtea_scenario::{Goal, Scenario};
use serde_json::json;
use std::fmt::Write;
use std::path::Path;
use std::time::Instant;

/// Goals planned per thread in one chunk: enough to keep every thread busy, few enough that a
/// chunk's goals, trees and output stay small.
const GOALS_PER_THREAD: usize = 8;

/// Why a goal after the call's deadline has no result.
const NOT_PLANNED: &str = "not planned: the call reached its --timeout";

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
    let limits = &planner.search.limits;
    let entries = inputs.goal_file(path)?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    // The searches of one chunk run side by side and share --max-memory.
    let per_search_memory = limits.max_memory_mib.saturating_mul(1 << 20) / threads;
    let ctx = PlanningContext::new(sc, &sc.initial_state);
    // The exit code of every goal that failed.
    let mut failures: Vec<Code> = Vec::new();
    let mut planned = 0usize;
    let mut not_planned = 0usize;
    let t = Instant::now();
    // A chunk at a time: parsed, planned, written and dropped, so memory stays that of one
    // chunk whatever the file's length, and each chunk gets only what is left of --timeout.
    for chunk in entries.chunks(threads * GOALS_PER_THREAD) {
        let mut cfg = planner.config();
        cfg.max_memory = Some(per_search_memory);
        if limits.remaining().is_some_and(|r| r.is_zero()) {
            // Past --timeout: the rest is not planned (a limit), noted once below.
            let mut out = String::new();
            for e in chunk {
                failures.push(Code::LimitReached);
                not_planned += 1;
                if json_out {
                    writeln!(out, "{}", json!({"line": e.line, "error": NOT_PLANNED}))?;
                }
            }
            write_stdout(&out)?;
            continue;
        }
        let parsed: Vec<Result<Goal, (String, Code)>> = chunk
            .iter()
            .map(|e| parse_entry(sc, path, e, limits))
            .collect();
        let subgoals: Vec<_> = parsed
            .iter()
            .filter_map(|p| p.as_ref().ok())
            .map(|g| g.subgoals(sc.n_atoms()))
            .collect();
        planned += subgoals.len();
        let mut results = plan_batch(sc, &ctx, &subgoals, &cfg).into_iter();
        drop(subgoals);
        let mut out = String::new();
        for (e, p) in chunk.iter().zip(&parsed) {
            let line = e.line;
            let g = match p {
                Ok(g) => g,
                Err((report, code)) => {
                    note(format!("error: {report}"));
                    failures.push(*code);
                    if json_out {
                        writeln!(out, "{}", json!({"line": line, "error": report}))?;
                    }
                    continue;
                }
            };
            let Some(r) = results.next() else { break };
            write_result(&mut out, sc, line, g, &r, json_out)?;
            if let Err(err) = &r {
                failures.push(plan_error_code(err));
            }
        }
        write_stdout(&out)?;
    }
    let wall = t.elapsed();
    let goals = planned;
    if not_planned > 0 {
        note(format!(
            "error: {not_planned} goal(s) of {} {NOT_PLANNED}",
            obtea_logic::echo(&path.display().to_string())
        ));
    }
    note(format!(
        "{} goal(s) planned in {:.1} ms wall time on {} thread(s); {} of {} failed",
        goals,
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

/// One entry's goal, or its report with the exit code it counts as: a goal the DNF expansion
/// could not finish in time or memory is a limit (5), a defect of the line invalid input (3).
fn parse_entry(
    sc: &Scenario,
    path: &Path,
    e: &GoalFileEntry,
    limits: &LimitArgs,
) -> Result<Goal, (String, Code)> {
    parse_goal_entry(sc, path, e, &limits.dnf_limits()).map_err(|err| {
        let code = CliError::from(err);
        (code.message, code.code)
    })
}

/// One goal's result line (text) or JSON object.
fn write_result(
    out: &mut String,
    sc: &Scenario,
    line: usize,
    g: &Goal,
    r: &Result<PlanResult, PlanError>,
    json_out: bool,
) -> std::fmt::Result {
    match r {
        Ok(r) if json_out => writeln!(
            out,
            "{}",
            json!({"line": line, "goal": g.formula.to_string(), "cost": r.cost, "expanded": r.expanded,
                "tree_nodes": r.tree.counts().nodes, "time_s": r.time.as_secs_f64(), "tree": obtea_export::tree_node(&r.tree, sc)})
        ),
        Ok(r) => writeln!(
            out,
            "line {:>4}: cost {:>5}  {:>7} expanded  {:>6} nodes  {:>9.3} ms  {}",
            line,
            r.cost,
            r.expanded,
            r.tree.counts().nodes,
            r.time.as_secs_f64() * 1e3,
            g.formula
        ),
        Err(err) if json_out => writeln!(
            out,
            "{}",
            json!({"line": line, "goal": g.formula.to_string(), "error": err.to_string()})
        ),
        Err(err) => writeln!(out, "line {line:>4}: {err}  {}", g.formula),
    }
}
