//! An operator's working life under ISO 2631-5:2004 from the days actually recorded (DESIGN.md "Operators,
//! days, working lives").
//!
//! ISO 2631-5:2004 eq. (4) assumes one S_ed for every one of the N exposure days of each of n years:
//! R = [Σ_{i=1..n} (S_ed N^(1/6) / (S_ui − c))⁶]^(1/6). Here each calendar year has its own dose term
//! S̄ N^(1/6), with S̄ = (mean of S_ed⁶ over that year's recorded days)^(1/6): the recorded days are a sample
//! of the year's N working days, so Σ over the year of S_ed⁶ is estimated by N · mean(S_ed⁶). For identical
//! days S̄ = S_ed and the year's term is the standard's S_ed N^(1/6).
//!
//! Calendar years run from the exposure start year through the retirement year (birth year + retirement
//! age), each counted whole. A year with recorded days is `recorded`; a year before the first recorded year,
//! or a year up to today's without recordings, is `assumed` (from the earliest recorded year, or from the
//! latest recorded year before it); a year after today's year is `projected` from the recorded days in the
//! 365 days ending today, or — if there are none — from the latest recorded year. Every default and
//! extrapolation used is stated in
//! [`WorkingLife::assumptions`](crate::working_life::WorkingLife::assumptions).
//!
//! Age in a calendar year is year − birth year, the age reached that year; it is the standard's b + i for
//! the i-th year of exposure when b = exposure start year − birth year − 1, the completed age on 1 January of
//! the start year. ISO 2631-5:2004's S_u does not depend on sex (the 2018 edition's does; see
//! [`crate::iso2631_5_2018`]). No clock: "today" is an argument.

use crate::iso2631_5::risk::{Risk, r_factor_years};
use crate::iso2631_5::{Iso2631_5Error, SixthPowerNorm};
use chrono::{Datelike, NaiveDate};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Retirement age when the operator has none, years.
pub const DEFAULT_RETIREMENT_AGE_YEARS: u32 = 65;
/// N, exposure days per year, when the operator has none (ISO 2631-5:2004's usual value).
pub const DEFAULT_DAYS_PER_YEAR: f64 = 240.0;
/// The projection's window: the recorded days in the 365 days ending today (today included).
pub const PROJECTION_WINDOW_DAYS: i64 = 365;
/// The highest retirement age ISO 2631-5:2004's R is defined to: S_u(98) − c = 6.75 − 6.468 − 0.25 =
/// 0.032 MPa > 0, S_u(99) − c < 0.
pub const MAX_RETIREMENT_AGE_YEARS: u32 = 98;
/// Years are four-digit calendar years, as in the API's YYYY-MM-DD dates.
const YEARS: std::ops::RangeInclusive<i32> = 1..=9999;

/// Why a working life cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorkingLifeError {
    /// An operator field out of range; `field` is the operator's field name.
    #[error("{field}: {message}")]
    InvalidOperator {
        field: &'static str,
        message: String,
    },
    #[error("recorded day {date}: S_ed must be a finite stress ≥ 0 MPa, got {s_ed_mpa}")]
    InvalidDay { date: NaiveDate, s_ed_mpa: f64 },
    #[error("a working life needs at least one recorded day")]
    NoRecordedDays,
    #[error("day {date} is recorded more than once")]
    DuplicateDay { date: NaiveDate },
    #[error("recorded day {date} is after today, {today}")]
    DayAfterToday { date: NaiveDate, today: NaiveDate },
    #[error(
        "recorded day {date} is outside the working life, from the exposure start year {first_year} to the \
         retirement year {last_year}"
    )]
    DayOutsideWorkingLife {
        date: NaiveDate,
        first_year: i32,
        last_year: i32,
    },
    #[error(transparent)]
    Iso2631_5(#[from] Iso2631_5Error),
}

fn invalid(field: &'static str, message: String) -> WorkingLifeError {
    WorkingLifeError::InvalidOperator { field, message }
}

