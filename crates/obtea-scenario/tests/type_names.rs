//! Type names follow the rule object names follow: `"1"` or `"a b"` as a `[types]` key was
//! accepted, and then could not be written in a goal or an export.

use obtea_scenario::{name_error, NameKind, Scenario};

fn with_type(name: &str) -> String {
    format!(
        r#"[scenario]
name = "t"
[types]
"{name}" = ["A"]
[predicates]
On = ["{name}"]
"#
    )
}

#[test]
fn bad_type_names_are_refused_at_their_line() {
    for bad in ["1", "a b", "*", "a,b"] {
        let e = Scenario::from_toml("t.toml", &with_type(bad))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a valid type name"), "{bad}: {e}");
        assert!(e.contains("t.toml:4:"), "{bad}: {e}");
    }
}

#[test]
fn the_rule_is_one_function_for_every_caller() {
    assert!(name_error(NameKind::Type, "Cup").is_none());
    assert!(name_error(NameKind::Object, "cup-1_b").is_none());
    assert!(name_error(NameKind::Predicate, "On_Top").is_some());
    let shown = name_error(NameKind::Object, "a\u{1b}[2J").unwrap();
    assert!(!shown.contains('\u{1b}'), "{shown}");
}
