//! The STRIPS fragment IPC domains use (either types, constants, equality, negative
//! preconditions, action costs), reachability grounding, limits, and the located errors of
//! issues #10/#12 (each case failed on the code before the reachability grounder).

use obtea_pddl::*;

fn import(d: &str, p: &str) -> Result<Imported, PddlError> {
    to_scenario(&parse_domain("d.pddl", d)?, &parse_problem("p.pddl", p)?)
}

fn names(imp: &Imported) -> Vec<&str> {
    imp.scenario
        .actions
        .iter()
        .map(|a| a.name.as_str())
        .collect()
}

const EITHER: &str = "(define (domain shop)
  (:requirements :strips :typing :equality :negative-preconditions)
  (:types fruit tool - item crate - (either box thing) box thing item place)
  (:constants counter - place)
  (:predicates (at ?x - (either item crate) ?p - place) (held ?x - (either item crate)) (free) (open ?c - box))
  (:action pick
    :parameters (?x - (either item crate) ?p - place)
    :precondition (and (at ?x ?p) (free))
    :effect (and (held ?x) (not (at ?x ?p)) (not (free))))
  (:action put
    :parameters (?x - (either item crate) ?p - place)
    :precondition (and (held ?x) (not (= ?p counter)))
    :effect (and (at ?x ?p) (free) (not (held ?x))))
  (:action swap
    :parameters (?x ?y - item)
    :precondition (and (held ?x) (not (= ?x ?y)) (not (held ?y)))
    :effect (and (held ?y) (not (held ?x)))))";

#[test]
fn either_types_constants_equality_and_negative_preconditions() {
    let p = "(define (problem p) (:domain shop)
      (:objects apple - fruit hammer - tool c1 - crate shelf - place)
      (:init (at apple counter) (at c1 shelf) (free))
      (:goal (and (at apple shelf) (at c1 shelf))))";
    let imp = import(EITHER, p).unwrap();
    let acts = names(&imp);
    // `(either item crate)` takes items and crates; the constant `counter` is a place.
    assert!(acts.contains(&"pick(apple,counter)") && acts.contains(&"pick(c1,shelf)"));
    // `(not (= ?p counter))`: nothing is put on the counter.
    assert!(
        acts.contains(&"put(apple,shelf)")
            && !acts
                .iter()
                .any(|a| a.starts_with("put(") && a.ends_with(",counter)"))
    );
    // `(not (= ?x ?y))`.
    assert!(acts.contains(&"swap(apple,hammer)") && !acts.contains(&"swap(apple,apple)"));
    // A crate is a box and a thing (an `either` parent); its type takes it as an argument of
    // `open` (nothing opens it, so the atom is type-correct but not held: never true).
    let type_correct = |name: &str| {
        let (p, args) = imp.scenario.parse_atom_name(name).unwrap();
        imp.scenario.is_type_correct(p, &args)
    };
    assert!(type_correct("open(c1)") && !type_correct("open(apple)"));
    assert!(imp.scenario.atom_by_name("open(c1)").is_none());
    let swap = imp.scenario.action_by_name("swap(apple,hammer)").unwrap();
    assert_eq!(
        imp.scenario
            .condition_text(&imp.scenario.actions[swap as usize].pre),
        "held(apple) & ~held(hammer)"
    );
    let plan = ["pick(apple,counter)", "put(apple,shelf)"];
    let (d, p) = (
        parse_domain("d.pddl", EITHER).unwrap(),
        parse_problem("p.pddl", p).unwrap(),
    );
    assert_eq!(validate_plan(&d, &p, &plan), Ok(2));
    assert!(matches!(
        validate_plan(&d, &p, &["put(apple,shelf)"]),
        Err(PlanInvalid::NotApplicable { step: 1, .. })
    ));
    assert!(matches!(
        validate_plan(&d, &p, &plan[..1]),
        Err(PlanInvalid::GoalNotReached)
    ));
}

const COSTS: &str = "(define (domain lift)
  (:requirements :typing :action-costs)
  (:types floor)
  (:predicates (at ?f - floor) (link ?a ?b - floor))
  (:functions (total-cost) - number (travel ?a ?b - floor) - number)
  (:action move
    :parameters (?a ?b - floor)
    :precondition (and (at ?a) (link ?a ?b))
    :effect (and (at ?b) (not (at ?a)) (increase (total-cost) (travel ?a ?b)))))";

fn lift_problem(values: &str) -> String {
    format!(
        "(define (problem p) (:domain lift) (:objects f0 f1 f2 f3 - floor)
          (:init (at f0) (link f0 f1) (link f1 f2) (link f3 f2)
                 (= (total-cost) 0) {values})
          (:goal (at f2)) (:metric minimize (total-cost)))"
    )
}

