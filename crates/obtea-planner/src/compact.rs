//! Compaction: adjacent sequences `Sequence(c1, b1)`, `Sequence(c2, b2)` that share literals
//! `i = c1 ∩ c2` become `Sequence(i, Fallback(Sequence(c1 \ i, b1), Sequence(c2 \ i, b2)))`.
//! Both tick identically — the shared literals are checked once instead of twice — so the
//! number of literals evaluated falls while actions, costs and reactivity stay the same. A
//! merged group keeps merging with the next sequence, up to `max_depth` merges (the bound of
//! the authors' code; 0 disables compaction).

use obtea_bt::Node;
use obtea_scenario::Condition;

/// Turns `(condition, body, cost-to-goal)` items, in tree order, into Fallback children.
pub fn compact(items: Vec<(Condition, Node, u64)>, max_depth: usize) -> Vec<Node> {
    // (shared condition, body, cost of the group's first item, merges so far)
    let mut stack: Vec<(Condition, Node, u64, usize)> = Vec::new();
    for (c2, b2, cost2) in items {
        if let Some((c1, _, _, depth)) = stack.last() {
            if *depth < max_depth {
                let mut pos = c1.pos.clone();
                pos.intersect_with(&c2.pos);
                let mut neg = c1.neg.clone();
                neg.intersect_with(&c2.neg);
                let inter = Condition { pos, neg };
                if !inter.is_empty() {
                    let (c1, b1, cost1, depth) = stack.pop().expect("checked");
                    let s1 = guarded(minus(&c1, &inter), b1, cost1);
                    let s2 = guarded(minus(&c2, &inter), b2, cost2);
                    // Fallback(Fallback(x, y), z) ticks as Fallback(x, y, z): keep the tree flat.
                    let children = match s1 {
                        Node::Fallback {
                            mut children,
                            cost: None,
                        } => {
                            children.push(s2);
                            children
                        }
                        s1 => vec![s1, s2],
                    };
                    let body = Node::Fallback {
                        children,
                        cost: None,
                    };
                    stack.push((inter, body, cost1, depth + 1));
                    continue;
                }
            }
        }
        stack.push((c2, b2, cost2, 0));
    }
    stack
        .into_iter()
        .map(|(c, b, cost, _)| guarded(c, b, cost))
        .collect()
}

fn minus(c: &Condition, i: &Condition) -> Condition {
    let mut r = c.clone();
    r.pos.difference_with(&i.pos);
    r.neg.difference_with(&i.neg);
    r
}

/// `Sequence(c, body)`, or `body` alone when `c` is empty (it always holds).
fn guarded(c: Condition, body: Node, cost: u64) -> Node {
    if c.is_empty() {
        body
    } else {
        Node::Sequence {
            children: vec![Node::Condition(c.literals()), body],
            cost: Some(cost),
        }
    }
}
