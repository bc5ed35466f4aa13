//! Intent understanding for OBTEA (Chen, Cai et al., IJCAI 2024): a natural-language
//! instruction becomes a goal formula that the scenario's checker accepts, through any
//! OpenAI-compatible chat-completions endpoint (OpenAI, vLLM, Ollama, llama.cpp).
//!
//! - [`Client`]: the HTTP client, with bounded retries for transport faults and a
//!   [`Deadline`]; credentials (API key, URL password) never leave the request headers and
//!   are redacted from everything shown ([`display_url`], [`LlmConfig::redact`]).
//! - [`system_prompt`]: [Condition Predicates], [Objects], [System] and [Few-shot
//!   Demonstrations] built from the scenario only.
//! - [`check_answer`]: answer cleaning, then the scenario's syntax and semantic checks.
//! - [`interpret`]: the reflective feedback loop, keeping the whole conversation.
//! - [`gbnf`]: a grammar of the scenario's valid literals for constrained decoding.
//! - [`IntentInterpreter`] (`hybrid`): the modes `parser`, `llm` and `hybrid` over
//!   obtea-intent's parser; the LLM decodes with a grammar of the atoms the parse makes
//!   plausible. Scores of either live in obtea-eval.
//!
//! The planner is never handed an unchecked goal: [`Interpretation::result`] holds either a
//! [`obtea_scenario::Goal`] that passed every check or an error.

mod check;
mod clean;
mod client;
mod config;
mod feedback;
mod grammar;
pub mod hybrid;
mod prompt;
mod safe_text;

pub use check::{answer_errors, check_answer, feedback_message, AnswerError, Blacklists, Checked};
pub use clean::clean_answer;
pub use client::{ChatBackend, ChatMessage, ChatResponse, Client, LlmError};
pub use config::{
    Deadline, LlmConfig, DEFAULT_BASE_URL, DEFAULT_MAX_BODY_BYTES, ENV_API_KEY, ENV_MODEL,
    ENV_OPENAI_API_KEY, ENV_URL, MAX_BACKOFF, MAX_REQUEST_TIMEOUT,
};
pub use feedback::{
    interpret, Accepted, Interpretation, LoopOptions, Round, Transcript, DEFAULT_DEADLINE,
    DEFAULT_MAX_ANSWER_BYTES, DEFAULT_MAX_FEEDBACK,
};
pub use grammar::{gbnf, gbnf_for_atoms, shape_fits, Grammar, GrammarOptions};
pub use hybrid::{IntentInterpreter, Mode, Outcome, Source};
pub use prompt::{
    candidates_block, example_goal, normalize_instruction, parse_examples, select_examples,
    system_prompt, user_prompt, Syntax,
};
pub use safe_text::{display_url, escape_control, excerpt, is_secret_name, MAX_EXCERPT_CHARS};

use obtea_scenario::{Example, Scenario};

/// Everything needed to interpret instructions for one scenario.
pub struct Interpreter<'a> {
    pub scenario: &'a Scenario,
    pub backend: &'a dyn ChatBackend,
    /// Demonstrations to draw from (the scenario's `[[example]]`s by default).
    pub examples: Vec<Example>,
    pub shots: usize,
    pub syntax: Syntax,
    pub max_feedback: usize,
    /// The grammar, when decoding is constrained.
    pub grammar: Option<Grammar>,
    /// Overall deadline of one interpretation ([`LoopOptions::deadline`]).
    pub deadline: Option<std::time::Duration>,
    /// Answers are cut to this many bytes as they arrive ([`LoopOptions::max_answer_bytes`]).
    pub max_answer_bytes: usize,
}

impl<'a> Interpreter<'a> {
    pub fn new(scenario: &'a Scenario, backend: &'a dyn ChatBackend) -> Self {
        Interpreter {
            scenario,
            backend,
            examples: scenario.examples.clone(),
            shots: 5,
            syntax: Syntax::for_scenario(scenario),
            max_feedback: DEFAULT_MAX_FEEDBACK,
            grammar: None,
            deadline: Some(DEFAULT_DEADLINE),
            max_answer_bytes: DEFAULT_MAX_ANSWER_BYTES,
        }
    }

    /// Turns grammar-constrained decoding on.
    pub fn with_grammar(mut self) -> Self {
        self.grammar = Some(gbnf(self.scenario, self.syntax, GrammarOptions::default()));
        self
    }

    /// The system message for an instruction (the instruction itself is never a demonstration).
    pub fn system_message(&self, instruction: &str) -> String {
        let ex = select_examples(&self.examples, self.shots, Some(instruction));
        system_prompt(self.scenario, &ex, self.syntax)
    }

    pub fn interpret(&self, instruction: &str) -> Interpretation {
        let opts = LoopOptions {
            max_feedback: self.max_feedback,
            grammar: self.grammar.as_ref().map(|g| g.text.clone()),
            deadline: self.deadline,
            max_answer_bytes: self.max_answer_bytes,
            ..Default::default()
        };
        interpret(
            self.backend,
            self.scenario,
            &self.system_message(instruction),
            instruction,
            &opts,
        )
    }
}
