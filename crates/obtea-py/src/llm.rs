//! `interpret`: a natural-language instruction → a checked goal, through an OpenAI-compatible
//! server with obtea-llm's reflective feedback loop (and optional GBNF-constrained decoding).
//! Connection settings come from obtea-llm's `LlmConfig::from_env`, overridden by the arguments.

use std::time::Duration;

use obtea_llm::{Client, Interpreter, LlmConfig};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors;
use crate::scenario::{PyGoal, PyScenario};

/// JSON-serialisable Rust value → Python (dicts, lists, str, numbers, None).
pub(crate) fn to_py<'py>(
    py: Python<'py>,
    v: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// The accepted goal of an instruction and how it was obtained.
#[pyclass(frozen, module = "obtea_rs", name = "Interpretation")]
pub struct PyInterpretation {
    /// The checked goal (planning-ready).
    #[pyo3(get)]
    pub(crate) goal: Py<PyGoal>,
    /// Feedback rounds it took (0: the first answer was accepted).
    #[pyo3(get)]
    pub(crate) rounds: usize,
    /// The cleaned answer that was accepted, as the model wrote it.
    #[pyo3(get)]
    pub(crate) answer: String,
    #[pyo3(get)]
    pub(crate) instruction: String,
    /// Server URL and model (never the API key).
    #[pyo3(get)]
    pub(crate) backend: String,
    /// Whether decoding was grammar-constrained.
    #[pyo3(get)]
    pub(crate) grammar: bool,
    pub(crate) transcript_json: String,
    pub(crate) messages_json: String,
}

#[pymethods]
impl PyInterpretation {
    /// One dict per answer of the model: `round`, `raw_answer`, `cleaned`, `valid`, `errors`
    /// (kind, message, suggestion), `feedback` (the message sent back), `blacklists`,
    /// `finish_reason`, `attempts`, `elapsed_s`.
    #[getter]
    fn transcript<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.transcript_json.as_str(),))
    }
    /// The whole conversation: `{"role": ..., "content": ...}` dicts (system prompt included).
    #[getter]
    fn messages<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.messages_json.as_str(),))
    }
    fn __repr__(&self) -> String {
        format!(
            "Interpretation(goal={:?}, rounds={}, backend={:?})",
            self.goal.get().formula.to_string(),
            self.rounds,
            self.backend
        )
    }
}

/// Asks an OpenAI-compatible server (OpenAI, vLLM, Ollama, llama.cpp) for a goal formula for
/// `instruction`, checks every answer against `scenario` and sends the checker's errors back,
/// up to `max_feedback` rounds. Returns an Interpretation whose `.goal` passed every check.
///
/// `url` (base URL up to `/v1`) and `model` default to `$OBTEA_LLM_URL` / `$OBTEA_LLM_MODEL`
/// (then the local `scripts/llm-server.sh` server and the first model it lists); the API key
/// is `api_key`, else `$OBTEA_API_KEY` or `$OPENAI_API_KEY`, and is only ever sent as a bearer
/// token. `grammar=True` constrains decoding with a GBNF grammar of the scenario's literals
/// (llama.cpp servers); `max_tokens` is then raised to the grammar's longest answer. `shots`
/// demonstrations come from the scenario's examples. `timeout` is per HTTP request; transport
/// faults are retried `retries` times with backoff. Releases the GIL while waiting.
///
/// Raises LlmError when the server cannot be used, NoValidGoal when no answer passed.
#[pyfunction]
#[pyo3(signature = (scenario, instruction, *, url = None, model = None, max_feedback = obtea_llm::DEFAULT_MAX_FEEDBACK, grammar = false, shots = 5, temperature = 0.0, seed = None, max_tokens = 128, timeout = 60.0, retries = 3, api_key = None))]
#[allow(clippy::too_many_arguments)]
pub fn interpret(
    py: Python<'_>,
    scenario: &Bound<'_, PyScenario>,
    instruction: &str,
    url: Option<String>,
    model: Option<String>,
    max_feedback: usize,
    grammar: bool,
    shots: usize,
    temperature: f64,
    seed: Option<u64>,
    max_tokens: u32,
    timeout: f64,
    retries: u32,
    api_key: Option<String>,
) -> PyResult<PyInterpretation> {
    let scen = scenario.get();
    let sc = &*scen.inner;
    let timeout = match Duration::try_from_secs_f64(timeout) {
        Ok(d) if !d.is_zero() => d,
        _ => {
            return Err(PyValueError::new_err(format!(
                "timeout must be a positive number of seconds, not {timeout}"
            )))
        }
    };
    let mut cfg = LlmConfig::from_env();
    if let Some(u) = url {
        cfg.base_url = u;
    }
    if model.is_some() {
        cfg.model = model;
    }
    if api_key.is_some() {
        cfg = cfg.with_api_key(api_key);
    }
    let grammar = grammar
        .then(|| obtea_llm::gbnf(sc, obtea_llm::Syntax::for_scenario(sc), Default::default()));
    cfg.temperature = temperature;
    cfg.seed = seed;
    cfg.max_tokens = match &grammar {
        Some(g) => max_tokens.max(u32::try_from(g.max_chars).unwrap_or(u32::MAX)),
        None => max_tokens,
    };
    cfg.timeout = timeout;
    cfg.retries = retries;
    let grammar_on = grammar.is_some();
    let out = py.detach(|| {
        let client = Client::new(cfg)?;
        let mut it = Interpreter::new(sc, &client);
        it.shots = shots;
        it.max_feedback = max_feedback;
        it.grammar = grammar;
        Ok::<_, obtea_llm::LlmError>(it.interpret(instruction))
    });
    let out = match out {
        Ok(o) => o,
        Err(e) => return Err(errors::llm_error(py, e, py.None().into_bound(py))),
    };
    let t = &out.transcript;
    match out.result {
        Ok(acc) => {
            let goal = PyGoal {
                text: acc.answer.clone(),
                formula: acc.goal.formula.clone(),
                checked: Some((scen.inner.clone(), acc.goal)),
                raw_dnf: None,
                max_dnf_terms: obtea_logic::DEFAULT_MAX_DNF_TERMS,
            };
            Ok(PyInterpretation {
                goal: Py::new(py, goal)?,
                rounds: acc.rounds,
                answer: acc.answer,
                instruction: t.instruction.clone(),
                backend: t.backend.clone(),
                grammar: grammar_on,
                transcript_json: serde_json::to_string(&t.rounds)
                    .map_err(|e| PyValueError::new_err(e.to_string()))?,
                messages_json: serde_json::to_string(&t.messages)
                    .map_err(|e| PyValueError::new_err(e.to_string()))?,
            })
        }
        Err(e) => Err(errors::llm_error(py, e, to_py(py, &t.rounds)?)),
    }
}
