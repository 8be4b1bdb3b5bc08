//! What the assessment needs to know beyond the signal: how long the operator is exposed and who they are.
//!
//! Field names match the report's `exposure` section and the API's request body, so an error can name the
//! field the user typed.

use crate::sex::Sex;
use serde::{Deserialize, Serialize};

/// ISO 2631-5:2004 S_ui = 6.75 − 0.066 (b + i) MPa must stay above c = 0.25 MPa for every year i ≤ n,
/// i.e. b + n < (6.75 − 0.25) / 0.066 ≈ 98.48 years.
pub const MAX_AGE_AT_END_YEARS: f64 = (6.75 - 0.25) / 0.066;

/// A field of the exposure or subject that is out of range; `field` is the request/report field name.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct ExposureError {
    pub field: &'static str,
    pub message: String,
}

fn err(field: &'static str, message: impl Into<String>) -> ExposureError {
    ExposureError {
        field,
        message: message.into(),
    }
}

fn finite(field: &'static str, v: f64) -> Result<f64, ExposureError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(field, format!("must be a finite number, got {v}")))
    }
}

/// Daily and lifetime exposure; valid once constructed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Exposure {
    /// t_d: daily exposure time in hours (0 < t_d ≤ 24).
    daily_exposure_h: f64,
    /// N: exposure days per year (0 < N ≤ 366).
    days_per_year: f64,
    /// b: age at the start of exposure in years.
    age_start_years: f64,
    /// n: whole years of exposure (≥ 1).
    exposure_years: u32,
}

impl Default for Exposure {
    /// 8 h a day, 240 days a year, from age 20 for 45 years (the seed papers' defaults).
    fn default() -> Self {
        Self {
            daily_exposure_h: 8.0,
            days_per_year: 240.0,
            age_start_years: 20.0,
            exposure_years: 45,
        }
    }
}

impl Exposure {
    /// `exposure_years` is taken as f64 so that `45.0` is accepted, but must be whole.
    pub fn new(
        daily_exposure_h: f64,
        days_per_year: f64,
        age_start_years: f64,
        exposure_years: f64,
    ) -> Result<Self, ExposureError> {
        let t_d = finite("daily_exposure_h", daily_exposure_h)?;
        if !(t_d > 0.0 && t_d <= 24.0) {
            return Err(err(
                "daily_exposure_h",
                format!("must be above 0 and at most 24 hours, got {t_d}"),
            ));
        }
        let n_days = finite("days_per_year", days_per_year)?;
        if !(n_days > 0.0 && n_days <= 366.0) {
            return Err(err(
                "days_per_year",
                format!("must be above 0 and at most 366, got {n_days}"),
            ));
        }
        let b = finite("age_start_years", age_start_years)?;
        if !(0.0..=MAX_AGE_AT_END_YEARS).contains(&b) {
            return Err(err(
                "age_start_years",
                format!("must be between 0 and 98 years, got {b}"),
            ));
        }
        let n = finite("exposure_years", exposure_years)?;
        if n.fract() != 0.0 || !(1.0..=100.0).contains(&n) {
            return Err(err(
                "exposure_years",
                format!("must be a whole number of years from 1 to 100, got {n}"),
            ));
        }
        if b + n >= MAX_AGE_AT_END_YEARS {
            return Err(err(
                "exposure_years",
                format!(
                    "age at the end of exposure b + n = {} years is too high: ISO 2631-5:2004's ultimate strength \
                     S_u = 6.75 − 0.066·age MPa falls to the static stress c = 0.25 MPa at {:.1} years",
                    b + n,
                    MAX_AGE_AT_END_YEARS
                ),
            ));
        }
        Ok(Self {
            daily_exposure_h: t_d,
            days_per_year: n_days,
            age_start_years: b,
            exposure_years: n as u32,
        })
    }

    pub fn daily_exposure_h(&self) -> f64 {
        self.daily_exposure_h
    }

    /// t_d in seconds.
    pub fn daily_exposure_s(&self) -> f64 {
        self.daily_exposure_h * 3600.0
    }

    pub fn days_per_year(&self) -> f64 {
        self.days_per_year
    }

    pub fn age_start_years(&self) -> f64 {
        self.age_start_years
    }

    pub fn exposure_years(&self) -> u32 {
        self.exposure_years
    }

    /// b + n: the age at the end of the assessed working life (the default subject age).
    pub fn age_at_end_years(&self) -> f64 {
        self.age_start_years + f64::from(self.exposure_years)
    }
}

/// Body mass in kg, 20–300 kg.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Serialize)]
pub struct BodyMass(f64);

impl BodyMass {
    pub const DEFAULT_KG: f64 = 75.0;

    pub fn new(kg: f64) -> Result<Self, ExposureError> {
        let kg = finite("body_mass_kg", kg)?;
        if !(20.0..=300.0).contains(&kg) {
            return Err(err(
                "body_mass_kg",
                format!("must be between 20 and 300 kg, got {kg}"),
            ));
        }
        Ok(Self(kg))
    }

