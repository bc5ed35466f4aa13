//! A minimal OpenAI-compatible chat-completions client (OpenAI, vLLM, Ollama, llama.cpp).
//!
//! Transport faults — refused connection, timeout, HTTP 429 and 5xx, a body that is not the
//! expected JSON — are retried with exponential backoff up to `retries` extra attempts; that
//! budget is separate from the feedback rounds of the interpretation loop. Other 4xx answers
//! (bad request, unauthorised) are not retried. The API key is sent as a bearer token and never
//! appears in `Debug` output, error messages or transcripts: any text that came back from the
//! server is scrubbed of it before it is stored or shown.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Default base URL: the local server of `scripts/llm-server.sh`.
pub const DEFAULT_BASE_URL: &str = "http://127.0.0.1:8765/v1";
/// Environment variables read by [`LlmConfig::from_env`].
pub const ENV_URL: &str = "OBTEA_LLM_URL";
pub const ENV_MODEL: &str = "OBTEA_LLM_MODEL";
pub const ENV_API_KEY: &str = "OBTEA_API_KEY";
pub const ENV_OPENAI_API_KEY: &str = "OPENAI_API_KEY";

/// Connection and sampling settings.
#[derive(Clone)]
pub struct LlmConfig {
    /// Base URL up to and including `/v1` (`…/chat/completions` and `…/models` are appended).
    pub base_url: String,
    /// Model name; `None` asks the server (`GET /models`) and takes the first one.
    pub model: Option<String>,
    pub temperature: f64,
    pub seed: Option<u64>,
    pub max_tokens: u32,
    /// Per-request timeout (connect + response).
    pub timeout: Duration,
    /// Extra attempts after the first one for transport faults.
    pub retries: u32,
    /// Delay before the first retry; doubled each time, at most [`MAX_BACKOFF`].
    pub backoff: Duration,
    api_key: Option<String>,
}

/// Upper bound of one backoff delay (also for a server's `Retry-After`).
pub const MAX_BACKOFF: Duration = Duration::from_secs(10);

impl Default for LlmConfig {
    fn default() -> Self {
        LlmConfig {
            base_url: DEFAULT_BASE_URL.into(),
            model: None,
            temperature: 0.0,
            seed: None,
            max_tokens: 128,
            timeout: Duration::from_secs(60),
            retries: 3,
            backoff: Duration::from_millis(500),
            api_key: None,
        }
    }
}

impl fmt::Debug for LlmConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LlmConfig")
            .field("base_url", &self.base_url)
            .field("model", &self.model)
            .field("temperature", &self.temperature)
            .field("seed", &self.seed)
            .field("max_tokens", &self.max_tokens)
            .field("timeout", &self.timeout)
            .field("retries", &self.retries)
            .field("backoff", &self.backoff)
            .field("api_key", &self.api_key.as_ref().map(|_| "[redacted]"))
            .finish()
    }
}

impl LlmConfig {
    /// Defaults overridden by `OBTEA_LLM_URL`, `OBTEA_LLM_MODEL` and the key from
    /// `OBTEA_API_KEY` (or else `OPENAI_API_KEY`). Empty variables count as unset.
    pub fn from_env() -> Self {
        let var = |k: &str| std::env::var(k).ok().filter(|v| !v.trim().is_empty());
        let mut c = LlmConfig::default();
        if let Some(u) = var(ENV_URL) {
            c.base_url = u;
        }
        c.model = var(ENV_MODEL);
        c.api_key = var(ENV_API_KEY).or_else(|| var(ENV_OPENAI_API_KEY));
        c
    }

    pub fn with_api_key(mut self, key: Option<String>) -> Self {
        self.api_key = key.filter(|k| !k.is_empty());
        self
    }

    pub fn has_api_key(&self) -> bool {
        self.api_key.is_some()
    }

    /// `text` with every occurrence of the API key replaced by `[redacted]`.
    pub fn redact(&self, text: &str) -> String {
        match &self.api_key {
            Some(k) if !k.is_empty() && text.contains(k.as_str()) => {
                text.replace(k.as_str(), "[redacted]")
            }
            _ => text.to_string(),
        }
    }

    fn endpoint(&self, path: &str) -> String {
        format!("{}/{}", self.base_url.trim_end_matches('/'), path)
    }
}

/// One chat message (`system`, `user` or `assistant`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChatMessage {
    pub role: String,
    pub content: String,
}

impl ChatMessage {
    pub fn system(c: impl Into<String>) -> Self {
        ChatMessage {
            role: "system".into(),
            content: c.into(),
        }
    }
    pub fn user(c: impl Into<String>) -> Self {
        ChatMessage {
            role: "user".into(),
            content: c.into(),
        }
    }
    pub fn assistant(c: impl Into<String>) -> Self {
        ChatMessage {
            role: "assistant".into(),
            content: c.into(),
        }
    }
}

