//! The behavior-tree node type (`Node`) and its structural figures (`NodeCounts`: size, depth).

use obtea_scenario::{ActionId, Literal};

/// A behavior-tree node. `cost` on composites is the cost-to-goal from a state where the node's
/// first condition holds (shown by renderers; not used when ticking).
#[derive(Clone, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Node {
    /// A conjunction of literals; the empty conjunction always succeeds.
    Condition(Vec<Literal>),
    Action(ActionId),
    Sequence {
        children: Vec<Node>,
        cost: Option<u64>,
    },
    Fallback {
        children: Vec<Node>,
        cost: Option<u64>,
    },
    Inverter(Box<Node>),
}

/// Size figures of a tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct NodeCounts {
    pub nodes: usize,
    pub conditions: usize,
    /// Literals over all condition nodes.
    pub literals: usize,
    pub actions: usize,
    pub depth: usize,
}

impl Node {
    pub fn sequence(children: Vec<Node>) -> Node {
        Node::Sequence {
            children,
            cost: None,
        }
    }
    pub fn fallback(children: Vec<Node>) -> Node {
        Node::Fallback {
            children,
            cost: None,
        }
    }

    pub fn children(&self) -> &[Node] {
        match self {
            Node::Sequence { children, .. } | Node::Fallback { children, .. } => children,
            Node::Inverter(c) => std::slice::from_ref(c),
            _ => &[],
        }
    }

    /// Pre-order traversal.
    pub fn walk<'a>(&'a self, f: &mut impl FnMut(&'a Node, usize)) {
        fn go<'a>(n: &'a Node, depth: usize, f: &mut impl FnMut(&'a Node, usize)) {
            f(n, depth);
            for c in n.children() {
                go(c, depth + 1, f);
            }
        }
        go(self, 0, f)
    }

    pub fn counts(&self) -> NodeCounts {
        let mut k = NodeCounts::default();
        self.walk(&mut |n, d| {
            k.nodes += 1;
            k.depth = k.depth.max(d + 1);
            match n {
                Node::Condition(l) => {
                    k.conditions += 1;
                    k.literals += l.len();
                }
                Node::Action(_) => k.actions += 1,
                _ => {}
            }
        });
        k
    }

    /// Every condition node's literals, in pre-order.
    pub fn conditions(&self) -> Vec<&[Literal]> {
        let mut v = Vec::new();
        self.walk(&mut |n, _| {
            if let Node::Condition(l) = n {
                v.push(l.as_slice());
            }
        });
        v
    }
}
