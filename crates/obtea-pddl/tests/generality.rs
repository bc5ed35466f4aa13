//! Regressions from IPC domains outside the repository (each PDDL text here is written for the
//! test, never copied from the competition files): syntax those files use that the fragment
//! must read, and constructs beyond it that must be refused at their location.

use obtea_pddl::*;

fn import(d: &str, p: &str) -> Result<Imported, PddlError> {
    to_scenario(&parse_domain("d.pddl", d)?, &parse_problem("p.pddl", p)?)
}

/// The cost the default PDDL planner finds from the start state.
fn optimal_cost(imp: &Imported) -> u64 {
    let sc = &imp.scenario;
    let cfg = obtea_planner::PlannerConfig {
        algorithm: obtea_planner::Algorithm::PDDL_DEFAULT,
        ..Default::default()
    };
    obtea_planner::plan(
        sc,
        &imp.goal.subgoals(sc.n_atoms()),
        &sc.initial_state,
        &cfg,
    )
    .unwrap()
    .cost
}

fn action_names(imp: &Imported) -> Vec<&str> {
    let mut v: Vec<&str> = imp
        .scenario
        .actions
        .iter()
        .map(|a| a.name.as_str())
        .collect();
    v.sort_unstable();
    v
}

/// A variable glued to the predicate name, `(ready?x)`, is `(ready ?x)` (Fast Downward reads it
/// so, and an IPC 2002 domain writes it); before, `ready?x` was one symbol and the domain was
/// refused as an invalid predicate name.
#[test]
fn a_variable_glued_to_a_name_is_its_own_symbol() {
    let d = "(define (domain glue)
      (:predicates (ready ?x) (done ?x) (link ?x ?y))
      (:action go :parameters (?x?y)
        :precondition (and (ready?x) (link ?x?y))
        :effect (and (done?y) (not (ready ?x)))))";
    let p = "(define (problem g) (:domain glue) (:objects a b c)
      (:init (ready a) (link a b) (link b c)) (:goal (done b)))";
    let imp = import(d, p).unwrap();
    assert_eq!(action_names(&imp), ["go(a,b)"]);
    let a = &imp.scenario.actions[0];
    let atom = |n: &str| imp.scenario.atom_by_name(n).unwrap();
    assert!(a.add.contains(atom("done(b)")) && a.del.contains(atom("ready(a)")));
}

/// A file that starts with a UTF-8 byte-order mark reads as without it (it was `expected (`).
#[test]
fn a_byte_order_mark_is_skipped() {
    let d = "\u{feff}(define (domain bom) (:predicates (p)) (:action a :effect (p)))";
    let p = "\u{feff}(define (problem b) (:domain bom) (:goal (p)))";
    let imp = import(d, p).unwrap();
    assert_eq!(action_names(&imp), ["a"]);
}

/// PDDL 1.2 axioms and `:vars` are constructs beyond the fragment (they were reported as
/// unknown syntax): refused as unsupported, where they are written.
#[test]
fn pddl_1_2_axioms_and_vars_are_unsupported_not_malformed() {
    let cases = [
        (
            "(define (domain d) (:predicates (p ?x) (q ?x))\n (:axiom :vars (?x) :context (p ?x) :implies (q ?x)))",
            "d.pddl:2:2: `:axiom` is not supported",
        ),
        (
            "(define (domain d) (:predicates (p ?x) (q ?x))\n (:action a :parameters (?x) :vars (?y) :precondition (p ?y) :effect (q ?x)))",
            "d.pddl:2:30: `:vars` is not supported",
        ),
    ];
    for (text, want) in cases {
        let e = parse_domain("d.pddl", text).expect_err(want);
        assert!(e.to_string().starts_with(want), "{e} / {want}");
        assert_eq!(e.kind, PddlErrorKind::Unsupported, "{e:?}");
    }
}

/// Cost values written with a zero fraction of any length (`5.000`) are integers; before, only
/// `.0` was read and `5.000` was refused. A non-zero fraction stays an error at the value.
#[test]
fn costs_with_a_zero_fraction_are_integers() {
    let d = "(define (domain c) (:requirements :typing :action-costs)
      (:types part) (:constants natural - part)
      (:predicates (done ?p - part)) (:functions (total-cost) - number (cost ?p - part) - number)
      (:action work :parameters (?p - part) :precondition (not (done natural))
        :effect (and (done ?p) (increase (total-cost) (cost ?p)))))";
    let p = |v: &str| {
        format!(
            "(define (problem q) (:domain c) (:objects a - part natural - part)
             (:init (= (cost a) {v}) (= (cost natural) 1))
             (:goal (done a)) (:metric minimize (total-cost)))"
        )
    };
    let imp = import(d, &p("5.000")).unwrap();
    let a = imp
        .scenario
        .actions
        .iter()
        .find(|a| a.name == "work(a)")
        .unwrap();
    assert_eq!(a.cost, 5);
    let Err(e) = import(d, &p("5.5")) else {
        panic!("a fractional cost was accepted")
    };
    assert!(
        e.to_string()
            .starts_with("p.pddl:2:33: `5.5` is not a cost"),
        "{e}"
    );
}

