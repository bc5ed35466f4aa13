//! The executor: one [`Executor::step`] observes the world, ticks the current tree on the
//! observed state, and starts or continues the action the tree returns; when the tree cannot
//! continue it replans from the observed state. [`Executor::run`] steps until a [`Finish`].
//!
//! "Cannot continue" means exactly two things: the tree returned Failure (no condition holds
//! in the observed state), or the action it chose failed more than `retry_bound` times in a row
//! (the tree would only choose it again). Anything else — the world moved somewhere a
//! condition still covers, an action failed once — is left to the tree's reactivity, which is
//! what keeps the cost optimal from wherever the world went.

use crate::events::{Event, Finish, ReplanReason};
use crate::LiveWorld;
use obtea_bt::{tick, Node, Status, TickCounters, World};
use obtea_planner::{plan_with_context, PlanError, PlannerConfig, PlanningContext};
use obtea_scenario::{ActionId, Condition, Goal, Literal, Scenario, State};
use std::collections::VecDeque;
use std::ops::Deref;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Bounds and planner settings of a run.
#[derive(Clone, Debug)]
pub struct ExecConfig {
    pub planner: PlannerConfig,
    /// Consecutive failures of one action that are retried; the next one makes the executor
    /// replan.
    pub retry_bound: u32,
    /// Ticks of the tree before the run ends with [`Finish::TickLimit`].
    pub max_ticks: u64,
    /// Replans (after the first plan; goal changes not counted) before [`Finish::ReplanLimit`].
    pub max_replans: u32,
    /// Wall-clock bound of the whole run, planning included.
    pub time_limit: Option<Duration>,
    /// Planning contexts kept, keyed by start state (a world that returns to a state it was
    /// in replans from it without redoing the analysis).
    pub context_cache: usize,
    /// Times in a row the world may report one action done without any change to the observed
    /// state before the run ends with [`Finish::NoEffect`]: the tree would choose that action
    /// again forever (each such report is an [`Event::NoChange`] warning first).
    pub no_change_bound: u32,
}

impl Default for ExecConfig {
    fn default() -> Self {
        ExecConfig {
            planner: PlannerConfig::default(),
            retry_bound: 2,
            max_ticks: 10_000,
            max_replans: 100,
            time_limit: None,
            context_cache: 16,
            no_change_bound: 3,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ExecError {
    #[error("the world failed: {0}")]
    World(#[source] Box<dyn std::error::Error + Send + Sync>),
    #[error("the world returned a state over {got} atoms; the scenario has {expected}")]
    StateSize { got: usize, expected: usize },
    #[error("the run has already finished ({0:?}); set a new goal to go on")]
    Finished(Finish),
}

/// Totals of a run.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct RunReport {
    pub ticks: u64,
    /// Trees planned, the first one and goal changes included.
    pub plans: u32,
    /// Replans because the tree could not continue.
    pub replans: u32,
    pub goal_changes: u32,
    /// Actions the world reported done.
    pub actions_done: u64,
    /// Sum of the costs of the actions the world reported done (saturating).
    pub cost_executed: u64,
    /// `act` requests sent to the world (ticks that ran an action; the final tick that finds
    /// the goal holding runs none).
    pub actions_sent: u64,
    /// Action results that were Failure.
    pub action_failures: u64,
    /// Latency of every planning call, in order.
    #[serde(skip)]
    pub plan_latencies: Vec<Duration>,
    /// Latency of the replans only (failure-caused).
    #[serde(skip)]
    pub replan_latencies: Vec<Duration>,
    pub counters: TickCounters,
    pub finish: Option<Finish>,
}

/// Planning contexts for recent start states (least recently used dropped first).
pub struct ContextCache {
    entries: VecDeque<(State, Arc<PlanningContext>)>,
    capacity: usize,
}

impl ContextCache {
    pub fn new(capacity: usize) -> Self {
        ContextCache {
            entries: VecDeque::new(),
            capacity,
        }
    }

    /// The context for `start`: cached, or built (per goal: the planner analyses only the
    /// atoms relevant to the goal, which on replanning is cheaper than the whole scenario).
    pub fn get(&mut self, sc: &Scenario, start: &State) -> Arc<PlanningContext> {
        if let Some(i) = self.entries.iter().position(|(s, _)| s == start) {
            let e = self.entries.remove(i).expect("position is in range");
            let c = e.1.clone();
            self.entries.push_front(e);
            return c;
        }
        let c = Arc::new(PlanningContext::per_goal(sc, start));
        if self.capacity > 0 {
            if self.entries.len() >= self.capacity {
                self.entries.pop_back();
            }
            self.entries.push_front((start.clone(), c.clone()));
        }
        c
    }
}

/// The observed state as the tree sees it: conditions read it, and the action the tree returns
/// is recorded instead of run (the executor runs it against the real world).
struct Snapshot<'a> {
    state: &'a State,
    chosen: Option<ActionId>,
}

impl World for Snapshot<'_> {
    fn check(&mut self, literal: Literal) -> bool {
        self.state.literal_holds(literal)
    }
    fn act(&mut self, action: ActionId) -> Status {
        self.chosen = Some(action);
        Status::Running
    }
}

/// Runs a goal against a [`LiveWorld`], replanning when the tree cannot continue. `S` is how
/// the scenario is held: `&Scenario`, or `Arc<Scenario>` for an executor that owns its share.
pub struct Executor<S: Deref<Target = Scenario>> {
    sc: S,
    cfg: ExecConfig,
    goal_text: String,
    subgoals: Vec<Condition>,
    tree: Option<Node>,
    pending_goal_change: bool,
    contexts: ContextCache,
    /// The action running on the previous tick, and its consecutive failures.
    running: Option<ActionId>,
    failures: (Option<ActionId>, u32),
    /// The action reported done last, the state before it, and how many times in a row it was
    /// reported done without a change.
    done_without_change: Option<(ActionId, State, u32)>,
    started: Option<Instant>,
    report: RunReport,
}

impl<S: Deref<Target = Scenario>> Executor<S> {
    pub fn new(sc: S, goal: &Goal, cfg: ExecConfig) -> Self {
        Executor {
            subgoals: goal.subgoals(sc.n_atoms()),
            sc,
            contexts: ContextCache::new(cfg.context_cache),
            cfg,
            goal_text: goal.text.clone(),
            tree: None,
            pending_goal_change: false,
            running: None,
            failures: (None, 0),
            done_without_change: None,
            started: None,
            report: RunReport::default(),
        }
    }

