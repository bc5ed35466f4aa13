//! The scenario of an imported task holds only the atoms that matter (issue #12): an untyped
//! domain with ternary predicates over 150 objects has 6.8 million type-correct atoms, which
//! the dense model (every grounding of every predicate) refused before grounding; it now
//! imports holding a few hundred atoms and plans at the optimal cost. A goal naming a
//! type-correct atom that is never true (not held) gets the same answer as in a scenario that
//! holds every atom: a positive literal on it is false, a negative one true.

use obtea_pddl::*;
use obtea_planner::{plan, Algorithm, PlanError, PlannerConfig};
use obtea_scenario::{GoalError, Scenario, ScenarioBuilder, DEFAULT_MAX_ATOMS};

/// Walk along `next`, or jump two ahead where `jump-ok` allows, once per triple (`mark`).
const JUMPS: &str = "(define (domain jumps)
  (:requirements :strips :negative-preconditions)
  (:predicates (at ?x) (next ?x ?y) (jump-ok ?x ?y ?z) (mark ?x ?y ?z))
  (:action walk :parameters (?x ?y)
    :precondition (and (at ?x) (next ?x ?y))
    :effect (and (at ?y) (not (at ?x))))
  (:action jump :parameters (?x ?y ?z)
    :precondition (and (at ?x) (jump-ok ?x ?y ?z) (not (mark ?x ?y ?z)))
    :effect (and (at ?z) (not (at ?x)) (mark ?x ?y ?z))))";

/// A jump starts at every third object.
fn jump_from(i: usize) -> bool {
    i.is_multiple_of(3)
}

/// `n` objects in a chain; the goal: at the last one, having made the jump from `via`.
fn problem(n: usize, via: usize) -> String {
    let objects: Vec<String> = (0..n).map(|i| format!("o{i}")).collect();
    let mut init = vec!["(at o0)".to_string()];
    init.extend((1..n).map(|i| format!("(next o{} o{i})", i - 1)));
    init.extend(
        (0..n.saturating_sub(2))
            .filter(|&i| jump_from(i))
            .map(|i| format!("(jump-ok o{i} o{} o{})", i + 1, i + 2)),
    );
    format!(
        "(define (problem p{n}) (:domain jumps) (:objects {}) (:init {})
          (:goal (and (at o{}) (mark o{via} o{} o{}))))",
        objects.join(" "),
        init.join(" "),
        n - 1,
        via + 1,
        via + 2
    )
}

/// Fewest steps from `a` to `b` (positions only go forward; computed without PDDL).
fn steps(a: usize, b: usize) -> u64 {
    let mut d = vec![u64::MAX; b + 1];
    d[a] = 0;
    for i in a..b {
        if d[i] == u64::MAX {
            continue;
        }
        d[i + 1] = d[i + 1].min(d[i] + 1);
        if jump_from(i) && i + 2 <= b {
            d[i + 2] = d[i + 2].min(d[i] + 1);
        }
    }
    d[b]
}

fn import(n: usize, via: usize) -> (Domain, Problem, Imported) {
    let d = parse_domain("jumps.pddl", JUMPS).unwrap();
    let p = parse_problem("p.pddl", &problem(n, via)).unwrap();
    let imp = to_scenario(&d, &p).unwrap_or_else(|e| panic!("{e}"));
    (d, p, imp)
}

/// The cost of `goal` planned from the start state, or the planner's error.
fn cost(
    sc: &Scenario,
    goal: &obtea_scenario::Goal,
    algorithm: Algorithm,
) -> Result<u64, PlanError> {
    let cfg = PlannerConfig {
        algorithm,
        ..Default::default()
    };
    plan(sc, &goal.subgoals(sc.n_atoms()), &sc.initial_state, &cfg).map(|r| r.cost)
}

