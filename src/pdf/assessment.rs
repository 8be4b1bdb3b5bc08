//! The assessment report: the recording, the exposure and subject, the headline figures with their classes,
//! the per-axis tables, the plots, the conventions and methods with their standards' clauses.

use super::format::{Tone, class_label, code, int, num, opt_num};
use super::layout::{Align, BLACK, Cell, Column, Flow, Rgb, Style};
use super::{Paper, PdfError, fonts::FONTS, render::render};
use crate::plots::{self, PlotSource};
use spinedose_core::decimate::SeriesPoints;
use spinedose_core::iso2631_5_2018::Constants2018;
use spinedose_core::profile::{Source, SubjectSources};
use spinedose_core::report::Report;
use std::sync::Arc;

/// What the report says about the recording besides what the report itself holds.
#[derive(Clone, Debug, Default)]
pub struct RecordingInfo {
    /// The stored recording's id (the API), none for the command line.
    pub recording_id: Option<String>,
    pub file_name: Option<String>,
    pub operator: Option<String>,
    /// The machine (the recording's `vehicle_id`).
    pub machine: Option<String>,
    /// When it was measured (the label, else the file's first timestamp).
    pub measured_at: Option<String>,
    /// Format and units as decoded (`csv`, `m/s2`).
    pub format: String,
    pub units: String,
    /// The source columns read as x, y, z.
    pub channels: Vec<String>,
    /// SHA-256 (hex) of the input and what it is the hash of.
    pub content_sha256: Option<String>,
    pub hash_of: String,
}

/// A plot for the report: its caption and its SVG, or why there is none.
pub struct Figure {
    pub name: &'static str,
    pub caption: &'static str,
    pub svg: Result<String, String>,
}

/// Every plot of [`plots::PLOTS`] for a report: series plots from `series` (named by signal).
pub fn figures(
    report: &Report,
    constants: &Constants2018,
    series: &[(&str, SeriesPoints)],
) -> Vec<Figure> {
    plots::PLOTS
        .iter()
        .map(|&(name, caption)| {
            let svg = match plots::source(name) {
                Some(PlotSource::Series {
                    signal,
                    title,
                    unit,
                }) => match series.iter().find(|(s, _)| *s == signal) {
                    Some((_, points)) => {
                        plots::series_svg(title, unit, points).map_err(|e| e.to_string())
                    }
                    None => Err("the model series was not kept".to_owned()),
                },
                Some(PlotSource::Report) => {
                    plots::report_svg(name, report, constants).map_err(|e| e.to_string())
                }
                None => Err("no such plot".to_owned()),
            };
            Figure { name, caption, svg }
        })
        .collect()
}

/// Everything an assessment report shows.
pub struct AssessmentDocument<'a> {
    pub report: &'a Report,
    pub recording: &'a RecordingInfo,
    pub figures: Vec<Figure>,
    /// The assessment's id and when it was created (the API), none for the command line.
    pub assessment_id: Option<String>,
    pub assessed_at: Option<String>,
    /// When the document is produced (shown under the title).
    pub generated_at: String,
}

pub(super) fn tone_color(tone: Tone) -> Rgb {
    match tone {
        Tone::Ok => (0, 120, 50),
        Tone::Warn => (180, 100, 0),
        Tone::Bad => (190, 20, 20),
        Tone::None => BLACK,
    }
}

pub(super) fn or_dash(v: &Option<String>) -> String {
    v.clone()
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "—".into())
}

/// `value unit`, or "—".
pub(super) fn with_unit(value: Option<f64>, unit: &str) -> String {
    match value {
        Some(v) if unit.is_empty() => num(v),
        Some(v) => format!("{} {unit}", num(v)),
        None => "—".into(),
    }
}

/// One headline figure: the dashboard's cards (`static/result.js`, `headline`).
pub struct Headline {
    pub title: &'static str,
    pub value: Option<f64>,
    pub unit: &'static str,
    /// The contract class code (`high`, `above_action`), if the figure has one.
    pub class: Option<String>,
    pub note: String,
}