/// What one completion gave.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChatResponse {
    pub content: String,
    /// `stop`, `length`, …
    pub finish_reason: Option<String>,
    /// HTTP attempts it took (1 = no retry).
    pub attempts: u32,
    pub model: Option<String>,
    #[serde(serialize_with = "ser_secs")]
    pub elapsed: Duration,
}

fn ser_secs<S: serde::Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}

/// Failures of the language-model stage.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LlmError {
    /// Refused, timed out, 429/5xx or malformed answers, after every retry.
    #[error("LLM server {url} failed after {attempts} attempt(s): {last}")]
    Transport {
        url: String,
        attempts: u32,
        last: String,
    },
    /// A 4xx other than 429: retrying would not help (bad request, wrong key, unknown model).
    #[error("LLM server {url} rejected the request with HTTP {status}: {body}")]
    Rejected {
        url: String,
        status: u16,
        body: String,
    },
    /// The feedback loop ran out of rounds.
    #[error(
        "no valid goal after {rounds} feedback round(s); last answer `{last_answer}`: {last_error}"
    )]
    NoValidGoal {
        rounds: usize,
        last_answer: String,
        last_error: String,
    },
    #[error("{0}")]
    Config(String),
}

impl LlmError {
    /// True for failures to talk to the server (as opposed to the model's answers being wrong).
    pub fn is_transport(&self) -> bool {
        matches!(self, LlmError::Transport { .. } | LlmError::Rejected { .. })
    }
}

/// Anything that completes a chat: the HTTP [`Client`], or a scripted stand-in in tests.
pub trait ChatBackend {
    /// One completion of `messages`; `grammar` is a GBNF grammar for llama.cpp-compatible
    /// servers (sent in the request's `grammar` field).
    fn complete(
        &self,
        messages: &[ChatMessage],
        grammar: Option<&str>,
    ) -> Result<ChatResponse, LlmError>;
    /// A short description for transcripts (URL and model), never containing secrets.
    fn describe(&self) -> String {
        String::new()
    }
    /// Text with secrets removed, for anything derived from server output.
    fn redact(&self, text: &str) -> String {
        text.to_string()
    }
}

/// The HTTP client.
pub struct Client {
    cfg: LlmConfig,
    http: reqwest::blocking::Client,
    model: OnceLock<String>,
}

#[derive(Serialize)]
struct RequestBody<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    model: Option<&'a str>,
    messages: &'a [ChatMessage],
    temperature: f64,
    max_tokens: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
    stream: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    grammar: Option<&'a str>,
}

#[derive(Deserialize)]
struct ResponseBody {
    choices: Vec<Choice>,
    model: Option<String>,
}

#[derive(Deserialize)]
struct Choice {
    message: ResponseMessage,
    finish_reason: Option<String>,
}

#[derive(Deserialize)]
struct ResponseMessage {
    content: Option<String>,
}

#[derive(Deserialize)]
struct ModelList {
    data: Vec<ModelEntry>,
}

#[derive(Deserialize)]
struct ModelEntry {
    id: String,
}

/// One attempt's failure: retry or give up.
enum Attempt {
    Retry(String, Option<Duration>),
    Fatal(LlmError),
}

impl Client {
    pub fn new(cfg: LlmConfig) -> Result<Client, LlmError> {
        if !(cfg.base_url.starts_with("http://") || cfg.base_url.starts_with("https://")) {
            return Err(LlmError::Config(format!(
                "LLM base URL must start with http:// or https://, not `{}`",
                cfg.base_url
            )));
        }
        if !cfg.temperature.is_finite() || cfg.temperature < 0.0 {
            return Err(LlmError::Config(format!(
                "temperature must be a non-negative number, not {}",
                cfg.temperature
            )));
        }
        let http = reqwest::blocking::Client::builder()
            .timeout(cfg.timeout)
            .connect_timeout(cfg.timeout.min(Duration::from_secs(10)))
            .build()
            .map_err(|e| LlmError::Config(format!("cannot build the HTTP client: {e}")))?;
        let model = OnceLock::new();
        if let Some(m) = &cfg.model {
            let _ = model.set(m.clone());
        }
        Ok(Client { cfg, http, model })
    }

    pub fn config(&self) -> &LlmConfig {
        &self.cfg
    }

    /// The model name: the configured one, or the first the server lists.
    pub fn model(&self) -> Result<String, LlmError> {
        if let Some(m) = self.model.get() {
            return Ok(m.clone());
        }
        let url = self.cfg.endpoint("models");
        let list: ModelList = self
            .with_retries(&url, || {
                let resp = self
                    .authed(self.http.get(&url))
                    .send()
                    .map_err(|e| self.classify_send(e))?;
                self.read_json(resp)
            })?
            .0;
        let id = list.data.into_iter().next().map(|m| m.id).ok_or_else(|| {
            LlmError::Config(format!(
                "{url} lists no model; pass --llm-model or set {ENV_MODEL}"
            ))
        })?;
        let _ = self.model.set(id.clone());
        Ok(id)
    }