    pub fn scenario(&self) -> &Scenario {
        &self.sc
    }

    /// The tree being run (none before the first step or after a failed plan).
    pub fn tree(&self) -> Option<&Node> {
        self.tree.as_ref()
    }

    pub fn goal(&self) -> &str {
        &self.goal_text
    }

    /// The goal's DNF terms as conditions (what the trees are planned for).
    pub fn subgoals(&self) -> &[Condition] {
        &self.subgoals
    }

    /// The action the world last reported running, if any.
    pub fn running_action(&self) -> Option<ActionId> {
        self.running
    }

    pub fn report(&self) -> &RunReport {
        &self.report
    }

    /// Preempts the running goal: the next step plans for `goal` from the observed state. A
    /// finished run can be continued this way.
    pub fn set_goal(&mut self, goal: &Goal) {
        self.goal_text = goal.text.clone();
        self.subgoals = goal.subgoals(self.sc.n_atoms());
        self.pending_goal_change = true;
        self.report.finish = None;
    }

    /// Steps until the run finishes; `on_event` sees every event.
    pub fn run<W: LiveWorld>(
        &mut self,
        world: &mut W,
        mut on_event: impl FnMut(&Event),
    ) -> Result<RunReport, ExecError> {
        loop {
            if self.step(world, &mut on_event)?.is_some() {
                return Ok(self.report.clone());
            }
        }
    }

