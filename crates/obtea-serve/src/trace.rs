//! Simulation tick by tick with the ticked path recorded, for the console to highlight.
//!
//! [`traced_tick`] ticks like `obtea_bt::tick` (same node semantics, same short-circuit) and
//! also records every node it visited, by pre-order index, with the status it returned. The
//! simulation applies the returned action's effects to the state; where the tree returns
//! Failure — no condition holds in the state — it plans a new tree from that state, as
//! `obtea-exec`'s executor does, and goes on with it.

use obtea_bt::{Node, Status, SymbolicWorld, World};
use obtea_planner::{plan, PlanError, PlannerConfig};
use obtea_scenario::{ActionId, Goal, Scenario, State};
use serde::Serialize;

/// One node visited by a tick: its pre-order index in the tree and what it returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Visit {
    pub node: usize,
    pub status: Status,
}

/// The size of every sub-tree, indexed by pre-order position.
pub fn subtree_sizes(root: &Node) -> Vec<usize> {
    fn go(n: &Node, out: &mut Vec<usize>) -> usize {
        let at = out.len();
        out.push(0);
        let size = 1 + n.children().iter().map(|c| go(c, out)).sum::<usize>();
        out[at] = size;
        size
    }
    let mut out = Vec::new();
    go(root, &mut out);
    out
}

/// Ticks `root` once on `world`, appending the visited nodes to `path` in visiting order.
pub fn traced_tick(
    root: &Node,
    sizes: &[usize],
    world: &mut impl World,
    path: &mut Vec<Visit>,
) -> Status {
    go(root, 0, sizes, world, path)
}

fn go(n: &Node, id: usize, sizes: &[usize], w: &mut impl World, path: &mut Vec<Visit>) -> Status {
    let at = path.len();
    path.push(Visit {
        node: id,
        status: Status::Running,
    });
    let status = match n {
        Node::Condition(lits) => {
            if lits.iter().all(|&l| w.check(l)) {
                Status::Success
            } else {
                Status::Failure
            }
        }
        Node::Action(a) => w.act(*a),
        Node::Sequence { children, .. } => {
            tick_children(children, id, sizes, w, path, Status::Success)
        }
        Node::Fallback { children, .. } => {
            tick_children(children, id, sizes, w, path, Status::Failure)
        }
        Node::Inverter(c) => match go(c, id + 1, sizes, w, path) {
            Status::Success => Status::Failure,
            Status::Failure => Status::Success,
            Status::Running => Status::Running,
        },
    };
    path[at].status = status;
    status
}

/// Ticks a composite's children (ids from `parent + 1`) while they return `keep_going`.
fn tick_children(
    children: &[Node],
    parent: usize,
    sizes: &[usize],
    w: &mut impl World,
    path: &mut Vec<Visit>,
    keep_going: Status,
) -> Status {
    let mut next = parent + 1;
    for c in children {
        let s = go(c, next, sizes, w, path);
        if s != keep_going {
            return s;
        }
        next += sizes[next];
    }
    keep_going
}

/// A tree planned during the simulation, because no condition held.
#[derive(Clone, Debug)]
pub struct Replan {
    pub tree: Node,
    pub cost: u64,
}

/// One tick of a simulation.
#[derive(Clone, Debug)]
pub struct Tick {
    pub status: Status,
    pub path: Vec<Visit>,
    pub action: Option<ActionId>,
    /// The state after the tick (after the action's effects).
    pub state: State,
    /// The tree the next tick runs, when this tick had to replan.
    pub replanned: Option<Replan>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The tree returned Success: the goal holds.
    Success,
    /// The tree returned Failure and there is no goal to replan for.
    Failure,
    /// The goal cannot be reached from the state the tree failed in.
    Unreachable,
    /// An action was ticked whose preconditions do not hold.
    Inapplicable,
    /// The requested number of ticks ran; the tree is still running.
    Steps,
}

pub struct Simulation {
    pub ticks: Vec<Tick>,
    pub outcome: Outcome,
    pub cost: u64,
}

