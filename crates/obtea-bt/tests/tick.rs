//! Tick semantics and counters of the engine, on a two-lamp scenario built in code.

use obtea_bt::{simulate, tick, FnWorld, Node, SimOutcome, Status, SymbolicWorld, TickCounters};
use obtea_scenario::{Literal, Scenario, ScenarioBuilder};

fn lamps() -> Scenario {
    let mut b = ScenarioBuilder::new("lamps");
    b.add_type("Lamp", &["L1", "L2"]);
    b.add_predicate("On", &["Lamp"]);
    b.add_action("TurnOn(L1)", &["~On(L1)"], &["On(L1)"], &[], 2);
    b.add_action("TurnOn(L2)", &["~On(L2)"], &["On(L2)"], &[], 3);
    b.add_action("TurnOff(L1)", &["On(L1)"], &[], &["On(L1)"], 1);
    b.initial(&[]);
    b.finish().unwrap()
}

fn lit(sc: &Scenario, atom: &str, positive: bool) -> Literal {
    Literal {
        atom: sc.atom_by_name(atom).unwrap(),
        positive,
    }
}

fn act(sc: &Scenario, name: &str) -> Node {
    Node::Action(sc.action_by_name(name).unwrap())
}

/// Ticks once from the initial state; the status and the counters.
fn tick_once(sc: &Scenario, n: &Node) -> (Status, TickCounters) {
    let mut w = SymbolicWorld::new(sc, sc.initial_state.clone());
    let mut c = TickCounters::default();
    (tick(n, &mut w, &mut c), c)
}

#[test]
fn sequence_returns_the_first_non_success_and_fallback_the_first_non_failure() {
    let sc = lamps();
    let off1 = Node::Condition(vec![lit(&sc, "On(L1)", false)]);
    let on1 = Node::Condition(vec![lit(&sc, "On(L1)", true)]);
    assert_eq!(
        tick_once(&sc, &Node::sequence(vec![off1.clone(), on1.clone()])).0,
        Status::Failure
    );
    assert_eq!(
        tick_once(&sc, &Node::sequence(vec![off1.clone(), off1.clone()])).0,
        Status::Success
    );
    assert_eq!(
        tick_once(&sc, &Node::fallback(vec![on1.clone(), on1.clone()])).0,
        Status::Failure
    );
    assert_eq!(
        tick_once(&sc, &Node::fallback(vec![on1.clone(), off1.clone()])).0,
        Status::Success
    );
    // An action that runs stops both composites with Running.
    let running = Node::sequence(vec![off1.clone(), act(&sc, "TurnOn(L1)"), on1.clone()]);
    let (st, c) = tick_once(&sc, &running);
    assert_eq!(st, Status::Running);
    assert_eq!(c.action_ticks, 1);
    assert_eq!(
        c.condition_node_ticks, 1,
        "the condition after the running action is not ticked"
    );
    // Empty composites: Sequence of nothing succeeds, Fallback of nothing fails.
    assert_eq!(tick_once(&sc, &Node::sequence(vec![])).0, Status::Success);
    assert_eq!(tick_once(&sc, &Node::fallback(vec![])).0, Status::Failure);
}

#[test]
fn inverter_swaps_success_and_failure_and_keeps_running() {
    let sc = lamps();
    let on1 = Node::Condition(vec![lit(&sc, "On(L1)", true)]);
    assert_eq!(
        tick_once(&sc, &Node::Inverter(Box::new(on1.clone()))).0,
        Status::Success
    );
    assert_eq!(
        tick_once(&sc, &Node::Inverter(Box::new(Node::Condition(vec![])))).0,
        Status::Failure
    );
    assert_eq!(
        tick_once(&sc, &Node::Inverter(Box::new(act(&sc, "TurnOn(L1)")))).0,
        Status::Running
    );
}

