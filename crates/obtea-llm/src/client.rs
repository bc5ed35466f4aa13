//! A minimal OpenAI-compatible chat-completions client (OpenAI, vLLM, Ollama, llama.cpp).
//!
//! Transport faults — refused connection, timeout, HTTP 429 and 5xx, a body that is not the
//! expected JSON or longer than [`LlmConfig::max_body_bytes`] — are retried with exponential
//! backoff up to `retries` extra attempts; that budget is separate from the feedback rounds of
//! the interpretation loop. Other 4xx answers (bad request, unauthorised) are not retried. A
//! [`Deadline`] bounds all attempts together: each request's timeout shrinks to the time left.
//!
//! The base URL is parsed as a URL: its query parameters are kept on every request and the
//! endpoint paths are appended as path segments. Credentials never appear in `Debug` output,
//! error messages or transcripts: the API key (sent as a bearer token), the URL's password
//! (sent as HTTP basic auth when there is no API key) and secret-looking query values are
//! redacted from the URL wherever it is shown and from any text that came back from the server.

use crate::config::{
    Deadline, LlmConfig, ENV_MODEL, MAX_BACKOFF, MAX_REQUEST_TIMEOUT, MIN_BACKOFF,
};
use crate::safe_text::{display_url, excerpt, Secrets, MAX_EXCERPT_CHARS};
use reqwest::Url;
use serde::{Deserialize, Serialize};
use std::io::Read;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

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

/// Failures of the language-model stage. Every text field is safe to print: secrets are
/// redacted, control characters escaped and quoted server or model text capped.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LlmError {
    /// Refused, timed out, 429/5xx or malformed answers, after every retry (or when the
    /// interpretation deadline passed).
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
    /// The feedback loop ran out of rounds (or of time: the interpretation deadline).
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
    /// [`ChatBackend::complete`] that gives up when `deadline` passes. Backends that cannot
    /// bound their work ignore it (the default); the loop still checks it between rounds.
    fn complete_by(
        &self,
        messages: &[ChatMessage],
        grammar: Option<&str>,
        deadline: Option<Deadline>,
    ) -> Result<ChatResponse, LlmError> {
        let _ = deadline;
        self.complete(messages, grammar)
    }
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
    chat_url: Url,
    models_url: Url,
    /// The base URL as shown in messages.
    shown_url: String,
    secrets: Secrets,
    /// User name and password of the URL, sent as basic auth when there is no API key.
    userinfo: Option<(String, Option<String>)>,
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

/// `base` with `segments` appended to its path (query kept, fragment dropped).
fn endpoint(base: &Url, segments: &[&str]) -> Url {
    let mut u = base.clone();
    if let Ok(mut path) = u.path_segments_mut() {
        path.pop_if_empty().extend(segments);
    }
    u.set_fragment(None);
    u
}

fn percent_decoded(s: &str) -> String {
    percent_encoding::percent_decode_str(s)
        .decode_utf8_lossy()
        .into_owned()
}

impl Client {
    pub fn new(cfg: LlmConfig) -> Result<Client, LlmError> {
        let shown_url = cfg.display_url();
        let mut base = Url::parse(cfg.base_url.trim()).map_err(|e| {
            LlmError::Config(format!(
                "LLM base URL `{shown_url}` is not a valid URL: {e}"
            ))
        })?;
        if !matches!(base.scheme(), "http" | "https") || base.cannot_be_a_base() {
            return Err(LlmError::Config(format!(
                "LLM base URL must start with http:// or https://, not `{shown_url}`"
            )));
        }
        if !cfg.temperature.is_finite() || cfg.temperature < 0.0 {
            return Err(LlmError::Config(format!(
                "temperature must be a non-negative number, not {}",
                cfg.temperature
            )));
        }
        let userinfo = (!base.username().is_empty() || base.password().is_some()).then(|| {
            (
                percent_decoded(base.username()),
                base.password().map(percent_decoded),
            )
        });
        // Credentials go in the Authorization header only, never in the request line.
        let _ = base.set_username("");
        let _ = base.set_password(None);
        let http = reqwest::blocking::Client::builder()
            .timeout(None)
            .connect_timeout(cfg.timeout.min(Duration::from_secs(10)))
            .build()
            .map_err(|e| LlmError::Config(format!("cannot build the HTTP client: {e}")))?;
        let model = OnceLock::new();
        if let Some(m) = &cfg.model {
            let _ = model.set(m.clone());
        }
        Ok(Client {
            secrets: cfg.secrets(),
            chat_url: endpoint(&base, &["chat", "completions"]),
            models_url: endpoint(&base, &["models"]),
            shown_url,
            userinfo,
            cfg,
            http,
            model,
        })
    }