#[test]
fn a_ternary_untyped_domain_the_dense_model_refused_imports_and_plans_optimally() {
    let (n, via) = (150, 72);
    // Every type-correct atom: n + n² + 2n³, past the default atom limit.
    let dense = n + n * n + 2 * n * n * n;
    assert!(dense > DEFAULT_MAX_ATOMS, "{dense}");
    let (d, p, imp) = import(n, via);
    let sc = &imp.scenario;
    assert!(!sc.holds_every_atom());
    // Held: the n `at`, n-1 `next`, the jumps' `jump-ok` and `mark` (one per jump).
    let jumps = (0..n - 2).filter(|&i| jump_from(i)).count();
    assert_eq!(sc.n_atoms(), n + (n - 1) + 2 * jumps);
    assert_eq!(imp.stats.reached_atoms, sc.n_atoms());
    let want = steps(0, via) + 1 + steps(via + 2, n - 1);
    // 49 three-object segments at two steps each (jump, walk), then the jump from o147.
    assert_eq!(want, 99);
    for algorithm in [Algorithm::PDDL_DEFAULT, Algorithm::ObteaAstar] {
        let subgoals = imp.goal.subgoals(sc.n_atoms());
        let cfg = PlannerConfig {
            algorithm,
            ..Default::default()
        };
        let r = plan(sc, &subgoals, &sc.initial_state, &cfg).unwrap();
        assert_eq!(r.cost, want, "{algorithm:?}");
        // The tree's run from the start state is a plan of the PDDL task at that cost.
        let sim = obtea_bt::simulate(&r.tree, sc, sc.initial_state.clone(), 10_000);
        let names: Vec<&str> = sim
            .actions
            .iter()
            .map(|&a| sc.actions[a as usize].name.as_str())
            .collect();
        assert_eq!(validate_plan(&d, &p, &names), Ok(want), "{algorithm:?}");
    }
}

/// The same scenario holding every type-correct atom (what the importer built before).
fn dense_copy(sc: &Scenario) -> Scenario {
    let mut b = ScenarioBuilder::of(sc);
    b.hold_every_atom();
    b.finish().unwrap()
}

