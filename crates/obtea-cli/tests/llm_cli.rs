//! `obtea interpret`, `obtea plan --instruction` and `obtea eval-llm`: against the scripted
//! server of crates/obtea-llm/tests/common (exact), and against the real local server when
//! `OBTEA_LLM_URL` is set (required when `OBTEA_REQUIRE_LLM=1`).

#[path = "../../obtea-llm/tests/common/mod.rs"]
mod common;

use common::{chat, refused_url, repo, FakeServer, Reply};
use std::process::{Command, Output};

const KEY: &str = "sk-cli-SECRET-9876543210";

fn obtea(args: &[&str], url: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_obtea"))
        .args(args)
        .current_dir(repo())
        .env("OBTEA_LLM_URL", url)
        .env("OBTEA_API_KEY", KEY)
        .env_remove("OBTEA_LLM_MODEL")
        .env_remove("OPENAI_API_KEY")
        .output()
        .expect("run obtea")
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn interpret_prints_goal_dnf_and_rounds() {
    let server = FakeServer::start(vec![
        chat("Goal: Active_Coffee"),
        chat("(On_Coffee_Table3 | On_Yogurt_Table3) & ~Active_AC"),
    ]);
    let o = obtea(
        &[
            "interpret",
            "scenarios/cafe.toml",
            "--instruction",
            "Coffee or yogurt to table 3, AC off.",
            // The LLM path itself (the default, hybrid, would let the parser answer).
            "--interpreter",
            "llm",
        ],
        &server.url,
    );
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    assert!(
        out.contains("Goal: (On(Coffee,Table3) | On(Yogurt,Table3)) & ~Active(AC)"),
        "{out}"
    );
    assert!(
        out.contains("DNF: (~Active(AC) & On(Coffee,Table3)) | (~Active(AC) & On(Yogurt,Table3))")
            || out.contains(
                "DNF: (On(Coffee,Table3) & ~Active(AC)) | (On(Yogurt,Table3) & ~Active(AC))"
            ),
        "{out}"
    );
    assert!(
        out.contains("Rounds: 1 feedback round(s), 2 answer(s)"),
        "{out}"
    );
    assert!(!out.contains(KEY) && !err.contains(KEY));
    let reqs = server.chat_requests();
    assert_eq!(
        reqs[0].header("authorization"),
        Some(format!("Bearer {KEY}").as_str())
    );
}

#[test]
fn interpret_json_and_transcript_file() {
    let server = FakeServer::start(vec![chat("Active_HallLight")]);
    let dir = std::env::temp_dir().join(format!("obtea-llm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let tr = dir.join("t.json");
    let o = obtea(
        &[
            "interpret",
            "scenarios/cafe.toml",
            "-i",
            "Hall light on",
            "--format",
            "json",
            "--shots",
            "2",
            "--transcript",
            tr.to_str().unwrap(),
            "--interpreter",
            "llm",
        ],
        &server.url,
    );
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["goal"], "Active(HallLight)");
    assert_eq!(v["rounds"], 0);
    let t = std::fs::read_to_string(&tr).unwrap();
    assert!(!t.contains(KEY));
    let t: serde_json::Value = serde_json::from_str(&t).unwrap();
    assert_eq!(t["messages"].as_array().unwrap().len(), 3);
}

#[test]
fn exit_code_8_when_no_valid_goal_and_7_when_the_server_is_down() {
    let server = FakeServer::start((0..3).map(|_| chat("Sorry, I can't.")).collect());
    let o = obtea(
        &[
            "interpret",
            "scenarios/cafe.toml",
            "-i",
            "Dance with the coffee",
            "--max-feedback",
            "2",
            "--interpreter",
            "llm",
        ],
        &server.url,
    );
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(8), "{out}\n{err}");
    assert!(
        err.contains("no valid goal after 2 feedback round(s)"),
        "{err}"
    );

    let o = obtea(
        &[
            "interpret",
            "scenarios/cafe.toml",
            "-i",
            "AC on",
            "--llm-retries",
            "1",
            "--interpreter",
            "llm",
        ],
        &refused_url(),
    );
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(7), "{out}\n{err}");
    assert!(
        err.contains("failed after 2 attempt(s)") && err.contains("refused"),
        "{err}"
    );
    assert!(err.contains("scripts/llm-server.sh"), "{err}");

    let server = FakeServer::start((0..2).map(|_| Reply::EchoHeaders(503)).collect());
    let o = obtea(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--instruction",
            "AC on",
            "--llm-retries",
            "1",
            "--interpreter",
            "llm",
        ],
        &server.url,
    );
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(7), "{out}\n{err}");
    assert!(!out.contains(KEY) && !err.contains(KEY), "{err}");
    assert!(err.contains("[redacted]"), "{err}");
}

