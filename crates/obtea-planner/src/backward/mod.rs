//! The backward expansion over conditions, for one sub-goal.
//!
//! Conditions live in one flat arena of words (required-true bits, then required-false bits);
//! a hash table over arena slices (a scan of the arena while it holds few) finds a condition's
//! cheapest copy, and a dominance index (`dominance.rs`) finds an expanded condition that is a
//! subset of a new one without scanning them all. The hot loop allocates nothing per condition.
//! A search is set up and finished here (`search_with`); its loop is `expand.rs`, its tree
//! `assemble.rs`.
//!
//! Costs: every action the search may use costs at most `obtea_scenario::MAX_ACTION_COST`
//! (checked before the search starts), and every sum is saturating; a sum that reaches
//! `u64::MAX` ends the search with `CostOverflow` instead of comparing wrapped or clipped
//! values, so a costlier tree can never be picked as a cheaper one.

mod arena;
mod assemble;
mod dominance;
mod expand;
mod pool;

use self::arena::{Buffers, Nodes, ROOT};
use self::expand::Expansion;
use self::pool::Pooled;
use crate::budget::{Budget, Charge};
use crate::context::{PlanningContext, Projection, ProjectionRef};
use crate::forward::{forward_astar, ForwardSearch};
use crate::types::{Algorithm, Limit, PlannerConfig};
use obtea_bt::Node;
use obtea_scenario::{ActionId, Condition, GroundAction, Scenario};
use std::time::{Duration, Instant};

pub(crate) enum SearchOutcome {
    Found {
        cost: u64,
        path: Vec<ActionId>,
        tree: Node,
        /// Approximate bytes the tree holds.
        tree_bytes: usize,
    },
    Unreachable,
    LimitReached(Limit),
    /// Another search of the same call hit a limit first.
    Stopped,
    /// This scenario action costs more than `MAX_ACTION_COST`.
    CostTooLarge(ActionId),
    /// A path cost reached `u64::MAX`.
    CostOverflow,
}

pub(crate) struct SubgoalSearch {
    pub outcome: SearchOutcome,
    /// Conditions expanded (they are the tree's conditions).
    pub expanded: usize,
    /// Conditions generated (pushed to the queue).
    pub explored: usize,
    /// Approximate peak bytes held by the search.
    pub peak_bytes: usize,
    pub time: Duration,
}

/// The regression of `c` through `a`: `pre(a) ∪ (c \ effects(a))`, if `a` achieves part of `c`,
/// contradicts none of it, and the result is consistent.
pub fn regress(c: &Condition, a: &GroundAction) -> Option<Condition> {
    if !a.achieves_some(c) || a.clobbers(c) {
        return None;
    }
    let mut pos = c.pos.clone();
    a.add.remove_from(&mut pos);
    a.pre.pos.insert_into(&mut pos);
    let mut neg = c.neg.clone();
    a.del.remove_from(&mut neg);
    a.pre.neg.insert_into(&mut neg);
    if !pos.is_disjoint(&neg) {
        return None;
    }
    Some(Condition { pos, neg })
}

/// Runs the expansion for one sub-goal and builds its tree, within the call's `budget`; after
/// `forward_after` expansions (not for BT Expansion) the forward search finishes it.
pub(crate) fn search_subgoal(
    sc: &Scenario,
    ctx: &PlanningContext,
    goal: &Condition,
    cfg: &PlannerConfig,
    budget: &Budget,
    forward_after: usize,
) -> SubgoalSearch {
    search_with(sc, ctx, goal, cfg, budget, forward_after, true)
}

