//! The checker, the prompt and the grammar, without a server (the metrics: obtea-eval).

mod common;

use common::cafe;
use obtea_llm::{
    answer_errors, check_answer, gbnf, select_examples, shape_fits, system_prompt, Blacklists,
    GrammarOptions, Syntax,
};
use obtea_scenario::datasets::parse_instruction_pairs;
use obtea_scenario::Example;
use std::path::PathBuf;

fn dataset(name: &str) -> Vec<obtea_scenario::datasets::InstructionPair> {
    let path: PathBuf = obtea_scenario::datasets::default_dir()
        .join("llm-obtea")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "cannot read {} ({e}): the tests expect shared/datasets beside the checkout",
            path.display()
        )
    });
    parse_instruction_pairs(&text).unwrap()
}

#[test]
fn every_kind_of_wrong_item_is_flagged_with_a_suggestion() {
    let sc = cafe();
    let answer = "Goal: Near_Bar & On_Coffee_Kitchen & On_Coffee & Active_Coffee";
    let c = check_answer(&sc, answer);
    assert_eq!(
        c.cleaned,
        "Near_Bar & On_Coffee_Kitchen & On_Coffee & Active_Coffee"
    );
    let e = c.result.unwrap_err();
    let errs = answer_errors(&sc, &c.cleaned, &e);
    let kinds: Vec<&str> = errs.iter().map(|x| x.kind.as_str()).collect();
    assert_eq!(
        kinds,
        [
            "unknown_predicate",
            "unknown_object",
            "wrong_arity",
            "wrong_type"
        ],
        "{errs:#?}"
    );
    assert_eq!(errs[0].suggestion.as_deref(), Some("RobotNear"));
    assert!(
        errs[1].suggestion.is_some(),
        "closest place to Kitchen: {errs:?}"
    );
    assert!(
        errs[2].message.contains("takes 2 argument(s)"),
        "{}",
        errs[2].message
    );
    assert!(
        errs[3].message.contains("must be a Appliance") || errs[3].message.contains("Appliance"),
        "{}",
        errs[3].message
    );
    assert_eq!(
        errs[3].suggestion.as_deref(),
        Some("AC"),
        "Active_Coffee → Active_AC: {errs:#?}"
    );

    let mut bl = Blacklists::default();
    bl.add(&c.cleaned, &e);
    assert_eq!(bl.predicate, ["Near", "On_Coffee"]);
    assert_eq!(bl.object, ["Kitchen", "Active_Coffee"]);
    assert!(bl.syntax.is_empty());

    // Each wrong item alone.
    for (ans, kind) in [
        ("Near_Bar", "unknown_predicate"),
        ("On_Coffee_Kitchen", "unknown_object"),
        ("On_Coffee", "wrong_arity"),
        ("Active_Coffee", "wrong_type"),
        ("On_Coffee_Table3 &", "syntax"),
        ("Active_AC & ~Active_AC", "contradiction"),
        ("Sure! I will bring it.", "syntax"),
        ("", "empty"),
    ] {
        let c = check_answer(&sc, ans);
        let e = c.result.expect_err(ans);
        assert_eq!(answer_errors(&sc, &c.cleaned, &e)[0].kind, kind, "{ans}");
    }
}

#[test]
fn every_reference_goal_of_the_dataset_passes_the_checker() {
    let sc = cafe();
    let mut n = 0;
    let mut failures = Vec::new();
    let mut aliased = 0;
    for file in ["easy.txt", "medium.txt", "hard.txt"] {
        for p in dataset(file) {
            n += 1;
            match sc.parse_goal(&p.goal) {
                Ok(g) => {
                    if p.goal.contains("WindowTable6") {
                        aliased += 1;
                        assert!(
                            g.formula.to_string().contains("BrightTable6"),
                            "alias resolved: {}",
                            g.formula
                        );
                    }
                }
                Err(e) => failures.push(format!("{file}:{}: {}: {e}", p.line, p.goal)),
            }
        }
    }
    assert_eq!(n, 100);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The dataset uses the alias 8 times; no goal names an object outside the model
    // (`ReadingNook`, mentioned in the dataset README, occurs in none of the three files).
    assert_eq!(aliased, 8);
}

