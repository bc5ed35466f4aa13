//! Regressions from IPC domains outside the repository (each PDDL text here is written for the
//! test, never copied from the competition files): syntax those files use that the fragment
//! must read, and constructs beyond it that must be refused at their location.

use obtea_pddl::*;

fn import(d: &str, p: &str) -> Result<Imported, PddlError> {
    to_scenario(&parse_domain("d.pddl", d)?, &parse_problem("p.pddl", p)?)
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
