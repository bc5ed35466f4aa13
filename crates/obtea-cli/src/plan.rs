//! `obtea plan`: one goal (from `--goal`, the scenario or PDDL problem, or an instruction through
//! an LLM) planned into a tree, printed in a format, optionally simulated. `--goals FILE` hands
//! over to [`crate::plan_goals`].

use crate::args::{PlannerArgs, DEFAULT_MAX_STEPS};
use crate::exit::{CliError, CliResult, Code};
use crate::input::{parse_goal, Inputs};
use crate::output::{pretty_json, render_tree, write_stdout, Format};
use clap::Args;
use obtea_bt::{simulate, to_text, SimOutcome, SimulationResult};
use obtea_planner::{plan, PlanResult, SubgoalStatus};
use obtea_scenario::{Goal, Scenario};
use serde_json::json;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Args)]
pub struct PlanArgs {
    /// Scenario file (TOML; see docs/scenario-format.md). Omit it with --domain/--problem.
    #[arg(required_unless_present = "domain", conflicts_with = "domain")]
    pub scenario: Option<PathBuf>,
    /// PDDL domain file (STRIPS with typing, negation, equality, action costs; ADL; derived predicates); needs --problem.
    #[arg(long, requires = "problem", value_name = "FILE")]
    pub domain: Option<PathBuf>,
    /// PDDL problem file; its :goal is the goal unless --goal is given.
    #[arg(long, requires = "domain", value_name = "FILE")]
    pub problem: Option<PathBuf>,
    /// Goal formula, e.g. "On(Coffee,Table3) & ~Active(AC)" or the dataset form "On_Coffee_Table3".
    /// Defaults to the scenario's [goal] default.
    #[arg(long, short)]
    pub goal: Option<String>,
    /// Natural-language instruction, turned into a checked goal by an LLM (see `obtea interpret`).
    #[arg(long, conflicts_with = "goal")]
    pub instruction: Option<String>,
    /// Plan every goal of FILE across all cores (BTPG `Goals:` entries, or one formula per
    /// line); prints one line per goal (JSON lines with --format json). Bad lines are reported
    /// as FILE:LINE:COL and the others still planned.
    #[arg(long = "goals", value_name = "FILE", conflicts_with_all = ["goal", "instruction", "simulate"])]
    pub goals_file: Option<PathBuf>,
    #[command(flatten)]
    pub llm: crate::llm::LlmGoalArgs,
    #[command(flatten)]
    pub planner: PlannerArgs,
    /// Simulate the tree from the initial state and print the executed actions and counters.
    #[arg(long)]
    pub simulate: bool,
    /// Step limit of the simulation (reaching it exits with 5, a limit).
    #[arg(long, default_value_t = DEFAULT_MAX_STEPS)]
    pub max_steps: usize,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// With `--format btcpp`: write the bare OBTEA tree, without the root that returns SUCCESS
    /// only once the goal holds (the bare tree returns SUCCESS after every action and must be
    /// ticked again until the goal holds).
    #[arg(long)]
    pub bare_tree: bool,
    /// Plan (and --simulate) from this state instead of the scenario's initial one: a file, or
    /// `-` for stdin; a JSON array of atom names, `{"state": [...]}`, or names one per line or
    /// comma-separated (`#` comments). Unknown names are errors at file:line:col (exit 3).
    #[arg(long, value_name = "FILE|-")]
    pub state: Option<PathBuf>,
}

