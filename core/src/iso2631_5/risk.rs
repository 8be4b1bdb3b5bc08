//! The adverse-health-effect factor R over a working life, and the S_ed / R classes.

use super::Iso2631_5Error;
use crate::exposure::Exposure;
use serde::{Deserialize, Serialize};

/// c: static compressive stress due to gravity in the driving posture, MPa (ISO 2631-5:2004 eq. (4)).
pub const STATIC_STRESS_MPA: f64 = 0.25;
/// S_ui = S_U_INTERCEPT_MPA − S_U_SLOPE_MPA_PER_YEAR · (b + i): ultimate strength of the lumbar spine.
pub const S_U_INTERCEPT_MPA: f64 = 6.75;
pub const S_U_SLOPE_MPA_PER_YEAR: f64 = 0.066;

/// S_ed below this (MPa) is a low probability of an adverse health effect, above [`S_ED_HIGH_MPA`] high.
pub const S_ED_LOW_MPA: f64 = 0.5;
pub const S_ED_HIGH_MPA: f64 = 0.8;
/// R below this is a low probability of an adverse health effect, above [`R_HIGH`] high.
pub const R_LOW: f64 = 0.8;
pub const R_HIGH: f64 = 1.2;

/// Probability class of an adverse health effect.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "lowercase")]
pub enum Risk {
    Low,
    Moderate,
    High,
}

impl Risk {
    fn classify(value: f64, low_below: f64, high_above: f64) -> Self {
        if value < low_below {
            Risk::Low
        } else if value > high_above {
            Risk::High
        } else {
            Risk::Moderate
        }
    }

    /// S_ed < 0.5 MPa low, > 0.8 MPa high, moderate between (both bounds moderate).
    pub fn from_s_ed_mpa(s_ed_mpa: f64) -> Self {
        Self::classify(s_ed_mpa, S_ED_LOW_MPA, S_ED_HIGH_MPA)
    }

    /// R < 0.8 low, > 1.2 high, moderate between (both bounds moderate).
    pub fn from_r(r: f64) -> Self {
        Self::classify(r, R_LOW, R_HIGH)
    }
}

/// R accumulated up to one year of exposure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct YearR {
    /// i: year of exposure, 1..=n.
    pub year: u32,
    /// b + i, years.
    pub age: f64,
    /// S_ui = 6.75 − 0.066 (b + i), MPa.
    pub s_u_mpa: f64,
    /// R after years 1..=i.
    pub r: f64,
}

/// R over the whole working life and year by year (the last entry's `r` equals `r`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RFactor {
    pub r: f64,
    pub r_by_year: Vec<YearR>,
}

/// ISO 2631-5:2004 eq. (4): R = [Σ_{i=1..n} (S_ed N^(1/6) / (S_ui − c))⁶]^(1/6), S_ui = 6.75 − 0.066 (b + i).
pub fn r_factor(s_ed_mpa: f64, exposure: &Exposure) -> Result<RFactor, Iso2631_5Error> {
    r_factor_years(
        s_ed_mpa,
        exposure.days_per_year(),
        exposure.age_start_years(),
        exposure.exposure_years(),
    )
}

/// R from raw N (days per year), b (age at start) and n (years); refuses any year where S_ui − c ≤ 0.
pub(crate) fn r_factor_years(
    s_ed_mpa: f64,
    days_per_year: f64,
    age_start_years: f64,
    exposure_years: u32,
) -> Result<RFactor, Iso2631_5Error> {
    if !(s_ed_mpa.is_finite() && s_ed_mpa >= 0.0) {
        return Err(Iso2631_5Error::InvalidSed(s_ed_mpa));
    }
    let daily_stress_mpa = s_ed_mpa * days_per_year.powf(1.0 / 6.0);
    let mut sum = 0.0;
    let mut r_by_year = Vec::with_capacity(exposure_years as usize);
    for year in 1..=exposure_years {
        let age = age_start_years + f64::from(year);
        let s_u_mpa = S_U_INTERCEPT_MPA - S_U_SLOPE_MPA_PER_YEAR * age;
        let margin_mpa = s_u_mpa - STATIC_STRESS_MPA;
        if margin_mpa.is_nan() || margin_mpa <= 0.0 {
            return Err(Iso2631_5Error::StrengthExhausted {
                year,
                age_years: age,
                s_u_mpa,
            });
        }
        sum += (daily_stress_mpa / margin_mpa).powi(6);
        r_by_year.push(YearR {
            year,
            age,
            s_u_mpa,
            r: sum.powf(1.0 / 6.0),
        });
    }
    let r = r_by_year.last().map_or(0.0, |y| y.r);
    Ok(RFactor { r, r_by_year })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_years_where_strength_reaches_static_stress() {
        // Age 60 + 39 = 99: S_u = 6.75 − 6.534 = 0.216 MPa < c = 0.25 MPa.
        let err = r_factor_years(0.5, 240.0, 60.0, 45).unwrap_err();
        assert_eq!(
            err,
            Iso2631_5Error::StrengthExhausted {
                year: 39,
                age_years: 99.0,
                s_u_mpa: S_U_INTERCEPT_MPA - S_U_SLOPE_MPA_PER_YEAR * 99.0
            }
        );
        assert!(err.to_string().contains("year 39"), "{err}");
        // Age 98 is still allowed: 6.75 − 6.468 − 0.25 = 0.032 MPa > 0.
        assert!(r_factor_years(0.5, 240.0, 60.0, 38).is_ok());
    }

    #[test]
    fn refuses_non_finite_or_negative_s_ed() {
        for s in [f64::NAN, f64::INFINITY, -0.1] {
            assert!(matches!(
                r_factor_years(s, 240.0, 20.0, 45),
                Err(Iso2631_5Error::InvalidSed(_))
            ));
        }
    }

    #[test]
    fn classes_follow_the_thresholds() {
        assert_eq!(Risk::from_s_ed_mpa(0.49), Risk::Low);
        assert_eq!(Risk::from_s_ed_mpa(0.5), Risk::Moderate);
        assert_eq!(Risk::from_s_ed_mpa(0.8), Risk::Moderate);
        assert_eq!(Risk::from_s_ed_mpa(0.81), Risk::High);
        assert_eq!(Risk::from_r(0.79), Risk::Low);
        assert_eq!(Risk::from_r(1.2), Risk::Moderate);
        assert_eq!(Risk::from_r(1.21), Risk::High);
    }
}