    fn authed(&self, rb: reqwest::blocking::RequestBuilder) -> reqwest::blocking::RequestBuilder {
        match &self.cfg.api_key {
            Some(k) => rb.bearer_auth(k),
            None => rb,
        }
    }

    fn classify_send(&self, e: reqwest::Error) -> Attempt {
        let what = if e.is_timeout() {
            format!("timed out after {:.1} s", self.cfg.timeout.as_secs_f64())
        } else if e.is_connect() {
            "connection refused or unreachable (is the server running? see scripts/llm-server.sh)"
                .to_string()
        } else {
            format!("request failed: {}", error_chain(&e))
        };
        Attempt::Retry(self.cfg.redact(&what), None)
    }

    fn read_json<T: serde::de::DeserializeOwned>(
        &self,
        resp: reqwest::blocking::Response,
    ) -> Result<T, Attempt> {
        let status = resp.status();
        let retry_after = resp
            .headers()
            .get(reqwest::header::RETRY_AFTER)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.trim().parse::<f64>().ok())
            .filter(|s| s.is_finite() && *s >= 0.0)
            .map(|s| Duration::from_secs_f64(s).min(MAX_BACKOFF));
        let url = resp.url().to_string();
        let body = match resp.text() {
            Ok(b) => b,
            Err(e) => {
                let what = if e.is_timeout() {
                    "timed out reading the answer".to_string()
                } else {
                    format!("cannot read the answer: {}", error_chain(&e))
                };
                return Err(Attempt::Retry(what, None));
            }
        };
        let snippet = self.cfg.redact(&shorten(&body, 300));
        if status.as_u16() == 429 || status.is_server_error() {
            return Err(Attempt::Retry(
                format!("HTTP {}: {snippet}", status.as_u16()),
                retry_after,
            ));
        }
        if !status.is_success() {
            return Err(Attempt::Fatal(LlmError::Rejected {
                url,
                status: status.as_u16(),
                body: snippet,
            }));
        }
        serde_json::from_str(&body)
            .map_err(|e| Attempt::Retry(format!("malformed JSON answer ({e}): {snippet}"), None))
    }

    fn with_retries<T>(
        &self,
        url: &str,
        mut once: impl FnMut() -> Result<T, Attempt>,
    ) -> Result<(T, u32), LlmError> {
        let mut delay = self.cfg.backoff;
        let mut attempts = 0;
        loop {
            attempts += 1;
            match once() {
                Ok(v) => return Ok((v, attempts)),
                Err(Attempt::Fatal(e)) => return Err(e),
                Err(Attempt::Retry(last, retry_after)) => {
                    if attempts > self.cfg.retries {
                        return Err(LlmError::Transport {
                            url: url.to_string(),
                            attempts,
                            last,
                        });
                    }
                    std::thread::sleep(retry_after.unwrap_or(delay).min(MAX_BACKOFF));
                    delay = (delay * 2).min(MAX_BACKOFF);
                }
            }
        }
    }
}

impl ChatBackend for Client {
    fn complete(
        &self,
        messages: &[ChatMessage],
        grammar: Option<&str>,
    ) -> Result<ChatResponse, LlmError> {
        let t0 = Instant::now();
        let model = self.model()?;
        let url = self.cfg.endpoint("chat/completions");
        let body = RequestBody {
            model: Some(&model),
            messages,
            temperature: self.cfg.temperature,
            max_tokens: self.cfg.max_tokens,
            seed: self.cfg.seed,
            stream: false,
            grammar,
        };
        let (resp, attempts) = self.with_retries(&url, || {
            let resp = self
                .authed(self.http.post(&url))
                .json(&body)
                .send()
                .map_err(|e| self.classify_send(e))?;
            let parsed: ResponseBody = self.read_json(resp)?;
            if parsed.choices.is_empty() {
                return Err(Attempt::Retry("answer has no choices".into(), None));
            }
            Ok(parsed)
        })?;
        let choice = resp.choices.into_iter().next().expect("checked non-empty");
        Ok(ChatResponse {
            content: self.cfg.redact(&choice.message.content.unwrap_or_default()),
            finish_reason: choice.finish_reason,
            attempts,
            model: resp.model.or(Some(model)),
            elapsed: t0.elapsed(),
        })
    }

    fn describe(&self) -> String {
        match self.model.get() {
            Some(m) => format!("{} (model {m})", self.cfg.base_url),
            None => self.cfg.base_url.clone(),
        }
    }

    fn redact(&self, text: &str) -> String {
        self.cfg.redact(text)
    }
}

fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(x) = src {
        let t = x.to_string();
        if !s.contains(&t) {
            s.push_str(": ");
            s.push_str(&t);
        }
        src = x.source();
    }
    s
}

/// At most `n` characters, with an ellipsis when cut.
pub(crate) fn shorten(s: &str, n: usize) -> String {
    let s = s.trim();
    if s.chars().count() <= n {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(n).collect::<String>())
    }
}
