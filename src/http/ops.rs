//! Operations endpoints and the HTTP latency middleware.

use super::ApiContext;
use super::error::{ApiError, Problem};
use axum::extract::{MatchedPath, Request, State};
use axum::http::{HeaderValue, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::time::Instant;

/// Alive.
#[utoipa::path(get, path = "/healthz", tag = "operations", responses((status = 200, description = "The process is alive", body = String)))]
pub async fn healthz() -> &'static str {
    "ok"
}

/// Ready: the database answers and every migration is applied.
#[utoipa::path(get, path = "/readyz", tag = "operations", responses(
    (status = 200, description = "The database answers and every migration is applied", body = String),
    (status = 500, description = "Not ready", body = Problem, content_type = "application/problem+json"),
))]
pub async fn readyz(State(ctx): State<ApiContext>) -> Result<&'static str, ApiError> {
    ctx.store.ready().await?;
    Ok("ready")
}

/// Prometheus metrics: `http_request_duration_seconds` by route, `spinedose_jobs` by state (queue depth is
/// `state="queued"`), `spinedose_job_duration_seconds`.
#[utoipa::path(get, path = "/metrics", tag = "operations", responses(
    (status = 200, description = "Prometheus text format", body = String, content_type = "text/plain")
))]
pub async fn metrics(State(ctx): State<ApiContext>) -> Result<Response, ApiError> {
    let counts = ctx.store.jobs_by_status().await?;
    use crate::jobs::Status;
    for state in [
        Status::Queued,
        Status::Running,
        Status::Done,
        Status::Failed,
    ] {
        let n = counts
            .iter()
            .find(|(s, _)| *s == state)
            .map_or(0, |(_, n)| *n);
        metrics::gauge!("spinedose_jobs", "state" => state.as_str()).set(n as f64);
    }
    let mut response = ctx.metrics.render().into_response();
    response.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("text/plain; version=0.0.4"),
    );
    Ok(response)
}

/// Records `http_request_duration_seconds{method, route, status}` (route = the matched pattern, so ids do
/// not explode the label set).
pub async fn track_latency(request: Request, next: Next) -> Response {
    let started = Instant::now();
    let route = request
        .extensions()
        .get::<MatchedPath>()
        .map_or_else(|| "unmatched".to_owned(), |p| p.as_str().to_owned());
    let method = request.method().to_string();
    let response = next.run(request).await;
    metrics::histogram!(
        "http_request_duration_seconds",
        "method" => method,
        "route" => route,
        "status" => response.status().as_u16().to_string(),
    )
    .record(started.elapsed().as_secs_f64());
    response
}
