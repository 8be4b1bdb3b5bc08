//! Documents: `GET /api/v1/assessments/{id}/report.pdf`, the assessment as a PDF (`crate::pdf`) with the
//! same plots the API serves, and `GET /api/v1/operators/{id}/report.pdf`, an operator's days and working
//! life.

use super::ApiContext;
use super::auth::Tenant;
use super::error::{ApiError, Missing, Problem, ResultExt};
use super::operators::{DaysQuery, load_operator, parse_range};
use super::query::ApiQuery;
use crate::days::{DaysError, operator_days, working_life_of};
use crate::ids::AssessmentId;
use crate::jobs::Status;
use crate::pdf::{self, AssessmentDocument, OperatorDocument, Paper, RecordingInfo};
use crate::plots::{self, PlotSource};
use axum::extract::{Path, Query, State};
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use spinedose_core::report::Report;
use utoipa::IntoParams;

/// The paper of a PDF.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct PaperQuery {
    /// `a4` (the default) or `letter`.
    #[param(value_type = Option<Paper>, inline)]
    pub paper: Option<String>,
}

impl PaperQuery {
    pub(crate) fn paper(&self) -> Result<Paper, ApiError> {
        self.paper
            .as_deref()
            .map_or(Ok(Paper::default()), |s| s.parse::<Paper>())
            .map_err(|e: pdf::UnknownPaper| ApiError::InvalidQuery {
                field: "paper".into(),
                detail: format!("paper: {e}"),
            })
    }
}

/// A PDF response, shown in the browser, saved as `filename`.
pub(crate) fn pdf_response(bytes: Vec<u8>, filename: &str) -> Response {
    let mut response = bytes.into_response();
    let headers = response.headers_mut();
    headers.insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/pdf"),
    );
    if let Ok(v) = HeaderValue::from_str(&format!("inline; filename=\"{filename}\"")) {
        headers.insert(header::CONTENT_DISPOSITION, v);
    }
    response
}

/// A done assessment as a PDF: the recording, exposure and subject, the headline figures with their
/// classes, the per-axis tables, the plots (vectors), the conventions and methods with their clauses, the
/// software version, the input's content hash where one is stored, and page numbers.
#[utoipa::path(
    get, path = "/api/v1/assessments/{id}/report.pdf", tag = "assessments", operation_id = "assessment_report_pdf",
    params(("id" = String, Path, description = "Assessment id"), PaperQuery),
    responses(
        (status = 200, description = "The report (a PDF document)", body = super::recordings::FileBytes, content_type = "application/pdf"),
        (status = 400, description = "`paper` is neither a4 nor letter", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such assessment for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "Not done (queued, running or failed)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn assessment_pdf(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
    Query(q): Query<PaperQuery>,
) -> Result<Response, ApiError> {
    let paper = q.paper()?;
    let id: AssessmentId = id
        .parse()
        .map_err(|_| ApiError::NotFound(Missing::Assessment))?;
    let row = ctx
        .store
        .assessment(&tenant, &id)
        .await
        .or_not_found(Missing::Assessment)?;
    let (Status::Done, Some(json)) = (row.status, row.report.as_deref()) else {
        return Err(ApiError::AssessmentNotDone {
            status: row.status,
            what: "report.pdf",
        });
    };
    let report: Report = serde_json::from_str(json)
        .map_err(|e| ApiError::Internal(format!("stored report of {id}: {e}")))?;
    let meta = ctx.store.recording(&tenant, &row.recording_id).await?;
    let mut series = Vec::new();
    for (name, _) in plots::PLOTS {
        if let Some(PlotSource::Series { signal, .. }) = plots::source(name)
            && let Some(points) = ctx.store.assessment_series(&tenant, &id, signal).await?
        {
            series.push((signal, points));
        }
    }
    let recording = match meta {
        Some(m) => RecordingInfo {
            recording_id: Some(m.id.to_string()),
            file_name: m.file_name,
            operator: m.labels.operator_id,
            machine: m.labels.vehicle_id,
            measured_at: m.labels.measured_at.or(m.source.start_time),
            format: m.source.format.to_string(),
            units: m.source.units.to_string(),
            channels: m.source.columns,
            content_sha256: m.content_sha256,
            hash_of: "the uploaded file".into(),
        },
        None => RecordingInfo {
            recording_id: Some(row.recording_id.to_string()),
            hash_of: "the uploaded file".into(),
            ..RecordingInfo::default()
        },
    };
    let constants = std::sync::Arc::clone(&ctx.constants_2018);
    let assessed_at = row.created_at.to_string();
    let assessment_id = id.to_string();
    // Shaping, subsetting and compressing take tens of milliseconds: off the async workers.
    let bytes = tokio::task::spawn_blocking(move || {
        let doc = AssessmentDocument {
            report: &report,
            recording: &recording,
            figures: pdf::figures(&report, &constants, &series),
            assessment_id: Some(assessment_id),
            assessed_at: Some(assessed_at),
            generated_at: chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
        };
        pdf::render_assessment(&doc, paper)
    })
    .await
    .map_err(|e| ApiError::Internal(format!("PDF task: {e}")))?
    .map_err(|e| ApiError::Internal(format!("PDF of {id}: {e}")))?;
    Ok(pdf_response(bytes, &format!("assessment-{id}.pdf")))
}

/// The period and paper of an operator's PDF.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct OperatorReportQuery {
    /// First day, YYYY-MM-DD (inclusive; open when absent).
    #[param(format = Date)]
    pub from: Option<String>,
    /// Last day, YYYY-MM-DD (inclusive; open when absent).
    #[param(format = Date)]
    pub to: Option<String>,
    /// `a4` (the default) or `letter`.
    #[param(value_type = Option<Paper>, inline)]
    pub paper: Option<String>,
}

