//! `GET /api/v1/operators/{id}/plots/{name}`: an operator's SVG plots (`crate::plots::operator`).

use super::ApiContext;
use super::auth::Tenant;
use super::error::{ApiError, Missing, Problem};
use super::operators::{DaysQuery, load_operator, parse_range};
use super::query::ApiQuery;
use crate::days::{DayView, operator_days, working_life_of};
use crate::plots::operator::{days_svg, working_life_svg};
use axum::extract::{Path, State};
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use chrono::Utc;
use spinedose_core::iso2631_1::LimitProfile;

fn svg_response(svg: String) -> Response {
    let mut response = svg.into_response();
    response.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("image/svg+xml"),
    );
    response
}

/// An SVG plot of an operator: `days` (daily A(8) and VDV against the action and limit values, within
/// `from`/`to`) or `working-life` (R year by year, recorded / assumed / projected).
#[utoipa::path(
    get, path = "/api/v1/operators/{id}/plots/{name}", tag = "operators", operation_id = "operator_plot",
    params(("id" = String, Path, description = "Operator id"),
           ("name" = String, Path, description = "`days.svg` or `working-life.svg`"), DaysQuery),
    responses(
        (status = 200, description = "SVG image", body = String, content_type = "image/svg+xml"),
        (status = 400, description = "A date does not parse", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such operator or plot", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "The days cannot be combined, or the working life needs `birth_year` or a day with S_ed", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn operator_plot(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path((id, file)): Path<(String, String)>,
    ApiQuery(q): ApiQuery<DaysQuery>,
) -> Result<Response, ApiError> {
    let operator = load_operator(&ctx, &tenant, &id).await?;
    let today = Utc::now().date_naive();
    let svg = match file.as_str() {
        "days.svg" => {
            let (from, to) = parse_range(&q)?;
            let days = operator_days(&*ctx.store, &tenant, &operator, from, to).await?;
            let views: Vec<DayView> = days.into_iter().map(|(_, d)| d).collect();
            days_svg(&views, &LimitProfile::eu())
        }
        "working-life.svg" => {
            let days = operator_days(&*ctx.store, &tenant, &operator, None, Some(today)).await?;
            working_life_svg(&working_life_of(&operator, &days, today)?)
        }
        _ => return Err(ApiError::NotFound(Missing::Plot)),
    }
    .map_err(ApiError::Internal)?;
    Ok(svg_response(svg))
}
