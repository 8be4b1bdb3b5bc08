//! `POST /api/v1/assessments` parses the request with the same parser as `spinedose analyze` and queues a
//! job (202 + Location); a full queue is 503 with Retry-After. `GET` shows status, progress and, when done,
//! the report (the same object as `spinedose analyze` prints).

use super::auth::Tenant;
use super::error::{ApiError, Missing, Problem, ResultExt, job_problem};
use super::json_body::ApiJson;
use super::query::{ApiQuery, max_points, page_limit};
use super::{ApiContext, Page};
use crate::ids::{AssessmentId, RecordingId};
use crate::jobs::Status;
use crate::store::assessments::{AssessmentFilter, AssessmentRow, Enqueue};
use crate::store::recordings::Idempotency;
use crate::timestamp::Timestamp;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, HeaderName, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use spinedose_core::condition::GravityRemoval;
use spinedose_core::decimate::{SeriesPoints, decimate};
use spinedose_core::options::{AssessmentInput, OptionsInput};
use spinedose_core::spine::{SIGNALS, unit};
use spinedose_core::{ExposureInput, SubjectInput};
use utoipa::{IntoParams, ToSchema};

/// What to assess: a stored recording and, all optional with the CLI's defaults, the exposure, the subject
/// and the options (`spinedose analyze`'s flags in snake_case, with the same value spellings).
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewAssessment {
    pub recording_id: RecordingId,
    #[serde(default)]
    pub exposure: ExposureInput,
    #[serde(default)]
    pub subject: SubjectInput,
    #[serde(default)]
    pub options: OptionsInput,
    /// Deprecated: round 1's place for `options.gravity_removal` (still read; both given must agree).
    #[schema(deprecated)]
    pub gravity_removal: Option<GravityRemoval>,
}

impl NewAssessment {
    fn input(self) -> Result<(RecordingId, AssessmentInput), ApiError> {
        let mut options = self.options;
        match (self.gravity_removal, options.gravity_removal) {
            (Some(old), Some(new)) if old != new => {
                return Err(ApiError::InvalidBody {
                    field: Some("gravity_removal".into()),
                    detail: "gravity_removal and options.gravity_removal disagree; send options.gravity_removal alone".into(),
                });
            }
            (Some(old), None) => options.gravity_removal = Some(old),
            _ => {}
        }
        Ok((
            self.recording_id,
            AssessmentInput {
                exposure: self.exposure,
                subject: self.subject,
                options,
            },
        ))
    }
}

/// An assessment and, when done, its report.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct AssessmentView {
    pub id: AssessmentId,
    pub recording_id: RecordingId,
    pub status: Status,
    /// 0..1.
    pub progress: f64,
    pub attempts: i64,
    pub created_at: Timestamp,
    pub started_at: Option<Timestamp>,
    pub finished_at: Option<Timestamp>,
    /// The request with every default written out.
    pub request: AssessmentInput,
    /// The report when status is done (the same object `spinedose analyze` prints).
    #[schema(value_type = Option<spinedose_core::report::Report>)]
    pub report: Option<Box<serde_json::value::RawValue>>,
    /// Why the assessment failed.
    pub error: Option<Problem>,
}

fn view(row: AssessmentRow) -> Result<AssessmentView, ApiError> {
    let error = row
        .failure
        .as_ref()
        .map(|f| job_problem(f, location(&row.id)));
    Ok(AssessmentView {
        report: row
            .report
            .map(serde_json::value::RawValue::from_string)
            .transpose()
            .map_err(|e| ApiError::Internal(format!("stored report: {e}")))?,
        id: row.id,
        recording_id: row.recording_id,
        status: row.status,
        progress: row.progress,
        attempts: row.attempts,
        created_at: row.created_at,
        started_at: row.started_at,
        finished_at: row.finished_at,
        request: row.request,
        error,
    })
}

fn location(id: &AssessmentId) -> String {
    format!("/api/v1/assessments/{id}")
}

/// A path id that is not a UUID names no assessment.
fn assessment_id(id: &str) -> Result<AssessmentId, ApiError> {
    id.parse()
        .map_err(|_| ApiError::NotFound(Missing::Assessment))
}

/// The longest `Idempotency-Key`, characters.
const MAX_IDEMPOTENCY_KEY_CHARS: usize = 255;

