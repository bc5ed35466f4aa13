//! ADL import, construct by construct, on small hand-written tasks: the optimal cost the planner
//! finds on the compiled task equals the one a brute-force search over the original task finds
//! (breadth-first over action sequences, each replayed by `validate_plan`'s ADL semantics, so
//! the compilation is checked against code that does not share it), and the planned tree,
//! simulated from the start state, is a valid plan of the original task.

use obtea_bt::simulate;
use obtea_pddl::*;
use obtea_planner::{plan, Algorithm, PlannerConfig};

fn parsed(domain: &str, problem: &str) -> (Domain, Problem) {
    (
        parse_domain("d.pddl", domain).unwrap(),
        parse_problem("p.pddl", problem).unwrap(),
    )
}

/// Every name `schema(o1,…)` over every object for every parameter (the validator rejects the
/// ill-typed ones).
fn candidate_actions(d: &Domain, pr: &Problem) -> Vec<String> {
    let objs: Vec<String> = d
        .constants
        .iter()
        .chain(&pr.objects)
        .map(|o| o.name.clone())
        .collect();
    let mut out = vec![];
    for a in &d.actions {
        let mut tuples: Vec<Vec<String>> = vec![vec![]];
        for _ in &a.params {
            tuples = tuples
                .into_iter()
                .flat_map(|t| {
                    objs.iter().map(move |o| {
                        let mut t = t.clone();
                        t.push(o.clone());
                        t
                    })
                })
                .collect();
        }
        for t in tuples {
            out.push(ast::ground_name(&a.name, &t));
        }
    }
    out
}

/// The fewest actions reaching the goal on the original task (unit costs), up to `max_len`.
fn brute_force_optimum(d: &Domain, pr: &Problem, max_len: usize) -> Option<u64> {
    let names = candidate_actions(d, pr);
    let mut frontier: Vec<Vec<String>> = vec![vec![]];
    for len in 0..=max_len {
        let mut next = vec![];
        for plan in &frontier {
            match validate_plan(d, pr, plan) {
                Ok(_) => return Some(len as u64),
                Err(PlanInvalid::GoalNotReached) => {
                    for n in &names {
                        let mut p = plan.clone();
                        p.push(n.clone());
                        next.push(p);
                    }
                }
                Err(_) => {}
            }
        }
        frontier = next;
    }
    None
}

/// Plans the compiled task with both optimal planners; checks the simulated tree against the
/// original task and returns its cost.
fn planned_cost(d: &Domain, pr: &Problem, opt: &GroundOptions) -> u64 {
    let imp = to_scenario_with(d, pr, opt).unwrap();
    let sc = &imp.scenario;
    let subgoals = imp.goal.subgoals(sc.n_atoms());
    let mut costs = vec![];
    for algorithm in [Algorithm::Obtea, Algorithm::PDDL_DEFAULT] {
        let cfg = PlannerConfig {
            algorithm,
            ..Default::default()
        };
        let r = plan(sc, &subgoals, &sc.initial_state, &cfg).unwrap();
        let sim = simulate(&r.tree, sc, sc.initial_state.clone(), 10_000);
        let actions: Vec<String> = sim
            .actions
            .iter()
            .map(|&a| sc.actions[a as usize].name.clone())
            .collect();
        assert_eq!(validate_plan(d, pr, &actions), Ok(r.cost), "{actions:?}");
        assert_eq!(sim.cost, r.cost);
        costs.push(r.cost);
    }
    assert_eq!(costs[0], costs[1]);
    costs[0]
}

/// Every ADL action with more than one case kept with its conditional effects, so the task is
/// planned at import (`native.rs`) and the scenario holds the plan's specialised steps.
const NATIVE: GroundOptions = GroundOptions {
    max_variants: 1,
    ..GroundOptions::DEFAULT
};

/// The optimum found compiled and kept native equals the brute-force one.
fn action_names(sc: &obtea_scenario::Scenario) -> Vec<&str> {
    sc.actions.iter().map(|a| a.name.as_str()).collect()
}

fn same_optimum(domain: &str, problem: &str, max_len: usize) -> u64 {
    let (d, pr) = parsed(domain, problem);
    let want = brute_force_optimum(&d, &pr, max_len).expect("solvable within max_len");
    assert_eq!(planned_cost(&d, &pr, &GroundOptions::default()), want);
    assert_eq!(planned_cost(&d, &pr, &NATIVE), want, "kept native");
    want
}

