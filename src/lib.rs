//! spinedose: the service and CLI around `spinedose-core`.
//!
//! The async runtime only accepts, stores and serves; every computation (decoding an upload, assessing a
//! recording) runs on blocking threads.

/// `spinedose analyze FILE`: the whole pipeline on one file, the report on stdout.
pub mod analyze;
/// The clap command line: `serve | analyze | openapi | keys | tenants`.
pub mod cli;
/// Settings of `spinedose serve` (flags and `SPINEDOSE_*` environment variables).
pub mod config;
/// Correctable standards' constants: ISO 2631-5:2018's from a JSON file.
pub mod constants;
/// An operator's days and working life from the stored reports (never stale).
pub mod days;
/// The fleet figures of an operator (last 30 days, R at retirement) and the risk order.
pub mod fleet;
/// The HTTP layer: router, one file per resource, problem+json errors, auth, OpenAPI.
pub mod http;
/// Typed ids of stored rows (recordings, assessments).
pub mod ids;
/// The durable job queue (a job row per assessment, leases) and the bounded blocking worker pool.
pub mod jobs;
/// A node's stable identity (`serve --node-id`, or kept in the data directory): crash recovery.
pub mod node;
/// PDF reports of an assessment and of an operator's days (krilla, embedded fonts, vector plots).
pub mod pdf;
/// The one pipeline of the CLI and the service: decode a recording, assess it.
pub mod pipeline;
/// The SVG plots of an assessment, shared by the API and the PDF report.
pub mod plots;
/// An operator's record beside the days: undated recordings, assessments the profile no longer matches.
pub mod record;
/// Appendable recordings: opened, appended in numbered segments, closed (telematics gateways).
pub mod segments;
/// Streaming the model's full-rate time series as CSV (`analyze --series`).
pub mod series_csv;
/// Building the application (database, workers, listener) and running it until a shutdown signal.
pub mod startup;
/// Persistence: SQLite or PostgreSQL for state, an object store for samples; one trait, two backends.
pub mod store;
/// JSON logs with tracing-subscriber and the Prometheus recorder.
pub mod telemetry;
/// A tenant's effective limits (its own, else the defaults) and the copy each node keeps in memory.
pub mod tenant_limits;
/// `*_at` times: UTC milliseconds, RFC 3339 in JSON and SQLite, TIMESTAMPTZ in PostgreSQL.
pub mod timestamp;
/// Webhooks: the event types, Standard Webhooks signing, the target (SSRF) check, the delivery loop.
pub mod webhooks;
/// `spinedose what-if FILE`: the recording as measured and under a scenario, compared.
pub mod what_if_cli;