#[test]
fn plan_with_an_instruction_plans_the_checked_goal() {
    let server = FakeServer::start(vec![chat("On_Kofee_Table3"), chat("On_Coffee_Table3")]);
    let o = obtea(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--instruction",
            "A coffee to table 3, please.",
            "--simulate",
            "--interpreter",
            "llm",
        ],
        &server.url,
    );
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    assert!(
        err.contains(
            "instruction interpreted as `On(Coffee,Table3)` (by the LLM, 1 feedback round(s))"
        ),
        "{err}"
    );
    assert!(out.contains("Goal: On(Coffee,Table3)"), "{out}");
    assert!(
        out.contains("Simulation from the initial state: Success"),
        "{out}"
    );
    // --goal and --instruction exclude each other.
    let o = obtea(
        &[
            "plan",
            "scenarios/cafe.toml",
            "--instruction",
            "x",
            "--goal",
            "Active_AC",
        ],
        &server.url,
    );
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn eval_llm_prints_the_table_and_writes_jsonl() {
    let dir = std::env::temp_dir().join(format!("obtea-llm-eval-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let data = dir.join("mini.txt");
    std::fs::write(
        &data,
        "Instruction: Coffee to table 3.\nGoal: On_Coffee_Table3\n\nInstruction: AC on and curtain closed.\nGoal: Active_AC & Closed_Curtain\n",
    )
    .unwrap();
    // Item 1: right at once. Item 2: wrong name, then a weaker answer (paper-IA yes, strict no).
    let server = FakeServer::start(vec![
        chat("On_Coffee_Table3"),
        chat("Active_Air & Closed_Curtain"),
        chat("Active_AC | Closed_Curtain"),
    ]);
    let out_file = dir.join("runs.jsonl");
    let o = obtea(
        &[
            "eval-llm",
            "scenarios/cafe.toml",
            "--dataset",
            data.to_str().unwrap(),
            "--shots",
            "1",
            "--out",
            out_file.to_str().unwrap(),
        ],
        &server.url,
    );
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    assert!(out.contains("| difficulty | shots | runs | GA-0F | GA-1F | GA-5F | IA-0F | IA-1F | IA-5F | IA≡-0F | IA≡-1F | IA≡-5F | E2E |"), "{out}");
    assert!(out.contains("| mini | 1 | 2 | 50.0 | 100.0 | 100.0 | 50.0 | 100.0 | 100.0 | 50.0 | 50.0 | 50.0 | 50.0 |"), "{out}");
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&out_file)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[1]["score"]["accepted_round"], 1);
    assert_eq!(lines[1]["score"]["ia_paper"], true);
    assert_eq!(lines[1]["score"]["ia_strict"], false);
    // The item is not its own demonstration: with 1 shot from the scenario, and the system
    // prompt never holds the item's instruction.
    for (i, r) in server.chat_requests().iter().enumerate() {
        let sys = r.json()["messages"][0]["content"]
            .as_str()
            .unwrap()
            .to_string();
        assert!(
            !sys.contains("Coffee to table 3.") && !sys.contains("AC on and curtain closed."),
            "request {i}"
        );
    }
    assert!(!std::fs::read_to_string(&out_file).unwrap().contains(KEY));
}

/// Real server: `obtea plan --instruction` produces a tree.
#[test]
fn real_server_plan_with_instruction_produces_a_tree() {
    let url = std::env::var("OBTEA_LLM_URL")
        .ok()
        .filter(|u| !u.trim().is_empty());
    let required = std::env::var("OBTEA_REQUIRE_LLM").is_ok_and(|v| v.trim() == "1");
    let Some(url) = url else {
        assert!(!required, "OBTEA_REQUIRE_LLM=1 but OBTEA_LLM_URL is unset");
        eprintln!("notice: OBTEA_LLM_URL is unset; skipping the real-server plan test");
        return;
    };
    let o = Command::new(env!("CARGO_BIN_EXE_obtea"))
        .args([
            "plan",
            "scenarios/cafe.toml",
            "--instruction",
            "Please bring a coffee to table 3.",
            "--grammar",
            "--max-tokens",
            "64",
            "--llm-seed",
            "0",
        ])
        .current_dir(repo())
        .env("OBTEA_LLM_URL", &url)
        .output()
        .unwrap();
    let (out, err) = text(&o);
    // A tiny model may name an unreachable goal (exit 4); a server that does not answer is a
    // failure (exit 7), as is anything else.
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(4),
        "exit {:?}\n{out}\n{err}",
        o.status.code()
    );
    assert!(err.contains("instruction interpreted as"), "{err}");
    if o.status.code() == Some(0) {
        assert!(out.contains("Tree: cost"), "{out}");
    }
}

#[test]
fn eval_llm_counts_a_failed_item_and_goes_on_to_the_table() {
    let dir = std::env::temp_dir().join(format!("obtea-llm-eval-fail-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let data = dir.join("three.txt");
    std::fs::write(
        &data,
        "Instruction: Coffee to table 3.\nGoal: On_Coffee_Table3\n\n\
         Instruction: AC on.\nGoal: Active_AC\n\n\
         Instruction: Close the curtain.\nGoal: Closed_Curtain\n",
    )
    .unwrap();
    let data = data.to_str().unwrap();
    let fault = || Reply::Json(500, r#"{"error":"boom"}"#.into());
    // Item 2 meets a server fault (no retries): its failure, and the run goes on.
    let server = FakeServer::start(vec![
        chat("On_Coffee_Table3"),
        fault(),
        chat("Closed_Curtain"),
    ]);
    let args = [
        "eval-llm",
        "scenarios/cafe.toml",
        "--dataset",
        data,
        "--shots",
        "1",
        "--max-feedback",
        "0",
        "--llm-retries",
        "0",
    ];
    let o = obtea(&args, &server.url);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}\n{err}");
    assert!(out.contains("| three | 1 | 3 | 66.7 |"), "{out}");
    assert!(
        err.contains("three.txt:4:") && err.contains("counted as a failure"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    // Every item fails: after 3 in a row the server counts as down; the table is still
    // printed, and the exit code says the LLM was unavailable (7).
    let server = FakeServer::start(vec![fault(), fault(), fault()]);
    let o = obtea(&args, &server.url);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(7), "{out}\n{err}");
    assert!(out.contains("| three | 1 | 3 | 0.0 |"), "{out}");
    assert!(err.contains("3 items in a row"), "{err}");
}