    pub fn config(&self) -> &LlmConfig {
        &self.cfg
    }

    /// The model name: the configured one, or the first the server lists.
    pub fn model(&self) -> Result<String, LlmError> {
        self.model_by(None)
    }

    /// [`Client::model`] within `deadline`: discovery (`GET /models`, with its retries) is
    /// part of an interpretation's budget, not outside it.
    pub fn model_by(&self, deadline: Option<Deadline>) -> Result<String, LlmError> {
        if let Some(m) = self.model.get() {
            return Ok(m.clone());
        }
        let url = &self.models_url;
        let shown = display_url(url.as_str());
        let list: ModelList = self
            .with_retries(&shown, deadline, |timeout| {
                let resp = self
                    .authed(self.http.get(url.clone()))
                    .timeout(timeout)
                    .send()
                    .map_err(|e| self.classify_send(e, timeout))?;
                self.read_json(resp)
            })?
            .0;
        let id = list.data.into_iter().next().map(|m| m.id).ok_or_else(|| {
            LlmError::Config(format!(
                "{shown} lists no model; pass --llm-model (Python: model=) or set {ENV_MODEL}"
            ))
        })?;
        let _ = self.model.set(id.clone());
        Ok(id)
    }

    fn authed(&self, rb: reqwest::blocking::RequestBuilder) -> reqwest::blocking::RequestBuilder {
        match (&self.cfg.api_key, &self.userinfo) {
            (Some(k), _) => rb.bearer_auth(k),
            (None, Some((user, password))) => rb.basic_auth(user, password.as_ref()),
            (None, None) => rb,
        }
    }

    /// Text from the server (or about the request) as it may be shown.
    fn safe(&self, text: &str) -> String {
        excerpt(&self.secrets.redact(text), MAX_EXCERPT_CHARS)
    }

    fn classify_send(&self, e: reqwest::Error, timeout: Duration) -> Attempt {
        let what = if e.is_timeout() {
            format!("timed out after {:.1} s", timeout.as_secs_f64())
        } else if e.is_connect() {
            "connection refused or unreachable (is the server running? see scripts/llm-server.sh)"
                .to_string()
        } else {
            format!("request failed: {}", error_chain(&e))
        };
        Attempt::Retry(self.safe(&what), None)
    }

    /// The body, read with the [`LlmConfig::max_body_bytes`] limit.
    fn read_body(&self, resp: reqwest::blocking::Response) -> Result<String, Attempt> {
        let limit = self.cfg.max_body_bytes;
        let too_long = |n: String| {
            Attempt::Retry(
                format!(
                    "the answer is {n} bytes long, more than the limit of {limit} \
                     (does the server ignore max_tokens?)"
                ),
                None,
            )
        };
        if let Some(len) = resp.content_length().filter(|&l| l > limit as u64) {
            return Err(too_long(len.to_string()));
        }
        let mut buf = Vec::new();
        if let Err(e) = resp.take(limit as u64 + 1).read_to_end(&mut buf) {
            let timed_out = e.kind() == std::io::ErrorKind::TimedOut
                || e.get_ref()
                    .and_then(|inner| inner.downcast_ref::<reqwest::Error>())
                    .is_some_and(reqwest::Error::is_timeout);
            let what = if timed_out {
                "timed out reading the answer".to_string()
            } else {
                format!("cannot read the answer: {}", error_chain(&e))
            };
            return Err(Attempt::Retry(self.safe(&what), None));
        }
        if buf.len() > limit {
            return Err(too_long("over".into()));
        }
        Ok(String::from_utf8_lossy(&buf).into_owned())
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
            .map(|s| Duration::from_secs_f64(s.min(MAX_BACKOFF.as_secs_f64())));
        let url = display_url(resp.url().as_str());
        let body = self.read_body(resp)?;
        let snippet = self.safe(&body);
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
        serde_json::from_str(&body).map_err(|e| {
            Attempt::Retry(
                format!(
                    "malformed JSON answer ({}): {snippet}",
                    self.safe(&e.to_string())
                ),
                None,
            )
        })
    }

