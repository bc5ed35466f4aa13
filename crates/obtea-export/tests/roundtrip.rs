//! JSON export → import gives the same tree and the same simulation for every RW benchmark goal;
//! malformed documents give located errors; the other exports are well-formed.

use obtea_bt::simulate;
use obtea_export::*;
use obtea_planner::{plan, PlannerConfig};
use obtea_scenario::{datasets, Scenario};

fn cafe() -> Scenario {
    Scenario::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/cafe.toml"
    ))
    .unwrap()
}

fn rw_goals() -> Vec<String> {
    let mut v = Vec::new();
    for kind in ["single", "multi", "mix"] {
        let p = datasets::default_dir().join(format!("btpg/RW_{kind}_100_processed_data.txt"));
        let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        v.extend(
            datasets::parse_btpg_goals(&text)
                .unwrap()
                .into_iter()
                .map(|g| g.goal),
        );
    }
    v
}

#[test]
fn json_round_trip_on_every_rw_goal() {
    let sc = cafe();
    let goals = rw_goals();
    assert_eq!(goals.len(), 210);
    for g in goals {
        let goal = sc.parse_goal(&g).unwrap();
        let r = plan(
            &sc,
            &goal.subgoals(sc.n_atoms()),
            &sc.initial_state,
            &PlannerConfig::default(),
        )
        .unwrap();
        let text = to_json_string(&r.tree, &sc);
        let back = from_json("t.json", &text, &sc).unwrap();
        assert_eq!(back, r.tree, "{g}");
        let (a, b) = (
            simulate(&r.tree, &sc, sc.initial_state.clone(), 1000),
            simulate(&back, &sc, sc.initial_state.clone(), 1000),
        );
        assert_eq!(
            (a.outcome, &a.actions, a.cost, a.counters),
            (b.outcome, &b.actions, b.cost, b.counters)
        );
        // The other exports are produced without trouble and name every action.
        let xml = to_btcpp_xml(&r.tree, &sc, &sc.name);
        let ids = NodeIds::new(&sc);
        for &x in &a.actions {
            assert!(xml.contains(&format!("<{} name=", ids.action(x))));
        }
        assert!(to_dot(&r.tree, &sc).starts_with("digraph"));
        assert!(to_py_trees_module(&r.tree, &sc).contains("def create_root("));
    }
}

#[test]
fn malformed_json_gives_located_errors() {
    let sc = cafe();
    let goal = sc.parse_goal("On_Coffee_Table1").unwrap();
    let r = plan(
        &sc,
        &goal.subgoals(sc.n_atoms()),
        &sc.initial_state,
        &PlannerConfig::default(),
    )
    .unwrap();
    let good = to_json_string(&r.tree, &sc);
    let cases: Vec<(String, &str)> = vec![
        (
            "{\"schema\": \"obtea-tree\",\n \"version\": 1,\n \"tree\": [".into(),
            "t.json:3:",
        ),
        (
            good.replacen("\"version\": 1", "\"version\": 7", 1),
            "version: unsupported version 7",
        ),
        (good.replacen("\"obtea-tree\"", "\"other\"", 1), "schema"),
        (
            good.replacen("PutDown(Coffee,Table1)", "PutDown(Coffee,Mars)", 1),
            "tree.children[1]",
        ),
        (
            good.replacen("On(Coffee,Table1)", "~Nope(X)", 1),
            "unknown atom `Nope(X)`",
        ),
        (
            good.replacen("\"type\": \"fallback\"", "\"type\": \"parallel\"", 1),
            "t.json:",
        ),
        (
            good.replacen("\"scenario\": \"cafe\"", "\"scenario\": \"kitchen\"", 1),
            "scenario",
        ),
        (String::new(), "t.json:1:"),
        ("[".repeat(10_000), "t.json:1:"),
    ];
    for (text, want) in cases {
        let e = from_json("t.json", &text, &sc).expect_err(want).to_string();
        assert!(e.contains(want), "{e:?} lacks {want:?}");
    }
    // Names quoted back from the document are echoed safely.
    let hostile = good.replacen("On(Coffee,Table1)", "\\u001b]0;x\\u0007", 1);
    let e = from_json("t\u{1b}.json", &hostile, &sc)
        .unwrap_err()
        .to_string();
    assert!(!e.contains('\u{1b}') && !e.contains('\u{7}'), "{e:?}");
    assert!(
        e.contains("\\u{1b}]0;x\\u{7}") && e.starts_with("t\\u{1b}.json"),
        "{e}"
    );
    // The plan JSON's `tree` (what the CLI and Python embed) is the document's tree.
    assert_eq!(tree_node(&r.tree, &sc), to_document(&r.tree, &sc).tree);
    // Every truncation and byte flip errs or succeeds, never panics.
    for i in (0..good.len()).step_by(7) {
        let _ = from_json("t.json", &good[..i], &sc);
        let mut b = good.clone().into_bytes();
        b[i] = b'}';
        let _ = from_json("t.json", &String::from_utf8_lossy(&b), &sc);
    }
}

#[test]
fn btcpp_document_shape() {
    let sc = cafe();
    let goal = sc.parse_goal("On_Coffee_Table1 & ~Active_AC").unwrap();
    let r = plan(
        &sc,
        &goal.subgoals(sc.n_atoms()),
        &sc.initial_state,
        &PlannerConfig::default(),
    )
    .unwrap();
    let xml = to_btcpp_xml(&r.tree, &sc, "cafe tree");
    assert!(xml.contains("<root BTCPP_format=\"4\" main_tree_to_execute=\"cafe_tree\">"));
    assert!(xml.contains("<BehaviorTree ID=\"cafe_tree\">"));
    assert!(xml.contains("<TreeNodesModel>"));
    assert!(xml.contains("<Condition ID=\"Not_Active_AC\"/>"));
    assert!(!xml.contains("<Sequence") && !xml.contains("<Fallback"));
}
