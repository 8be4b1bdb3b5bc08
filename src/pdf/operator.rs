//! The operator report: who the operator is, the days of a period with their activities, the daily A(8)
//! and VDV against the Directive's action and limit values, and the working-life R year by year.

use super::assessment::{or_dash, svg_figure, tone_color, with_unit};
use super::format::{Tone, class_label, code, int, num};
use super::layout::{Align, Cell, Column, Flow, Style};
use super::{Paper, PdfError, render::render};
use crate::days::DayView;
use crate::plots::operator::{days_svg, working_life_svg};
use crate::store::operators::Operator;
use chrono::NaiveDate;
use spinedose_core::iso2631_1::LimitProfile;
use spinedose_core::working_life::WorkingLife;

const TITLE: &str = "Seat vibration and lower-back risk: operator report";

/// Everything an operator report shows.
pub struct OperatorDocument<'a> {
    pub operator: &'a Operator,
    /// The period asked for (either end open).
    pub from: Option<NaiveDate>,
    pub to: Option<NaiveDate>,
    /// The period's days, oldest first.
    pub days: &'a [DayView],
    /// The working life as of `today`, or why there is none (no birth year, no day with S_ed).
    pub working_life: Result<WorkingLife, String>,
    pub today: NaiveDate,
    /// When the document is produced (shown under the title).
    pub generated_at: String,
}

/// The software that made the document, as in the reports.
const SOFTWARE: &str = concat!("spinedose ", env!("CARGO_PKG_VERSION"));

/// The operator report as PDF bytes.
pub fn render_operator(doc: &OperatorDocument, paper: Paper) -> Result<Vec<u8>, PdfError> {
    let (width, height) = paper.size_pt();
    let mut flow = Flow::new(width, height);
    let who = doc
        .operator
        .profile
        .display_name
        .clone()
        .unwrap_or_else(|| doc.operator.external_id.clone());
    flow.title(
        TITLE,
        &format!(
            "{SOFTWARE} · operator {} · generated {}",
            doc.operator.id, doc.generated_at
        ),
    );
    let limits = LimitProfile::eu();
    operator_section(&mut flow, doc);
    summary_section(&mut flow, doc, &limits);
    days_section(&mut flow, doc.days);
    activities_section(&mut flow, doc.days);
    svg_figure(
        &mut flow,
        "days",
        "Daily A(8) and VDV (highest axis) against the Directive 2002/44/EC action and limit values",
        days_svg(doc.days, &limits)
            .as_deref()
            .map_err(String::as_str),
    )?;
    working_life_section(&mut flow, &doc.working_life)?;
    methods_section(&mut flow, &limits);
    render(
        width,
        height,
        flow.finish(&format!("{SOFTWARE} · {who}")),
        TITLE,
        SOFTWARE,
    )
}

fn period(from: Option<NaiveDate>, to: Option<NaiveDate>) -> String {
    match (from, to) {
        (None, None) => "every recorded day".into(),
        (Some(f), None) => format!("from {f}"),
        (None, Some(t)) => format!("through {t}"),
        (Some(f), Some(t)) => format!("{f} to {t}"),
    }
}

fn operator_section(flow: &mut Flow, doc: &OperatorDocument) {
    let p = &doc.operator.profile;
    flow.heading("Operator");
    let year = |y: Option<i32>| y.map_or_else(|| "—".into(), |y| y.to_string());
    flow.facts(&[
        ("External id", doc.operator.external_id.clone()),
        ("Name", or_dash(&p.display_name)),
        ("Sex", p.sex.map_or_else(|| "—".into(), |s| s.to_string())),
        ("Birth year", year(p.birth_year)),
        ("Exposure since", year(p.exposure_start_year)),
        ("Body mass", with_unit(p.body_mass_kg, "kg")),
        ("Retirement age", format!("{} years", p.retirement_age)),
        ("Working days per year", p.days_per_year.to_string()),
        ("Period", period(doc.from, doc.to)),
        ("Days in the period", int(doc.days.len() as f64)),
    ]);
}

/// The day of the largest `value`, if any day has one.
fn highest(days: &[DayView], value: impl Fn(&DayView) -> Option<f64>) -> Option<(&str, f64)> {
    days.iter()
        .filter_map(|d| value(d).map(|v| (d.date.as_str(), v)))
        .fold(None, |best, (date, v)| match best {
            Some((_, b)) if b >= v => best,
            _ => Some((date, v)),
        })
}