/// One recorded day of an operator: its date and its S_ed (ISO 2631-5:2004 eq. (3), the day's combined
/// doses); valid once constructed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordedDay {
    date: NaiveDate,
    s_ed_mpa: f64,
}

impl RecordedDay {
    /// S_ed finite and ≥ 0 MPa.
    pub fn new(date: NaiveDate, s_ed_mpa: f64) -> Result<Self, WorkingLifeError> {
        if !(s_ed_mpa.is_finite() && s_ed_mpa >= 0.0) {
            return Err(WorkingLifeError::InvalidDay { date, s_ed_mpa });
        }
        Ok(Self { date, s_ed_mpa })
    }

    pub fn date(&self) -> NaiveDate {
        self.date
    }

    pub fn s_ed_mpa(&self) -> f64 {
        self.s_ed_mpa
    }
}

/// An operator's recorded days: at least one, each date once, in date order.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedDays(Vec<RecordedDay>);

impl RecordedDays {
    pub fn new(mut days: Vec<RecordedDay>) -> Result<Self, WorkingLifeError> {
        days.sort_by_key(RecordedDay::date);
        if let Some(pair) = days.windows(2).find(|w| w[0].date == w[1].date) {
            return Err(WorkingLifeError::DuplicateDay { date: pair[0].date });
        }
        if days.is_empty() {
            return Err(WorkingLifeError::NoRecordedDays);
        }
        Ok(Self(days))
    }

    /// The days in date order.
    pub fn days(&self) -> &[RecordedDay] {
        &self.0
    }

    fn first_year(&self) -> i32 {
        self.0.first().map_or(i32::MIN, |d| d.date.year())
    }
}

/// What is known of the operator's working life; valid once constructed (the exposure start year may still
/// default to the first recorded year, checked by [`working_life`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorkingLifePlan {
    birth_year: i32,
    exposure_start_year: Option<i32>,
    retirement_age_years: u32,
    days_per_year: f64,
    /// The defaults taken, in words.
    defaults: Vec<String>,
}

fn check_start_year(
    birth_year: i32,
    start_year: i32,
    retirement_year: i32,
) -> Result<(), WorkingLifeError> {
    if start_year < birth_year {
        return Err(invalid(
            "exposure_start_year",
            format!("{start_year} is before the birth year {birth_year}"),
        ));
    }
    if start_year > retirement_year {
        return Err(invalid(
            "exposure_start_year",
            format!("{start_year} is after the retirement year {retirement_year}"),
        ));
    }
    Ok(())
}

impl WorkingLifePlan {
    /// Birth year and exposure start year 1–9999, start not before birth nor after retirement; retirement
    /// age 1–98 years (S_u − c > 0 up to age 98) [default 65]; N above 0 and at most 366 [default 240].
    /// `exposure_start_year` None means the first recorded year.
    pub fn new(
        birth_year: i32,
        exposure_start_year: Option<i32>,
        retirement_age_years: Option<u32>,
        days_per_year: Option<f64>,
    ) -> Result<Self, WorkingLifeError> {
        let mut defaults = Vec::new();
        if !YEARS.contains(&birth_year) {
            return Err(invalid(
                "birth_year",
                format!("must be a year from 1 to 9999, got {birth_year}"),
            ));
        }
        let retirement_age = retirement_age_years.unwrap_or_else(|| {
            defaults.push(format!(
                "retirement age not given: {DEFAULT_RETIREMENT_AGE_YEARS} years assumed"
            ));
            DEFAULT_RETIREMENT_AGE_YEARS
        });
        if !(1..=MAX_RETIREMENT_AGE_YEARS).contains(&retirement_age) {
            return Err(invalid(
                "retirement_age",
                format!(
                    "must be 1 to {MAX_RETIREMENT_AGE_YEARS} years (ISO 2631-5:2004's S_u = 6.75 − 0.066·age \
                     MPa falls to c = 0.25 MPa at 98.5 years), got {retirement_age}"
                ),
            ));
        }
        let days = days_per_year.unwrap_or_else(|| {
            defaults.push(format!(
                "days per year not given: N = {DEFAULT_DAYS_PER_YEAR} assumed"
            ));
            DEFAULT_DAYS_PER_YEAR
        });
        if !(days.is_finite() && days > 0.0 && days <= 366.0) {
            return Err(invalid(
                "days_per_year",
                format!("must be above 0 and at most 366, got {days}"),
            ));
        }
        let plan = Self {
            birth_year,
            exposure_start_year,
            retirement_age_years: retirement_age,
            days_per_year: days,
            defaults,
        };
        if let Some(start) = exposure_start_year {
            check_start_year(birth_year, start, plan.retirement_year())?;
        }
        Ok(plan)
    }

