//! The executor on scripted worlds: it replans exactly when the old tree fails on the observed
//! state or an action fails past the retry bound, a new goal preempts, bounds end runs, and
//! world errors propagate.

use obtea_bt::{tick, Node, Status, TickCounters, World};
use obtea_exec::{Event, ExecConfig, ExecError, Executor, Finish, LiveWorld, ReplanReason};
use obtea_scenario::{ActionId, Literal, Scenario, State};
use std::path::PathBuf;

fn cafe() -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/cafe.toml");
    Scenario::from_file(p).unwrap()
}

/// The scenario's semantics, with a hook that may change the state after each action and a
/// number of failures to inject first.
struct Scripted<'s, F> {
    sc: &'s Scenario,
    state: State,
    fail_first: u32,
    after: F,
    calls: u32,
}

impl<'s, F: FnMut(u32, &Scenario, &mut State) -> Result<(), Offline>> Scripted<'s, F> {
    /// A world at `sc`'s initial state whose first `fail_first` actions fail; `after` runs after
    /// each action.
    fn new(sc: &'s Scenario, fail_first: u32, after: F) -> Self {
        Scripted {
            sc,
            state: sc.initial_state.clone(),
            fail_first,
            after,
            calls: 0,
        }
    }
}

#[derive(Debug, thiserror::Error)]
#[error("sensor offline")]
struct Offline;

impl<F: FnMut(u32, &Scenario, &mut State) -> Result<(), Offline>> LiveWorld for Scripted<'_, F> {
    type Error = Offline;
    fn observe(&mut self) -> Result<State, Offline> {
        Ok(self.state.clone())
    }
    fn act(&mut self, a: ActionId) -> Result<Status, Offline> {
        self.calls += 1;
        if self.fail_first > 0 {
            self.fail_first -= 1;
            return Ok(Status::Failure);
        }
        let act = &self.sc.actions[a as usize];
        if !act.applicable(&self.state) {
            return Ok(Status::Failure);
        }
        act.apply(&mut self.state);
        (self.after)(self.calls, self.sc, &mut self.state)?;
        Ok(Status::Success)
    }
}

struct Check<'a>(&'a State);
impl World for Check<'_> {
    fn check(&mut self, l: Literal) -> bool {
        self.0.literal_holds(l)
    }
    fn act(&mut self, _: ActionId) -> Status {
        Status::Running
    }
}

fn fails_on(tree: &Node, s: &State) -> bool {
    tick(tree, &mut Check(s), &mut TickCounters::default()) == Status::Failure
}

#[test]
fn replans_only_when_the_old_tree_fails_on_the_observed_state() {
    let sc = cafe();
    let goal = sc.parse_goal("On(Coffee,Table1) & Active(AC)").unwrap();
    let coffee_on = sc.atom_by_name("On(Coffee,Table1)").unwrap() as usize;
    // Once the coffee is on the table it vanishes (once): no condition covers that state.
    let mut removed = false;
    let mut w = Scripted::new(&sc, 0, |_, _: &Scenario, s: &mut State| {
        if !removed && s.0.contains(coffee_on) {
            s.0.set(coffee_on, false);
            removed = true;
        }
        Ok(())
    });
    let mut ex = Executor::new(&sc, &goal, ExecConfig::default());
    let mut trees: Vec<Node> = Vec::new();
    let mut replans = 0;
    loop {
        let before = w.state.clone();
        let old = ex.tree().cloned();
        let mut saw = Vec::new();
        let f = ex
            .step(&mut w, &mut |e: &Event| saw.push(e.clone()))
            .unwrap();
        for e in &saw {
            if let Event::Replan { reason, .. } = e {
                if *reason == ReplanReason::NoConditionHolds {
                    replans += 1;
                    assert!(fails_on(old.as_ref().unwrap(), &before));
                }
            }
        }
        if let Some(t) = ex.tree() {
            trees.push(t.clone());
        }
        if let Some(f) = f {
            assert_eq!(f, Finish::Success);
            break;
        }
        // No replan on this step: the tree that ran is the one that was there.
        if !saw.iter().any(|e| matches!(e, Event::Replan { .. })) {
            assert_eq!(old.as_ref(), ex.tree());
        }
    }
    assert_eq!(replans, 1);
    assert_eq!(ex.report().replans, 1);
    assert!(goal.subgoals(sc.n_atoms())[0].holds_in(&w.state));
}

#[test]
fn retry_bound_then_replan() {
    let sc = cafe();
    let goal = sc.parse_goal("Active(AC)").unwrap();
    for (fails, bound, replans) in [(2, 2, 0), (3, 2, 1), (1, 0, 1), (6, 2, 2)] {
        let mut w = Scripted::new(&sc, fails, |_, _: &Scenario, _: &mut State| Ok(()));
        let cfg = ExecConfig {
            retry_bound: bound,
            ..Default::default()
        };
        let r = Executor::new(&sc, &goal, cfg).run(&mut w, |_| {}).unwrap();
        assert_eq!(r.finish, Some(Finish::Success), "{fails} {bound}");
        assert_eq!(r.replans, replans, "{fails} failures, bound {bound}");
        assert_eq!(r.action_failures, fails as u64);
    }
}

#[test]
fn bounds_preemption_and_errors() {
    let sc = cafe();
    let goal = sc.parse_goal("On(Coffee,Table1)").unwrap();
    let quiet = |_, _: &Scenario, _: &mut State| Ok(());
    // Tick bound.
    let mut w = Scripted::new(&sc, 0, quiet);
    let cfg = ExecConfig {
        max_ticks: 2,
        ..Default::default()
    };
    let r = Executor::new(&sc, &goal, cfg).run(&mut w, |_| {}).unwrap();
    assert_eq!(r.finish, Some(Finish::TickLimit));
    // Replan bound: every action fails.
    let mut w = Scripted::new(&sc, u32::MAX, quiet);
    let cfg = ExecConfig {
        retry_bound: 0,
        max_replans: 4,
        ..Default::default()
    };
    let r = Executor::new(&sc, &goal, cfg).run(&mut w, |_| {}).unwrap();
    assert_eq!((r.finish, r.replans), (Some(Finish::ReplanLimit), 4));
    // Preemption: after one step the goal changes; the new one is reached.
    let mut w = Scripted::new(&sc, 0, quiet);
    let mut ex = Executor::new(&sc, &goal, ExecConfig::default());
    assert_eq!(ex.step(&mut w, &mut |_| {}).unwrap(), None);
    let ac = sc.parse_goal("Active(AC)").unwrap();
    ex.set_goal(&ac);
    let mut changed = false;
    let r = ex
        .run(&mut w, |e| {
            changed |= matches!(e, Event::GoalChanged { .. })
        })
        .unwrap();
    assert!(changed && r.finish == Some(Finish::Success) && r.goal_changes == 1);
    assert!(ac.subgoals(sc.n_atoms())[0].holds_in(&w.state));
    assert!(matches!(
        ex.step(&mut w, &mut |_| {}),
        Err(ExecError::Finished(Finish::Success))
    ));
    // A world error ends the run with that error.
    let mut w = Scripted::new(
        &sc,
        0,
        |n, _: &Scenario, _: &mut State| if n == 2 { Err(Offline) } else { Ok(()) },
    );
    let e = Executor::new(&sc, &goal, ExecConfig::default())
        .run(&mut w, |_| {})
        .unwrap_err();
    assert!(
        matches!(e, ExecError::World(_)) && e.to_string().contains("sensor offline"),
        "{e}"
    );
}
