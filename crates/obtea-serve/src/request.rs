//! Reading requests: the JSON body (size-capped by the router, parsed here so a malformed one
//! is a located 400 in the API's own error shape), and the fields several endpoints share —
//! goal, start state, tree document, planner and limits — each checked with the message the
//! CLI prints for the same mistake.

use crate::error::{ApiError, Span};
use crate::state::{App, ServeConfig};
use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::StatusCode;
use obtea_bt::Node;
use obtea_logic::DnfLimits;
use obtea_planner::{Algorithm, PlannerConfig};
use obtea_scenario::{Goal, Scenario, State};
use serde::de::DeserializeOwned;
use serde::Deserialize;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A JSON body of type `T`.
pub struct JsonBody<T>(pub T);

impl<T: DeserializeOwned + Send> FromRequest<Arc<App>> for JsonBody<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &Arc<App>) -> Result<Self, ApiError> {
        let limit = state.config.max_body_bytes;
        let timeout = state.config.read_timeout;
        let read = tokio::time::timeout(timeout, Bytes::from_request(req, state));
        let bytes = read.await.map_err(|_| ApiError::BodyTimeout { timeout })?;
        let bytes = bytes.map_err(|e| {
            if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
                ApiError::BodyTooLarge { limit }
            } else {
                ApiError::BadJson {
                    message: e.body_text(),
                    line: 1,
                    column: 1,
                }
            }
        })?;
        serde_json::from_slice(&bytes)
            .map(JsonBody)
            .map_err(|e| ApiError::BadJson {
                // serde's message ends with " at line L column C", which the fields carry.
                message: e
                    .to_string()
                    .split(" at line ")
                    .next()
                    .unwrap_or_default()
                    .to_string(),
                line: e.line(),
                column: e.column(),
            })
    }
}

/// Planner limits a request may lower (never raise past the server's).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RequestLimits {
    pub timeout_s: Option<f64>,
    pub max_memory_mib: Option<usize>,
    pub max_expanded: Option<usize>,
}

/// The bounds of one request: its deadline (from arrival) and the planner configuration.
pub struct Bounds {
    pub deadline: Instant,
    pub planner: PlannerConfig,
    pub dnf: DnfLimits,
}

impl Bounds {
    /// `planner` by name (default obtea) with the request's limits, each capped by the server's.
    pub fn new(
        cfg: &ServeConfig,
        planner: Option<&str>,
        limits: Option<&RequestLimits>,
    ) -> Result<Bounds, ApiError> {
        let arrived = Instant::now();
        let algorithm = match planner {
            None => Algorithm::Obtea,
            Some(p) => p.parse().map_err(|message| ApiError::InvalidField {
                field: "planner".into(),
                message,
            })?,
        };
        let l = limits.cloned().unwrap_or_default();
        let timeout = match l.timeout_s {
            Some(s) if !(s.is_finite() && s > 0.0) => {
                return Err(ApiError::InvalidField {
                    field: "limits.timeout_s".into(),
                    message: format!("{s} seconds: give a number more than 0"),
                })
            }
            Some(s) => Duration::from_secs_f64(s.min(cfg.timeout.as_secs_f64())),
            None => cfg.timeout,
        };
        let max_memory = l.max_memory_mib.map_or(cfg.max_memory, |m| {
            m.saturating_mul(1 << 20).min(cfg.max_memory)
        });
        let deadline = arrived + timeout;
        Ok(Bounds {
            deadline,
            planner: PlannerConfig {
                algorithm,
                compaction_depth: obtea_planner::DEFAULT_COMPACTION_DEPTH,
                max_expanded: Some(l.max_expanded.unwrap_or(usize::MAX).min(cfg.max_expanded)),
                timeout: Some(timeout),
                max_memory: Some(max_memory),
            },
            dnf: DnfLimits {
                max_terms: cfg.max_dnf_terms,
                max_literals: max_memory / 32,
                deadline: Some(deadline),
            },
        })
    }

    /// The planner configuration with what is left of the deadline as its timeout.
    pub fn planner_now(&self) -> PlannerConfig {
        PlannerConfig {
            timeout: Some(self.deadline.saturating_duration_since(Instant::now())),
            ..self.planner.clone()
        }
    }
}

/// The goal of field `field`, checked against the scenario; errors carry the CLI's located
/// report and the byte range of the first problem.
pub fn goal(sc: &Scenario, field: &str, text: &str, limits: &DnfLimits) -> Result<Goal, ApiError> {
    sc.parse_goal_with_limits(text, limits).map_err(|e| {
        let span = e.located().first().map(|l| {
            let end = text[l.offset.min(text.len())..]
                .find([',', ')', '&', '|', ' '])
                .map_or(text.len(), |n| l.offset + n.max(1));
            Span {
                column: Some(l.column),
                ..Span::range(field, l.offset, end.min(text.len()))
            }
        });
        ApiError::InvalidGoal {
            report: e.report(field, text),
            span,
            limit: e.is_limit(),
        }
    })
}

/// A state given as atom names; `None` is the scenario's initial state.
pub fn state(sc: &Scenario, atoms: Option<&[String]>) -> Result<State, ApiError> {
    let Some(atoms) = atoms else {
        return Ok(sc.initial_state.clone());
    };
    for (i, a) in atoms.iter().enumerate() {
        sc.state_from_names([a.as_str()])
            .map_err(|e| ApiError::InvalidField {
                field: format!("state[{i}]"),
                message: e.to_string(),
            })?;
    }
    sc.state_from_names(atoms.iter().map(String::as_str))
        .map_err(|e| ApiError::InvalidField {
            field: "state".into(),
            message: e.to_string(),
        })
}

/// A tree given as an `obtea-tree` document or as its `tree` node alone.
pub fn tree(sc: &Scenario, value: &serde_json::Value) -> Result<Node, ApiError> {
    let document = if value.get("schema").is_some() {
        value.clone()
    } else {
        serde_json::json!({"schema": obtea_export::SCHEMA, "version": obtea_export::VERSION,
            "scenario": sc.name, "tree": value})
    };
    obtea_export::from_json("tree", &document.to_string(), sc)
        .map_err(|e| ApiError::InvalidTree(e.to_string()))
}