    /// One tick: observe, (re)plan if needed, tick the tree, act. Returns the finish once the
    /// run has ended.
    pub fn step<W: LiveWorld>(
        &mut self,
        world: &mut W,
        on_event: &mut impl FnMut(&Event),
    ) -> Result<Option<Finish>, ExecError> {
        if let Some(f) = &self.report.finish {
            return Err(ExecError::Finished(f.clone()));
        }
        let started = *self.started.get_or_insert_with(Instant::now);
        let t = self.report.ticks;
        if self.cfg.time_limit.is_some_and(|l| started.elapsed() >= l) {
            return Ok(Some(self.finish(Finish::TimeLimit, on_event)));
        }
        if t >= self.cfg.max_ticks {
            return Ok(Some(self.finish(Finish::TickLimit, on_event)));
        }
        let state = world.observe().map_err(|e| ExecError::World(Box::new(e)))?;
        if state.0.len() != self.sc.n_atoms() {
            return Err(ExecError::StateSize {
                got: state.0.len(),
                expected: self.sc.n_atoms(),
            });
        }
        self.note_done_without_change(&state, t, on_event);
        if let Some((action, _, times)) = &self.done_without_change {
            if *times > self.cfg.no_change_bound {
                let f = Finish::NoEffect {
                    action: *action,
                    times: *times,
                };
                return Ok(Some(self.finish(f, on_event)));
            }
        }
        if std::mem::take(&mut self.pending_goal_change) {
            self.report.goal_changes += 1;
            on_event(&Event::GoalChanged {
                tick: t,
                goal: self.goal_text.clone(),
            });
            if let Some(f) = self.replan(&state, ReplanReason::GoalChanged, on_event) {
                return Ok(Some(f));
            }
        } else if self.tree.is_none() {
            if let Some(f) = self.replan(&state, ReplanReason::Initial, on_event) {
                return Ok(Some(f));
            }
        }
        let (mut status, mut chosen) = self.tick_tree(&state);
        if status == Status::Failure {
            let reason = ReplanReason::NoConditionHolds;
            on_event(&Event::TreeFailed {
                tick: t,
                reason: reason.clone(),
            });
            if let Some(f) = self.replan(&state, reason, on_event) {
                return Ok(Some(f));
            }
            (status, chosen) = self.tick_tree(&state);
        }
        self.report.ticks += 1;
        on_event(&Event::Tick {
            tick: t,
            status,
            action: chosen,
        });
        if let Some(r) = self.running.filter(|&r| chosen != Some(r)) {
            // The tree moved on while the world still runs `r`: tell it to stop.
            self.running = None;
            on_event(&Event::ActionHalted { tick: t, action: r });
            world.halt(r).map_err(|e| ExecError::World(Box::new(e)))?;
        }
        let action = match (status, chosen) {
            (Status::Success, _) => return Ok(Some(self.finish(Finish::Success, on_event))),
            (Status::Running, Some(a)) => a,
            // A tree planned from this very state fails on it, or runs without an action
            // (not something OBTEA builds): nothing to act on, so count it against the bound.
            _ => {
                self.tree = None;
                return Ok(None);
            }
        };
        if self.running != Some(action) {
            on_event(&Event::ActionStarted { tick: t, action });
        }
        self.report.actions_sent += 1;
        let result = world
            .act(action)
            .map_err(|e| ExecError::World(Box::new(e)))?;
        on_event(&Event::ActionResult {
            tick: t,
            action,
            status: result,
        });
        self.running = (result == Status::Running).then_some(action);
        match result {
            Status::Success => {
                self.report.actions_done += 1;
                let cost = self.sc.actions[action as usize].cost;
                self.report.cost_executed = self.report.cost_executed.saturating_add(cost);
                self.failures = (None, 0);
                let times = match &self.done_without_change {
                    Some((a, _, n)) if *a == action => *n,
                    _ => 0,
                };
                self.done_without_change = Some((action, state, times));
            }
            Status::Running => {}
            Status::Failure => {
                self.report.action_failures += 1;
                let n = if self.failures.0 == Some(action) {
                    self.failures.1 + 1
                } else {
                    1
                };
                self.failures = (Some(action), n);
                if n > self.cfg.retry_bound {
                    let reason = ReplanReason::ActionFailed {
                        action,
                        attempts: n,
                    };
                    on_event(&Event::TreeFailed {
                        tick: t,
                        reason: reason.clone(),
                    });
                    self.failures = (None, 0);
                    let state = world.observe().map_err(|e| ExecError::World(Box::new(e)))?;
                    if let Some(f) = self.replan(&state, reason, on_event) {
                        return Ok(Some(f));
                    }
                }
            }
        }
        Ok(None)
    }

    /// After an action reported done: whether the state changed since. An unchanged state
    /// is warned about and counted (the tree would choose the same action again); any change,
    /// or another action, resets the count.
    fn note_done_without_change(
        &mut self,
        state: &State,
        t: u64,
        on_event: &mut impl FnMut(&Event),
    ) {
        let Some((action, before, times)) = self.done_without_change.take() else {
            return;
        };
        if &before == state {
            let times = times + 1;
            on_event(&Event::NoChange {
                tick: t,
                action,
                times,
            });
            self.done_without_change = Some((action, before, times));
        }
    }

