//! One error enum for the HTTP layer, and the one place problem+json documents are built (RFC 9457).
//!
//! Handlers return `ApiError`; its `IntoResponse` attaches a [`ProblemDraft`] to the response, and the
//! [`render_problems`] middleware (which knows the request path) writes the body with `instance`. The same
//! middleware turns every other error response (axum's rejections, unknown routes, 405, the body limit's 413,
//! a caught panic's 500) into a problem document, so no client ever sees text/plain errors. A failed job's
//! [`JobFailure`] becomes its problem document here too ([`job_problem`]).

use crate::jobs::{FailureKind, JobFailure};
use crate::store::StoreError;
use axum::body::Body;
use axum::extract::Request;
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use spinedose_core::ExposureError;
use spinedose_core::ingest::{IngestError, IngestErrorKind};

pub const PROBLEM_JSON: &str = "application/problem+json";

/// The stable, machine-readable reason of a problem (`code`); clients match on it, people read `detail`.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, serde::Deserialize, utoipa::ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum ProblemCode {
    // The request
    /// No or an unknown/revoked API key.
    Unauthorized,
    /// No route at this path.
    NotFound,
    /// The route exists but not with this method.
    MethodNotAllowed,
    /// The request is malformed (e.g. a multipart body that does not parse).
    BadRequest,
    /// A query parameter is invalid (`field` names it).
    InvalidQuery,
    /// A query parameter the route does not take (`field` names it): a misspelt filter would otherwise be
    /// silently ignored.
    UnknownParameter,
    /// The JSON body is not valid JSON.
    MalformedBody,
    /// The JSON body does not match the schema: unknown field, wrong type or value (`field` names it).
    InvalidBody,
    /// An exposure or subject value is out of range (`field` names it).
    InvalidInput,
    /// The body is larger than the upload limit.
    PayloadTooLarge,
    /// The content type is not accepted here.
    UnsupportedMediaType,
    /// The `Content-Encoding` is not one the server decompresses (`gzip`, `zstd`, `identity`).
    UnsupportedEncoding,
    /// The body is not valid data of its `Content-Encoding` (corrupt or cut short); nothing was stored.
    InvalidEncoding,
    /// An `Idempotency-Key` was used before with a different request.
    IdempotencyKeyReused,
    /// The job queue is full (see `Retry-After`).
    QueueFull,
    /// A label (`operator_id`, `vehicle_id`, `measured_at`, `file_name`) is too long or holds control
    /// characters (`field` names it).
    InvalidLabel,
    /// The request head did not parse (a control character in a header value, a bad method or version).
    MalformedRequest,
    /// The request target is longer than the server reads.
    UriTooLong,
    /// The request headers are more or larger than the server reads.
    HeadersTooLarge,
    /// The request's body stalled (no byte within the body idle timeout) or the upload took longer than
    /// the upload timeout.
    RequestTimeout,
    /// The tenant has as many uploads in progress as it may (see `Retry-After`).
    TooManyUploads,
    /// The node has as many uploads in progress as it takes (see `Retry-After`).
    ServerBusy,
    /// The tenant sent more requests than its rate allows (see `Retry-After` and `RateLimit`).
    RateLimited,
    /// The tenant has as many assessments queued or running as it may (see `Retry-After`).
    TooManyQueuedJobs,
    /// The upload alone is larger than the tenant's stored-bytes quota (`quota_bytes`, `upload_bytes`).
    TenantQuotaExceeded,
    /// The upload would take the tenant past its stored-bytes quota (`quota_bytes`, `used_bytes`,
    /// `upload_bytes`); delete recordings or ask for a larger quota.
    TenantStorageFull,
    // Rows that do not exist for this tenant
    UnknownRecording,
    UnknownAssessment,
    UnknownSeriesSignal,
    UnknownPlot,
    UnknownOperator,
    UnknownWebhook,
    /// The plot needs a report section that is `null` for this recording.
    SectionUnavailable,
    // State
    /// Assessments refer to the recording, so it cannot be deleted.
    RecordingInUse,
    /// A cascading delete waits for the recording's queued or running assessments.
    RecordingBusy,
    /// The recording is open (appendable): close it before assessing it.
    RecordingOpen,
    /// The recording is complete or failed: it takes no more segments.
    RecordingNotOpen,
    /// This segment number is stored already with other bytes.
    SegmentConflict,
    /// The segment number is not the next one (`expected_seq` names it).
    SegmentOutOfOrder,
    /// A segment arrived while the recording was being closed; close again.
    CloseRaced,
    /// Series and plots exist once the assessment is done.
    AssessmentNotDone,
    /// The assessment (or one of its scenarios) is queued or running: delete it once it has finished, or
    /// erase it (`?erase=true`).
    AssessmentBusy,
    /// The tenant has an operator with this `external_id` already.
    OperatorExists,
    /// Recordings carry the operator's `external_id`; delete with `?cascade=true` to delete them too.
    OperatorHasRecordings,
    /// A day's activities add up to more than 24 h (`detail` names the date).
    #[serde(rename = "day_exceeds_24h")]
    DayExceeds24h,
    /// The operator lacks a field the computation needs, or a field is out of its range (`field` names it).
    InvalidOperator,
    /// A stored report no longer parses into a day's figures (`detail` names the assessment).
    InvalidDayFigures,
    /// A webhook's target is, or resolves to, a private, loopback, link-local or otherwise non-public
    /// address, refused unless the server runs with `--webhook-allow-private` (`field`: `url`).
    WebhookTargetForbidden,
    /// A webhook's target host does not resolve (`field`: `url`).
    WebhookTargetUnresolvable,
    /// A seat scenario needs the floor under the seat, and the recording has no such channel (`field`
    /// names the scenario's part that needs it, `detail` the channel).
    ScenarioNeedsFloor,
    /// A what-if scenario that cannot apply to this baseline (`field` names what is wrong).
    InvalidScenario,
    // A recording that does not decode (with `line`, `column`, `field` where the decoder could say)
    /// The upload ended before its end (the connection dropped).
    UploadInterrupted,
    Empty,
    TruncatedRow,
    NonNumericCell,
    NonFinite,
    BadTimestamp,
    DuplicateTimestamp,
    NonMonotonicTime,
    TimestampGap,
    TimestampJitter,
    SampleRateRequired,
    SampleRateMismatch,
    InvalidSampleRate,
    MissingColumns,
    UnknownUnits,
    /// The recording's JSON is malformed or of the wrong shape.
    InvalidJson,
    PartialSample,
    LineTooLong,
    UnknownFormat,
    /// A WAV file whose RIFF structure is broken or truncated, or whose encoding is not read.
    InvalidWav,
    /// Integer PCM WAV without `scale_ms2_per_unit`, or a scale list that does not fit its channels.
    InvalidScale,
    /// A WAV channel list (`channels`) that does not fit the file's channels.
    InvalidChannels,
    /// The request's `units` contradict the file's own (`line`, `column`, `field` say where the file names
    /// them); `units_override=true` reads the request's anyway.
    UnitsConflict,
    // A failed assessment
    /// The stored request no longer parses or validates.
    InvalidStoredRequest,
    /// The computation panicked (a defect; reported, not retried).
    ComputationPanicked,
    /// The job was started `max_attempts` times without finishing.
    AttemptsExhausted,
    /// The recording's stored samples fail their checksum or are missing (`detail` names the chunk).
    CorruptSamples,
    /// A database or the blob store does not answer (`/readyz`; retry later).
    NotReady,
    /// A write failed for lack of space (disk, file-size limit or quota full); nothing stored before was
    /// changed. Retry once space is freed.
    InsufficientStorage,
    /// Anything else on the server's side.
    Internal,
}

