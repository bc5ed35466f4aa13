//! Exact optimal planning by uniform-cost (Dijkstra) forward search over ground states: the
//! reference the benchmarks check OBTEA's optimality against. Independent of the backward
//! expansion on purpose (it shares no code with `backward` or `forward`).
//!
//! When no precondition and no goal literal is negative (STRIPS with positive conditions, as
//! in the random problems), actions that cannot contribute to the goal are dropped first: an
//! action is relevant if it adds an atom of the goal or of a relevant action's precondition.
//! Dropping the others keeps an optimal plan (removing an action from a plan only leaves more
//! atoms true later, so the rest stays applicable and reaches the goal), and states are then
//! compared on relevant atoms only. With negative literals every action and atom is kept.
//!
//! Path costs add saturating: a goal state popped at `u64::MAX` may really cost more than any
//! `u64`, so the search then gives up rather than report a clipped optimum. Everything popped
//! before it has an exact cost, so an optimum below `u64::MAX` is always exact.

use fixedbitset::FixedBitSet;
use obtea_scenario::{ActionId, Condition, Scenario, State};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ForwardOutcome {
    /// The minimal cost of reaching any of the goals, and one plan with that cost.
    Optimal { cost: u64, plan: Vec<ActionId> },
    /// No state satisfying a goal is reachable.
    Unreachable,
    /// The expansion bound was hit, or path costs saturated: nothing is known.
    GaveUp,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct ForwardResult {
    pub outcome: ForwardOutcome,
    /// States expanded (popped and not stale).
    pub expanded: usize,
    /// States generated (pushed).
    pub generated: usize,
    pub relevant_actions: usize,
    pub relevant_atoms: usize,
}

impl ForwardResult {
    pub fn optimal_cost(&self) -> Option<u64> {
        match self.outcome {
            ForwardOutcome::Optimal { cost, .. } => Some(cost),
            _ => None,
        }
    }
}

struct DenseAction {
    id: ActionId,
    cost: u64,
    pre_pos: Vec<u32>,
    pre_neg: Vec<u32>,
    add: Vec<u32>,
    del: Vec<u32>,
}

struct DenseGoal {
    pos: Vec<u32>,
    neg: Vec<u32>,
}

fn holds(s: &FixedBitSet, pos: &[u32], neg: &[u32]) -> bool {
    pos.iter().all(|&p| s.contains(p as usize)) && neg.iter().all(|&p| !s.contains(p as usize))
}

/// The relevant atoms and actions (all of them unless `positive`: see the module docs).
fn relevant_part(sc: &Scenario, goals: &[Condition], positive: bool) -> (FixedBitSet, Vec<usize>) {
    let n = sc.n_atoms();
    if positive {
        let mut adders: Vec<Vec<u32>> = vec![Vec::new(); n];
        for (i, a) in sc.actions.iter().enumerate() {
            for p in a.add.ones() {
                adders[p].push(i as u32);
            }
        }
        let mut rel = FixedBitSet::with_capacity(n);
        let mut work: Vec<usize> = Vec::new();
        for g in goals {
            for p in g.pos.ones() {
                if !rel.put(p) {
                    work.push(p);
                }
            }
        }
        let mut act_rel = FixedBitSet::with_capacity(sc.actions.len());
        while let Some(p) = work.pop() {
            for &a in &adders[p] {
                if act_rel.put(a as usize) {
                    continue;
                }
                for q in sc.actions[a as usize].pre.pos.ones() {
                    if !rel.put(q) {
                        work.push(q);
                    }
                }
            }
        }
        (rel, act_rel.ones().collect())
    } else {
        let mut all = FixedBitSet::with_capacity(n);
        all.insert_range(..);
        (all, (0..sc.actions.len()).collect())
    }
}

/// Minimal-cost plan from `start` to a state where one of `goals` holds, expanding at most
/// `max_expanded` states.
pub fn optimal_forward(
    sc: &Scenario,
    goals: &[Condition],
    start: &State,
    max_expanded: usize,
) -> ForwardResult {
    let n = sc.n_atoms();
    let positive =
        goals.iter().all(|g| g.neg.is_clear()) && sc.actions.iter().all(|a| a.pre.neg.is_clear());
    let (relevant, rel_actions) = relevant_part(sc, goals, positive);
    let mut dense_of = vec![u32::MAX; n];
    let mut m = 0u32;
    for p in relevant.ones() {
        dense_of[p] = m;
        m += 1;
    }
    let map = |b: &obtea_scenario::AtomSet| -> Vec<u32> {
        b.ones()
            .filter(|&p| dense_of[p] != u32::MAX)
            .map(|p| dense_of[p])
            .collect()
    };
    let actions: Vec<DenseAction> = rel_actions
        .iter()
        .map(|&i| {
            let a = &sc.actions[i];
            DenseAction {
                id: i as ActionId,
                cost: a.cost,
                pre_pos: map(&a.pre.pos),
                pre_neg: map(&a.pre.neg),
                add: map(&a.add),
                del: map(&a.del),
            }
        })
        .collect();
    let dgoals: Vec<DenseGoal> = goals
        .iter()
        .map(|g| DenseGoal {
            pos: map(&obtea_scenario::AtomSet::from_bitset(&g.pos)),
            neg: map(&obtea_scenario::AtomSet::from_bitset(&g.neg)),
        })
        .collect();
    let mut s0 = FixedBitSet::with_capacity(m as usize);
    for p in start.0.ones() {
        if p < n && dense_of[p] != u32::MAX {
            s0.insert(dense_of[p] as usize);
        }
    }
    // Dijkstra.
    struct Node {
        state: FixedBitSet,
        parent: u32,
        action: ActionId,
    }
    let mut nodes = vec![Node {
        state: s0.clone(),
        parent: u32::MAX,
        action: 0,
    }];
    let mut best: HashMap<FixedBitSet, u64> = HashMap::new();
    best.insert(s0, 0);
    let mut queue: BinaryHeap<Reverse<(u64, u32)>> = BinaryHeap::new();
    queue.push(Reverse((0, 0)));
    let mut expanded = 0usize;
    let result = |outcome, expanded, generated| ForwardResult {
        outcome,
        expanded,
        generated,
        relevant_actions: actions.len(),
        relevant_atoms: m as usize,
    };
    while let Some(Reverse((cost, id))) = queue.pop() {
        let node = &nodes[id as usize];
        if best.get(&node.state).is_some_and(|&b| b < cost) {
            continue;
        }
        if cost == u64::MAX {
            let generated = nodes.len();
            return result(ForwardOutcome::GaveUp, expanded, generated);
        }
        if dgoals.iter().any(|g| holds(&node.state, &g.pos, &g.neg)) {
            let mut plan = Vec::new();
            let mut cur = id;
            while nodes[cur as usize].parent != u32::MAX {
                plan.push(nodes[cur as usize].action);
                cur = nodes[cur as usize].parent;
            }
            plan.reverse();
            let generated = nodes.len();
            return result(ForwardOutcome::Optimal { cost, plan }, expanded, generated);
        }
        expanded += 1;
        if expanded > max_expanded {
            let generated = nodes.len();
            return result(ForwardOutcome::GaveUp, expanded, generated);
        }
        let state = node.state.clone();
        for a in &actions {
            if !holds(&state, &a.pre_pos, &a.pre_neg) {
                continue;
            }
            let mut s2 = state.clone();
            for &p in &a.del {
                s2.set(p as usize, false);
            }
            for &p in &a.add {
                s2.insert(p as usize);
            }
            let c2 = cost.saturating_add(a.cost);
            match best.get(&s2) {
                Some(&b) if b <= c2 => continue,
                _ => {}
            }
            best.insert(s2.clone(), c2);
            let nid = nodes.len() as u32;
            nodes.push(Node {
                state: s2,
                parent: id,
                action: a.id,
            });
            queue.push(Reverse((c2, nid)));
        }
    }
    let generated = nodes.len();
    result(ForwardOutcome::Unreachable, expanded, generated)
}

#[cfg(test)]
mod tests {
    use super::*;
    use obtea_scenario::ScenarioBuilder;

    fn toy() -> Scenario {
        let mut b = ScenarioBuilder::new("toy");
        b.add_type("T", &["x"]);
        b.add_predicate("A", &["T"])
            .add_predicate("B", &["T"])
            .add_predicate("G", &["T"])
            .add_predicate("N", &["T"]);
        b.add_action("Direct(x)", &[], &["G(x)"], &[], 10);
        b.add_action("StepA(x)", &[], &["A(x)"], &[], 2);
        b.add_action("StepB(x)", &["A(x)"], &["B(x)"], &[], 2);
        b.add_action("Finish(x)", &["B(x)"], &["G(x)"], &[], 3);
        b.add_action("Noise(x)", &[], &["N(x)"], &[], 1);
        b.finish().unwrap()
    }

    #[test]
    fn finds_the_cheaper_longer_plan_and_prunes_irrelevant_actions() {
        let sc = toy();
        let g = sc.parse_goal("G(x)").unwrap().subgoals(sc.n_atoms());
        let r = optimal_forward(&sc, &g, &sc.initial_state, 1000);
        let ForwardOutcome::Optimal { cost, plan } = &r.outcome else {
            panic!("{:?}", r.outcome)
        };
        assert_eq!(*cost, 7);
        let names: Vec<&str> = plan
            .iter()
            .map(|&a| sc.actions[a as usize].name.as_str())
            .collect();
        assert_eq!(names, ["StepA(x)", "StepB(x)", "Finish(x)"]);
        assert_eq!(r.relevant_actions, 4, "Noise adds nothing the goal needs");
    }

    #[test]
    fn unreachable_and_bounded() {
        let sc = toy();
        let g = sc
            .parse_goal("G(x) & ~A(x) & B(x)")
            .unwrap()
            .subgoals(sc.n_atoms());
        // B needs A and nothing deletes A: unreachable (negative literal: no pruning).
        assert_eq!(
            optimal_forward(&sc, &g, &sc.initial_state, 1000).outcome,
            ForwardOutcome::Unreachable
        );
        let g = sc.parse_goal("G(x)").unwrap().subgoals(sc.n_atoms());
        assert_eq!(
            optimal_forward(&sc, &g, &sc.initial_state, 0).outcome,
            ForwardOutcome::GaveUp
        );
    }
}
