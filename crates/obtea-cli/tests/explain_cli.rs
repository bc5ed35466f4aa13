//! `obtea interpret --explain`: what each rewrite pass of the parser's scan changed, before
//! the reading, in text and in JSON.

mod common;

use common::obtea;
use std::path::PathBuf;

fn cafe() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/cafe.toml")
        .display()
        .to_string()
}

fn interpret(instruction: &str, extra: &[&str]) -> common::Run {
    let sc = cafe();
    let mut args = vec![
        "interpret",
        &sc,
        "-i",
        instruction,
        "--interpreter",
        "parser",
    ];
    args.extend(extra);
    obtea(args)
}

#[test]
fn explain_shows_the_passes_that_changed_something_then_the_reading() {
    let o = interpret("tea, I mean coffee to table 3", &["--explain"]);
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    let lines: Vec<&str> = o.stdout.lines().collect();
    assert_eq!(
        lines[0], "Scan 1 of 1: tea , i mean coffee to table 3",
        "{}",
        o.stdout
    );
    assert!(
        lines[1].starts_with("  items: [tea: unknown] [,] [i mean: Correction] [coffee: Coffee]")
    );
    // The correction drops what it takes back, then the place is marked: in PASSES order.
    let drop = lines
        .iter()
        .position(|l| l.starts_with("  drop_unwanted at item 1 (6 → 6 items): "));
    let located = lines
        .iter()
        .position(|l| l.starts_with("  mark_located at item 6 "));
    assert!(
        matches!((drop, located), (Some(d), Some(m)) if d < m),
        "{}",
        o.stdout
    );
    assert!(o
        .stdout
        .contains("[tea: unknown] [,] [i mean: Correction] → [tea: ignored]"));
    // A pass that changed nothing is not listed.
    assert!(!o.stdout.contains("light_verbs"), "{}", o.stdout);
    let goal = lines.iter().position(|l| *l == "Goal: On(Coffee,Table3)");
    assert!(
        goal.is_some_and(|g| g > located.unwrap_or(usize::MAX)),
        "{}",
        o.stdout
    );
}

#[test]
fn explain_shows_a_pass_that_removes_items() {
    let o = interpret("give the floor a good mop", &["--explain"]);
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    let light = o
        .stdout
        .lines()
        .find(|l| l.starts_with("  light_verbs at item 1"));
    let light = light.unwrap_or_else(|| panic!("{}", o.stdout));
    assert!(
        light.contains("→ [give: ignored] [mop: cue IsClean] [the: Det] [floor: Floor]"),
        "{light}"
    );
    assert!(o.stdout.contains("Goal: IsClean(Floor)"), "{}", o.stdout);
}

#[test]
fn without_explain_there_is_no_trace_and_json_carries_it_when_asked() {
    let plain = interpret("tea, I mean coffee to table 3", &[]);
    assert_eq!(plain.code, Some(0), "{}", plain.stderr);
    assert!(!plain.stdout.contains("Scan "), "{}", plain.stdout);
    assert!(
        plain.stdout.starts_with("Instruction: "),
        "{}",
        plain.stdout
    );

    let o = interpret(
        "tea, I mean coffee to table 3",
        &["--explain", "--format", "json"],
    );
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).expect("JSON");
    let scans = v["explain"].as_array().expect("an explain array");
    assert_eq!(scans.len(), 1);
    let passes: Vec<&str> = scans[0]["changes"]
        .as_array()
        .expect("changes")
        .iter()
        .filter_map(|c| c["pass"].as_str())
        .collect();
    assert_eq!(passes, ["drop_unwanted", "mark_located"]);
    assert_eq!(scans[0]["changes"][0]["after"][0], "[tea: ignored]");
    let asked = interpret("tea, I mean coffee to table 3", &["--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&asked.stdout).expect("JSON");
    assert!(v.get("explain").is_none());
}

#[test]
fn explain_on_a_question_still_shows_the_scan() {
    // "a pizza" is in an object position and the café has none: the parser asks back (exit 9)
    // and the trace shows where the unknown word was classified.
    let o = interpret("bring a pizza to table 2", &["--explain"]);
    assert_eq!(o.code, Some(9), "{}\n{}", o.stdout, o.stderr);
    assert!(
        o.stdout.contains("classify_unknowns at item 3"),
        "{}",
        o.stdout
    );
    assert!(
        o.stdout.contains("[pizza: unknown, object position]"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("Clarification: "), "{}", o.stdout);
}
