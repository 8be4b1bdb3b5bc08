//! Every number of ISO 2631-5:2018 clause 5 and Annex C as data, with the source it was taken from.
//!
//! The purchased standard was not consulted: the values come from public secondary sources that agree with
//! each other (`/work/shared/reference/iso2631-5-2018.md`). A user holding the standard loads a corrected JSON
//! document (the same shape [`Constants2018`] serialises to) without a code change; deserialisation
//! validates it exactly as [`Constants2018::new`] does.

use crate::sex::Sex;
use serde::{Deserialize, Serialize};

/// Provenance of [`Constants2018::default`].
pub const DEFAULT_SOURCE: &str = "phonometry docs/multiple-shock-vibration.md; de la Hoz-Torres et al. 2022; \
standard not consulted";

/// One quadratic factor 1 + 2ζ (jω/ω_n) + (jω/ω_n)² of the clause 5 transfer function.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuadraticTerm {
    /// ω_n, rad/s.
    pub omega_rad_s: f64,
    /// ζ, dimensionless.
    pub zeta: f64,
}

/// ISO 2631-5:2018 clause 5.2: H(jω) = (zero term) / Π_{k=1..6} (pole term k).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransferFunctionConstants {
    /// Numerator: ω₀ = 34 rad/s, ζ₀ = 0.35.
    pub zero: QuadraticTerm,
    /// Denominator: six underdamped pairs (31, 0.21), (230, 0.88), (260, 0.80), (320, 0.40), (380, 0.75),
    /// (420, 0.65).
    pub poles: [QuadraticTerm; 6],
}

/// The Annex C reference subject's numbers for one sex.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubjectConstants {
    /// m_z: daily dose to compressive stress, MPa per m/s² (Annex C, S_d = m_z D_zd).
    pub m_z_mpa_per_ms2: f64,
    /// S_age: loss of ultimate strength per year of age, MPa/year (Annex C, S_u,i = 6.75 − S_age (b + i)).
    pub s_age_mpa_per_year: f64,
    /// α of the Weibull injury model P = 1 − exp(−(R/α)^β).
    pub weibull_alpha: f64,
    /// β of the Weibull injury model.
    pub weibull_beta: f64,
}

/// Injury-probability bounds of the report's `r_risk` class (a spinedose convention, not the standard's).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RiskClassConstants {
    /// P below this is `low` (0.10: below the R of Annex C's 10 % level).
    pub low_below_p_injury: f64,
    /// P above this is `high` (0.50: above the R of Annex C's 50 % level).
    pub high_above_p_injury: f64,
}

/// The plain, unchecked form of [`Constants2018`]: what a JSON file holds. Build one, edit it, and turn it
/// into [`Constants2018`] with [`Constants2018::new`] to have it checked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constants2018Values {
    /// Where the numbers come from (reported as the section's `constants_source`).
    pub source: String,
    /// Clause 5.2 transfer function.
    pub transfer_function: TransferFunctionConstants,
    /// Clause 5.3: D_z = 1.07 (Σ A_z,i⁶)^(1/6).
    pub dose_factor: f64,
    /// Annex C: S_stat = m_z · 9.81 (the acceleration of gravity as the reference writes it, m/s²).
    pub static_gravity_ms2: f64,
    /// Annex C: the 6.75 MPa of S_u,i = 6.75 − S_age (b + i).
    pub s_u_intercept_mpa: f64,
    /// Age in the first exposure year is b + this, years (0 to 1). The reference's worked example
    /// (R = 1.22 male, 0.962 female) and phonometry's code sum i = 0..n−1, i.e. ages b, b+1, …, b+n−1: 0.
    /// The formula as the project reference prints it (i = 1..n, ages b+1 … b+n) is 1; it gives R = 1.233
    /// and 0.969 on the same example, and the standard's printed female R = 0.97 would agree with it.
    pub first_year_age_offset_years: f64,
    /// Reference male (82 kg).
    pub male: SubjectConstants,
    /// Reference female (64 kg).
    pub female: SubjectConstants,
    /// Clause 4: a seat peak |a_z| above this is the severe regime, m/s² (1 g = 9.80665 m/s²).
    pub severe_seat_peak_ms2: f64,
    /// Bounds of `r_risk`.
    pub risk_classes: RiskClassConstants,
}