    /// Runs `once(timeout)` until it succeeds, fails for good, runs out of retries or
    /// `deadline` passes; `timeout` is the per-request timeout, shrunk to the time left.
    fn with_retries<T>(
        &self,
        shown_url: &str,
        deadline: Option<Deadline>,
        mut once: impl FnMut(Duration) -> Result<T, Attempt>,
    ) -> Result<(T, u32), LlmError> {
        let mut delay = self.cfg.backoff.max(MIN_BACKOFF);
        let mut attempts = 0;
        let mut last = String::from("no attempt was made");
        let out_of_time = |attempts: u32, last: &str, d: &Deadline| LlmError::Transport {
            url: shown_url.to_string(),
            attempts,
            last: d.message(last),
        };
        loop {
            let mut timeout = self.cfg.timeout.min(MAX_REQUEST_TIMEOUT);
            if let Some(d) = &deadline {
                if d.passed() {
                    return Err(out_of_time(attempts, &last, d));
                }
                timeout = timeout.min(d.remaining());
            }
            attempts += 1;
            match once(timeout) {
                Ok(v) => return Ok((v, attempts)),
                Err(Attempt::Fatal(e)) => return Err(e),
                Err(Attempt::Retry(what, retry_after)) => {
                    last = what;
                    if attempts > self.cfg.retries {
                        return Err(LlmError::Transport {
                            url: shown_url.to_string(),
                            attempts,
                            last,
                        });
                    }
                    // A server's Retry-After may lengthen our delay, never shorten it.
                    let wait = retry_after.map_or(delay, |r| r.max(delay)).min(MAX_BACKOFF);
                    if let Some(d) = &deadline {
                        if d.remaining() <= wait {
                            return Err(out_of_time(attempts, &last, d));
                        }
                    }
                    std::thread::sleep(wait);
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
        self.complete_by(messages, grammar, None)
    }

    fn complete_by(
        &self,
        messages: &[ChatMessage],
        grammar: Option<&str>,
        deadline: Option<Deadline>,
    ) -> Result<ChatResponse, LlmError> {
        let t0 = Instant::now();
        let model = self.model_by(deadline)?;
        let url = &self.chat_url;
        let body = RequestBody {
            model: Some(&model),
            messages,
            temperature: self.cfg.temperature,
            max_tokens: self.cfg.max_tokens,
            seed: self.cfg.seed,
            stream: false,
            grammar,
        };
        let shown = display_url(url.as_str());
        let (resp, attempts) = self.with_retries(&shown, deadline, |timeout| {
            let resp = self
                .authed(self.http.post(url.clone()))
                .timeout(timeout)
                .json(&body)
                .send()
                .map_err(|e| self.classify_send(e, timeout))?;
            let parsed: ResponseBody = self.read_json(resp)?;
            match parsed.choices.into_iter().next() {
                Some(choice) => Ok((choice, parsed.model)),
                None => Err(Attempt::Retry("answer has no choices".into(), None)),
            }
        })?;
        let (choice, served_by) = resp;
        Ok(ChatResponse {
            content: self
                .secrets
                .redact(&choice.message.content.unwrap_or_default()),
            finish_reason: choice.finish_reason,
            attempts,
            model: served_by.or(Some(model)),
            elapsed: t0.elapsed(),
        })
    }

    fn describe(&self) -> String {
        match self.model.get() {
            Some(m) => format!("{} (model {})", self.shown_url, self.safe(m)),
            None => self.shown_url.clone(),
        }
    }

    fn redact(&self, text: &str) -> String {
        self.secrets.redact(text)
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