    pub fn birth_year(&self) -> i32 {
        self.birth_year
    }

    pub fn exposure_start_year(&self) -> Option<i32> {
        self.exposure_start_year
    }

    pub fn retirement_age_years(&self) -> u32 {
        self.retirement_age_years
    }

    /// Birth year + retirement age: the last year of exposure, counted whole.
    pub fn retirement_year(&self) -> i32 {
        // Both bounded (1..=9999 and ≤ 98): no overflow.
        self.birth_year + self.retirement_age_years as i32
    }

    /// N.
    pub fn days_per_year(&self) -> f64 {
        self.days_per_year
    }
}

/// Where a year's S̄ comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "lowercase")]
pub enum Basis {
    /// The year's own recorded days.
    Recorded,
    /// A past year without recordings: the earliest recorded year's S̄ before it, the latest earlier one's
    /// after it.
    Assumed,
    /// A year after today's: the recorded days of the 365 days ending today (or the latest recorded year).
    Projected,
}

/// One calendar year of the working life.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct WorkingYear {
    pub year: i32,
    /// Year − birth year, years: ISO 2631-5:2004's b + i.
    pub age: i32,
    pub basis: Basis,
    /// Recorded days in this calendar year (0 for assumed and projected years).
    pub recorded_days: u32,
    /// S̄ = (mean S_ed⁶ of the days it stands on)^(1/6), MPa.
    pub s_ed_mpa: f64,
    /// The year's dose term S̄ N^(1/6), MPa.
    pub dose_term_mpa: f64,
    /// S_ui = 6.75 − 0.066 · age, MPa.
    pub s_u_mpa: f64,
    /// R through this year: [Σ_{years so far} (S̄ N^(1/6) / (S_ui − c))⁶]^(1/6).
    pub r_cumulative: f64,
}

/// R over the operator's working life, year by year.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct WorkingLife {
    pub birth_year: i32,
    pub exposure_start_year: i32,
    pub retirement_year: i32,
    /// N.
    pub days_per_year: f64,
    /// R through today's year (0 if exposure starts after it; R at retirement once it is past).
    pub r_to_date: f64,
    /// R through the retirement year.
    pub r_at_retirement: f64,
    /// ISO 2631-5:2004 class of `r_at_retirement`: R < 0.8 low, > 1.2 high.
    pub r_risk: Risk,
    /// From the exposure start year through the retirement year.
    pub years: Vec<WorkingYear>,
    /// Every default and extrapolation used, in words.
    pub assumptions: Vec<String>,
}

/// S̄ = (mean of v⁶)^(1/6) through the overflow-safe [`SixthPowerNorm`]: (Σ v⁶)^(1/6) / n^(1/6), with n;
/// `None` for no values.
pub fn sixth_power_mean(values: impl IntoIterator<Item = f64>) -> Option<(f64, u32)> {
    let mut norm = SixthPowerNorm::new();
    let mut count: u32 = 0;
    for v in values {
        norm.push(v);
        count = count.saturating_add(1);
    }
    (count > 0).then(|| (norm.value() / f64::from(count).powf(1.0 / 6.0), count))
}

/// Where a year's S̄ was taken from (kept to word the assumptions).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Source {
    Recorded,
    BeforeFirst { from_year: i32 },
    Gap { from_year: i32 },
    Projected,
}

