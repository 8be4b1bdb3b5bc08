//! The serialisable `iso2631_1` section of the report: per-axis values (clause 6 metrics, the daily
//! A_j(8) and VDV, times to the action and limit values) and the daily exposure against Directive
//! 2002/44/EC and the ISO 2631-1 Annex B caution zone.

use super::limits::{Class, HealthGuidanceZone, LimitProfile, ZonePosition};
use super::weighting::Weighting;
use crate::axes::{Axis, Xyz};
use serde::{Deserialize, Serialize};

/// One axis of the report. `a_w_ms2` and `vdv_ms175` are without k; `a8_ms2` and `vdv_daily_ms175` include k.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AxisExposure {
    /// "Wd" or "Wk".
    pub weighting: Weighting,
    /// ISO 2631-1 7.2.3 multiplying factor k.
    pub k: f64,
    /// Weighted r.m.s. over the record, ISO 2631-1 eq. (1), without k.
    pub a_w_ms2: f64,
    /// max |a_w(t)| of the weighted signal.
    pub peak_ms2: f64,
    /// max |a_w| / a_w (weighted signal); null for a zero signal.
    pub crest_factor: Option<f64>,
    /// ISO 2631-1 6.2.1: crest factor above 9 (the basic method may underestimate).
    pub crest_factor_above_9: bool,
    /// Maximum transient vibration value: max of the linear 1 s running r.m.s.; null under 1 s.
    pub mtvv_ms2: Option<f64>,
    /// Max of the exponential running r.m.s., τ = 1 s; null under 1 s.
    pub mtvv_exp_ms2: Option<f64>,
    /// Vibration dose value of the record, ISO 2631-1 eq. (5), without k.
    pub vdv_ms175: f64,
    /// MTVV / a_w (ISO 2631-1 eq. (9)).
    pub mtvv_ratio: Option<f64>,
    /// VDV / (a_w T^¼) (ISO 2631-1 eq. (10)).
    pub vdv_ratio: Option<f64>,
    /// MTVV ratio > 1.5 or VDV ratio > 1.75: ISO 2631-1 6.3.3 additional methods apply.
    pub additional_methods: bool,
    /// A_j(8) = k a_w √(T_exp / 8 h).
    pub a8_ms2: f64,
    /// k VDV (T_exp / T_meas)^¼.
    pub vdv_daily_ms175: f64,
    /// 100 (A_j(8) / 0.5)².
    pub hse_points: f64,
    /// Daily exposure time at which A_j(8) reaches the profile's action value; null if a_w = 0.
    pub time_to_action_h: Option<f64>,
    /// Daily exposure time at which A_j(8) reaches the profile's limit value; null if a_w = 0.
    pub time_to_limit_h: Option<f64>,
    /// Daily exposure time at which the daily VDV reaches the profile's VDV action value.
    pub time_to_vdv_action_h: Option<f64>,
    /// Daily exposure time at which the daily VDV reaches the profile's VDV limit value.
    pub time_to_vdv_limit_h: Option<f64>,
}

/// Directive 2002/44/EC classes (strict >) under the report's profile.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Eu2002_44 {
    pub a8: Class,
    pub vdv: Class,
}

/// Where the daily values sit against the ISO 2631-1 Annex B caution zone (guidance, not a limit).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct HealthGuidance {
    pub zone: HealthGuidanceZone,
    pub a8: ZonePosition,
    pub vdv: ZonePosition,
}

/// The report's `iso2631_1` section.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Iso2631_1Report {
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub axes: Xyz<AxisExposure>,
    /// Daily A(8): the highest axis A_j(8) (k included).
    pub a8_ms2: f64,
    #[cfg_attr(feature = "openapi", schema(value_type = String))]
    pub a8_axis: Axis,
    /// Daily VDV: the highest axis (k included).
    pub vdv_daily_ms175: f64,
    #[cfg_attr(feature = "openapi", schema(value_type = String))]
    pub vdv_axis: Axis,
    /// a_v = (Σ k_j² a_wj²)^½ with k = (1.4, 1.4, 1.0): informative only, never used for A(8).
    pub vector_sum_ms2: f64,
    /// HSE exposure points of the daily A(8).
    pub hse_points: f64,
    pub eu_2002_44: Eu2002_44,
    /// Name of the threshold profile used (`eu`, `de`).
    pub profile: String,
    /// The thresholds used.
    pub thresholds: LimitProfile,
    pub health_guidance: HealthGuidance,
    /// Any axis calls for the additional methods.
    pub additional_methods: bool,
    /// T_meas = N / f_s.
    pub measured_s: f64,
    /// T_exp, the daily exposure time.
    pub exposure_s: f64,
}
