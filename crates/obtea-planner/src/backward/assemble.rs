//! The tree of a finished backward search: the path from the start, the regression chain of a
//! forward plan, and the Fallback over the expanded conditions in cost-to-goal order.

use super::arena::{Nodes, ROOT};
use crate::bits::words_of;
use crate::compact::{compact_into, Conjunction, Packed};
use crate::context::Projection;
use obtea_bt::Node;
use obtea_scenario::ActionId;

/// Approximate bytes of one tree node besides its literals (enum, vector header, cost).
const TREE_NODE_BYTES: usize = 64;

/// The cost of condition `found` and the path from the start it stands for: its action leads
/// to its parent, and so on up to the goal.
pub(super) fn path_from(nodes: &Nodes, ctx: &Projection, found: u32) -> (u64, Vec<ActionId>) {
    let mut path = Vec::with_capacity(8);
    let mut cur = found;
    while nodes.parent[cur as usize] != ROOT {
        path.push(ctx.action_ids[nodes.action[cur as usize] as usize]);
        cur = nodes.parent[cur as usize];
    }
    // The found condition's cost is that path's cost (no saturation: checked by the loop).
    (nodes.cost[found as usize], path)
}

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
pub(super) fn chain(nodes: &mut Nodes, ctx: &Projection, plan: &[u32]) -> Vec<u32> {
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

/// `Fallback(goal, Sequence(c, a)…)` over the conditions `order` (node ids, in tree order),
/// compacted to `compaction_depth`, and its approximate bytes. `cost` labels the Fallback.
pub(super) fn tree(
    nodes: &Nodes,
    ctx: &Projection,
    goal_words: &[u64],
    order: &[u32],
    cost: u64,
    compaction_depth: usize,
) -> (Node, usize) {
    // The goal's literals from its packed form: `Condition::literals`' order without a sort.
    let goal_packed = Packed {
        words: words_of(goal_words),
        atoms: &ctx.atoms,
    };
    let goal_node = Node::Condition(goal_packed.literals());
    let literal_bytes = std::mem::size_of::<obtea_scenario::Literal>();
    // The goal's literals, counted on its packed words (every one is in the projection).
    let goal_len: u32 = goal_words.iter().map(|x| x.count_ones()).sum();
    let mut tree_bytes = TREE_NODE_BYTES + goal_len as usize * literal_bytes;
    if order.is_empty() {
        return (goal_node, tree_bytes);
    }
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
    compact_into(items, compaction_depth, &mut children);
    let tree = Node::Fallback {
        children,
        cost: Some(cost),
    };
    (tree, tree_bytes)
}