impl Default for Constants2018Values {
    /// The reference values (`/work/shared/reference/iso2631-5-2018.md`).
    fn default() -> Self {
        let term = |omega_rad_s, zeta| QuadraticTerm { omega_rad_s, zeta };
        Self {
            source: DEFAULT_SOURCE.to_owned(),
            transfer_function: TransferFunctionConstants {
                zero: term(34.0, 0.35),
                poles: [
                    term(31.0, 0.21),
                    term(230.0, 0.88),
                    term(260.0, 0.80),
                    term(320.0, 0.40),
                    term(380.0, 0.75),
                    term(420.0, 0.65),
                ],
            },
            dose_factor: 1.07,
            static_gravity_ms2: 9.81,
            s_u_intercept_mpa: 6.75,
            first_year_age_offset_years: 0.0,
            male: SubjectConstants {
                m_z_mpa_per_ms2: 0.029,
                s_age_mpa_per_year: 0.052,
                weibull_alpha: 1.613,
                weibull_beta: 2.799,
            },
            female: SubjectConstants {
                m_z_mpa_per_ms2: 0.025,
                s_age_mpa_per_year: 0.039,
                weibull_alpha: 0.959,
                weibull_beta: 3.709,
            },
            severe_seat_peak_ms2: crate::G_MS2,
            risk_classes: RiskClassConstants {
                low_below_p_injury: 0.10,
                high_above_p_injury: 0.50,
            },
        }
    }
}

/// A constant that is out of range; `field` is its JSON path (e.g. `transfer_function.poles[3].zeta`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("ISO 2631-5:2018 constant {field} must be {rule}, got {value}")]
pub struct ConstantsError {
    pub field: String,
    /// The offending value as given.
    pub value: String,
    pub rule: &'static str,
}

/// Smallest relative distance between two poles of H: closer poles make the partial-fraction residues of
/// the time-domain realisation ill-conditioned (they tend to a double pole, which it does not handle).
const MIN_POLE_SEPARATION: f64 = 1e-3;

/// ISO 2631-5:2018 constants, checked: every number finite and positive (the age offset in 0..=1), the
/// poles underdamped (0 < ζ < 1) and distinct, 0 < low < high < 1 for the risk classes.
///
/// `Default` is the reference values (always valid).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Constants2018Values", into = "Constants2018Values")]
pub struct Constants2018(Constants2018Values);

impl TryFrom<Constants2018Values> for Constants2018 {
    type Error = ConstantsError;
    fn try_from(values: Constants2018Values) -> Result<Self, Self::Error> {
        Self::new(values)
    }
}

impl From<Constants2018> for Constants2018Values {
    fn from(constants: Constants2018) -> Self {
        constants.0
    }
}

fn bad(
    field: impl Into<String>,
    value: impl std::fmt::Debug,
    rule: &'static str,
) -> ConstantsError {
    ConstantsError {
        field: field.into(),
        value: format!("{value:?}"),
        rule,
    }
}

fn positive(field: impl Into<String>, value: f64) -> Result<(), ConstantsError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(bad(field, value, "a finite number above 0"))
    }
}

fn check_subject(name: &str, s: &SubjectConstants) -> Result<(), ConstantsError> {
    positive(format!("{name}.m_z_mpa_per_ms2"), s.m_z_mpa_per_ms2)?;
    positive(format!("{name}.s_age_mpa_per_year"), s.s_age_mpa_per_year)?;
    positive(format!("{name}.weibull_alpha"), s.weibull_alpha)?;
    positive(format!("{name}.weibull_beta"), s.weibull_beta)
}