/// The headline figures of a report, in the dashboard's order.
pub fn headline(report: &Report) -> Vec<Headline> {
    let iso1 = report.iso2631_1.as_ref();
    let iso5 = report.iso2631_5.as_ref();
    let iso18 = report.iso2631_5_2018.as_ref();
    let spine = report.spine.as_ref();
    let irf = report.irf.as_ref();
    let limits = |profile: &str| match profile {
        "de" => "German limits (de)".to_owned(),
        "eu" | "" => "EU 2002/44/EC".to_owned(),
        other => format!("{other} limits"),
    };
    let sex = iso18
        .map(|s| format!("reference {}", s.sex))
        .unwrap_or_default();
    vec![
        Headline {
            title: "Daily compressive dose S_ed",
            value: iso5.map(|s| s.s_ed_mpa),
            unit: "MPa",
            class: iso5.map(|s| code(&s.s_ed_risk)),
            note: "ISO 2631-5:2004 Annex B".into(),
        },
        Headline {
            title: "Risk factor R (2004)",
            value: iso5.map(|s| s.r),
            unit: "",
            class: iso5.map(|s| code(&s.r_risk)),
            note: "ISO 2631-5:2004 eq. (4), at the end of the exposure years".into(),
        },
        Headline {
            title: "Daily compressive stress S_d (2018)",
            value: iso18.map(|s| s.s_d_mpa),
            unit: "MPa",
            class: None,
            note: iso18.map_or_else(String::new, |s| {
                format!(
                    "ISO 2631-5:2018 Annex C, {sex}; {}",
                    if code(&s.regime) == "severe" {
                        "severe regime"
                    } else {
                        "less severe regime (clause 5 as an approximation)"
                    }
                )
            }),
        },
        Headline {
            title: "Risk factor R (2018)",
            value: iso18.map(|s| s.r),
            unit: "",
            class: iso18.map(|s| code(&s.r_risk)),
            note: format!("ISO 2631-5:2018 Annex C, {sex}, at the end of the exposure years"),
        },
        Headline {
            title: "Injury probability P (2018)",
            value: iso18.map(|s| s.p_injury * 100.0),
            unit: "%",
            class: iso18.map(|s| code(&s.r_risk)),
            note: format!("ISO 2631-5:2018 Annex C Weibull, {sex}"),
        },
        Headline {
            title: "Daily exposure A(8)",
            value: iso1.map(|s| s.a8_ms2),
            unit: "m/s²",
            class: iso1.map(|s| code(&s.eu_2002_44.a8)),
            note: iso1.map_or_else(String::new, |s| {
                format!("dominant axis {}; {}", s.a8_axis, limits(&s.profile))
            }),
        },
        Headline {
            title: "Daily VDV",
            value: iso1.map(|s| s.vdv_daily_ms175),
            unit: "m/s¹·⁷⁵",
            class: iso1.map(|s| code(&s.eu_2002_44.vdv)),
            note: iso1.map_or_else(String::new, |s| {
                format!("dominant axis {}; {}", s.vdv_axis, limits(&s.profile))
            }),
        },
        Headline {
            title: "Max L5/S1 force",
            value: spine.map(|s| s.l5s1_force_n.max),
            unit: "N",
            class: None,
            note: spine.map_or_else(String::new, |s| {
                format!(
                    "4-body model; static {} N, at t = {} s",
                    num(s.l5s1_force_n.static_n),
                    num(s.l5s1_force_n.t_max_s)
                )
            }),
        },
        Headline {
            title: "Max injury risk factor",
            value: irf.and_then(|i| i.model.as_ref()).map(|m| m.max_percent),
            unit: "%",
            class: None,
            note: irf.map_or_else(String::new, |i| {
                let peaks = i
                    .model
                    .as_ref()
                    .map_or_else(|| "—".into(), |m| int(m.peaks_above_30 as f64));
                format!(
                    "Ayari et al.; {peaks} peaks above 30 %; ultimate strength {} MPa",
                    num(i.sigma_u_mpa)
                )
            }),
        },
    ]
}

