//! Plans a random problem with the baseline (BT Expansion), OBTEA and OBTEA without compaction,
//! executes the three trees from the start state, and checks them against an exact optimum.
//!
//! Two condition-tick measures are recorded:
//! - `paper_condition_ticks`: for every condition node ticked, all its literals — what the
//!   authors' `cost_tick_cond` counts (`cond += len(self.content)`), so the one to compare
//!   with the paper's figures. Compaction can never increase it.
//! - `condition_ticks` / `condition_node_ticks`: the tick engine's counters (literals evaluated
//!   with short-circuit, and condition nodes ticked).

use crate::{RandomProblem, RandomSetting};
use obtea_bt::{simulate, Node, SimOutcome};
use obtea_planner::{optimal_forward, plan, Algorithm, ForwardOutcome, PlanError, PlannerConfig};
use obtea_scenario::{Condition, Scenario, State};
use std::time::Duration;

#[derive(Clone, Debug)]
pub struct ExperimentConfig {
    /// OBTEA's compaction depth.
    pub compaction_depth: usize,
    /// The baseline's (0: the AAAI 2021 algorithm has no compaction).
    pub baseline_compaction_depth: usize,
    /// Per sub-goal bound of both backward planners.
    pub max_expanded: usize,
    /// Bound of the exact forward search; `0` skips it.
    pub forward_max_expanded: usize,
    /// Execution step limit (the authors' script stops at 500).
    pub max_steps: usize,
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        ExperimentConfig {
            compaction_depth: obtea_planner::DEFAULT_COMPACTION_DEPTH,
            baseline_compaction_depth: 0,
            max_expanded: 1_000_000,
            forward_max_expanded: 200_000,
            max_steps: 500,
        }
    }
}

/// One planned tree, executed from the start state.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Execution {
    /// Reached the goal with Success.
    pub success: bool,
    /// Total cost of the executed actions.
    pub cost: u64,
    pub steps: usize,
    pub paper_condition_ticks: u64,
    pub condition_ticks: u64,
    pub condition_node_ticks: u64,
    pub tree_nodes: usize,
    pub expanded: usize,
    #[serde(serialize_with = "ser_secs")]
    pub plan_time: Duration,
}

fn ser_secs<S: serde::Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct ProblemResult {
    pub seed: u64,
    pub literals: usize,
    pub reached_states: usize,
    pub actions: usize,
    pub baseline: Option<Execution>,
    pub obtea: Option<Execution>,
    pub obtea_nc: Option<Execution>,
    /// Exact optimum (forward search), if it finished.
    pub optimum: Option<u64>,
    pub forward_gave_up: bool,
    /// Every property that failed (empty on a correct run).
    pub violations: Vec<String>,
}

/// The authors' condition-tick measure of executing `tree` from `start`, and the cost.
pub fn paper_condition_ticks(
    tree: &Node,
    sc: &Scenario,
    start: &State,
    max_steps: usize,
) -> (u64, u64) {
    let sim = simulate(tree, sc, start.clone(), max_steps);
    (sim.counters.paper_condition_ticks, sim.cost)
}

/// Executes `tree` from `start` and measures it.
pub fn execute(
    tree: &Node,
    sc: &Scenario,
    start: &State,
    goal: &Condition,
    max_steps: usize,
) -> Execution {
    let sim = simulate(tree, sc, start.clone(), max_steps);
    let paper = sim.counters.paper_condition_ticks;
    Execution {
        success: sim.outcome == SimOutcome::Success && goal.holds_in(&sim.final_state),
        cost: sim.cost,
        steps: sim.actions.len(),
        paper_condition_ticks: paper,
        condition_ticks: sim.counters.condition_ticks,
        condition_node_ticks: sim.counters.condition_node_ticks,
        tree_nodes: tree.counts().nodes,
        expanded: 0,
        plan_time: Duration::ZERO,
    }
}

/// Plans with `algorithm` at `compaction_depth` and executes the tree; a planning failure is
/// the planner's error.
pub fn plan_and_execute(
    p: &RandomProblem,
    algorithm: Algorithm,
    compaction_depth: usize,
    cfg: &ExperimentConfig,
) -> Result<Execution, PlanError> {
    let pc = PlannerConfig {
        algorithm,
        compaction_depth,
        max_expanded: Some(cfg.max_expanded),
        timeout: None,
        ..Default::default()
    };
    let r = plan(&p.scenario, std::slice::from_ref(&p.goal), &p.start, &pc)?;
    let mut e = execute(&r.tree, &p.scenario, &p.start, &p.goal, cfg.max_steps);
    e.plan_time = r.time;
    e.expanded = r.expanded;
    Ok(e)
}