const LAMPS: &str = "(define (domain lamps) (:requirements :adl)
 (:types lamp room)
 (:predicates (on ?l - lamp) (in ?l - lamp ?r - room) (left ?r - room) (fixed ?l - lamp))
 (:action switch :parameters (?l - lamp)
   :effect (and (when (on ?l) (not (on ?l))) (when (not (on ?l)) (on ?l))))
 (:action fix :parameters (?l - lamp)
   :precondition (or (on ?l) (exists (?m - lamp) (and (not (= ?m ?l)) (fixed ?m))))
   :effect (fixed ?l))
 (:action leave :parameters (?r - room)
   :precondition (and (forall (?l - lamp) (imply (in ?l ?r) (not (on ?l))))
                      (not (and (fixed a) (not (fixed b)))))
   :effect (left ?r)))";

#[test]
fn toggles_quantifiers_disjunctions_and_implications_keep_the_optimum() {
    // a is on; fixing needs a lit lamp or another fixed one; leaving needs the room's lamps
    // off and not (a fixed without b).
    let p = "(define (problem p) (:domain lamps) (:objects a b c - lamp r s - room)
     (:init (on a) (in a r) (in b r) (in c s))
     (:goal (and (left r) (fixed a))))";
    assert_eq!(same_optimum(LAMPS, p, 5), 4);
}

const ELEVATOR: &str = "(define (domain lift) (:requirements :adl)
 (:types person floor)
 (:predicates (at ?f - floor) (origin ?p - person ?f - floor) (dest ?p - person ?f - floor)
              (boarded ?p - person) (served ?p - person) (above ?a - floor ?b - floor))
 (:action stop :parameters (?f - floor) :precondition (at ?f)
   :effect (forall (?p - person)
     (and (when (and (boarded ?p) (dest ?p ?f)) (and (not (boarded ?p)) (served ?p)))
          (when (and (origin ?p ?f) (not (served ?p))) (boarded ?p)))))
 (:action move :parameters (?a - floor ?b - floor) :precondition (and (at ?a) (above ?a ?b))
   :effect (and (not (at ?a)) (at ?b))))";

#[test]
fn universal_conditional_effects_keep_the_optimum() {
    let p = "(define (problem p) (:domain lift) (:objects x y z - person f0 f1 f2 - floor)
     (:init (at f0) (above f0 f1) (above f1 f2) (above f2 f0) (above f1 f0)
            (origin x f0) (dest x f2) (origin y f1) (dest y f0) (origin z f2) (dest z f1))
     (:goal (forall (?p - person) (served ?p))))";
    assert_eq!(same_optimum(ELEVATOR, p, 10), 9);
}

const NETWORK: &str = "(define (domain net) (:requirements :adl :derived-predicates)
 (:types node)
 (:predicates (link ?a - node ?b - node) (open ?a - node ?b - node) (reach ?a - node ?b - node)
              (cut ?a - node) (src ?a - node) (lit ?a - node))
 (:derived (reach ?a - node ?b - node)
   (or (and (link ?a ?b) (open ?a ?b))
       (exists (?c - node) (and (link ?a ?c) (open ?a ?c) (reach ?c ?b)))))
 (:derived (lit ?a - node) (exists (?s - node) (and (src ?s) (reach ?s ?a))))
 (:derived (cut ?a - node) (and (not (lit ?a)) (not (src ?a))))
 (:action open :parameters (?a - node ?b - node) :precondition (and (link ?a ?b) (not (open ?a ?b)))
   :effect (open ?a ?b))
 (:action close :parameters (?a - node ?b - node) :precondition (open ?a ?b)
   :effect (not (open ?a ?b))))";

#[test]
fn recursive_and_negated_derived_predicates_keep_the_optimum() {
    // A chain s→a→b→c with a shortcut s→c that is open: light b while c is cut off.
    let p = "(define (problem p) (:domain net) (:objects s a b c - node)
     (:init (src s) (link s a) (link a b) (link b c) (link s c) (open s c) (open b c))
     (:goal (and (lit b) (cut c))))";
    assert_eq!(same_optimum(NETWORK, p, 5), 4);
}

