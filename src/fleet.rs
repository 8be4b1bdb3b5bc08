//! The fleet view of an operator: the last 30 days and R at retirement, so the operator list can rank
//! people by risk (DESIGN.md "Operators, days, working lives", the fleet).

use crate::days::{Day, DayView, working_life_of};
use crate::store::operators::Operator;
use chrono::{Duration, NaiveDate};
use serde::Serialize;
use spinedose_core::iso2631_1::{Class, Eu2002_44};
use spinedose_core::iso2631_5::risk::Risk;
use spinedose_core::working_life::sixth_power_mean;
use std::cmp::Ordering;
use utoipa::ToSchema;

/// The window of the fleet figures, days including today.
pub const WINDOW_DAYS: i64 = 30;

/// An operator's recorded days in the last 30 days (today included, UTC).
#[derive(Clone, Debug, PartialEq, Serialize, ToSchema)]
pub struct Last30Days {
    /// First day of the window, YYYY-MM-DD.
    pub from: String,
    /// Last day of the window (today), YYYY-MM-DD.
    pub to: String,
    /// Recorded days in the window.
    pub days: u32,
    /// The highest daily A(8), m/s² (null without an ISO 2631-1 figure in the window).
    pub max_a8_ms2: Option<f64>,
    /// That day's Directive 2002/44/EC A(8) class.
    pub max_a8_class: Option<Class>,
    /// The highest daily VDV, m/s^1.75.
    pub max_vdv_ms175: Option<f64>,
    /// That day's Directive 2002/44/EC VDV class.
    pub max_vdv_class: Option<Class>,
    /// S̄ = (mean of the days' S_ed⁶)^(1/6), MPa: the daily dose the working life carries forward.
    pub s_ed_mpa: Option<f64>,
    /// The highest daily S_ed, MPa.
    pub max_s_ed_mpa: Option<f64>,
}

/// What the fleet list shows beside an operator's profile.
#[derive(Clone, Debug, PartialEq, Serialize, ToSchema)]
pub struct FleetFigures {
    pub last_30_days: Last30Days,
    /// ISO 2631-5:2004 R through the retirement year (null without `birth_year` or a day with S_ed).
    pub r_at_retirement: Option<f64>,
    /// The 2004 class of `r_at_retirement`.
    pub r_risk: Option<Risk>,
}

fn max(values: impl Iterator<Item = f64>) -> Option<f64> {
    values.fold(None, |m, v| Some(m.map_or(v, |m: f64| m.max(v))))
}

/// The highest `value` of the days and the class `class` gives that day.
fn highest(
    days: &[&DayView],
    value: impl Fn(&DayView) -> Option<f64>,
    class: impl Fn(&Eu2002_44) -> Class,
) -> (Option<f64>, Option<Class>) {
    days.iter()
        .filter_map(|d| value(d).map(|v| (v, d.eu_2002_44.as_ref().map(&class))))
        .fold((None, None), |(best, c), (v, vc)| match best {
            Some(b) if b >= v => (Some(b), c),
            _ => (Some(v), vc),
        })
}

/// The figures from the operator's days (all of them, oldest first) as of `today`.
pub fn fleet_figures(operator: &Operator, days: &[Day], today: NaiveDate) -> FleetFigures {
    let from = today - Duration::days(WINDOW_DAYS - 1);
    let window: Vec<&DayView> = days
        .iter()
        .filter(|(date, _)| (from..=today).contains(date))
        .map(|(_, d)| d)
        .collect();
    // No birth year or no S_ed yet: the operator is listed without R.
    let working_life = working_life_of(operator, days, today).ok();
    let (max_a8_ms2, max_a8_class) = highest(&window, |d| d.a8_ms2, |e| e.a8);
    let (max_vdv_ms175, max_vdv_class) = highest(&window, |d| d.vdv_ms175, |e| e.vdv);
    FleetFigures {
        last_30_days: Last30Days {
            from: from.to_string(),
            to: today.to_string(),
            days: u32::try_from(window.len()).unwrap_or(u32::MAX),
            max_a8_ms2,
            max_a8_class,
            max_vdv_ms175,
            max_vdv_class,
            s_ed_mpa: sixth_power_mean(window.iter().filter_map(|d| d.s_ed_mpa)).map(|(s, _)| s),
            max_s_ed_mpa: max(window.iter().filter_map(|d| d.s_ed_mpa)),
        },
        r_at_retirement: working_life.as_ref().map(|w| w.r_at_retirement),
        r_risk: working_life.map(|w| w.r_risk),
    }
}

