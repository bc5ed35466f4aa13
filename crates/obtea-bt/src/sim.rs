//! The symbolic simulator: tick, apply the returned action's effects, repeat.

use crate::{tick, Node, Status, TickCounters, World};
use obtea_scenario::{ActionId, Literal, Scenario, State};

/// A world that is a scenario state; actions apply their effects at once and report `Running`,
/// so the tree is ticked again from the root in the new state.
pub struct SymbolicWorld<'s> {
    pub scenario: &'s Scenario,
    pub state: State,
    pub executed: Vec<ActionId>,
    pub cost: u64,
    /// An action ticked whose preconditions did not hold (a tree bug, or a disturbed world).
    pub inapplicable: Option<ActionId>,
}

impl<'s> SymbolicWorld<'s> {
    pub fn new(scenario: &'s Scenario, state: State) -> Self {
        SymbolicWorld {
            scenario,
            state,
            executed: Vec::new(),
            cost: 0,
            inapplicable: None,
        }
    }
}

impl World for SymbolicWorld<'_> {
    fn check(&mut self, literal: Literal) -> bool {
        self.state.literal_holds(literal)
    }
    fn act(&mut self, action: ActionId) -> Status {
        let a = &self.scenario.actions[action as usize];
        if !a.applicable(&self.state) {
            self.inapplicable = Some(action);
            return Status::Failure;
        }
        a.apply(&mut self.state);
        self.executed.push(action);
        self.cost += a.cost;
        Status::Running
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SimOutcome {
    Success,
    Failure,
    StepLimit,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct SimulationResult {
    pub outcome: SimOutcome,
    pub actions: Vec<ActionId>,
    pub cost: u64,
    pub counters: TickCounters,
    pub final_state: State,
    pub inapplicable: Option<ActionId>,
}

/// Runs the tree from `state` until it returns Success or Failure, or `max_steps` actions ran.
pub fn simulate(
    root: &Node,
    scenario: &Scenario,
    state: State,
    max_steps: usize,
) -> SimulationResult {
    let mut world = SymbolicWorld::new(scenario, state);
    let mut counters = TickCounters::default();
    let outcome = loop {
        match tick(root, &mut world, &mut counters) {
            Status::Success => break SimOutcome::Success,
            Status::Failure => break SimOutcome::Failure,
            Status::Running if world.executed.len() >= max_steps => break SimOutcome::StepLimit,
            Status::Running => {}
        }
    };
    SimulationResult {
        outcome,
        actions: world.executed,
        cost: world.cost,
        counters,
        final_state: world.state,
        inapplicable: world.inapplicable,
    }
}
