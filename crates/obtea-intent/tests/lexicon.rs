//! The `[lexicon]` table: validation with `file:line:col`, derived forms, clarification.

use obtea_intent::{check_lexicon, parse, ClarifyReason, Lexicon};
use obtea_scenario::Scenario;

const BASE: &str = r#"
[types]
Item = ["Coffee", "VacuumCup"]
Place = ["Table3", "BrightTable6", "Bar"]
[predicates]
On = ["Item", "Place"]
[[action]]
signature = "Put(x: Item, y: Place)"
cost = 1
add = ["On(x, y)"]
"#;

fn scenario(extra: &str) -> Scenario {
    Scenario::from_toml("s.toml", &format!("{BASE}{extra}")).expect("valid scenario")
}

#[test]
fn unknown_objects_and_slots_are_located() {
    let sc = scenario(
        "[lexicon.objects]\nCofee = [\"java\"]\n[[lexicon.phrase]]\nmeans = \"On({x}, {y})\"\nsay = [\"bring {x} to {z}\"]\n",
    );
    let issues = check_lexicon(&sc);
    assert_eq!(issues.len(), 2, "{issues:?}");
    let text: Vec<String> = issues.iter().map(ToString::to_string).collect();
    assert!(
        text[0].starts_with("s.toml:12:1: [lexicon.objects]: unknown object `Cofee`"),
        "{}",
        text[0]
    );
    assert!(
        text[0].contains("Coffee"),
        "suggestion missing: {}",
        text[0]
    );
    assert!(
        text[1].starts_with("s.toml:15:9:") && text[1].contains("{z}"),
        "{}",
        text[1]
    );
}

#[test]
fn bad_means_is_located() {
    let sc = scenario("[[lexicon.phrase]]\nmeans = \"Onn({x})\"\nsay = [\"bring {x}\"]\n");
    let issues = check_lexicon(&sc);
    assert_eq!(issues.len(), 1);
    assert!(
        issues[0].to_string().starts_with("s.toml:12:10:"),
        "{}",
        issues[0]
    );
    assert!(issues[0].message.contains("Onn"));
}

#[test]
fn names_give_numbers_heads_and_modifier_free_forms() {
    let sc =
        scenario("[[lexicon.phrase]]\nmeans = \"On({x}, {y})\"\nsay = [\"bring {x} to {y}\"]\n");
    let (lex, issues) = Lexicon::build(&sc);
    assert!(issues.is_empty());
    for (text, goal) in [
        (
            "bring the vacuum cup to table three",
            "On(VacuumCup,Table3)",
        ),
        ("Bring coffee to the third table", "On(Coffee,Table3)"),
        ("bring the cup to table number 3", "On(VacuumCup,Table3)"),
        ("bring coffee to table 6", "On(Coffee,BrightTable6)"),
        (
            "bring coffee to the bright sixth table",
            "On(Coffee,BrightTable6)",
        ),
        ("bring coffees to the bar", "On(Coffee,Bar)"),
    ] {
        let p = parse(&sc, &lex, text);
        assert_eq!(p.goal_text.as_deref(), Some(goal), "{text}");
        assert!(p.goal.is_some() && p.complete, "{text}");
    }
}

#[test]
fn missing_and_unknown_things_are_asked() {
    let sc =
        scenario("[[lexicon.phrase]]\nmeans = \"On({x}, {y})\"\nsay = [\"bring {x} to {y}\"]\n");
    let lex = Lexicon::build(&sc).0;
    let p = parse(&sc, &lex, "bring me a coffee");
    let c = p.clarification.expect("where to?");
    assert_eq!(c.reason, ClarifyReason::MissingArgument);
    assert!(c.options.contains(&"Table3".to_string()));
    assert!(p.goal.is_none());
    let p = parse(&sc, &lex, "bring a pizza to the bar");
    assert_eq!(
        p.clarification.map(|c| c.reason),
        Some(ClarifyReason::UnknownObject)
    );
    assert!(p.goal.is_none());
}
