//! Connection settings of the LLM client ([`LlmConfig`]: URL, model, sampling, timeouts,
//! retries, body limit, API key) and the overall [`Deadline`] of one interpretation.

use crate::safe_text::{display_url, Secrets};
use std::fmt;
use std::time::{Duration, Instant};

/// Default base URL: the local server of `scripts/llm-server.sh`.
pub const DEFAULT_BASE_URL: &str = "http://127.0.0.1:8765/v1";
/// Environment variables read by [`LlmConfig::from_env`].
pub const ENV_URL: &str = "OBTEA_LLM_URL";
pub const ENV_MODEL: &str = "OBTEA_LLM_MODEL";
pub const ENV_API_KEY: &str = "OBTEA_API_KEY";
pub const ENV_OPENAI_API_KEY: &str = "OPENAI_API_KEY";
/// Default [`LlmConfig::max_body_bytes`]: 2 MiB, far above any answer of `max_tokens` tokens.
pub const DEFAULT_MAX_BODY_BYTES: usize = 2 << 20;
/// Longest per-request timeout used, whatever is configured (longer values are clamped).
pub const MAX_REQUEST_TIMEOUT: Duration = Duration::from_secs(24 * 3600);

/// Connection and sampling settings.
#[derive(Clone)]
pub struct LlmConfig {
    /// Base URL up to and including `/v1` (`chat/completions` and `models` are appended as
    /// path segments; a query such as `?api-version=…` is kept on every request).
    pub base_url: String,
    /// Model name; `None` asks the server (`GET /models`) and takes the first one.
    pub model: Option<String>,
    pub temperature: f64,
    pub seed: Option<u64>,
    pub max_tokens: u32,
    /// Per-request timeout (connect + response), at most [`MAX_REQUEST_TIMEOUT`].
    pub timeout: Duration,
    /// Extra attempts after the first one for transport faults.
    pub retries: u32,
    /// Delay before the first retry; doubled each time, at most [`MAX_BACKOFF`].
    pub backoff: Duration,
    /// Largest response body read, in bytes: the body is read with this limit (a server that
    /// ignores `max_tokens` cannot make the client buffer more), and a longer one is a
    /// transport fault.
    pub max_body_bytes: usize,
    pub(crate) api_key: Option<String>,
}

/// Upper bound of one backoff delay (also for a server's `Retry-After`).
pub const MAX_BACKOFF: Duration = Duration::from_secs(10);

/// Lower bound of the first backoff delay: with `Retry-After: 0` (or `backoff` zero) and many
/// retries, the delays still double from here, so a failing server is never hammered.
pub const MIN_BACKOFF: Duration = Duration::from_millis(50);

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
            max_body_bytes: DEFAULT_MAX_BODY_BYTES,
            api_key: None,
        }
    }
}

impl fmt::Debug for LlmConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LlmConfig")
            .field("base_url", &self.display_url())
            .field("model", &self.model)
            .field("temperature", &self.temperature)
            .field("seed", &self.seed)
            .field("max_tokens", &self.max_tokens)
            .field("timeout", &self.timeout)
            .field("retries", &self.retries)
            .field("backoff", &self.backoff)
            .field("max_body_bytes", &self.max_body_bytes)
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

    /// `text` with every secret of this configuration — the API key, the base URL's password
    /// and its secret-looking query values (`api_key`, `token`, …), as written and
    /// percent-decoded — replaced by `[redacted]`.
    pub fn redact(&self, text: &str) -> String {
        self.secrets().redact(text)
    }

    /// The base URL as it may be shown (password and query secrets redacted).
    pub fn display_url(&self) -> String {
        display_url(&self.base_url)
    }

    pub(crate) fn secrets(&self) -> Secrets {
        Secrets::new(self.api_key.as_deref(), &self.base_url)
    }
}

/// When an interpretation must be over: every attempt of every request before it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Deadline {
    pub at: Instant,
    /// The whole budget (for messages).
    pub budget: Duration,
}

impl Deadline {
    /// `budget` from now; `None` when that instant cannot be represented (no deadline).
    pub fn after(budget: Duration) -> Option<Deadline> {
        Instant::now()
            .checked_add(budget)
            .map(|at| Deadline { at, budget })
    }

    pub fn remaining(&self) -> Duration {
        self.at.saturating_duration_since(Instant::now())
    }

    pub fn passed(&self) -> bool {
        self.remaining().is_zero()
    }

    /// What is said when the deadline stopped the work.
    pub fn message(&self, last: &str) -> String {
        format!(
            "the interpretation deadline of {:.1} s passed (last: {last})",
            self.budget.as_secs_f64()
        )
    }
}