fn check_transfer_function(tf: &TransferFunctionConstants) -> Result<(), ConstantsError> {
    positive("transfer_function.zero.omega_rad_s", tf.zero.omega_rad_s)?;
    positive("transfer_function.zero.zeta", tf.zero.zeta)?;
    for (k, pole) in tf.poles.iter().enumerate() {
        positive(
            format!("transfer_function.poles[{k}].omega_rad_s"),
            pole.omega_rad_s,
        )?;
        if !(pole.zeta > 0.0 && pole.zeta < 1.0) {
            return Err(bad(
                format!("transfer_function.poles[{k}].zeta"),
                pole.zeta,
                "between 0 and 1 exclusive (an underdamped pair, as every reference pole is)",
            ));
        }
    }
    let roots = super::transfer::upper_poles(tf);
    for (k, p) in roots.iter().enumerate() {
        for q in &roots[..k] {
            if (p - q).norm() < MIN_POLE_SEPARATION * p.norm().max(q.norm()) {
                return Err(bad(
                    format!("transfer_function.poles[{k}].omega_rad_s"),
                    tf.poles[k].omega_rad_s,
                    "a pole distinct from the others (relative distance ≥ 1e-3)",
                ));
            }
        }
    }
    Ok(())
}

impl Constants2018 {
    /// Checks `values` (see the type's invariants); the error names the first bad field.
    pub fn new(values: Constants2018Values) -> Result<Self, ConstantsError> {
        let v = &values;
        if v.source.trim().is_empty() {
            return Err(bad("source", &v.source, "a non-empty provenance string"));
        }
        check_transfer_function(&v.transfer_function)?;
        positive("dose_factor", v.dose_factor)?;
        positive("static_gravity_ms2", v.static_gravity_ms2)?;
        positive("s_u_intercept_mpa", v.s_u_intercept_mpa)?;
        let offset = v.first_year_age_offset_years;
        if !(0.0..=1.0).contains(&offset) {
            return Err(bad(
                "first_year_age_offset_years",
                offset,
                "between 0 and 1 years",
            ));
        }
        check_subject("male", &v.male)?;
        check_subject("female", &v.female)?;
        positive("severe_seat_peak_ms2", v.severe_seat_peak_ms2)?;
        let classes = &v.risk_classes;
        let (low, high) = (classes.low_below_p_injury, classes.high_above_p_injury);
        if !(low > 0.0 && low < 1.0) {
            return Err(bad(
                "risk_classes.low_below_p_injury",
                low,
                "a probability between 0 and 1 exclusive",
            ));
        }
        if !(high > low && high < 1.0) {
            return Err(bad(
                "risk_classes.high_above_p_injury",
                high,
                "a probability above low_below_p_injury and below 1",
            ));
        }
        Ok(Self(values))
    }

    /// The checked values.
    pub fn values(&self) -> &Constants2018Values {
        &self.0
    }

    /// The reference subject's numbers for `sex`.
    pub fn subject(&self, sex: Sex) -> &SubjectConstants {
        match sex {
            Sex::Male => &self.0.male,
            Sex::Female => &self.0.female,
        }
    }

    /// The provenance string.
    pub fn source(&self) -> &str {
        &self.0.source
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_round_trip_through_json() {
        let c = Constants2018::default();
        assert_eq!(Constants2018::new(c.values().clone()).as_ref(), Ok(&c));
        let json = serde_json::to_string(&c).unwrap();
        assert_eq!(serde_json::from_str::<Constants2018>(&json).unwrap(), c);
    }

    #[test]
    fn names_the_bad_field() {
        let mut v = Constants2018Values::default();
        v.transfer_function.poles[3].zeta = 1.0;
        assert_eq!(
            Constants2018::new(v).unwrap_err().field,
            "transfer_function.poles[3].zeta"
        );
        let mut v = Constants2018Values::default();
        v.female.weibull_beta = -3.7;
        assert_eq!(
            Constants2018::new(v).unwrap_err().field,
            "female.weibull_beta"
        );
        let mut v = Constants2018Values::default();
        v.transfer_function.poles[2] = v.transfer_function.poles[1];
        assert_eq!(
            Constants2018::new(v).unwrap_err().field,
            "transfer_function.poles[2].omega_rad_s"
        );
        let mut v = Constants2018Values::default();
        v.risk_classes.high_above_p_injury = 0.05;
        assert_eq!(
            Constants2018::new(v).unwrap_err().field,
            "risk_classes.high_above_p_injury"
        );
        let v = Constants2018Values {
            dose_factor: f64::NAN,
            ..Default::default()
        };
        assert_eq!(Constants2018::new(v).unwrap_err().field, "dose_factor");
    }
}
