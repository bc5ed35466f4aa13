//! The entry points: one call plans every sub-goal of a goal (in parallel when there are
//! several), then orders the reachable ones' trees by cost under one Fallback.

use crate::backward::{search_subgoal, SearchOutcome, SubgoalSearch, FORWARD_SWITCH};
use crate::budget::Budget;
use crate::context::PlanningContext;
use crate::types::{Limit, PlanError, PlanResult, PlannerConfig, SubgoalReport, SubgoalStatus};
use obtea_bt::Node;
use obtea_scenario::{Condition, Scenario, State};
use rayon::prelude::*;
use std::time::Instant;

/// Approximate bytes of a condition (two bitsets).
fn condition_bytes(c: &Condition) -> usize {
    std::mem::size_of::<Condition>() + (c.pos.len() + c.neg.len()).div_ceil(8)
}

/// Charges a found tree to the call's budget: it is kept until the call returns.
fn keep_tree(s: SubgoalSearch, budget: &Budget) -> SubgoalSearch {
    if let SearchOutcome::Found { tree_bytes, .. } = &s.outcome {
        budget.charge(*tree_bytes);
    }
    s
}

/// Plans a tree for the disjunction of `subgoals` from `start`.
///
/// Each sub-goal is planned on its own; unreachable ones are reported and left out; the
/// reachable ones' trees are ordered by cost under one Fallback. Errors if none is reachable or
/// a limit is hit (then no tree is returned: a partial search proves nothing about optimality).
pub fn plan(
    sc: &Scenario,
    subgoals: &[Condition],
    start: &State,
    cfg: &PlannerConfig,
) -> Result<PlanResult, PlanError> {
    // The reported time and the timeout cover the whole call, the per-goal analysis included.
    let t0 = Instant::now();
    let ctx = PlanningContext::per_goal(sc, start);
    plan_from(sc, &ctx, subgoals, cfg, FORWARD_SWITCH, t0)
}

/// `plan` with a precomputed context, for planning many goals from the same start state.
pub fn plan_with_context(
    sc: &Scenario,
    ctx: &PlanningContext,
    subgoals: &[Condition],
    cfg: &PlannerConfig,
) -> Result<PlanResult, PlanError> {
    plan_subgoals(sc, ctx, subgoals, cfg, FORWARD_SWITCH)
}

/// `plan_with_context`, with the forward search taking over after `forward_after` backward
/// expansions (tests force it early to check the combined trees).
pub(crate) fn plan_subgoals(
    sc: &Scenario,
    ctx: &PlanningContext,
    subgoals: &[Condition],
    cfg: &PlannerConfig,
    forward_after: usize,
) -> Result<PlanResult, PlanError> {
    plan_from(sc, ctx, subgoals, cfg, forward_after, Instant::now())
}

