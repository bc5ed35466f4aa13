//! Names that are legal in a scenario yet hostile to an export's syntax: every export stays
//! well-formed and carries no raw control or bidi character.

use obtea_bt::Node;
use obtea_export::*;
use obtea_planner::{plan, PlannerConfig};
use obtea_scenario::Scenario;

const HOSTILE: &[&str] = &[
    "a---b",
    "a--",
    "-->",
    "Ev\u{1b}[2Jil",
    "x\n(define (domain evil))\n;",
    "r\u{202e}tl",
    "q\"'<&>\\",
    "del\u{7f}csi\u{9b}",
];

fn cafe_tree() -> (Scenario, Node) {
    let sc = Scenario::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/cafe.toml"
    ))
    .unwrap();
    let goal = sc.parse_goal("On(Coffee,Table1) & Active(AC)").unwrap();
    let r = plan(
        &sc,
        &goal.subgoals(sc.n_atoms()),
        &sc.initial_state,
        &PlannerConfig::default(),
    )
    .unwrap();
    (sc, r.tree)
}

fn assert_no_raw_unsafe(what: &str, text: &str) {
    if let Some(c) = text
        .chars()
        .find(|&c| obtea_logic::is_unsafe_char(c) && c != '\n')
    {
        panic!("{what}: raw {c:?} in output");
    }
}

#[test]
fn btcpp_xml_is_well_formed_for_any_scenario_or_action_name() {
    let (mut sc, tree) = cafe_tree();
    for name in HOSTILE {
        sc.name = name.to_string();
        sc.actions[0].name = format!("{name}-act");
        let xml = to_btcpp_xml(&tree, &sc, &sc.name);
        assert_no_raw_unsafe(name, &xml);
        let doc = roxmltree::Document::parse(&xml)
            .unwrap_or_else(|e| panic!("{name:?}: not well-formed: {e}\n{xml}"));
        let comment = doc
            .root()
            .children()
            .find(|n| n.is_comment())
            .and_then(|n| n.text())
            .unwrap();
        assert!(!comment.contains("--"), "{comment}");
    }
}

#[test]
fn dot_and_py_trees_carry_no_raw_control_characters() {
    let (mut sc, tree) = cafe_tree();
    for name in HOSTILE {
        sc.name = name.to_string();
        sc.actions[0].name = format!("{name}-act");
        let dot = to_dot(&tree, &sc);
        assert_no_raw_unsafe(name, &dot);
        // Every `"` that is not escaped opens or closes a string: an even count per line.
        for line in dot.lines() {
            let unescaped = line
                .replace("\\\\", "")
                .replace("\\\"", "")
                .matches('"')
                .count();
            assert_eq!(unescaped % 2, 0, "{line}");
        }
        let py = to_py_trees_module(&tree, &sc);
        assert_no_raw_unsafe(name, &py);
    }
}

#[test]
fn svg_from_hostile_names_is_well_formed_xml() {
    let (mut sc, tree) = cafe_tree();
    sc.name = "Ev\u{1b}[2Jil--".into();
    sc.actions[0].name = "del\u{7f}\u{1b}x".into();
    match render_svg(&to_dot(&tree, &sc)) {
        Ok(svg) => {
            assert_no_raw_unsafe("svg", &svg);
            roxmltree::Document::parse_with_options(
                &svg,
                roxmltree::ParsingOptions {
                    allow_dtd: true,
                    ..Default::default()
                },
            )
            .unwrap_or_else(|e| panic!("SVG not well-formed: {e}"));
        }
        // Without Graphviz there is nothing to render; the dot test covers the input.
        Err(ExportError::DotNotFound) => eprintln!("dot not installed: SVG not checked"),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn the_until_goal_root_checks_the_goal_then_reticks_the_tree() {
    let (sc, tree) = cafe_tree();
    let goal = sc
        .parse_goal("On(Coffee,Table1) & Active(AC) | Closed(Curtain)")
        .unwrap();
    let xml = to_btcpp_xml_until_goal(&tree, &sc, "cafe", &goal.dnf.terms);
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let bt = doc
        .descendants()
        .find(|n| n.has_tag_name("BehaviorTree"))
        .unwrap();
    let root = bt.children().find(|n| n.is_element()).unwrap();
    assert_eq!(root.tag_name().name(), "ReactiveFallback");
    let kids: Vec<_> = root.children().filter(|n| n.is_element()).collect();
    assert_eq!(kids.len(), 2);
    // The goal: one alternative per DNF term.
    let terms = kids[0].children().filter(|n| n.is_element()).count();
    assert_eq!(terms, goal.dnf.terms.len());
    assert_eq!(kids[1].tag_name().name(), "KeepRunningUntilFailure");
    // Every condition ID used (the goal's included) is declared once in the model.
    let declared: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Condition"))
        .filter_map(|n| n.attribute("ID"))
        .collect();
    let closed = NodeIds::new(&sc)
        .literal(obtea_scenario::Literal {
            atom: sc.atom_by_name("Closed(Curtain)").unwrap(),
            positive: true,
        })
        .to_string();
    assert!(declared.contains(&closed.as_str()), "{xml}");
    let mut unique = declared.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), declared.len());
    // The bare export is the tree alone.
    assert!(!to_btcpp_xml(&tree, &sc, "cafe").contains("KeepRunningUntilFailure"));
}
