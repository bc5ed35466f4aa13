//! Output that must not break its consumer: no raw control or bidi character reaches stdout or
//! stderr whatever the scenario names, and a goal file's byte-order mark is not line 1's text.

mod common;

use common::{obtea_at_root as obtea, Run};
use std::path::PathBuf;

fn tmp_file(name: &str, content: &[u8]) -> PathBuf {
    common::write_file(&common::fresh_dir("hostile-out"), name, content)
}

/// A valid scenario whose free-text name carries ESC, CSI, DEL and a bidi override. (Names of
/// types, objects and predicates must be identifiers: the test below checks that a hostile type
/// name is refused with a clean message.)
const HOSTILE_TOML: &str = r#"
[scenario]
name = "Ev\u001b[2Jil--x\u202e\u007f\u009b"

[types]
Room = ["a", "b"]

[predicates]
At = ["Room"]

[[action]]
signature = "Go(x: Room)"
cost = 1
pre = []
add = ["At(x)"]
"#;

fn assert_clean(what: &str, o: &Run) {
    assert!(o.code.is_some(), "{what}: killed by a signal");
    for (stream, text) in [("stdout", &o.stdout), ("stderr", &o.stderr)] {
        assert!(!text.contains("panicked"), "{what}: {text}");
        if let Some(c) = text
            .chars()
            .find(|&c| obtea_logic::is_unsafe_char(c) && c != '\n' && c != '\t')
        {
            panic!("{what}: raw {c:?} on {stream}: {text}");
        }
    }
}

#[test]
fn hostile_names_never_reach_the_terminal_raw() {
    let sc = tmp_file("hostile.toml", HOSTILE_TOML.as_bytes());
    let sc = sc.to_str().unwrap();
    for args in [
        vec!["check", sc],
        vec!["check", "--format", "json", sc],
        vec!["plan", sc, "--goal", "At(a)"],
        vec!["plan", sc, "--goal", "At(a)", "--format", "dot"],
        vec!["plan", sc, "--goal", "At(a)", "--format", "btcpp"],
        vec!["plan", sc, "--goal", "At(a)", "--format", "json"],
        vec!["plan", sc, "--goal", "At(\u{1b}[2Jq)"],
    ] {
        let o = obtea(&args);
        assert_clean(&args.join(" "), &o);
    }
    // A hostile type name is refused (exit 3), and the refusal quotes it escaped.
    let bad = tmp_file(
        "hostile-type.toml",
        HOSTILE_TOML
            .replace(
                "Room = [\"a\", \"b\"]",
                "\"Ro\\u001b[2Jom\" = [\"c\"]\nRoom = [\"a\", \"b\"]",
            )
            .as_bytes(),
    );
    let o = obtea(["check", bad.to_str().unwrap()]);
    assert_eq!(o.code, Some(3), "{}", o.stderr.clone());
    assert_clean("check hostile-type.toml", &o);
    // JSON output stays JSON, with the same name (escaped as \uXXXX inside the string).
    let o = obtea(["check", "--format", "json", sc]);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(v["name"], "Ev\u{1b}[2Jil--x\u{202e}\u{7f}\u{9b}");
}

#[test]
fn pddl_errors_are_escaped_and_cut() {
    let big = "9".repeat(5000);
    let d = tmp_file(
        "d.pddl",
        format!(
            "(define (domain d) (:requirements :strips :action-costs) (:predicates (room\u{1b}[2Ja))\n\
             (:functions (total-cost) - number)\n\
             (:action a :parameters () :precondition (and) :effect (and (p) (increase (total-cost) {big}))))"
        )
        .as_bytes(),
    );
    let p = tmp_file(
        "p.pddl",
        b"(define (problem q) (:domain d) (:init) (:goal (p)))",
    );
    let o = obtea([
        "plan",
        "--domain",
        d.to_str().unwrap(),
        "--problem",
        p.to_str().unwrap(),
    ]);
    assert_clean("pddl", &o);
    assert_ne!(o.code, Some(0));
    assert!(o.stderr.len() < 600, "{} bytes on stderr", o.stderr.len());
}

