//! `obtea plan --domain/--problem` on a task whose dense atom table (every type-correct atom
//! of every predicate) is past the atom limit: an untyped arity-4 predicate over 40 objects is
//! 2.56 million atoms, which the importer refused (exit 5) before it held only the atoms that
//! matter. A `--goal` on a type-correct atom that is never true is refused with the reason;
//! its negation is true.

mod common;

const DOMAIN: &str = "(define (domain quad)
  (:predicates (at ?x) (road ?a ?b ?c ?d) (seen ?a ?b ?c ?d))
  (:action drive :parameters (?a ?b ?c ?d)
    :precondition (and (at ?a) (road ?a ?b ?c ?d))
    :effect (and (at ?b) (not (at ?a)) (seen ?a ?b ?c ?d))))";

/// `n` objects, a road from each to the next (named by the two after it too).
fn problem(n: usize) -> String {
    let objects: Vec<String> = (0..n).map(|i| format!("o{i}")).collect();
    let roads: Vec<String> = (0..n - 3)
        .map(|i| format!("(road o{i} o{} o{} o{})", i + 1, i + 2, i + 3))
        .collect();
    format!(
        "(define (problem p) (:domain quad) (:objects {}) (:init (at o0) {})
          (:goal (and (at o{}) (seen o0 o1 o2 o3))))",
        objects.join(" "),
        roads.join(" "),
        n - 3
    )
}

/// Exit code, stdout and stderr of `obtea plan` on the 40-object task.
fn plan(extra: &[&str]) -> (Option<i32>, String, String) {
    let run = common::plan_pddl("sparse-cli", DOMAIN, &problem(40), extra);
    (run.code, run.stdout, run.stderr)
}

#[test]
fn a_task_past_the_dense_atom_limit_plans_and_never_true_goals_are_answered() {
    // 40⁴ atoms of `road` alone.
    assert!(40usize.pow(4) > obtea_scenario::DEFAULT_MAX_ATOMS);
    let (code, out, err) = plan(&[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("Tree: cost 37,"), "{out}");
    let (code, out, err) = plan(&["--goal", "at(o37) & ~seen(o1,o0,o2,o3)"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("Tree: cost 37,"), "{out}");
    let (code, _, err) = plan(&["--goal", "seen(o1,o0,o2,o3)"]);
    assert_eq!(code, Some(3), "{err}");
    assert!(
        err.contains("never true") && err.contains("`seen(o1,o0,o2,o3)`"),
        "{err}"
    );
}