/// The `Idempotency-Key` header: 1–255 visible ASCII characters, or a 400 saying so.
fn idempotency_key(headers: &HeaderMap) -> Result<Option<String>, ApiError> {
    let Some(value) = headers.get("idempotency-key") else {
        return Ok(None);
    };
    let refuse = || ApiError::BadRequest {
        detail: format!(
            "Idempotency-Key must be 1 to {MAX_IDEMPOTENCY_KEY_CHARS} visible ASCII characters"
        ),
    };
    let key = value.to_str().map_err(|_| refuse())?;
    if key.is_empty()
        || key.len() > MAX_IDEMPOTENCY_KEY_CHARS
        || !key.bytes().all(|b| b.is_ascii_graphic())
    {
        return Err(refuse());
    }
    Ok(Some(key.to_owned()))
}

/// Queue an assessment of a recording.
///
/// With `Idempotency-Key`, a retry with the same recording and request (defaults filled in) returns the
/// first assessment and queues nothing (`Idempotent-Replayed: true`); the same key with another request
/// is a 422 `idempotency_key_reused`.
#[utoipa::path(
    post, path = "/api/v1/assessments", tag = "assessments",
    request_body = NewAssessment,
    params(("Idempotency-Key" = Option<String>, Header, description = "Makes a retried submission return the first assessment (1–255 visible ASCII characters)")),
    responses(
        (status = 202, description = "Queued (or, for a replayed Idempotency-Key, the first assessment)", body = AssessmentView,
         headers(("Location" = String, description = "Path to poll"),
                 ("Idempotent-Replayed" = String, description = "`true` when an Idempotency-Key returned an earlier assessment"))),
        (status = 400, description = "The body is not JSON, or the Idempotency-Key is malformed", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is larger than 64 KiB", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such recording for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Not application/json", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A field is unknown, of the wrong type or out of range (`field` names it), or the Idempotency-Key was used with another request", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "Queue full (see Retry-After)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn create(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    headers: HeaderMap,
    ApiJson(body): ApiJson<NewAssessment>,
) -> Result<Response, ApiError> {
    let key = idempotency_key(&headers)?;
    let (recording_id, input) = body.input()?;
    let options = input.parse()?;
    let request = AssessmentInput::normalized(&options);
    let idempotency = match key {
        Some(key) => {
            let request_json = serde_json::to_string(&request)
                .map_err(|e| ApiError::Internal(format!("request not serialisable: {e}")))?;
            Some(Idempotency::for_assessment(
                key,
                &recording_id.to_string(),
                &request_json,
            ))
        }
        None => None,
    };
    let (id, replayed) = match ctx
        .store
        .enqueue_assessment(
            &tenant,
            &recording_id,
            &request,
            ctx.config.max_queued,
            idempotency.as_ref(),
        )
        .await?
    {
        Enqueue::Queued(id) => (id, false),
        Enqueue::Replayed(id) => (id, true),
        Enqueue::KeyReused => return Err(ApiError::IdempotencyKeyReused),
        Enqueue::NoSuchRecording => return Err(ApiError::NotFound(Missing::Recording)),
        Enqueue::QueueFull => return Err(ApiError::QueueFull { retry_after_s: 5 }),
    };
    if !replayed {
        ctx.jobs_notify.notify_one();
    }
    let row = ctx
        .store
        .assessment(&tenant, &id)
        .await
        .or_not_found(Missing::Assessment)?;
    let mut response = (StatusCode::ACCEPTED, Json(view(row)?)).into_response();
    if let Ok(loc) = HeaderValue::from_str(&location(&id)) {
        response.headers_mut().insert(header::LOCATION, loc);
    }
    if replayed {
        response.headers_mut().insert(
            HeaderName::from_static("idempotent-replayed"),
            HeaderValue::from_static("true"),
        );
    }
    Ok(response)
}

/// Status, progress and (when done) the report of an assessment.
#[utoipa::path(
    get, path = "/api/v1/assessments/{id}", tag = "assessments",
    params(("id" = String, Path, description = "Assessment id")),
    responses(
        (status = 200, description = "The assessment", body = AssessmentView),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such assessment for this tenant", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn get(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
) -> Result<Json<AssessmentView>, ApiError> {
    let row = ctx
        .store
        .assessment(&tenant, &assessment_id(&id)?)
        .await
        .or_not_found(Missing::Assessment)?;
    Ok(Json(view(row)?))
}

/// Filters and cursor of the assessment list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ListAssessmentsQuery {
    pub status: Option<Status>,
    pub recording_id: Option<RecordingId>,
    /// The recording's operator.
    #[param(max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub operator_id: Option<String>,
    /// The recording's vehicle.
    #[param(max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub vehicle_id: Option<String>,
    /// The previous page's `next_cursor`.
    pub cursor: Option<AssessmentId>,
    /// Page size, 1..=500 (default 50).
    #[param(minimum = 1, maximum = 500)]
    #[serde(default, deserialize_with = "page_limit")]
    pub limit: Option<u32>,
}

/// List assessments, newest first.
#[utoipa::path(
    get, path = "/api/v1/assessments", tag = "assessments",
    params(ListAssessmentsQuery),
    responses(
        (status = 200, description = "One page of assessments", body = Page<AssessmentView>),
        (status = 400, description = "A query parameter does not parse or is out of range", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A label filter is too long or holds control characters", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn list(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    ApiQuery(q): ApiQuery<ListAssessmentsQuery>,
) -> Result<Json<Page<AssessmentView>>, ApiError> {
    super::recordings::check_label("operator_id", q.operator_id.as_deref())?;
    super::recordings::check_label("vehicle_id", q.vehicle_id.as_deref())?;
    let filter = AssessmentFilter {
        status: q.status,
        recording_id: q.recording_id,
        operator_id: q.operator_id,
        vehicle_id: q.vehicle_id,
        before: q.cursor,
        limit: q.limit.unwrap_or(50),
    };
    let (rows, more) = ctx.store.list_assessments(&tenant, &filter).await?;
    let items = rows.into_iter().map(view).collect::<Result<Vec<_>, _>>()?;
    let next_cursor = if more {
        items.last().map(|a| a.id.to_string())
    } else {
        None
    };
    Ok(Json(Page { items, next_cursor }))
}

/// Points wanted from a series.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct SeriesQuery {
    /// Most points returned (min/max decimation), 2..=10000, default 2000.
    #[param(minimum = 2, maximum = 10000)]
    #[serde(default, deserialize_with = "max_points")]
    pub max_points: Option<u32>,
}

/// A model time series, min/max decimated.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct SeriesView {
    pub signal: String,
    /// Unit of `values`: m/s² for accelerations, N for forces.
    pub unit: String,
    #[serde(flatten)]
    pub points: SeriesPoints,
}

