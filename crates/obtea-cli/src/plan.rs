//! `obtea plan` and `obtea check`.

use crate::exit::{CliError, Code};
use crate::CliResult;
use clap::{Args, ValueEnum};
use obtea_bt::{simulate, to_json, to_text, SimOutcome};
use obtea_planner::{plan, Algorithm, PlannerConfig, SubgoalStatus};
use obtea_scenario::{Goal, Scenario};
use serde_json::json;
use std::path::PathBuf;
use std::time::Duration;

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Text,
    Json,
    /// BehaviorTree.CPP v4 XML (plan only).
    Btcpp,
    /// A py_trees Python module with `create_root()` (plan only).
    #[value(name = "py_trees", alias = "py-trees")]
    PyTrees,
    /// Graphviz dot (plan only).
    Dot,
    /// SVG drawn by Graphviz `dot`, which must be on PATH (plan only).
    Svg,
    /// The versioned `obtea-tree` JSON document, importable again (plan only).
    TreeJson,
}

#[derive(Args)]
pub struct PlanArgs {
    /// Scenario file (TOML; see docs/scenario-format.md). Omit it with --domain/--problem.
    #[arg(required_unless_present = "domain", conflicts_with = "domain")]
    pub scenario: Option<PathBuf>,
    /// PDDL domain file (STRIPS, :typing, :negative-preconditions, :action-costs); needs --problem.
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
    /// line); prints one line per goal (JSON lines with --format json).
    #[arg(long = "goals", value_name = "FILE", conflicts_with_all = ["goal", "instruction", "simulate"])]
    pub goals_file: Option<PathBuf>,
    #[command(flatten)]
    pub llm: crate::llm::LlmGoalArgs,
    /// Planner: obtea (optimal), obtea-astar (optimal, h_max-guided: fewer expansions) or
    /// bt-expansion (the AAAI 2021 baseline: sound, not optimal).
    #[arg(long, default_value_t = Algorithm::Obtea, value_parser = parse_algorithm)]
    pub planner: Algorithm,
    /// Maximum successive merges when compacting shared conditions (0 = no compaction).
    #[arg(long, default_value_t = obtea_planner::DEFAULT_COMPACTION_DEPTH)]
    pub compaction_depth: usize,
    /// Stop with "limit reached" after expanding this many conditions for one sub-goal.
    #[arg(long, default_value_t = 1_000_000)]
    pub max_expanded: usize,
    /// Stop with "limit reached" after this many seconds.
    #[arg(long, value_name = "SECONDS")]
    pub timeout: Option<f64>,
    /// Stop with "limit reached" when one sub-goal's search holds more than this many MiB.
    #[arg(long = "max-memory", value_name = "MIB", default_value_t = obtea_planner::DEFAULT_MAX_MEMORY >> 20)]
    pub max_memory_mib: usize,
    /// Refuse goals whose DNF has more terms than this.
    #[arg(long, default_value_t = obtea_logic::DEFAULT_MAX_DNF_TERMS)]
    pub max_dnf_terms: usize,
    /// Simulate the tree from the initial state and print the executed actions and counters.
    #[arg(long)]
    pub simulate: bool,
    /// Step limit of the simulation.
    #[arg(long, default_value_t = 10_000)]
    pub max_steps: usize,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

#[derive(Args)]
pub struct CheckArgs {
    /// Scenario file to validate.
    pub scenario: PathBuf,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

fn parse_algorithm(s: &str) -> Result<Algorithm, String> {
    s.parse()
}

pub fn load(path: &PathBuf) -> CliResult<Scenario> {
    Ok(Scenario::from_file(path)?)
}

pub fn parse_goal(sc: &Scenario, text: &str, source: &str, max_terms: usize) -> CliResult<Goal> {
    sc.parse_goal_with_cap(text, max_terms)
        .map_err(|e| CliError::new(Code::InvalidInput, e.report(source, text)))
}

pub fn run_plan(a: PlanArgs) -> CliResult {
    let (sc, pddl_goal) = match (&a.scenario, &a.domain, &a.problem) {
        (_, Some(d), Some(p)) => {
            let (sc, g) = crate::export::load_pddl(d, p)?;
            (sc, Some((g, p.display().to_string())))
        }
        (Some(s), _, _) => (load(s)?, None),
        _ => {
            return Err(CliError::new(
                Code::Usage,
                "give a scenario file, or --domain and --problem",
            ))
        }
    };
    let scenario_name = a
        .scenario
        .as_ref()
        .map_or_else(|| sc.name.clone(), |s| s.display().to_string());
    let timeout = match a.timeout {
        Some(t) if !(t.is_finite() && t >= 0.0) => {
            return Err(CliError::new(
                Code::Usage,
                format!("--timeout must be a non-negative number of seconds, not {t}"),
            ))
        }
        t => t.map(Duration::from_secs_f64),
    };
    let cfg = PlannerConfig {
        algorithm: a.planner,
        compaction_depth: a.compaction_depth,
        max_expanded: Some(a.max_expanded),
        timeout,
        max_memory: Some(a.max_memory_mib.saturating_mul(1 << 20)),
    };
    if let Some(file) = &a.goals_file {
        return crate::btpg::run_plan_batch(&sc, file, &cfg, a.format == Format::Json);
    }
    let goal = match (&a.goal, pddl_goal, &sc.default_goal) {
        _ if a.instruction.is_some() => crate::llm::goal_from_instruction(
            &sc,
            a.instruction.as_deref().unwrap_or_default(),
            &a.llm,
        )?,
        (Some(g), _, _) => parse_goal(&sc, g, "--goal", a.max_dnf_terms)?,
        (None, Some((f, file)), _) => {
            let text = f.to_string();
            sc.goal_from_formula(&text, f, a.max_dnf_terms)
                .map_err(|e| {
                    CliError::new(
                        Code::InvalidInput,
                        e.report(&format!("{file} :goal"), &text),
                    )
                })?
        }
        (None, None, Some(g)) => parse_goal(
            &sc,
            g,
            &format!("{scenario_name} [goal] default"),
            a.max_dnf_terms,
        )?,
        (None, None, None) => {
            return Err(CliError::new(
                Code::InvalidInput,
                format!("no goal: pass --goal, or give {scenario_name} a [goal] default"),
            ))
        }
    };
    let subgoals = goal.subgoals(sc.n_atoms());
    let result = plan(&sc, &subgoals, &sc.initial_state, &cfg)?;
    let sim = a
        .simulate
        .then(|| simulate(&result.tree, &sc, sc.initial_state.clone(), a.max_steps));
    let counts = result.tree.counts();
    match a.format {
        f if crate::export::is_tree_export(f) => {
            print!("{}", crate::export::render_tree(f, &result.tree, &sc)?);
        }
        Format::Json => {
            let subgoals: Vec<_> = result
                .subgoals
                .iter()
                .map(|s| {
                    json!({"goal": sc.condition_text(&s.goal), "status": s.status, "cost": s.cost,
                        "path": s.path.iter().map(|&x| &sc.actions[x as usize].name).collect::<Vec<_>>(),
                        "expanded": s.expanded, "explored": s.explored, "time_s": s.time.as_secs_f64()})
                })
                .collect();
            let mut out = json!({
                "scenario": sc.name, "goal": goal.formula.to_string(), "dnf": goal.dnf.terms.iter().map(|t| t.iter().map(|&l| sc.literal_name(l)).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "planner": a.planner.to_string(), "compaction_depth": a.compaction_depth,
                "cost": result.cost, "subgoals": subgoals, "expanded": result.expanded, "explored": result.explored,
                "time_s": result.time.as_secs_f64(), "tree_size": counts, "tree": to_json(&result.tree, &sc),
            });
            if let Some(s) = &sim {
                out["simulation"] = json!({"outcome": s.outcome, "actions": s.actions.iter().map(|&x| &sc.actions[x as usize].name).collect::<Vec<_>>(),
                    "cost": s.cost, "ticks": s.counters.ticks, "condition_ticks": s.counters.condition_ticks,
                    "condition_node_ticks": s.counters.condition_node_ticks,
                    "paper_condition_ticks": s.counters.paper_condition_ticks});
            }
            println!(
                "{}",
                serde_json::to_string_pretty(&out)
                    .map_err(|e| CliError::new(Code::Internal, e.to_string()))?
            );
        }
        _ => {
            println!(
                "Scenario {}: {} ground actions, {} atoms",
                sc.name,
                sc.actions.len(),
                sc.n_atoms()
            );
            println!("Goal: {}", goal.formula);
            println!(
                "Planner: {} (compaction depth {})",
                a.planner, a.compaction_depth
            );
            for s in &result.subgoals {
                let what = match s.status {
                    SubgoalStatus::AlreadyTrue => "already true".to_string(),
                    SubgoalStatus::Planned => format!("cost {}", s.cost.unwrap_or(0)),
                    SubgoalStatus::Unreachable => "UNREACHABLE from the initial state".to_string(),
                };
                println!(
                    "  sub-goal {}: {}  —  {what}; {} expanded, {} explored, {:.3} ms",
                    s.index + 1,
                    sc.condition_text(&s.goal),
                    s.expanded,
                    s.explored,
                    s.time.as_secs_f64() * 1e3
                );
            }
            println!("Tree: cost {}, {} nodes ({} conditions, {} actions), depth {}, planned in {:.3} ms",
                result.cost, counts.nodes, counts.conditions, counts.actions, counts.depth, result.time.as_secs_f64() * 1e3);
            print!("{}", to_text(&result.tree, &sc));
            if let Some(s) = &sim {
                println!("Simulation from the initial state: {:?}", s.outcome);
                for (i, &x) in s.actions.iter().enumerate() {
                    let act = &sc.actions[x as usize];
                    println!("  {:>3}. {} [{}]", i + 1, act.name, act.cost);
                }
                println!("  total cost {}; {} ticks; condition ticks: {} literals evaluated (short-circuit) in {} condition-node ticks, {} counted as the paper does (every literal of every condition ticked)",
                    s.cost, s.counters.ticks, s.counters.condition_ticks, s.counters.condition_node_ticks, s.counters.paper_condition_ticks);
            }
        }
    }
    if let Some(s) = sim {
        let reached = goal.dnf.eval(|&x| s.final_state.contains(x));
        if s.outcome != SimOutcome::Success || !reached {
            return Err(CliError::new(
                Code::SimulationFailed,
                format!(
                    "the tree did not reach the goal in simulation ({:?})",
                    s.outcome
                ),
            ));
        }
    }
    Ok(())
}

pub fn run_check(a: CheckArgs) -> CliResult {
    let sc = load(&a.scenario)?;
    crate::intent::check_lexicon(&sc)?;
    let per_schema: Vec<usize> = (0..sc.schemas.len())
        .map(|i| sc.actions.iter().filter(|x| x.schema == i).count())
        .collect();
    match a.format {
        f if crate::export::is_tree_export(f) => {
            return Err(CliError::new(
                Code::Usage,
                format!(
                    "--format {} applies to `obtea plan` only",
                    f.to_possible_value()
                        .map_or_else(String::new, |v| v.get_name().to_string())
                ),
            ));
        }
        Format::Json => {
            let out = json!({
                "name": sc.name, "valid": true,
                "types": sc.types.iter().map(|t| json!({"name": t.name, "objects": t.objects.iter().map(|&o| &sc.objects[o as usize].name).collect::<Vec<_>>()})).collect::<Vec<_>>(),
                "objects": sc.objects.len(),
                "predicates": sc.predicates.iter().map(|p| format!("{}({})", p.name, p.params.iter().map(|&t| sc.types[t as usize].name.as_str()).collect::<Vec<_>>().join(", "))).collect::<Vec<_>>(),
                "action_schemas": sc.schemas.iter().zip(&per_schema).map(|(s, n)| json!({"signature": s.signature, "cost": s.cost, "ground_actions": n})).collect::<Vec<_>>(),
                "ground_actions": sc.actions.len(), "atoms": sc.n_atoms(),
                "initial_state": sc.state_names(&sc.initial_state), "default_goal": sc.default_goal,
            });
            println!(
                "{}",
                serde_json::to_string_pretty(&out)
                    .map_err(|e| CliError::new(Code::Internal, e.to_string()))?
            );
        }
        _ => {
            println!("{}: valid scenario `{}`", a.scenario.display(), sc.name);
            if !sc.description.is_empty() {
                println!("  {}", sc.description);
            }
            println!("Types ({}):", sc.types.len());
            for t in &sc.types {
                println!("  {:<14} {} object(s)", t.name, t.objects.len());
            }
            println!("Objects: {}", sc.objects.len());
            println!("Condition predicates ({}):", sc.predicates.len());
            for p in &sc.predicates {
                let params: Vec<&str> = p
                    .params
                    .iter()
                    .map(|&t| sc.types[t as usize].name.as_str())
                    .collect();
                println!("  {}({})", p.name, params.join(", "));
            }
            println!("Action schemas ({}):", sc.schemas.len());
            for (s, n) in sc.schemas.iter().zip(&per_schema) {
                println!(
                    "  {:<36} cost {:>3}  → {n} ground action(s)",
                    s.signature, s.cost
                );
            }
            println!("Ground actions: {}", sc.actions.len());
            println!("Atoms: {}", sc.n_atoms());
            println!(
                "Initial state ({} atoms): {}",
                sc.initial_state.atoms().count(),
                sc.state_names(&sc.initial_state).join(", ")
            );
            if let Some(g) = &sc.default_goal {
                println!("Default goal: {g}");
            }
        }
    }
    Ok(())
}
