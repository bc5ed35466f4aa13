//! A* over a [`CondTask`]'s full states with the conditional h_max (`hmax.rs`), admissible and
//! consistent, so the first goal state popped is reached at the optimal cost (a state is
//! re-opened if ever reached cheaper). Ties on f go to the lower h. Evaluation is deferred: a
//! generated state is queued with its parent's estimate less the action's cost (a lower bound
//! of its own, by consistency) and evaluated only when popped, then queued again if its f
//! grew — most generated states are never popped. States are stored once, as words in one
//! arena with a hash table of ids; the time and memory bounds cover the whole search.

use super::hmax::Hmax;
use super::{all_hold, words, CondTask, State};
use crate::hashing::hash_words;
use hashbrown::HashTable;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::Instant;

/// Bounds on one search.
#[derive(Clone, Copy, Debug)]
pub struct CondLimits {
    pub deadline: Option<Instant>,
    /// Bytes the stored states, nodes and open list may take together.
    pub max_bytes: usize,
}

/// An optimal plan: action indices from the initial state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CondPlan {
    pub steps: Vec<usize>,
    pub cost: u64,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CondOutcome {
    Plan {
        plan: CondPlan,
        expanded: u64,
    },
    /// Every reachable state was expanded and none satisfies the goal.
    Unsolvable {
        expanded: u64,
    },
}

#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CondError {
    #[error("the search passed its deadline after {expanded} expansions")]
    Timeout { expanded: u64 },
    #[error(
        "the search reached its memory bound of {max_bytes} bytes after {expanded} expansions"
    )]
    Memory { max_bytes: usize, expanded: u64 },
}

const NONE: u32 = u32::MAX;

struct Node {
    g: u64,
    /// The estimate: h_max once `evaluated`, a lower bound of it before.
    h: u64,
    evaluated: bool,
    parent: u32,
    action: u32,
}

/// The estimate of a state proved a dead end.
const DEAD: u64 = u64::MAX;

struct Registry {
    width: usize,
    arena: Vec<u64>,
    table: HashTable<u32>,
}

impl Registry {
    fn state(&self, id: u32) -> &[u64] {
        let at = id as usize * self.width;
        &self.arena[at..at + self.width]
    }

    /// The id of `s`, and whether it is new.
    fn insert(&mut self, s: &[u64]) -> (u32, bool) {
        let h = hash_words(s);
        let (w, arena) = (self.width, &self.arena);
        let eq = |&id: &u32| &arena[id as usize * w..(id as usize + 1) * w] == s;
        if let Some(&id) = self.table.find(h, eq) {
            return (id, false);
        }
        let id = (self.arena.len() / w) as u32;
        self.arena.extend_from_slice(s);
        let arena = &self.arena;
        self.table.insert_unique(h, id, |&i| {
            hash_words(&arena[i as usize * w..(i as usize + 1) * w])
        });
        (id, true)
    }

    fn bytes(&self) -> usize {
        self.arena.capacity() * 8 + self.table.capacity() * 5
    }
}

/// An optimal plan for `task` (see the module doc), or proof that none exists.
pub fn search(task: &CondTask, limits: &CondLimits) -> Result<CondOutcome, CondError> {
    let width = words(task.atoms).max(1);
    let mut reg = Registry {
        width,
        arena: Vec::new(),
        table: HashTable::new(),
    };
    let mut hmax = Hmax::new(task);
    let mut nodes: Vec<Node> = Vec::new();
    let mut open: BinaryHeap<Reverse<(u64, u64, u32)>> = BinaryHeap::new();
    let mut expanded: u64 = 0;
    let mut init = task.initial_state();
    init.resize(width, 0);
    reg.insert(&init);
    nodes.push(Node {
        g: 0,
        h: 0,
        evaluated: false,
        parent: NONE,
        action: NONE,
    });
    open.push(Reverse((0, 0, 0)));
    let mut s: State = Vec::with_capacity(width);
    let mut next: State = Vec::with_capacity(width);
    let mut scratch = Vec::new();
    while let Some(Reverse((f, h, id))) = open.pop() {
        let node = &nodes[id as usize];
        if node.h == DEAD || node.g.saturating_add(node.h) != f || node.h != h {
            continue; // reached cheaper since it was queued, or a dead end
        }
        s.clear();
        s.extend_from_slice(reg.state(id));
        if !node.evaluated {
            let node = &mut nodes[id as usize];
            node.evaluated = true;
            match hmax.eval(&s) {
                None => {
                    node.h = DEAD;
                    continue;
                }
                Some(e) if e > node.h => {
                    node.h = e;
                    open.push(Reverse((node.g.saturating_add(e), e, id)));
                    continue;
                }
                Some(e) => node.h = e,
            }
        }
        let (g, h) = (nodes[id as usize].g, nodes[id as usize].h);
        if task.is_goal(&s) {
            return Ok(CondOutcome::Plan {
                plan: path(&nodes, id, g),
                expanded,
            });
        }
        expanded += 1;
        // An expansion evaluates every action and may evaluate h_max on many states, so the
        // clock is read each time (tens of nanoseconds against microseconds or more).
        if limits.deadline.is_some_and(|d| Instant::now() >= d) {
            return Err(CondError::Timeout { expanded });
        }
        if expanded & 255 == 0 {
            let bytes =
                reg.bytes() + nodes.capacity() * std::mem::size_of::<Node>() + open.capacity() * 24;
            if bytes > limits.max_bytes {
                return Err(CondError::Memory {
                    max_bytes: limits.max_bytes,
                    expanded,
                });
            }
        }
        for (ai, a) in task.actions.iter().enumerate() {
            if !all_hold(&s, &a.pre) {
                continue;
            }
            task.apply(a, &s, &mut next, &mut scratch);
            let ng = g.saturating_add(a.cost);
            let (nid, new) = reg.insert(&next);
            if new {
                let nh = h.saturating_sub(a.cost);
                nodes.push(Node {
                    g: ng,
                    h: nh,
                    evaluated: false,
                    parent: id,
                    action: ai as u32,
                });
                open.push(Reverse((ng.saturating_add(nh), nh, nid)));
            } else {
                let n = &mut nodes[nid as usize];
                if ng < n.g && n.h != DEAD {
                    n.g = ng;
                    n.parent = id;
                    n.action = ai as u32;
                    if !n.evaluated {
                        n.h = n.h.max(h.saturating_sub(a.cost));
                    }
                    open.push(Reverse((ng.saturating_add(n.h), n.h, nid)));
                }
            }
        }
    }
    Ok(CondOutcome::Unsolvable { expanded })
}

fn path(nodes: &[Node], mut id: u32, cost: u64) -> CondPlan {
    let mut steps = Vec::new();
    while nodes[id as usize].parent != NONE {
        steps.push(nodes[id as usize].action as usize);
        id = nodes[id as usize].parent;
    }
    steps.reverse();
    CondPlan { steps, cost }
}