/// The stored signal of a done assessment, or the reason there is none.
pub async fn load_series(
    ctx: &ApiContext,
    tenant: &str,
    id: &str,
    signal: &str,
) -> Result<SeriesPoints, ApiError> {
    if !SIGNALS.contains(&signal) {
        return Err(ApiError::NotFound(Missing::SeriesSignal));
    }
    let id = assessment_id(id)?;
    let row = ctx
        .store
        .assessment(tenant, &id)
        .await
        .or_not_found(Missing::Assessment)?;
    if row.status != Status::Done {
        return Err(ApiError::AssessmentNotDone {
            status: row.status,
            what: "series",
        });
    }
    ctx.store
        .assessment_series(tenant, &id, signal)
        .await
        .or_not_found(Missing::SeriesSignal)
}

/// A model time series of a done assessment (`seat_z`, `pelvis_z`, `lower_torso_z`, `upper_torso_z`,
/// `head_neck_z`, `seat_force`, `l5s1_force`).
#[utoipa::path(
    get, path = "/api/v1/assessments/{id}/series/{signal}", tag = "assessments",
    params(("id" = String, Path), ("signal" = String, Path, description = "Signal name"), SeriesQuery),
    responses(
        (status = 200, description = "The decimated signal", body = SeriesView),
        (status = 400, description = "A query parameter does not parse", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such assessment or signal", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "Not done yet", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn series(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path((id, signal)): Path<(String, String)>,
    ApiQuery(q): ApiQuery<SeriesQuery>,
) -> Result<Json<SeriesView>, ApiError> {
    let points = load_series(&ctx, &tenant, &id, &signal).await?;
    let max_points = q.max_points.unwrap_or(2000) as usize;
    Ok(Json(SeriesView {
        unit: unit(&signal).into(),
        signal,
        points: decimate(&points, max_points),
    }))
}
