//! Documents: `GET /api/v1/assessments/{id}/report.pdf`, the assessment as a PDF (`crate::pdf`) with the
//! same plots the API serves.

use super::ApiContext;
use super::auth::Tenant;
use super::error::{ApiError, Missing, Problem, ResultExt};
use crate::ids::AssessmentId;
use crate::jobs::Status;
use crate::pdf::{self, AssessmentDocument, Paper, RecordingInfo};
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
            content_sha256: None,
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
