//! One error enum for the HTTP layer, and the one place errors become RFC 9457 problem+json responses.
//!
//! Handlers return `ApiError`; its `IntoResponse` attaches a [`ProblemDraft`] to the response, and the
//! [`render_problems`] middleware (which knows the request path) writes the body with `instance`. The same
//! middleware turns every other error response (axum's extractor rejections, unknown routes, 405, the body
//! limit's 413, a caught panic's 500) into a problem document, so no client ever sees text/plain errors.

use crate::store::StoreError;
use axum::body::Body;
use axum::extract::Request;
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use serde::Serialize;

pub const PROBLEM_JSON: &str = "application/problem+json";

/// RFC 9457 problem details; `line`, `column` and `field` locate a bad upload or request field.
#[derive(Clone, Debug, Serialize, serde::Deserialize, utoipa::ToSchema)]
pub struct Problem {
    /// A URI reference naming the kind of problem (`/problems/<kind>`).
    #[serde(rename = "type")]
    pub type_: String,
    pub title: String,
    pub status: u16,
    pub detail: String,
    /// The request path the problem occurred on.
    pub instance: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub column: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
}

/// A problem before its `instance` is known (carried as a response extension).
#[derive(Clone, Debug)]
pub struct ProblemDraft(pub Problem);

/// Everything a handler can fail with.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    #[error("missing or invalid API key: send `Authorization: Bearer <key>`")]
    Unauthorized,
    #[error("no {0} with this id")]
    NotFound(&'static str),
    #[error("{detail}")]
    BadRequest {
        detail: String,
        field: Option<String>,
    },
    #[error("the upload exceeds the limit of {limit_mb} MiB")]
    PayloadTooLarge { limit_mb: u64 },
    #[error(
        "unsupported content type {0:?}: send text/csv, application/json, application/octet-stream or multipart/form-data"
    )]
    UnsupportedMediaType(String),
    #[error("{detail}")]
    Unprocessable {
        detail: String,
        field: Option<String>,
        line: Option<u64>,
        column: Option<u64>,
    },
    #[error("this Idempotency-Key was used before with a different request")]
    IdempotencyKeyReused,
    #[error("{0}")]
    Conflict(String),
    #[error("the job queue is full; retry later")]
    QueueFull { retry_after_s: u32 },
    #[error("internal error")]
    Store(#[from] StoreError),
    #[error("internal error: {0}")]
    Internal(String),
}

impl ApiError {
    pub fn unprocessable(detail: impl Into<String>, field: Option<&str>) -> Self {
        Self::Unprocessable {
            detail: detail.into(),
            field: field.map(str::to_owned),
            line: None,
            column: None,
        }
    }

