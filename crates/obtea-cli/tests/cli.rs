//! The `obtea` binary end to end: outputs, located errors and exit codes for bad input, and the
//! hardening regressions of issue #10. Over 600 lines because it is one job, every exit-code
//! case of the binary in one place over one set of helpers (splitting would copy the helpers).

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
    assert_exit(&obtea(args), code, needles);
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
        // Sub-goals are counted from 1, as in listings.
        &["expansion limit reached while planning sub-goal 1 "],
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
        // --timeout bounds the whole call: here it runs out while the goal is expanded to DNF.
        &["before the deadline"],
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

// ---- Hardening regressions (issue #10): each of these failed before the fix. ----

/// Runs obtea with stdout sent to `stdout` and extra environment variables.
fn obtea_with(args: &[&str], stdout: std::process::Stdio, env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_obtea"));
    c.args(args).current_dir(root()).stdout(stdout);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("run obtea")
}

fn assert_exit(o: &Output, code: i32, needles: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "stderr: {err}");
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}:\n{err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn huge_or_invalid_durations_are_usage_errors_not_panics() {
    for t in ["1e19", "1e300", "inf", "NaN", "-1"] {
        let timeout = format!("--timeout={t}");
        expect_error(
            &["plan", "scenarios/cafe.toml", &timeout],
            2,
            &["--timeout"],
        );
    }
    for flag in ["--llm-timeout", "--llm-deadline"] {
        let arg = format!("{flag}=1e300");
        expect_error(
            &["interpret", "scenarios/cafe.toml", "-i", "coffee", &arg],
            2,
            &[flag, "one year"],
        );
    }
    expect_error(
        &[
            "interpret",
            "scenarios/cafe.toml",
            "-i",
            "x",
            "--llm-timeout=0",
        ],
        2,
        &["--llm-timeout"],
    );
}

#[test]
fn writing_to_a_full_device_is_an_environment_error() {
    let goals = tmp_file("full-goals.txt", "On_Coffee_Table1\nActive(AC)\n");
    let goals = goals.to_str().unwrap();
    let cases: [&[&str]; 6] = [
        &["plan", "scenarios/cafe.toml"],
        &["plan", "scenarios/cafe.toml", "--format", "json"],
        &["plan", "scenarios/cafe.toml", "--format", "tree-json"],
        &["plan", "scenarios/cafe.toml", "--goals", goals],
        &["check", "scenarios/cafe.toml"],
        &["export-pddl", "scenarios/cafe.toml"],
    ];
    for args in cases {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let o = obtea_with(args, full.into(), &[]);
        assert_exit(&o, 1, &["cannot write output"]);
    }
}

#[test]
fn a_closed_stdout_is_an_error_not_a_silent_success() {
    let o = Command::new("sh")
        .args(["-c", "exec \"$0\" check scenarios/cafe.toml >&-"])
        .arg(env!("CARGO_BIN_EXE_obtea"))
        .current_dir(root())
        .output()
        .unwrap();
    assert_exit(&o, 1, &["standard output is closed"]);
}

#[test]
fn special_files_are_refused_without_reading_them() {
    expect_error(
        &["check", "/dev/zero"],
        3,
        &["/dev/zero", "not a regular file"],
    );
    expect_error(&["check", "scenarios"], 3, &["scenarios", "directory"]);
    let fifo = std::env::temp_dir().join(format!("obtea-cli-fifo-{}", std::process::id()));
    let _ = std::fs::remove_file(&fifo);
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    // Nobody ever writes to the FIFO: opening it to read would block forever.
    let mut child = Command::new(env!("CARGO_BIN_EXE_obtea"))
        .arg("check")
        .arg(&fifo)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut waited = 0;
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        // A watchdog so the test fails instead of hanging; not a speed assertion.
        if waited > 600 {
            let _ = child.kill();
            let _ = std::fs::remove_file(&fifo);
            panic!("obtea blocked on a FIFO with no writer");
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
        waited += 1;
    };
    let _ = std::fs::remove_file(&fifo);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(status.code(), Some(3), "{err}");
    assert!(
        err.contains("FIFO") && err.contains(fifo.to_str().unwrap()),
        "{err}"
    );
}

#[test]
fn input_files_are_size_capped() {
    expect_error(
        &["check", "scenarios/cafe.toml", "--max-input-bytes", "100"],
        // A file over the cap is a limit the user may raise: exit 5, like every limit.
        5,
        &[
            "scenarios/cafe.toml",
            "more than the limit of 100 bytes",
            "--max-input-bytes",
        ],
    );
    // The scenario (about 12 KB) fits under the cap, the goal file (33 KB) does not.
    let goals = tmp_file("capped-goals.txt", &"Active(AC)\n".repeat(3000));
    expect_error(
        &[
            "--max-input-bytes",
            "20000",
            "plan",
            "scenarios/cafe.toml",
            "--goals",
            goals.to_str().unwrap(),
        ],
        5,
        &["capped-goals.txt"],
    );
}

/// `obtea plan scenarios/cafe.toml --goals FILE …` with FILE written from `content`.
fn plan_goal_file(name: &str, content: &str, extra: &[&str]) -> (PathBuf, Output) {
    let p = tmp_file(name, content);
    let mut args = vec![
        "plan",
        "scenarios/cafe.toml",
        "--goals",
        p.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = obtea(&args);
    (p, o)
}

#[test]
fn a_goal_file_reports_every_bad_line_and_plans_the_rest() {
    let (p, o) = plan_goal_file(
        "mixed-goals.txt",
        "On_Coffee_Table1\n  On(Coffe,Table1)\nOn(Coffee,Table1) & | Active(AC)\n\n# comment\nActive(AC)\n",
        &[],
    );
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    let file = p.display().to_string();
    // Line 2: the object starts at column 6 of the file line (two leading blanks).
    assert!(
        err.contains(&format!("{file}:2:6: unknown object `Coffe`")),
        "{err}"
    );
    assert!(err.contains(&format!("{file}:3:21: syntax error")), "{err}");
    assert!(!err.contains("line 2:"), "{err}");
    assert!(out.contains("line    1: cost    57"), "{out}");
    assert!(out.contains("line    6: cost     3"), "{out}");
    // JSON lines keep file order, bad lines included.
    let content = std::fs::read_to_string(&p).unwrap();
    let (_, o) = plan_goal_file("mixed-goals.json.txt", &content, &["--format", "json"]);
    let lines: Vec<serde_json::Value> = o
        .stdout
        .split(|&b| b == b'\n')
        .filter(|l| !l.is_empty())
        .map(|l| serde_json::from_slice(l).unwrap())
        .collect();
    let numbers: Vec<_> = lines.iter().map(|v| v["line"].as_u64().unwrap()).collect();
    assert_eq!(numbers, [1, 2, 3, 6]);
    assert!(lines[1]["error"].as_str().unwrap().contains(":2:6:"));
    assert_eq!(lines[3]["cost"], 3);
}

#[test]
fn a_goal_file_whose_goals_all_hit_a_limit_exits_with_the_limit_code() {
    let hard = "On(Water,Table2) & On(Coffee,Table1)";
    let limit = ["--max-expanded", "1"];
    let (_, o) = plan_goal_file(
        "limit-goals.txt",
        &format!("On(Coffee,Table1)\n{hard}\n"),
        &limit,
    );
    assert_exit(&o, 5, &["2 of 2 goal(s)"]);
    // A limit outranks an unreachable goal.
    let (_, o) = plan_goal_file(
        "limit-unreachable.txt",
        &format!("On(Chips,CoffeeTable)\n{hard}\n"),
        &limit,
    );
    assert_exit(&o, 5, &[]);
}

#[test]
fn goal_files_refuse_tree_formats() {
    let (_, o) = plan_goal_file("dot-goals.txt", "Active(AC)\n", &["--format", "dot"]);
    assert_exit(&o, 2, &["--format dot", "--goals", "text or json"]);
}

/// A directory holding only a fake `dot` that exits at once without reading its input.
fn fake_dot_dir() -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let dir = std::env::temp_dir().join(format!("obtea-cli-fake-dot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let dot = dir.join("dot");
    std::fs::write(&dot, "#!/bin/sh\nexit 0\n").unwrap();
    std::fs::set_permissions(&dot, std::fs::Permissions::from_mode(0o755)).unwrap();
    dir
}

#[test]
fn svg_failures_are_environment_errors() {
    let empty = std::env::temp_dir().join(format!("obtea-cli-empty-path-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    let args = ["plan", "scenarios/cafe.toml", "--format", "svg"];
    let o = obtea_with(
        &args,
        std::process::Stdio::piped(),
        &[("PATH", empty.to_str().unwrap())],
    );
    assert_exit(&o, 1, &["Graphviz `dot` program was not found"]);
    // A `dot` that exits early: a clear error, not a death by SIGPIPE or an empty drawing.
    let path = format!(
        "{}:{}",
        fake_dot_dir().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let o = obtea_with(&args, std::process::Stdio::piped(), &[("PATH", &path)]);
    assert_exit(&o, 1, &["Graphviz `dot` failed"]);
    assert!(o.stdout.is_empty());
}

#[test]
fn the_simulation_step_limit_is_a_limit() {
    expect_error(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--goal",
            "On_Coffee_Table1",
            "--simulate",
            "--max-steps",
            "1",
        ],
        5,
        &["--max-steps 1"],
    );
}

/// A server whose model list is empty; answers every request the same way.
fn server_with_no_model() -> String {
    use std::io::{Read, Write};
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let url = format!("http://{}/v1", listener.local_addr().unwrap());
    std::thread::spawn(move || {
        for mut s in listener.incoming().flatten() {
            let mut buf = [0u8; 4096];
            let _ = s.read(&mut buf);
            let body = r#"{"object":"list","data":[]}"#;
            let _ = write!(
                s,
                "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
                body.len()
            );
        }
    });
    url
}

#[test]
fn the_no_model_hint_names_the_real_flag() {
    let url = server_with_no_model();
    let o = obtea_with(
        &[
            "interpret",
            "scenarios/cafe.toml",
            "-i",
            "coffee",
            "--llm-url",
            &url,
        ],
        std::process::Stdio::piped(),
        &[("OBTEA_LLM_MODEL", "")],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("lists no model"), "{err}");
    assert!(err.contains("--llm-model"), "{err}");
    assert!(!err.contains("--model "), "{err}");
}
