//! PDDL import of the test domains, the café's export → import round trip, located errors.

use obtea_bt::simulate;
use obtea_pddl::*;
use obtea_planner::{plan, PlannerConfig};
use obtea_scenario::Scenario;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn optimal(sc: &Scenario, goal: &obtea_scenario::Goal) -> u64 {
    let r = plan(
        sc,
        &goal.subgoals(sc.n_atoms()),
        &sc.initial_state,
        &PlannerConfig::default(),
    )
    .unwrap();
    let s = simulate(&r.tree, sc, sc.initial_state.clone(), 1000);
    assert!(goal.dnf.eval(|&a| s.final_state.contains(a)));
    assert_eq!(s.cost, r.cost);
    r.cost
}

#[test]
fn test_domains_import_and_plan() {
    // Optimal costs, checked against Fast Downward by tests/python/test_fast_downward.py.
    for (name, cost) in [
        ("blocksworld", 6),
        ("gripper", 9),
        ("logistics", 7),
        ("lights", 6),
        ("travel", 8),
    ] {
        let dir = root().join("tests/pddl");
        let imp = from_files(
            &dir.join(format!("{name}-domain.pddl")),
            &dir.join(format!("{name}-p1.pddl")),
        )
        .unwrap();
        assert_eq!(optimal(&imp.scenario, &imp.goal), cost, "{name}");
    }
}

#[test]
fn cafe_export_import_round_trip() {
    let sc = Scenario::from_file(root().join("scenarios/cafe.toml")).unwrap();
    for g in [
        "On_Coffee_Table1",
        "On(Coffee,Table1) & ~Active(AC)",
        "Holding(Dessert) | On(Yogurt,Bar)",
        "Exists_Water & IsClean_Floor & Active_HallLight",
    ] {
        let goal = sc.parse_goal(g).unwrap();
        let (d, p) = scenario_to_pddl(&sc, &goal.dnf);
        assert!(d.contains("(:constants") && d.contains(":action-costs"));
        let imp = to_scenario(
            &parse_domain("d.pddl", &d).unwrap(),
            &parse_problem("p.pddl", &p).unwrap(),
        )
        .unwrap();
        assert_eq!(imp.scenario.actions.len(), sc.actions.len());
        assert_eq!(
            optimal(&imp.scenario, &imp.goal),
            optimal(&sc, &goal),
            "{g}"
        );
        if let Ok(dir) = std::env::var("OBTEA_PDDL_DUMP") {
            std::fs::write(format!("{dir}/cafe-domain.pddl"), &d).unwrap();
            std::fs::write(format!("{dir}/cafe-problem.pddl"), &p).unwrap();
        }
    }
}

#[test]
fn malformed_inputs_give_located_errors_never_panics() {
    let cases = [
        ("(define (domain d) (:requirements :strips :durative-actions))", "d.pddl:1:43: unsupported requirement :durative-actions"),
        ("(define (domain d)\n (:action a :parameters (?x) :precondition (p ?y) :effect (p ?x)))", "d.pddl:2:"),
        ("(define (domain d)", "d.pddl:1:1: this `(` is never closed"),
        ("(define (problem d))", "expected `(domain NAME)`"),
        ("(define (domain d) (:action a :effect (when (p))))", "d.pddl:1:39: expected `(when … …)` with two parts"),
        ("(define (domain d) (:action a :effect (increase (fuel) 3)))", "total-cost"),
    ];
    for (text, want) in cases {
        let e = parse_domain("d.pddl", text).expect_err(want).to_string();
        assert!(e.contains(want), "{e:?} lacks {want:?}");
    }
    let d = std::fs::read_to_string(root().join("tests/pddl/travel-domain.pddl")).unwrap();
    let p = std::fs::read_to_string(root().join("tests/pddl/travel-p1.pddl")).unwrap();
    for i in 0..d.len() {
        if d.is_char_boundary(i) {
            if let Ok(dd) = parse_domain("d", &d[..i]) {
                if let Ok(pp) = parse_problem("p", &p) {
                    let _ = to_scenario(&dd, &pp);
                }
            }
        }
    }
    for i in 0..p.len() {
        if let Ok(pp) = parse_problem("p", &p[..i]) {
            let _ = to_scenario(&parse_domain("d", &d).unwrap(), &pp);
        }
    }
    let e = parse_problem(
        "p.pddl",
        "(define (problem x) (:domain travel) (:objects a - city) (:goal (at b)))",
    )
    .unwrap();
    let err = to_scenario(&parse_domain("d", &d).unwrap(), &e)
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("p.pddl:1:") && err.contains("unknown object or constant `b`"),
        "{err}"
    );
}

#[test]
fn export_comments_cannot_inject_pddl_through_names() {
    let mut sc = obtea_scenario::Scenario::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/cafe.toml"
    ))
    .unwrap();
    sc.name = "x\n(define (domain evil))\n;\u{1b}[2J".into();
    sc.actions[0].name = "a\r\n(:action evil)".into();
    let goal = sc.parse_goal("Active(AC)").unwrap();
    let (d, p) = obtea_pddl::scenario_to_pddl(&sc, &goal.dnf);
    for text in [&d, &p] {
        assert!(!text.contains('\r') && !text.contains('\u{1b}'), "{text}");
        for line in text.lines() {
            assert!(
                !line.trim_start().starts_with("(define (domain evil"),
                "{line}"
            );
            assert!(!line.trim_start().starts_with("(:action evil"), "{line}");
        }
    }
    // The export still reads back as PDDL with the same number of actions.
    let back = obtea_pddl::to_scenario(
        &obtea_pddl::parse_domain("d.pddl", &d).unwrap(),
        &obtea_pddl::parse_problem("p.pddl", &p).unwrap(),
    );
    assert!(back.is_ok(), "{:?}", back.err());
}

#[test]
fn errors_quote_user_text_escaped_and_cut() {
    let big = "9".repeat(5000);
    let d = format!(
        "(define (domain d) (:requirements :strips :action-costs) (:predicates (p))\n\
         (:functions (total-cost) - number)\n\
         (:action a :parameters () :precondition (and) :effect (and (p) (increase (total-cost) {big}))))"
    );
    let e = parse_domain("d.pddl", &d).unwrap_err().to_string();
    assert!(
        e.len() < 400 && e.starts_with("d.pddl:3:"),
        "{} bytes: {e}",
        e.len()
    );
    let d = "(define (domain d) (:predicates (p)) \
             (:action a :parameters () :precondition (and (room\u{1b}[2Ja)) :effect (and (p))))";
    let p = "(define (problem q) (:domain d) (:init) (:goal (p)))";
    let e = match parse_domain("d.pddl", d) {
        Err(e) => e,
        Ok(dd) => to_scenario(&dd, &parse_problem("p.pddl", p).unwrap())
            .err()
            .expect("an unknown predicate is an error"),
    };
    assert!(
        !e.to_string().contains('\u{1b}') && e.to_string().contains("room\\u{1b}[2"),
        "{e}"
    );
}