#[test]
fn unreachable_actions_need_no_cost_reachable_ones_do() {
    // Nothing leads to f3, so `move(f3,f2)` never happens and `travel f3 f2` needs no value.
    let imp = import(
        COSTS,
        &lift_problem("(= (travel f0 f1) 3) (= (travel f1 f2) 4)"),
    )
    .unwrap();
    assert_eq!(names(&imp), ["move(f0,f1)", "move(f1,f2)"]);
    assert_eq!(
        imp.scenario
            .actions
            .iter()
            .map(|a| a.cost)
            .collect::<Vec<_>>(),
        [3, 4]
    );
    assert!(
        imp.scenario.action_by_name("move(f0,f2)").is_none(),
        "no link, no action"
    );
    let e = import(COSTS, &lift_problem("(= (travel f0 f1) 3)"))
        .err()
        .unwrap();
    assert_eq!(
        (e.kind, e.file.as_str(), e.line),
        (PddlErrorKind::Invalid, "d.pddl", Some(9))
    );
    assert!(
        e.message.contains("no value for `travel(f1,f2)`") && e.message.contains("move(f1,f2)"),
        "{e}"
    );
}

#[test]
fn costs_above_the_maximum_are_rejected_with_a_location() {
    let huge = "18446744073709551615";
    let e = import(
        COSTS,
        &lift_problem(&format!("(= (travel f0 f1) {huge}) (= (travel f1 f2) 1)")),
    )
    .err()
    .unwrap();
    assert_eq!((e.file.as_str(), e.line), ("p.pddl", Some(3)), "{e}");
    assert!(
        e.to_string().contains(huge) && e.message.contains("at most 1099511627776"),
        "{e}"
    );
    let d = COSTS.replace("(travel ?a ?b)", huge);
    let e = parse_domain("d.pddl", &d).err().unwrap();
    assert_eq!((e.line, e.kind), (Some(9), PddlErrorKind::Invalid), "{e}");
    // The maximum itself is accepted.
    let d = COSTS.replace(
        "(travel ?a ?b)",
        &obtea_scenario::MAX_ACTION_COST.to_string(),
    );
    let imp = import(&d, &lift_problem("")).unwrap();
    assert!(imp
        .scenario
        .actions
        .iter()
        .all(|a| a.cost == obtea_scenario::MAX_ACTION_COST));
}

#[test]
fn declared_twice_is_located() {
    let p = "(define (problem p) (:domain lift)\n (:objects f0 f1 - floor\n  f0 - floor) (:init) (:goal (at f0)))";
    let e = import(COSTS, p).err().unwrap();
    assert_eq!((e.line, e.column), (Some(3), Some(3)), "{e}");
    assert!(
        e.to_string()
            .starts_with("p.pddl:3:3: object `f0` declared twice (first at p.pddl:2:12)"),
        "{e}"
    );
    let d = "(define (domain d)\n (:predicates (p) (q)\n  (p)))";
    let e = parse_domain("d.pddl", d).err().unwrap();
    assert!(
        e.to_string()
            .starts_with("d.pddl:3:3: predicate `p` declared twice"),
        "{e}"
    );
    let d =
        "(define (domain d) (:predicates (p))\n (:action a :effect (p))\n (:action a :effect (p)))";
    assert!(parse_domain("d.pddl", d)
        .err()
        .unwrap()
        .to_string()
        .starts_with("d.pddl:3:2: action `a` declared twice"));
}

#[test]
fn goal_type_errors_point_at_the_problem_goal() {
    let p = "(define (problem p) (:domain shop)\n (:objects apple - fruit shelf - place)\n (:init (free))\n (:goal (and (free)\n   (at shelf apple))))";
    let e = import(EITHER, p).err().unwrap();
    assert_eq!(
        e.to_string(),
        "p.pddl:5:4: argument 1 of `at` must be of type `(either item crate)`, and `shelf` is not"
    );
}

#[test]
fn beyond_the_fragment_is_refused_where_it_is_written() {
    let cases = [
        ("(define (domain d) (:predicates (p) (q))\n (:action a :precondition (when (p) (q)) :effect (p)))", "d.pddl:2:27: `when` is not supported in a condition"),
        ("(define (domain d) (:predicates (p))\n (:action a :effect (when (p) (increase (total-cost) 1))))", "d.pddl:2:31: `increase` inside `forall`/`when` is not supported"),
        ("(define (domain d) (:requirements :adl)\n (:durative-action a))", "d.pddl:2:2: `:durative-action` is not supported"),
        ("(define (domain d) (:requirements :numeric-fluents))", "d.pddl:1:35: unsupported requirement :numeric-fluents"),
    ];
    for (text, want) in cases {
        let e = parse_domain("d.pddl", text).expect_err(want);
        assert!(e.to_string().starts_with(want), "{e} / {want}");
        assert!(matches!(e.kind, PddlErrorKind::Unsupported), "{e:?}");
    }
}

