//! What a robot integrator relies on: an action the world keeps reporting done without effect
//! ends the run with a clear finish instead of 10 000 repeats, an action that failed past the
//! retry bound is left out of the replan, a preempted running action is halted, and the report
//! carries the executed cost and the action requests actually sent.

use obtea_bt::Status;
use obtea_exec::{Event, ExecConfig, Executor, Finish, LiveWorld, ReplanReason};
use obtea_scenario::{ActionId, Scenario, State};

const TWO_WAYS: &str = include_str!("two_ways.toml");

fn two_ways() -> Scenario {
    Scenario::from_toml("two-ways.toml", TWO_WAYS).unwrap()
}

/// The scenario's semantics, except what `twist` says about an action: `None` applies it,
/// `Some(status)` answers that status without applying it.
struct World<'s, F> {
    sc: &'s Scenario,
    state: State,
    twist: F,
    acts: Vec<String>,
    halts: Vec<String>,
}

#[derive(Debug, thiserror::Error)]
#[error("never")]
struct Never;

impl<F: FnMut(&str, &mut State) -> Option<Status>> LiveWorld for World<'_, F> {
    type Error = Never;
    fn observe(&mut self) -> Result<State, Never> {
        Ok(self.state.clone())
    }
    fn act(&mut self, a: ActionId) -> Result<Status, Never> {
        let act = &self.sc.actions[a as usize];
        self.acts.push(act.name.clone());
        if let Some(s) = (self.twist)(&act.name, &mut self.state) {
            return Ok(s);
        }
        if !act.applicable(&self.state) {
            return Ok(Status::Failure);
        }
        act.apply(&mut self.state);
        Ok(Status::Success)
    }
    fn halt(&mut self, a: ActionId) -> Result<(), Never> {
        self.halts.push(self.sc.actions[a as usize].name.clone());
        Ok(())
    }
}

fn world<'s, F>(sc: &'s Scenario, twist: F) -> World<'s, F> {
    World {
        sc,
        state: sc.initial_state.clone(),
        twist,
        acts: Vec::new(),
        halts: Vec::new(),
    }
}

#[test]
fn success_without_change_is_warned_then_ends_the_run() {
    let sc = two_ways();
    let goal = sc.parse_goal("G(t)").unwrap();
    // The world says `Slow(t)` is done but never applies it.
    let mut w = world(&sc, |name: &str, _: &mut State| {
        (name == "Slow(t)").then_some(Status::Success)
    });
    let mut warnings = Vec::new();
    let cfg = ExecConfig::default();
    let bound = cfg.no_change_bound;
    let r = Executor::new(&sc, &goal, cfg)
        .run(&mut w, |e| {
            if let Event::NoChange { times, .. } = e {
                warnings.push(*times)
            }
        })
        .unwrap();
    let slow = sc.action_by_name("Slow(t)").unwrap();
    assert_eq!(
        r.finish,
        Some(Finish::NoEffect {
            action: slow,
            times: bound + 1
        })
    );
    assert_eq!(warnings, (1..=bound + 1).collect::<Vec<_>>());
    assert_eq!(w.acts.len() as u32, bound + 1);
}

#[test]
fn the_replan_after_the_retry_bound_leaves_the_failed_action_out() {
    let sc = two_ways();
    let goal = sc.parse_goal("G(t)").unwrap();
    let mut w = world(&sc, |name: &str, _: &mut State| {
        (name == "Slow(t)").then_some(Status::Failure)
    });
    let mut left_out = Vec::new();
    let cfg = ExecConfig {
        retry_bound: 2,
        max_replans: 5,
        ..Default::default()
    };
    let r = Executor::new(&sc, &goal, cfg)
        .run(&mut w, |e| {
            if let Event::Replan {
                reason: ReplanReason::ActionFailed { .. },
                without_failed_action,
                ..
            } = e
            {
                left_out.push(*without_failed_action)
            }
        })
        .unwrap();
    assert_eq!(r.finish, Some(Finish::Success), "{:?}", w.acts);
    assert_eq!((r.replans, left_out), (1, vec![true]));
    assert_eq!(
        w.acts,
        ["Slow(t)", "Slow(t)", "Slow(t)", "MakeQ(t)", "Fast(t)"]
    );
    // Executed cost: the two actions done, not the failed attempts.
    assert_eq!((r.actions_done, r.cost_executed, r.actions_sent), (2, 3, 5));
}

#[test]
fn an_action_the_tree_moves_away_from_is_halted() {
    let sc = two_ways();
    let goal = sc.parse_goal("G(t)").unwrap();
    let (p, q) = (
        sc.atom_by_name("P(t)").unwrap() as usize,
        sc.atom_by_name("Q(t)").unwrap() as usize,
    );
    // `Slow(t)` runs; meanwhile `P(t)` is lost and `Q(t)` appears: the tree switches to `Fast`.
    let mut w = world(&sc, move |name: &str, s: &mut State| {
        (name == "Slow(t)").then(|| {
            s.0.set(p, false);
            s.0.insert(q);
            Status::Running
        })
    });
    let mut halted = Vec::new();
    let r = Executor::new(&sc, &goal, ExecConfig::default())
        .run(&mut w, |e| {
            if let Event::ActionHalted { action, .. } = e {
                halted.push(*action)
            }
        })
        .unwrap();
    assert_eq!(r.finish, Some(Finish::Success));
    assert_eq!(w.acts, ["Slow(t)", "Fast(t)"]);
    assert_eq!(w.halts, ["Slow(t)"]);
    assert_eq!(halted, [sc.action_by_name("Slow(t)").unwrap()]);
    assert_eq!((r.actions_sent, r.actions_done, r.cost_executed), (2, 1, 2));
}
