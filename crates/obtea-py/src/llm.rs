//! `interpret`: a natural-language instruction → a checked goal, through obtea-intent's modes:
//! the offline parser, an OpenAI-compatible server with the reflective feedback loop and
//! candidate-constrained GBNF decoding, or both (hybrid); questions raise `NeedsClarification`.
//! Connection settings come from obtea-llm's `LlmConfig::from_env`, overridden by the arguments.

use obtea_llm::{Client, LlmConfig};
use pyo3::prelude::*;

use crate::dialogue::PyDialogue;
use crate::errors;
use crate::scenario::{PyGoal, PyScenario};
use std::sync::Arc;

/// JSON-serialisable Rust value → Python (dicts, lists, str, numbers, None).
pub(crate) fn to_py<'py>(
    py: Python<'py>,
    v: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(errors::json_error)?;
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
    /// Who answered: "parser", "llm" or "parser_fallback" (hybrid without a usable server).
    #[pyo3(get)]
    pub(crate) source: String,
    /// Share of the instruction's content words the parser used (0–1).
    #[pyo3(get)]
    pub(crate) confidence: f64,
    /// A warning (e.g. hybrid degraded to the parser), or None.
    #[pyo3(get)]
    pub(crate) warning: Option<String>,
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

/// Turns `instruction` into a goal for `scenario`. `interpreter`: "parser" (offline, the
/// scenario's lexicon), "llm" (an OpenAI-compatible server — OpenAI, vLLM, Ollama, llama.cpp —
/// with the checker's errors sent back up to `max_feedback` rounds) or "hybrid" (default: the
/// parser when it accounts for the whole instruction, else the LLM; the parser, with `.warning`
/// set, when no server answers). Returns an Interpretation whose `.goal` passed every check.
/// Raises NeedsClarification (with `.question` and `.options`) when the instruction names
/// something the scenario lacks or stays ambiguous; its `.answer(text)` (an option's number or
/// words) returns the next Interpretation or raises the next question.
///
/// `url` (base URL up to `/v1`) and `model` default to `$OBTEA_LLM_URL` / `$OBTEA_LLM_MODEL`
/// (then the local `scripts/llm-server.sh` server and the first model it lists); the API key
/// is `api_key`, else `$OBTEA_API_KEY` or `$OPENAI_API_KEY`, and is only ever sent as a bearer
/// token. `grammar=True` (default) constrains decoding with a GBNF grammar of the atoms the
/// instruction's mentions make plausible (llama.cpp servers). `shots`
/// demonstrations come from the scenario's examples. `timeout` is per HTTP request; transport
/// faults are retried `retries` times with backoff. Releases the GIL while waiting.
///
/// Raises LlmError when the server cannot be used, NoValidGoal when no answer passed.
#[pyfunction]
#[pyo3(signature = (scenario, instruction, *, interpreter = "hybrid", url = None, model = None, max_feedback = obtea_llm::DEFAULT_MAX_FEEDBACK, grammar = true, shots = 5, temperature = 0.0, seed = None, max_tokens = 128, timeout = 60.0, retries = 3, api_key = None))]
#[allow(clippy::too_many_arguments)]
pub fn interpret(
    py: Python<'_>,
    scenario: &Bound<'_, PyScenario>,
    instruction: &str,
    interpreter: &str,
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
    let timeout = crate::seconds::seconds("timeout", timeout, false)?;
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
    let mode: obtea_llm::Mode = interpreter.parse().map_err(errors::unknown_name)?;
    cfg.temperature = temperature;
    cfg.seed = seed;
    cfg.max_tokens = if grammar {
        max_tokens.max(2048)
    } else {
        max_tokens
    };
    cfg.timeout = timeout;
    cfg.retries = retries;
    let out = py.detach(|| {
        // The parser first: hybrid only contacts the server when the parse is incomplete.
        let parsed =
            obtea_llm::IntentInterpreter::new(sc, obtea_llm::Mode::Parser, None).parse(instruction);
        let needs_llm =
            mode == obtea_llm::Mode::Llm || (mode == obtea_llm::Mode::Hybrid && !parsed.complete);
        let client = if needs_llm {
            let c = Client::new(cfg)?;
            match (c.model(), mode) {
                (Ok(_), _) => Some(c),
                (Err(_), obtea_llm::Mode::Hybrid) => None,
                (Err(e), _) => return Err(e),
            }
        } else {
            None
        };
        let mut it = obtea_llm::IntentInterpreter::new(
            sc,
            mode,
            client.as_ref().map(|c| c as &dyn obtea_llm::ChatBackend),
        );
        it.shots = shots;
        it.max_feedback = max_feedback;
        it.grammar = grammar;
        Ok::<_, obtea_llm::LlmError>(it.interpret(instruction))
    });
    let mut out = match out {
        Ok(o) => o,
        Err(e) => return Err(errors::llm_error(py, e, py.None().into_bound(py))),
    };
    if let Some(c) = &out.clarification {
        let text = instruction.to_string();
        return Err(PyDialogue::raise(py, scen.inner.clone(), text, c));
    }
    let rounds_json = |o: &obtea_llm::Outcome| -> PyResult<(String, String, String)> {
        let (rounds, messages, backend) = match &o.llm {
            Some(i) => (
                serde_json::to_string(&i.transcript.rounds),
                serde_json::to_string(&i.transcript.messages),
                i.transcript.backend.clone(),
            ),
            None => (Ok("[]".into()), Ok("[]".into()), "parser".into()),
        };
        Ok((
            rounds.map_err(errors::json_error)?,
            messages.map_err(errors::json_error)?,
            backend,
        ))
    };
    let (transcript_json, messages_json, backend) = rounds_json(&out)?;
    let source = match out.source {
        obtea_llm::Source::Parser => "parser",
        obtea_llm::Source::Llm => "llm",
        obtea_llm::Source::ParserFallback => "parser_fallback",
    };
    match out.goal.take() {
        Some(goal) => {
            let text = goal.formula.to_string();
            let py_goal = PyGoal {
                text: text.clone(),
                formula: goal.formula.clone(),
                checked: Some((scen.inner.clone(), goal)),
                raw_dnf: None,
                max_dnf_terms: obtea_logic::DEFAULT_MAX_DNF_TERMS,
            };
            Ok(PyInterpretation {
                goal: Py::new(py, py_goal)?,
                rounds: out.rounds(),
                answer: out
                    .llm
                    .as_ref()
                    .and_then(|i| i.result.as_ref().ok())
                    .map_or(text, |a| a.answer.clone()),
                instruction: instruction.to_string(),
                backend,
                grammar: grammar && out.llm.is_some(),
                source: source.into(),
                confidence: out.parse.confidence,
                warning: out.warning.clone(),
                transcript_json,
                messages_json,
            })
        }
        None => match out.llm_error.take() {
            Some(e) => Err(errors::llm_error(
                py,
                e,
                to_py(py, &out.llm.as_ref().map(|i| i.transcript.rounds.clone()))?,
            )),
            None => Err(errors::no_goal(py)),
        },
    }
}

/// The Interpretation of a goal the offline parser found for `instruction` (an answered
/// question's: `dialogue.rs`).
pub(crate) fn parser_interpretation(
    py: Python<'_>,
    scenario: &Arc<obtea_scenario::Scenario>,
    goal: obtea_scenario::Goal,
    instruction: String,
    confidence: f64,
) -> PyResult<PyInterpretation> {
    let text = goal.formula.to_string();
    let py_goal = PyGoal {
        text: text.clone(),
        formula: goal.formula.clone(),
        checked: Some((scenario.clone(), goal)),
        raw_dnf: None,
        max_dnf_terms: obtea_logic::DEFAULT_MAX_DNF_TERMS,
    };
    Ok(PyInterpretation {
        goal: Py::new(py, py_goal)?,
        rounds: 0,
        answer: text,
        instruction,
        backend: "parser".into(),
        grammar: false,
        source: "parser".into(),
        confidence,
        warning: None,
        transcript_json: "[]".into(),
        messages_json: "[]".into(),
    })
}