/// Ticks `tree` from `state` at most `steps` times; on Failure, replans for `goal` (when
/// given) with `planner`. A planner limit ends the call with its error.
pub fn simulate(
    sc: &Scenario,
    mut tree: Node,
    goal: Option<&Goal>,
    state: State,
    steps: usize,
    planner: &PlannerConfig,
) -> Result<Simulation, PlanError> {
    let mut world = SymbolicWorld::new(sc, state);
    let mut sizes = subtree_sizes(&tree);
    let mut ticks = Vec::new();
    let mut outcome = Outcome::Steps;
    while ticks.len() < steps {
        let mut path = Vec::new();
        let ran = world.executed.len();
        let status = traced_tick(&tree, &sizes, &mut world, &mut path);
        let action = (world.executed.len() > ran).then(|| world.executed[ran]);
        let mut tick = Tick {
            status,
            path,
            action,
            state: world.state.clone(),
            replanned: None,
        };
        let goal_holds = goal.is_none_or(|g| g.dnf.eval(|&x| world.state.contains(x)));
        let stop = match (status, goal) {
            (Status::Success, _) if goal_holds => Some(Outcome::Success),
            (Status::Failure, _) if world.inapplicable.is_some() => Some(Outcome::Inapplicable),
            (Status::Failure, None) => Some(Outcome::Failure),
            // Failure, or a Success of a tree given for another goal: plan from here.
            (Status::Failure | Status::Success, Some(g)) => {
                match plan(sc, &g.subgoals(sc.n_atoms()), &world.state, planner) {
                    Ok(r) => {
                        tree = r.tree.clone();
                        sizes = subtree_sizes(&tree);
                        tick.replanned = Some(Replan {
                            tree: r.tree,
                            cost: r.cost,
                        });
                        None
                    }
                    Err(PlanError::Unreachable { .. }) => Some(Outcome::Unreachable),
                    Err(e) => return Err(e),
                }
            }
            (Status::Success | Status::Running, _) => None,
        };
        ticks.push(tick);
        if let Some(o) = stop {
            outcome = o;
            break;
        }
    }
    Ok(Simulation {
        ticks,
        outcome,
        cost: world.cost,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use obtea_bt::{tick, TickCounters};

    fn cafe() -> Scenario {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/cafe.toml"
        ))
        .unwrap();
        Scenario::from_toml("cafe.toml", &text).unwrap()
    }

    #[test]
    fn traced_tick_returns_what_the_tick_engine_returns_in_every_state_along_a_run() {
        let sc = cafe();
        let g = sc.parse_goal("On(Coffee,Table1) & ~Active(AC)").unwrap();
        let r = plan(
            &sc,
            &g.subgoals(sc.n_atoms()),
            &sc.initial_state,
            &PlannerConfig::default(),
        )
        .unwrap();
        let sizes = subtree_sizes(&r.tree);
        assert_eq!(sizes[0], r.tree.counts().nodes);
        let mut state = sc.initial_state.clone();
        // Along the run, and in each state with one atom flipped (a disturbed world).
        for _ in 0..20 {
            let mut states = vec![state.clone()];
            for a in 0..sc.n_atoms().min(40) {
                let mut s = state.clone();
                s.0.toggle(a);
                states.push(s);
            }
            for s in &states {
                let mut w1 = SymbolicWorld::new(&sc, s.clone());
                let mut w2 = SymbolicWorld::new(&sc, s.clone());
                let mut path = Vec::new();
                let a = traced_tick(&r.tree, &sizes, &mut w1, &mut path);
                let b = tick(&r.tree, &mut w2, &mut TickCounters::default());
                assert_eq!(a, b);
                assert_eq!(w1.executed, w2.executed);
                assert_eq!(path[0].node, 0);
                assert_eq!(path[0].status, a);
            }
            let mut w = SymbolicWorld::new(&sc, state.clone());
            if tick(&r.tree, &mut w, &mut TickCounters::default()) != Status::Running {
                break;
            }
            state = w.state;
        }
    }

    #[test]
    fn a_state_no_condition_covers_is_replanned_and_the_goal_reached() {
        let sc = cafe();
        let g = sc.parse_goal("On(Coffee,Table1)").unwrap();
        let cfg = PlannerConfig::default();
        let r = plan(&sc, &g.subgoals(sc.n_atoms()), &sc.initial_state, &cfg).unwrap();
        let sim = simulate(&sc, r.tree, Some(&g), sc.initial_state.clone(), 50, &cfg).unwrap();
        assert_eq!(sim.outcome, Outcome::Success);
        assert_eq!(sim.cost, 57);
        // A tree for another goal fails from the start; the simulation replans for ours.
        let other = sc.parse_goal("On(Water,Table2)").unwrap();
        let wrong = plan(&sc, &other.subgoals(sc.n_atoms()), &sc.initial_state, &cfg).unwrap();
        let mut s = sc.initial_state.clone();
        let done = sc.atom_by_name("On(Water,Table2)").unwrap();
        s.0.insert(done as usize);
        let sim = simulate(&sc, wrong.tree, Some(&g), s, 50, &cfg).unwrap();
        assert_eq!(sim.outcome, Outcome::Success, "{:?}", sim.outcome);
        assert!(sim.ticks[0].replanned.is_some());
        assert_eq!(sim.cost, 57);
    }
}
