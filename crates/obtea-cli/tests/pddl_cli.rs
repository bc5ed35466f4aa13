//! Exit codes of PDDL input: a construct beyond the supported fragment has its own code (11),
//! distinct from malformed or wrong input (3), and a limit hit while importing the task is a
//! limit (5), as for every other input.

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

    // Two DNF terms against a cap of one: the goal's limit, reached while importing.
    let fine = "(define (domain d) (:predicates (p ?x) (q ?x))
      (:action a :parameters (?x) :precondition (p ?x) :effect (q ?x)))";
    let (code, err) = plan(fine, PROBLEM, &["--max-dnf-terms", "1"]);
    assert_eq!(code, Some(5), "{err}");
}