fn years_span(first: i32, last: i32) -> String {
    if first == last {
        first.to_string()
    } else {
        format!("{first}–{last}")
    }
}

/// ISO 2631-5:2004 R over the working life of `plan` from its recorded days, as of `today`.
///
/// Per year the term S̄ N^(1/6) / (S_ui − c) is ISO 2631-5:2004 eq. (4) for one year of exposure at that
/// year's age, computed by the crate's `iso2631_5::risk::r_factor_years` with n = 1 (so S_ui = 6.75 −
/// 0.066 (b + i) MPa, c = 0.25 MPa and the refusal of S_ui ≤ c are the standard's code, not a copy); R
/// through year m is \[Σ_{i ≤ m} term_i⁶\]^(1/6). With every recorded day equal this is exactly
/// [`crate::iso2631_5::r_factor`] for b = start year − birth year − 1 and n = retirement year − start year + 1.
pub fn working_life(
    plan: &WorkingLifePlan,
    days: &RecordedDays,
    today: NaiveDate,
) -> Result<WorkingLife, WorkingLifeError> {
    let mut assumptions = plan.defaults.clone();
    let first_recorded_year = days.first_year();
    let start_year = match plan.exposure_start_year {
        Some(y) => y,
        None => {
            assumptions.push(format!(
                "exposure start year not given: the first recorded year, {first_recorded_year}, assumed"
            ));
            first_recorded_year
        }
    };
    let retirement_year = plan.retirement_year();
    check_start_year(plan.birth_year, start_year, retirement_year)?;
    for day in days.days() {
        if day.date > today {
            return Err(WorkingLifeError::DayAfterToday {
                date: day.date,
                today,
            });
        }
        if !(start_year..=retirement_year).contains(&day.date.year()) {
            return Err(WorkingLifeError::DayOutsideWorkingLife {
                date: day.date,
                first_year: start_year,
                last_year: retirement_year,
            });
        }
    }

    // S̄ and the count of each recorded year.
    let mut by_year: BTreeMap<i32, Vec<f64>> = BTreeMap::new();
    for day in days.days() {
        by_year
            .entry(day.date.year())
            .or_default()
            .push(day.s_ed_mpa);
    }
    let recorded: BTreeMap<i32, (f64, u32)> = by_year
        .into_iter()
        .filter_map(|(year, values)| sixth_power_mean(values).map(|m| (year, m)))
        .collect();
    let (Some((&earliest_year, &(earliest_s, _))), Some((&latest_year, &(latest_s, _)))) =
        (recorded.first_key_value(), recorded.last_key_value())
    else {
        return Err(WorkingLifeError::NoRecordedDays);
    };

    // The projection: the 365 days ending today, else the latest recorded year.
    let window = days.days().iter().filter(|d| {
        (0..PROJECTION_WINDOW_DAYS).contains(&today.signed_duration_since(d.date).num_days())
    });
    let window_start = today
        .checked_sub_days(chrono::Days::new(PROJECTION_WINDOW_DAYS as u64 - 1))
        .map_or_else(|| "the earliest date".to_owned(), |d| d.to_string());
    let today_year = today.year();
    let (projected_s, projection_note) = match sixth_power_mean(window.map(|d| d.s_ed_mpa)) {
        Some((s, n)) => (
            s,
            format!(
                "projected with S̄ = {s:.4} MPa from the {n} recorded day(s) from {window_start} to today, {today}"
            ),
        ),
        None => (
            latest_s,
            format!(
                "no recorded days from {window_start} to today, {today}: projected with S̄ = {latest_s:.4} MPa of \
                 {latest_year}, the latest recorded year"
            ),
        ),
    };

    let n_days = plan.days_per_year;
    let n_sixth = n_days.powf(1.0 / 6.0);
    let mut cumulative = SixthPowerNorm::new();
    let mut years = Vec::new();
    let mut sources = Vec::new();
    for year in start_year..=retirement_year {
        let (basis, source, recorded_days, s_bar) = match recorded.get(&year) {
            Some(&(s, n)) => (Basis::Recorded, Source::Recorded, n, s),
            None if year > today_year => (Basis::Projected, Source::Projected, 0, projected_s),
            None if year < earliest_year => (
                Basis::Assumed,
                Source::BeforeFirst {
                    from_year: earliest_year,
                },
                0,
                earliest_s,
            ),
            None => {
                // A year between recorded ones (or today's, unrecorded): the latest recorded year before it.
                let (&from_year, &(s, _)) = recorded
                    .range(..year)
                    .next_back()
                    .unwrap_or((&earliest_year, &(earliest_s, 0)));
                (Basis::Assumed, Source::Gap { from_year }, 0, s)
            }
        };
        let age = year - plan.birth_year;
        // One year of eq. (4) at age b + 1 = `age`: R = S̄ N^(1/6) / (S_u(age) − c).
        let one = r_factor_years(s_bar, n_days, f64::from(age - 1), 1).map_err(|e| match e {
            Iso2631_5Error::StrengthExhausted {
                age_years, s_u_mpa, ..
            } => Iso2631_5Error::StrengthExhausted {
                year: (year - start_year + 1) as u32,
                age_years,
                s_u_mpa,
            },
            other => other,
        })?;
        let s_u_mpa = one.r_by_year.first().map_or(f64::NAN, |y| y.s_u_mpa);
        cumulative.push(one.r);
        years.push(WorkingYear {
            year,
            age,
            basis,
            recorded_days,
            s_ed_mpa: s_bar,
            dose_term_mpa: s_bar * n_sixth,
            s_u_mpa,
            r_cumulative: cumulative.value(),
        });
        sources.push(source);
    }

    assumptions.push(format!(
        "each calendar year from {start_year} to {retirement_year} (the year of reaching the retirement age, \
         counted whole) has N = {n_days} exposure days; a year's recorded days sample them: S̄ = (mean of \
         S_ed⁶)^(1/6), dose term S̄ N^(1/6)"
    ));
    assumptions.push(format!(
        "age in a year = year − birth year ({}); ISO 2631-5:2004 S_u = 6.75 − 0.066·age MPa, c = 0.25 MPa; S_u \
         does not depend on sex in the 2004 edition",
        plan.birth_year
    ));
    // One sentence per run of consecutive years with the same source.
    let mut i = 0;
    while i < years.len() {
        let mut j = i;
        while j + 1 < years.len() && sources[j + 1] == sources[i] {
            j += 1;
        }
        let span = years_span(years[i].year, years[j].year);
        match sources[i] {
            Source::Recorded => {}
            Source::BeforeFirst { from_year } => assumptions.push(format!(
                "{span}: no recorded days before {from_year}; assumed S̄ = {:.4} MPa of {from_year}, the earliest \
                 recorded year",
                years[i].s_ed_mpa
            )),
            Source::Gap { from_year } => assumptions.push(format!(
                "{span}: no recorded days; assumed S̄ = {:.4} MPa of {from_year}, the latest recorded year before",
                years[i].s_ed_mpa
            )),
            Source::Projected => assumptions.push(format!("{span}: {projection_note}")),
        }
        i = j + 1;
    }

    let r_at_retirement = years.last().map_or(0.0, |y| y.r_cumulative);
    let r_to_date = years
        .iter()
        .take_while(|y| y.year <= today_year)
        .last()
        .map_or(0.0, |y| y.r_cumulative);
    Ok(WorkingLife {
        birth_year: plan.birth_year,
        exposure_start_year: start_year,
        retirement_year,
        days_per_year: n_days,
        r_to_date,
        r_at_retirement,
        r_risk: Risk::from_r(r_at_retirement),
        years,
        assumptions,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exposure::Exposure;
    use crate::iso2631_5::r_factor;

    fn date(y: i32, m: u32, d: u32) -> NaiveDate {
        NaiveDate::from_ymd_opt(y, m, d).unwrap()
    }

    fn days(list: &[(NaiveDate, f64)]) -> RecordedDays {
        RecordedDays::new(
            list.iter()
                .map(|&(d, s)| RecordedDay::new(d, s).unwrap())
                .collect(),
        )
        .unwrap()
    }

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// ISO 2631-5:2004 eq. (4)'s year term written out: S̄ N^(1/6) / (6.75 − 0.066·age − 0.25).
    fn hand_term(s_bar: f64, n: f64, age: i32) -> f64 {
        s_bar * n.powf(1.0 / 6.0) / (6.75 - 0.066 * f64::from(age) - 0.25)
    }

    #[test]
    fn a_years_s_bar_is_the_sixth_power_mean_of_its_days() {
        let plan = WorkingLifePlan::new(1970, Some(2010), Some(65), Some(240.0)).unwrap();
        let recorded = days(&[(date(2010, 3, 1), 0.2), (date(2010, 4, 1), 0.4)]);
        let life = working_life(&plan, &recorded, date(2010, 12, 31)).unwrap();
        let year = &life.years[0];
        // ((0.2⁶ + 0.4⁶)/2)^(1/6) = (0.00208)^(1/6) ≈ 0.357282 (not the mean 0.3, not the RMS 0.316).
        let hand = ((0.2_f64.powi(6) + 0.4_f64.powi(6)) / 2.0).powf(1.0 / 6.0);
        assert!((hand - 0.357_281_522).abs() < 1e-9);
        assert!(rel(year.s_ed_mpa, hand) < 1e-14, "{}", year.s_ed_mpa);
        assert_eq!(
            (year.year, year.basis, year.recorded_days),
            (2010, Basis::Recorded, 2)
        );
        assert!(rel(year.dose_term_mpa, hand * 240.0_f64.powf(1.0 / 6.0)) < 1e-14);
    }

    #[test]
    fn identical_days_give_iso_2631_5s_single_day_r() {
        // Born 1980, exposed from 2000, retiring at 65 in 2045: 46 calendar years at ages 20..=65, which is
        // the standard's b = 19 (completed age on 1 January 2000), n = 46, ages b + i = 20..=65.
        let plan = WorkingLifePlan::new(1980, Some(2000), Some(65), Some(240.0)).unwrap();
        let recorded = days(&[
            (date(2010, 5, 3), 0.5),
            (date(2011, 1, 10), 0.5),
            (date(2011, 11, 20), 0.5),
        ]);
        let life = working_life(&plan, &recorded, date(2012, 3, 1)).unwrap();
        let exposure = Exposure::new(8.0, 240.0, 19.0, 46.0).unwrap();
        let iso = r_factor(0.5, &exposure).unwrap();
        assert_eq!(life.years.len(), iso.r_by_year.len());
        assert!(
            rel(life.r_at_retirement, iso.r) < 1e-9,
            "{} vs {}",
            life.r_at_retirement,
            iso.r
        );
        for (mine, theirs) in life.years.iter().zip(&iso.r_by_year) {
            assert_eq!(f64::from(mine.age), theirs.age);
            assert!(rel(mine.s_u_mpa, theirs.s_u_mpa) < 1e-12);
            assert!(rel(mine.r_cumulative, theirs.r) < 1e-9, "{}", mine.year);
        }
        // Through 2012, the 13th year.
        assert!(rel(life.r_to_date, iso.r_by_year[12].r) < 1e-9);
        assert_eq!(life.r_risk, Risk::from_r(iso.r));
    }

    #[test]
    fn labels_and_each_years_term_by_hand() {
        // Born 1970, exposed from 2008, retirement age and N defaulted (65 → 2035, 240 days).
        let plan = WorkingLifePlan::new(1970, Some(2008), None, None).unwrap();
        let recorded = days(&[
            (date(2010, 3, 1), 0.2),
            (date(2010, 9, 1), 0.4),
            (date(2011, 2, 1), 0.3),
        ]);
        let today = date(2011, 6, 30);
        let life = working_life(&plan, &recorded, today).unwrap();
        let s2010 = ((0.2_f64.powi(6) + 0.4_f64.powi(6)) / 2.0).powf(1.0 / 6.0);
        let s2011 = 0.3;
        // 365 days ending 2011-06-30 start 2010-07-01: 2010-09-01 and 2011-02-01 are in, 2010-03-01 is not.
        let s_projected = ((0.4_f64.powi(6) + 0.3_f64.powi(6)) / 2.0).powf(1.0 / 6.0);
        assert_eq!(life.years.len(), 2035 - 2008 + 1);
        assert_eq!(
            (life.exposure_start_year, life.retirement_year),
            (2008, 2035)
        );
        let mut sum6 = 0.0;
        let mut r_2011 = None;
        for y in &life.years {
            let (basis, s_bar, count) = match y.year {
                2008 | 2009 => (Basis::Assumed, s2010, 0),
                2010 => (Basis::Recorded, s2010, 2),
                2011 => (Basis::Recorded, s2011, 1),
                _ => (Basis::Projected, s_projected, 0),
            };
            let age = y.year - 1970;
            assert_eq!(
                (y.basis, y.recorded_days, y.age),
                (basis, count, age),
                "{}",
                y.year
            );
            assert!(rel(y.s_ed_mpa, s_bar) < 1e-14, "{}", y.year);
            assert!(rel(y.dose_term_mpa, s_bar * 240.0_f64.powf(1.0 / 6.0)) < 1e-14);
            assert!(rel(y.s_u_mpa, 6.75 - 0.066 * f64::from(age)) < 1e-14);
            sum6 += hand_term(s_bar, 240.0, age).powi(6);
            assert!(
                rel(y.r_cumulative, sum6.powf(1.0 / 6.0)) < 1e-12,
                "{}",
                y.year
            );
            if y.year == 2011 {
                r_2011 = Some(sum6.powf(1.0 / 6.0));
            }
        }
        assert!(rel(life.r_to_date, r_2011.unwrap()) < 1e-12);
        assert!(rel(life.r_at_retirement, sum6.powf(1.0 / 6.0)) < 1e-12);
        let said = life.assumptions.join("\n");
        for phrase in [
            "retirement age not given: 65",
            "N = 240 assumed",
            "2008–2009: no recorded days before 2010",
            "2012–2035: projected",
            "from 2010-07-01 to today, 2011-06-30",
        ] {
            assert!(said.contains(phrase), "{phrase:?} missing from:\n{said}");
        }
    }

    #[test]
    fn gaps_take_the_latest_earlier_year_and_projection_falls_back_to_it() {
        // 2009 at 0.3, 2010 at 0.5; nothing since; today 2013-05-01: 2011–2013 assumed from 2010 (not
        // 2009), and with no day in the last 365 the future is projected from 2010 too.
        let plan = WorkingLifePlan::new(1975, Some(2009), Some(60), Some(200.0)).unwrap();
        let recorded = days(&[(date(2009, 6, 1), 0.3), (date(2010, 6, 1), 0.5)]);
        let life = working_life(&plan, &recorded, date(2013, 5, 1)).unwrap();
        let by_year = |year: i32| life.years.iter().find(|y| y.year == year).unwrap();
        assert_eq!(by_year(2009).basis, Basis::Recorded);
        assert_eq!(by_year(2009).s_ed_mpa, 0.3);
        for year in 2011..=2013 {
            assert_eq!(
                (by_year(year).basis, by_year(year).s_ed_mpa),
                (Basis::Assumed, 0.5)
            );
        }
        for year in 2014..=2035 {
            assert_eq!(
                (by_year(year).basis, by_year(year).s_ed_mpa),
                (Basis::Projected, 0.5)
            );
        }
        let said = life.assumptions.join("\n");
        assert!(
            said.contains("2011–2013: no recorded days; assumed S̄ = 0.5000 MPa of 2010"),
            "{said}"
        );
        assert!(
            said.contains("2014–2035: no recorded days from 2012-05-02"),
            "{said}"
        );
        assert!(said.contains("latest recorded year"), "{said}");
        // r_to_date is through 2013 (5 years), r_at_retirement through 2035 (27 years).
        let hand: f64 = (2009..=2013)
            .map(|y| hand_term(if y == 2009 { 0.3 } else { 0.5 }, 200.0, y - 1975).powi(6))
            .sum::<f64>()
            .powf(1.0 / 6.0);
        assert!(rel(life.r_to_date, hand) < 1e-12);
    }

    #[test]
    fn the_start_year_defaults_to_the_first_recorded_year_and_past_retirement_nothing_is_projected()
    {
        let plan = WorkingLifePlan::new(1950, None, Some(64), Some(240.0)).unwrap();
        let recorded = days(&[(date(2005, 6, 1), 0.4), (date(2014, 6, 1), 0.4)]);
        let life = working_life(&plan, &recorded, date(2020, 1, 1)).unwrap();
        assert_eq!(
            (life.exposure_start_year, life.retirement_year),
            (2005, 2014)
        );
        assert!(life.years.iter().all(|y| y.basis != Basis::Projected));
        assert_eq!(life.r_to_date, life.r_at_retirement);
        assert!(
            life.assumptions
                .iter()
                .any(|a| a.contains("exposure start year not given: the first recorded year, 2005"))
        );
        // Equal days throughout: ISO's R with b = 2005 − 1950 − 1 = 54, n = 10.
        let iso = r_factor(0.4, &Exposure::new(8.0, 240.0, 54.0, 10.0).unwrap()).unwrap();
        assert!(rel(life.r_at_retirement, iso.r) < 1e-9);
    }

    #[test]
    fn refuses_what_cannot_be_a_working_life() {
        let plan = WorkingLifePlan::new(1970, Some(2000), None, None).unwrap();
        let today = date(2020, 1, 1);
        let one = |d: NaiveDate| days(&[(d, 0.4)]);
        assert_eq!(
            working_life(&plan, &one(date(2020, 1, 2)), today),
            Err(WorkingLifeError::DayAfterToday {
                date: date(2020, 1, 2),
                today
            })
        );
        let err = working_life(&plan, &one(date(1999, 12, 31)), today).unwrap_err();
        assert!(matches!(
            err,
            WorkingLifeError::DayOutsideWorkingLife {
                first_year: 2000,
                ..
            }
        ));
        assert!(matches!(
            RecordedDay::new(today, f64::NAN),
            Err(WorkingLifeError::InvalidDay { .. })
        ));
        assert!(RecordedDay::new(today, -0.1).is_err());
        assert_eq!(
            RecordedDays::new(vec![]),
            Err(WorkingLifeError::NoRecordedDays)
        );
        let twice = vec![
            RecordedDay::new(today, 0.1).unwrap(),
            RecordedDay::new(today, 0.2).unwrap(),
        ];
        assert_eq!(
            RecordedDays::new(twice),
            Err(WorkingLifeError::DuplicateDay { date: today })
        );
        let field = |r: Result<WorkingLifePlan, WorkingLifeError>| match r {
            Err(WorkingLifeError::InvalidOperator { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            field(WorkingLifePlan::new(1970, Some(1969), None, None)),
            "exposure_start_year"
        );
        assert_eq!(
            field(WorkingLifePlan::new(1970, Some(2036), None, None)),
            "exposure_start_year"
        );
        assert_eq!(
            field(WorkingLifePlan::new(1970, None, Some(99), None)),
            "retirement_age"
        );
        assert_eq!(
            field(WorkingLifePlan::new(1970, None, Some(0), None)),
            "retirement_age"
        );
        for n in [0.0, 367.0, f64::NAN] {
            assert_eq!(
                field(WorkingLifePlan::new(1970, None, None, Some(n))),
                "days_per_year"
            );
        }
        assert_eq!(
            field(WorkingLifePlan::new(0, None, None, None)),
            "birth_year"
        );
        // Age 98 at retirement is still defined (S_u − c = 0.032 MPa).
        let old = WorkingLifePlan::new(1900, Some(1990), Some(98), None).unwrap();
        assert!(working_life(&old, &one(date(1995, 1, 1)), today).is_ok());
    }
}
