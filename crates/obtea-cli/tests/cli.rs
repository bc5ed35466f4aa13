//! The `obtea` binary end to end: outputs, located errors and exit codes for bad input.

use std::path::PathBuf;
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn obtea(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_obtea"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run obtea")
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn tmp_file(name: &str, content: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("obtea-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, content).unwrap();
    p
}

/// Asserts the exit code, that stderr has each needle, and that nothing panicked.
fn expect_error(args: &[&str], code: i32, needles: &[&str]) {
    let o = obtea(args);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(code), "args {args:?}: stderr {err}");
    for n in needles {
        assert!(err.contains(n), "args {args:?}: stderr lacks {n:?}:\n{err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn plan_prints_tree_cost_and_simulation() {
    let o = obtea(&[
        "plan",
        "scenarios/cafe.toml",
        "--goal",
        "On_Coffee_Table1",
        "--simulate",
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(out.contains("Tree: cost 57"), "{out}");
    assert!(out.contains("Action PutDown(Coffee,Table1)"), "{out}");
    assert!(
        out.contains("Simulation from the initial state: Success"),
        "{out}"
    );
    assert!(out.contains("total cost 57"), "{out}");
}

#[test]
fn plan_json_is_machine_readable() {
    let o = obtea(&[
        "plan",
        "scenarios/cafe.toml",
        "--goal",
        "Active(AC) | Closed(Curtain)",
        "--format",
        "json",
        "--simulate",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["cost"], 3);
    assert_eq!(v["subgoals"].as_array().unwrap().len(), 2);
    assert_eq!(v["simulation"]["cost"], 3);
    assert_eq!(v["tree"]["type"], "fallback");
}

#[test]
fn check_summarises_the_scenario() {
    let o = obtea(&["check", "scenarios/cafe.toml"]);
    let (out, _) = text(&o);
    assert!(o.status.success());
    assert!(out.contains("Ground actions: 174"), "{out}");
    assert!(out.contains("Atoms: 306"), "{out}");
    assert!(out.contains("RobotNear(Location)"), "{out}");
}

#[test]
fn default_goal_is_used_without_goal_flag() {
    let o = obtea(&["plan", "scenarios/cafe.toml"]);
    assert!(o.status.success());
    assert!(text(&o)
        .0
        .contains("Goal: On(Dessert,Table3) & (On(Yogurt,Table3) | On(Coffee,Table3))"));
}

#[test]
fn unknown_predicate_is_located_with_a_suggestion() {
    expect_error(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--goal",
            "On(Coffee,Table1) & Holdin(Nothing)",
        ],
        3,
        &[
            "--goal:1:21",
            "unknown predicate `Holdin`",
            "did you mean `Holding`",
        ],
    );
}

#[test]
fn unknown_object_is_located_with_a_suggestion() {
    expect_error(
        &["plan", "scenarios/cafe.toml", "--goal", "On(Coffe,Table1)"],
        3,
        &["--goal:1:4", "unknown object `Coffe`", "`Coffee`"],
    );
}

#[test]
fn wrong_arity_and_wrong_type_are_reported() {
    expect_error(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--goal",
            "On(Coffee) & Active_Coffee",
        ],
        3,
        &[
            "`On` takes 2 argument(s)",
            "--goal:1:21",
            "argument 1 of `Active` must be of type `Appliance`",
        ],
    );
}

#[test]
fn malformed_formula_gives_column_and_expectation() {
    expect_error(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--goal",
            "On(Coffee,Table1) & | Active(AC)",
        ],
        3,
        &["--goal:1:21", "expected"],
    );
    expect_error(
        &["plan", "scenarios/cafe.toml", "--goal", "(Active(AC)"],
        3,
        &["--goal:1:12", "end of input"],
    );
    expect_error(
        &["plan", "scenarios/cafe.toml", "--goal", ""],
        3,
        &["--goal:1:1"],
    );
}

#[test]
fn contradictory_goal_is_rejected() {
    expect_error(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--goal",
            "Active(AC) & ~Active(AC)",
        ],
        3,
        &["contradictory"],
    );
}

#[test]
fn malformed_toml_is_located() {
    let p = tmp_file("bad.toml", "[scenario]\nname = \"x\"\n[types\nItem = []\n");
    expect_error(&["check", p.to_str().unwrap()], 3, &["bad.toml:3:"]);
}

#[test]
fn invalid_scenario_reports_every_problem() {
    let p = tmp_file(
        "invalid.toml",
        "[types]\nItem = [\"A\"]\n[predicates]\nOn = [\"Itme\"]\nHeld = [\"Item\"]\n[[action]]\nsignature = \"Take(x: Item)\"\ncost = 1\npre = [\"Hold(x)\"]\nadd = [\"Held(x, x)\"]\n",
    );
    expect_error(
        &["check", p.to_str().unwrap()],
        3,
        &[
            "invalid.toml:4:",
            "unknown type `Itme`",
            "invalid.toml:9:",
            "unknown predicate `Hold`",
            "invalid.toml:10:",
            "takes 1 argument(s), found 2",
        ],
    );
}

#[test]
fn missing_file_is_a_clear_error() {
    expect_error(
        &["plan", "scenarios/no-such-file.toml"],
        3,
        &["cannot read scenarios/no-such-file.toml"],
    );
}

#[test]
fn unreachable_goal_has_its_own_exit_code() {
    // CoffeeTable is not a place the robot can put things on.
    expect_error(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--goal",
            "On(Chips,CoffeeTable)",
        ],
        4,
        &["no sub-goal is reachable"],
    );
}

#[test]
fn limit_reached_has_its_own_exit_code() {
    expect_error(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--goal",
            "On(Coffee,Table1) & On(Water,Table2)",
            "--max-expanded",
            "5",
        ],
        5,
        &["expansion limit reached"],
    );
    expect_error(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--goal",
            "On(Coffee,Table1) & On(Water,Table2)",
            "--timeout",
            "0",
        ],
        5,
        &["time limit reached"],
    );
}

#[test]
fn bad_command_line_is_a_usage_error() {
    expect_error(
        &["plan", "scenarios/cafe.toml", "--compaction-depth", "x"],
        2,
        &["invalid value"],
    );
    expect_error(&["frobnicate"], 2, &[]);
    expect_error(
        &["plan", "scenarios/cafe.toml", "--timeout=-1"],
        2,
        &["--timeout"],
    );
}

#[test]
fn help_explains_the_commands() {
    let o = obtea(&["--help"]);
    let (out, _) = text(&o);
    assert!(o.status.success());
    assert!(
        out.contains("plan") && out.contains("check") && out.contains("Exit codes"),
        "{out}"
    );
    let o = obtea(&["plan", "--help"]);
    assert!(text(&o).0.contains("--compaction-depth"));
}

#[test]
fn a_closed_output_pipe_ends_the_process_without_a_panic() {
    use std::io::Read;
    let goals = obtea_scenario_datasets().join("btpg/RW_multi_100_processed_data.txt");
    let mut child = Command::new(env!("CARGO_BIN_EXE_obtea"))
        .args(["plan", "scenarios/cafe.toml", "--format", "json", "--goals"])
        .arg(&goals)
        .current_dir(root())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap(); // then the pipe is dropped
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

fn obtea_scenario_datasets() -> PathBuf {
    std::env::var_os("OBTEA_DATASETS")
        .map_or_else(|| root().join("../shared/datasets"), PathBuf::from)
}
