//! The HTTP layer. Handlers take `State<ApiContext>` and a [`auth::Tenant`], return `Result<_, ApiError>`,
//! and are registered with utoipa-axum so the OpenAPI document is generated from the same code.

/// Assessments: submit (a queued job), get with progress and report, list, series.
pub mod assessments;
/// `GET /api/v1/audit` and the middleware that writes the audit trail.
pub mod audit;
/// Bearer API key authentication and the request's tenant.
pub mod auth;
/// `Content-Encoding: gzip | zstd` of an upload, decompressed as a stream under the upload limit.
pub mod content_encoding;
/// `Accept: text/csv` negotiation and RFC 4180 cells.
pub mod csv_body;
/// `ApiError` and the single place errors become problem+json.
pub mod error;
/// What the request trace logs of a failed response (503 load shedding at most once a second).
pub mod failure_log;
/// Security headers (CSP, nosniff, framing, referrer) on every response.
pub mod headers;
/// `ApiJson<T>`: JSON bodies whose refusals are problems naming the field.
pub mod json_body;
/// The OpenAPI document, the router built from annotated handlers, Swagger UI.
pub mod openapi;
/// SVG plots of an operator: daily A(8)/VDV bars, working-life R.
pub mod operator_plots;
/// Operators (CRUD), an operator's days and working life.
pub mod operators;
/// `/healthz`, `/readyz`, `/metrics`, and the HTTP latency middleware.
pub mod ops;
/// SVG plots of an assessment (plotters).
pub mod plots;
/// `ApiQuery<T>`: query strings whose refusals are problems naming the parameter; bounded page sizes.
pub mod query;
/// Unknown query parameters refused on every API route (the OpenAPI document says what each takes).
pub mod query_params;
/// A tenant's request rate: a token bucket per tenant on each node, 429 with `Retry-After` and `RateLimit`.
pub mod rate_limit;
/// hyper's own error responses (400, 414, 431 before the router) rewritten as problem documents.
pub mod raw_errors;
/// Recordings: upload (streamed into chunked storage), get, list, delete.
pub mod recordings;
/// Documents: the PDF report of an assessment.
pub mod reports;
/// Target length, header size and body idle timeout of every request.
pub mod request_limits;
/// Appendable recordings: segments in order, the close.
pub mod segments;
/// The accept loop: hyper with a header-read timeout and graceful shutdown.
pub mod server;
/// The dashboard's files, embedded in the binary.
pub mod static_files;
/// A tenant's queued-jobs and stored-bytes limits (counted in the database), and the limits' refresh.
pub mod tenant_limits;
/// The upload bridge: body chunks into the decoder on a blocking thread, hashed, bounded.
pub mod upload;
/// Uploads in progress at once, per tenant (429 beyond) and per node (503 beyond).
pub mod upload_slots;
/// Webhooks: create (secret shown once), list, get, delete, and each webhook's delivery log.
pub mod webhooks;
/// `POST /api/v1/assessments/{id}/what-if`: a scenario of a done assessment, compared with it.
pub mod what_if;

use crate::config::ServeConfig;
use crate::store::Store;
use metrics_exporter_prometheus::PrometheusHandle;
use std::sync::Arc;
use tokio::sync::Notify;

/// What every handler can reach: one `Arc` around [`ApiShared`]. The router clones the context several
/// times a request (each middleware with state, the handler's extractor); behind one `Arc` a clone is one
/// atomic increment, where the fields' own ten `Arc`s cost ten, their counters bouncing between the cores
/// under load (4 % of a cached `GET`'s profile).
#[derive(Clone)]
pub struct ApiContext(Arc<ApiShared>);

impl ApiContext {
    pub fn new(shared: ApiShared) -> Self {
        Self(Arc::new(shared))
    }
}

impl std::ops::Deref for ApiContext {
    type Target = ApiShared;
    fn deref(&self) -> &ApiShared {
        &self.0
    }
}

/// The fields of [`ApiContext`].
pub struct ApiShared {
    pub store: Store,
    pub config: Arc<ServeConfig>,
    /// Wakes an idle worker when an assessment is queued.
    pub jobs_notify: Arc<Notify>,
    pub metrics: PrometheusHandle,
    /// ISO 2631-5:2018's constants the workers use (the plots draw its probability levels).
    pub constants_2018: Arc<spinedose_core::iso2631_5_2018::Constants2018>,
    /// Uploads in progress, bounded per tenant and per node.
    pub uploads: Arc<upload_slots::UploadSlots>,
    /// Every tenant's limits, as this node last read them.
    pub tenant_limits: Arc<crate::tenant_limits::LiveLimits>,
    /// This node's request-rate buckets, one per tenant.
    pub rate_limiter: Arc<rate_limit::RateLimiter>,
}

/// Cursor pagination envelope.
#[derive(serde::Serialize, utoipa::ToSchema)]
pub struct Page<T> {
    pub items: Vec<T>,
    /// Pass as `cursor` to get the next page; absent on the last page.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub next_cursor: Option<String>,
}
