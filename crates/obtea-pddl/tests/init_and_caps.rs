//! Grounding caps that hold before the work (a schema whose bindings are counted before any is
//! built), and `:init` values that must name one declared function over declared objects once.

use obtea_pddl::{parse_domain, parse_problem, to_scenario, to_scenario_with, GroundOptions};
use obtea_pddl::{PddlError, PddlErrorKind};

fn import(domain: &str, problem: &str, opt: &GroundOptions) -> Result<(), PddlError> {
    let d = parse_domain("d.pddl", domain)?;
    let p = parse_problem("p.pddl", problem)?;
    to_scenario_with(&d, &p, opt).map(|_| ())
}

fn free_params_domain(n: usize) -> String {
    let params: Vec<String> = (0..n).map(|i| format!("?x{i}")).collect();
    format!(
        "(define (domain d) (:requirements :strips) (:predicates (p))
           (:action a :parameters ({}) :precondition () :effect (p)))",
        params.join(" ")
    )
}

const THREE_OBJECTS: &str =
    "(define (problem q) (:domain d) (:objects o1 o2 o3) (:init) (:goal (p)))";

#[test]
fn twenty_free_parameters_over_three_objects_are_refused_before_grounding() {
    // 3^20 ≈ 3.5e9 bindings: counted, not built (this once grew to 7 GB and aborted).
    let e = import(
        &free_params_domain(20),
        THREE_OBJECTS,
        &GroundOptions::default(),
    )
    .unwrap_err();
    assert_eq!(e.kind, PddlErrorKind::Limit, "{e}");
    assert!(e.to_string().contains("binding limit"), "{e}");
}

#[test]
fn the_ground_action_cap_holds_while_bindings_are_collected() {
    // 3^13 = 1 594 323 bindings, within the binding limit, over a cap of 1 000.
    let opt = GroundOptions {
        max_ground_actions: 1000,
        ..Default::default()
    };
    let e = import(&free_params_domain(13), THREE_OBJECTS, &opt).unwrap_err();
    assert_eq!(e.kind, PddlErrorKind::Limit, "{e}");
    assert!(e.to_string().contains("1000 ground actions"), "{e}");
    // Within the caps the same schema grounds (3^5 = 243 bindings; all add the same atom).
    import(&free_params_domain(5), THREE_OBJECTS, &opt).unwrap();
}

#[test]
fn a_binding_limit_bounds_filtered_bindings_too() {
    // Every binding but the diagonal is rejected by `=`: the work still counts.
    let domain = "(define (domain d) (:requirements :strips :equality) (:predicates (p))
        (:action a :parameters (?x ?y ?z) :precondition (and (= ?x ?y) (= ?y ?z)) :effect (p)))";
    let objects: Vec<String> = (0..100).map(|i| format!("o{i}")).collect();
    let problem = format!(
        "(define (problem q) (:domain d) (:objects {}) (:init) (:goal (p)))",
        objects.join(" ")
    );
    let opt = GroundOptions {
        max_bindings: 10_000,
        ..Default::default()
    };
    let e = import(domain, &problem, &opt).unwrap_err();
    assert_eq!(e.kind, PddlErrorKind::Limit, "{e}");
    import(domain, &problem, &GroundOptions::default()).unwrap();
}

const COST_DOMAIN: &str = "(define (domain d)
  (:requirements :strips :typing :action-costs)
  (:types c)
  (:predicates (at ?x - c))
  (:functions (total-cost) - number (len ?x - c) - number)
  (:action go :parameters (?a - c) :precondition (at ?a)
    :effect (and (not (at ?a)) (increase (total-cost) (len ?a)))))";

fn cost_problem(init_values: &str) -> String {
    format!(
        "(define (problem p) (:domain d) (:objects s - c)
  (:init (at s) {init_values})
  (:goal (not (at s))) (:metric minimize (total-cost)))"
    )
}

fn import_cost(init_values: &str) -> Result<u64, PddlError> {
    let d = parse_domain("d.pddl", COST_DOMAIN)?;
    let p = parse_problem("p.pddl", &cost_problem(init_values))?;
    let imported = to_scenario(&d, &p)?;
    Ok(imported.scenario.actions[0].cost)
}

#[test]
fn a_second_value_for_one_fluent_is_refused_in_either_order() {
    assert_eq!(import_cost("(= (len s) 8)").unwrap(), 8);
    for values in [
        "(= (len s) 8)\n (= (len s) 16)",
        "(= (len s) 16)\n (= (len s) 8)",
    ] {
        let e = import_cost(values).unwrap_err();
        assert_eq!(e.kind, PddlErrorKind::Invalid, "{e}");
        assert!(e.to_string().contains("p.pddl:3:"), "{e}");
        assert!(e.to_string().contains("a second value for `len(s)`"), "{e}");
    }
}

#[test]
fn values_of_undeclared_functions_or_objects_are_refused() {
    let e = import_cost("(= (len s) 8) (= (lenn s) 3)").unwrap_err();
    assert!(
        e.to_string().contains("`lenn` is not a declared function"),
        "{e}"
    );
    let e = import_cost("(= (len s) 8) (= (len nowhere) 3)").unwrap_err();
    assert!(e.to_string().contains("unknown object `nowhere`"), "{e}");
    let e = import_cost("(= (len s) 8) (= (total-cost s) 0)").unwrap_err();
    assert!(e.to_string().contains("takes 0 argument(s), not 1"), "{e}");
    assert_eq!(e.kind, PddlErrorKind::Invalid);
}

#[test]
fn a_problem_without_a_domain_is_refused() {
    let e = import(
        &free_params_domain(1),
        "(define (problem q) (:objects o1) (:init) (:goal (p)))",
        &GroundOptions::default(),
    )
    .unwrap_err();
    assert_eq!(e.kind, PddlErrorKind::Invalid, "{e}");
    assert!(e.to_string().contains("no `(:domain …)`"), "{e}");
}
