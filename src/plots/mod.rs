//! The SVG plots of an assessment (plotters), as pure functions of the report and the model's stored
//! series: the API serves them (`src/http/plots.rs`) and the PDF report embeds the same SVGs as vectors.

/// The floor and head channels' plots: transmissibilities and the head overlay.
pub mod channels;
/// An operator's plots: days and working life.
pub mod operator;

use plotters::prelude::*;
use spinedose_core::decimate::SeriesPoints;
use spinedose_core::irf::ENDURANCE_LIMIT_PERCENT;
use spinedose_core::iso2631_5::risk::{R_HIGH, R_LOW};
use spinedose_core::iso2631_5_2018::{Constants2018, r_at_probability};
use spinedose_core::report::Report;

/// Every plot, in the order the dashboard and the PDF show them: name, caption.
pub const PLOTS: [(&str, &str); 6] = [
    ("seat_acceleration", "Seat acceleration"),
    ("l5s1_force", "L5/S1 compressive force (spine model)"),
    ("seat_force", "Seat contact force (spine model)"),
    (
        "r_by_year",
        "Risk factor R by year of exposure (ISO 2631-5:2004)",
    ),
    (
        "r_by_year_2018",
        "Risk factor R by year of exposure, with injury probability levels (ISO 2631-5:2018)",
    ),
    ("irf_curve", "Injury risk factor (Ayari)"),
];

/// What a plot is drawn from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlotSource {
    /// A stored model series (its signal name), with the plot's title and unit.
    Series {
        signal: &'static str,
        title: &'static str,
        unit: &'static str,
    },
    /// The report alone.
    Report,
}

/// Why a plot could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("no plot of this name")]
    UnknownPlot,
    /// The report section the plot is drawn from is null for this recording.
    #[error("the report's {0} section is null for this recording")]
    Section(&'static str),
    #[error("plotting failed: {0}")]
    Draw(String),
}

/// What plot `name` is drawn from, or `None` for an unknown name.
pub fn source(name: &str) -> Option<PlotSource> {
    let series = |signal, title, unit| {
        Some(PlotSource::Series {
            signal,
            title,
            unit,
        })
    };
    match name {
        "seat_acceleration" => series("seat_z", "Seat acceleration z", "m/s²"),
        "l5s1_force" => series("l5s1_force", "L5/S1 force", "N"),
        "seat_force" => series("seat_force", "Seat force", "N"),
        "r_by_year" | "r_by_year_2018" | "irf_curve" => Some(PlotSource::Report),
        name if channels::is_channel_plot(name) => Some(PlotSource::Report),
        _ => None,
    }
}

/// A horizontal reference line: value, label, colour.
pub struct Band<'a> {
    pub y: f64,
    pub label: &'a str,
    pub color: RGBColor,
}

/// A time-series plot of stored model points.
pub fn series_svg(title: &str, unit: &str, series: &SeriesPoints) -> Result<String, PlotError> {
    let points: Vec<(f64, f64)> = series
        .t_s
        .iter()
        .zip(&series.values)
        .map(|(&t, &v)| (t, f64::from(v)))
        .collect();
    line_svg(title, "t (s)", unit, &points, &[])
}

/// A plot drawn from the report alone: `r_by_year`, `r_by_year_2018` or `irf_curve`.
pub fn report_svg(
    name: &str,
    report: &Report,
    constants: &Constants2018,
) -> Result<String, PlotError> {
    match name {
        "r_by_year" => {
            let section = report
                .iso2631_5
                .as_ref()
                .ok_or(PlotError::Section("iso2631_5"))?;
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
        }
        "r_by_year_2018" => r_by_year_2018_svg(report, constants),
        name if channels::is_channel_plot(name) => channels::channel_svg(name, report),
        "irf_curve" => {
            let curve = report
                .irf
                .as_ref()
                .map(|irf| &irf.seat.curve)
                .filter(|c| !c.is_empty())
                .ok_or(PlotError::Section("irf"))?;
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
        _ => Err(PlotError::UnknownPlot),
    }
}

/// ISO 2631-5:2018's R by year with the R of 10 / 50 / 90 % injury probability for the report's sex.
fn r_by_year_2018_svg(report: &Report, constants: &Constants2018) -> Result<String, PlotError> {
    let section = report
        .iso2631_5_2018
        .as_ref()
        .ok_or(PlotError::Section("iso2631_5_2018"))?;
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
    line_svg(
        &format!(
            "ISO 2631-5:2018 risk factor R by exposure year ({})",
            section.sex
        ),
        "year",
        "R",
        &points,
        &bands,
    )
}

/// The x range of `curves` and their y range with `extra_y` (reference lines) and 5 % padding; a unit
/// range where there is nothing to span.
pub(crate) fn ranges(
    curves: &[&[(f64, f64)]],
    extra_y: &[f64],
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let all = || curves.iter().flat_map(|c| c.iter());
    let span = |values: &mut dyn Iterator<Item = f64>| {
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
    };
    let (mut x0, mut x1) = span(&mut all().map(|p| p.0));
    let (mut y0, mut y1) = span(&mut all().map(|p| p.1).chain(extra_y.iter().copied()));
    if !(x0.is_finite() && x1.is_finite()) {
        (x0, x1) = (0.0, 1.0);
    } else if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if !(y0.is_finite() && y1.is_finite()) {
        (y0, y1) = (0.0, 1.0);
    }
    let pad = ((y1 - y0) * 0.05).max(1e-9);
    (x0..x1, (y0 - pad)..(y1 + pad))
}

/// A 900 × 420 line plot with optional horizontal reference lines and their legend.
pub fn line_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64)],
    bands: &[Band],
) -> Result<String, PlotError> {
    let draw = |e: &dyn std::fmt::Display| PlotError::Draw(e.to_string());
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw(&e))?;
        let bands_y: Vec<f64> = bands.iter().map(|b| b.y).collect();
        let (xs, ys) = ranges(&[points], &bands_y);
        let (x0, x1) = (xs.start, xs.end);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(xs, ys)
            .map_err(|e| draw(&e))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .map_err(|e| draw(&e))?;
        chart
            .draw_series(LineSeries::new(points.iter().copied(), &BLUE))
            .map_err(|e| draw(&e))?;
        for band in bands {
            let color = band.color;
            chart
                .draw_series(LineSeries::new(
                    [(x0, band.y), (x1, band.y)],
                    color.stroke_width(2),
                ))
                .map_err(|e| draw(&e))?
                .label(band.label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color));
        }
        if !bands.is_empty() {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| draw(&e))?;
        }
        root.present().map_err(|e| draw(&e))?;
    }
    Ok(svg)
}
