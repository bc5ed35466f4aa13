//! Hostile and careless inputs (issue #10): costs beyond `MAX_ACTION_COST`, grounding and
//! reading bounds, control characters in echoed text, hyphenated and `Busy()` goal literals,
//! and the structured errors of `ScenarioBuilder` and the DNF limits.

use obtea_scenario::{
    BuildIssue, DnfLimits, GoalError, GroundingLimit, GroundingLimits, LoadLimits, ReadError,
    Scenario, ScenarioBuilder, ScenarioError, MAX_ACTION_COST,
};
use std::time::{Duration, Instant};

/// A scenario whose one action has the cost `cost` (TOML text, inserted verbatim).
fn with_cost(cost: &str) -> String {
    format!(
        r#"[types]
Lamp = ["L1"]

[predicates]
On = ["Lamp"]

[[action]]
signature = "TurnOn(x: Lamp)"
cost = {cost}
add = ["On(x)"]
"#
    )
}

#[test]
fn costs_above_the_maximum_are_rejected_where_they_are_written() {
    assert!(Scenario::from_toml("f.toml", &with_cost(&MAX_ACTION_COST.to_string())).is_ok());
    for cost in [MAX_ACTION_COST + 1, i64::MAX as u64] {
        let e = Scenario::from_toml("f.toml", &with_cost(&cost.to_string())).unwrap_err();
        let d = e.diagnostics();
        assert_eq!(d.len(), 1, "{e}");
        // `cost = ` is 7 characters: the value starts at column 8 of line 9.
        assert_eq!(d[0].location.to_string(), "f.toml:9:8");
        assert!(
            d[0].message.contains("maximum action cost"),
            "{}",
            d[0].message
        );
    }
    // Beyond i64 the TOML parser itself refuses the number, also located.
    let e = Scenario::from_toml("f.toml", &with_cost("18446744073709551615")).unwrap_err();
    assert_eq!(e.diagnostics()[0].location.line, 9);
}

#[test]
fn the_builder_rejects_costs_above_the_maximum() {
    let mut b = ScenarioBuilder::new("t");
    b.add_type("Lamp", &["L1"]);
    b.add_predicate("On", &["Lamp"]);
    b.add_action("TurnOn(L1)", &[], &["On(L1)"], &[], MAX_ACTION_COST);
    b.add_action("Big(L1)", &[], &["On(L1)"], &[], MAX_ACTION_COST + 1);
    let e = b.finish().unwrap_err();
    assert_eq!(
        e.issues,
        vec![BuildIssue::CostTooLarge {
            action: "Big(L1)".into(),
            cost: MAX_ACTION_COST + 1
        }]
    );
}

#[test]
fn builder_errors_are_structured() {
    let mut b = ScenarioBuilder::new("t");
    b.add_type("Lamp", &["L1"]);
    b.add_type("Lamp", &["L2"]);
    b.add_predicate("On", &["Lamp", "Colour"]);
    b.add_predicate("Off", &["Lamp"]);
    b.add_action(
        "A",
        &["Off(L1)", "~Off(L1)"],
        &["~Off(L1)"],
        &["Nope(L1)"],
        1,
    );
    b.initial(&["~Off(L1)"]);
    let issues = b.finish().unwrap_err().issues;
    assert_eq!(
        issues,
        vec![
            BuildIssue::DuplicateType("Lamp".into()),
            BuildIssue::UnknownType {
                predicate: "On".into(),
                ty: "Colour".into()
            },
            BuildIssue::NegatedAtom {
                context: "action `A`".into(),
                atom: "Off(L1)".into()
            },
            BuildIssue::UnknownAtom {
                context: "action `A`".into(),
                atom: "Nope(L1)".into()
            },
            BuildIssue::ContradictoryPreconditions { action: "A".into() },
            BuildIssue::NegatedAtom {
                context: "initial state".into(),
                atom: "Off(L1)".into()
            },
        ]
    );
}

/// `n` objects of one type and a two-parameter schema: n² ground actions, n² atoms.
fn square(n: usize) -> String {
    let objs: Vec<String> = (0..n).map(|i| format!("\"o{i}\"")).collect();
    format!(
        r#"[types]
Obj = [{}]

[predicates]
Link = ["Obj", "Obj"]

[[action]]
signature = "Connect(x: Obj, y: Obj)"
cost = 1
add = ["Link(x, y)"]
"#,
        objs.join(", ")
    )
}