/// [`search_subgoal`]; `whole_ok`: the projection may be a whole tiny scenario's (see
/// `Projection::whole`), for a backward search that ends without the forward one. Set-up here;
/// the loop is [`Expansion::run`], the tree [`assemble::tree`].
pub(crate) fn search_with(
    sc: &Scenario,
    pc: &PlanningContext,
    goal: &Condition,
    cfg: &PlannerConfig,
    budget: &Budget,
    forward_after: usize,
    whole_ok: bool,
) -> SubgoalSearch {
    let t0 = Instant::now();
    let quick = |outcome| SubgoalSearch {
        outcome,
        expanded: 0,
        explored: 0,
        peak_bytes: 0,
        time: t0.elapsed(),
    };
    let astar = cfg.algorithm == Algorithm::ObteaAstar;
    // Forward from the start: the goal alone is expanded backward.
    let forward_first = cfg.algorithm == Algorithm::ObteaForward;
    let forward_after = if forward_first { 1 } else { forward_after };
    let proj = match projection(sc, pc, goal, cfg, budget, whole_ok && !forward_first) {
        Ok(p) => p,
        Err(outcome) => return quick(outcome),
    };
    let mut charge = Charge::new(budget);
    // A shared projection is charged by nobody: it outlives the call.
    let proj_bytes = proj.owned_bytes();
    charge.set(proj_bytes);
    let ctx: &Projection = &proj;
    let w = ctx.words;
    // Every buffer of the search, from the thread's spare kit.
    let mut kit = Pooled::<Buffers>::take();
    kit.nodes.reset(w);
    let goal_words = ctx
        .project(goal)
        .expect("the projection holds the goal's atoms");
    let done = |outcome, expanded: usize, nodes: &Nodes, extra: usize| SubgoalSearch {
        outcome,
        expanded,
        explored: nodes.len(),
        peak_bytes: nodes.bytes() + extra,
        time: t0.elapsed(),
    };
    kit.nodes.push(&goal_words, 0, ROOT, 0);
    // A goal no reachable state satisfies needs no search.
    if !ctx.pos_possible(&goal_words[..w]) || !goal.pos.is_disjoint(&goal.neg) {
        return done(SearchOutcome::Unreachable, 0, &kit.nodes, proj_bytes);
    }
    let expansion = Expansion {
        ctx,
        cfg,
        forward_after,
        proj_bytes,
    };
    let run = expansion.run(&mut kit, &mut charge);
    let Buffers {
        nodes,
        dom,
        table,
        queue,
        expanded,
        order,
        ..
    } = &mut *kit;
    let ended = match run.ended {
        Ended::Aborted(outcome) => {
            return done(outcome, expanded.len(), nodes, dom.bytes() + proj_bytes);
        }
        ended => ended,
    };
    let mut peak_bytes = run.peak.max(nodes.bytes() + dom.bytes() + proj_bytes);
    order.extend_from_slice(&expanded[1..]);
    let mut total_expanded = expanded.len();
    let mut forward_generated = 0;
    let (cost, path) = match ended {
        Ended::Aborted(_) => unreachable!("returned above"),
        Ended::Exhausted => {
            let mut s = done(
                SearchOutcome::Unreachable,
                expanded.len(),
                nodes,
                dom.bytes(),
            );
            s.peak_bytes = peak_bytes;
            return s;
        }
        Ended::Start(found) => assemble::path_from(nodes, ctx, found),
        Ended::Forward if ctx.whole => {
            // The forward search applies every action, so it runs on the goal's relevant
            // projection, as it always has: plan again on that one (its backward part is the
            // same up to here), charging the time spent so far.
            drop((kit, charge, proj));
            let mut s = search_with(sc, pc, goal, cfg, budget, forward_after, false);
            s.time = t0.elapsed();
            return s;
        }
        Ended::Forward => {
            let held = nodes.bytes() + dom.bytes() + proj_bytes;
            // Freed, not kept: the forward search may need the memory.
            drop((
                std::mem::take(dom),
                std::mem::take(table),
                std::mem::take(queue),
            ));
            let max_expanded = cfg.max_expanded.map(|m| m.saturating_sub(expanded.len()));
            let fw = forward_astar(ctx, &goal_words, max_expanded, &mut charge, held);
            total_expanded += fw.expanded;
            forward_generated = fw.generated;
            peak_bytes = peak_bytes.max(held + fw.peak_bytes);
            match finish_forward(fw.outcome, nodes, ctx, order) {
                Ok(found) => found,
                Err(outcome) => {
                    return SubgoalSearch {
                        outcome,
                        expanded: total_expanded,
                        explored: nodes.len() + forward_generated,
                        peak_bytes,
                        time: t0.elapsed(),
                    }
                }
            }
        }
    };
    // The tree lists conditions by cost-to-goal. Uniform-cost order already is that order;
    // A* expands by cost plus heuristic, and a forward plan's chain comes last, so sort
    // (stably: within each part a condition's parent precedes it).
    if astar || matches!(ended, Ended::Forward) {
        order.sort_by_key(|&e| nodes.cost[e as usize]);
    }
    let (tree, tree_bytes) =
        assemble::tree(nodes, ctx, &goal_words, order, cost, cfg.compaction_depth);
    SubgoalSearch {
        outcome: SearchOutcome::Found {
            cost,
            path,
            tree,
            tree_bytes,
        },
        expanded: total_expanded,
        explored: nodes.len() + forward_generated,
        peak_bytes,
        time: t0.elapsed(),
    }
}