fn summary_section(flow: &mut Flow, doc: &OperatorDocument, limits: &LimitProfile) {
    flow.heading("Summary");
    let days = doc.days;
    // A day's class is the worse of its A(8) and VDV classes.
    let classes = |d: &DayView| {
        d.eu_2002_44
            .as_ref()
            .map(|eu| [code(&eu.a8), code(&eu.vdv)])
            .unwrap_or_default()
    };
    let above_limit = days
        .iter()
        .filter(|d| classes(d).iter().any(|c| c == "above_limit"))
        .count();
    let above_action = days
        .iter()
        .filter(|d| {
            let c = classes(d);
            c.iter().any(|c| c == "above_action") && !c.iter().any(|c| c == "above_limit")
        })
        .count();
    let at = |h: Option<(&str, f64)>, unit: &str| match h {
        Some((date, v)) => format!("{} {unit} on {date}", num(v)),
        None => "—".into(),
    };
    let mut rows = vec![
        (
            "Days above the action value",
            format!(
                "{} of {}, not above the limit value (A(8) > {} m/s² or VDV > {} m/s^1.75)",
                int(above_action as f64),
                int(days.len() as f64),
                num(limits.a8_action_ms2.z),
                num(limits.vdv_action_ms175.z)
            ),
        ),
        (
            "Days above the limit value",
            format!(
                "{} of {} (A(8) > {} m/s² or VDV > {} m/s^1.75)",
                int(above_limit as f64),
                int(days.len() as f64),
                num(limits.a8_limit_ms2.z),
                num(limits.vdv_limit_ms175.z)
            ),
        ),
        (
            "Highest daily A(8)",
            at(highest(days, |d| d.a8_ms2), "m/s²"),
        ),
        (
            "Highest daily VDV",
            at(highest(days, |d| d.vdv_ms175), "m/s^1.75"),
        ),
        (
            "Highest daily S_ed",
            at(highest(days, |d| d.s_ed_mpa), "MPa"),
        ),
    ];
    match &doc.working_life {
        Ok(life) => {
            let (label, _) = class_label(&code(&life.r_risk));
            rows.push((
                "R to date",
                format!("{} (as of {})", num(life.r_to_date), doc.today),
            ));
            rows.push((
                "R at retirement",
                format!(
                    "{} ({}) in {}",
                    num(life.r_at_retirement),
                    label,
                    life.retirement_year
                ),
            ));
        }
        Err(why) => rows.push(("Working-life R", format!("not available: {why}"))),
    }
    flow.facts(&rows);
}

fn class_cell(class: Option<String>) -> Cell {
    match class {
        Some(c) => {
            let (_, tone) = class_label(&c);
            Cell {
                text: c.replace('_', " "),
                color: tone_color(tone),
                bold: tone == Tone::Bad,
            }
        }
        None => Cell::from("—"),
    }
}

fn value_axis(value: Option<f64>, axis: Option<spinedose_core::Axis>) -> String {
    match (value, axis) {
        (Some(v), Some(a)) => format!("{} ({a})", num(v)),
        (Some(v), None) => num(v),
        _ => "—".into(),
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), num)
}

fn days_section(flow: &mut Flow, days: &[DayView]) {
    flow.heading("Days");
    if days.is_empty() {
        flow.paragraph(
            "No day in this period: no done assessment of a recording with `measured_at` in it.",
            Style::BODY,
        );
        return;
    }
    let columns = [
        col("Date", 1.4, Align::Left),
        col("Activities", 1.3, Align::Right),
        col("Hours", 0.9, Align::Right),
        col("A(8) m/s²", 1.4, Align::Right),
        col("VDV m/s^1.75", 1.5, Align::Right),
        col("S_ed MPa", 1.1, Align::Right),
        col("A(8) class", 1.5, Align::Left),
        col("VDV class", 1.5, Align::Left),
    ];
    let rows = days
        .iter()
        .map(|d| {
            vec![
                Cell::from(d.date.as_str()),
                Cell::from(int(d.activities.len() as f64)),
                Cell::from(num(d.duration_h)),
                Cell::from(value_axis(d.a8_ms2, d.a8_axis)),
                Cell::from(value_axis(d.vdv_ms175, d.vdv_axis)),
                Cell::from(opt(d.s_ed_mpa)),
                class_cell(d.eu_2002_44.as_ref().map(|e| code(&e.a8))),
                class_cell(d.eu_2002_44.as_ref().map(|e| code(&e.vdv))),
            ]
        })
        .collect();
    flow.table(&columns, rows);
}

fn col(title: &str, share: f32, align: Align) -> Column<'_> {
    Column {
        title,
        share,
        align,
    }
}