    fn tick_tree(&mut self, state: &State) -> (Status, Option<ActionId>) {
        let Some(tree) = &self.tree else {
            return (Status::Failure, None);
        };
        let mut snap = Snapshot {
            state,
            chosen: None,
        };
        let status = tick(tree, &mut snap, &mut self.report.counters);
        // `tick` counts root ticks itself; the report counts executor ticks.
        self.report.counters.ticks -= 1;
        (status, snap.chosen)
    }

    /// Plans from `state`; returns a finish if the run cannot go on.
    fn replan(
        &mut self,
        state: &State,
        reason: ReplanReason,
        on_event: &mut impl FnMut(&Event),
    ) -> Option<Finish> {
        let t = self.report.ticks;
        if reason.is_failure() {
            if self.report.replans >= self.cfg.max_replans {
                return Some(self.finish(Finish::ReplanLimit, on_event));
            }
            self.report.replans += 1;
        }
        self.report.plans += 1;
        let mut pcfg = self.cfg.planner.clone();
        if let (Some(limit), Some(started)) = (self.cfg.time_limit, self.started) {
            let left = limit.saturating_sub(started.elapsed());
            pcfg.timeout = Some(pcfg.timeout.map_or(left, |t| t.min(left)));
        }
        let t0 = Instant::now();
        let (result, without_failed_action) = self.plan_from(state, &reason, &pcfg);
        let latency = t0.elapsed();
        self.report.plan_latencies.push(latency);
        if reason.is_failure() {
            self.report.replan_latencies.push(latency);
        }
        self.failures = (None, 0);
        self.done_without_change = None;
        let (cost, expanded, finish) = match result {
            Ok(r) => {
                self.tree = Some(r.tree);
                (Some(r.cost), r.expanded, None)
            }
            Err(e) => {
                self.tree = None;
                let f = match e {
                    PlanError::Unreachable { .. } | PlanError::EmptyGoal => Finish::Unreachable,
                    PlanError::LimitReached {
                        limit: obtea_planner::Limit::Time,
                        ..
                    } if self
                        .cfg
                        .time_limit
                        .is_some_and(|l| self.started.is_some_and(|s| s.elapsed() >= l)) =>
                    {
                        Finish::TimeLimit
                    }
                    // Costs are checked when the scenario is loaded, so the cost errors are
                    // reported like a limit of the planner: the run cannot go on.
                    e @ (PlanError::LimitReached { .. }
                    | PlanError::CostTooLarge { .. }
                    | PlanError::CostOverflow { .. }) => Finish::PlanLimit {
                        message: e.to_string(),
                    },
                };
                (None, 0, Some(f))
            }
        };
        on_event(&Event::Replan {
            tick: t,
            reason,
            latency,
            cost,
            expanded,
            without_failed_action,
        });
        finish.map(|f| self.finish(f, on_event))
    }

    /// Plans from `state`. After an action failed past the retry bound, first without it (the
    /// old tree would choose it again, and so would a tree planned with it from the same
    /// state); only when no plan avoids it, with it. Says whether the plan left it out.
    fn plan_from(
        &mut self,
        state: &State,
        reason: &ReplanReason,
        pcfg: &PlannerConfig,
    ) -> (Result<obtea_planner::PlanResult, PlanError>, bool) {
        if let ReplanReason::ActionFailed { action, .. } = reason {
            let without = self.sc.without_actions(&[*action]);
            // Its own context: the cached ones were built with the action.
            let ctx = PlanningContext::per_goal(&without, state);
            match plan_with_context(&without, &ctx, &self.subgoals, pcfg) {
                Err(PlanError::Unreachable { .. }) => {}
                r => return (r, true),
            }
        }
        let ctx = self.contexts.get(&self.sc, state);
        (
            plan_with_context(&self.sc, &ctx, &self.subgoals, pcfg),
            false,
        )
    }

    fn finish(&mut self, f: Finish, on_event: &mut impl FnMut(&Event)) -> Finish {
        self.report.finish = Some(f.clone());
        on_event(&Event::Finished {
            tick: self.report.ticks,
            finish: f.clone(),
        });
        f
    }
}
