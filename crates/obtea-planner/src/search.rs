//! The backward expansion over conditions, for one sub-goal.

use crate::{compact, Algorithm, Limit, PlannerConfig};
use fixedbitset::FixedBitSet;
use obtea_bt::Node;
use obtea_scenario::{ActionId, Condition, GroundAction, Scenario, State};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::time::{Duration, Instant};

/// For each atom, the actions that add it and those that delete it: an expansion of `c` only
/// visits actions that achieve one of `c`'s literals.
pub struct ActionIndex {
    adders: Vec<Vec<ActionId>>,
    deleters: Vec<Vec<ActionId>>,
}

impl ActionIndex {
    pub fn new(sc: &Scenario) -> Self {
        let n = sc.n_atoms();
        let mut adders = vec![Vec::new(); n];
        let mut deleters = vec![Vec::new(); n];
        for (i, a) in sc.actions.iter().enumerate() {
            for p in a.add.ones() {
                adders[p].push(i as ActionId);
            }
            for p in a.del.ones() {
                deleters[p].push(i as ActionId);
            }
        }
        ActionIndex { adders, deleters }
    }
}

pub enum SearchOutcome {
    Found { cost: u64, path: Vec<ActionId>, tree: Node },
    Unreachable,
    LimitReached(Limit),
}

pub struct SubgoalSearch {
    pub outcome: SearchOutcome,
    pub expanded: usize,
    pub explored: usize,
    pub time: Duration,
}

struct SearchNode {
    cond: Condition,
    cost: u64,
    parent: u32,
    action: ActionId,
}

const ROOT: u32 = u32::MAX;

/// The regression of `c` through `a`: `pre(a) ∪ (c \ effects(a))`, if `a` achieves part of `c`,
/// contradicts none of it, and the result is consistent.
pub fn regress(c: &Condition, a: &GroundAction) -> Option<Condition> {
    let achieves = !a.add.is_disjoint(&c.pos) || !a.del.is_disjoint(&c.neg);
    if !achieves || !a.del.is_disjoint(&c.pos) || !a.add.is_disjoint(&c.neg) {
        return None;
    }
    let mut pos = c.pos.clone();
    pos.difference_with(&a.add);
    pos.union_with(&a.pre.pos);
    let mut neg = c.neg.clone();
    neg.difference_with(&a.del);
    neg.union_with(&a.pre.neg);
    if !pos.is_disjoint(&neg) {
        return None;
    }
    Some(Condition { pos, neg })
}

/// Runs the expansion for one sub-goal and builds its tree.
pub fn search_subgoal(
    sc: &Scenario,
    index: &ActionIndex,
    goal: &Condition,
    start: &State,
    cfg: &PlannerConfig,
    deadline: Option<Instant>,
) -> SubgoalSearch {
    let t0 = Instant::now();
    let mut nodes = vec![SearchNode { cond: goal.clone(), cost: 0, parent: ROOT, action: 0 }];
    let mut best: HashMap<Condition, u64> = HashMap::new();
    best.insert(goal.clone(), 0);
    // (priority, insertion order): ties pop first-in-first-out, so runs are deterministic.
    let mut queue: BinaryHeap<Reverse<(u64, u32)>> = BinaryHeap::new();
    queue.push(Reverse((0, 0)));
    let mut expanded: Vec<u32> = Vec::new();
    let mut expanded_conds: Vec<Condition> = Vec::new();
    let mut seen = FixedBitSet::with_capacity(sc.actions.len());
    let fifo = cfg.algorithm == Algorithm::BtExpansion;
    let found = 'search: loop {
        let Some(Reverse((_, id))) = queue.pop() else { break 'search None };
        let n = &nodes[id as usize];
        if !fifo && best.get(&n.cond).is_some_and(|&b| b < n.cost) {
            continue; // a cheaper copy was queued later
        }
        if expanded_conds.iter().any(|e| e.is_subset(&n.cond)) {
            continue; // every state it covers is covered earlier in the tree
        }
        expanded.push(id);
        expanded_conds.push(n.cond.clone());
        if n.cond.holds_in(start) {
            break 'search Some(id);
        }
        if cfg.max_expanded.is_some_and(|m| expanded.len() >= m) {
            return limit(Limit::Expanded, &expanded, &nodes, t0);
        }
        if expanded.len() % 64 == 0 && deadline.is_some_and(|d| Instant::now() >= d) {
            return limit(Limit::Time, &expanded, &nodes, t0);
        }
        // Actions that add a required atom or delete a forbidden one.
        seen.clear();
        let cond = n.cond.clone();
        let cost = n.cost;
        let candidates = cond
            .pos
            .ones()
            .flat_map(|p| index.adders[p].iter())
            .chain(cond.neg.ones().flat_map(|p| index.deleters[p].iter()));
        let mut fresh = Vec::new();
        for &a in candidates {
            if seen.put(a as usize) {
                continue;
            }
            let act = &sc.actions[a as usize];
            let Some(c2) = regress(&cond, act) else { continue };
            if expanded_conds.iter().any(|e| e.is_subset(&c2)) {
                continue;
            }
            let c2_cost = cost + act.cost;
            match best.get(&c2) {
                Some(&b) if fifo || b <= c2_cost => continue,
                _ => {}
            }
            best.insert(c2.clone(), c2_cost);
            fresh.push(SearchNode { cond: c2, cost: c2_cost, parent: id, action: a });
        }
        for f in fresh {
            let nid = nodes.len() as u32;
            let prio = if fifo { 0 } else { f.cost };
            nodes.push(f);
            queue.push(Reverse((prio, nid)));
        }
    };
    let explored = nodes.len();
    let Some(found) = found else {
        return SubgoalSearch { outcome: SearchOutcome::Unreachable, expanded: expanded.len(), explored, time: t0.elapsed() };
    };
    // The path from the start: the found condition's action leads to its parent, and so on.
    let mut path = Vec::new();
    let mut cur = found;
    while nodes[cur as usize].parent != ROOT {
        path.push(nodes[cur as usize].action);
        cur = nodes[cur as usize].parent;
    }
    let cost = path.iter().map(|&a| sc.actions[a as usize].cost).sum();
    let goal_node = Node::Condition(goal.literals());
    let tree = if expanded.len() == 1 {
        goal_node
    } else {
        let items: Vec<(Condition, Node, u64)> = expanded[1..]
            .iter()
            .map(|&e| {
                let n = &nodes[e as usize];
                (n.cond.clone(), Node::Action(n.action), n.cost)
            })
            .collect();
        let mut children = vec![goal_node];
        children.extend(compact(items, cfg.compaction_depth));
        Node::Fallback { children, cost: Some(cost) }
    };
    SubgoalSearch {
        outcome: SearchOutcome::Found { cost, path, tree },
        expanded: expanded.len(),
        explored,
        time: t0.elapsed(),
    }
}

fn limit(l: Limit, expanded: &[u32], nodes: &[SearchNode], t0: Instant) -> SubgoalSearch {
    SubgoalSearch { outcome: SearchOutcome::LimitReached(l), expanded: expanded.len(), explored: nodes.len(), time: t0.elapsed() }
}