impl ProblemCode {
    /// The problem `type` (`/problems/<kind>`): the broad kind round 1 already sent, which `code` refines.
    fn kind(self) -> &'static str {
        use ProblemCode::*;
        match self {
            Unauthorized => "unauthorized",
            NotFound | UnknownRecording | UnknownAssessment | UnknownSeriesSignal | UnknownPlot
            | UnknownOperator | UnknownWebhook | SectionUnavailable => "not-found",
            MethodNotAllowed => "method-not-allowed",
            BadRequest | InvalidQuery | UnknownParameter | MalformedBody | UploadInterrupted
            | MalformedRequest | InvalidEncoding => "bad-request",
            UriTooLong => "uri-too-long",
            HeadersTooLarge => "headers-too-large",
            RequestTimeout => "request-timeout",
            TooManyUploads | RateLimited | TooManyQueuedJobs => "too-many-requests",
            ServerBusy => "server-busy",
            InvalidBody
            | InvalidLabel
            | InvalidInput
            | DayExceeds24h
            | InvalidOperator
            | InvalidDayFigures
            | WebhookTargetForbidden
            | WebhookTargetUnresolvable
            | ScenarioNeedsFloor
            | InvalidScenario => "validation",
            PayloadTooLarge | TenantQuotaExceeded => "payload-too-large",
            UnsupportedMediaType | UnsupportedEncoding => "unsupported-media-type",
            IdempotencyKeyReused => "idempotency-key-reused",
            QueueFull => "queue-full",
            RecordingInUse
            | RecordingBusy
            | RecordingOpen
            | RecordingNotOpen
            | SegmentConflict
            | SegmentOutOfOrder
            | CloseRaced
            | AssessmentNotDone
            | OperatorExists
            | AssessmentBusy
            | OperatorHasRecordings => "conflict",
            Empty | TruncatedRow | NonNumericCell | NonFinite | BadTimestamp
            | DuplicateTimestamp | NonMonotonicTime | TimestampGap | TimestampJitter
            | SampleRateRequired | SampleRateMismatch | InvalidSampleRate | MissingColumns
            | UnknownUnits | InvalidJson | PartialSample | LineTooLong | UnknownFormat
            | InvalidWav | InvalidScale | InvalidChannels | UnitsConflict => "invalid-recording",
            InvalidStoredRequest | CorruptSamples => "assessment-failed",
            NotReady => "not-ready",
            InsufficientStorage | TenantStorageFull => "insufficient-storage",
            AttemptsExhausted => "attempts-exhausted",
            ComputationPanicked | Internal => "internal",
        }
    }
}

