//! `POST /api/v1/assessments` validates the inputs and queues a job (202 + Location); a full queue is 503
//! with Retry-After. `GET` shows status, progress and, when done, the report (the same object as
//! `spinedose analyze` prints).

use super::auth::Tenant;
use super::error::{ApiError, Problem, ResultExt};
use super::{ApiContext, Page};
use crate::pipeline::{AssessRequest, SERIES_SIGNALS};
use crate::series::{SeriesPoints, decimate};
use crate::store::assessments::{AssessmentFilter, AssessmentRow, Enqueue};
use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use spinedose_core::condition::GravityRemoval;
use spinedose_core::{ExposureInput, SubjectInput};
use utoipa::{IntoParams, ToSchema};

/// Exposure; every field defaults as in the CLI (8 h, 240 days, from age 20 for 45 years).
#[derive(Clone, Debug, Default, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ExposureBody {
    pub daily_exposure_h: Option<f64>,
    pub days_per_year: Option<f64>,
    pub age_start_years: Option<f64>,
    /// Whole years.
    pub exposure_years: Option<f64>,
}

/// The operator; age defaults to age_start + exposure_years, body mass to 75 kg.
#[derive(Clone, Debug, Default, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SubjectBody {
    pub age_years: Option<f64>,
    pub body_mass_kg: Option<f64>,
}

/// What to assess.
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewAssessment {
    pub recording_id: String,
    #[serde(default)]
    pub exposure: ExposureBody,
    #[serde(default)]
    pub subject: SubjectBody,
    #[serde(default)]
    pub gravity_removal: GravityRemoval,
}

/// Job state.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, ToSchema, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Queued,
    Running,
    Done,
    Failed,
}

/// An assessment and, when done, its report.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct AssessmentView {
    pub id: String,
    pub recording_id: String,
    pub status: Status,
    /// 0..1.
    pub progress: f64,
    pub attempts: i64,
    pub created_at: String,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
    #[schema(value_type = Object)]
    pub request: serde_json::Value,
    /// The report when status is done (the same object `spinedose analyze` prints).
    #[schema(value_type = Option<spinedose_core::report::Report>)]
    pub report: Option<Box<serde_json::value::RawValue>>,
    /// Why the assessment failed.
    pub error: Option<Problem>,
}

fn view(row: AssessmentRow) -> Result<AssessmentView, ApiError> {
    let status = match row.status.as_str() {
        "queued" => Status::Queued,
        "running" => Status::Running,
        "done" => Status::Done,
        _ => Status::Failed,
    };
    let parse = |s: &str| serde_json::from_str::<serde_json::Value>(s);
    Ok(AssessmentView {
        id: row.id,
        recording_id: row.recording_id,
        status,
        progress: row.progress,
        attempts: row.attempts,
        created_at: row.created_at,
        started_at: row.started_at,
        finished_at: row.finished_at,
        request: parse(&row.request).map_err(|e| ApiError::Internal(e.to_string()))?,
        report: row
            .report
            .map(serde_json::value::RawValue::from_string)
            .transpose()
            .map_err(|e| ApiError::Internal(e.to_string()))?,
        error: row
            .error
            .as_deref()
            .and_then(|e| serde_json::from_str(e).ok()),
    })
}

fn location(id: &str) -> Option<HeaderValue> {
    HeaderValue::from_str(&format!("/api/v1/assessments/{id}")).ok()
}