/// A ground action that changes no state — its adds are among its preconditions and what it
/// deletes it adds again (an add wins), as `drive(t, l, l)` or `move(c, x, x)` in IPC domains
/// whose parameters may coincide — is dropped, as Fast Downward's translator drops it; an action
/// that deletes something it does not add again, or adds something new, stays. The optimal cost
/// is unchanged (only self-loops go).
#[test]
fn actions_that_change_no_state_are_dropped() {
    let d = "(define (domain loops) (:requirements :typing :action-costs)
      (:types place)
      (:predicates (at ?p - place) (road ?a ?b - place) (seen ?p - place))
      (:functions (total-cost) - number)
      (:action drive :parameters (?a ?b - place)
        :precondition (and (at ?a) (road ?a ?b))
        :effect (and (not (at ?a)) (at ?b) (increase (total-cost) 2)))
      (:action look :parameters (?a - place)
        :precondition (and (at ?a) (seen ?a))
        :effect (seen ?a))
      (:action forget :parameters (?a - place)
        :precondition (seen ?a)
        :effect (and (not (seen ?a)) (seen ?a) (not (at ?a)))))";
    let p = "(define (problem l) (:domain loops) (:objects x y - place)
      (:init (at x) (seen x) (road x x) (road x y) (road y y) (= (total-cost) 0))
      (:goal (at y)) (:metric minimize (total-cost)))";
    let imp = import(d, p).unwrap();
    // drive(x,x) and drive(y,y) re-add what they delete; look(x) only re-adds its precondition;
    // forget(x) deletes at(x), which it does not add again, so it changes the state.
    assert_eq!(action_names(&imp), ["drive(x,y)", "forget(x)"]);
    assert_eq!(imp.stats.ground_actions, 2);
    assert_eq!(optimal_cost(&imp), 2);
}

/// A predicate that holds for one value per object in every reachable state — a car is `on` one
/// segment: each move deletes the car's segment and adds another — makes a ground action that
/// requires the same car on two segments impossible; such actions (here `swap(c, c, …)`) are
/// dropped, as Fast Downward drops operators with mutex preconditions. When an action can put a
/// car on a second segment without leaving the first (`clone`), `on` is no such invariant and
/// nothing is dropped for it; the optimal cost is the same either way.
#[test]
fn actions_with_mutually_exclusive_preconditions_are_dropped() {
    let d = |extra: &str| {
        format!(
            "(define (domain belt) (:requirements :typing :action-costs)
      (:types car seg)
      (:predicates (on ?c - car ?s - seg) (done ?c - car) (next ?a ?b - seg))
      (:functions (total-cost) - number)
      (:action swap :parameters (?c1 ?c2 - car ?s1 ?s2 - seg)
        :precondition (and (on ?c1 ?s1) (on ?c2 ?s2) (next ?s1 ?s2))
        :effect (and (not (on ?c1 ?s1)) (not (on ?c2 ?s2)) (on ?c1 ?s2) (on ?c2 ?s1)
                     (done ?c1) (increase (total-cost) 1)))
      {extra})"
        )
    };
    let p = "(define (problem b) (:domain belt) (:objects x y - car s t - seg)
      (:init (on x s) (on y t) (next s t) (next t s) (= (total-cost) 0))
      (:goal (and (done x) (done y))) (:metric minimize (total-cost)))";
    let imp = import(&d(""), p).unwrap();
    // swap(c,c,s,t) would need car c on both s and t.
    assert_eq!(
        action_names(&imp),
        [
            "swap(x,y,s,t)",
            "swap(x,y,t,s)",
            "swap(y,x,s,t)",
            "swap(y,x,t,s)"
        ]
    );
    assert_eq!(optimal_cost(&imp), 2);
    let clone = "(:action clone :parameters (?c - car ?s ?t - seg)
        :precondition (and (on ?c ?s) (next ?s ?t)) :effect (and (on ?c ?t) (increase (total-cost) 5)))";
    let imp = import(&d(clone), p).unwrap();
    assert!(imp.scenario.action_by_name("swap(x,x,s,t)").is_some());
    assert_eq!(optimal_cost(&imp), 2);
}

/// The invariant must hold in the initial state: with a car on two segments at the start, the
/// action needing it there is kept (and is what reaches the goal).
#[test]
fn an_invariant_the_initial_state_breaks_drops_nothing() {
    let d = "(define (domain belt) (:requirements :typing)
      (:types car seg)
      (:predicates (on ?c - car ?s - seg) (done ?c - car) (next ?a ?b - seg))
      (:action step :parameters (?c - car ?s1 ?s2 - seg)
        :precondition (and (on ?c ?s1) (next ?s1 ?s2)) :effect (and (not (on ?c ?s1)) (on ?c ?s2)))
      (:action stretch :parameters (?c - car ?s1 ?s2 - seg)
        :precondition (and (on ?c ?s1) (on ?c ?s2) (next ?s1 ?s2)) :effect (done ?c)))";
    let p = "(define (problem b) (:domain belt) (:objects x - car s t - seg)
      (:init (on x s) (on x t) (next s t)) (:goal (done x)))";
    let imp = import(d, p).unwrap();
    assert!(imp.scenario.action_by_name("stretch(x,s,t)").is_some());
}