/// Runs the three planners and the exact search on one problem and checks the properties:
/// every tree reaches the goal; OBTEA's executed cost is the optimum and ≤ the baseline's;
/// compaction changes neither the executed cost nor increases the paper's condition ticks.
pub fn run_problem(p: &RandomProblem, cfg: &ExperimentConfig) -> ProblemResult {
    let mut violations = Vec::new();
    let mut run = |alg, depth, what: &str| match plan_and_execute(p, alg, depth, cfg) {
        Ok(e) => {
            if !e.success {
                violations.push(format!("{what}: tree did not reach the goal"));
            }
            Some(e)
        }
        Err(e) => {
            violations.push(format!("{what}: {alg}: {e}"));
            None
        }
    };
    let baseline = run(
        Algorithm::BtExpansion,
        cfg.baseline_compaction_depth,
        "baseline",
    );
    let obtea = run(Algorithm::Obtea, cfg.compaction_depth, "obtea");
    let obtea_nc = run(Algorithm::Obtea, 0, "obtea-nc");
    let (optimum, gave_up) = if cfg.forward_max_expanded > 0 {
        let f = optimal_forward(
            &p.scenario,
            std::slice::from_ref(&p.goal),
            &p.start,
            cfg.forward_max_expanded,
        );
        match f.outcome {
            ForwardOutcome::Optimal { cost, .. } => (Some(cost), false),
            ForwardOutcome::Unreachable => {
                violations.push("forward search: goal unreachable (generator bug)".into());
                (None, false)
            }
            ForwardOutcome::GaveUp => (None, true),
        }
    } else {
        (None, false)
    };
    if let Some(o) = &obtea {
        if let Some(opt) = optimum {
            if o.cost != opt {
                violations.push(format!("obtea cost {} ≠ optimum {opt}", o.cost));
            }
        }
        if let Some(b) = &baseline {
            if o.cost > b.cost {
                violations.push(format!("obtea cost {} > baseline cost {}", o.cost, b.cost));
            }
        }
        if let Some(nc) = &obtea_nc {
            if o.cost != nc.cost {
                violations.push(format!(
                    "compaction changed the cost: {} vs {}",
                    o.cost, nc.cost
                ));
            }
            if o.paper_condition_ticks > nc.paper_condition_ticks {
                violations.push(format!(
                    "compaction increased condition ticks: {} > {}",
                    o.paper_condition_ticks, nc.paper_condition_ticks
                ));
            }
        }
    }
    ProblemResult {
        seed: p.seed,
        literals: p.literals,
        reached_states: p.reached_states,
        actions: p.actions,
        baseline,
        obtea,
        obtea_nc,
        optimum,
        forward_gave_up: gave_up,
        violations,
    }
}

/// Means over one setting's problems: one row of the table.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SettingSummary {
    pub setting: RandomSetting,
    pub problems: usize,
    pub literals: f64,
    pub states: f64,
    pub actions: f64,
    pub cost_baseline: f64,
    pub cost_obtea: f64,
    /// The paper's measure (all literals of each condition node ticked).
    pub ticks_baseline: f64,
    pub ticks_obtea: f64,
    pub ticks_obtea_nc: f64,
    /// The tick engine's short-circuit literal counts.
    pub engine_ticks_baseline: f64,
    pub engine_ticks_obtea: f64,
    pub engine_ticks_obtea_nc: f64,
    /// Condition nodes ticked.
    pub node_ticks_baseline: f64,
    pub node_ticks_obtea: f64,
    pub node_ticks_obtea_nc: f64,
    pub tree_nodes_baseline: f64,
    pub tree_nodes_obtea: f64,
    pub time_ms_baseline: f64,
    pub time_ms_obtea: f64,
    /// Problems whose executed cost equals the exact optimum.
    pub optimal_baseline: usize,
    pub optimal_obtea: usize,
    /// Problems where the exact search hit its bound (not counted as optimal for anyone).
    pub forward_gave_up: usize,
    /// Problems with at least one violated property.
    pub violating_problems: usize,
    /// Generation time per problem (ms), measured by the caller.
    pub generate_ms: f64,
}

/// The means of one planner's executions over a setting's problems (NaN where a problem has
/// no execution of it).
#[derive(Clone, Copy, Debug)]
pub struct ExecutionMeans {
    pub cost: f64,
    /// The paper's measure (all literals of each condition node ticked).
    pub ticks: f64,
    /// The tick engine's short-circuit literal counts.
    pub engine_ticks: f64,
    /// Condition nodes ticked.
    pub node_ticks: f64,
    pub tree_nodes: f64,
    pub time_ms: f64,
}

