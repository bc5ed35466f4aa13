//! A seeded disturbed world and the disturbance experiment on one goal.
//!
//! Exogenous events are derived from the scenario itself, not from knowledge of one domain:
//! - an *effect* event applies the add/delete effects of one ground action while ignoring its
//!   preconditions — someone else moved the robot (a move action's effects), toggled an
//!   appliance, put an item somewhere (a put action's effects), made something appear;
//! - a *removal* event deletes one true atom that the run made true (not true initially) and
//!   that some action can add back — an item taken away, a door someone closed.
//!
//! An event kind is drawn uniformly among the action schemas with ground actions plus
//! "removal", then the ground action (or atom) uniformly, so large schemas do not drown the
//! others. Action failures leave the state unchanged and return Failure. The world remembers
//! the state after the last disturbance (event or failure) and the cost executed since, which
//! the experiment compares with the exact optimum from that state (`optimal_forward`).

use crate::events::{Finish, ReplanReason};
use crate::executor::{ExecConfig, ExecError, Executor};
use crate::{Event, LiveWorld};
use obtea_bt::Status;
use obtea_planner::{optimal_forward, ForwardOutcome};
use obtea_scenario::{ActionId, AtomId, Goal, Scenario, State};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Duration;

/// Rates and bounds of the disturbances.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct DisturbConfig {
    /// Probability of an exogenous event after each action the world runs.
    pub event_rate: f64,
    /// Probability that an action fails (no effect, Failure).
    pub failure_rate: f64,
    /// At most this many disturbances (events and failures) per run, so every run ends.
    pub max_disturbances: usize,
}

impl Default for DisturbConfig {
    fn default() -> Self {
        DisturbConfig {
            event_rate: 0.1,
            failure_rate: 0.1,
            max_disturbances: 20,
        }
    }
}

/// One disturbance the world applied.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DisturbanceKind {
    /// The effects of this action were applied, preconditions ignored.
    Effect { action: ActionId },
    /// This atom was made false.
    Removed { atom: AtomId },
    /// The action the robot ran failed.
    ActionFailed { action: ActionId },
}

/// The exogenous events a scenario admits, grouped so they can be drawn fairly.
#[derive(Clone, Debug)]
pub struct DisturbanceModel {
    /// Ground actions per schema (schemas without ground actions left out).
    by_schema: Vec<Vec<ActionId>>,
    /// Whether some action adds the atom (so removing it can be undone).
    restorable: Vec<bool>,
    initial: State,
}

impl DisturbanceModel {
    pub fn new(sc: &Scenario) -> Self {
        let mut by_schema = vec![Vec::new(); sc.schemas.len()];
        for (i, a) in sc.actions.iter().enumerate() {
            if let Some(v) = by_schema.get_mut(a.schema) {
                v.push(i as ActionId);
            }
        }
        by_schema.retain(|v| !v.is_empty());
        let restorable = (0..sc.n_atoms() as AtomId)
            .map(|p| !sc.adders(p).is_empty())
            .collect();
        DisturbanceModel {
            by_schema,
            restorable,
            initial: sc.initial_state.clone(),
        }
    }

    /// Draws one exogenous event for `state` (`None` if the scenario has nothing to draw).
    pub fn draw(&self, state: &State, rng: &mut impl Rng) -> Option<DisturbanceKind> {
        let kinds = self.by_schema.len() + 1;
        let k = rng.gen_range(0..kinds);
        if k < self.by_schema.len() {
            let v = &self.by_schema[k];
            return Some(DisturbanceKind::Effect {
                action: v[rng.gen_range(0..v.len())],
            });
        }
        let removable: Vec<AtomId> = state
            .atoms()
            .filter(|&p| self.restorable[p as usize] && !self.initial.contains(p))
            .collect();
        if removable.is_empty() {
            // Nothing the run made true yet: fall back to an effect event.
            let v = &self.by_schema.first()?;
            return Some(DisturbanceKind::Effect {
                action: v[rng.gen_range(0..v.len())],
            });
        }
        Some(DisturbanceKind::Removed {
            atom: removable[rng.gen_range(0..removable.len())],
        })
    }
}

/// A symbolic world that disturbs itself: actions apply their effects (or fail at the failure
/// rate), and after each action an exogenous event happens at the event rate.
pub struct DisturbedWorld<'s> {
    sc: &'s Scenario,
    model: DisturbanceModel,
    cfg: DisturbConfig,
    rng: ChaCha8Rng,
    pub state: State,
    /// Every disturbance, with the index of the action call it followed.
    pub disturbances: Vec<(u64, DisturbanceKind)>,
    /// The state right after the last disturbance (the start state if there was none).
    pub after_last_disturbance: State,
    /// Cost of the actions done since the last disturbance.
    pub cost_since_disturbance: u64,
    pub cost: u64,
    /// Actions the robot asked for whose preconditions did not hold.
    pub inapplicable: u64,
    calls: u64,
}

impl<'s> DisturbedWorld<'s> {
    pub fn new(sc: &'s Scenario, start: State, cfg: DisturbConfig, seed: u64) -> Self {
        DisturbedWorld {
            sc,
            model: DisturbanceModel::new(sc),
            cfg,
            rng: ChaCha8Rng::seed_from_u64(seed),
            after_last_disturbance: start.clone(),
            state: start,
            disturbances: Vec::new(),
            cost_since_disturbance: 0,
            cost: 0,
            inapplicable: 0,
            calls: 0,
        }
    }

    fn budget_left(&self) -> bool {
        self.disturbances.len() < self.cfg.max_disturbances
    }