/// The scenario of `plan`: a TOML file, or a PDDL domain and problem (with the problem's goal,
/// already checked).
pub fn load_plan_input(inputs: &Inputs, a: &PlanArgs) -> CliResult<(Scenario, Option<Goal>)> {
    match (&a.scenario, &a.domain, &a.problem) {
        (_, Some(d), Some(p)) => {
            // Another goal or start state: the task must not be planned at import for the
            // problem's goal (obtea-pddl's `native.rs`), whose scenario holds that plan only.
            let other = a.goal.is_some()
                || a.instruction.is_some()
                || a.goals_file.is_some()
                || a.state.is_some();
            let opt = obtea_pddl::GroundOptions {
                plan_at_import: !other,
                ..a.planner.search.limits.ground_options()
            };
            let imported = inputs.pddl(d, p, &opt)?;
            Ok((imported.scenario, Some(imported.goal)))
        }
        (Some(s), _, _) => {
            let limits = obtea_scenario::GroundingLimits {
                deadline: a.planner.search.limits.deadline(),
                ..Default::default()
            };
            Ok((inputs.scenario_within(s, &limits)?, None))
        }
        _ => Err(CliError::new(
            Code::Usage,
            "give a scenario file, or --domain and --problem",
        )),
    }
}

pub fn run_plan(mut a: PlanArgs, inputs: &Inputs) -> CliResult {
    a.planner.search.limits.arm_timeout_watchdog();
    let (sc, pddl_goal) = load_plan_input(inputs, &a)?;
    a.planner.resolve(pddl_goal.is_some());
    let cfg = a.planner.config();
    if let Some(file) = &a.goals_file {
        return crate::plan_goals::run(&sc, inputs, file, &a.planner, a.format);
    }
    let scenario_name = a
        .scenario
        .as_ref()
        .map_or_else(|| sc.name.clone(), |s| s.display().to_string());
    let limits = a.planner.search.limits.dnf_limits();
    let goal = match (&a.goal, pddl_goal, &sc.default_goal) {
        _ if a.instruction.is_some() => crate::intent::goal(
            &sc,
            inputs,
            a.instruction.as_deref().unwrap_or_default(),
            &a.llm,
        )?,
        (Some(g), _, _) => parse_goal(&sc, g, "--goal", &limits)?,
        (None, Some(g), _) => g,
        (None, None, Some(g)) => {
            parse_goal(&sc, g, &format!("{scenario_name} [goal] default"), &limits)?
        }
        (None, None, None) => {
            return Err(CliError::new(
                Code::InvalidInput,
                format!("no goal: pass --goal, or give {scenario_name} a [goal] default"),
            ))
        }
    };
    let subgoals = goal.subgoals(sc.n_atoms());
    let start = match &a.state {
        Some(spec) => crate::state_input::read_state(inputs, &sc, spec)?,
        None => sc.initial_state.clone(),
    };
    let result = plan(&sc, &subgoals, &start, &cfg)?;
    let sim = a
        .simulate
        .then(|| simulate(&result.tree, &sc, start.clone(), a.max_steps));
    let until_goal = (!a.bare_tree).then_some(goal.dnf.terms.as_slice());
    let text = match render_tree(a.format, &result.tree, &sc, until_goal)? {
        Some(exported) => exported,
        None if a.format == Format::Json => {
            pretty_json(&plan_json(&sc, &goal, &a, &result, sim.as_ref())) + "\n"
        }
        None => plan_text(&sc, &goal, &a, &result, sim.as_ref())?,
    };
    write_stdout(&text)?;
    match sim {
        Some(s) if s.outcome == SimOutcome::StepLimit => Err(CliError::new(
            Code::LimitReached,
            format!(
                "simulation step limit reached (--max-steps {}) before the tree finished",
                a.max_steps
            ),
        )),
        Some(s)
            if s.outcome != SimOutcome::Success
                || !goal.dnf.eval(|&x| s.final_state.contains(x)) =>
        {
            Err(CliError::new(
                Code::SimulationFailed,
                format!(
                    "the tree did not reach the goal in simulation ({:?})",
                    s.outcome
                ),
            ))
        }
        _ => Ok(()),
    }
}

