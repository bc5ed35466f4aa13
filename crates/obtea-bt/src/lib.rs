//! Behavior trees over a scenario's literals and ground actions, and the tick engine that runs
//! them — against the symbolic world of a scenario, or against a robot's own callbacks.
//!
//! Node semantics are the classic ones (Colledanchise & Ögren): a Sequence ticks its children in
//! order and returns the first non-Success; a Fallback returns the first non-Failure; both
//! restart from the first child on every tick (reactive, no memory), which is what OBTEA's
//! correctness argument assumes. A Condition is a conjunction of literals, evaluated in order
//! and stopping at the first false one. Counters: literals evaluated (short-circuit), and the
//! paper's measure (all literals of every condition node ticked).

mod node;
mod render;
mod sim;

pub use node::{Node, NodeCounts};
pub use render::to_text;
pub use sim::{simulate, SimOutcome, SimulationResult, SymbolicWorld};

use obtea_scenario::{ActionId, Literal};

/// What a tick returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Status {
    Success,
    Failure,
    Running,
}

/// What the tree is ticked against: condition checks and action execution. A real robot
/// implements this with its perception and skills; `SymbolicWorld` applies the scenario's
/// effects.
pub trait World {
    /// Whether `literal` holds now.
    fn check(&mut self, literal: Literal) -> bool;
    /// Starts or continues `action`; `Running` while it executes, `Success` when done.
    fn act(&mut self, action: ActionId) -> Status;
}

/// Counters of one or more ticks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct TickCounters {
    /// Ticks of the root.
    pub ticks: u64,
    /// Literals evaluated, stopping at a condition's first false literal, summed over all
    /// ticks (what a BT.CPP export of the tree, one node per literal, ticks).
    pub condition_ticks: u64,
    /// Every literal of every condition node ticked, false or not, summed over all ticks: the
    /// authors' measure (`cond += len(content)`), which compaction can never increase.
    pub paper_condition_ticks: u64,
    /// Condition nodes ticked.
    pub condition_node_ticks: u64,
    /// Action nodes ticked.
    pub action_ticks: u64,
}

/// Ticks the tree once from the root.
pub fn tick(root: &Node, world: &mut impl World, counters: &mut TickCounters) -> Status {
    counters.ticks += 1;
    tick_node(root, world, counters)
}

fn tick_node(node: &Node, world: &mut impl World, c: &mut TickCounters) -> Status {
    match node {
        Node::Condition(lits) => {
            c.condition_node_ticks += 1;
            c.paper_condition_ticks += lits.len() as u64;
            for &l in lits {
                c.condition_ticks += 1;
                if !world.check(l) {
                    return Status::Failure;
                }
            }
            Status::Success
        }
        Node::Action(a) => {
            c.action_ticks += 1;
            world.act(*a)
        }
        Node::Sequence { children, .. } => {
            for ch in children {
                match tick_node(ch, world, c) {
                    Status::Success => continue,
                    other => return other,
                }
            }
            Status::Success
        }
        Node::Fallback { children, .. } => {
            for ch in children {
                match tick_node(ch, world, c) {
                    Status::Failure => continue,
                    other => return other,
                }
            }
            Status::Failure
        }
        Node::Inverter(child) => match tick_node(child, world, c) {
            Status::Success => Status::Failure,
            Status::Failure => Status::Success,
            Status::Running => Status::Running,
        },
    }
}

/// A `World` from two closures, for callers (and the Python binding) that hold no struct.
pub struct FnWorld<C, A> {
    pub check: C,
    pub act: A,
}

impl<C: FnMut(Literal) -> bool, A: FnMut(ActionId) -> Status> World for FnWorld<C, A> {
    fn check(&mut self, literal: Literal) -> bool {
        (self.check)(literal)
    }
    fn act(&mut self, action: ActionId) -> Status {
        (self.act)(action)
    }
}
