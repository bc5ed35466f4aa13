//! The one error type of the API and its HTTP form: every failure is a JSON object
//! `{error, kind, span?, limit?}` with a 4xx status for what the client can fix, 413/422/503
//! for a limit (named in `limit`), and 500 only for a bug (a caught panic).

use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use obtea_logic::echo;
use obtea_planner::{Limit, PlanError};
use serde::Serialize;

/// Where in the request a problem is: the field, and a byte range of that field's text
/// (goal, instruction) or the line and column of the JSON body.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Span {
    pub field: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub column: Option<usize>,
}

impl Span {
    pub fn field(field: &str) -> Span {
        Span {
            field: field.into(),
            start: None,
            end: None,
            line: None,
            column: None,
        }
    }

    pub fn range(field: &str, start: usize, end: usize) -> Span {
        Span {
            start: Some(start),
            end: Some(end),
            ..Span::field(field)
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    /// The body is not JSON of the endpoint's shape (serde's message, located).
    #[error(
        "invalid request body at line {line}, column {column}: {}",
        echo(message)
    )]
    BadJson {
        message: String,
        line: usize,
        column: usize,
    },
    #[error("the request body is over the server's limit {limit} bytes (max_body_bytes)")]
    BodyTooLarge { limit: usize },
    /// The body did not arrive within the server's read timeout.
    #[error("the request body did not arrive within {} s (limit read_timeout)", .timeout.as_secs_f64())]
    BodyTimeout { timeout: std::time::Duration },
    #[error("unknown scenario `{}`; this server has: {}", echo(name), known.join(", "))]
    UnknownScenario { name: String, known: Vec<String> },
    /// A goal that did not check: `report` is the located report the CLI prints.
    #[error("{report}")]
    InvalidGoal {
        report: String,
        span: Option<Span>,
        limit: bool,
    },
    /// A field with a value the endpoint cannot use (unknown atom, planner, format …).
    #[error("{field}: {}", echo(message))]
    InvalidField { field: String, message: String },
    /// A tree document that does not import (obtea-export's located message).
    #[error("tree: {0}")]
    InvalidTree(String),
    /// A request over one of the server's own bounds (instruction length, steps).
    #[error("{what} is over the server's limit {limit_value} ({limit})")]
    OverLimit {
        what: String,
        limit: &'static str,
        limit_value: u64,
    },
    #[error("{0}")]
    Plan(#[from] PlanError),
    /// Every planning slot is taken and the queue is full, or the wait outlasted the timeout.
    #[error("the server is busy: {workers} plans running and {queued} waiting (limit concurrent_plans); try again")]
    Busy { workers: usize, queued: usize },
    /// Graphviz is missing or failed (SVG export).
    #[error("{0}")]
    Export(#[from] obtea_export::ExportError),
    #[error("no such endpoint: {} {}", method, echo(path))]
    NotFound { method: String, path: String },
    /// A bug: a handler panicked or a worker thread died.
    #[error("internal error: {0}")]
    Internal(String),
}

#[derive(Serialize)]
struct Body<'a> {
    error: String,
    kind: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    span: Option<Span>,
    #[serde(skip_serializing_if = "Option::is_none")]
    limit: Option<&'a str>,
}

fn limit_name(l: &Limit) -> &'static str {
    match l {
        Limit::Expanded => "max_expanded",
        Limit::Time => "timeout",
        Limit::Memory => "max_memory",
    }
}

impl ApiError {
    /// Status, `kind`, `span` and `limit` of the JSON answer.
    fn parts(&self) -> (StatusCode, &'static str, Option<Span>, Option<&'static str>) {
        use ApiError::*;
        let bad = StatusCode::BAD_REQUEST;
        let unprocessable = StatusCode::UNPROCESSABLE_ENTITY;
        match self {
            BadJson { line, column, .. } => {
                let span = Span {
                    line: Some(*line),
                    column: Some(*column),
                    ..Span::field("body")
                };
                (bad, "invalid_json", Some(span), None)
            }
            BodyTooLarge { .. } => (
                StatusCode::PAYLOAD_TOO_LARGE,
                "limit",
                None,
                Some("max_body_bytes"),
            ),
            BodyTimeout { .. } => (
                StatusCode::REQUEST_TIMEOUT,
                "limit",
                None,
                Some("read_timeout"),
            ),
            UnknownScenario { .. } => (
                StatusCode::NOT_FOUND,
                "unknown_scenario",
                Some(Span::field("scenario")),
                None,
            ),
            InvalidGoal {
                span, limit: true, ..
            } => (unprocessable, "limit", span.clone(), Some("max_dnf_terms")),
            InvalidGoal { span, .. } => (bad, "invalid_goal", span.clone(), None),
            InvalidField { field, .. } => (bad, "invalid_field", Some(Span::field(field)), None),
            InvalidTree(_) => (bad, "invalid_tree", Some(Span::field("tree")), None),
            OverLimit { limit, .. } => (unprocessable, "limit", None, Some(*limit)),
            Plan(PlanError::Unreachable { .. }) => (unprocessable, "unreachable", None, None),
            Plan(PlanError::LimitReached { limit, .. }) => {
                (unprocessable, "limit", None, Some(limit_name(limit)))
            }
            Plan(_) => (
                unprocessable,
                "invalid_goal",
                Some(Span::field("goal")),
                None,
            ),
            Busy { .. } => (
                StatusCode::SERVICE_UNAVAILABLE,
                "limit",
                None,
                Some("concurrent_plans"),
            ),
            Export(_) => (StatusCode::SERVICE_UNAVAILABLE, "unavailable", None, None),
            NotFound { .. } => (StatusCode::NOT_FOUND, "not_found", None, None),
            Internal(_) => (StatusCode::INTERNAL_SERVER_ERROR, "internal", None, None),
        }
    }

    /// The HTTP status this error is answered with.
    pub fn status(&self) -> StatusCode {
        self.parts().0
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let (status, kind, span, limit) = self.parts();
        let body = Body {
            error: self.to_string(),
            kind,
            span,
            limit,
        };
        json_response(status, &body)
    }
}

/// A JSON answer with `status`.
pub fn json_response(status: StatusCode, body: &impl Serialize) -> Response {
    let text = serde_json::to_string(body).unwrap_or_else(|e| {
        format!("{{\"error\":\"cannot encode the answer: {e}\",\"kind\":\"internal\"}}")
    });
    (status, [(header::CONTENT_TYPE, "application/json")], text).into_response()
}
