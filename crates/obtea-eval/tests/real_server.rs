//! Hybrid mode against a real OpenAI-compatible server (the local SmolLM2-135M of
//! scripts/llm-server.sh in CI), bounded: all 100 shared café pairs, at most one feedback round,
//! the LLM asked only where the parser does not account for the whole instruction. Gated by
//! the environment like obtea-llm's real-server tests:
//! - `OBTEA_LLM_URL` unset and `OBTEA_REQUIRE_LLM` unset: a notice, and the test passes;
//! - `OBTEA_REQUIRE_LLM=1` or `OBTEA_LLM_URL` set: the server must answer, or the test FAILS.
//!
//! The floors are the issue's: IA≡ ≥ 95 / 90 / 80 % (easy / medium / hard), E2E ≥ IA≡.

#[path = "../../obtea-llm/tests/common/mod.rs"]
mod common;

use obtea_eval::intent::{aggregate, score};
use obtea_llm::{ChatBackend, Client};
use obtea_llm::{IntentInterpreter, Mode};
use obtea_scenario::datasets::parse_instruction_pairs;
use obtea_scenario::Scenario;

fn server() -> Option<Client> {
    let cfg = common::real_server_config("hybrid real-server test", 256)?;
    Some(Client::new(cfg).expect("client"))
}

#[test]
fn hybrid_meets_the_floors_on_the_shared_pairs() {
    let Some(client) = server() else { return };
    let sc = Scenario::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/cafe.toml"
    ))
    .expect("cafe");
    let mut it = IntentInterpreter::new(&sc, Mode::Hybrid, Some(&client as &dyn ChatBackend));
    it.max_feedback = 1;
    for (d, floor) in [("easy", 95.0), ("medium", 90.0), ("hard", 80.0)] {
        let path = obtea_scenario::datasets::default_dir().join(format!("llm-obtea/{d}.txt"));
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut scores = Vec::new();
        for p in parse_instruction_pairs(&text).expect("dataset") {
            let reference = sc.parse_goal(&p.goal).ok();
            let o = it.interpret(&p.instruction);
            assert!(
                o.llm_error.as_ref().is_none_or(|e| !e.is_transport()),
                "{d}:{}: transport error",
                p.line
            );
            scores.push(score(&sc, reference.as_ref(), &o));
        }
        let t = aggregate(&scores);
        println!(
            "{d}: IA≡ {:.1} %, E2E {:.1} %, by LLM {}, mean {:.0} ms",
            t.ia_strict, t.end_to_end, t.by_llm, t.mean_ms
        );
        assert!(
            t.ia_strict >= floor,
            "{d}: hybrid IA≡ {:.1} % below {floor} %",
            t.ia_strict
        );
        assert!(t.end_to_end >= t.ia_strict, "{d}: E2E below IA≡");
    }
}
