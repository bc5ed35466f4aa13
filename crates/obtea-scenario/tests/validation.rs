//! Bad scenario files: every problem is reported, at once, with its exact `file:line:col` and a
//! message a person can act on; nothing panics.

use obtea_scenario::{ReadError, Scenario, ScenarioError};

/// Loads `text` as `f.toml`; it must fail. Returns the diagnostics as `file:line:col: message`.
fn diagnostics(text: &str) -> Vec<String> {
    match Scenario::from_toml("f.toml", text) {
        Ok(_) => panic!("accepted an invalid scenario:\n{text}"),
        Err(e @ (ScenarioError::Read(_) | ScenarioError::Limit { .. })) => {
            panic!("unexpected read or limit error: {e}")
        }
        Err(e) => {
            let d: Vec<String> = e.diagnostics().iter().map(ToString::to_string).collect();
            // The error's Display is the same list, one per line.
            assert_eq!(e.to_string(), d.join("\n"));
            d
        }
    }
}

/// Asserts the diagnostics are exactly `want`: one per entry, at that location, with a message
/// containing every given substring.
#[track_caller]
fn expect(text: &str, want: &[(&str, &[&str])]) {
    let got = diagnostics(text);
    assert_eq!(
        got.len(),
        want.len(),
        "wanted {} diagnostic(s), got:\n{}",
        want.len(),
        got.join("\n")
    );
    for (g, (loc, subs)) in got.iter().zip(want) {
        let prefix = format!("{loc}: ");
        assert!(
            g.starts_with(&prefix),
            "wanted a diagnostic at {loc}, got `{g}`\nall:\n{}",
            got.join("\n")
        );
        for s in *subs {
            assert!(g.contains(s), "diagnostic `{g}` should mention `{s}`");
        }
    }
}

/// A small valid scenario the tests below break in one place each.
const VALID: &str = r#"[types]
Item = ["cup", "book"]
Place = ["table", "shelf"]

[predicates]
On = ["Item", "Place"]
Holding = ["Item"]
HandFree = []

[[action]]
signature = "Pick(x: Item, y: Place)"
cost = 2
pre = ["HandFree", "On(x, y)"]
add = ["Holding(x)"]
del = ["HandFree", "On(x, *)"]

[initial]
state = ["HandFree", "On(cup, table)"]
"#;

#[test]
fn the_valid_base_loads() {
    let sc = Scenario::from_toml("f.toml", VALID).unwrap();
    assert_eq!(sc.n_atoms(), 4 + 2 + 1);
    assert_eq!(sc.actions.len(), 4);
    let pick = &sc.actions[sc.action_by_name("Pick(cup,table)").unwrap() as usize];
    // `On(x, *)` deletes every placement of the cup.
    let del: Vec<&str> = pick.del.iter().map(|a| sc.atom_name(a)).collect();
    assert_eq!(del, ["On(cup,table)", "On(cup,shelf)", "HandFree"]);
}

#[test]
fn malformed_toml_is_a_located_syntax_error() {
    expect(
        "[types]\nItem = [\"cup\", \"book\"\nPlace = [\"table\"]\n",
        &[("f.toml:3:1", &["invalid array", "expected `]`"])],
    );
    expect(
        "[types]\nItem = [\"cup\"]\n[predicates\n",
        &[("f.toml:3:12", &["invalid table header"])],
    );
}

#[test]
fn unknown_top_level_key() {
    expect(
        "[types]\nItem = [\"cup\"]\n\n[predicate]\nOn = [\"Item\"]\n",
        &[("f.toml:4:2", &["unknown field `predicate`", "predicates"])],
    );
}

#[test]
fn unknown_key_in_an_action() {
    let text = VALID.replace("cost = 2", "costs = 2");
    expect(&text, &[("f.toml:12:1", &["unknown field `costs`"])]);
}