/// An operator as a PDF: the profile, the period's days with their activities, the daily A(8) and VDV
/// against the Directive's action and limit values (table and plot), and the working-life R year by year
/// (table and plot), or why there is none (no `birth_year`, no day with S_ed).
#[utoipa::path(
    get, path = "/api/v1/operators/{id}/report.pdf", tag = "operators", operation_id = "operator_report_pdf",
    params(("id" = String, Path, description = "Operator id"), OperatorReportQuery),
    responses(
        (status = 200, description = "The report (a PDF document)", body = String, content_type = "application/pdf"),
        (status = 400, description = "A date does not parse, or `paper` is neither a4 nor letter", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such operator for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A day's activities add up to more than 24 h (`detail` names the date)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn operator_pdf(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<OperatorReportQuery>,
) -> Result<Response, ApiError> {
    let paper = PaperQuery { paper: q.paper }.paper()?;
    let (from, to) = parse_range(&DaysQuery {
        from: q.from,
        to: q.to,
    })?;
    let operator = load_operator(&ctx, &tenant, &id).await?;
    let today = chrono::Utc::now().date_naive();
    let days = operator_days(&*ctx.store, &tenant, &operator, from, to).await?;
    // The working life stands on every day up to today, whatever the period shown.
    let lifetime = operator_days(&*ctx.store, &tenant, &operator, None, Some(today)).await?;
    let working_life = match working_life_of(&operator, &lifetime, today) {
        Ok(life) => Ok(life),
        Err(e @ (DaysError::InvalidOperator { .. } | DaysError::InvalidFigures { .. })) => {
            Err(e.to_string())
        }
        Err(e) => return Err(e.into()),
    };
    let views: Vec<_> = days.into_iter().map(|(_, d)| d).collect();
    let filename = format!("operator-{}.pdf", operator.id);
    let bytes = tokio::task::spawn_blocking(move || {
        let doc = OperatorDocument {
            operator: &operator,
            from,
            to,
            days: &views,
            working_life,
            today,
            generated_at: chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
        };
        pdf::render_operator(&doc, paper)
    })
    .await
    .map_err(|e| ApiError::Internal(format!("PDF task: {e}")))?
    .map_err(|e| ApiError::Internal(format!("operator PDF: {e}")))?;
    Ok(pdf_response(bytes, &filename))
}