impl From<IngestErrorKind> for ProblemCode {
    fn from(kind: IngestErrorKind) -> Self {
        match kind {
            IngestErrorKind::Empty => Self::Empty,
            IngestErrorKind::Io => Self::UploadInterrupted,
            IngestErrorKind::TruncatedRow => Self::TruncatedRow,
            IngestErrorKind::NotANumber => Self::NonNumericCell,
            IngestErrorKind::NonFinite => Self::NonFinite,
            IngestErrorKind::BadTimestamp => Self::BadTimestamp,
            IngestErrorKind::DuplicateTimestamp => Self::DuplicateTimestamp,
            IngestErrorKind::NonMonotonicTime => Self::NonMonotonicTime,
            IngestErrorKind::TimestampGap => Self::TimestampGap,
            IngestErrorKind::TimestampJitter => Self::TimestampJitter,
            IngestErrorKind::SampleRateRequired => Self::SampleRateRequired,
            IngestErrorKind::SampleRateMismatch => Self::SampleRateMismatch,
            IngestErrorKind::InvalidSampleRate => Self::InvalidSampleRate,
            IngestErrorKind::MissingColumns => Self::MissingColumns,
            IngestErrorKind::UnknownUnits => Self::UnknownUnits,
            IngestErrorKind::InvalidJson => Self::InvalidJson,
            IngestErrorKind::PartialSample => Self::PartialSample,
            IngestErrorKind::LineTooLong => Self::LineTooLong,
            IngestErrorKind::UnknownFormat => Self::UnknownFormat,
            IngestErrorKind::InvalidWav => Self::InvalidWav,
            IngestErrorKind::InvalidScale => Self::InvalidScale,
            IngestErrorKind::InvalidChannels => Self::InvalidChannels,
            IngestErrorKind::UnitsConflict => Self::UnitsConflict,
        }
    }
}

/// RFC 9457 problem details; `line`, `column` and `field` locate a bad upload or request field.
#[derive(Clone, Debug, Serialize, utoipa::ToSchema)]
pub struct Problem {
    /// A URI reference naming the broad kind of problem (`/problems/<kind>`); `code` is the precise reason.
    #[serde(rename = "type")]
    pub type_: String,
    pub title: String,
    pub status: u16,
    pub code: ProblemCode,
    pub detail: String,
    /// The request path the problem occurred on.
    pub instance: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub column: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// The segment of an appendable recording the problem is in (`line` is then the segment's own).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub segment: Option<u32>,
    /// With `segment_out_of_order`: the segment number the recording takes next.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expected_seq: Option<u32>,
    /// With `tenant_quota_exceeded` and `tenant_storage_full`: the tenant's stored-bytes quota.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quota_bytes: Option<u64>,
    /// With `tenant_storage_full`: the bytes the tenant stores now.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub used_bytes: Option<u64>,
    /// With `tenant_quota_exceeded` and `tenant_storage_full`: the bytes this upload would store (0 when
    /// refused before its body was read).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub upload_bytes: Option<u64>,
}

impl Problem {
    fn new(status: StatusCode, code: ProblemCode, detail: String) -> Self {
        Self {
            type_: format!("/problems/{}", code.kind()),
            title: status.canonical_reason().unwrap_or("Error").to_owned(),
            status: status.as_u16(),
            code,
            detail,
            instance: String::new(),
            line: None,
            column: None,
            field: None,
            segment: None,
            expected_seq: None,
            quota_bytes: None,
            used_bytes: None,
            upload_bytes: None,
        }
    }
}

/// A problem before its `instance` is known (carried as a response extension).
#[derive(Clone, Debug)]
pub struct ProblemDraft(pub Problem);

/// A row that does not exist (for this tenant).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Missing {
    Recording,
    Assessment,
    SeriesSignal,
    Plot,
    Operator,
    Webhook,
    /// A report section a plot needs is `null`.
    Section(&'static str),
    /// `/metrics` on a non-loopback address without `--metrics-token`.
    Metrics,
}

