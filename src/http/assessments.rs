//! `POST /api/v1/assessments` parses the request with the same parser as `spinedose analyze` and queues a
//! job (202 + Location); a full queue is 503 with Retry-After. `GET` shows status, progress and, when done,
//! the report (the same object as `spinedose analyze` prints).

use super::auth::Tenant;
use super::error::{ApiError, Missing, Problem, ResultExt, job_problem, request_path};
use super::json_body::ApiJson;
use super::query::{ApiQuery, max_points, page_limit};
use super::{ApiContext, Page};
use crate::days::day_of;
use crate::ids::{AssessmentId, RecordingId};
use crate::jobs::Status;
use crate::store::assessments::{
    AssessmentDeleted, AssessmentFilter, AssessmentKind, AssessmentRow, Enqueue,
};
use crate::store::recordings::Idempotency;
use crate::timestamp::Timestamp;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, HeaderName, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use chrono::Datelike;
use serde::{Deserialize, Serialize};
use spinedose_core::condition::GravityRemoval;
use spinedose_core::decimate::{SeriesPoints, decimate};
use spinedose_core::options::{AssessmentInput, OptionsInput};
use spinedose_core::report::Report;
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
                what_if: None,
                source: None,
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
    /// The request with every default written out; `source` says where each subject and exposure
    /// figure came from (the request, the recording's operator or the default).
    pub request: AssessmentInput,
    /// `measured`, or `scenario` for a what-if: only measured assessments count in an operator's days,
    /// working life, fleet figures, PDFs and day webhooks.
    pub kind: AssessmentKind,
    /// The assessment a what-if varies (`POST /api/v1/assessments/{id}/what-if`); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub baseline_assessment_id: Option<AssessmentId>,
    /// For a measured assessment: the next done measured assessment of the same recording, which
    /// replaced it in the operator's record (null while this one is the current one, and for scenarios).
    pub superseded_by: Option<AssessmentId>,
    /// The report when status is done (the same object `spinedose analyze` prints).
    #[schema(value_type = Option<spinedose_core::report::Report>)]
    pub report: Option<Box<serde_json::value::RawValue>>,
    /// Why the assessment failed.
    pub error: Option<Problem>,
}

pub(super) fn view(row: AssessmentRow) -> Result<AssessmentView, ApiError> {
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
        kind: row.kind,
        baseline_assessment_id: row.baseline_assessment_id,
        superseded_by: row.superseded_by,
        request: row.request,
        error,
    })
}

/// An assessment in a list: what it is, whose, and its headline figures (the report with
/// `?include=report`).
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct AssessmentSummary {
    pub id: AssessmentId,
    pub kind: AssessmentKind,
    pub status: Status,
    pub recording_id: RecordingId,
    /// A scenario's baseline (null for a measured assessment).
    pub baseline_assessment_id: Option<AssessmentId>,
    pub superseded_by: Option<AssessmentId>,
    pub created_at: Timestamp,
    pub finished_at: Option<Timestamp>,
    /// The recording's labels.
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    pub measured_at: Option<String>,
    /// `exposure.activity`, if the request named one.
    pub activity: Option<String>,
    /// A(8), the highest axis, m/s^2 (null until done, or without an ISO 2631-1 section).
    pub a8_ms2: Option<f64>,
    /// Daily VDV, the highest axis, m/s^1.75.
    pub vdv_ms175: Option<f64>,
    /// ISO 2631-5:2004 S_ed, MPa.
    pub s_ed_mpa: Option<f64>,
    /// ISO 2631-5:2004 R at the end of the exposure years.
    pub r: Option<f64>,
    /// The report (with `?include=report`, once done).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<spinedose_core::report::Report>)]
    pub report: Option<Box<serde_json::value::RawValue>>,
}

/// The stored report of a row, parsed (a list's figures and CSV cells).
fn parsed_report(row: &AssessmentRow) -> Result<Option<Report>, ApiError> {
    row.report
        .as_deref()
        .map(serde_json::from_str)
        .transpose()
        .map_err(|e| ApiError::Internal(format!("stored report of {}: {e}", row.id)))
}