#[test]
fn the_grammar_admits_every_reference_goal_shape() {
    let opts = GrammarOptions::default();
    for file in ["easy.txt", "medium.txt", "hard.txt"] {
        for p in dataset(file) {
            let f = obtea_logic::parse_formula(&p.goal).unwrap();
            assert!(shape_fits(&f, opts), "{file}:{}: {}", p.line, p.goal);
        }
    }
}

#[test]
fn the_grammar_lists_only_valid_combinations() {
    let sc = cafe();
    let g = gbnf(&sc, Syntax::Underscore, GrammarOptions::default());
    let t = &g.text;
    assert!(t.starts_with("root ::= conj | disj\n"));
    // Every predicate appears with its typed slots; types are the scenario's.
    for p in &sc.predicates {
        assert!(t.contains(&format!("\"{}_\"", p.name)), "{}", p.name);
    }
    // The alias is offered where BrightTable6 is, and non-condition objects never are.
    assert!(t.contains("\"WindowTable6\""));
    for not_condition in ["\"Anything\"", "\"Anywhere\"", "\"Up\"", "\"Down\""] {
        assert!(
            !t.contains(not_condition),
            "{not_condition} is not a condition object"
        );
    }
    // Active takes an Appliance: its rule's type has AC and no Coffee.
    let active = t.lines().find(|l| l.contains("::= \"Active_\"")).unwrap();
    let trule = active.split_whitespace().last().unwrap();
    let tline = t
        .lines()
        .find(|l| l.starts_with(&format!("{trule} ::=")))
        .unwrap();
    assert!(
        tline.contains("\"AC\"") && !tline.contains("\"Coffee\""),
        "{tline}"
    );
    // Rule names are valid GBNF identifiers.
    for l in t.lines() {
        let name = l.split(" ::= ").next().unwrap();
        assert!(
            name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-'),
            "{name}"
        );
    }
    assert!(
        g.max_chars >= 9 * "~RobotNear_BrightTable6".len(),
        "{}",
        g.max_chars
    );
    let call = gbnf(&sc, Syntax::Call, GrammarOptions::default());
    assert!(call.text.contains("\"On(\"") && call.text.contains("\",\""));
}

#[test]
fn the_prompt_has_the_four_sections_and_only_scenario_names() {
    let sc = cafe();
    let ex = select_examples(&sc.examples, 2, None);
    let p = system_prompt(&sc, &ex, Syntax::Underscore);
    for s in [
        "[Condition Predicates]",
        "[Objects]",
        "[System]",
        "[Few-shot Demonstrations]",
    ] {
        assert!(p.contains(s), "{s}\n{p}");
    }
    assert!(
        p.contains("On(Item, Place)  written  On_<Item>_<Place>"),
        "{p}"
    );
    assert!(p.contains("<Appliance>: AC, HallLight, TubeLight"), "{p}");
    assert!(p.contains("BrightTable6 (also called WindowTable6)"), "{p}");
    assert!(p.contains("<Location>: any <Item> or <Place>"), "{p}");
    assert!(!p.contains("Anywhere") && !p.contains("SwitchMode"), "{p}");
    // Demonstrations are rewritten in the prompt's syntax.
    assert!(
        p.contains("Instruction: Please switch on the hall light.\nGoal: Active_HallLight"),
        "{p}"
    );
    assert!(p.contains("Goal: On_Water_Table2"), "{p}");
    assert!(!p.contains("Make it cooler"), "only k = 2 examples");
    let p0 = system_prompt(&sc, &[], Syntax::Underscore);
    assert!(!p0.contains("[Few-shot Demonstrations]"));
}

#[test]
fn an_item_is_never_its_own_demonstration() {
    let pool: Vec<Example> = dataset("easy.txt")
        .into_iter()
        .map(|p| Example {
            instruction: p.instruction,
            goal: p.goal,
        })
        .collect();
    for item in &pool {
        let ex = select_examples(
            &pool,
            5,
            Some(&format!("  {}  ", item.instruction.to_uppercase())),
        );
        assert_eq!(ex.len(), 5);
        assert!(ex.iter().all(|e| e.instruction != item.instruction));
    }
}
