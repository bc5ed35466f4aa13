//! What a run reports: each step as an [`Event`] (with its JSON form for `--events`), why it
//! replanned ([`ReplanReason`]) and how it ended ([`Finish`]).

use obtea_bt::Status;
use obtea_scenario::{ActionId, Scenario};
use std::time::Duration;

/// Why a tree was (re)planned.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ReplanReason {
    /// The first tree of the run.
    Initial,
    /// The tree returned Failure: no condition holds in the observed state.
    NoConditionHolds,
    /// `action` failed `attempts` times in a row, more than the retry bound.
    ActionFailed { action: ActionId, attempts: u32 },
    /// A new goal preempted the running one.
    GoalChanged,
}

impl ReplanReason {
    /// Whether the replan happened because the tree could not continue (the two cases the
    /// executor replans for on its own).
    pub fn is_failure(&self) -> bool {
        matches!(
            self,
            ReplanReason::NoConditionHolds | ReplanReason::ActionFailed { .. }
        )
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Finish {
    /// The goal holds in the observed state.
    Success,
    /// No sub-goal is reachable from the observed state.
    Unreachable,
    TickLimit,
    ReplanLimit,
    TimeLimit,
    /// The planner hit one of its own limits (expansions, time, memory).
    PlanLimit {
        message: String,
    },
    /// The world reported `action` done `times` times in a row without any change to the
    /// observed state (more than [`ExecConfig::no_change_bound`]): its effects never arrive.
    NoEffect {
        action: ActionId,
        times: u32,
    },
}

impl Finish {
    /// The snake-case name (`success`, `unreachable`, `tick_limit`, `replan_limit`,
    /// `time_limit`, `plan_limit`), as in the protocol's `done` message.
    pub fn name(&self) -> &'static str {
        match self {
            Finish::Success => "success",
            Finish::Unreachable => "unreachable",
            Finish::TickLimit => "tick_limit",
            Finish::ReplanLimit => "replan_limit",
            Finish::TimeLimit => "time_limit",
            Finish::PlanLimit { .. } => "plan_limit",
            Finish::NoEffect { .. } => "no_effect",
        }
    }
}

/// One step of a run, as the executor saw it. Ids index the scenario; [`Event::to_json`]
/// names them.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum Event {
    /// The tree was ticked on the observed state; `action` is what it returned, if any.
    Tick {
        tick: u64,
        status: Status,
        action: Option<ActionId>,
    },
    /// The tree chose an action other than the one it ran on the previous tick.
    ActionStarted {
        tick: u64,
        action: ActionId,
    },
    /// The action ran on the previous tick was preempted: the tree chose another action (or
    /// the goal changed, or the run ended) while the world still reported it running.
    ActionHalted {
        tick: u64,
        action: ActionId,
    },
    /// A warning: the world reported `action` done but the observed state did not change;
    /// `times` counts such reports in a row.
    NoChange {
        tick: u64,
        action: ActionId,
        times: u32,
    },
    /// What the world said about the action this tick.
    ActionResult {
        tick: u64,
        action: ActionId,
        status: Status,
    },
    /// The tree cannot continue; a replan follows.
    TreeFailed {
        tick: u64,
        reason: ReplanReason,
    },
    /// A tree was planned from the observed state.
    Replan {
        tick: u64,
        reason: ReplanReason,
        #[serde(serialize_with = "ser_secs")]
        latency: Duration,
        /// Cost from the observed state (`None` when planning failed).
        cost: Option<u64>,
        expanded: usize,
        /// The action that failed past the retry bound was left out of this plan (false when
        /// no plan without it exists, or the replan had another reason).
        without_failed_action: bool,
    },
    GoalChanged {
        tick: u64,
        goal: String,
    },
    Finished {
        tick: u64,
        finish: Finish,
    },
}

fn ser_secs<S: serde::Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}

impl Event {
    /// The event as JSON with action names instead of ids (`"event"` says which kind).
    pub fn to_json(&self, sc: &Scenario) -> serde_json::Value {
        let mut v = serde_json::to_value(self).unwrap_or(serde_json::Value::Null);
        name_actions(&mut v, sc);
        v
    }
}

/// Replaces every `"action": id` (at any depth) by the action's name.
fn name_actions(v: &mut serde_json::Value, sc: &Scenario) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m.iter_mut() {
                if k == "action" {
                    if let Some(a) = x.as_u64().and_then(|a| sc.actions.get(a as usize)) {
                        *x = serde_json::Value::String(a.name.clone());
                        continue;
                    }
                }
                name_actions(x, sc);
            }
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(|x| name_actions(x, sc)),
        _ => {}
    }
}