fn summary(row: AssessmentRow, include_report: bool) -> Result<AssessmentSummary, ApiError> {
    let report = parsed_report(&row)?;
    let iso1 = report.as_ref().and_then(|r| r.iso2631_1.as_ref());
    let iso5 = report.as_ref().and_then(|r| r.iso2631_5.as_ref());
    Ok(AssessmentSummary {
        a8_ms2: iso1.map(|s| s.a8_ms2),
        vdv_ms175: iso1.map(|s| s.vdv_daily_ms175),
        s_ed_mpa: iso5.map(|s| s.s_ed_mpa),
        r: iso5.map(|s| s.r),
        activity: row.request.exposure.activity.clone(),
        report: match (include_report, row.report) {
            (true, Some(text)) => Some(
                serde_json::value::RawValue::from_string(text)
                    .map_err(|e| ApiError::Internal(format!("stored report: {e}")))?,
            ),
            _ => None,
        },
        id: row.id,
        kind: row.kind,
        status: row.status,
        recording_id: row.recording_id,
        baseline_assessment_id: row.baseline_assessment_id,
        superseded_by: row.superseded_by,
        created_at: row.created_at,
        finished_at: row.finished_at,
        operator_id: row.operator_id,
        vehicle_id: row.vehicle_id,
        measured_at: row.measured_at,
    })
}

pub(super) fn location(id: &AssessmentId) -> String {
    format!("/api/v1/assessments/{id}")
}

/// A path id that is not a UUID names no assessment.
pub(super) fn assessment_id(id: &str) -> Result<AssessmentId, ApiError> {
    id.parse()
        .map_err(|_| ApiError::NotFound(Missing::Assessment))
}

/// The longest `Idempotency-Key`, characters.
const MAX_IDEMPOTENCY_KEY_CHARS: usize = 255;