impl ExecutionMeans {
    /// The means over `rs` of the execution `of` picks from each.
    pub fn over(rs: &[ProblemResult], of: impl Fn(&ProblemResult) -> &Option<Execution>) -> Self {
        let n = rs.len().max(1) as f64;
        let mean = |metric: fn(&Execution) -> f64| {
            let total: f64 = rs
                .iter()
                .map(|r| of(r).as_ref().map_or(f64::NAN, metric))
                .sum();
            total / n
        };
        ExecutionMeans {
            cost: mean(|e| e.cost as f64),
            ticks: mean(|e| e.paper_condition_ticks as f64),
            engine_ticks: mean(|e| e.condition_ticks as f64),
            node_ticks: mean(|e| e.condition_node_ticks as f64),
            tree_nodes: mean(|e| e.tree_nodes as f64),
            time_ms: mean(|e| e.plan_time.as_secs_f64() * 1e3),
        }
    }
}

impl SettingSummary {
    pub fn from_results(setting: &RandomSetting, rs: &[ProblemResult], generate_ms: f64) -> Self {
        let n = rs.len().max(1) as f64;
        let mean = |f: fn(&ProblemResult) -> usize| rs.iter().map(|r| f(r) as f64).sum::<f64>() / n;
        let count = |f: &dyn Fn(&ProblemResult) -> bool| rs.iter().filter(|r| f(r)).count();
        let is_opt = |e: &Option<Execution>, o: Option<u64>| matches!((e, o), (Some(e), Some(o)) if e.success && e.cost == o);
        let baseline = ExecutionMeans::over(rs, |r| &r.baseline);
        let obtea = ExecutionMeans::over(rs, |r| &r.obtea);
        let obtea_nc = ExecutionMeans::over(rs, |r| &r.obtea_nc);
        // Flat fields, as the JSON output and its readers (scripts/peer-ratios.py) have them.
        SettingSummary {
            setting: setting.clone(),
            problems: rs.len(),
            literals: mean(|r| r.literals),
            states: mean(|r| r.reached_states),
            actions: mean(|r| r.actions),
            cost_baseline: baseline.cost,
            cost_obtea: obtea.cost,
            ticks_baseline: baseline.ticks,
            ticks_obtea: obtea.ticks,
            ticks_obtea_nc: obtea_nc.ticks,
            engine_ticks_baseline: baseline.engine_ticks,
            engine_ticks_obtea: obtea.engine_ticks,
            engine_ticks_obtea_nc: obtea_nc.engine_ticks,
            node_ticks_baseline: baseline.node_ticks,
            node_ticks_obtea: obtea.node_ticks,
            node_ticks_obtea_nc: obtea_nc.node_ticks,
            tree_nodes_baseline: baseline.tree_nodes,
            tree_nodes_obtea: obtea.tree_nodes,
            time_ms_baseline: baseline.time_ms,
            time_ms_obtea: obtea.time_ms,
            optimal_baseline: count(&|r| is_opt(&r.baseline, r.optimum)),
            optimal_obtea: count(&|r| is_opt(&r.obtea, r.optimum)),
            forward_gave_up: count(&|r| r.forward_gave_up),
            violating_problems: count(&|r| !r.violations.is_empty()),
            generate_ms,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn execution(cost: u64, ms: u64) -> Execution {
        Execution {
            success: true,
            cost,
            steps: 1,
            paper_condition_ticks: 2 * cost,
            condition_ticks: cost,
            condition_node_ticks: 1,
            tree_nodes: 3,
            expanded: 1,
            plan_time: Duration::from_millis(ms),
        }
    }

    fn result(obtea: Option<Execution>, baseline: Option<Execution>) -> ProblemResult {
        ProblemResult {
            seed: 0,
            literals: 4,
            reached_states: 2,
            actions: 6,
            baseline,
            obtea,
            obtea_nc: None,
            optimum: Some(1),
            forward_gave_up: false,
            violations: vec![],
        }
    }

    /// Each planner's means come from its own executions; a problem without one makes its
    /// means NaN, not a smaller mean.
    #[test]
    fn means_are_per_planner_and_missing_runs_are_nan() {
        let rs = [
            result(Some(execution(1, 2)), Some(execution(3, 4))),
            result(Some(execution(3, 6)), None),
        ];
        let obtea = ExecutionMeans::over(&rs, |r| &r.obtea);
        assert_eq!(
            (obtea.cost, obtea.ticks, obtea.engine_ticks),
            (2.0, 4.0, 2.0)
        );
        assert_eq!(
            (obtea.node_ticks, obtea.tree_nodes, obtea.time_ms),
            (1.0, 3.0, 4.0)
        );
        assert!(ExecutionMeans::over(&rs, |r| &r.baseline).cost.is_nan());
        let s = SettingSummary::from_results(&RandomSetting::new(1, 10, 20, 0), &rs, 0.5);
        assert_eq!(
            (s.cost_obtea, s.time_ms_obtea, s.optimal_obtea),
            (2.0, 4.0, 1)
        );
        assert_eq!((s.literals, s.actions, s.problems), (4.0, 6.0, 2));
        assert!(s.ticks_obtea_nc.is_nan());
    }
}
