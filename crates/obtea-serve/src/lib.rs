//! `obtea serve`: a local web console and JSON API over the planner.
//!
//! - `state.rs` — the scenarios (grounded once), the server's limits and the planning slots
//!   (blocking pool, `workers` at once, a bounded queue, 503 beyond it).
//! - `request.rs` — the JSON body (size-capped, located errors) and the shared fields.
//! - `error.rs` — every failure as `{error, kind, span?, limit?}` with its status.
//! - `catalog.rs`, `interpret.rs`, `planning.rs` (plan, simulate), `export.rs` — the endpoints;
//!   `trace.rs` — the traced tick and the simulation with replanning.
//! - `page.rs` — the embedded console page and the OpenAPI document.

mod catalog;
mod error;
mod export;
mod interpret;
mod page;
mod planning;
mod request;
mod state;
pub mod trace;

pub use error::{ApiError, Span};
pub use state::{App, ServeConfig};

use axum::extract::DefaultBodyLimit;
use axum::http::{Method, Uri};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use std::sync::Arc;
use tower_http::catch_panic::CatchPanicLayer;

async fn not_found(method: Method, uri: Uri) -> ApiError {
    ApiError::NotFound {
        method: method.to_string(),
        path: uri.path().to_string(),
    }
}

/// A handler that panicked is a 500 in the API's error shape; the server goes on.
fn panic_response(err: Box<dyn std::any::Any + Send + 'static>) -> Response {
    let what = err
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| err.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "a handler panicked".into());
    ApiError::Internal(obtea_logic::echo(&what)).into_response()
}

/// The router of the console and the API.
pub fn router(app: App) -> Router {
    let max_body = app.config.max_body_bytes;
    Router::new()
        .route("/", get(page::index))
        .route("/console.js", get(page::script))
        .route("/console.css", get(page::style))
        .route("/api/openapi.json", get(page::openapi))
        .route("/api/scenarios", get(catalog::scenarios))
        .route("/api/interpret", post(interpret::interpret))
        .route("/api/plan", post(planning::plan))
        .route("/api/simulate", post(planning::simulate))
        .route("/api/export", post(export::export))
        .fallback(not_found)
        .layer(DefaultBodyLimit::max(max_body))
        .layer(CatchPanicLayer::custom(panic_response))
        .with_state(Arc::new(app))
}

/// Serves the console on `listener` until the process ends: one task per connection (HTTP/1),
/// each closed when a request's headers take longer than `read_timeout` to arrive.
pub async fn serve(listener: tokio::net::TcpListener, app: App) -> std::io::Result<()> {
    let read_timeout = app.config.read_timeout;
    let router = router(app);
    loop {
        let stream = match listener.accept().await {
            Ok((stream, _)) => stream,
            // Out of file descriptors and the like: wait a little instead of spinning (as
            // axum::serve does); the connections already open go on.
            Err(_) => {
                tokio::time::sleep(std::time::Duration::from_millis(50)).await;
                continue;
            }
        };
        let service = hyper_util::service::TowerToHyperService::new(router.clone());
        tokio::spawn(async move {
            let mut http = hyper::server::conn::http1::Builder::new();
            http.timer(hyper_util::rt::TokioTimer::new())
                .header_read_timeout(read_timeout);
            let io = hyper_util::rt::TokioIo::new(stream);
            // A connection that fails (closed, too slow, malformed) ends alone.
            let _ = http.serve_connection(io, service).await;
        });
    }
}

/// Binds `addr`, calls `ready` with the address bound (port 0 picks a free one), and serves
/// on a runtime of its own until the process ends: for callers without an async runtime.
pub fn run(
    addr: std::net::SocketAddr,
    app: App,
    ready: impl FnOnce(std::net::SocketAddr),
) -> std::io::Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(addr).await?;
        ready(listener.local_addr()?);
        serve(listener, app).await
    })
}