/// Everything a handler can fail with.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    #[error("missing or invalid API key: send `Authorization: Bearer <key>`")]
    Unauthorized,
    #[error("{}", missing_detail(*.0))]
    NotFound(Missing),
    #[error("{detail}")]
    BadRequest { detail: String },
    /// A query parameter that does not parse.
    #[error("{detail}")]
    InvalidQuery { field: String, detail: String },
    /// A query parameter the route does not take.
    #[error("unknown query parameter {name:?}; this route takes {}", taken_text(.takes))]
    UnknownParameter {
        name: String,
        /// The parameters it takes, comma-separated (empty: none).
        takes: String,
    },
    #[error("the request body is not valid JSON: {detail}")]
    InvalidJson { detail: String },
    /// A JSON body that does not match its schema; `field` is the path (`options.integrator`).
    #[error("{detail}")]
    InvalidBody {
        field: Option<String>,
        detail: String,
    },
    #[error("{0}")]
    InvalidInput(ExposureError),
    #[error("{0}")]
    InvalidRecording(IngestError),
    #[error("the {what} exceeds the limit of {}", size_text(*.limit_bytes))]
    PayloadTooLarge {
        what: &'static str,
        limit_bytes: u64,
    },
    /// A label that is too long or holds control characters.
    #[error("{detail}")]
    InvalidLabel { field: String, detail: String },
    #[error("{detail}")]
    RequestTimeout { detail: String },
    #[error(
        "this tenant has {limit} upload(s) in progress, the most it may have at once; retry when one ends"
    )]
    TooManyUploads { limit: u32 },
    #[error("the server has {limit} upload(s) in progress, the most it takes at once; retry later")]
    ServerBusy { limit: u32 },
    #[error(
        "this tenant may send {requests_per_minute} requests a minute to this node; retry in {retry_after_s} s"
    )]
    RateLimited {
        requests_per_minute: u64,
        retry_after_s: u64,
    },
    #[error(
        "this tenant has {queued} assessment(s) queued or running, and may have {limit}; retry when one has finished"
    )]
    TooManyQueuedJobs { limit: u64, queued: u64 },
    #[error(
        "this upload would store {upload_bytes} bytes, more than the tenant's whole quota of {quota_bytes} bytes"
    )]
    TenantQuotaExceeded { quota_bytes: u64, upload_bytes: u64 },
    #[error(
        "the tenant stores {used_bytes} of its {quota_bytes} bytes; this upload would store {upload_bytes} more. Nothing was stored: delete recordings, or ask for a larger quota"
    )]
    TenantStorageFull {
        quota_bytes: u64,
        used_bytes: u64,
        upload_bytes: u64,
    },
    #[error("the request target is longer than {limit_bytes} bytes")]
    UriTooLong { limit_bytes: usize },
    #[error("the request headers are larger than {limit_bytes} bytes")]
    HeadersTooLarge { limit_bytes: usize },
    #[error(
        "unsupported content type {0:?}: send text/csv, application/json, application/octet-stream, audio/wav or multipart/form-data"
    )]
    UnsupportedMediaType(String),
    #[error(
        "unsupported Content-Encoding {0:?}: send the body as it is (identity), or compressed with gzip or zstd (one coding)"
    )]
    UnsupportedEncoding(String),
    #[error("the body is not valid {coding} data ({detail}); nothing was stored")]
    InvalidEncoding {
        coding: &'static str,
        detail: String,
    },
    #[error("this Idempotency-Key was used before with a different request")]
    IdempotencyKeyReused,
    #[error(
        "{n} assessment(s) refer to this recording; delete with ?cascade=true to delete them too"
    )]
    RecordingInUse { n: i64 },
    #[error(
        "{n} assessment(s) of this recording are queued or running; delete it once they have finished"
    )]
    RecordingBusy { n: i64 },
    #[error(
        "the assessment or a scenario of it is queued or running; delete it once it has finished, or erase it (?erase=true)"
    )]
    AssessmentBusy,
    #[error("the assessment is {status}; {what} exist once it is done")]
    AssessmentNotDone {
        status: crate::jobs::Status,
        what: &'static str,
    },
    #[error("the tenant has an operator with external_id {external_id:?} already")]
    OperatorExists { external_id: String },
    #[error(
        "{n} recording(s) carry this operator's external_id; delete with ?cascade=true to delete them and their assessments too"
    )]
    OperatorHasRecordings { n: i64 },
    #[error("day {date}: {detail}")]
    DayExceeds24h { date: String, detail: String },
    /// An operator field missing or out of range for a computation (`field` is the operator's field).
    #[error("{detail}")]
    InvalidOperator { field: String, detail: String },
    #[error("{detail}")]
    InvalidDayFigures { detail: String },
    /// A webhook URL that is refused (`field`: `url`).
    #[error("url: {0}")]
    WebhookTarget(crate::webhooks::target::TargetError),
    #[error("{detail}")]
    ScenarioNeedsFloor { field: String, detail: String },
    #[error("{detail}")]
    InvalidScenario { field: String, detail: String },
    #[error("the job queue is full; retry later")]
    QueueFull { retry_after_s: u32 },
    #[error(
        "the recording is not complete: an open one can be assessed once closed (POST /api/v1/recordings/{{id}}/close), a failed one not at all"
    )]
    RecordingOpen,
    #[error("{0}")]
    Segment(crate::segments::SegmentError),
    #[error("{}", store_detail(.0))]
    Store(#[from] StoreError),
    #[error("internal error: {0}")]
    Internal(String),
}

