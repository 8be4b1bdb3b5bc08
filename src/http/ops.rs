//! Operations endpoints and the HTTP latency middleware.

use super::ApiContext;
use super::error::{ApiError, DocumentedBody, Missing, Problem};
use axum::extract::{MatchedPath, Request, State};
use axum::http::{HeaderValue, Method, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use axum::{Extension, Json};
use metrics::SharedString;
use serde::Serialize;
use std::time::Instant;

/// Alive.
#[utoipa::path(get, path = "/healthz", tag = "operations", responses((status = 200, description = "The process is alive", body = String)))]
pub async fn healthz() -> &'static str {
    "ok"
}

/// One component's state in `/readyz`.
#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct ComponentState {
    /// `sqlite` or `postgres` for the database; the URL (without credentials) for the blob store.
    pub backend: String,
    pub ready: bool,
    /// Why not, when not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// `/readyz`: each component the node needs.
#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct Readiness {
    pub ready: bool,
    pub database: ComponentState,
    pub blob_store: ComponentState,
}

/// Ready: the database answers with every migration applied, and the blob store answers. A load
/// balancer takes a node out of rotation on 503.
#[utoipa::path(get, path = "/readyz", tag = "operations", responses(
    (status = 200, description = "Database and blob store answer; every migration is applied", body = Readiness),
    (status = 503, description = "A component does not answer (`ready: false` names it)", body = Readiness),
))]
pub async fn readyz(
    State(ctx): State<ApiContext>,
) -> (StatusCode, Extension<DocumentedBody>, Json<Readiness>) {
    let r = ctx.store.readiness().await;
    let state = |backend: String, e: Option<String>| ComponentState {
        backend,
        ready: e.is_none(),
        error: e,
    };
    let database = state(
        ctx.store.backend().as_str().to_owned(),
        r.database.err().map(|e| e.to_string()),
    );
    let blob_store = state(
        ctx.store.blobs().describe().to_owned(),
        r.blob_store.err().map(|e| e.to_string()),
    );
    let ready = database.ready && blob_store.ready;
    if !ready {
        tracing::warn!(?database, ?blob_store, "not ready");
    }
    let status = if ready {
        StatusCode::OK
    } else {
        StatusCode::SERVICE_UNAVAILABLE
    };
    (
        status,
        Extension(DocumentedBody),
        Json(Readiness {
            ready,
            database,
            blob_store,
        }),
    )
}

/// Prometheus metrics: `http_request_duration_seconds` by route, `spinedose_jobs` by state (queue depth is
/// `state="queued"`), `spinedose_job_duration_seconds`. The job counts span every tenant: with
/// `--metrics-token` the scraper must send `Authorization: Bearer <token>`; without one, only a server bound
/// to a loopback address exposes them.
#[utoipa::path(get, path = "/metrics", tag = "operations", responses(
    (status = 200, description = "Prometheus text format", body = String, content_type = "text/plain"),
    (status = 401, description = "`--metrics-token` is set and the request does not carry it", body = Problem, content_type = "application/problem+json"),
    (status = 404, description = "Bound to a non-loopback address without `--metrics-token`", body = Problem, content_type = "application/problem+json"),
), security((), ("metrics_token" = [])))]
pub async fn metrics(
    State(ctx): State<ApiContext>,
    headers: axum::http::HeaderMap,
) -> Result<Response, ApiError> {
    match &ctx.config.metrics_token {
        Some(token) => {
            let sent = headers
                .get(header::AUTHORIZATION)
                .and_then(|v| v.to_str().ok())
                .and_then(|v| v.strip_prefix("Bearer "))
                .map(str::trim);
            let matches = sent.is_some_and(|s| {
                // Constant-time over the token's length: the comparison leaks no prefix.
                s.len() == token.len()
                    && s.bytes()
                        .zip(token.bytes())
                        .fold(0u8, |acc, (a, b)| acc | (a ^ b))
                        == 0
            });
            if !matches {
                return Err(ApiError::Unauthorized);
            }
        }
        None if !ctx.config.bind.ip().is_loopback() => {
            return Err(ApiError::NotFound(Missing::Metrics));
        }
        None => {}
    }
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
    let method = method_label(request.method());
    let response = next.run(request).await;
    metrics::histogram!(
        "http_request_duration_seconds",
        "method" => method,
        "route" => route,
        "status" => status_label(response.status()),
    )
    .record(started.elapsed().as_secs_f64());
    response
}

/// The method as a label, without an allocation for the methods the API routes.
fn method_label(method: &Method) -> SharedString {
    let name = match *method {
        Method::GET => "GET",
        Method::POST => "POST",
        Method::PUT => "PUT",
        Method::PATCH => "PATCH",
        Method::DELETE => "DELETE",
        Method::HEAD => "HEAD",
        Method::OPTIONS => "OPTIONS",
        _ => return SharedString::from(method.to_string()),
    };
    SharedString::const_str(name)
}

/// The status code as a label, without an allocation for the codes the API answers most.
fn status_label(status: StatusCode) -> SharedString {
    const COMMON: [(u16, &str); 8] = [
        (200, "200"),
        (201, "201"),
        (202, "202"),
        (204, "204"),
        (304, "304"),
        (401, "401"),
        (404, "404"),
        (429, "429"),
    ];
    match COMMON.iter().find(|(code, _)| *code == status.as_u16()) {
        Some((_, name)) => SharedString::const_str(name),
        None => SharedString::from(status.as_u16().to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_spell_the_method_and_the_code() {
        for m in [
            "GET", "POST", "PUT", "PATCH", "DELETE", "HEAD", "OPTIONS", "PROPFIND",
        ] {
            let Ok(method) = Method::from_bytes(m.as_bytes()) else {
                panic!("{m} is a method");
            };
            assert_eq!(&*method_label(&method), m);
        }
        for code in [
            200, 201, 202, 204, 304, 400, 401, 404, 413, 422, 429, 500, 503,
        ] {
            let Ok(status) = StatusCode::from_u16(code) else {
                panic!("{code} is a status");
            };
            assert_eq!(&*status_label(status), code.to_string());
        }
    }
}