/// The PDF of an assessment on `paper`.
pub fn render_assessment(doc: &AssessmentDocument, paper: Paper) -> Result<Vec<u8>, PdfError> {
    let (width, height) = paper.size_pt();
    let report = doc.report;
    let mut flow = Flow::new(width, height);
    let mut subtitle = vec![report.software.clone()];
    if let Some(id) = &doc.assessment_id {
        subtitle.push(format!("assessment {id}"));
    }
    if let Some(at) = &doc.assessed_at {
        subtitle.push(format!("assessed {at}"));
    }
    subtitle.push(format!("generated {}", doc.generated_at));
    flow.title(
        "Seat vibration and lower-back risk: assessment report",
        &subtitle.join(" · "),
    );

    recording_section(&mut flow, report, doc.recording);
    exposure_section(&mut flow, report);
    headline_section(&mut flow, report);
    iso2631_1_section(&mut flow, report);
    iso2631_5_section(&mut flow, report);
    iso2631_5_2018_section(&mut flow, report);
    spine_section(&mut flow, report);
    figures_section(&mut flow, &doc.figures)?;
    methods_section(&mut flow, report);

    let hash = doc
        .recording
        .content_sha256
        .as_deref()
        .map(|h| format!(" · SHA-256 {}…", h.get(..16).unwrap_or(h)))
        .unwrap_or_default();
    let footer = format!("{}{hash}", report.software);
    render(
        width,
        height,
        flow.finish(&footer),
        "Seat vibration and lower-back risk: assessment report",
        &report.software,
    )
}

