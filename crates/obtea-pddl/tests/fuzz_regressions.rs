//! Inputs found by the `pddl_ground` fuzz target (fuzz/) that once panicked: each must now be
//! a located error or a valid import, never a panic.

const DOMAIN_UNDECLARED_COST_VARIABLE: &str = "(define (domain d)
  (:requirements :strips :typing :action-costs)
  (:types c)
  (:predicates (at ?x - c))
  (:functions (total-cost) - number (len ?x - c) - number)
  (:action go
    :parameters (?a - c)
    :precondition (at ?a)
    :effect (and (not (at ?a)) (increase (total-cost) (len ?zz)))))";

const PROBLEM_WITH_METRIC: &str = "(define (problem p)
  (:domain d)
  (:objects s - c)
  (:init (at s) (= (len s) 1) (= (total-cost) 0))
  (:goal (not (at s)))
  (:metric minimize (total-cost)))";

#[test]
fn an_undeclared_variable_in_a_cost_function_is_a_located_error() {
    let e = obtea_pddl::parse_domain("d.pddl", DOMAIN_UNDECLARED_COST_VARIABLE)
        .and_then(|d| {
            let p = obtea_pddl::parse_problem("p.pddl", PROBLEM_WITH_METRIC)?;
            obtea_pddl::to_scenario(&d, &p).map(|_| ())
        })
        .unwrap_err()
        .to_string();
    assert!(e.contains("d.pddl:9:"), "{e}");
    assert!(e.contains("`?zz` is not a parameter of `go`"), "{e}");
}