#[test]
fn grounding_is_bounded() {
    let text = square(40);
    assert_eq!(
        Scenario::from_toml("f.toml", &text).unwrap().actions.len(),
        1600
    );
    let limits = |max_atoms, max_ground_actions| GroundingLimits {
        max_atoms,
        max_ground_actions,
        ..GroundingLimits::default()
    };
    match Scenario::from_toml_with("f.toml", &text, &limits(1000, 10_000)) {
        Err(e @ ScenarioError::Limit { .. }) => {
            assert!(e.is_limit());
            // Located at the predicate whose atoms overflow.
            assert!(e.to_string().starts_with("f.toml:5:1: "), "{e}");
            let ScenarioError::Limit { limit, .. } = e else {
                unreachable!()
            };
            assert_eq!(limit, GroundingLimit::TooManyAtoms { limit: 1000 });
        }
        other => panic!("{other:?}"),
    }
    match Scenario::from_toml_with("f.toml", &text, &limits(10_000, 1000)) {
        Err(ScenarioError::Limit { location, limit }) => {
            assert_eq!(limit, GroundingLimit::TooManyActions { limit: 1000 });
            assert_eq!((location.line, location.column), (8, 13)); // the signature
        }
        other => panic!("{other:?}"),
    }
    let tight_memory = GroundingLimits {
        max_bytes: 10_000,
        ..GroundingLimits::default()
    };
    assert!(matches!(
        Scenario::from_toml_with("f.toml", &text, &tight_memory),
        Err(ScenarioError::Limit {
            limit: GroundingLimit::TooMuchMemory { .. },
            ..
        })
    ));
    let past = GroundingLimits {
        deadline: Some(Instant::now()),
        ..GroundingLimits::default()
    };
    assert!(matches!(
        Scenario::from_toml_with("f.toml", &text, &past),
        Err(ScenarioError::Limit {
            limit: GroundingLimit::Deadline,
            ..
        })
    ));
    // The same bounds hold for scenarios built in code.
    let mut b = ScenarioBuilder::new("t");
    let names: Vec<String> = (0..100).map(|i| format!("o{i}")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    b.add_type("Obj", &refs);
    b.add_predicate("Link", &["Obj", "Obj"]);
    b.limits(limits(1000, 10));
    assert_eq!(
        b.finish().unwrap_err().issues,
        vec![BuildIssue::Limit(GroundingLimit::TooManyAtoms {
            limit: 1000
        })]
    );
}

#[test]
fn a_huge_product_is_refused_before_it_is_built() {
    // 1000 objects, a 4-parameter predicate: 10^12 atoms, refused at once.
    let objs: Vec<String> = (0..1000).map(|i| format!("\"o{i}\"")).collect();
    let text = format!(
        "[types]\nObj = [{}]\n\n[predicates]\nRel = [\"Obj\", \"Obj\", \"Obj\", \"Obj\"]\n",
        objs.join(", ")
    );
    let e = Scenario::from_toml("f.toml", &text).unwrap_err();
    assert!(e.is_limit(), "{e}");
}

#[cfg(unix)]
#[test]
fn the_loader_refuses_devices_and_oversized_files() {
    let e = Scenario::from_file("/dev/zero").unwrap_err();
    assert!(
        matches!(e, ScenarioError::Read(ReadError::NotRegularFile { .. })),
        "{e}"
    );
    let path = std::env::temp_dir().join(format!("obtea-cap-{}.toml", std::process::id()));
    std::fs::write(&path, square(3)).unwrap();
    let small = LoadLimits {
        max_file_bytes: 10,
        ..LoadLimits::default()
    };
    let e = Scenario::from_file_with(&path, &small).unwrap_err();
    assert!(matches!(e, ScenarioError::Read(ReadError::TooLarge { .. })) && e.is_limit());
    assert!(Scenario::from_file(&path).is_ok());
    std::fs::remove_file(&path).ok();
}

#[test]
fn diagnostics_escape_control_characters_and_cap_names() {
    // The TOML escape `\u001b` puts a real ESC into the type name.
    let text = "[types]\nItem = [\"cup\"]\n\n[predicates]\nOn = [\"It\\u001b[31mem\"]\n";
    let e = Scenario::from_toml("f\u{7}.toml", text).unwrap_err();
    let msg = e.to_string();
    assert!(!msg.contains('\u{1b}') && !msg.contains('\u{7}'), "{msg:?}");
    assert!(
        msg.contains("It\\u{1b}[31mem") && msg.starts_with("f\\u{7}.toml:5:"),
        "{msg}"
    );
    let long = "x".repeat(100_000);
    let text = format!("[types]\nItem = [\"cup\"]\n\n[predicates]\nOn = [\"{long}\"]\n");
    let msg = Scenario::from_toml("f.toml", &text)
        .unwrap_err()
        .to_string();
    assert!(msg.len() < 1000, "{} bytes", msg.len());
}

fn shop() -> Scenario {
    let text = r#"[types]
Item = ["Ice-Cream", "Tea"]
Place = ["Table-1", "Bar"]

[predicates]
On = ["Item", "Place"]
Busy = []

[[action]]
signature = "Serve(x: Item, p: Place)"
cost = 1
pre = ["~Busy()"]
add = ["On(x, p)"]
"#;
    Scenario::from_toml("shop.toml", text).unwrap()
}

#[test]
fn goals_accept_hyphenated_names_and_empty_parentheses() {
    let sc = shop();
    for goal in [
        "On(Ice-Cream,Table-1)",
        "On_Ice-Cream_Table-1",
        "On(Tea, Bar) & ~Busy()",
    ] {
        let g = sc
            .parse_goal(goal)
            .unwrap_or_else(|e| panic!("{goal}: {e}"));
        assert_eq!(g.dnf.terms.len(), 1);
    }
    assert_eq!(
        sc.parse_goal("On(Ice-Cream,Table-1)")
            .unwrap()
            .formula
            .to_string(),
        "On(Ice-Cream,Table-1)"
    );
    // A misspelt hyphenated name gets its suggestion.
    let GoalError::Semantic(issues) = sc.parse_goal("On(Ice-Crem,Table-1)").unwrap_err() else {
        panic!()
    };
    assert_eq!(issues[0].suggestion.as_deref(), Some("Ice-Cream"));
}

#[test]
fn goal_reports_escape_and_cap_the_quoted_text() {
    let sc = shop();
    let text = format!("On(Tea,Bar) & \u{1b}]0;pwned\u{7} {}", "x".repeat(10_000));
    let e = sc.parse_goal(&text).unwrap_err();
    let report = e.report("--goal\u{1b}", &text);
    assert!(
        !report.contains('\u{1b}') && !report.contains('\u{7}'),
        "{report:?}"
    );
    assert!(report.contains("\\u{1b}]0;pwned\\u{7}"), "{report}");
    assert!(report.len() < 1200, "{} bytes", report.len());
    // The caret still sits under the offending character.
    let lines: Vec<&str> = report.lines().collect();
    let (quoted, caret) = (lines[2], lines[3]);
    let col = caret.find('^').unwrap();
    assert!(quoted[col..].starts_with("\\u{1b}"), "{quoted}\n{caret}");
}

#[test]
fn dnf_limits_reach_the_goal_checker() {
    let sc = shop();
    let goal = vec!["(On(Tea,Bar) | On(Tea,Table-1) | On(Ice-Cream,Bar))"; 14].join(" & ");
    let deadline = DnfLimits {
        max_terms: usize::MAX,
        max_literals: usize::MAX,
        deadline: Some(Instant::now() - Duration::from_millis(1)),
    };
    let e = sc.parse_goal_with_limits(&goal, &deadline).unwrap_err();
    assert!(e.is_limit(), "{e}");
    let e = sc
        .parse_goal_with_cap("(On(Tea,Bar) | Busy) & (On(Tea,Table-1) | Busy())", 1)
        .unwrap_err();
    assert!(
        matches!(e, GoalError::TooManyTerms(_)) && !e.is_limit(),
        "{e}"
    );
}
