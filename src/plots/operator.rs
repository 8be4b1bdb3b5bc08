//! SVG plots (plotters) of an operator: the daily A(8) and VDV as bars against the Directive's action and
//! limit values, and the working-life R year by year with recorded, assumed and projected years told apart.
//! The API serves them (`/operators/{id}/plots/…`) and the operator PDF draws them.

use crate::days::DayView;
use plotters::coord::Shift;
use plotters::prelude::*;
use spinedose_core::iso2631_1::LimitProfile;
use spinedose_core::iso2631_5::risk::{R_HIGH, R_LOW};
use spinedose_core::working_life::{Basis, WorkingLife};

const ACTION: RGBColor = RGBColor(200, 120, 0);
const LIMIT: RGBColor = RGBColor(200, 0, 0);
const BAR: RGBColor = RGBColor(40, 90, 170);

fn draw_err<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

/// One panel of daily bars with its action and limit lines.
fn bar_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    title: &str,
    y_label: &str,
    days: &[(&str, Option<f64>)],
    action: f64,
    limit: f64,
) -> Result<(), String> {
    let n = days.len().max(1);
    let top = days.iter().filter_map(|d| d.1).fold(limit, f64::max) * 1.1;
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(50)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..n as f64, 0.0..top)
        .map_err(draw_err)?;
    let labels: Vec<String> = days.iter().map(|d| d.0.to_owned()).collect();
    let step = labels.len().div_ceil(10).max(1);
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n.min(10) + 1)
        .x_label_formatter(&|x| {
            let i = x.floor() as usize;
            if (*x - x.floor()).abs() < 1e-9 && i.is_multiple_of(step) {
                labels.get(i).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc(y_label)
        .draw()
        .map_err(draw_err)?;
    chart
        .draw_series(days.iter().enumerate().filter_map(|(i, d)| {
            d.1.map(|v| {
                let x = i as f64;
                Rectangle::new([(x + 0.15, 0.0), (x + 0.85, v)], BAR.filled())
            })
        }))
        .map_err(draw_err)?;
    for (y, label, color) in [
        (action, format!("action value {action}"), ACTION),
        (limit, format!("limit value {limit}"), LIMIT),
    ] {
        chart
            .draw_series(LineSeries::new(
                [(0.0, y), (n as f64, y)],
                color.stroke_width(2),
            ))
            .map_err(draw_err)?
            .label(label)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(draw_err)?;
    Ok(())
}

/// The daily A(8) and VDV (highest axis) against Directive 2002/44/EC's action and limit values.
pub fn days_svg(days: &[DayView], limits: &LimitProfile) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 640)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let (upper, lower) = root.split_vertically(320);
        let a8: Vec<(&str, Option<f64>)> =
            days.iter().map(|d| (d.date.as_str(), d.a8_ms2)).collect();
        let vdv: Vec<(&str, Option<f64>)> = days
            .iter()
            .map(|d| (d.date.as_str(), d.vdv_ms175))
            .collect();
        bar_panel(
            &upper,
            "Daily exposure A(8)",
            "A(8) (m/s²)",
            &a8,
            limits.a8_action_ms2.z,
            limits.a8_limit_ms2.z,
        )?;
        bar_panel(
            &lower,
            "Daily vibration dose value VDV",
            "VDV (m/s^1.75)",
            &vdv,
            limits.vdv_action_ms175.z,
            limits.vdv_limit_ms175.z,
        )?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

fn basis_style(basis: Basis) -> (RGBColor, &'static str) {
    match basis {
        Basis::Recorded => (RGBColor(40, 90, 170), "recorded"),
        Basis::Assumed => (
            RGBColor(130, 130, 130),
            "assumed (before the first recording)",
        ),
        Basis::Projected => (RGBColor(200, 120, 0), "projected (after today)"),
    }
}

/// R through each year of the working life, a marker per year coloured by its basis, with the 2004 R
/// classes' bounds 0.8 and 1.2.
pub fn working_life_svg(life: &WorkingLife) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let x0 = f64::from(life.exposure_start_year) - 0.5;
        let x1 = f64::from(life.retirement_year) + 0.5;
        let top = life
            .years
            .iter()
            .map(|y| y.r_cumulative)
            .fold(R_HIGH, f64::max)
            * 1.1;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "ISO 2631-5:2004 R over the working life",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, 0.0..top)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("year")
            .y_desc("R (cumulative)")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .draw()
            .map_err(draw_err)?;
        let line: Vec<(f64, f64)> = life
            .years
            .iter()
            .map(|y| (f64::from(y.year), y.r_cumulative))
            .collect();
        chart
            .draw_series(LineSeries::new(line, BLACK.mix(0.4)))
            .map_err(draw_err)?;
        for basis in [Basis::Assumed, Basis::Recorded, Basis::Projected] {
            let (color, label) = basis_style(basis);
            let points: Vec<(f64, f64)> = life
                .years
                .iter()
                .filter(|y| y.basis == basis)
                .map(|y| (f64::from(y.year), y.r_cumulative))
                .collect();
            if points.is_empty() {
                continue;
            }
            let marker = move |p: (f64, f64)| -> DynElement<SVGBackend, (f64, f64)> {
                match basis {
                    Basis::Recorded => Circle::new(p, 5, color.filled()).into_dyn(),
                    Basis::Assumed => Circle::new(p, 4, color.stroke_width(2)).into_dyn(),
                    Basis::Projected => TriangleMarker::new(p, 5, color.filled()).into_dyn(),
                }
            };
            chart
                .draw_series(points.into_iter().map(marker))
                .map_err(draw_err)?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
        }
        for (y, label, color) in [
            (R_LOW, "R = 0.8 (moderate)", ACTION),
            (R_HIGH, "R = 1.2 (high)", LIMIT),
        ] {
            chart
                .draw_series(LineSeries::new([(x0, y), (x1, y)], color.stroke_width(2)))
                .map_err(draw_err)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}
