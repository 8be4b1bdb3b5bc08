//! The plots of the floor and head channels: the floor-to-seat transmissibility with its coherence, the
//! measured seat-to-head transmissibility against the model's, and the measured head acceleration against
//! the model's prediction around the largest shock. Drawn from the report alone.

use super::PlotError;
use plotters::prelude::*;
use spinedose_core::report::Report;

/// The plots that exist only for recordings with those channels: name, caption.
pub const CHANNEL_PLOTS: [(&str, &str); 3] = [
    (
        "seat_transmissibility",
        "Floor-to-seat transmissibility and coherence (seat isolation)",
    ),
    (
        "head_transmissibility",
        "Seat-to-head transmissibility: measured and the spine model",
    ),
    (
        "head_overlay",
        "Head acceleration around the largest shock: measured and predicted",
    ),
];

/// Whether `name` is one of [`CHANNEL_PLOTS`].
pub fn is_channel_plot(name: &str) -> bool {
    CHANNEL_PLOTS.iter().any(|(n, _)| *n == name)
}

/// One named curve.
struct Curve<'a> {
    label: &'a str,
    color: RGBColor,
    points: Vec<(f64, f64)>,
}

/// Plot `name` of [`CHANNEL_PLOTS`] from the report.
pub fn channel_svg(name: &str, report: &Report) -> Result<String, PlotError> {
    match name {
        "seat_transmissibility" => {
            let s = report
                .seat_isolation
                .as_ref()
                .ok_or(PlotError::Section("seat_isolation"))?;
            let title = match s.resonance_hz {
                Some(f) => format!(
                    "Floor-to-seat transmissibility (SEAT {:.0} %, resonance {f:.2} Hz)",
                    s.seat_value_percent
                ),
                None => format!(
                    "Floor-to-seat transmissibility (SEAT {:.0} %)",
                    s.seat_value_percent
                ),
            };
            curves_svg(
                &title,
                "frequency (Hz)",
                "|T|, coherence",
                &[
                    Curve {
                        label: "|T| floor to seat",
                        color: BLUE,
                        points: s
                            .transmissibility
                            .iter()
                            .map(|p| (p.f_hz, p.modulus))
                            .collect(),
                    },
                    Curve {
                        label: "coherence γ²",
                        color: RGBColor(150, 150, 150),
                        points: s
                            .transmissibility
                            .iter()
                            .map(|p| (p.f_hz, p.coherence))
                            .collect(),
                    },
                ],
            )
        }
        "head_transmissibility" => {
            let v = report
                .validation
                .as_ref()
                .ok_or(PlotError::Section("validation"))?;
            let t = &v.head_z.transmissibility;
            curves_svg(
                "Seat-to-head transmissibility",
                "frequency (Hz)",
                "|T|",
                &[
                    Curve {
                        label: "measured |H1|",
                        color: BLUE,
                        points: t.iter().map(|p| (p.f_hz, p.measured)).collect(),
                    },
                    Curve {
                        label: "4-body model |T_3|",
                        color: RED,
                        points: t.iter().map(|p| (p.f_hz, p.model)).collect(),
                    },
                ],
            )
        }
        "head_overlay" => {
            let v = report
                .validation
                .as_ref()
                .ok_or(PlotError::Section("validation"))?;
            let w = &v.head_z_window;
            let at = |i: usize| w.start_s + i as f64 * w.step_s;
            curves_svg(
                &format!(
                    "Head acceleration z (correlation {:.2})",
                    v.head_z.correlation
                ),
                "t (s)",
                "m/s²",
                &[
                    Curve {
                        label: "measured",
                        color: BLUE,
                        points: w
                            .measured_ms2
                            .iter()
                            .enumerate()
                            .map(|(i, &a)| (at(i), f64::from(a)))
                            .collect(),
                    },
                    Curve {
                        label: "predicted (model)",
                        color: RED,
                        points: w
                            .predicted_ms2
                            .iter()
                            .enumerate()
                            .map(|(i, &a)| (at(i), f64::from(a)))
                            .collect(),
                    },
                ],
            )
        }
        _ => Err(PlotError::UnknownPlot),
    }
}

/// A 900 × 420 plot of several curves with a legend.
fn curves_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
) -> Result<String, PlotError> {
    let draw = |e: &dyn std::fmt::Display| PlotError::Draw(e.to_string());
    let points: Vec<&[(f64, f64)]> = curves.iter().map(|c| c.points.as_slice()).collect();
    let (xs, ys) = super::ranges(&points, &[]);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw(&e))?;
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
        for curve in curves {
            let color = curve.color;
            chart
                .draw_series(LineSeries::new(
                    curve.points.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(|e| draw(&e))?
                .label(curve.label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| draw(&e))?;
        root.present().map_err(|e| draw(&e))?;
    }
    Ok(svg)
}
