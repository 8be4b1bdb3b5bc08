//! ISO 2631-5:2018 Annex C: daily compressive stress S_d, the age-weighted stress variable R over a working
//! life, the Weibull probability of a lumbar end-plate injury, and the report's risk class.

use super::Iso2631_5_2018Error;
use super::constants::Constants2018;
use crate::exposure::Exposure;
use crate::sex::Sex;
use serde::{Deserialize, Serialize};

/// Annex C, Formula C.1: S_d = m_z D_zd, MPa (m_z = 0.029 MPa/(m/s²) male, 0.025 female).
pub fn daily_stress_mpa(d_zd_ms2: f64, sex: Sex, constants: &Constants2018) -> f64 {
    constants.subject(sex).m_z_mpa_per_ms2 * d_zd_ms2
}

/// Annex C: S_stat = m_z · 9.81, MPa: the static compressive stress of the seated body.
pub fn static_stress_mpa(sex: Sex, constants: &Constants2018) -> f64 {
    constants.subject(sex).m_z_mpa_per_ms2 * constants.values().static_gravity_ms2
}

/// Annex C, Formula C.4: S_u = 6.75 − S_age · age, MPa, at `age_years` = b + i (S_age = 0.052 MPa/year
/// male, 0.039 female).
pub fn ultimate_strength_mpa(age_years: f64, sex: Sex, constants: &Constants2018) -> f64 {
    constants.values().s_u_intercept_mpa - constants.subject(sex).s_age_mpa_per_year * age_years
}

/// The year's term of Formula C.3's numerator: S_d N^(1/6), MPa (N exposure days in that year).
pub fn dose_term_mpa(s_d_mpa: f64, days_per_year: f64) -> f64 {
    s_d_mpa * days_per_year.powf(1.0 / 6.0)
}

/// Annex C, Formula C.5: P = 1 − exp(−(R/α)^β), in [0, 1]; (α, β) = (1.613, 2.799) male, (0.959, 3.709)
/// female. R ≤ 0 (no dose) is 0.
pub fn injury_probability(r: f64, sex: Sex, constants: &Constants2018) -> f64 {
    let s = constants.subject(sex);
    if r > 0.0 {
        -(-(r / s.weibull_alpha).powf(s.weibull_beta)).exp_m1()
    } else {
        0.0
    }
}

/// The inverse of Formula C.5, R = α (−ln(1 − P))^(1/β): the R of Annex C's 10 / 50 / 90 % levels
/// (male 0.72 / 1.42 / 2.17, female 0.52 / 0.87 / 1.20). None unless 0 < P < 1.
pub fn r_at_probability(p_injury: f64, sex: Sex, constants: &Constants2018) -> Option<f64> {
    let s = constants.subject(sex);
    (p_injury > 0.0 && p_injury < 1.0)
        .then(|| s.weibull_alpha * (-(-p_injury).ln_1p()).powf(1.0 / s.weibull_beta))
}

/// One year of a working life as Formula C.3 sees it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct YearDose {
    /// The age b + i at which S_u,i is taken, years.
    pub age_years: f64,
    /// S_d N^(1/6) of that year, MPa (0 for a year without exposure).
    pub dose_term_mpa: f64,
}

impl YearDose {
    /// A year at `age_years` with daily stress S_d on `days_per_year` days.
    pub fn new(age_years: f64, s_d_mpa: f64, days_per_year: f64) -> Self {
        Self {
            age_years,
            dose_term_mpa: dose_term_mpa(s_d_mpa, days_per_year),
        }
    }
}

/// R accumulated up to one year of exposure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct YearR2018 {
    /// Year of exposure, 1..=n.
    pub year: u32,
    /// The age at which this year's S_u,i is taken, years.
    pub age: f64,
    /// S_u,i = 6.75 − S_age · age, MPa.
    pub s_u_mpa: f64,
    /// R after years 1..=year.
    pub r: f64,
    /// P(R) after years 1..=year, in [0, 1].
    pub p_injury: f64,
}

/// R and P over a working life, and year by year (the last entry's `r` and `p_injury` are the totals).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LifetimeRisk {
    pub r: f64,
    pub p_injury: f64,
    pub r_by_year: Vec<YearR2018>,
}