/// Queue an assessment of a recording.
#[utoipa::path(
    post, path = "/api/v1/assessments", tag = "assessments",
    request_body = NewAssessment,
    responses(
        (status = 202, description = "Queued", body = AssessmentView,
         headers(("Location" = String, description = "Path to poll"))),
        (status = 401, body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such recording for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "An exposure or subject field is out of range", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "Queue full (see Retry-After)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn create(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Json(body): Json<NewAssessment>,
) -> Result<Response, ApiError> {
    let request = AssessRequest {
        exposure: ExposureInput {
            daily_exposure_h: body.exposure.daily_exposure_h,
            days_per_year: body.exposure.days_per_year,
            age_start_years: body.exposure.age_start_years,
            exposure_years: body.exposure.exposure_years,
        },
        subject: SubjectInput {
            age_years: body.subject.age_years,
            body_mass_kg: body.subject.body_mass_kg,
        },
        gravity_removal: body.gravity_removal,
    };
    crate::pipeline::validate(&request)
        .map_err(|e| ApiError::unprocessable(e.to_string(), Some(e.field)))?;
    let request_json =
        serde_json::to_string(&request).map_err(|e| ApiError::Internal(e.to_string()))?;
    let id = match ctx
        .store
        .enqueue_assessment(
            &tenant,
            &body.recording_id,
            &request_json,
            ctx.config.max_queued,
        )
        .await?
    {
        Enqueue::Queued(id) => id,
        Enqueue::NoSuchRecording => return Err(ApiError::NotFound("recording")),
        Enqueue::QueueFull => return Err(ApiError::QueueFull { retry_after_s: 5 }),
    };
    ctx.jobs_notify.notify_one();
    let row = ctx
        .store
        .assessment(&tenant, &id)
        .await
        .or_not_found("assessment")?;
    let mut response = (StatusCode::ACCEPTED, Json(view(row)?)).into_response();
    if let Some(loc) = location(&id) {
        response.headers_mut().insert(header::LOCATION, loc);
    }
    Ok(response)
}

/// Status, progress and (when done) the report of an assessment.
#[utoipa::path(
    get, path = "/api/v1/assessments/{id}", tag = "assessments",
    params(("id" = String, Path, description = "Assessment id")),
    responses(
        (status = 200, body = AssessmentView),
        (status = 401, body = Problem, content_type = "application/problem+json"),
        (status = 404, body = Problem, content_type = "application/problem+json"),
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
        .assessment(&tenant, &id)
        .await
        .or_not_found("assessment")?;
    Ok(Json(view(row)?))
}

/// Filters and cursor of the assessment list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ListAssessmentsQuery {
    pub status: Option<Status>,
    pub recording_id: Option<String>,
    /// The recording's operator.
    pub operator_id: Option<String>,
    /// The recording's vehicle.
    pub vehicle_id: Option<String>,
    pub cursor: Option<String>,
    /// Page size, 1..=500 (default 50).
    pub limit: Option<u32>,
}

/// List assessments, newest first.
#[utoipa::path(
    get, path = "/api/v1/assessments", tag = "assessments",
    params(ListAssessmentsQuery),
    responses(
        (status = 200, body = Page<AssessmentView>),
        (status = 401, body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn list(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Query(q): Query<ListAssessmentsQuery>,
) -> Result<Json<Page<AssessmentView>>, ApiError> {
    let status = q.status.map(|s| {
        match s {
            Status::Queued => "queued",
            Status::Running => "running",
            Status::Done => "done",
            Status::Failed => "failed",
        }
        .to_owned()
    });
    let filter = AssessmentFilter {
        status,
        recording_id: q.recording_id,
        operator_id: q.operator_id,
        vehicle_id: q.vehicle_id,
        before: q.cursor,
        limit: q.limit.unwrap_or(50),
    };
    let (rows, more) = ctx.store.list_assessments(&tenant, &filter).await?;
    let items = rows.into_iter().map(view).collect::<Result<Vec<_>, _>>()?;
    let next_cursor = if more {
        items.last().map(|a| a.id.clone())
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
    pub max_points: Option<usize>,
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
    if !SERIES_SIGNALS.contains(&signal) {
        return Err(ApiError::NotFound("series signal"));
    }
    let row = ctx
        .store
        .assessment(tenant, id)
        .await
        .or_not_found("assessment")?;
    if row.status != "done" {
        return Err(ApiError::Conflict(format!(
            "the assessment is {}; series exist once it is done",
            row.status
        )));
    }
    let json = ctx
        .store
        .assessment_series(tenant, id, signal)
        .await
        .or_not_found("series signal")?;
    serde_json::from_str(&json).map_err(|e| ApiError::Internal(e.to_string()))
}

/// A model time series of a done assessment (`seat_z`, `pelvis_z`, `lower_torso_z`, `upper_torso_z`,
/// `head_neck_z`, `seat_force`, `l5s1_force`).
#[utoipa::path(
    get, path = "/api/v1/assessments/{id}/series/{signal}", tag = "assessments",
    params(("id" = String, Path), ("signal" = String, Path, description = "Signal name"), SeriesQuery),
    responses(
        (status = 200, body = SeriesView),
        (status = 401, body = Problem, content_type = "application/problem+json"),
        (status = 404, body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "Not done yet", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn series(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path((id, signal)): Path<(String, String)>,
    Query(q): Query<SeriesQuery>,
) -> Result<Json<SeriesView>, ApiError> {
    let points = load_series(&ctx, &tenant, &id, &signal).await?;
    let max_points = q.max_points.unwrap_or(2000).clamp(2, 10_000);
    let unit = if signal.ends_with("_force") {
        "N"
    } else {
        "m/s2"
    };
    Ok(Json(SeriesView {
        signal,
        unit: unit.into(),
        points: decimate(&points, max_points),
    }))
}