/// [`plan_subgoals`] for a call that started at `t0` (its time and timeout count from there).
fn plan_from(
    sc: &Scenario,
    ctx: &PlanningContext,
    subgoals: &[Condition],
    cfg: &PlannerConfig,
    forward_after: usize,
    t0: Instant,
) -> Result<PlanResult, PlanError> {
    if subgoals.is_empty() {
        return Err(PlanError::EmptyGoal);
    }
    // `checked_add`: a timeout too large to add to the clock is no deadline at all.
    let deadline = cfg.timeout.and_then(|t| t0.checked_add(t));
    let budget = Budget::new(deadline, cfg.max_memory);
    // The sub-goal list and the reports' copies of it count against the memory bound.
    let list_bytes: usize = subgoals.iter().map(condition_bytes).sum();
    budget.charge(2 * list_bytes + subgoals.len() * std::mem::size_of::<SubgoalReport>());
    let searches: Vec<SubgoalSearch> = if budget.over_memory() {
        Vec::new()
    } else if subgoals.len() > 1 {
        // Sub-goals are independent searches: run them on rayon's pool, keep DNF order.
        subgoals
            .par_iter()
            .map(|g| {
                keep_tree(
                    search_subgoal(sc, ctx, g, cfg, &budget, forward_after),
                    &budget,
                )
            })
            .collect()
    } else {
        subgoals
            .iter()
            .map(|g| {
                keep_tree(
                    search_subgoal(sc, ctx, g, cfg, &budget, forward_after),
                    &budget,
                )
            })
            .collect()
    };
    let limit_error = |limit, subgoal, expanded, explored| PlanError::LimitReached {
        limit,
        subgoal,
        expanded,
        explored,
        elapsed: t0.elapsed(),
    };
    if searches.is_empty() {
        return Err(limit_error(Limit::Memory, 0, 0, 0));
    }
    // The first sub-goal (DNF order) that hit a limit decides the error: a tree found for
    // another one proves nothing about optimality while this one is unfinished.
    // (A search stops early only after another one hit a limit, so `Stopped` alone never
    // decides; it is matched for completeness.)
    let first_limit = searches
        .iter()
        .enumerate()
        .find_map(|(i, s)| match s.outcome {
            SearchOutcome::LimitReached(l) => Some((i, l)),
            _ => None,
        })
        .or_else(|| {
            searches
                .iter()
                .position(|s| matches!(s.outcome, SearchOutcome::Stopped))
                .map(|i| (i, Limit::Time))
        });
    // Trees kept by the last searches may have pushed the call over its memory bound.
    let first_limit = first_limit.or_else(|| {
        budget
            .over_memory()
            .then(|| (subgoals.len() - 1, Limit::Memory))
    });
    if let Some((i, limit)) = first_limit {
        let expanded = searches.iter().map(|s| s.expanded).sum();
        let explored = searches.iter().map(|s| s.explored).sum();
        return Err(limit_error(limit, i, expanded, explored));
    }
    let mut reports = Vec::with_capacity(subgoals.len());
    // (cost, tree) of each planned sub-goal, moved out of its search: one inline.
    let mut trees: smallvec::SmallVec<[(u64, Node); 1]> = smallvec::SmallVec::new();
    for (i, (g, s)) in subgoals.iter().zip(searches).enumerate() {
        let (status, cost, path) = match s.outcome {
            SearchOutcome::Found {
                cost, path, tree, ..
            } => {
                let status = if path.is_empty() {
                    SubgoalStatus::AlreadyTrue
                } else {
                    SubgoalStatus::Planned
                };
                trees.push((cost, tree));
                (status, Some(cost), path)
            }
            SearchOutcome::Unreachable => (SubgoalStatus::Unreachable, None, vec![]),
            SearchOutcome::CostTooLarge(a) => {
                let act = &sc.actions[a as usize];
                return Err(PlanError::CostTooLarge {
                    action: act.name.clone(),
                    cost: act.cost,
                });
            }
            SearchOutcome::CostOverflow => return Err(PlanError::CostOverflow { subgoal: i }),
            // Reported above.
            SearchOutcome::LimitReached(_) | SearchOutcome::Stopped => continue,
        };
        reports.push(SubgoalReport {
            index: i,
            goal: g.clone(),
            status,
            cost,
            path,
            expanded: s.expanded,
            explored: s.explored,
            peak_bytes: s.peak_bytes,
            time: s.time,
        });
    }
    if trees.is_empty() {
        return Err(PlanError::Unreachable { subgoals: reports });
    }
    trees.sort_by_key(|t| t.0); // stable: ties keep DNF order
    let cost = trees[0].0;
    let tree = if trees.len() == 1 {
        trees.pop().expect("one tree").1
    } else {
        Node::Fallback {
            children: trees.into_iter().map(|t| t.1).collect(),
            cost: Some(cost),
        }
    };
    Ok(PlanResult {
        tree,
        cost,
        expanded: reports.iter().map(|r| r.expanded).sum(),
        explored: reports.iter().map(|r| r.explored).sum(),
        subgoals: reports,
        time: t0.elapsed(),
    })
}

/// Plans many goals (each a list of sub-goals) from the context's start state, in parallel on
/// rayon's pool; results come back in input order.
pub fn plan_batch(
    sc: &Scenario,
    ctx: &PlanningContext,
    goals: &[Vec<Condition>],
    cfg: &PlannerConfig,
) -> Vec<Result<PlanResult, PlanError>> {
    goals
        .par_iter()
        .map(|g| plan_with_context(sc, ctx, g, cfg))
        .collect()
}