/// NETWORK with each disjunction written as separate rules, as many IPC domains do
/// (optical-telegraphs, philosophers): other variable names, and one rule whose parameter is of
/// a narrower type than the declaration's.
const NETWORK_RULES: &str = "(define (domain net) (:requirements :adl :derived-predicates)
 (:types node - object hub - node)
 (:predicates (link ?a - node ?b - node) (open ?a - node ?b - node) (reach ?a - node ?b - node)
              (cut ?a - node) (src ?a - node) (lit ?a - node))
 (:derived (reach ?a - node ?b - node) (and (link ?a ?b) (open ?a ?b)))
 (:derived (reach ?x - node ?y - node)
   (exists (?c - node) (and (link ?x ?c) (open ?x ?c) (reach ?c ?y))))
 (:derived (lit ?n - node) (exists (?s - node) (and (src ?s) (reach ?s ?n))))
 (:derived (lit ?h - hub) (src ?h))
 (:derived (cut ?a - node) (and (not (lit ?a)) (not (src ?a))))
 (:action open :parameters (?a - node ?b - node) :precondition (and (link ?a ?b) (not (open ?a ?b)))
   :effect (open ?a ?b))
 (:action close :parameters (?a - node ?b - node) :precondition (open ?a ?b)
   :effect (not (open ?a ?b))))";

#[test]
fn several_rules_for_one_derived_predicate_are_their_disjunction() {
    let p = "(define (problem p) (:domain net) (:objects s a b c - node)
     (:init (src s) (link s a) (link a b) (link b c) (link s c) (open s c) (open b c))
     (:goal (and (lit b) (cut c))))";
    assert_eq!(same_optimum(NETWORK_RULES, p, 5), 4);
    // `lit ?h - hub` applies to hubs only: a source that is a plain node is lit only by a
    // path to itself, a source hub is lit at once.
    let node = "(define (problem p) (:domain net) (:objects s - node t - hub)
     (:init (src s) (link s t) (link t s)) (:goal (and (lit s))))";
    assert_eq!(same_optimum(NETWORK_RULES, node, 4), 2);
    let hub = "(define (problem p) (:domain net) (:objects s - hub t - node)
     (:init (src s) (link s t) (link t s)) (:goal (and (lit s))))";
    assert_eq!(same_optimum(NETWORK_RULES, hub, 4), 0);
}

#[test]
fn the_compiled_variants_carry_the_conditions_and_names() {
    let p = "(define (problem p) (:domain lamps) (:objects a b - lamp r - room)
     (:init (on a) (in a r)) (:goal (left r)))";
    let (d, pr) = parsed(LAMPS, p);
    let imp = to_scenario(&d, &pr).unwrap();
    let names = action_names(&imp.scenario);
    // switch(a) is on→off or off→on; fix(b)'s `or` and leave(r)'s negated `and` give two
    // disjuncts each.
    for n in [
        "switch(a)#1",
        "switch(a)#2",
        "fix(b)#1",
        "fix(b)#2",
        "leave(r)#1",
    ] {
        assert!(names.contains(&n), "{n} not in {names:?}");
    }
    assert_eq!(
        validate_plan(&d, &pr, &["switch(a)#2", "leave(r)#1"]),
        Ok(2)
    );
    assert!(matches!(
        validate_plan(&d, &pr, &["leave(r)"]),
        Err(PlanInvalid::NotApplicable { step: 1, .. })
    ));
}

#[test]
fn bad_adl_is_refused_at_its_location() {
    let cases = [
        (
            "(define (domain d) (:predicates (p) (q))
 (:derived (p) (not (q))) (:derived (q) (not (p))) (:action a :effect (and)))",
            "not stratified",
        ),
        (
            "(define (domain d) (:predicates (p ?x))
 (:action a :parameters (?x) :precondition (forall (?y) (p ?z)) :effect (p ?x)))",
            "d.pddl:2:57: variable `?z` is not bound in `a`",
        ),
        (
            "(define (domain d) (:predicates (p ?x) (q))
 (:derived (p ?x) (q)) (:action a :parameters (?x) :effect (p ?x)))",
            "changes the derived predicate",
        ),
    ];
    let p = "(define (problem p) (:domain d) (:objects o) (:init) (:goal (and)))";
    for (domain, want) in cases {
        let e = parse_domain("d.pddl", domain)
            .and_then(|d| to_scenario(&d, &parse_problem("p.pddl", p).unwrap()).map(|_| ()))
            .unwrap_err();
        assert!(e.to_string().contains(want), "{e}");
        assert!(e.line.is_some(), "{e}");
    }
}

