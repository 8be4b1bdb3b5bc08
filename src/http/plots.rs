//! `GET /api/v1/assessments/{id}/plots/{name}.svg`: the SVGs of `crate::plots` from the stored series and
//! report of a done assessment.

use super::ApiContext;
use super::assessments::load_series;
use super::auth::Tenant;
use super::error::{ApiError, Missing, Problem, ResultExt};
use crate::ids::AssessmentId;
use crate::plots::{self, PlotError, PlotSource};
use axum::extract::{Path, State};
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use spinedose_core::report::Report;

impl From<PlotError> for ApiError {
    fn from(e: PlotError) -> Self {
        match e {
            PlotError::UnknownPlot => ApiError::NotFound(Missing::Plot),
            PlotError::Section(s) => ApiError::NotFound(Missing::Section(s)),
            PlotError::Draw(e) => ApiError::Internal(e),
        }
    }
}

/// An SVG plot of a done assessment: `seat_acceleration`, `l5s1_force`, `seat_force`, `r_by_year`
/// (ISO 2631-5:2004, with the R bands 0.8 and 1.2), `r_by_year_2018` (with the R of 10 / 50 / 90 % injury
/// probability for the subject's sex), `irf_curve` (with the 30 % line).
#[utoipa::path(
    get, path = "/api/v1/assessments/{id}/plots/{name}", tag = "assessments", operation_id = "assessment_plot",
    params(("id" = String, Path), ("name" = String, Path, description = "Plot name with `.svg`, e.g. `r_by_year.svg`")),
    responses(
        (status = 200, description = "SVG image", body = String, content_type = "image/svg+xml"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such assessment or plot, or its report section is null", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "Not done yet", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn plot(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path((id, file)): Path<(String, String)>,
) -> Result<Response, ApiError> {
    let name = file
        .strip_suffix(".svg")
        .ok_or(ApiError::NotFound(Missing::Plot))?;
    let svg = match plots::source(name).ok_or(ApiError::NotFound(Missing::Plot))? {
        PlotSource::Series {
            signal,
            title,
            unit,
        } => {
            let s = load_series(&ctx, &tenant, &id, signal).await?;
            plots::series_svg(title, unit, &s)?
        }
        PlotSource::Report => {
            let report = done_report(&ctx, &tenant, &id, "plots").await?;
            plots::report_svg(name, &report, &ctx.constants_2018)?
        }
    };
    let mut response = svg.into_response();
    response.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("image/svg+xml"),
    );
    Ok(response)
}

/// The typed report of a done assessment (`what` names the refused resource for a 409).
pub(crate) async fn done_report(
    ctx: &ApiContext,
    tenant: &str,
    id: &str,
    what: &'static str,
) -> Result<Report, ApiError> {
    let id: AssessmentId = id
        .parse()
        .map_err(|_| ApiError::NotFound(Missing::Assessment))?;
    let row = ctx
        .store
        .assessment(tenant, &id)
        .await
        .or_not_found(Missing::Assessment)?;
    match row.report.as_deref() {
        Some(json) => serde_json::from_str(json)
            .map_err(|e| ApiError::Internal(format!("stored report of {id}: {e}"))),
        None => Err(ApiError::AssessmentNotDone {
            status: row.status,
            what,
        }),
    }
}
