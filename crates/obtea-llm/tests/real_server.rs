//! Against a real OpenAI-compatible server (the local SmolLM2-135M of scripts/llm-server.sh in
//! CI). Gated by the environment:
//! - `OBTEA_LLM_URL` unset and `OBTEA_REQUIRE_LLM` unset: a notice, and the tests pass (a plain
//!   `cargo test` on a developer machine);
//! - `OBTEA_REQUIRE_LLM=1` (as scripts/test.sh sets it) or `OBTEA_LLM_URL` set: the server must
//!   answer, or the tests FAIL.

mod common;

use common::cafe;
use obtea_llm::{Client, GrammarOptions, Interpreter, LlmConfig, Syntax};
use obtea_scenario::datasets::parse_instruction_pairs;
use std::sync::Mutex;

/// One test at a time: the server caches the shared prompt prefix between consecutive requests.
static SERIAL: Mutex<()> = Mutex::new(());

fn server_config() -> Option<LlmConfig> {
    common::real_server_config("real-server test", 64)
}

fn instructions() -> Vec<String> {
    let path = obtea_scenario::datasets::default_dir().join("llm-obtea/hard.txt");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    parse_instruction_pairs(&text)
        .unwrap()
        .into_iter()
        .take(10)
        .map(|p| p.instruction)
        .collect()
}

#[test]
fn with_the_grammar_every_answer_passes_at_round_0() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let Some(mut cfg) = server_config() else {
        return;
    };
    let sc = cafe();
    let grammar = obtea_llm::gbnf(&sc, Syntax::for_scenario(&sc), GrammarOptions::default());
    // The grammar bounds the answer; a budget of at least its longest answer never cuts one short.
    cfg.max_tokens = cfg.max_tokens.max(grammar.max_chars as u32);
    let client = Client::new(cfg).unwrap();
    let mut it = Interpreter::new(&sc, &client);
    // Each request has its own (generous) timeout; on a loaded CI machine a whole
    // interpretation may take longer than the default overall deadline.
    it.deadline = None;
    it.grammar = Some(grammar);
    it.max_feedback = 2;
    for instr in instructions() {
        let out = it.interpret(&instr);
        let acc = out
            .result
            .unwrap_or_else(|e| panic!("{instr}: {e}\n{:#?}", out.transcript.rounds));
        assert_eq!(acc.rounds, 0, "{instr}: {:#?}", out.transcript.rounds);
        assert!(sc.parse_goal(&acc.answer).is_ok());
        eprintln!("grammar: {instr:?} → {}", acc.goal.formula);
    }
}

#[test]
fn without_the_grammar_feedback_runs_and_every_returned_goal_is_valid() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let Some(cfg) = server_config() else { return };
    let sc = cafe();
    let client = Client::new(cfg).unwrap();
    let mut it = Interpreter::new(&sc, &client);
    it.deadline = None;
    // One feedback round is enough to show the loop at work and keeps the test short.
    it.max_feedback = 1;
    let mut multi_round = 0;
    let mut accepted = 0;
    for instr in instructions() {
        let out = it.interpret(&instr);
        if out.transcript.rounds.len() > 1 {
            multi_round += 1;
        }
        match &out.result {
            Ok(acc) => {
                accepted += 1;
                // Never an unchecked goal: the accepted answer passes the checker on its own.
                assert!(
                    sc.parse_goal(&acc.answer).is_ok(),
                    "{instr}: {}",
                    acc.answer
                );
                assert!(out.transcript.rounds.last().unwrap().valid);
            }
            Err(e) => {
                assert!(
                    matches!(e, obtea_llm::LlmError::NoValidGoal { .. }),
                    "{instr}: {e}"
                );
                assert_eq!(out.transcript.rounds.len(), 2);
            }
        }
        // Feedback reached the model: each later request holds the earlier answers.
        for (i, r) in out.transcript.rounds.iter().enumerate().skip(1) {
            assert_eq!(out.transcript.messages[2 + 2 * (i - 1)].role, "assistant");
            assert!(
                out.transcript.rounds[i - 1].feedback.is_some(),
                "round {i} of {instr}: {r:?}"
            );
        }
        eprintln!(
            "no grammar: {instr:?}: {} answer(s), {:?}",
            out.transcript.rounds.len(),
            out.result.as_ref().map(|a| a.goal.formula.to_string())
        );
    }
    eprintln!("{accepted}/10 accepted, {multi_round}/10 needed feedback");
    assert!(
        multi_round >= 1,
        "the tiny model got every answer right at once; the feedback path was not exercised"
    );
}