/// The projection a search for `goal` runs on, unless the call is already over its budget or
/// an executable action costs too much.
fn projection<'a>(
    sc: &Scenario,
    pc: &'a PlanningContext,
    goal: &Condition,
    cfg: &PlannerConfig,
    budget: &Budget,
    whole_ok: bool,
) -> Result<ProjectionRef<'a>, SearchOutcome> {
    if budget.stopped() {
        return Err(SearchOutcome::Stopped);
    }
    if let Some(limit) = budget.exceeded() {
        budget.stop();
        return Err(SearchOutcome::LimitReached(limit));
    }
    // The projection keeps the h² analysis for the forward search too: the actions it proves
    // never executable are dropped, which makes LM-cut stronger and cheaper on large tasks
    // (depots p7: 18 177 expansions and 10.4 s against 19 077 and 14.2 s with h¹ alone, one
    // interleaved run); h_max is only for the backward A* variant.
    let astar = cfg.algorithm == Algorithm::ObteaAstar;
    let proj = pc
        .projection_for(sc, goal, astar, whole_ok, budget)
        .map_err(|limit| {
            budget.stop();
            SearchOutcome::LimitReached(limit)
        })?;
    match proj.too_costly {
        Some(a) => Err(SearchOutcome::CostTooLarge(a)),
        None => Ok(proj),
    }
}

/// The backward expansion kept is sound as it stands; what it lacks is a condition that holds
/// in the start state. The forward search's optimal plan supplies those: its regression chain
/// (`assemble::chain`) is appended to `order`. Gives the plan's cost and path.
fn finish_forward(
    outcome: ForwardSearch,
    nodes: &mut Nodes,
    ctx: &Projection,
    order: &mut Vec<u32>,
) -> Result<(u64, Vec<ActionId>), SearchOutcome> {
    match outcome {
        ForwardSearch::Found { cost, plan } => {
            order.extend(assemble::chain(nodes, ctx, &plan));
            let path = plan.iter().map(|&a| ctx.action_ids[a as usize]).collect();
            Ok((cost, path))
        }
        ForwardSearch::Unreachable => Err(SearchOutcome::Unreachable),
        ForwardSearch::LimitReached(l) => Err(SearchOutcome::LimitReached(l)),
        ForwardSearch::Stopped => Err(SearchOutcome::Stopped),
        ForwardSearch::Overflow => Err(SearchOutcome::CostOverflow),
    }
}

/// How a backward expansion ended.
pub(super) enum Ended {
    /// This expanded condition holds in the start state.
    Start(u32),
    /// Nothing is left to expand: the goal is unreachable.
    Exhausted,
    /// It grew past [`FORWARD_SWITCH`] expansions or [`FORWARD_SWITCH_WORK`]: the forward
    /// search finishes the job.
    Forward,
    /// A limit, another search's stop or a saturated cost ended it without a tree.
    Aborted(SearchOutcome),
}

/// Backward expansions (OBTEA and its A* variant) after which the forward A* search is run.
/// Every benchmark goal of the BTPG sets needs fewer (at most ~2 000), so their trees are the
/// plain backward ones; classical planning tasks, whose backward spaces are huge, switch.
pub(crate) const FORWARD_SWITCH: usize = 4096;

/// Backward effort (candidate actions tried plus dominance candidates visited) after which the
/// forward search is run, whatever the number of expansions: on classical tasks each expansion
/// costs far more than on household ones. The BTPG goals need at most ~1.5 million (measured on
/// VirtualHome); IPC tasks reach it after a few hundred to a few thousand expansions.
pub(crate) const FORWARD_SWITCH_WORK: u64 = 3_000_000;