    fn disturbed(&mut self, kind: DisturbanceKind) {
        self.disturbances.push((self.calls, kind));
        self.after_last_disturbance = self.state.clone();
        self.cost_since_disturbance = 0;
    }

    /// Applies one exogenous event now (if it changes the state, it counts as a disturbance).
    pub fn exogenous_event(&mut self) {
        let Some(kind) = self.model.draw(&self.state, &mut self.rng) else {
            return;
        };
        let before = self.state.clone();
        match kind {
            DisturbanceKind::Effect { action } => {
                self.sc.actions[action as usize].apply(&mut self.state)
            }
            DisturbanceKind::Removed { atom } => self.state.0.set(atom as usize, false),
            DisturbanceKind::ActionFailed { .. } => {}
        }
        if self.state != before {
            self.disturbed(kind);
        }
    }
}

impl LiveWorld for DisturbedWorld<'_> {
    type Error = std::convert::Infallible;

    fn observe(&mut self) -> Result<State, Self::Error> {
        Ok(self.state.clone())
    }

    fn act(&mut self, action: ActionId) -> Result<Status, Self::Error> {
        self.calls += 1;
        let a = &self.sc.actions[action as usize];
        let status = if self.budget_left() && self.rng.gen_bool(self.cfg.failure_rate) {
            self.disturbed(DisturbanceKind::ActionFailed { action });
            Status::Failure
        } else if !a.applicable(&self.state) {
            self.inapplicable += 1;
            Status::Failure
        } else {
            a.apply(&mut self.state);
            self.cost += a.cost;
            self.cost_since_disturbance += a.cost;
            Status::Success
        };
        if self.budget_left() && self.rng.gen_bool(self.cfg.event_rate) {
            self.exogenous_event();
        }
        Ok(status)
    }
}

/// The executed cost after the last disturbance against the exact optimum from that state.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum OptimalityCheck {
    /// The forward search's optimum from the state after the last disturbance.
    Checked { executed: u64, optimal: u64 },
    /// The goal is unreachable from the state after the last disturbance.
    Unreachable,
    /// The forward search hit its expansion bound: nothing is known.
    GaveUp,
}

/// What one disturbed run of one goal gave.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DisturbedRun {
    pub finish: Finish,
    pub ticks: u64,
    pub replans: u32,
    /// Replans because no condition held, and because an action failed past the retry bound.
    pub replans_no_condition: u32,
    pub replans_action_failed: u32,
    #[serde(skip)]
    pub replan_latencies: Vec<Duration>,
    pub events: usize,
    pub failures: usize,
    pub disturbances: Vec<(u64, DisturbanceKind)>,
    pub inapplicable: u64,
    pub cost: u64,
    pub check: OptimalityCheck,
}

impl DisturbedRun {
    /// Whether the goal could still be reached after the last disturbance (unknown when the
    /// forward search gave up).
    pub fn reachable(&self) -> Option<bool> {
        match self.check {
            OptimalityCheck::Checked { .. } => Some(true),
            OptimalityCheck::Unreachable => Some(false),
            OptimalityCheck::GaveUp => None,
        }
    }

    /// Whether the cost after the last disturbance was the optimum (None if not checked).
    pub fn optimal(&self) -> Option<bool> {
        match self.check {
            OptimalityCheck::Checked { executed, optimal } if self.finish == Finish::Success => {
                Some(executed == optimal)
            }
            _ => None,
        }
    }
}

/// Runs `goal` from the scenario's initial state in a disturbed world seeded with `seed`, then
/// checks the cost after the last disturbance with an exact forward search of at most
/// `forward_limit` expansions.
pub fn run_disturbed(
    sc: &Scenario,
    goal: &Goal,
    exec: &ExecConfig,
    cfg: DisturbConfig,
    seed: u64,
    forward_limit: usize,
) -> Result<DisturbedRun, ExecError> {
    let mut world = DisturbedWorld::new(sc, sc.initial_state.clone(), cfg, seed);
    let mut ex = Executor::new(sc, goal, exec.clone());
    let (mut no_cond, mut failed) = (0, 0);
    let report = ex.run(&mut world, |e| {
        if let Event::Replan { reason, .. } = e {
            match reason {
                ReplanReason::NoConditionHolds => no_cond += 1,
                ReplanReason::ActionFailed { .. } => failed += 1,
                _ => {}
            }
        }
    })?;
    let subgoals = goal.subgoals(sc.n_atoms());
    let check = match optimal_forward(sc, &subgoals, &world.after_last_disturbance, forward_limit)
        .outcome
    {
        ForwardOutcome::Optimal { cost, .. } => OptimalityCheck::Checked {
            executed: world.cost_since_disturbance,
            optimal: cost,
        },
        ForwardOutcome::Unreachable => OptimalityCheck::Unreachable,
        ForwardOutcome::GaveUp => OptimalityCheck::GaveUp,
    };
    let failures = world
        .disturbances
        .iter()
        .filter(|(_, k)| matches!(k, DisturbanceKind::ActionFailed { .. }))
        .count();
    Ok(DisturbedRun {
        finish: report.finish.unwrap_or(Finish::TickLimit),
        ticks: report.ticks,
        replans: report.replans,
        replans_no_condition: no_cond,
        replans_action_failed: failed,
        replan_latencies: report.replan_latencies,
        events: world.disturbances.len() - failures,
        failures,
        disturbances: world.disturbances,
        inapplicable: world.inapplicable,
        cost: world.cost,
        check,
    })
}