fn recording_section(flow: &mut Flow, report: &Report, rec: &RecordingInfo) {
    let input = &report.input;
    flow.heading("Recording");
    let channels = if rec.channels.is_empty() {
        "x, y, z".to_owned()
    } else {
        ["x", "y", "z"]
            .iter()
            .zip(&rec.channels)
            .map(|(axis, column)| format!("{axis} ← {column}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let o = &input.offsets_removed_ms2;
    let mut rows = vec![
        ("File", or_dash(&rec.file_name)),
        ("Operator", or_dash(&rec.operator)),
        ("Machine", or_dash(&rec.machine)),
        ("Measured", or_dash(&rec.measured_at)),
        ("Format", format!("{}, {}", rec.format, rec.units)),
        ("Channels", channels),
        ("Sample rate", format!("{} Hz", num(input.sample_rate_hz))),
        ("Samples", int(input.samples as f64)),
        ("Duration", format!("{} s", num(input.duration_s))),
        (
            "Offsets removed",
            format!(
                "x {}, y {}, z {} m/s² (gravity removal: {})",
                num(o.x),
                num(o.y),
                num(o.z),
                input.gravity_removal
            ),
        ),
    ];
    if let Some(id) = &rec.recording_id {
        rows.insert(0, ("Recording id", id.clone()));
    }
    rows.push((
        "Content hash",
        match &rec.content_sha256 {
            Some(h) => format!("SHA-256 of {}: {h}", rec.hash_of),
            None => format!("not stored for {}", rec.hash_of),
        },
    ));
    flow.facts(&rows);
    flow.space(4.0);
    if input.warnings.is_empty() {
        flow.paragraph("Warnings: none.", Style::BODY);
    } else {
        flow.paragraph("Warnings:", Style::LABEL);
        for w in &input.warnings {
            flow.bullet(&format!("{} ({})", w.message, w.code), Style::BODY);
        }
    }
}

fn exposure_section(flow: &mut Flow, report: &Report) {
    let e = &report.exposure;
    // Where each figure came from, after it: a signer sees which are the person's own.
    let source = report.subject.as_ref().map(|s| s.source);
    let from = |pick: fn(&SubjectSources) -> Source| match source.map(|s| pick(&s)) {
        Some(Source::Request) => " (given)",
        Some(Source::Operator) => " (operator's profile)",
        Some(Source::Default) => " (default)",
        None => "",
    };
    flow.heading("Exposure and subject");
    flow.facts(&[
        ("Daily exposure", format!("{} h", num(e.daily_exposure_h))),
        (
            "Days per year",
            format!("{}{}", num(e.days_per_year), from(|s| s.days_per_year)),
        ),
        (
            "Age at start",
            format!(
                "{} years{}",
                num(e.age_start_years),
                from(|s| s.age_start_years)
            ),
        ),
        (
            "Years of exposure",
            format!(
                "{}{}",
                num(f64::from(e.exposure_years)),
                from(|s| s.exposure_years)
            ),
        ),
        (
            "Age",
            format!("{} years{}", num(e.age_years), from(|s| s.age_years)),
        ),
        (
            "Body mass",
            format!("{} kg{}", num(e.body_mass_kg), from(|s| s.body_mass_kg)),
        ),
        ("Sex", format!("{}{}", e.sex, from(|s| s.sex))),
        ("Activity", or_dash(&e.activity)),
    ]);
}

fn headline_section(flow: &mut Flow, report: &Report) {
    flow.heading("Headline figures");
    let columns = [
        Column {
            title: "Quantity",
            share: 2.3,
            align: Align::Left,
        },
        Column {
            title: "Value",
            share: 1.4,
            align: Align::Right,
        },
        Column {
            title: "Class",
            share: 2.3,
            align: Align::Left,
        },
        Column {
            title: "Basis",
            share: 3.0,
            align: Align::Left,
        },
    ];
    let rows = headline(report)
        .into_iter()
        .map(|h| {
            let (class, tone) = match (&h.class, h.value) {
                (_, None) => ("Not computed for this recording", Tone::None),
                (Some(c), Some(_)) => class_label(c),
                (None, Some(_)) => ("", Tone::None),
            };
            vec![
                Cell::from(h.title),
                Cell {
                    text: with_unit(h.value, h.unit),
                    color: BLACK,
                    bold: true,
                },
                Cell {
                    text: class.to_owned(),
                    color: tone_color(tone),
                    bold: tone != Tone::None,
                },
                Cell {
                    text: h.note,
                    color: super::layout::GREY,
                    bold: false,
                },
            ]
        })
        .collect();
    flow.table(&columns, rows);
}

/// A quantity × axis table (x fore-aft, y lateral, z vertical).
fn axis_table(flow: &mut Flow, rows: Vec<(String, [String; 3])>) {
    let columns = [
        Column {
            title: "Quantity",
            share: 2.6,
            align: Align::Left,
        },
        Column {
            title: "x (fore-aft)",
            share: 1.0,
            align: Align::Right,
        },
        Column {
            title: "y (lateral)",
            share: 1.0,
            align: Align::Right,
        },
        Column {
            title: "z (vertical)",
            share: 1.0,
            align: Align::Right,
        },
    ];
    let rows = rows
        .into_iter()
        .map(|(label, [x, y, z])| vec![Cell::from(label), x.into(), y.into(), z.into()])
        .collect();
    flow.table(&columns, rows);
}

fn iso2631_1_section(flow: &mut Flow, report: &Report) {
    flow.heading("ISO 2631-1:1997 and Directive 2002/44/EC, per axis");
    let Some(iso1) = &report.iso2631_1 else {
        flow.paragraph(
            "Not computed for this recording (see the warnings).",
            Style::BODY,
        );
        return;
    };
    let a = &iso1.axes;
    let row = |label: &str, f: &dyn Fn(&spinedose_core::iso2631_1::AxisExposure) -> String| {
        (label.to_owned(), [f(&a.x), f(&a.y), f(&a.z)])
    };
    axis_table(
        flow,
        vec![
            row("Weighting", &|e| e.weighting.to_string()),
            row("Multiplying factor k (health)", &|e| num(e.k)),
            row("Weighted r.m.s. a_w (m/s², without k)", &|e| num(e.a_w_ms2)),
            row("Crest factor", &|e| opt_num(e.crest_factor)),
            row("MTVV (m/s²)", &|e| opt_num(e.mtvv_ms2)),
            row("VDV (m/s¹·⁷⁵, without k)", &|e| num(e.vdv_ms175)),
            row("A(8) (m/s², with k)", &|e| num(e.a8_ms2)),
            row("Daily VDV (m/s¹·⁷⁵, with k)", &|e| {
                num(e.vdv_daily_ms175)
            }),
            row("HSE exposure points", &|e| num(e.hse_points)),
            row("Time to the action value (h)", &|e| {
                opt_num(e.time_to_action_h)
            }),
            row("Time to the limit value (h)", &|e| {
                opt_num(e.time_to_limit_h)
            }),
        ],
    );
    let t = &iso1.thresholds;
    flow.space(3.0);
    flow.paragraph(
        &format!(
            "Vector sum {} m/s² · HSE exposure points {} · thresholds {} ({}): A(8) action {} / limit {} m/s² on z, VDV action {} / limit {} m/s¹·⁷⁵ on z.",
            num(iso1.vector_sum_ms2),
            num(iso1.hse_points),
            iso1.profile,
            t.source,
            num(t.a8_action_ms2.z),
            num(t.a8_limit_ms2.z),
            num(t.vdv_action_ms175.z),
            num(t.vdv_limit_ms175.z),
        ),
        Style::SMALL,
    );
}

fn iso2631_5_section(flow: &mut Flow, report: &Report) {
    flow.heading("ISO 2631-5:2004, per axis");
    let Some(iso5) = &report.iso2631_5 else {
        flow.paragraph(
            "Not computed for this recording (see the warnings).",
            Style::BODY,
        );
        return;
    };
    let a = &iso5.axes;
    let row = |label: &str, f: &dyn Fn(&spinedose_core::iso2631_5::AxisDose) -> String| {
        (label.to_owned(), [f(&a.x), f(&a.y), f(&a.z)])
    };
    axis_table(
        flow,
        vec![
            row("Peaks counted", &|d| int(d.peaks as f64)),
            row("Largest peak A_ik (m/s²)", &|d| num(d.max_peak_ms2)),
            row("Acceleration dose D_k (m/s²)", &|d| num(d.dose_ms2)),
            row("Daily dose D_kd (m/s²)", &|d| num(d.daily_dose_ms2)),
        ],
    );
    flow.space(3.0);
    flow.paragraph(
        &format!(
            "S_ed {} MPa ({}) · R {} ({}) after {} years · t_m {} s scaled to t_d {} s.",
            num(iso5.s_ed_mpa),
            class_label(&code(&iso5.s_ed_risk)).0,
            num(iso5.r),
            class_label(&code(&iso5.r_risk)).0,
            iso5.r_by_year.len(),
            num(iso5.measured_s),
            num(iso5.daily_exposure_s),
        ),
        Style::SMALL,
    );
}

fn iso2631_5_2018_section(flow: &mut Flow, report: &Report) {
    flow.heading("ISO 2631-5:2018 (vertical axis)");
    let Some(s) = &report.iso2631_5_2018 else {
        flow.paragraph(
            "Not computed for this recording (see the warnings).",
            Style::BODY,
        );
        return;
    };
    let mut rows = vec![
        ("Regime (clause 4)", code(&s.regime).replace('_', " ")),
        ("Reference subject (Annex C)", s.sex.to_string()),
        ("Positive peaks", int(s.peaks as f64)),
        ("D_z (clause 5.3)", format!("{} m/s²", num(s.d_z_ms2))),
        ("D_zd (clause 5.3)", format!("{} m/s²", num(s.d_zd_ms2))),
        ("S_d (Annex C)", format!("{} MPa", num(s.s_d_mpa))),
        ("S_stat (Annex C)", format!("{} MPa", num(s.s_stat_mpa))),
        (
            "R (Annex C)",
            format!("{} ({})", num(s.r), class_label(&code(&s.r_risk)).0),
        ),
        (
            "Injury probability P",
            format!("{} %", num(s.p_injury * 100.0)),
        ),
        ("Constants", s.constants_source.clone()),
    ];
    if let Some(note) = &s.regime_note {
        rows.push(("Regime note", note.clone()));
    }
    flow.facts(&rows);
}

fn spine_section(flow: &mut Flow, report: &Report) {
    flow.heading("Spine model and injury risk factor");
    if let Some(s) = &report.spine {
        let freqs: Vec<String> = s.natural_frequencies_hz.iter().map(|f| num(*f)).collect();
        let force = |f: &spinedose_core::spine::ForceSummary| {
            format!(
                "static {} N, max {} N at t = {} s, min {} N",
                num(f.static_n),
                num(f.max),
                num(f.t_max_s),
                num(f.min)
            )
        };
        flow.facts(&[
            (
                "Model",
                format!(
                    "{}; body mass {} kg ({} scaling)",
                    s.model,
                    num(s.body_mass_kg),
                    s.mass_scaling
                ),
            ),
            (
                "Integration",
                format!(
                    "{}, step {} s; {} seat contact",
                    s.integrator,
                    num(s.step_s),
                    s.contact
                ),
            ),
            ("Natural frequencies", format!("{} Hz", freqs.join(", "))),
            ("Seat force", force(&s.seat_force_n)),
            ("L5/S1 force", force(&s.l5s1_force_n)),
            (
                "Seat contact lost",
                format!("{} s", num(s.seat_contact_lost_s)),
            ),
        ]);
    } else {
        flow.paragraph("Spine model: not computed for this recording.", Style::BODY);
    }
    if let Some(i) = &report.irf {
        let mut rows = vec![
            (
                "Ultimate strength σ_u",
                format!(
                    "{} MPa at age {} (bone density {} g/cm³)",
                    num(i.sigma_u_mpa),
                    num(i.age_years),
                    num(i.density_g_cm3)
                ),
            ),
            (
                "IRF, seat route",
                format!(
                    "{} % at the seat peak {} m/s² (A_30 {} m/s²)",
                    num(i.seat.percent),
                    num(i.seat.peak_acceleration_ms2),
                    num(i.seat.a30_ms2)
                ),
            ),
        ];
        if let Some(m) = &i.model {
            rows.push((
                "IRF, model route",
                format!(
                    "max {} % ({} MPa); {} peaks above 30 %, {} s above",
                    num(m.max_percent),
                    num(m.max_stress_mpa),
                    int(m.peaks_above_30 as f64),
                    num(m.time_above_30_s)
                ),
            ));
        }
        flow.facts(&rows);
    }
}

fn figures_section(flow: &mut Flow, figures: &[Figure]) -> Result<(), PdfError> {
    flow.heading("Plots");
    for figure in figures {
        let svg = figure.svg.as_deref().map_err(String::as_str);
        svg_figure(flow, figure.name, figure.caption, svg)?;
    }
    Ok(())
}

/// One plot drawn as vectors with its caption, or a line saying why there is none.
pub(super) fn svg_figure(
    flow: &mut Flow,
    name: &str,
    caption: &str,
    svg: Result<&str, &str>,
) -> Result<(), PdfError> {
    match svg {
        Ok(svg) => {
            let options = usvg::Options {
                fontdb: Arc::clone(&FONTS.svg_fonts),
                font_family: "DejaVu Sans".into(),
                ..usvg::Options::default()
            };
            let tree = usvg::Tree::from_str(svg, &options)
                .map_err(|e| PdfError::Svg(format!("{name}: {e}")))?;
            flow.figure(Arc::new(tree), caption);
        }
        Err(why) => flow.paragraph(&format!("{caption}: no plot ({why})."), Style::SMALL),
    }
    Ok(())
}

fn methods_section(flow: &mut Flow, report: &Report) {
    flow.heading("Conventions and methods");
    let mut items: Vec<String> = vec![
        format!(
            "Conditioning: each axis' whole-record mean is removed first ({}); ISO 2631-5:2004 runs on the signal resampled to exactly 160 Hz by an anti-aliased polyphase FIR; ISO 2631-1 runs at the record's rate (records between 160 Hz and 1 kHz are first upsampled to 1 kHz). g = 9.80665 m/s².",
            report.input.gravity_removal
        ),
        "ISO 2631-1:1997: frequency weightings Wd (x, y) and Wk (z) of Annex A realised as ISO 8041-1 filters; weighted r.m.s. a_w eq. (1); crest factor 6.2.1; MTVV eq. (2)/(3) and the exponential running r.m.s. eq. (4), τ = 1 s (6.3.1); VDV eq. (5); multiplying factors k of 7.2.3 (1.4, 1.4, 1.0); the additional methods' ratios eq. (9) and (10) (6.3.3); the health guidance caution zones of Annex B.".into(),
        "Directive 2002/44/EC: A_j(8) = k_j a_wj (T_exp / 8 h)^½ and the daily VDV k_j VDV_j (T_exp / T_meas)^¼ per axis, the daily value being the highest axis (Annex A.1), judged against the exposure action and limit values of Art. 3.".into(),
        "ISO 2631-5:2004: spinal response by the x/y single-degree-of-freedom models and the z recurrent neural network at 160 Hz; acceleration dose D_k eq. (1) from the peaks of the response; daily dose D_kd = D_k (t_d / t_m)^(1/6) eq. (2); daily compressive dose S_ed eq. (3); risk factor R eq. (4) with S_ui = 6.75 − 0.066 (b + i) MPa; the classes of Annex B.".into(),
        "ISO 2631-5:2018: clause 4 regime; the clause 5.2 seat-to-spine transfer function on z at the record's rate; positive peaks, D_z and D_zd (clause 5.3); S_d, S_stat, R and the Weibull injury probability P of Annex C for the reference male or female. Its constants come from public secondary sources (the standard was not consulted).".into(),
        "4-body spine model: pelvis, lower torso, upper torso, head/neck with the Boileau & Rakheja (1998) parameters scaled to the body mass; the buttock–seat contact force and the L5/S1 compression force (static + dynamic).".into(),
        "Injury risk factor (Ayari et al.): σ_u(age) from bone density; IRF = stress / σ_u in %, 30 % the endurance limit; the seat route from the seat peak, the model route from the L5/S1 force.".into(),
        "Figures are printed to three significant figures, as on the dashboard.".into(),
    ];
    if let Some(iso5) = &report.iso2631_5 {
        let c = &iso5.conventions;
        items.push(format!(
            "ISO 2631-5:2004 as computed: {}; {}; initial state {}; {}.",
            c.peak_rule, c.coefficients, c.initial_state, c.dose_scaling
        ));
    }
    if let Some(s) = &report.iso2631_5_2018 {
        let c = &s.conventions;
        items.push(format!(
            "ISO 2631-5:2018 as computed: {}; {}; {}; regime rule: {}; class rule: {}.",
            c.peak_rule, c.transfer_function, c.dose_scaling, c.regime_rule, c.r_risk_rule
        ));
    }
    if let Some(i) = &report.irf {
        for a in &i.assumptions {
            items.push(format!("IRF assumption: {a}"));
        }
    }
    for item in items {
        flow.bullet(&item, Style::BODY);
    }
}