/// Annex C, Formula C.3 for a constant yearly exposure:
/// R = [Σ_{i=0..n−1} (S_d N^(1/6) / (S_u,i − S_stat))⁶]^(1/6), S_u,i = 6.75 − S_age (b + i),
/// with b, n, N from `exposure`. Year k = 1..n is taken at age b + o + (k − 1), o =
/// `first_year_age_offset_years` (0 by default, as the reference's worked example; see
/// [`Constants2018Values`](super::Constants2018Values)).
pub fn lifetime_risk(
    s_d_mpa: f64,
    exposure: &Exposure,
    sex: Sex,
    constants: &Constants2018,
) -> Result<LifetimeRisk, Iso2631_5_2018Error> {
    if !(s_d_mpa.is_finite() && s_d_mpa >= 0.0) {
        return Err(Iso2631_5_2018Error::InvalidInput {
            field: "s_d_mpa",
            value: s_d_mpa,
            rule: "a finite stress ≥ 0 MPa",
        });
    }
    let first_age = exposure.age_start_years() + constants.values().first_year_age_offset_years;
    let years: Vec<YearDose> = (0..exposure.exposure_years())
        .map(|i| YearDose::new(first_age + f64::from(i), s_d_mpa, exposure.days_per_year()))
        .collect();
    lifetime_risk_from_years(&years, sex, constants)
}

/// Annex C, Formula C.3 for a working life whose years differ (an operator's history):
/// R = [Σ_i (term_i / (S_u(age_i) − S_stat))⁶]^(1/6), term_i = S_d,i N_i^(1/6), and P(R) after each year.
///
/// Refuses a year whose S_u − S_stat ≤ 0 ([`Iso2631_5_2018Error::StrengthExhausted`]) and non-finite or
/// negative ages and terms. No years give R = 0, P = 0.
pub fn lifetime_risk_from_years(
    years: &[YearDose],
    sex: Sex,
    constants: &Constants2018,
) -> Result<LifetimeRisk, Iso2631_5_2018Error> {
    let s_stat_mpa = static_stress_mpa(sex, constants);
    let mut sum = 0.0;
    let mut r_by_year = Vec::with_capacity(years.len());
    for (i, y) in years.iter().enumerate() {
        let year = u32::try_from(i + 1).unwrap_or(u32::MAX);
        let bad = |field, value, rule| Iso2631_5_2018Error::InvalidYear {
            year,
            field,
            value,
            rule,
        };
        if !(y.age_years.is_finite() && y.age_years >= 0.0) {
            return Err(bad("age_years", y.age_years, "a finite age ≥ 0 years"));
        }
        if !(y.dose_term_mpa.is_finite() && y.dose_term_mpa >= 0.0) {
            return Err(bad(
                "dose_term_mpa",
                y.dose_term_mpa,
                "a finite stress ≥ 0 MPa",
            ));
        }
        let s_u_mpa = ultimate_strength_mpa(y.age_years, sex, constants);
        let margin_mpa = s_u_mpa - s_stat_mpa;
        if margin_mpa.is_nan() || margin_mpa <= 0.0 {
            return Err(Iso2631_5_2018Error::StrengthExhausted {
                year,
                age_years: y.age_years,
                s_u_mpa,
                s_stat_mpa,
            });
        }
        sum += (y.dose_term_mpa / margin_mpa).powi(6);
        let r = sum.powf(1.0 / 6.0);
        r_by_year.push(YearR2018 {
            year,
            age: y.age_years,
            s_u_mpa,
            r,
            p_injury: injury_probability(r, sex, constants),
        });
    }
    let (r, p_injury) = r_by_year.last().map_or((0.0, 0.0), |y| (y.r, y.p_injury));
    Ok(LifetimeRisk {
        r,
        p_injury,
        r_by_year,
    })
}

/// The rule of [`Risk2018`], stated in the report's `conventions.r_risk_rule`.
pub const R_RISK_RULE: &str = "by the Annex C Weibull injury probability P(R) of the subject's sex: low below \
risk_classes.low_below_p_injury (0.10, the Table C.2 10 % level), high above risk_classes.high_above_p_injury \
(0.50, the 50 % level), moderate between (both bounds moderate); a spinedose convention, the standard sets no \
limit";

/// The report's `r_risk`. Classified by the 2018 injury probability rather than by fixed R bounds: the 2018
/// R means a different risk for each sex (P = 10 % at R = 0.72 male, 0.52 female), and the probability is
/// the quantity Annex C actually gives. The 10 % and 50 % bounds are Annex C's own reference levels
/// (Table C.2); phonometry uses the same bands (and splits a fourth above 90 %). The Annex C worked example
/// (R = 1.22 male, P = 37 %) is moderate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "lowercase")]
pub enum Risk2018 {
    Low,
    Moderate,
    High,
}

impl Risk2018 {
    /// [`R_RISK_RULE`] applied to P (in [0, 1]).
    pub fn from_p_injury(p_injury: f64, constants: &Constants2018) -> Self {
        let classes = &constants.values().risk_classes;
        if p_injury < classes.low_below_p_injury {
            Risk2018::Low
        } else if p_injury > classes.high_above_p_injury {
            Risk2018::High
        } else {
            Risk2018::Moderate
        }
    }
}
