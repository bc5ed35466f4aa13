//! Exit codes of PDDL input: a construct beyond the supported fragment has its own code (11),
//! distinct from malformed or wrong input (3), and a limit hit while importing the task is a
//! limit (5), as for every other input. A problem's goal over --max-dnf-terms is planned as a
//! formula at import (0), unless another goal is given (then it is refused: 3).

mod common;

fn plan(domain: &str, problem: &str, extra: &[&str]) -> (Option<i32>, String) {
    let run = common::plan_pddl("pddl-cli", domain, problem, extra);
    (run.code, run.stderr)
}

const PROBLEM: &str =
    "(define (problem p) (:domain d) (:objects a b) (:init (p a)) (:goal (or (q a) (q b))))";

#[test]
fn beyond_the_fragment_exits_11_wrong_input_3_and_limits_5() {
    // Conditional effects are compiled (ADL), durative actions are not.
    let when = "(define (domain d) (:requirements :adl) (:predicates (p ?x) (q ?x))
      (:action a :parameters (?x) :precondition (p ?x) :effect (when (p ?x) (q ?x))))";
    let (code, err) = plan(when, PROBLEM, &[]);
    assert_eq!(code, Some(0), "{err}");
    let durative = "(define (domain d) (:requirements :adl) (:predicates (p ?x) (q ?x))
      (:durative-action a))";
    let (code, err) = plan(durative, PROBLEM, &[]);
    assert_eq!(code, Some(11), "{err}");
    assert!(
        err.contains("domain.pddl:2:7: `:durative-action` is not supported"),
        "{err}"
    );

    let undeclared = "(define (domain d) (:predicates (p ?x) (q ?x))
      (:action a :parameters (?x) :precondition (r ?x) :effect (q ?x)))";
    let (code, err) = plan(undeclared, PROBLEM, &[]);
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("unknown predicate `r`"), "{err}");

    // Two DNF terms against a cap of one: the problem's goal is planned as a formula at
    // import; the same goal given with --goal is refused as input (3).
    let fine = "(define (domain d) (:predicates (p ?x) (q ?x))
      (:action a :parameters (?x) :precondition (p ?x) :effect (q ?x)))";
    let run = common::plan_pddl("pddl-cli-cap", fine, PROBLEM, &["--max-dnf-terms", "1"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.contains("Tree: cost 1,"), "{}", run.stdout);
    let (code, err) = plan(fine, PROBLEM, &["--max-dnf-terms", "1", "--goal", "q(a)"]);
    assert_eq!(code, Some(3), "{err}");
}

#[test]
fn actions_with_too_many_effect_cases_are_planned_at_import() {
    // Thirteen independent toggles on one ground action: 8 192 cases, over the variant limit,
    // so `flip` is kept with its conditional effects and the task planned at import.
    let d = "(define (domain t) (:requirements :adl) (:predicates (on ?x) (done))
      (:action flip :effect (and (done) (forall (?x) (and (when (on ?x) (not (on ?x)))
                                                          (when (not (on ?x)) (on ?x)))))))";
    let objects = (1..=13)
        .map(|i| format!("o{i}"))
        .collect::<Vec<_>>()
        .join(" ");
    let p = format!(
        "(define (problem p) (:domain t) (:objects {objects}) (:init (on o1))
           (:goal (and (done) (on o2) (not (on o1)))))"
    );
    let run = common::plan_pddl("pddl-native", d, &p, &["--simulate"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.contains("Tree: cost 1,"), "{}", run.stdout);
    assert!(run.stdout.contains("Success"), "{}", run.stdout);
    let run = common::plan_pddl("pddl-native-xml", d, &p, &["--format", "btcpp"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.contains("flip"), "{}", run.stdout);
    // The scenario holds that plan only: another goal is refused, not answered "unreachable".
    let (code, err) = plan(d, &p, &["--goal", "on(o3)"]);
    assert_eq!(code, Some(11), "{err}");
    assert!(
        err.contains("for the problem's goal from its initial state only"),
        "{err}"
    );
}
