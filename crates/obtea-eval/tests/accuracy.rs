//! Accuracy floors of the parser (an accuracy regression test, not a timed one): parser mode on
//! the 100 shared LLM-OBTEA café pairs and on the repository's own held-out and wording sets must reach
//! IA≡ ≥ 95 / 90 / 80 % (easy / medium / hard) with E2E ≥ IA≡, and instructions naming things
//! the scenario lacks must all get a clarification and no goal.

use obtea_eval::intent::{aggregate, score, IntentScore};
use obtea_llm::{IntentInterpreter, Mode};
use obtea_scenario::datasets::parse_instruction_pairs;
use obtea_scenario::Scenario;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn scenario(name: &str) -> Scenario {
    Scenario::from_file(root().join("scenarios").join(name)).expect("scenario loads")
}

/// Parser-mode scores of a dataset file; prints every miss (visible with --nocapture).
fn run(sc: &Scenario, path: &PathBuf) -> Vec<IntentScore> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let pairs = parse_instruction_pairs(&text).expect("dataset parses");
    let it = IntentInterpreter::new(sc, Mode::Parser, None);
    let mut scores = Vec::new();
    for p in pairs {
        let reference = sc.parse_goal(&p.goal).ok();
        let o = it.interpret(&p.instruction);
        let s = score(sc, reference.as_ref(), &o);
        if !s.ia_strict {
            println!(
                "MISS {}:{}: {}\n   gold {}\n   got  {:?} {:?}",
                path.display(),
                p.line,
                p.instruction.trim(),
                p.goal,
                o.parse.goal_text,
                o.clarification.as_ref().map(|c| &c.question)
            );
        }
        scores.push(s);
    }
    scores
}

fn check_floor(sc: &Scenario, path: PathBuf, floor: f64) {
    let scores = run(sc, &path);
    let t = aggregate(&scores);
    println!(
        "{}: {} runs, IA≡ {:.1} %, E2E {:.1} %",
        path.display(),
        t.runs,
        t.ia_strict,
        t.end_to_end
    );
    assert!(t.runs >= 10, "{}: too few items", path.display());
    assert!(
        t.ia_strict >= floor,
        "{}: IA≡ {:.1} % below the floor {floor} %",
        path.display(),
        t.ia_strict
    );
    assert!(
        t.end_to_end >= t.ia_strict,
        "{}: E2E {:.1} % below IA≡ {:.1} %",
        path.display(),
        t.end_to_end,
        t.ia_strict
    );
}

fn shared(d: &str) -> PathBuf {
    obtea_scenario::datasets::default_dir().join(format!("llm-obtea/{d}.txt"))
}

#[test]
fn shared_easy() {
    check_floor(&scenario("cafe.toml"), shared("easy"), 95.0);
}

#[test]
fn shared_medium() {
    check_floor(&scenario("cafe.toml"), shared("medium"), 90.0);
}

#[test]
fn shared_hard() {
    check_floor(&scenario("cafe.toml"), shared("hard"), 80.0);
}

/// `OBTEA_PARSE="…" cargo test -p obtea-intent --test accuracy debug_one -- --nocapture`
#[test]
fn debug_one() {
    let Ok(text) = std::env::var("OBTEA_PARSE") else {
        return;
    };
    let sc = scenario(&std::env::var("OBTEA_SCENARIO").unwrap_or_else(|_| "cafe.toml".into()));
    let it = IntentInterpreter::new(&sc, Mode::Parser, None);
    println!("{}", obtea_intent::explain(&sc, &it.lexicon, &text));
    let p = it.parse(&text);
    println!("{:#?}", p.goal_text);
    println!("{:#?}", p.clarification);
    println!(
        "complete {} confidence {:.2} unaccounted {:?}",
        p.complete,
        p.confidence,
        p.unaccounted
            .iter()
            .map(|r| &text[r.clone()])
            .collect::<Vec<_>>()
    );
}

fn own(name: &str) -> PathBuf {
    root().join("datasets").join(name)
}

#[test]
fn own_virtualhome_set() {
    check_floor(
        &scenario("virtualhome.toml"),
        own("virtualhome-instructions.txt"),
        80.0,
    );
}

#[test]
fn own_cafe_heldout_set() {
    check_floor(&scenario("cafe.toml"), own("cafe-heldout.txt"), 80.0);
}

#[test]
fn things_the_scenario_lacks_get_a_question_not_a_goal() {
    let text = std::fs::read_to_string(own("not-in-scenario.txt")).unwrap();
    let mut n = 0;
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let (file, instruction) = line.split_once('\t').expect("scenario<TAB>instruction");
        let sc = scenario(file);
        for mode in [Mode::Parser, Mode::Hybrid] {
            let o = IntentInterpreter::new(&sc, mode, None).interpret(instruction);
            assert!(
                o.goal.is_none(),
                "{file}: `{instruction}` planned {:?}",
                o.goal.map(|g| g.formula.to_string())
            );
            let c = o
                .clarification
                .unwrap_or_else(|| panic!("{file}: `{instruction}`: no clarification"));
            assert!(
                !c.options.is_empty(),
                "{file}: `{instruction}`: a clarification without options"
            );
        }
        n += 1;
    }
    assert!(n >= 10);
}

/// The regression sets of everyday wordings (datasets/*-wordings.txt): written while the
/// parser's word-order rules were made, so a floor against regressions, not a held-out score.
#[test]
fn own_wording_sets() {
    check_floor(&scenario("cafe.toml"), own("cafe-wordings.txt"), 90.0);
    check_floor(
        &scenario("virtualhome.toml"),
        own("virtualhome-wordings.txt"),
        85.0,
    );
    check_floor(
        &scenario("robothow_small.toml"),
        own("robothow-small-wordings.txt"),
        90.0,
    );
}