#[test]
fn goals_on_never_true_atoms_get_the_dense_models_answers() {
    let (_, _, imp) = import(8, 1);
    let sparse = &imp.scenario;
    let dense = dense_copy(sparse);
    assert!(dense.holds_every_atom());
    assert_eq!(dense.n_atoms(), 8 + 64 + 2 * 512);
    assert!(sparse.n_atoms() < 30);
    // `jump-ok(o1,o2,o3)` is type-correct but not in :init, `mark(o2,o3,o4)` is added by no
    // reachable action: neither is held. The import's own goal (`mark(o1,o2,o3)`) is held
    // although nothing reachable adds it, so the planner answers it.
    for never in ["jump-ok(o1,o2,o3)", "mark(o2,o3,o4)"] {
        let (p, args) = sparse.parse_atom_name(never).unwrap();
        assert!(sparse.is_never_true(p, &args) && sparse.atom_id(p, &args).is_none());
        assert!(!dense.is_never_true(p, &args));
    }
    assert!(sparse.atom_by_name("mark(o1,o2,o3)").is_some());
    assert!(matches!(
        cost(sparse, &imp.goal, Algorithm::Obtea),
        Err(PlanError::Unreachable { .. })
    ));
    // The fewest steps to o7, computed without PDDL.
    let at7 = steps(0, 7);
    let cases: [(&str, Option<u64>); 8] = [
        ("at(o7)", Some(at7)),
        ("at(o7) & ~mark(o2,o3,o4)", Some(at7)),
        ("~mark(o2,o3,o4)", Some(0)),
        ("~jump-ok(o1,o2,o3) & ~mark(o2,o3,o4)", Some(0)),
        ("at(o7) | mark(o2,o3,o4)", Some(at7)),
        (
            "(mark(o2,o3,o4) & at(o1)) | (at(o7) & ~jump-ok(o1,o2,o3))",
            Some(at7),
        ),
        ("mark(o2,o3,o4)", None),
        ("at(o7) & (jump-ok(o1,o2,o3) | mark(o2,o3,o4))", None),
    ];
    for (goal, want) in cases {
        let d = dense.parse_goal(goal).unwrap();
        let got_dense = cost(&dense, &d, Algorithm::Obtea);
        match want {
            Some(c) => {
                let s = sparse
                    .parse_goal(goal)
                    .unwrap_or_else(|e| panic!("{goal}: {e}"));
                assert_eq!(cost(sparse, &s, Algorithm::Obtea).unwrap(), c, "{goal}");
                assert_eq!(got_dense.unwrap(), c, "{goal}");
                assert!(s.dnf.terms.len() <= d.dnf.terms.len(), "{goal}");
            }
            None => {
                // The dense model plans and finds nothing; the sparse one says why at once.
                assert!(
                    matches!(got_dense, Err(PlanError::Unreachable { .. })),
                    "{goal}"
                );
                let e = sparse.parse_goal(goal).unwrap_err();
                let GoalError::NeverTrue(atoms) = &e else {
                    panic!("{goal}: {e}")
                };
                assert!(!atoms.is_empty(), "{goal}");
                assert!(e.to_string().contains("never true"), "{e}");
            }
        }
    }
    // The absorbed disjunct: `~mark(..)` alone is true, so the goal is one empty term.
    let g = sparse.parse_goal("~mark(o2,o3,o4) | at(o7)").unwrap();
    assert_eq!(g.dnf.terms, vec![vec![]]);
    // Wrong names are still wrong: a type-incorrect or unknown atom is not "never true".
    assert!(matches!(
        sparse.parse_goal("mark(o1,o2)"),
        Err(GoalError::Semantic(_))
    ));
    assert!(matches!(
        sparse.parse_goal("at(o99)"),
        Err(GoalError::Semantic(_))
    ));
    // A start state naming a never-true atom is refused with the reason.
    let e = sparse.state_from_names(["mark(o2,o3,o4)"]).unwrap_err();
    assert_eq!(
        e,
        obtea_scenario::AtomNameError::NeverTrue("mark(o2,o3,o4)".into())
    );
    assert!(e.to_string().contains("can never be true"), "{e}");
}

#[test]
fn a_held_scenario_round_trips_through_its_builder_document() {
    let (_, _, imp) = import(8, 3);
    let sc = &imp.scenario;
    let doc = ScenarioBuilder::of(sc).to_json();
    let again = ScenarioBuilder::from_json(&doc).unwrap().finish().unwrap();
    assert!(!again.holds_every_atom());
    let names = |s: &Scenario| s.atoms.iter().map(|a| a.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(sc), names(&again));
    assert_eq!(
        sc.state_names(&sc.initial_state),
        again.state_names(&again.initial_state)
    );
    for (x, y) in sc.actions.iter().zip(&again.actions) {
        assert_eq!(
            (&x.name, &x.pre, &x.add, &x.del),
            (&y.name, &y.pre, &y.add, &y.del)
        );
    }
}

#[test]
fn the_atom_limit_bounds_the_atoms_reached() {
    let d = parse_domain("jumps.pddl", JUMPS).unwrap();
    let p = parse_problem("p.pddl", &problem(150, 72)).unwrap();
    for max_atoms in [10, 300] {
        let opt = GroundOptions {
            max_atoms,
            ..Default::default()
        };
        let e = to_scenario_with(&d, &p, &opt).err().unwrap();
        assert_eq!(e.kind, PddlErrorKind::Limit, "{e}");
        assert!(e.to_string().contains("atom limit"), "{e}");
    }
    let opt = GroundOptions {
        max_atoms: 400,
        ..Default::default()
    };
    assert!(to_scenario_with(&d, &p, &opt).is_ok());
}
