//! The backward expansion over conditions, for one sub-goal.
//!
//! Conditions live in one flat arena of words (required-true bits, then required-false bits);
//! a hash table over arena slices (a scan of the arena while it holds few) finds a condition's
//! cheapest copy, and a dominance index (`dominance.rs`) finds an expanded condition that is a
//! subset of a new one without scanning them all. The hot loop allocates nothing per condition.
//!
//! Costs: every action the search may use costs at most `obtea_scenario::MAX_ACTION_COST`
//! (checked before the search starts), and every sum is saturating; a sum that reaches
//! `u64::MAX` ends the search with `CostOverflow` instead of comparing wrapped or clipped
//! values, so a costlier tree can never be picked as a cheaper one.

use crate::arena::{
    copy_words, holds, same, Buffers, Nodes, Possible, INITIAL_NODES, ROOT, SCAN_NODES,
};
use crate::astar::{forward_astar, ForwardSearch};
use crate::bits::{for_ones, words_of};
use crate::budget::{Budget, Charge};
use crate::compact::{compact_into, Conjunction, Packed};
use crate::context::{PlanningContext, Projection};
use crate::hashing::hash_words;
use crate::pool::Pooled;
use crate::{Algorithm, Limit, PlannerConfig};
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
/// `Projection::whole`), for a backward search that ends without the forward one.
pub(crate) fn search_with(
    sc: &Scenario,
    ctx: &PlanningContext,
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
    if budget.stopped() {
        return quick(SearchOutcome::Stopped);
    }
    if let Some(limit) = budget.exceeded() {
        budget.stop();
        return quick(SearchOutcome::LimitReached(limit));
    }
    let mut charge = Charge::new(budget);
    let astar = cfg.algorithm == Algorithm::ObteaAstar;
    // Forward from the start: the goal alone is expanded backward.
    let forward_first = cfg.algorithm == Algorithm::ObteaForward;
    let forward_after = if forward_first { 1 } else { forward_after };
    // The projection keeps the h² analysis for it too: the actions it proves never executable are dropped,
    // which makes LM-cut stronger and cheaper on large tasks (depots p7: 18 177 expansions and
    // 10.4 s against 19 077 and 14.2 s with h¹ alone, one interleaved run); h_max is only for
    // the backward A* variant.
    let proj = match ctx.projection_for(sc, goal, astar, whole_ok && !forward_first, budget) {
        Ok(p) => p,
        Err(limit) => {
            budget.stop();
            return quick(SearchOutcome::LimitReached(limit));
        }
    };
    if let Some(a) = proj.too_costly {
        return quick(SearchOutcome::CostTooLarge(a));
    }
    // A shared projection is charged by nobody: it outlives the call.
    let proj_bytes = proj.owned_bytes();
    charge.set(proj_bytes);
    let pc = ctx;
    let ctx: &Projection = &proj;
    let m = ctx.atoms.len();
    let w = ctx.words;
    let stride = 2 * w;
    // Every buffer of the search, from the thread's spare kit.
    let mut kit = Pooled::<Buffers>::take();
    let Buffers {
        nodes,
        dom,
        table,
        queue,
        expanded,
        seen,
        candidates,
        scratch,
        current,
        order,
    } = &mut *kit;
    nodes.reset(w);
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
    nodes.push(&goal_words, 0, ROOT, 0);
    // A goal no reachable state satisfies needs no search.
    if !ctx.pos_possible(&goal_words[..w]) || !goal.pos.is_disjoint(&goal.neg) {
        return done(SearchOutcome::Unreachable, 0, nodes, proj_bytes);
    }
    let fifo = cfg.algorithm == Algorithm::BtExpansion;
    // The cheapest known copy of each condition is its latest node (a copy is only added when
    // cheaper). Up to `SCAN_NODES` nodes a scan of the arena finds it; past that, a hash table.
    let mut scanning = true;
    // (priority, insertion order): ties pop first-in-first-out, so runs are deterministic.
    queue.reserve(INITIAL_NODES);
    queue.push((if astar { ctx.h(&goal_words[..w]) } else { 0 }, 0));
    expanded.reserve(INITIAL_NODES);
    dom.reset(m, w);
    seen.clear();
    seen.resize(ctx.actions.len(), 0);
    let mut stamp = 0u32;
    scratch.clear();
    scratch.resize(stride, 0);
    let possible = Possible::of(ctx);
    let mut few = [0u32; 64];
    let mut peak = 0usize;
    // Candidate actions tried plus dominance candidates visited: the backward search's effort.
    let mut work = 0u64;
    let ended = 'search: loop {
        let Some((_, id)) = queue.pop() else {
            break 'search Ended::Exhausted;
        };
        let cost = nodes.cost[id as usize];
        if !fifo {
            let best = if scanning {
                nodes
                    .latest(nodes.cond(id))
                    .expect("a queued condition is its own copy")
            } else {
                let h = hash_words(nodes.cond(id));
                *table
                    .find(h, |&j| j == id || same(nodes.cond(j), nodes.cond(id)))
                    .expect("queued conditions are in the table")
            };
            if best != id {
                continue; // a cheaper copy was queued later
            }
        }
        // Every state it covers is covered earlier in the tree (at no higher cost).
        if dom.dominated(
            nodes.cond(id),
            &nodes.conds,
            &nodes.cost,
            if fifo { u64::MAX } else { cost },
            &mut work,
        ) {
            continue;
        }
        expanded.push(id);
        // A copy, since `nodes` grows below; the buffer is reused, so no allocation here.
        current.clear();
        copy_words(current, nodes.cond(id));
        let cond = current.as_slice();
        dom.insert(id, cond, cost);
        if holds(cond, &ctx.start, w) {
            break 'search Ended::Start(id);
        }
        if !fifo && (expanded.len() >= forward_after || work >= FORWARD_SWITCH_WORK) {
            break 'search Ended::Forward;
        }
        if cfg.max_expanded.is_some_and(|m| expanded.len() >= m) {
            return done(
                SearchOutcome::LimitReached(Limit::Expanded),
                expanded.len(),
                nodes,
                dom.bytes() + proj_bytes,
            );
        }
        if expanded.len() % 64 == 1 {
            let bytes = nodes.bytes()
                + dom.bytes()
                + table.capacity() * 4
                + queue.capacity() * 16
                + proj_bytes;
            peak = peak.max(bytes);
            charge.set(bytes);
            let outcome = if budget.stopped() {
                Some(SearchOutcome::Stopped)
            } else {
                budget.exceeded().map(|limit| {
                    budget.stop();
                    SearchOutcome::LimitReached(limit)
                })
            };
            if let Some(outcome) = outcome {
                return done(outcome, expanded.len(), nodes, dom.bytes() + proj_bytes);
            }
        }
        stamp += 1;
        let (pos, neg) = cond.split_at(w);
        // Actions that add a required atom or delete a forbidden one, each once, in the order
        // first met (atoms true ascending, then atoms false); every one met counts as work.
        // With one word of actions per atom (≤ 64 actions) the list is built on the stack.
        let list: &[u32] = match (ctx.adders.masks(), ctx.deleters.masks()) {
            (Some(adds), Some(dels)) => {
                let (mut met, mut len) = (0u64, 0usize); // the actions already met
                for (bits, masks) in [(pos, adds), (neg, dels)] {
                    for_ones(bits, |p| {
                        let m = masks[p];
                        work += u64::from(m.count_ones());
                        let mut new = m & !met;
                        met |= new;
                        while new != 0 {
                            few[len & 63] = new.trailing_zeros();
                            len += 1;
                            new &= new - 1;
                        }
                    });
                }
                &few[..len]
            }
            _ => {
                candidates.clear();
                for (bits, by) in [(pos, &ctx.adders), (neg, &ctx.deleters)] {
                    for_ones(bits, |p| {
                        let list = by.list(p);
                        work += list.len() as u64;
                        for &a in list {
                            if seen[a as usize] != stamp {
                                seen[a as usize] = stamp;
                                candidates.push(a);
                            }
                        }
                    });
                }
                candidates
            }
        };
        for &a in list {
            let act = &ctx.actions[a as usize];
            // Each set looked up once (a small vector checks where it lives on every index).
            let (add, del) = (act.add.as_slice(), act.del.as_slice());
            let (pre_pos, pre_neg) = (act.pre_pos.as_slice(), act.pre_neg.as_slice());
            let bad = if let (&[p], &[n]) = (pos, neg) {
                // One word: the same tests on scalars.
                if del[0] & p != 0 || add[0] & n != 0 {
                    continue;
                }
                let p2 = (p & !add[0]) | pre_pos[0];
                let n2 = (n & !del[0]) | pre_neg[0];
                scratch[0] = p2;
                scratch[1] = n2;
                p2 & n2 != 0
            } else {
                // Contradicts none of c: deletes no required atom, adds no forbidden one.
                if (0..w).any(|k| del[k] & pos[k] != 0 || add[k] & neg[k] != 0) {
                    continue;
                }
                // c' = pre(a) ∪ (c \ effects(a)), consistent.
                let mut bad = false;
                for k in 0..w {
                    let p2 = (pos[k] & !add[k]) | pre_pos[k];
                    let n2 = (neg[k] & !del[k]) | pre_neg[k];
                    bad |= p2 & n2 != 0;
                    scratch[k] = p2;
                    scratch[w + k] = n2;
                }
                bad
            };
            if bad || !possible.test(&scratch[..w]) {
                continue;
            }
            let c2_cost = cost.saturating_add(act.cost);
            if c2_cost == u64::MAX {
                return done(
                    SearchOutcome::CostOverflow,
                    expanded.len(),
                    nodes,
                    dom.bytes() + proj_bytes,
                );
            }
            if dom.dominated(
                scratch,
                &nodes.conds,
                &nodes.cost,
                if fifo { u64::MAX } else { c2_cost },
                &mut work,
            ) {
                continue;
            }
            let h2 = if scanning { 0 } else { hash_words(scratch) };
            let existing = if scanning {
                nodes.latest(scratch)
            } else {
                table
                    .find(h2, |&j| same(nodes.cond(j), &scratch[..]))
                    .copied()
            };
            if let Some(j) = existing {
                if fifo || nodes.cost[j as usize] <= c2_cost {
                    continue;
                }
            }
            let nid = nodes.push(scratch, c2_cost, id, a);
            if scanning {
                if nodes.len() > SCAN_NODES {
                    // Too many to scan: index every node, each condition by its latest copy.
                    scanning = false;
                    table.reserve(2 * nodes.len(), |&i| hash_words(nodes.cond(i)));
                    for i in 0..nodes.len() as u32 {
                        let h = hash_words(nodes.cond(i));
                        match table.find_mut(h, |&k| same(nodes.cond(k), nodes.cond(i))) {
                            Some(slot) => *slot = i,
                            None => {
                                table.insert_unique(h, i, |&k| hash_words(nodes.cond(k)));
                            }
                        }
                    }
                }
            } else {
                match existing {
                    Some(j) => {
                        let slot = table.find_mut(h2, |&k| k == j).expect("found above");
                        *slot = nid;
                    }
                    None => {
                        table.insert_unique(h2, nid, |&i| hash_words(nodes.cond(i)));
                    }
                }
            }
            let prio = if fifo {
                0
            } else if astar {
                c2_cost.saturating_add(ctx.h(&scratch[..w]))
            } else {
                c2_cost
            };
            queue.push((prio, nid));
        }
    };
    let mut peak_bytes = peak.max(nodes.bytes() + dom.bytes() + proj_bytes);
    order.extend_from_slice(&expanded[1..]);
    let mut total_expanded = expanded.len();
    let mut forward_generated = 0;
    let (cost, path) = match ended {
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
        Ended::Start(found) => {
            // The path from the start: the found condition's action leads to its parent, and so on.
            let mut path = Vec::with_capacity(8);
            let mut cur = found;
            while nodes.parent[cur as usize] != ROOT {
                path.push(ctx.action_ids[nodes.action[cur as usize] as usize]);
                cur = nodes.parent[cur as usize];
            }
            // The found condition's cost is that path's cost (no saturation: checked above).
            (nodes.cost[found as usize], path)
        }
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
            // The backward expansion kept is sound as it stands; what it lacks is a condition
            // that holds in the start state. The forward search gives the optimal plan, whose
            // regression supplies those conditions (see `chain`).
            let held = nodes.bytes() + dom.bytes() + proj_bytes;
            // Freed, not kept: the forward search may need the memory.
            drop((
                std::mem::take(dom),
                std::mem::take(table),
                std::mem::take(queue),
            ));
            let fw = forward_astar(
                ctx,
                &goal_words,
                cfg.max_expanded.map(|m| m.saturating_sub(expanded.len())),
                budget,
                &mut charge,
                held,
            );
            total_expanded += fw.expanded;
            forward_generated = fw.generated;
            peak_bytes = peak_bytes.max(held + fw.peak_bytes);
            let outcome = match fw.outcome {
                ForwardSearch::Found { cost, plan } => {
                    order.extend(chain(nodes, ctx, &plan));
                    let path = plan.iter().map(|&a| ctx.action_ids[a as usize]).collect();
                    Ok((cost, path))
                }
                ForwardSearch::Unreachable => Err(SearchOutcome::Unreachable),
                ForwardSearch::LimitReached(l) => Err(SearchOutcome::LimitReached(l)),
                ForwardSearch::Stopped => Err(SearchOutcome::Stopped),
                ForwardSearch::Overflow => Err(SearchOutcome::CostOverflow),
            };
            match outcome {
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
    // The goal's literals from its packed form: `Condition::literals`' order without a sort.
    let goal_packed = Packed {
        words: words_of(&goal_words),
        atoms: &ctx.atoms,
    };
    let goal_node = Node::Condition(goal_packed.literals());
    let literal_bytes = std::mem::size_of::<obtea_scenario::Literal>();
    // The goal's literals, counted on its packed words (every one is in the projection).
    let goal_len: u32 = goal_words.iter().map(|x| x.count_ones()).sum();
    let mut tree_bytes = TREE_NODE_BYTES + goal_len as usize * literal_bytes;
    let tree = if order.is_empty() {
        goal_node
    } else {
        // Compacted in packed form: literals are made once per tree node, not per merge.
        let items = order.iter().map(|&e| {
            let c = Packed {
                words: words_of(nodes.cond(e)),
                atoms: &ctx.atoms,
            };
            let len: u32 = c.words.iter().map(|x| x.count_ones()).sum();
            tree_bytes += 3 * TREE_NODE_BYTES + len as usize * literal_bytes;
            (
                c,
                Node::Action(ctx.action_ids[nodes.action[e as usize] as usize]),
                nodes.cost[e as usize],
            )
        });
        let mut children = Vec::with_capacity(order.len() + 1);
        children.push(goal_node);
        compact_into(items, cfg.compaction_depth, &mut children);
        Node::Fallback {
            children,
            cost: Some(cost),
        }
    };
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

/// How a backward expansion ended.
enum Ended {
    /// This expanded condition holds in the start state.
    Start(u32),
    /// Nothing is left to expand: the goal is unreachable.
    Exhausted,
    /// It grew past [`FORWARD_SWITCH`] expansions or [`FORWARD_SWITCH_WORK`]: the forward
    /// search finishes the job.
    Forward,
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

/// The regression chain of an optimal forward `plan` from the goal (node 0): for the plan's
/// last action `a_k` the condition `regress(goal, a_k)`, then `regress(that, a_{k-1})` and so
/// on back to the start, each labelled with the cost of the plan's suffix from it and pushed
/// with the later condition as its parent. Returns their node ids, goal side first.
///
/// Each condition holds in the state the plan reaches just before its action (by induction
/// from the goal: the action clashes with nothing the later condition needs, since that one
/// holds right after it), so the first holds in the start state, and executing a condition's
/// action where it holds makes its parent hold: the chain satisfies the tree's invariants and
/// its start condition carries the optimal cost.
fn chain(nodes: &mut Nodes, ctx: &Projection, plan: &[u32]) -> Vec<u32> {
    let w = nodes.w;
    let mut ids = Vec::with_capacity(plan.len());
    let mut cond = nodes.cond(0).to_vec();
    let mut parent = 0u32;
    let mut label = 0u64;
    for &a in plan.iter().rev() {
        let act = &ctx.actions[a as usize];
        for k in 0..w {
            cond[k] = (cond[k] & !act.add[k]) | act.pre_pos[k];
            cond[w + k] = (cond[w + k] & !act.del[k]) | act.pre_neg[k];
        }
        // The forward search checked that no suffix sum saturates.
        label = label.saturating_add(act.cost);
        parent = nodes.push(&cond, label, parent, a);
        ids.push(parent);
    }
    ids
}

/// Approximate bytes of one tree node besides its literals (enum, vector header, cost).
const TREE_NODE_BYTES: usize = 64;
