//! What the LLM commands share (`interpret`, `eval-llm`, `plan --instruction`): connection and
//! loop options, the client built from them, and one interpretation with its transcript. The
//! planner only ever sees goals that passed the checker.

use crate::args::{parse_positive_seconds, parse_seconds};
use crate::exit::CliResult;
use crate::input::Inputs;
use clap::{Args, ValueEnum};
use obtea_llm::{Client, LlmConfig};
use obtea_scenario::{Example, Scenario};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Default of `--llm-deadline`: the whole interpretation of one instruction, every request,
/// retry and feedback round included.
pub const DEFAULT_LLM_DEADLINE_S: &str = "45";

/// Connection and sampling settings. Environment: OBTEA_LLM_URL, OBTEA_LLM_MODEL, and the API
/// key in OBTEA_API_KEY or OPENAI_API_KEY (there is deliberately no flag for the key).
#[derive(Args, Clone, Debug)]
pub struct ConnArgs {
    /// Base URL of an OpenAI-compatible API, up to /v1 [env OBTEA_LLM_URL; default
    /// http://127.0.0.1:8765/v1, the server of scripts/llm-server.sh].
    #[arg(long, value_name = "URL")]
    pub llm_url: Option<String>,
    /// Model name [env OBTEA_LLM_MODEL; default: the first model the server lists].
    #[arg(long, value_name = "NAME")]
    pub llm_model: Option<String>,
    /// Sampling temperature.
    #[arg(long, default_value_t = 0.0)]
    pub temperature: f64,
    /// Sampling seed (sent when given; eval-llm sends SEED + repeat, from 0 by default).
    #[arg(long, value_name = "SEED")]
    pub llm_seed: Option<u64>,
    /// Maximum tokens per answer (with --grammar raised to the grammar's longest answer).
    #[arg(long, default_value_t = 128)]
    pub max_tokens: u32,
    /// Timeout of one HTTP request, in seconds (more than 0, at most one year).
    #[arg(long, value_name = "SECONDS", default_value = "60", value_parser = parse_positive_seconds)]
    pub llm_timeout: Duration,
    /// Deadline of the whole interpretation of one instruction (every request, retry and
    /// feedback round), in seconds; reaching it is an LLM failure (exit 7).
    #[arg(long, value_name = "SECONDS", default_value = DEFAULT_LLM_DEADLINE_S, value_parser = parse_seconds)]
    pub llm_deadline: Duration,
    /// Retries of a request after a transport fault (refused, timeout, 429, 5xx, malformed
    /// answer), with exponential backoff; separate from feedback rounds.
    #[arg(long, default_value_t = 3)]
    pub llm_retries: u32,
}

/// How a goal is obtained from an instruction.
#[derive(Args, Clone, Debug)]
pub struct LlmGoalArgs {
    #[command(flatten)]
    pub conn: ConnArgs,
    /// Feedback rounds after the first answer before giving up (exit code 8).
    #[arg(long, default_value_t = obtea_llm::DEFAULT_MAX_FEEDBACK)]
    pub max_feedback: usize,
    /// Few-shot demonstrations in the prompt.
    #[arg(long, default_value_t = 5)]
    pub shots: usize,
    /// Demonstrations file (`Instruction:`/`Goal:` blocks) instead of the scenario's [[example]]s.
    #[arg(long, value_name = "FILE")]
    pub examples: Option<PathBuf>,
    /// Constrain decoding with a GBNF grammar of the scenario's valid literals (llama.cpp servers).
    #[arg(long)]
    pub grammar: bool,
    /// Write the conversation (every answer, check and feedback) as JSON to FILE.
    #[arg(long, value_name = "FILE")]
    pub transcript: Option<PathBuf>,
    /// Who turns the instruction into a goal: the offline parser, the LLM (candidate-constrained),
    /// or hybrid (the parser when it accounts for the whole instruction, else the LLM; the parser
    /// with a warning when no server answers).
    #[arg(long, value_enum, default_value_t = Interpreter::Hybrid)]
    pub interpreter: Interpreter,
}

/// A client for `conn`; `grammar_chars` raises the token budget to fit the grammar's longest
/// answer, `seed` overrides `--llm-seed`.
pub fn client(
    conn: &ConnArgs,
    grammar_chars: Option<usize>,
    seed: Option<u64>,
) -> CliResult<Client> {
    let mut cfg = LlmConfig::from_env();
    if let Some(u) = &conn.llm_url {
        cfg.base_url = u.clone();
    }
    if let Some(m) = &conn.llm_model {
        cfg.model = Some(m.clone());
    }
    cfg.temperature = conn.temperature;
    cfg.seed = seed.or(conn.llm_seed);
    cfg.max_tokens = match grammar_chars {
        Some(c) => conn.max_tokens.max(u32::try_from(c).unwrap_or(u32::MAX)),
        None => conn.max_tokens,
    };
    cfg.timeout = conn.llm_timeout;
    cfg.retries = conn.llm_retries;
    Ok(Client::new(cfg)?)
}

/// The demonstrations: the file's, or the scenario's `[[example]]`s.
pub fn examples(sc: &Scenario, inputs: &Inputs, file: Option<&Path>) -> CliResult<Vec<Example>> {
    Ok(match file {
        None => sc.examples.clone(),
        Some(p) => inputs.examples(p)?,
    })
}

/// Who turns an instruction into a goal (`--interpreter`).
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Interpreter {
    Parser,
    Llm,
    Hybrid,
}

impl Interpreter {
    /// The library's mode for this choice.
    pub fn mode(self) -> obtea_llm::Mode {
        match self {
            Interpreter::Parser => obtea_llm::Mode::Parser,
            Interpreter::Llm => obtea_llm::Mode::Llm,
            Interpreter::Hybrid => obtea_llm::Mode::Hybrid,
        }
    }
}