/// Risk order, highest first: R at retirement, then (operators without R after those with it) the last 30
/// days' highest A(8), then VDV; unknown figures last.
pub fn by_risk(a: Option<&FleetFigures>, b: Option<&FleetFigures>) -> Ordering {
    fn desc(a: Option<f64>, b: Option<f64>) -> Ordering {
        match (a, b) {
            (Some(a), Some(b)) => b.total_cmp(&a),
            (Some(_), None) => Ordering::Less,
            (None, Some(_)) => Ordering::Greater,
            (None, None) => Ordering::Equal,
        }
    }
    let r = |f: Option<&FleetFigures>| f.and_then(|f| f.r_at_retirement);
    let a8 = |f: Option<&FleetFigures>| f.and_then(|f| f.last_30_days.max_a8_ms2);
    let vdv = |f: Option<&FleetFigures>| f.and_then(|f| f.last_30_days.max_vdv_ms175);
    desc(r(a), r(b))
        .then_with(|| desc(a8(a), a8(b)))
        .then_with(|| desc(vdv(a), vdv(b)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ids::OperatorId;
    use crate::store::operators::OperatorProfile;
    use spinedose_core::iso2631_1::Class;

    fn day(date: NaiveDate, a8: f64, vdv: f64, s_ed: f64, a8_class: Class) -> Day {
        (
            date,
            DayView {
                date: date.to_string(),
                duration_h: 8.0,
                activities: Vec::new(),
                a8_axes_ms2: None,
                a8_ms2: Some(a8),
                a8_axis: None,
                vdv_axes_ms175: None,
                vdv_ms175: Some(vdv),
                vdv_axis: None,
                hse_points: None,
                daily_dose_ms2: None,
                s_ed_mpa: Some(s_ed),
                eu_2002_44: Some(Eu2002_44 {
                    a8: a8_class,
                    vdv: Class::BelowAction,
                }),
            },
        )
    }

    fn operator(birth_year: Option<i32>) -> Operator {
        Operator {
            id: OperatorId::new(),
            external_id: "op".into(),
            created_at: crate::timestamp::Timestamp::now(),
            profile: OperatorProfile {
                birth_year,
                exposure_start_year: birth_year.map(|b| b + 25),
                ..OperatorProfile::default()
            },
        }
    }

    #[test]
    fn the_window_keeps_30_days_and_takes_the_sixth_power_mean() {
        let today = NaiveDate::from_ymd_opt(2026, 6, 30).unwrap();
        let days = [
            // 30 days before today: outside the window (which starts 29 days before).
            day(
                today - Duration::days(30),
                5.0,
                50.0,
                2.0,
                Class::AboveLimit,
            ),
            day(
                today - Duration::days(29),
                0.6,
                12.0,
                0.4,
                Class::AboveAction,
            ),
            day(today, 0.3, 6.0, 0.2, Class::BelowAction),
        ];
        let f = fleet_figures(&operator(Some(1980)), &days, today);
        let w = &f.last_30_days;
        assert_eq!((w.days, w.from.as_str()), (2, "2026-06-01"));
        assert_eq!(w.max_a8_ms2, Some(0.6));
        assert_eq!(w.max_a8_class, Some(Class::AboveAction));
        assert_eq!(w.max_vdv_ms175, Some(12.0));
        assert_eq!(w.max_s_ed_mpa, Some(0.4));
        let mean = ((0.4_f64.powi(6) + 0.2_f64.powi(6)) / 2.0).powf(1.0 / 6.0);
        let s = w.s_ed_mpa.unwrap();
        assert!((s - mean).abs() < 1e-12 * mean, "{s} vs {mean}");
        assert!(f.r_at_retirement.is_some_and(|r| r > 0.0));
        // No birth year: no R, the window's figures all the same.
        let without = fleet_figures(&operator(None), &days, today);
        assert_eq!(without.r_at_retirement, None);
        assert_eq!(without.last_30_days, f.last_30_days);
    }

    #[test]
    fn risk_orders_by_r_then_a8_with_unknowns_last() {
        let today = NaiveDate::from_ymd_opt(2026, 6, 30).unwrap();
        let low = [day(today, 0.2, 5.0, 0.1, Class::BelowAction)];
        let high = [day(today, 0.9, 15.0, 0.5, Class::AboveAction)];
        let r_low = fleet_figures(&operator(Some(1980)), &low, today);
        let r_high = fleet_figures(&operator(Some(1980)), &high, today);
        let no_r_loud = fleet_figures(&operator(None), &high, today);
        let no_r_quiet = fleet_figures(&operator(None), &low, today);
        let mut all = [
            Some(&no_r_quiet),
            None,
            Some(&r_low),
            Some(&no_r_loud),
            Some(&r_high),
        ];
        all.sort_by(|a, b| by_risk(*a, *b));
        assert_eq!(
            all,
            [
                Some(&r_high),
                Some(&r_low),
                Some(&no_r_loud),
                Some(&no_r_quiet),
                None
            ]
        );
    }
}