    fn status(&self) -> StatusCode {
        match self {
            Self::Unauthorized => StatusCode::UNAUTHORIZED,
            Self::NotFound(_) => StatusCode::NOT_FOUND,
            Self::BadRequest { .. } => StatusCode::BAD_REQUEST,
            Self::PayloadTooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
            Self::UnsupportedMediaType(_) => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            Self::Unprocessable { .. } | Self::IdempotencyKeyReused => {
                StatusCode::UNPROCESSABLE_ENTITY
            }
            Self::Conflict(_) => StatusCode::CONFLICT,
            Self::QueueFull { .. } => StatusCode::SERVICE_UNAVAILABLE,
            Self::Store(_) | Self::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    fn kind(&self) -> &'static str {
        match self {
            Self::Unauthorized => "unauthorized",
            Self::NotFound(_) => "not-found",
            Self::BadRequest { .. } => "bad-request",
            Self::PayloadTooLarge { .. } => "payload-too-large",
            Self::UnsupportedMediaType(_) => "unsupported-media-type",
            Self::Unprocessable { line: Some(_), .. } => "invalid-recording",
            Self::Unprocessable { .. } => "validation",
            Self::IdempotencyKeyReused => "idempotency-key-reused",
            Self::Conflict(_) => "conflict",
            Self::QueueFull { .. } => "queue-full",
            Self::Store(_) | Self::Internal(_) => "internal",
        }
    }
}

fn title(status: StatusCode) -> String {
    status.canonical_reason().unwrap_or("Error").to_owned()
}

fn draft(status: StatusCode, kind: &str, detail: String) -> Problem {
    Problem {
        type_: format!("/problems/{kind}"),
        title: title(status),
        status: status.as_u16(),
        detail,
        instance: String::new(),
        line: None,
        column: None,
        field: None,
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let status = self.status();
        match &self {
            Self::Store(e) => tracing::error!(error = %e, "store error"),
            Self::Internal(detail) => tracing::error!(error = %detail, "internal error"),
            _ => {}
        }
        let mut p = draft(status, self.kind(), self.to_string());
        match &self {
            Self::BadRequest { field, .. } => p.field = field.clone(),
            Self::Unprocessable {
                field,
                line,
                column,
                ..
            } => {
                p.field = field.clone();
                p.line = *line;
                p.column = *column;
            }
            _ => {}
        }
        let mut response = status.into_response();
        if let Self::Unauthorized = self {
            response
                .headers_mut()
                .insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
        }
        if let Self::QueueFull { retry_after_s } = self
            && let Ok(v) = HeaderValue::from_str(&retry_after_s.to_string())
        {
            response.headers_mut().insert(header::RETRY_AFTER, v);
        }
        response.extensions_mut().insert(ProblemDraft(p));
        response
    }
}

fn kind_for(status: StatusCode) -> &'static str {
    match status.as_u16() {
        400 => "bad-request",
        401 => "unauthorized",
        404 => "not-found",
        405 => "method-not-allowed",
        413 => "payload-too-large",
        415 => "unsupported-media-type",
        422 => "validation",
        500 => "internal",
        _ => "error",
    }
}

/// Writes every error response as problem+json with `instance` = the request path.
pub async fn render_problems(request: Request, next: Next) -> Response {
    let instance = request.uri().path().to_owned();
    let response = next.run(request).await;
    let status = response.status();
    let is_problem = response
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(PROBLEM_JSON.as_bytes()));
    if !(status.is_client_error() || status.is_server_error()) || is_problem {
        return response;
    }
    let (mut parts, body) = response.into_parts();
    let mut problem = match parts.extensions.remove::<ProblemDraft>() {
        Some(ProblemDraft(p)) => p,
        None => {
            // An axum rejection or a fallback: its plain-text body becomes the detail.
            let text = axum::body::to_bytes(body, 64 * 1024)
                .await
                .unwrap_or_default();
            let detail = String::from_utf8_lossy(&text).trim().to_owned();
            let detail = if detail.is_empty() {
                title(status)
            } else {
                detail
            };
            // axum reports JSON that does not match the schema as 422 and bad syntax as 400: keep them.
            draft(status, kind_for(status), detail)
        }
    };
    problem.instance = instance;
    let body = serde_json::to_vec(&problem).unwrap_or_default();
    parts
        .headers
        .insert(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON));
    parts.headers.remove(header::CONTENT_LENGTH);
    Response::from_parts(parts, Body::from(body))
}

/// tower-http catch-panic: log the panic, answer 500 (rendered as a problem by [`render_problems`]).
pub fn panic_response(panic: Box<dyn std::any::Any + Send + 'static>) -> Response {
    let msg = panic
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_owned());
    tracing::error!(panic = %msg, "handler panicked");
    ApiError::Internal("the request handler panicked".into()).into_response()
}

/// Short `map_err`s for handlers.
pub trait ResultExt<T> {
    /// A missing row is a 404 naming `what`.
    fn or_not_found(self, what: &'static str) -> Result<T, ApiError>;
}

impl<T> ResultExt<T> for Result<Option<T>, StoreError> {
    fn or_not_found(self, what: &'static str) -> Result<T, ApiError> {
        self?.ok_or(ApiError::NotFound(what))
    }
}
