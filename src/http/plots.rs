//! SVG plots (plotters) of a done assessment: time series from the stored decimated signals, `r_by_year`
//! and `irf_curve` from the report.

use super::ApiContext;
use super::assessments::load_series;
use super::auth::Tenant;
use super::error::{ApiError, Missing, Problem, ResultExt};
use crate::ids::AssessmentId;
use axum::extract::{Path, State};
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use plotters::prelude::*;
use spinedose_core::irf::ENDURANCE_LIMIT_PERCENT;
use spinedose_core::iso2631_5::risk::{R_HIGH, R_LOW};
use spinedose_core::iso2631_5_2018::{Constants2018, r_at_probability};
use spinedose_core::report::Report;

/// A horizontal reference line: value, label, colour.
struct Band<'a> {
    y: f64,
    label: &'a str,
    color: RGBColor,
}

fn line_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64)],
    bands: &[Band],
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (mut x0, mut x1) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.0), b.max(p.0))
            });
        let (mut y0, mut y1) = points
            .iter()
            .map(|p| p.1)
            .chain(bands.iter().map(|b| b.y))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                (a.min(y), b.max(y))
            });
        if !(x0.is_finite() && x1.is_finite()) {
            (x0, x1) = (0.0, 1.0);
        } else if x1 <= x0 {
            x1 = x0 + 1.0;
        }
        if !(y0.is_finite() && y1.is_finite()) {
            (y0, y1) = (0.0, 1.0);
        }
        let pad = ((y1 - y0) * 0.05).max(1e-9);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(LineSeries::new(points.iter().copied(), &BLUE))
            .map_err(|e| e.to_string())?;
        for band in bands {
            let color = band.color;
            chart
                .draw_series(LineSeries::new(
                    [(x0, band.y), (x1, band.y)],
                    color.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label(band.label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color));
        }
        if !bands.is_empty() {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// An SVG plot of a done assessment: `seat_acceleration`, `l5s1_force`, `seat_force`, `r_by_year`
/// (ISO 2631-5:2004, with the R bands 0.8 and 1.2), `r_by_year_2018` (with the R of 10 / 50 / 90 % injury
/// probability for the subject's sex), `irf_curve` (with the 30 % line).
#[utoipa::path(
    get, path = "/api/v1/assessments/{id}/plots/{name}", tag = "assessments",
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
    let series_plot = match name {
        "seat_acceleration" => Some(("seat_z", "Seat acceleration z", "m/s²")),
        "l5s1_force" => Some(("l5s1_force", "L5/S1 force", "N")),
        "seat_force" => Some(("seat_force", "Seat force", "N")),
        "r_by_year" | "r_by_year_2018" | "irf_curve" => None,
        _ => return Err(ApiError::NotFound(Missing::Plot)),
    };
    let svg = if let Some((signal, title, unit)) = series_plot {
        let s = load_series(&ctx, &tenant, &id, signal).await?;
        let points: Vec<(f64, f64)> = s
            .t_s
            .iter()
            .zip(&s.values)
            .map(|(&t, &v)| (t, f64::from(v)))
            .collect();
        line_svg(title, "t (s)", unit, &points, &[])
    } else {
        let report = done_report(&ctx, &tenant, &id).await?;
        if name == "r_by_year" {
            let section = report
                .iso2631_5
                .as_ref()
                .ok_or(ApiError::NotFound(Missing::Section("iso2631_5")))?;
            let points: Vec<(f64, f64)> = section
                .r_by_year
                .iter()
                .map(|y| (f64::from(y.year), y.r))
                .collect();
            let bands = [
                Band {
                    y: R_LOW,
                    label: "R = 0.8 (moderate)",
                    color: RGBColor(230, 160, 0),
                },
                Band {
                    y: R_HIGH,
                    label: "R = 1.2 (high)",
                    color: RED,
                },
            ];
            line_svg(
                "ISO 2631-5 risk factor R by exposure year",
                "year",
                "R",
                &points,
                &bands,
            )
        } else if name == "r_by_year_2018" {
            r_by_year_2018_svg(&report, &ctx.constants_2018)?
        } else {
            let curve = report
                .irf
                .as_ref()
                .map(|irf| &irf.seat.curve)
                .filter(|c| !c.is_empty())
                .ok_or(ApiError::NotFound(Missing::Section("irf")))?;
            let points: Vec<(f64, f64)> = curve
                .iter()
                .map(|p| (p.acceleration_ms2, p.percent))
                .collect();
            let bands = [Band {
                y: ENDURANCE_LIMIT_PERCENT,
                label: "30 % (endurance limit)",
                color: RED,
            }];
            line_svg(
                "Injury risk factor",
                "peak acceleration (m/s²)",
                "IRF (%)",
                &points,
                &bands,
            )
        }
    }
    .map_err(ApiError::Internal)?;
    let mut response = svg.into_response();
    response.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("image/svg+xml"),
    );
    Ok(response)
}

/// ISO 2631-5:2018's R by year with the R of 10 / 50 / 90 % injury probability for the report's sex.
fn r_by_year_2018_svg(
    report: &Report,
    constants: &Constants2018,
) -> Result<Result<String, String>, ApiError> {
    let section = report
        .iso2631_5_2018
        .as_ref()
        .ok_or(ApiError::NotFound(Missing::Section("iso2631_5_2018")))?;
    let points: Vec<(f64, f64)> = section
        .r_by_year
        .iter()
        .map(|y| (f64::from(y.year), y.r))
        .collect();
    let levels = [
        (0.1, "P = 10 %", RGBColor(0, 150, 0)),
        (0.5, "P = 50 %", RGBColor(230, 160, 0)),
        (0.9, "P = 90 %", RED),
    ];
    let labels: Vec<(f64, String, RGBColor)> = levels
        .iter()
        .filter_map(|&(p, label, color)| {
            let r = r_at_probability(p, section.sex, constants)?;
            Some((r, format!("{label} (R = {r:.2})"), color))
        })
        .collect();
    let bands: Vec<Band> = labels
        .iter()
        .map(|(y, label, color)| Band {
            y: *y,
            label: label.as_str(),
            color: *color,
        })
        .collect();
    Ok(line_svg(
        &format!(
            "ISO 2631-5:2018 risk factor R by exposure year ({})",
            section.sex
        ),
        "year",
        "R",
        &points,
        &bands,
    ))
}

/// The typed report of a done assessment.
async fn done_report(ctx: &ApiContext, tenant: &str, id: &str) -> Result<Report, ApiError> {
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
            what: "plots",
        }),
    }
}