fn activities_section(flow: &mut Flow, days: &[DayView]) {
    if days.is_empty() {
        return;
    }
    flow.heading("Activities");
    let columns = [
        col("Date", 1.5, Align::Left),
        col("Activity", 2.6, Align::Left),
        col("Ref.", 0.7, Align::Right),
        col("Hours", 0.9, Align::Right),
        col("A(8) m/s²", 1.3, Align::Right),
        col("VDV m/s^1.75", 1.5, Align::Right),
        col("S_ed MPa", 1.1, Align::Right),
    ];
    let activities: Vec<_> = days
        .iter()
        .flat_map(|d| d.activities.iter().map(move |a| (d.date.as_str(), a)))
        .collect();
    let rows = activities
        .iter()
        .enumerate()
        .map(|(i, (date, a))| {
            vec![
                Cell::from(*date),
                Cell::from(or_dash(&a.activity)),
                Cell::from(int((i + 1) as f64)),
                Cell::from(num(a.duration_h)),
                Cell::from(opt(a.a8_ms2)),
                Cell::from(opt(a.vdv_ms175)),
                Cell::from(opt(a.s_ed_mpa)),
            ]
        })
        .collect();
    flow.table(&columns, rows);
    // The ids are too long for a column: listed under the table, each whole on its line.
    flow.paragraph("Assessments and recordings by reference:", Style::LABEL);
    for (i, (_, a)) in activities.iter().enumerate() {
        flow.bullet(
            &format!(
                "{}: assessment {}, recording {}",
                i + 1,
                a.assessment_id,
                a.recording_id
            ),
            Style::SMALL,
        );
    }
}

fn working_life_section(
    flow: &mut Flow,
    life: &Result<WorkingLife, String>,
) -> Result<(), PdfError> {
    flow.heading("Working life (ISO 2631-5:2004 R)");
    let life = match life {
        Ok(life) => life,
        Err(why) => {
            flow.paragraph(&format!("No working life: {why}."), Style::BODY);
            return Ok(());
        }
    };
    let (label, _) = class_label(&code(&life.r_risk));
    flow.facts(&[
        (
            "Years",
            format!(
                "{} to {} (born {}, {} working days a year)",
                life.exposure_start_year,
                life.retirement_year,
                life.birth_year,
                num(life.days_per_year)
            ),
        ),
        ("R to date", num(life.r_to_date)),
        ("R at retirement", num(life.r_at_retirement)),
        ("Class", label.to_owned()),
    ]);
    let columns = [
        col("Year", 1.0, Align::Left),
        col("Age", 0.8, Align::Right),
        col("Basis", 1.4, Align::Left),
        col("Recorded days", 1.4, Align::Right),
        col("S̄ MPa", 1.1, Align::Right),
        col("S_u MPa", 1.1, Align::Right),
        col("R so far", 1.1, Align::Right),
    ];
    let rows = life
        .years
        .iter()
        .map(|y| {
            vec![
                Cell::from(y.year.to_string()),
                Cell::from(y.age.to_string()),
                Cell::from(code(&y.basis)),
                Cell::from(int(f64::from(y.recorded_days))),
                Cell::from(num(y.s_ed_mpa)),
                Cell::from(num(y.s_u_mpa)),
                Cell::from(num(y.r_cumulative)),
            ]
        })
        .collect();
    flow.table(&columns, rows);
    svg_figure(
        flow,
        "working-life",
        "R year by year: recorded, assumed and projected years, against R = 0.8 and 1.2",
        working_life_svg(life).as_deref().map_err(String::as_str),
    )?;
    if !life.assumptions.is_empty() {
        flow.paragraph("Assumptions:", Style::LABEL);
        for a in &life.assumptions {
            flow.bullet(a, Style::BODY);
        }
    }
    Ok(())
}

fn methods_section(flow: &mut Flow, limits: &LimitProfile) {
    flow.heading("Conventions and methods");
    let items = [
        "A day is the UTC date of its recordings' measured_at; it combines the latest done assessment of each of that day's recordings, each standing for its activity's duration t_d (exposure.daily_exposure_h).".to_owned(),
        "Directive 2002/44/EC Annex A.1: per axis A_j(8) = √(Σ_i A_j,i(8)²), the day's A(8) the highest axis; VDV_j = (Σ_i VDV_j,i⁴)^¼, highest axis.".to_owned(),
        format!(
            "Exposure action and limit values ({}): A(8) {} and {} m/s², VDV {} and {} m/s^1.75.",
            limits.source,
            num(limits.a8_action_ms2.z),
            num(limits.a8_limit_ms2.z),
            num(limits.vdv_action_ms175.z),
            num(limits.vdv_limit_ms175.z)
        ),
        "ISO 2631-5:2004: per axis D_kd = [Σ_i D_k,i⁶ t_d,i / t_m,i]^(1/6), the day's S_ed from those (eq. 3).".to_owned(),
        "Working life: a calendar year's dose term is S̄ N^(1/6) with S̄ = (mean of S_ed⁶ over the year's recorded days)^(1/6); years before the first recorded one take the earliest recorded year's S̄ (assumed), future years up to retirement the last 365 days' (projected); R = [Σ_i (S̄_i N^(1/6) / (S_ui − c))⁶]^(1/6) with S_ui = 6.75 − 0.066 (age) MPa, R < 0.8 low and R > 1.2 high probability of adverse effects (Annex B).".to_owned(),
        "Figures are printed to three significant figures, as on the dashboard.".to_owned(),
    ];
    for item in &items {
        flow.bullet(item, Style::BODY);
    }
}