#[test]
fn a_goal_file_may_start_with_a_byte_order_mark() {
    let g = tmp_file(
        "bom-goals.txt",
        "\u{feff}Active(AC)\nOn(Coffee,Table1)\n".as_bytes(),
    );
    let o = obtea([
        "plan",
        "scenarios/cafe.toml",
        "--goals",
        g.to_str().unwrap(),
    ]);
    let err = o.stderr.clone();
    assert_eq!(o.code, Some(0), "{err}");
    assert!(err.contains("0 of 2 failed"), "{err}");
}

#[test]
fn bench_disturb_says_no_replans_and_how_many_replans_a_latency_rests_on() {
    let g = tmp_file(
        "disturb-goals.txt",
        b"On(Coffee,Table1)\nOn(Water,Table2)\n",
    );
    let g = g.to_str().unwrap();
    let quiet = obtea([
        "bench",
        "disturb",
        "scenarios/cafe.toml",
        "--goals",
        g,
        "--event-rate",
        "0",
        "--failure-rate",
        "0",
    ]);
    let out = quiet.stdout.clone();
    assert_eq!(quiet.code, Some(0), "{out}");
    assert!(
        out.contains("| no replans |") && !out.contains("0.000"),
        "{out}"
    );
    let busy = obtea([
        "bench",
        "disturb",
        "scenarios/cafe.toml",
        "--goals",
        g,
        "--event-rate",
        "0.5",
        "--failure-rate",
        "0.3",
        "--runs",
        "5",
    ]);
    let out = busy.stdout.clone();
    let row = out.lines().last().unwrap();
    let cell = row.trim_end_matches(" |").rsplit(" | ").next().unwrap();
    // n=K: mean / p50 / p99 / max, p99 left out below 100 replans.
    let (n, figures) = cell.strip_prefix("n=").unwrap().split_once(": ").unwrap();
    let n: usize = n.parse().unwrap();
    let parts: Vec<&str> = figures.split(" / ").collect();
    assert_eq!(parts.len(), 4, "{cell}");
    assert!(n > 0 && (n >= 100 || parts[2] == "–"), "{cell}");
}

#[test]
fn plan_from_a_given_state_file_or_stdin() {
    // Holding the coffee next to table 1: one PutDown is left (cost 20 per the scenario).
    let state = tmp_file(
        "state.json",
        br#"{"state": ["RobotNear(Table1)", "Holding(Coffee)"]}"#,
    );
    let o = obtea([
        "plan",
        "scenarios/cafe.toml",
        "--goal",
        "On(Coffee,Table1)",
        "--state",
        state.to_str().unwrap(),
        "--format",
        "json",
        "--simulate",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.stderr.clone());
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(
        v["simulation"]["actions"],
        serde_json::json!(["PutDown(Coffee,Table1)"])
    );
    // The same from stdin, as text.
    let o = common::obtea_at_root_fed(
        [
            "plan",
            "scenarios/cafe.toml",
            "--goal",
            "On(Coffee,Table1)",
            "--state",
            "-",
            "--simulate",
        ],
        b"RobotNear(Table1)\nHolding(Coffee)\n",
    );
    assert_eq!(o.code, Some(0));
    assert!(o.stdout.contains("PutDown(Coffee,Table1)"));
    // An unknown atom: located, exit 3.
    let bad = tmp_file("bad-state.txt", b"Holding(Coffee)\n  RobotNear(Tabel1)\n");
    let o = obtea([
        "plan",
        "scenarios/cafe.toml",
        "--goal",
        "On(Coffee,Table1)",
        "--state",
        bad.to_str().unwrap(),
    ]);
    let err = o.stderr.clone();
    assert_eq!(o.code, Some(3), "{err}");
    assert!(err.contains("bad-state.txt: 2:3:"), "{err}");
    // run refuses `--state -` (stdin is the world's).
    let o = obtea([
        "run",
        "scenarios/cafe.toml",
        "--goal",
        "Active(AC)",
        "--state",
        "-",
    ]);
    assert_eq!(o.code, Some(2));
}