fn taken_text(takes: &str) -> &str {
    if takes.is_empty() { "none" } else { takes }
}

fn store_detail(e: &StoreError) -> &'static str {
    if e.is_storage_full() {
        "the server has no room to store this (disk, file-size limit or quota full); nothing stored before was changed"
    } else {
        "internal error"
    }
}

impl From<crate::days::DaysError> for ApiError {
    fn from(e: crate::days::DaysError) -> Self {
        use crate::days::DaysError;
        match e {
            DaysError::Store(e) => Self::Store(e),
            DaysError::DayExceeds24h { date, detail } => Self::DayExceeds24h {
                date: date.to_string(),
                detail,
            },
            DaysError::InvalidFigures { detail } => Self::InvalidDayFigures { detail },
            DaysError::InvalidOperator { field, detail } => Self::InvalidOperator { field, detail },
        }
    }
}

/// A byte count as people read limits: `64 KiB`, `512 MiB`, `100 bytes`.
fn size_text(bytes: u64) -> String {
    const KIB: u64 = 1024;
    const MIB: u64 = 1024 * 1024;
    if bytes >= MIB && bytes.is_multiple_of(MIB) {
        format!("{} MiB", bytes / MIB)
    } else if bytes >= KIB && bytes.is_multiple_of(KIB) {
        format!("{} KiB", bytes / KIB)
    } else {
        format!("{bytes} bytes")
    }
}

fn missing_detail(m: Missing) -> String {
    match m {
        Missing::Recording => "no recording with this id".into(),
        Missing::Assessment => "no assessment with this id".into(),
        Missing::SeriesSignal => "no series signal of this name".into(),
        Missing::Plot => "no plot of this name".into(),
        Missing::Operator => "no operator with this id".into(),
        Missing::Webhook => "no webhook with this id".into(),
        Missing::Section(s) => format!("the report's {s} section is null for this recording"),
        Missing::Metrics => {
            "metrics are not exposed on a non-loopback address without --metrics-token".into()
        }
    }
}