fn plan_json(
    sc: &Scenario,
    goal: &Goal,
    a: &PlanArgs,
    result: &PlanResult,
    sim: Option<&SimulationResult>,
) -> serde_json::Value {
    let names = |ids: &[u32]| {
        ids.iter()
            .map(|&x| sc.actions[x as usize].name.clone())
            .collect::<Vec<_>>()
    };
    let subgoals: Vec<_> = result
        .subgoals
        .iter()
        .map(|s| {
            json!({"goal": sc.condition_text(&s.goal), "status": s.status, "cost": s.cost,
                "path": names(&s.path), "expanded": s.expanded, "explored": s.explored,
                "time_s": s.time.as_secs_f64()})
        })
        .collect();
    let dnf: Vec<Vec<String>> = goal
        .dnf
        .terms
        .iter()
        .map(|t| t.iter().map(|&l| sc.literal_name(l)).collect())
        .collect();
    let mut out = json!({
        "scenario": sc.name, "goal": goal.formula.to_string(), "dnf": dnf,
        "planner": a.planner.algorithm(false).to_string(), "compaction_depth": a.planner.search.compaction_depth,
        "cost": result.cost, "subgoals": subgoals, "expanded": result.expanded, "explored": result.explored,
        "time_s": result.time.as_secs_f64(), "tree_size": result.tree.counts(), "tree": obtea_export::tree_node(&result.tree, sc),
    });
    if let Some(s) = sim {
        out["simulation"] = json!({"outcome": s.outcome, "actions": names(&s.actions),
            "cost": s.cost, "ticks": s.counters.ticks, "condition_ticks": s.counters.condition_ticks,
            "condition_node_ticks": s.counters.condition_node_ticks,
            "paper_condition_ticks": s.counters.paper_condition_ticks});
    }
    out
}

fn plan_text(
    sc: &Scenario,
    goal: &Goal,
    a: &PlanArgs,
    result: &PlanResult,
    sim: Option<&SimulationResult>,
) -> Result<String, std::fmt::Error> {
    let mut o = String::new();
    let counts = result.tree.counts();
    writeln!(
        o,
        "Scenario {}: {} ground actions, {} atoms",
        sc.name,
        sc.actions.len(),
        sc.n_atoms()
    )?;
    writeln!(o, "Goal: {}", goal.formula)?;
    writeln!(
        o,
        "Planner: {} (compaction depth {})",
        a.planner.algorithm(false),
        a.planner.search.compaction_depth
    )?;
    for s in &result.subgoals {
        let what = match s.status {
            SubgoalStatus::AlreadyTrue => "already true".to_string(),
            SubgoalStatus::Planned => format!("cost {}", s.cost.unwrap_or(0)),
            SubgoalStatus::Unreachable => "UNREACHABLE from the initial state".to_string(),
        };
        writeln!(
            o,
            "  sub-goal {}: {}  —  {what}; {} expanded, {} explored, {:.3} ms",
            s.index + 1,
            sc.condition_text(&s.goal),
            s.expanded,
            s.explored,
            s.time.as_secs_f64() * 1e3
        )?;
    }
    writeln!(
        o,
        "Tree: cost {}, {} nodes ({} conditions, {} actions), depth {}, planned in {:.3} ms",
        result.cost,
        counts.nodes,
        counts.conditions,
        counts.actions,
        counts.depth,
        result.time.as_secs_f64() * 1e3
    )?;
    o.push_str(&to_text(&result.tree, sc));
    if let Some(s) = sim {
        writeln!(o, "Simulation from the initial state: {:?}", s.outcome)?;
        for (i, &x) in s.actions.iter().enumerate() {
            let act = &sc.actions[x as usize];
            writeln!(o, "  {:>3}. {} [{}]", i + 1, act.name, act.cost)?;
        }
        writeln!(o, "  total cost {}; {} ticks; condition ticks: {} literals evaluated (short-circuit) in {} condition-node ticks, {} counted as the paper does (every literal of every condition ticked)",
            s.cost, s.counters.ticks, s.counters.condition_ticks, s.counters.condition_node_ticks, s.counters.paper_condition_ticks)?;
    }
    Ok(o)
}