#[test]
fn condition_counters_short_circuit_and_paper_count() {
    let sc = lamps();
    // On(L1) is false first: one literal evaluated, but the paper counts both.
    let c = Node::Condition(vec![lit(&sc, "On(L1)", true), lit(&sc, "On(L2)", false)]);
    let (st, k) = tick_once(&sc, &c);
    assert_eq!(st, Status::Failure);
    assert_eq!(
        (
            k.condition_ticks,
            k.paper_condition_ticks,
            k.condition_node_ticks,
            k.ticks
        ),
        (1, 2, 1, 1)
    );
    assert_eq!(
        tick_once(&sc, &Node::Condition(vec![])).0,
        Status::Success,
        "the empty conjunction holds"
    );
}

#[test]
fn simulation_applies_effects_until_success() {
    let sc = lamps();
    // Fallback(On(L1) & On(L2), Seq(~On(L1), TurnOn(L1)), Seq(~On(L2), TurnOn(L2)))
    let goal = Node::Condition(vec![lit(&sc, "On(L1)", true), lit(&sc, "On(L2)", true)]);
    let tree = Node::fallback(vec![
        goal,
        Node::sequence(vec![
            Node::Condition(vec![lit(&sc, "On(L1)", false)]),
            act(&sc, "TurnOn(L1)"),
        ]),
        Node::sequence(vec![
            Node::Condition(vec![lit(&sc, "On(L2)", false)]),
            act(&sc, "TurnOn(L2)"),
        ]),
    ]);
    let r = simulate(&tree, &sc, sc.initial_state.clone(), 10);
    assert_eq!(r.outcome, SimOutcome::Success);
    let names: Vec<&str> = r
        .actions
        .iter()
        .map(|&a| sc.actions[a as usize].name.as_str())
        .collect();
    assert_eq!(names, ["TurnOn(L1)", "TurnOn(L2)"]);
    assert_eq!(r.cost, 5);
    assert_eq!(r.counters.ticks, 3);
    assert!(r.final_state.contains(sc.atom_by_name("On(L2)").unwrap()));
}

#[test]
fn simulation_stops_at_the_step_limit_and_reports_inapplicable_actions() {
    let sc = lamps();
    // Toggling L1 forever never succeeds.
    let toggle = Node::fallback(vec![
        Node::sequence(vec![
            Node::Condition(vec![lit(&sc, "On(L1)", true)]),
            act(&sc, "TurnOff(L1)"),
        ]),
        act(&sc, "TurnOn(L1)"),
    ]);
    let r = simulate(&toggle, &sc, sc.initial_state.clone(), 7);
    assert_eq!(r.outcome, SimOutcome::StepLimit);
    assert_eq!(r.actions.len(), 7);
    // TurnOff(L1) while L1 is off: its precondition fails, the tick fails, and it is reported.
    let r = simulate(&act(&sc, "TurnOff(L1)"), &sc, sc.initial_state.clone(), 7);
    assert_eq!(r.outcome, SimOutcome::Failure);
    assert_eq!(r.inapplicable, sc.action_by_name("TurnOff(L1)"));
    assert!(r.actions.is_empty());
}

#[test]
fn callbacks_drive_the_tree_like_a_robot() {
    let sc = lamps();
    let on1 = sc.atom_by_name("On(L1)").unwrap();
    let tree = Node::fallback(vec![
        Node::Condition(vec![lit(&sc, "On(L1)", true)]),
        act(&sc, "TurnOn(L1)"),
    ]);
    // The "robot" needs two ticks to switch the lamp on.
    let lamp_on = std::cell::Cell::new(false);
    let mut calls = 0;
    let mut log = Vec::new();
    let mut counters = TickCounters::default();
    let mut status = Status::Running;
    while status == Status::Running && counters.ticks < 10 {
        let mut world = FnWorld {
            check: |l: Literal| (l.atom == on1 && lamp_on.get()) == l.positive,
            act: |a| {
                calls += 1;
                log.push(a);
                if calls == 2 {
                    lamp_on.set(true);
                    Status::Success
                } else {
                    Status::Running
                }
            },
        };
        status = tick(&tree, &mut world, &mut counters);
    }
    assert_eq!(status, Status::Success);
    assert_eq!(
        counters.ticks, 2,
        "tick 1: the action runs; tick 2: it succeeds, so the Fallback does"
    );
    assert_eq!(log.len(), 2);
}