impl ApiError {
    fn status(&self) -> StatusCode {
        match self {
            Self::Unauthorized => StatusCode::UNAUTHORIZED,
            Self::NotFound(_) => StatusCode::NOT_FOUND,
            Self::BadRequest { .. }
            | Self::InvalidQuery { .. }
            | Self::UnknownParameter { .. }
            | Self::InvalidJson { .. }
            | Self::InvalidEncoding { .. } => StatusCode::BAD_REQUEST,
            Self::InvalidRecording(e) if e.kind == IngestErrorKind::Io => StatusCode::BAD_REQUEST,
            Self::InvalidBody { .. }
            | Self::InvalidLabel { .. }
            | Self::InvalidInput(_)
            | Self::InvalidRecording(_)
            | Self::IdempotencyKeyReused
            | Self::DayExceeds24h { .. }
            | Self::InvalidOperator { .. }
            | Self::InvalidDayFigures { .. }
            | Self::ScenarioNeedsFloor { .. }
            | Self::InvalidScenario { .. }
            | Self::WebhookTarget(_) => StatusCode::UNPROCESSABLE_ENTITY,
            Self::PayloadTooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
            Self::RequestTimeout { .. } => StatusCode::REQUEST_TIMEOUT,
            Self::TooManyUploads { .. } => StatusCode::TOO_MANY_REQUESTS,
            Self::ServerBusy { .. } => StatusCode::SERVICE_UNAVAILABLE,
            Self::RateLimited { .. } | Self::TooManyQueuedJobs { .. } => {
                StatusCode::TOO_MANY_REQUESTS
            }
            Self::TenantQuotaExceeded { .. } => StatusCode::PAYLOAD_TOO_LARGE,
            Self::TenantStorageFull { .. } => StatusCode::INSUFFICIENT_STORAGE,
            Self::UriTooLong { .. } => StatusCode::URI_TOO_LONG,
            Self::HeadersTooLarge { .. } => StatusCode::REQUEST_HEADER_FIELDS_TOO_LARGE,
            Self::UnsupportedMediaType(_) | Self::UnsupportedEncoding(_) => {
                StatusCode::UNSUPPORTED_MEDIA_TYPE
            }
            Self::Segment(e) => segment_status(e),
            Self::RecordingInUse { .. }
            | Self::RecordingBusy { .. }
            | Self::RecordingOpen
            | Self::AssessmentNotDone { .. }
            | Self::AssessmentBusy
            | Self::OperatorExists { .. }
            | Self::OperatorHasRecordings { .. } => StatusCode::CONFLICT,
            Self::QueueFull { .. } => StatusCode::SERVICE_UNAVAILABLE,
            Self::Store(e) if e.is_storage_full() => StatusCode::INSUFFICIENT_STORAGE,
            Self::Store(_) | Self::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    fn code(&self) -> ProblemCode {
        match self {
            Self::Unauthorized => ProblemCode::Unauthorized,
            Self::NotFound(m) => match m {
                Missing::Recording => ProblemCode::UnknownRecording,
                Missing::Assessment => ProblemCode::UnknownAssessment,
                Missing::SeriesSignal => ProblemCode::UnknownSeriesSignal,
                Missing::Plot => ProblemCode::UnknownPlot,
                Missing::Operator => ProblemCode::UnknownOperator,
                Missing::Webhook => ProblemCode::UnknownWebhook,
                Missing::Section(_) => ProblemCode::SectionUnavailable,
                Missing::Metrics => ProblemCode::NotFound,
            },
            Self::BadRequest { .. } => ProblemCode::BadRequest,
            Self::InvalidQuery { .. } => ProblemCode::InvalidQuery,
            Self::UnknownParameter { .. } => ProblemCode::UnknownParameter,
            Self::InvalidJson { .. } => ProblemCode::MalformedBody,
            Self::InvalidBody { .. } => ProblemCode::InvalidBody,
            Self::InvalidLabel { .. } => ProblemCode::InvalidLabel,
            Self::RequestTimeout { .. } => ProblemCode::RequestTimeout,
            Self::TooManyUploads { .. } => ProblemCode::TooManyUploads,
            Self::ServerBusy { .. } => ProblemCode::ServerBusy,
            Self::RateLimited { .. } => ProblemCode::RateLimited,
            Self::TooManyQueuedJobs { .. } => ProblemCode::TooManyQueuedJobs,
            Self::TenantQuotaExceeded { .. } => ProblemCode::TenantQuotaExceeded,
            Self::TenantStorageFull { .. } => ProblemCode::TenantStorageFull,
            Self::UriTooLong { .. } => ProblemCode::UriTooLong,
            Self::HeadersTooLarge { .. } => ProblemCode::HeadersTooLarge,
            Self::InvalidInput(_) => ProblemCode::InvalidInput,
            Self::InvalidRecording(e) => e.kind.into(),
            Self::PayloadTooLarge { .. } => ProblemCode::PayloadTooLarge,
            Self::UnsupportedMediaType(_) => ProblemCode::UnsupportedMediaType,
            Self::UnsupportedEncoding(_) => ProblemCode::UnsupportedEncoding,
            Self::InvalidEncoding { .. } => ProblemCode::InvalidEncoding,
            Self::IdempotencyKeyReused => ProblemCode::IdempotencyKeyReused,
            Self::RecordingInUse { .. } => ProblemCode::RecordingInUse,
            Self::RecordingBusy { .. } => ProblemCode::RecordingBusy,
            Self::RecordingOpen => ProblemCode::RecordingOpen,
            Self::Segment(e) => segment_code(e),
            Self::AssessmentNotDone { .. } => ProblemCode::AssessmentNotDone,
            Self::AssessmentBusy => ProblemCode::AssessmentBusy,
            Self::QueueFull { .. } => ProblemCode::QueueFull,
            Self::OperatorExists { .. } => ProblemCode::OperatorExists,
            Self::OperatorHasRecordings { .. } => ProblemCode::OperatorHasRecordings,
            Self::DayExceeds24h { .. } => ProblemCode::DayExceeds24h,
            Self::InvalidOperator { .. } => ProblemCode::InvalidOperator,
            Self::InvalidDayFigures { .. } => ProblemCode::InvalidDayFigures,
            Self::ScenarioNeedsFloor { .. } => ProblemCode::ScenarioNeedsFloor,
            Self::InvalidScenario { .. } => ProblemCode::InvalidScenario,
            Self::WebhookTarget(e) => {
                use crate::webhooks::target::TargetError;
                match e {
                    TargetError::Invalid(_) => ProblemCode::InvalidBody,
                    TargetError::Forbidden { .. } => ProblemCode::WebhookTargetForbidden,
                    TargetError::Unresolvable { .. } => ProblemCode::WebhookTargetUnresolvable,
                }
            }
            Self::Store(e) if e.is_storage_full() => ProblemCode::InsufficientStorage,
            Self::Store(_) | Self::Internal(_) => ProblemCode::Internal,
        }
    }

    fn problem(&self) -> Problem {
        let mut p = Problem::new(self.status(), self.code(), self.to_string());
        match self {
            Self::InvalidQuery { field, .. } => p.field = Some(field.clone()),
            Self::UnknownParameter { name, .. } => p.field = Some(name.clone()),
            Self::InvalidBody { field, .. } => p.field = field.clone(),
            Self::InvalidLabel { field, .. } => p.field = Some(field.clone()),
            Self::InvalidOperator { field, .. } => p.field = Some(field.clone()),
            Self::ScenarioNeedsFloor { field, .. } | Self::InvalidScenario { field, .. } => {
                p.field = Some(field.clone())
            }
            Self::TenantQuotaExceeded {
                quota_bytes,
                upload_bytes,
            } => {
                p.quota_bytes = Some(*quota_bytes);
                p.upload_bytes = Some(*upload_bytes);
            }
            Self::TenantStorageFull {
                quota_bytes,
                used_bytes,
                upload_bytes,
            } => {
                p.quota_bytes = Some(*quota_bytes);
                p.used_bytes = Some(*used_bytes);
                p.upload_bytes = Some(*upload_bytes);
            }
            Self::WebhookTarget(_) => p.field = Some("url".into()),
            Self::InvalidInput(e) => p.field = Some(request_path(e.field)),
            Self::InvalidRecording(e) => {
                p.detail = e.to_string();
                p.line = e.line;
                p.column = e.column;
                p.field = e.field.clone();
            }
            Self::Segment(crate::segments::SegmentError::Invalid { seq, error }) => {
                p.line = error.line;
                p.column = error.column;
                p.field = error.field.clone();
                p.segment = Some(*seq);
            }
            Self::Segment(crate::segments::SegmentError::Conflict { seq, .. }) => {
                p.segment = Some(*seq);
            }
            Self::Segment(crate::segments::SegmentError::OutOfOrder { expected, got }) => {
                p.segment = Some(*got);
                p.expected_seq = Some(*expected);
            }
            _ => {}
        }
        p
    }
}

fn segment_status(e: &crate::segments::SegmentError) -> StatusCode {
    use crate::segments::SegmentError as E;
    match e {
        E::NotFound => StatusCode::NOT_FOUND,
        E::Invalid { error, .. } if error.kind == IngestErrorKind::Io => {
            StatusCode::INTERNAL_SERVER_ERROR
        }
        E::Invalid { .. } => StatusCode::UNPROCESSABLE_ENTITY,
        E::Conflict { .. } | E::OutOfOrder { .. } | E::NotOpen { .. } | E::ClosingRaced => {
            StatusCode::CONFLICT
        }
        E::TooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
        E::Store(e) if e.is_storage_full() => StatusCode::INSUFFICIENT_STORAGE,
        E::Store(_) | E::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
    }
}

fn segment_code(e: &crate::segments::SegmentError) -> ProblemCode {
    use crate::segments::SegmentError as E;
    match e {
        E::NotFound => ProblemCode::UnknownRecording,
        E::Invalid { error, .. } if error.kind == IngestErrorKind::Io => ProblemCode::Internal,
        E::Invalid { error, .. } => error.kind.into(),
        E::Conflict { .. } => ProblemCode::SegmentConflict,
        E::OutOfOrder { .. } => ProblemCode::SegmentOutOfOrder,
        E::NotOpen { .. } => ProblemCode::RecordingNotOpen,
        E::ClosingRaced => ProblemCode::CloseRaced,
        E::TooLarge { .. } => ProblemCode::PayloadTooLarge,
        E::Store(e) if e.is_storage_full() => ProblemCode::InsufficientStorage,
        E::Store(_) | E::Internal(_) => ProblemCode::Internal,
    }
}

/// The body path of an exposure or subject field (`body_mass_kg` → `subject.body_mass_kg`).
/// Where an exposure or subject field sits in the assessment body.
pub(crate) fn request_path(field: &str) -> String {
    match field {
        "age_years" | "body_mass_kg" | "sex" => format!("subject.{field}"),
        _ => format!("exposure.{field}"),
    }
}

impl From<IngestError> for ApiError {
    fn from(e: IngestError) -> Self {
        Self::InvalidRecording(e)
    }
}

impl From<ExposureError> for ApiError {
    fn from(e: ExposureError) -> Self {
        Self::InvalidInput(e)
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let status = self.status();
        match &self {
            Self::Store(e) if e.is_storage_full() => {
                tracing::error!(error = %e, "storage full: write refused with 507")
            }
            Self::Store(e) => tracing::error!(error = %e, "store error"),
            Self::Segment(e) if segment_status(e).is_server_error() => {
                tracing::error!(error = %e, "appendable recording: server error")
            }
            Self::Internal(detail) => tracing::error!(error = %detail, "internal error"),
            _ => {}
        }
        let problem = self.problem();
        let mut response = status.into_response();
        if let Self::Unauthorized = self {
            response
                .headers_mut()
                .insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
        }
        let retry_after_s = match self {
            Self::QueueFull { retry_after_s } => Some(u64::from(retry_after_s)),
            Self::TooManyUploads { .. } | Self::ServerBusy { .. } => {
                Some(u64::from(UPLOAD_RETRY_AFTER_S))
            }
            Self::RateLimited { retry_after_s, .. } => Some(retry_after_s.max(1)),
            Self::TooManyQueuedJobs { .. } => Some(super::tenant_limits::QUEUED_RETRY_AFTER_S),
            _ => None,
        };
        if let Some(s) = retry_after_s
            && let Ok(v) = HeaderValue::from_str(&s.to_string())
        {
            response.headers_mut().insert(header::RETRY_AFTER, v);
        }
        if let Self::UnsupportedEncoding(_) = self {
            // RFC 9110 §15.5.16: a 415 for a content coding says which codings are accepted.
            response.headers_mut().insert(
                header::ACCEPT_ENCODING,
                HeaderValue::from_static(super::content_encoding::ACCEPTED),
            );
        }
        if let Self::RequestTimeout { .. } = self {
            // The client may still be sending the body: the connection is not reused.
            response
                .headers_mut()
                .insert(header::CONNECTION, HeaderValue::from_static("close"));
        }
        response.extensions_mut().insert(ProblemDraft(problem));
        response
    }
}

/// What a refused upload's `Retry-After` says: uploads end within seconds to minutes.
const UPLOAD_RETRY_AFTER_S: u32 = 5;

/// The problem document (JSON) of an error hyper answers by itself before the router (see
/// [`super::raw_errors`]); its `instance` is empty, for the request's target never parsed.
pub fn raw_problem(status: StatusCode) -> Vec<u8> {
    let (code, detail) = match status.as_u16() {
        414 => (
            ProblemCode::UriTooLong,
            "the request target is longer than the server reads (64 KiB)",
        ),
        431 => (
            ProblemCode::HeadersTooLarge,
            "the request has more headers (at most 100) or a larger head than the server reads",
        ),
        _ => (
            ProblemCode::MalformedRequest,
            "the request head does not parse: a header value holds a control character, or the method, \
             target or version is malformed",
        ),
    };
    serde_json::to_vec(&Problem::new(status, code, detail.to_owned())).unwrap_or_default()
}

/// The problem document of a failed job, as its assessment's `error`.
pub fn job_problem(failure: &JobFailure, instance: String) -> Problem {
    let (status, code) = match failure.kind {
        FailureKind::InvalidStoredRequest => (
            StatusCode::UNPROCESSABLE_ENTITY,
            ProblemCode::InvalidStoredRequest,
        ),
        FailureKind::ComputationPanicked => (
            StatusCode::INTERNAL_SERVER_ERROR,
            ProblemCode::ComputationPanicked,
        ),
        FailureKind::AttemptsExhausted => (
            StatusCode::INTERNAL_SERVER_ERROR,
            ProblemCode::AttemptsExhausted,
        ),
        FailureKind::Internal => (StatusCode::INTERNAL_SERVER_ERROR, ProblemCode::Internal),
        FailureKind::CorruptSamples => (
            StatusCode::INTERNAL_SERVER_ERROR,
            ProblemCode::CorruptSamples,
        ),
    };
    Problem {
        instance,
        ..Problem::new(status, code, failure.detail.clone())
    }
}

/// The code of an error response that no handler described (axum rejections, fallbacks, layers).
fn code_for(status: StatusCode) -> ProblemCode {
    match status.as_u16() {
        400 => ProblemCode::BadRequest,
        401 => ProblemCode::Unauthorized,
        404 => ProblemCode::NotFound,
        405 => ProblemCode::MethodNotAllowed,
        408 => ProblemCode::RequestTimeout,
        413 => ProblemCode::PayloadTooLarge,
        414 => ProblemCode::UriTooLong,
        431 => ProblemCode::HeadersTooLarge,
        415 => ProblemCode::UnsupportedMediaType,
        422 => ProblemCode::InvalidBody,
        507 => ProblemCode::InsufficientStorage,
        _ => ProblemCode::Internal,
    }
}

/// Writes every error response as problem+json with `instance` = the request path.
/// Marks an error status whose body is the route's own documented one (`/readyz`'s 503 names the component
/// that is down), which [`render_problems`] leaves as it is.
#[derive(Clone, Copy, Debug)]
pub struct DocumentedBody;

pub async fn render_problems(request: Request, next: Next) -> Response {
    let instance = request.uri().path().to_owned();
    let response = next.run(request).await;
    let status = response.status();
    let is_problem = response
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(PROBLEM_JSON.as_bytes()));
    let documented = response.extensions().get::<DocumentedBody>().is_some();
    if !(status.is_client_error() || status.is_server_error()) || is_problem || documented {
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
                status.canonical_reason().unwrap_or("Error").to_owned()
            } else {
                detail
            };
            Problem::new(status, code_for(status), detail)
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
    /// A missing row is a 404 naming what is missing.
    fn or_not_found(self, what: Missing) -> Result<T, ApiError>;
}

impl<T> ResultExt<T> for Result<Option<T>, StoreError> {
    fn or_not_found(self, what: Missing) -> Result<T, ApiError> {
        self?.ok_or(ApiError::NotFound(what))
    }
}

impl From<crate::segments::SegmentError> for ApiError {
    fn from(e: crate::segments::SegmentError) -> Self {
        use crate::segments::SegmentError as E;
        match e {
            E::NotFound => Self::NotFound(Missing::Recording),
            E::Store(e) => Self::Store(e),
            E::Internal(detail) => Self::Internal(detail),
            E::TooLarge { limit_bytes } => Self::PayloadTooLarge {
                what: "recording's segments together",
                limit_bytes,
            },
            other => Self::Segment(other),
        }
    }
}
