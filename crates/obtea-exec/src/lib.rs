//! Running behavior trees against a live world: observe the state, tick the tree, act, and
//! replan from the observed state when the tree cannot continue.
//!
//! An OBTEA tree is optimal from its start state and reactive on every condition it holds:
//! wherever the world is pushed, the first condition that holds leads on at minimal cost. Only
//! when *no* condition holds (the tree returns Failure) or an action keeps failing past its
//! retry bound is the tree unable to continue; then [`Executor`] plans a new tree from the
//! observed state (reusing the planner's scenario analysis through a small cache of
//! [`obtea_planner::PlanningContext`]s keyed by start state), swaps it in and goes on, until
//! the goal holds, the goal is unreachable from the observed state, or a bound (ticks,
//! replans, wall time) is reached. A new goal can preempt the running one
//! ([`Executor::set_goal`]). Every step is an [`Event`] handed to the caller.
//!
//! - `executor.rs` — [`Executor`], its configuration, events and outcome.
//! - `disturb.rs` — a seeded disturbed world (exogenous events drawn from the scenario's own
//!   actions and atoms, action failures) and the disturbance experiment on one goal.
//! - `protocol.rs` — the versioned JSON-lines messages between `obtea run` and a robot
//!   (docs/protocol.md); parsing and validation only, no I/O.
//!
//! The tick engine itself stays in `obtea-bt` (pure); this crate only drives it.

mod disturb;
mod events;
mod executor;
pub mod protocol;

pub use disturb::{
    run_disturbed, DisturbConfig, DisturbanceKind, DisturbanceModel, DisturbedRun, DisturbedWorld,
    OptimalityCheck,
};
pub use events::{Event, Finish, ReplanReason};
pub use executor::{ContextCache, ExecConfig, ExecError, Executor, RunReport};

use obtea_bt::Status;
use obtea_scenario::{ActionId, State};

/// A world the executor runs a tree against: a robot, a simulator, a remote process.
///
/// `observe` returns the complete current state (closed world: the true atoms); `act` starts
/// the action, or continues it if it is already running, and says whether it is still running,
/// done, or failed. Errors (a broken connection, a malformed message) end the run.
pub trait LiveWorld {
    type Error: std::error::Error + Send + Sync + 'static;
    fn observe(&mut self) -> Result<State, Self::Error>;
    fn act(&mut self, action: ActionId) -> Result<Status, Self::Error>;
    /// The tree preempted `action`, which the world last reported running: stop it. Called
    /// before the next action starts (or the run ends); a world that cannot stop actions
    /// ignores it, as the default does.
    fn halt(&mut self, action: ActionId) -> Result<(), Self::Error> {
        let _ = action;
        Ok(())
    }
}