#[test]
fn unknown_type_in_a_predicate() {
    let text = VALID.replace(r#"Holding = ["Item"]"#, r#"Holding = ["Itme"]"#);
    expect(
        &text,
        &[(
            "f.toml:7:12",
            &[
                "unknown type `Itme` in predicate `Holding`",
                "did you mean `Item`?",
            ],
        )],
    );
}

#[test]
fn unknown_type_in_a_signature() {
    let text = VALID.replace("Pick(x: Item, y: Place)", "Pick(x: Item, y: Plaice)");
    expect(
        &text,
        &[(
            "f.toml:11:31",
            &["unknown type `Plaice`", "did you mean `Place`?"],
        )],
    );
}

#[test]
fn unknown_object_in_a_literal() {
    let text = VALID.replace(
        r#"pre = ["HandFree", "On(x, y)"]"#,
        r#"pre = ["HandFree", "On(x, y)", "On(cup, tabel)"]"#,
    );
    expect(
        &text,
        &[(
            "f.toml:13:41",
            &[
                "precondition",
                "unknown variable or object `tabel`",
                "did you mean `table`?",
            ],
        )],
    );
}

#[test]
fn unknown_object_in_a_signature() {
    let text = format!("{VALID}\n[[action]]\nsignature = \"Shelve(x: Item, shelve)\"\ncost = 1\n");
    expect(
        &text,
        &[(
            "f.toml:21:30",
            &[
                "unknown object `shelve` in the signature",
                "`shelve: Type`",
                "did you mean `shelf`?",
            ],
        )],
    );
}

#[test]
fn unknown_predicate_in_pre_add_and_del() {
    let text = VALID
        .replace(
            r#"pre = ["HandFree", "On(x, y)"]"#,
            r#"pre = ["HandsFree", "On(x, y)"]"#,
        )
        .replace(r#"add = ["Holding(x)"]"#, r#"add = ["Holdng(x)"]"#)
        .replace(
            r#"del = ["HandFree", "On(x, *)"]"#,
            r#"del = ["HandFree", "Onn(x, *)"]"#,
        );
    expect(
        &text,
        &[
            (
                "f.toml:13:9",
                &[
                    "precondition: unknown predicate `HandsFree`",
                    "did you mean `HandFree`?",
                ],
            ),
            (
                "f.toml:14:9",
                &[
                    "add effect: unknown predicate `Holdng`",
                    "did you mean `Holding`?",
                ],
            ),
            (
                "f.toml:15:21",
                &[
                    "delete effect: unknown predicate `Onn`",
                    "did you mean `On`?",
                ],
            ),
        ],
    );
}

#[test]
fn wrong_arity() {
    let text = VALID.replace(r#"add = ["Holding(x)"]"#, r#"add = ["Holding(x, y)"]"#);
    expect(
        &text,
        &[(
            "f.toml:14:9",
            &["add effect", "`Holding` takes 1 argument(s), found 2"],
        )],
    );
    let text = VALID.replace(
        r#"state = ["HandFree", "On(cup, table)"]"#,
        r#"state = ["HandFree(cup)", "On(cup, table)"]"#,
    );
    expect(
        &text,
        &[(
            "f.toml:18:11",
            &["initial state", "`HandFree` takes 0 argument(s), found 1"],
        )],
    );
}

#[test]
fn wrong_argument_type_of_a_constant_and_of_a_variable() {
    // A constant of the wrong type.
    let text = VALID.replace(
        r#"add = ["Holding(x)"]"#,
        r#"add = ["Holding(x)", "On(x, book)"]"#,
    );
    expect(
        &text,
        &[(
            "f.toml:14:29",
            &["argument 2 of `On` must be of type `Place`; `book` is not"],
        )],
    );
    // A variable whose type is not (wholly) the parameter's.
    let text = VALID.replace(r#"add = ["Holding(x)"]"#, r#"add = ["Holding(y)"]"#);
    expect(
        &text,
        &[(
            "f.toml:14:17",
            &[
                "argument 1 of `Holding` must be of type `Item`",
                "`y: Place` can be `table`",
            ],
        )],
    );
}

#[test]
fn duplicate_type() {
    // Within one table TOML itself rejects the key; across [types] and [supertypes] the loader does.
    expect(
        "[types]\nItem = [\"cup\"]\nItem = [\"book\"]\n",
        &[("f.toml:3:1", &["duplicate key"])],
    );
    expect(
        "[types]\nItem = [\"cup\"]\nPlace = [\"table\"]\n\n[supertypes]\nItem = [\"Place\"]\n",
        &[("f.toml:6:1", &["type `Item` is declared twice"])],
    );
}

#[test]
fn duplicate_ground_action() {
    // `Pick(x: Item, y: Place)` already grounds to `Pick(cup,shelf)`.
    let text = format!("{VALID}\n[[action]]\nsignature = \"Pick(cup, shelf)\"\ncost = 1\n");
    expect(
        &text,
        &[(
            "f.toml:21:13",
            &["ground action `Pick(cup,shelf)` is defined twice"],
        )],
    );
}

#[test]
fn negative_cost() {
    let text = VALID.replace("cost = 2", "cost = -2");
    expect(
        &text,
        &[(
            "f.toml:12:8",
            &["cost must be a non-negative integer, found -2"],
        )],
    );
}

#[test]
fn wildcard_outside_delete_effects() {
    let text = VALID
        .replace(
            r#"pre = ["HandFree", "On(x, y)"]"#,
            r#"pre = ["HandFree", "On(x, *)"]"#,
        )
        .replace(r#"add = ["Holding(x)"]"#, r#"add = ["Holding(*)"]"#);
    expect(
        &text,
        &[
            (
                "f.toml:13:27",
                &["precondition: `*` is only allowed in delete effects"],
            ),
            (
                "f.toml:14:17",
                &["add effect: `*` is only allowed in delete effects"],
            ),
        ],
    );
    let text = format!("{VALID}\n[[action]]\nsignature = \"Shelve(x: Item, *)\"\ncost = 1\n");
    expect(
        &text,
        &[("f.toml:21:30", &["`*` is not allowed in a signature"])],
    );
    let text = VALID.replace(
        r#"state = ["HandFree", "On(cup, table)"]"#,
        r#"state = ["HandFree", "On(cup, *)"]"#,
    );
    expect(
        &text,
        &[(
            "f.toml:18:31",
            &["initial state: `*` is only allowed in delete effects"],
        )],
    );
}

#[test]
fn a_type_that_is_also_an_object() {
    expect(
        "[types]\nItem = [\"cup\", \"Place\"]\nPlace = [\"table\"]\n",
        &[("f.toml:3:1", &["`Place` is both a type and an object"])],
    );
}

#[test]
fn a_variable_named_like_an_object() {
    let text = VALID.replace("(x", "(cup");
    assert!(text.contains("Pick(cup: Item, y: Place)") && text.contains("On(cup, *)"));
    expect(
        &text,
        &[(
            "f.toml:11:19",
            &["variable `cup` has the name of an object; rename it"],
        )],
    );
}

#[test]
fn alias_to_an_unknown_object() {
    let text = VALID.replace(
        "[predicates]",
        "[aliases]\nmug = \"cupp\"\nCup = \"cup\"\n\n[predicates]",
    );
    expect(
        &text,
        &[(
            "f.toml:6:7",
            &[
                "alias `mug` names unknown object `cupp`",
                "did you mean `cup`?",
            ],
        )],
    );
    let text = VALID.replace("[predicates]", "[aliases]\ncup = \"book\"\n\n[predicates]");
    expect(
        &text,
        &[("f.toml:6:1", &["alias `cup` is already an object name"])],
    );
}

#[test]
fn invalid_default_goal_names_the_closest_predicate() {
    let text = format!("{VALID}\n[goal]\ndefault = \"On(cup,shelf) & Holdin(book)\"\n");
    expect(
        &text,
        &[(
            "f.toml:21:28",
            &[
                "default goal: unknown predicate `Holdin`",
                "did you mean `Holding`?",
            ],
        )],
    );
    // Syntax errors in example goals point into the string, too.
    let text = format!(
        "{VALID}\n[[example]]\ninstruction = \"Shelve the cup.\"\ngoal = \"On(cup,shelf) &\"\n"
    );
    expect(&text, &[("f.toml:22:24", &["example goal: syntax error"])]);
}

#[test]
fn initial_state_with_an_unknown_and_a_duplicated_atom() {
    let text = VALID.replace(
        r#"state = ["HandFree", "On(cup, table)"]"#,
        r#"state = ["HandFree", "On(cup, table)", "On(cup, sofa)", "HandFree", "~Holding(cup)"]"#,
    );
    expect(
        &text,
        &[
            (
                "f.toml:18:49",
                &["initial state: unknown variable or object `sofa`"],
            ),
            (
                "f.toml:18:57",
                &["initial state: `HandFree` is listed twice"],
            ),
            (
                "f.toml:18:69",
                &["list the true atoms only", "closed world"],
            ),
        ],
    );
}

#[test]
fn a_missing_file_is_an_io_error() {
    let path = std::env::temp_dir().join("obtea-scenario-no-such-dir/none.toml");
    match Scenario::from_file(&path) {
        Err(e @ ScenarioError::Read(ReadError::Io { .. })) => {
            assert!(e.diagnostics().is_empty());
            let msg = e.to_string();
            assert!(
                msg.starts_with("cannot read ") && msg.contains("none.toml"),
                "{msg}"
            );
        }
        Err(e) => panic!("wanted an I/O error, got {e}"),
        Ok(_) => panic!("loaded a file that does not exist"),
    }
}

/// One file with many different problems: all are reported, in file order, in one go.
#[test]
fn every_problem_is_reported_at_once() {
    let text = r#"[types]
Item = ["cup", "book"]
Place = ["table", "shelf"]
Item2 = ["Place"]

[aliases]
mug = "cupp"

[predicates]
On = ["Item", "Plaec"]
Holding = ["Item"]
HandFree = []

[[action]]
signature = "Pick(x: Itm)"
cost = 2
pre = ["HandFree"]
add = ["Holding(x)"]

[[action]]
signature = "Drop(x: Item)"
cost = -1
pre = ["Holding(x)"]
add = ["HandFree", "Holding(*)"]
del = ["Holding(x, x)"]

[[action]]
signature = "Wait"
cost = 1
pre = ["Hand(cup)", "Holding(table)"]

[initial]
state = ["HandFree", "HandFree", "Holding(spoon)"]

[goal]
default = "Holdng(cup)"
"#;
    let got = diagnostics(text);
    let want = [
        ("f.toml:3:1", "`Place` is both a type and an object"),
        ("f.toml:7:7", "alias `mug` names unknown object `cupp`"),
        ("f.toml:10:15", "unknown type `Plaec` in predicate `On`"),
        ("f.toml:15:22", "unknown type `Itm`"),
        ("f.toml:22:8", "cost must be a non-negative integer"),
        // The rest of an action with a bad cost is still checked.
        (
            "f.toml:24:29",
            "add effect: `*` is only allowed in delete effects",
        ),
        (
            "f.toml:25:9",
            "delete effect: `Holding` takes 1 argument(s), found 2",
        ),
        ("f.toml:30:9", "precondition: unknown predicate `Hand`"),
        (
            "f.toml:30:30",
            "argument 1 of `Holding` must be of type `Item`; `table` is not",
        ),
        ("f.toml:33:22", "`HandFree` is listed twice"),
        ("f.toml:33:43", "unknown variable or object `spoon`"),
        ("f.toml:36:12", "default goal: unknown predicate `Holdng`"),
    ];
    assert!(got.len() >= 5);
    assert_eq!(got.len(), want.len(), "got:\n{}", got.join("\n"));
    for (g, (loc, msg)) in got.iter().zip(want) {
        assert!(
            g.starts_with(&format!("{loc}: ")) && g.contains(msg),
            "wanted `{loc}: …{msg}…`, got `{g}`\nall:\n{}",
            got.join("\n")
        );
    }
}

/// Every prefix of a valid file (cut at any character) loads or fails with diagnostics; none
/// panics.
#[test]
fn truncated_files_never_panic() {
    let full = format!("{VALID}\n[aliases]\nmug = \"cup\"\n\n[goal]\ndefault = \"On_mug_shelf & ~Holding(book)\"\n");
    assert!(Scenario::from_toml("f.toml", &full).is_ok());
    for (i, _) in full.char_indices() {
        if let Err(e) = Scenario::from_toml("f.toml", &full[..i]) {
            assert!(
                !e.diagnostics().is_empty(),
                "no diagnostic for the prefix of {i} bytes"
            );
        }
    }
}

/// The complete example of docs/scenario-format.md loads and has the counts the text states.
#[test]
fn the_format_docs_example_loads() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario-format.md");
    let doc = std::fs::read_to_string(path).unwrap();
    let example = doc
        .find("## A complete small example")
        .expect("the example section");
    let start =
        example + doc[example..].find("```toml\n").expect("a ```toml block") + "```toml\n".len();
    let block = &doc[start..start + doc[start..].find("```").unwrap()];
    let sc = Scenario::from_toml("scenario-format.md", block).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sc.n_atoms(), 11);
    assert_eq!(sc.actions.len(), 10);
    let go = &sc.actions[sc.action_by_name("Go(table)").unwrap() as usize];
    let del: Vec<&str> = go.del.iter().map(|a| sc.atom_name(a)).collect();
    assert_eq!(del, ["Near(cup)", "Near(book)", "Near(shelf)"]);
    assert!(sc.action_by_name("Put(cup,shelf)").is_some());
    assert!(sc.parse_goal(&sc.examples[0].goal).is_ok());
}