    pub fn kg(self) -> f64 {
        self.0
    }
}

impl Default for BodyMass {
    fn default() -> Self {
        Self(Self::DEFAULT_KG)
    }
}

/// The operator: age (for the IRF's σ_u(age)), body mass (for the spine model's scaling) and sex (ISO
/// 2631-5:2018 Annex C's reference subject).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Subject {
    age_years: f64,
    body_mass: BodyMass,
    sex: Sex,
}

impl Subject {
    /// `age_years` None means b + n, the end of the assessed working life (where σ_u is lowest).
    pub fn new(
        age_years: Option<f64>,
        body_mass_kg: Option<f64>,
        exposure: &Exposure,
    ) -> Result<Self, ExposureError> {
        let age = match age_years {
            Some(a) => finite("age_years", a)?,
            None => exposure.age_at_end_years(),
        };
        if !(age > 0.0 && age <= 120.0) {
            return Err(err(
                "age_years",
                format!("must be above 0 and at most 120 years, got {age}"),
            ));
        }
        let body_mass = match body_mass_kg {
            Some(kg) => BodyMass::new(kg)?,
            None => BodyMass::default(),
        };
        Ok(Self {
            age_years: age,
            body_mass,
            sex: Sex::default(),
        })
    }

    pub fn with_sex(self, sex: Sex) -> Self {
        Self { sex, ..self }
    }

    pub fn sex(&self) -> Sex {
        self.sex
    }

    pub fn age_years(&self) -> f64 {
        self.age_years
    }

    pub fn body_mass(&self) -> BodyMass {
        self.body_mass
    }
}

/// The optional, unvalidated form used by the API body and CLI flags (every field defaults as in the CLI).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ExposureInput {
    pub daily_exposure_h: Option<f64>,
    /// What this recording stands for in the operator's day ("loader", "haul truck"): 1–100 characters,
    /// no control characters. A label only: it changes no figure.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(min_length = 1, max_length = 100))]
    pub activity: Option<String>,
    pub days_per_year: Option<f64>,
    pub age_start_years: Option<f64>,
    pub exposure_years: Option<f64>,
}

impl ExposureInput {
    pub fn parse(&self) -> Result<Exposure, ExposureError> {
        let d = Exposure::default();
        Exposure::new(
            self.daily_exposure_h.unwrap_or(d.daily_exposure_h),
            self.days_per_year.unwrap_or(d.days_per_year),
            self.age_start_years.unwrap_or(d.age_start_years),
            self.exposure_years.unwrap_or(f64::from(d.exposure_years)),
        )
    }
}

/// The optional, unvalidated subject.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SubjectInput {
    /// Years, above 0 and at most 120 [default: age_start_years + exposure_years].
    pub age_years: Option<f64>,
    /// 20–300 kg [default: 75].
    #[cfg_attr(feature = "openapi", schema(minimum = 20, maximum = 300))]
    pub body_mass_kg: Option<f64>,
    /// `male` (default) or `female`: ISO 2631-5:2018 Annex C's reference subject.
    pub sex: Option<Sex>,
}

impl SubjectInput {
    pub fn parse(&self, exposure: &Exposure) -> Result<Subject, ExposureError> {
        Ok(Subject::new(self.age_years, self.body_mass_kg, exposure)?
            .with_sex(self.sex.unwrap_or_default()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers() {
        let e = ExposureInput::default().parse().unwrap();
        assert_eq!(
            (
                e.daily_exposure_h(),
                e.days_per_year(),
                e.age_start_years(),
                e.exposure_years()
            ),
            (8.0, 240.0, 20.0, 45)
        );
        let s = SubjectInput::default().parse(&e).unwrap();
        assert_eq!(s.age_years(), 65.0);
        assert_eq!(s.body_mass().kg(), 75.0);
    }

    #[test]
    fn names_the_field_that_is_wrong() {
        assert_eq!(
            Exposure::new(0.0, 240.0, 20.0, 45.0).unwrap_err().field,
            "daily_exposure_h"
        );
        assert_eq!(
            Exposure::new(8.0, 400.0, 20.0, 45.0).unwrap_err().field,
            "days_per_year"
        );
        assert_eq!(
            Exposure::new(8.0, 240.0, 20.0, 45.5).unwrap_err().field,
            "exposure_years"
        );
        assert_eq!(BodyMass::new(5.0).unwrap_err().field, "body_mass_kg");
    }

    #[test]
    fn refuses_ages_where_s_u_reaches_c() {
        // 6.75 − 0.066·98 = 0.282 > 0.25: allowed; 6.75 − 0.066·99 = 0.216 < 0.25: refused.
        assert!(Exposure::new(8.0, 240.0, 50.0, 48.0).is_ok());
        assert!(Exposure::new(8.0, 240.0, 50.0, 49.0).is_err());
    }
}