#[test]
fn grounding_stops_at_its_limits() {
    // 60 objects and one binary action with no precondition: 3600 ground actions.
    let objs: Vec<String> = (0..60).map(|i| format!("o{i}")).collect();
    let d = "(define (domain big) (:predicates (r ?x ?y)) (:action a :parameters (?x ?y) :effect (r ?x ?y)))";
    let p = format!(
        "(define (problem p) (:domain big) (:objects {}) (:init) (:goal (r o1 o2)))",
        objs.join(" ")
    );
    let (d, p) = (
        parse_domain("d.pddl", d).unwrap(),
        parse_problem("p.pddl", &p).unwrap(),
    );
    assert_eq!(to_scenario(&d, &p).unwrap().stats.ground_actions, 3600);
    for opt in [
        GroundOptions {
            max_ground_actions: 1000,
            ..Default::default()
        },
        GroundOptions {
            max_atoms: 1000,
            ..Default::default()
        },
        GroundOptions {
            deadline: Some(std::time::Instant::now()),
            ..Default::default()
        },
    ] {
        let e = to_scenario_with(&d, &p, &opt).err().unwrap();
        assert_eq!(
            (e.kind, e.file.as_str(), e.line),
            (PddlErrorKind::Limit, "d.pddl", Some(1)),
            "{e}"
        );
    }
    // 60³ = 216 000 type-correct atoms of a ternary predicate, more than an atom limit of
    // 100 000: the scenario holds only the goal's one atom (nothing else is named), so it
    // imports, and the goal is the planner's to answer (nothing adds it).
    let d = "(define (domain big)\n (:predicates (t ?x ?y ?z)))";
    let p = format!(
        "(define (problem p) (:domain big) (:objects {}) (:goal (t o1 o2 o3)))",
        objs.join(" ")
    );
    let (d, p) = (
        parse_domain("d.pddl", d).unwrap(),
        parse_problem("p.pddl", &p).unwrap(),
    );
    let opt = GroundOptions {
        max_atoms: 100_000,
        ..Default::default()
    };
    let imp = to_scenario_with(&d, &p, &opt).unwrap();
    assert_eq!(imp.scenario.n_atoms(), 1);
    assert!(!imp.scenario.holds_every_atom());
    assert_eq!(imp.goal.dnf.terms.len(), 1);
}

#[test]
fn grounding_joins_on_reached_facts_instead_of_enumerating_tuples() {
    // 250 floors in a chain and a two-hop move: 15 625 000 argument tuples, 248 of them
    // type- and link-correct, 124 reachable (the code before enumerated every tuple and refused
    // more than 5 000 000).
    let n = 250;
    let d = "(define (domain hops) (:requirements :typing) (:types floor)
      (:predicates (at ?f - floor) (link ?a ?b - floor))
      (:action hop2 :parameters (?a ?b ?c - floor)
        :precondition (and (at ?a) (link ?a ?b) (link ?b ?c))
        :effect (and (at ?c) (not (at ?a)))))";
    let floors: Vec<String> = (0..n).map(|i| format!("f{i}")).collect();
    let links: Vec<String> = (1..n).map(|i| format!("(link f{} f{i})", i - 1)).collect();
    let p = format!(
        "(define (problem p) (:domain hops) (:objects {} - floor) (:init (at f0) {}) (:goal (at f{})))",
        floors.join(" "),
        links.join(" "),
        n - 2
    );
    let imp = import(d, &p).unwrap();
    // From f0 only the even floors are reached, so only hops from even floors exist.
    assert_eq!(imp.stats.ground_actions, (n - 1) / 2);
    assert!(imp.scenario.action_by_name("hop2(f0,f1,f2)").is_some());
    assert!(imp.scenario.action_by_name("hop2(f1,f2,f3)").is_none());
}

#[test]
fn a_problem_for_another_domain_is_refused() {
    let e = import(
        EITHER,
        "(define (problem p) (:domain other) (:goal (free)))",
    )
    .err()
    .unwrap();
    assert_eq!(
        e.to_string(),
        "p.pddl:1:30: the problem is for domain `other`, not `shop`"
    );
}

#[test]
fn the_default_goal_is_the_problem_goal() {
    let p = "(define (problem p) (:domain shop) (:objects apple - fruit shelf - place)
      (:init (at apple counter) (free)) (:goal (or (at apple shelf) (not (free)))))";
    let imp = import(EITHER, p).unwrap();
    assert_eq!(
        imp.scenario.default_goal.as_deref(),
        Some(imp.goal.text.as_str())
    );
    assert_eq!(imp.goal.dnf.terms.len(), 2);
}