/// The `Idempotency-Key` header: 1–255 visible ASCII characters, or a 400 saying so.
pub(super) fn idempotency_key(headers: &HeaderMap) -> Result<Option<String>, ApiError> {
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
    post, path = "/api/v1/assessments", tag = "assessments", operation_id = "create_assessment",
    request_body = NewAssessment,
    params(("Idempotency-Key" = Option<String>, Header, min_length = 1, max_length = 255, pattern = r"^[!-~]+$", description = "Makes a retried submission return the first assessment (1–255 visible ASCII characters; anything else is a 400)")),
    responses(
        (status = 202, description = "Queued (or, for a replayed Idempotency-Key, the first assessment)", body = AssessmentView,
         headers(("Location" = String, description = "Path to poll"),
                 ("Idempotent-Replayed" = String, description = "`true` when an Idempotency-Key returned an earlier assessment"))),
        (status = 400, description = "The body is not JSON, or the Idempotency-Key is malformed", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is larger than 64 KiB", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such recording for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "The recording is open (appendable, `recording_open`): close it first", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Not application/json", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A field is unknown, of the wrong type or out of range (`field` names it), or the Idempotency-Key was used with another request", body = Problem, content_type = "application/problem+json"),
        (status = 429, description = "The tenant has as many assessments queued or running as it may (`too_many_queued_jobs`, see Retry-After)", body = Problem, content_type = "application/problem+json",
         headers(("Retry-After" = u64, description = "Seconds to wait"))),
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
    let input = with_operator_profile(&ctx, &tenant, &recording_id, input).await?;
    let options = input.parse().map_err(|e| {
        let from_profile = input.source.is_some_and(|s| s.names_operator(e.field));
        if from_profile {
            ApiError::InvalidOperator {
                field: request_path(e.field),
                detail: format!(
                    "{e} (from the recording's operator's profile: PATCH the operator, or give the field in the request)"
                ),
            }
        } else {
            ApiError::InvalidInput(e)
        }
    })?;
    let request = AssessmentInput::normalized(&options);
    queue(&ctx, &tenant, &recording_id, &request, key).await
}

/// The request with what it leaves out filled from the recording's operator's profile (sex, body mass,
/// age in the year of `measured_at`, age at the start of exposure, exposure years, days per year).
async fn with_operator_profile(
    ctx: &ApiContext,
    tenant: &str,
    recording_id: &RecordingId,
    input: AssessmentInput,
) -> Result<AssessmentInput, ApiError> {
    let recording = ctx
        .store
        .recording(tenant, recording_id)
        .await
        .or_not_found(Missing::Recording)?;
    let Some(external_id) = recording.labels.operator_id.as_deref() else {
        return Ok(input);
    };
    let Some(operator) = ctx
        .store
        .operator_by_external_id(tenant, external_id)
        .await?
    else {
        return Ok(input);
    };
    let year = day_of(recording.labels.measured_at.as_deref()).map(|d| d.year());
    Ok(operator.profile.as_core().fill(&input, year))
}

/// Queues `request` on the recording (after the tenant's queued-jobs limit and the idempotency key) and
/// answers 202 with the assessment and its Location: what `create` and the what-if share.
pub(super) async fn queue(
    ctx: &ApiContext,
    tenant: &str,
    recording_id: &RecordingId,
    request: &AssessmentInput,
    key: Option<String>,
) -> Result<Response, ApiError> {
    super::tenant_limits::check_queued(ctx, tenant, key.as_deref()).await?;
    let idempotency = match key {
        Some(key) => {
            // What is computed, not how each figure was arrived at: a retry that spells out a default
            // (or gives the profile's own value) is the same request.
            let computed = AssessmentInput {
                source: None,
                ..request.clone()
            };
            let request_json = serde_json::to_string(&computed)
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
            tenant,
            recording_id,
            request,
            ctx.config.max_queued,
            idempotency.as_ref(),
        )
        .await?
    {
        Enqueue::Queued(id) => (id, false),
        Enqueue::Replayed(id) => (id, true),
        Enqueue::KeyReused => return Err(ApiError::IdempotencyKeyReused),
        Enqueue::NoSuchRecording => return Err(ApiError::NotFound(Missing::Recording)),
        Enqueue::RecordingNotComplete => return Err(ApiError::RecordingOpen),
        Enqueue::QueueFull => return Err(ApiError::QueueFull { retry_after_s: 5 }),
    };
    if !replayed {
        ctx.jobs_notify.notify_one();
    }
    let row = ctx
        .store
        .assessment(tenant, &id)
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
    get, path = "/api/v1/assessments/{id}", tag = "assessments", operation_id = "get_assessment",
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
) -> Result<Response, ApiError> {
    let id = assessment_id(&id)?;
    // A done assessment is final until deleted: its body is kept serialized (src/store/read_cache.rs).
    if let Some(body) = ctx.store.done_view(&tenant, &id) {
        return Ok(json_response(body));
    }
    let ticket = ctx.store.view_ticket();
    let row = ctx
        .store
        .assessment(&tenant, &id)
        .await
        .or_not_found(Missing::Assessment)?;
    let done = row.status == Status::Done;
    let body = Bytes::from(
        serde_json::to_vec(&view(row)?)
            .map_err(|e| ApiError::Internal(format!("assessment not serialisable: {e}")))?,
    );
    if done {
        ctx.store.keep_done_view(&tenant, &id, body.clone(), ticket);
    }
    Ok(json_response(body))
}

/// A serialized JSON body, with the content type `Json` gives.
fn json_response(body: Bytes) -> Response {
    (
        [(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/json"),
        )],
        body,
    )
        .into_response()
}

/// Filters and cursor of the assessment list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ListAssessmentsQuery {
    pub status: Option<Status>,
    /// `measured` or `scenario` (default: both; the CSV: `measured`).
    pub kind: Option<AssessmentKind>,
    /// `report`: each item carries its report (the list's items are summaries otherwise).
    #[param(inline)]
    pub include: Option<Include>,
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

/// What a list item carries beyond its summary.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Include {
    /// The whole report of each done assessment.
    Report,
}

/// The columns of the assessment list as CSV, in order, with their meaning (the OpenAPI description).
pub const ASSESSMENT_CSV_COLUMNS: &str = "id,recording_id,status,created_at,finished_at,a8_ms2,a8_axis,\
a8_x_ms2,a8_y_ms2,a8_z_ms2,vdv_ms175,vdv_axis,eu_a8,eu_vdv,s_ed_mpa,s_ed_risk,r,r_risk,s_d_2018_mpa,r_2018,\
p_injury_2018,l5s1_force_max_n,irf_max_percent,kind,baseline_assessment_id,operator_id,vehicle_id,measured_at,\
activity";

/// One CSV row of the assessment list: the headline figures of a done assessment, empty cells otherwise
/// (and for sections that are null for the recording).
fn csv_row(row: &AssessmentRow) -> Result<Vec<String>, ApiError> {
    use super::csv_body::cell;
    let report = parsed_report(row)?;
    let iso1 = report.as_ref().and_then(|r| r.iso2631_1.as_ref());
    let iso5 = report.as_ref().and_then(|r| r.iso2631_5.as_ref());
    let iso18 = report.as_ref().and_then(|r| r.iso2631_5_2018.as_ref());
    let spine = report.as_ref().and_then(|r| r.spine.as_ref());
    let irf = report
        .as_ref()
        .and_then(|r| r.irf.as_ref())
        .and_then(|i| i.model.as_ref());
    Ok(vec![
        row.id.to_string(),
        row.recording_id.to_string(),
        cell(&Some(row.status)),
        row.created_at.to_string(),
        cell(&row.finished_at.map(|t| t.to_string())),
        cell(&iso1.map(|s| s.a8_ms2)),
        cell(&iso1.map(|s| s.a8_axis)),
        cell(&iso1.map(|s| s.axes.x.a8_ms2)),
        cell(&iso1.map(|s| s.axes.y.a8_ms2)),
        cell(&iso1.map(|s| s.axes.z.a8_ms2)),
        cell(&iso1.map(|s| s.vdv_daily_ms175)),
        cell(&iso1.map(|s| s.vdv_axis)),
        cell(&iso1.map(|s| s.eu_2002_44.a8)),
        cell(&iso1.map(|s| s.eu_2002_44.vdv)),
        cell(&iso5.map(|s| s.s_ed_mpa)),
        cell(&iso5.map(|s| s.s_ed_risk)),
        cell(&iso5.map(|s| s.r)),
        cell(&iso5.map(|s| s.r_risk)),
        cell(&iso18.map(|s| s.s_d_mpa)),
        cell(&iso18.map(|s| s.r)),
        cell(&iso18.map(|s| s.p_injury)),
        cell(&spine.map(|s| s.l5s1_force_n.max)),
        cell(&irf.map(|m| m.max_percent)),
        row.kind.as_str().to_owned(),
        cell(&row.baseline_assessment_id.as_ref().map(|b| b.to_string())),
        cell(&row.operator_id),
        cell(&row.vehicle_id),
        cell(&row.measured_at),
        cell(&row.request.exposure.activity),
    ])
}

/// List assessments, newest first.
///
/// Items are summaries (ids, kind, status, the recording's labels, headline figures); `?include=report` adds
/// each report. With `Accept: text/csv`, one row per *measured* assessment (unless `kind` says otherwise)
/// with its headline figures (the columns below), and the next page's address in a `Link: <…>;
/// rel="next"` header.
#[utoipa::path(
    get, path = "/api/v1/assessments", tag = "assessments", operation_id = "list_assessments",
    params(ListAssessmentsQuery),
    responses(
        (status = 200, description = "One page of assessments. As text/csv (`Accept: text/csv`): a header line, then one row per assessment, newest first; figures as in the report JSON (full precision, SI units in the names), empty when not done or when the section is null. Columns: `id`, `recording_id`; `status` (queued|running|done|failed); `created_at`, `finished_at` (RFC 3339); `a8_ms2` daily A(8) = the highest axis (Directive 2002/44/EC Annex A.1, k included) and `a8_axis`; `a8_x_ms2`, `a8_y_ms2`, `a8_z_ms2` each axis' A_j(8); `vdv_ms175` daily VDV (highest axis, k included, m/s^1.75) and `vdv_axis`; `eu_a8`, `eu_vdv` the classes below_action|above_action|above_limit of the profile used; `s_ed_mpa` ISO 2631-5:2004 daily compressive dose S_ed and `s_ed_risk` (low|moderate|high); `r` the 2004 risk factor R at the end of the exposure years and `r_risk`; `s_d_2018_mpa`, `r_2018`, `p_injury_2018` ISO 2631-5:2018 Annex C S_d, R and the injury probability P (0..1); `l5s1_force_max_n` the spine model's maximum L5/S1 compression force (static + dynamic, N); `irf_max_percent` the maximum injury risk factor of the model route (%); `kind` measured|scenario and `baseline_assessment_id` (a scenario's); the recording's `operator_id`, `vehicle_id` and `measured_at`; the request's `activity`.", content(
            (Page<AssessmentSummary> = "application/json"), (String = "text/csv"),
        )),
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
    headers: axum::http::HeaderMap,
) -> Result<Response, ApiError> {
    super::recordings::check_label("operator_id", q.operator_id.as_deref())?;
    super::recordings::check_label("vehicle_id", q.vehicle_id.as_deref())?;
    let csv = super::csv_body::wants_csv(&headers);
    let filter = AssessmentFilter {
        status: q.status,
        // A spreadsheet of exposures is of measurements unless scenarios are asked for.
        kind: q.kind.or(csv.then_some(AssessmentKind::Measured)),
        recording_id: q.recording_id.clone(),
        operator_id: q.operator_id.clone(),
        vehicle_id: q.vehicle_id.clone(),
        before: q.cursor.clone(),
        limit: q.limit.unwrap_or(50),
    };
    let (rows, more) = ctx.store.list_assessments(&tenant, &filter).await?;
    let next_cursor = if more {
        rows.last().map(|a| a.id.to_string())
    } else {
        None
    };
    if csv {
        let mut body = format!("{ASSESSMENT_CSV_COLUMNS}\n");
        for row in &rows {
            body.push_str(&csv_row(row)?.join(","));
            body.push('\n');
        }
        let mut response = super::csv_body::csv_response(body);
        if let Some(cursor) = &next_cursor
            && let Ok(link) = HeaderValue::from_str(&format!(
                "</api/v1/assessments?{}>; rel=\"next\"",
                q.next_page_query(cursor)
            ))
        {
            response.headers_mut().insert(header::LINK, link);
        }
        return Ok(response);
    }
    let include_report = q.include == Some(Include::Report);
    let items = rows
        .into_iter()
        .map(|row| summary(row, include_report))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Json(Page { items, next_cursor }).into_response())
}

impl ListAssessmentsQuery {
    /// This query's filters with `cursor` (the next page).
    fn next_page_query(&self, cursor: &str) -> String {
        let mut q = url::form_urlencoded::Serializer::new(String::new());
        if let Some(s) = self.status {
            q.append_pair("status", &super::csv_body::cell(&Some(s)));
        }
        if let Some(k) = self.kind {
            q.append_pair("kind", k.as_str());
        }
        if let Some(r) = &self.recording_id {
            q.append_pair("recording_id", &r.to_string());
        }
        if let Some(o) = &self.operator_id {
            q.append_pair("operator_id", o);
        }
        if let Some(v) = &self.vehicle_id {
            q.append_pair("vehicle_id", v);
        }
        if let Some(l) = self.limit {
            q.append_pair("limit", &l.to_string());
        }
        q.append_pair("cursor", cursor);
        q.finish()
    }
}

/// Whether a delete erases (also a queued or running assessment).
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct DeleteAssessmentQuery {
    /// Erase: delete even while it (or a scenario of it) is queued or running; audited as an erasure.
    #[serde(default)]
    pub erase: bool,
}

/// Delete an assessment, with its scenarios (results, series).
///
/// When it was its recording's current measured assessment, the previous done measured one is current
/// again (or the recording has none): the operator's days, working life, fleet figures and PDFs follow at
/// once. Refused with 409 `assessment_busy` while it or a scenario of it is queued or running, unless
/// `erase=true`. Audited.
#[utoipa::path(
    delete, path = "/api/v1/assessments/{id}", tag = "assessments", operation_id = "delete_assessment",
    params(("id" = String, Path, description = "Assessment id"), DeleteAssessmentQuery),
    responses(
        (status = 204, description = "Deleted (erased with `erase=true`)"),
        (status = 400, description = "`erase` is not `true` or `false`, or an unknown query parameter", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such assessment for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "It or a scenario of it is queued or running (`assessment_busy`)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn delete(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<DeleteAssessmentQuery>,
) -> Result<StatusCode, ApiError> {
    match ctx
        .store
        .delete_assessment(&tenant, &assessment_id(&id)?, q.erase)
        .await?
    {
        AssessmentDeleted::Yes { .. } => Ok(StatusCode::NO_CONTENT),
        AssessmentDeleted::NotFound => Err(ApiError::NotFound(Missing::Assessment)),
        AssessmentDeleted::Busy => Err(ApiError::AssessmentBusy),
    }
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
    get, path = "/api/v1/assessments/{id}/series/{signal}", tag = "assessments", operation_id = "assessment_series",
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