#[test]
fn too_many_effect_cases_are_kept_native() {
    // Eight independent toggles on one ground action: 256 cases.
    let d = "(define (domain t) (:requirements :adl) (:predicates (on ?x) (done))
 (:action flip :effect (and (done) (forall (?x) (and (when (on ?x) (not (on ?x)))
                                                     (when (not (on ?x)) (on ?x)))))))";
    let p = "(define (problem p) (:domain t) (:objects a b c e f g h i) (:init) (:goal (done)))";
    let (d, pr) = parsed(d, p);
    let opt = GroundOptions {
        max_variants: 100,
        ..Default::default()
    };
    let imp = to_scenario_with(&d, &pr, &opt).unwrap();
    assert_eq!(imp.stats.conditional_actions, 1);
    assert_eq!(imp.stats.conditional_expanded, Some(1));
    // The one step of the plan, specialised to the initial state: every `on` false there.
    let names = action_names(&imp.scenario);
    assert_eq!(names, ["flip"]);
    assert_eq!(planned_cost(&d, &pr, &opt), 1);
    assert!(imp.scenario.description.contains("conditional effects"));
    let imp = to_scenario(&d, &pr).unwrap();
    assert_eq!(imp.stats.conditional_actions, 0);
    assert_eq!(imp.scenario.actions.len(), 256);
}

#[test]
fn a_goal_over_the_dnf_cap_is_planned_as_a_formula() {
    // Three independent choices: 8 DNF terms against a cap of 4.
    let d = "(define (domain s) (:requirements :adl) (:predicates (p ?x) (q ?x))
 (:action set :parameters (?x) :precondition (not (q ?x)) :effect (p ?x))
 (:action block :parameters (?x) :effect (q ?x)))";
    let p = "(define (problem p) (:domain s) (:objects a1 a2 b1 b2 c1 c2) (:init (q a1))
 (:goal (and (or (p a1) (p a2)) (or (p b1) (p b2)) (or (p c1) (p c2)))))";
    let (d, pr) = parsed(d, p);
    let opt = GroundOptions {
        max_dnf_terms: 4,
        ..Default::default()
    };
    let imp = to_scenario_with(&d, &pr, &opt).unwrap();
    assert!(imp.stats.planned_at_import);
    assert_eq!(imp.goal.dnf.terms.len(), 1, "{}", imp.goal.text);
    assert!(imp.goal.text.contains("p(a2)"), "{}", imp.goal.text);
    // `planned_cost` validates the simulated tree against the original goal.
    assert_eq!(planned_cost(&d, &pr, &opt), 3);
    assert_eq!(brute_force_optimum(&d, &pr, 3), Some(3));
}

#[test]
fn a_disjunctive_precondition_is_explored_per_disjunct() {
    // Moves up or right on a 40 × 40 grid, the direction in an `or`. Joined on `(at ?x ?y)`
    // alone the exploration would examine 1600 × 1600 bindings; per disjunct, 2 × 1600 × 40.
    let d = "(define (domain grid) (:requirements :adl)
 (:predicates (at ?x ?y) (inc ?a ?b))
 (:action move :parameters (?x ?y ?nx ?ny)
   :precondition (and (at ?x ?y) (or (and (= ?nx ?x) (inc ?y ?ny)) (and (= ?ny ?y) (inc ?x ?nx))))
   :effect (and (not (at ?x ?y)) (at ?nx ?ny))))";
    let coords: Vec<String> = (1..=40).map(|i| format!("c{i}")).collect();
    let inc: String = coords
        .windows(2)
        .map(|w| format!("(inc {} {})", w[0], w[1]))
        .collect();
    let p = format!(
        "(define (problem p) (:domain grid) (:objects {}) (:init (at c1 c1) {inc})
         (:goal (at c3 c2)))",
        coords.join(" ")
    );
    let (d, pr) = parsed(d, &p);
    let opt = GroundOptions {
        max_bindings: 1_000_000,
        ..Default::default()
    };
    let imp = to_scenario_with(&d, &pr, &opt).unwrap();
    assert_eq!(imp.scenario.actions.len(), 2 * 40 * 39);
    assert_eq!(planned_cost(&d, &pr, &GroundOptions::default()), 3);
}
