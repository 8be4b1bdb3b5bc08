//! The report's `iso2631_5_2018` section: a sibling of the 2004 `iso2631_5` section, never mixed with it.

use super::regime::Regime;
use super::risk::{Risk2018, YearR2018};
use crate::sex::Sex;
use serde::{Deserialize, Serialize};

/// The edition the section follows; serialises as `"2018"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub enum Edition2018 {
    #[default]
    #[serde(rename = "2018")]
    Iso2631_5_2018,
}

/// How the section was obtained; the fields marked "set by the caller" describe steps done before
/// [`evaluate`](super::evaluate), which cannot see them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Conventions2018 {
    /// The half-cycle peak rule ([`PEAK_RULE`](super::PEAK_RULE)).
    pub peak_rule: String,
    /// Rate the spinal response was computed at: the record's own, Hz.
    pub sampling_rate_hz: f64,
    /// How H(jω) was realised in the time domain, and its error bound.
    pub transfer_function: String,
    /// Initial state of the filter and the record's ends.
    pub initial_state: String,
    /// How t_m and t_d enter D_zd.
    pub dose_scaling: String,
    /// t_m = N / f_s, the measured duration D_z was computed over, s.
    pub measured_s: f64,
    /// t_d, the daily exposure D_zd is scaled to, s.
    pub daily_exposure_s: f64,
    /// The ages at which S_u,i is taken.
    pub year_ages: String,
    /// The clause 4 regime rule ([`REGIME_RULE`](super::REGIME_RULE)).
    pub regime_rule: String,
    /// The largest |a_z| of the seat signal given, m/s² (the regime's peak criterion).
    pub max_abs_seat_z_ms2: f64,
    /// The contact-lost flag the caller passed (the spine model's).
    pub seat_contact_lost: bool,
    /// The rule of `r_risk` ([`R_RISK_RULE`](super::R_RISK_RULE)).
    pub r_risk_rule: String,
    /// DC/gravity removal applied to the seat signal (set by the caller; H passes 0 Hz with gain 1).
    pub gravity_removal: Option<String>,
    /// Resampling applied before, if any (set by the caller).
    pub resampler: Option<String>,
}

/// The report's `iso2631_5_2018` section.
///
/// `regime_note` is a top-level field (not inside `conventions`) because it qualifies the result itself: it
/// is the clause 4 statement a less severe record must carry, and null for a severe one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Iso2631_5_2018Report {
    pub edition: Edition2018,
    /// ISO 2631-5:2018 clause 4 regime.
    pub regime: Regime,
    /// For the less severe regime: the standard refers it to Annex A; clause 5 was applied as an
    /// approximation. Null when severe.
    pub regime_note: Option<String>,
    /// The Annex C reference subject.
    pub sex: Sex,
    /// Number of positive peaks A_z,i (half cycles counted by the peak rule).
    pub peaks: u64,
    /// Clause 5.3: D_z = 1.07 (Σ A_z,i⁶)^(1/6) over t_m, m/s².
    pub d_z_ms2: f64,
    /// Clause 5.3: D_zd = D_z (t_d/t_m)^(1/6), m/s².
    pub d_zd_ms2: f64,
    /// Annex C: S_d = m_z D_zd, MPa.
    pub s_d_mpa: f64,
    /// Annex C: S_stat = m_z · 9.81, MPa.
    pub s_stat_mpa: f64,
    /// Annex C: R at the end of the working life.
    pub r: f64,
    /// Class of `p_injury` (see [`Risk2018`]).
    pub r_risk: Risk2018,
    /// Annex C: P(R) = 1 − exp(−(R/α)^β), a probability in [0, 1].
    pub p_injury: f64,
    /// R and P after each year of exposure.
    pub r_by_year: Vec<YearR2018>,
    pub conventions: Conventions2018,
    /// Where the constants come from (`Constants2018::source`).
    pub constants_source: String,
}
