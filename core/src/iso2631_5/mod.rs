//! ISO 2631-5:2004: lumbar spine response to multiple shocks, daily equivalent static compression S_ed and
//! the adverse-health-effect factor R.
//!
//! Chain: 160 Hz seat signal (mean removed by the pipeline) → lumbar responses (x, y: [`sdof`]; z: [`rnn`])
//! → half-cycle [`peaks`] → [`dose`] D_k, D_kd, S_ed → [`risk`] R by year and classes. [`evaluate`] streams
//! the chain sample by sample: no full-length response buffer is allocated.
//!
//! [`sdof`]: crate::iso2631_5::sdof
//! [`rnn`]: crate::iso2631_5::rnn
//! [`peaks`]: crate::iso2631_5::peaks
//! [`dose`]: crate::iso2631_5::dose
//! [`risk`]: crate::iso2631_5::risk
//! [`evaluate`]: crate::iso2631_5::evaluate

pub mod dose;
pub mod peaks;
pub mod risk;
pub mod rnn;
pub mod sdof;
mod stream;
pub use stream::Models;

pub use dose::{
    ExposureCondition, M_MPA_PER_MS2, SixthPowerNorm, combine_daily_doses, daily_dose_ms2,
    dose_ms2, s_ed_mpa,
};
pub use peaks::{PEAK_RULE, PeakDetector, Polarity, peaks_xy, peaks_z};
pub use risk::{RFactor, Risk, YearR, r_factor};
pub use rnn::{LumbarRnn, lumbar_response_z};
pub use sdof::{LumbarSdof, SdofCoefficients, lumbar_response_xy};

use crate::axes::Xyz;
use crate::exposure::Exposure;
use crate::recording::Recording;
use serde::{Deserialize, Serialize};

/// f_s at which both ISO 2631-5:2004 lumbar models are defined, Hz.
pub const MODEL_RATE_HZ: f64 = 160.0;

/// Relative tolerance on the 160 Hz rate (a rate computed as N/T in floating point may miss it by an ulp).
const RATE_TOLERANCE: f64 = 1e-9;

/// Why an ISO 2631-5 result cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Iso2631_5Error {
    #[error(
        "ISO 2631-5:2004 lumbar models are defined only at {MODEL_RATE_HZ} Hz; the recording is at {rate_hz} Hz \
         (resample it to 160 Hz first)"
    )]
    WrongRate { rate_hz: f64 },
    #[error(
        "year {year} of exposure (age {age_years} years): the ultimate strength S_u = {s_u_mpa:.3} MPa is not \
         above the static stress c = 0.25 MPa, so ISO 2631-5:2004's R is undefined"
    )]
    StrengthExhausted {
        year: u32,
        age_years: f64,
        s_u_mpa: f64,
    },
    #[error("S_ed must be a finite stress ≥ 0 MPa, got {0}")]
    InvalidSed(f64),
    #[error("exposure condition {field}: must be {rule}, got {value}")]
    InvalidCondition {
        field: &'static str,
        value: f64,
        rule: &'static str,
    },
}

/// The edition the result follows; serialises as `"2004"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub enum Edition {
    #[default]
    #[serde(rename = "2004")]
    Iso2631_5_2004,
}

/// One axis' peaks and doses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AxisDose {
    /// Number of peaks A_ik (half cycles counted by the peak rule).
    pub peaks: u64,
    /// D_k over the measured period t_m, m/s².
    pub dose_ms2: f64,
    /// D_kd = D_k (t_d/t_m)^(1/6), m/s².
    pub daily_dose_ms2: f64,
    /// The largest peak A_ik, m/s² (0 without peaks).
    pub max_peak_ms2: f64,
}

/// Schema-only mirror of `Xyz<AxisDose>` (Xyz itself has no schema).
#[cfg(feature = "openapi")]
#[derive(utoipa::ToSchema)]
#[allow(dead_code)]
struct AxisDoses {
    x: AxisDose,
    y: AxisDose,
    z: AxisDose,
}

/// How the result was obtained; the fields marked "set by the caller" describe steps done before `evaluate`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Conventions {
    /// The half-cycle peak rule ([`PEAK_RULE`]).
    pub peak_rule: String,
    /// Rate of the lumbar models, Hz (always 160).
    pub sampling_rate_hz: f64,
    /// Which model coefficients were used and where they come from.
    pub coefficients: String,
    /// Initial state of the z network and the x/y filters.
    pub initial_state: String,
    /// How t_m is counted and how the axes are combined.
    pub dose_scaling: String,
    /// Gravity/DC removal applied before resampling (set by the caller; `evaluate` cannot see it).
    pub gravity_removal: Option<String>,
    /// Resampler that brought the record to 160 Hz (set by the caller).
    pub resampler: Option<String>,
}

impl Default for Conventions {
    fn default() -> Self {
        Self {
            peak_rule: PEAK_RULE.to_owned(),
            sampling_rate_hz: MODEL_RATE_HZ,
            coefficients: "x, y: SDOF f_n = 2.125 Hz, ζ = 0.22, first-order-hold discretisation at 160 Hz \
                           (b0 0.0192752, b1 0.00433451, b2 −0.0167763, a1 −1.957115, a2 0.963949); z: \
                           ISO 2631-5:2004 recurrent network, 7 tanh units, weights as published in Project \
                           Chrono ChISO2631_5_Wz; f64 throughout, tanh evaluated branch-free within 4e-16 of \
                           libm"
                .to_owned(),
            initial_state: "zero: the SDOF filters start at rest and the z network with zero past inputs and \
                            outputs"
                .to_owned(),
            dose_scaling: "t_m = N / 160 Hz; D_kd = D_k (t_d/t_m)^(1/6) per axis; S_ed from the daily doses"
                .to_owned(),
            gravity_removal: None,
            resampler: None,
        }
    }
}

/// The report's `iso2631_5` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Iso2631_5Report {
    pub edition: Edition,
    #[cfg_attr(feature = "openapi", schema(value_type = AxisDoses))]
    pub axes: Xyz<AxisDose>,
    /// S_ed, MPa.
    pub s_ed_mpa: f64,
    pub s_ed_risk: Risk,
    /// R at the end of the working life.
    pub r: f64,
    pub r_risk: Risk,
    pub r_by_year: Vec<YearR>,
    /// t_m: the measured duration the doses were computed over, s.
    pub measured_s: f64,
    /// t_d: the daily exposure the doses were scaled to, s.
    pub daily_exposure_s: f64,
    pub conventions: Conventions,
}

/// ISO 2631-5:2004 for one exposure condition: x/y SDOF and z network responses, peaks, D_k, D_kd, S_ed, R.
///
/// `recording_160hz` is the conditioned (mean-removed) seat signal at exactly 160 Hz; t_m is its duration
/// N/160 s and t_d the exposure's daily time. Set `conventions.gravity_removal` and `conventions.resampler`
/// on the result.
pub fn evaluate(
    recording_160hz: &Recording,
    exposure: &Exposure,
) -> Result<Iso2631_5Report, Iso2631_5Error> {
    let rate_hz = recording_160hz.rate().hz();
    if (rate_hz - MODEL_RATE_HZ).abs() > RATE_TOLERANCE * MODEL_RATE_HZ {
        return Err(Iso2631_5Error::WrongRate { rate_hz });
    }
    let t_m_s = recording_160hz.duration_s();
    let t_d_s = exposure.daily_exposure_s();
    let axes = stream::axis_doses(recording_160hz.axes(), t_d_s, t_m_s);
    report(axes, exposure, t_m_s)
}

/// [`evaluate`] on a 160 Hz signal that arrives in pieces: `feed` pushes every piece, in time order,
/// into the models it is given (so the signal is never held whole) and returns the number of samples
/// N it pushed; t_m = N / 160 Hz.
pub fn evaluate_streamed(
    exposure: &Exposure,
    feed: impl FnOnce(&mut Models) -> usize,
) -> Result<Iso2631_5Report, Iso2631_5Error> {
    let mut models = Models::new();
    let samples_160hz = feed(&mut models);
    let t_m_s = samples_160hz as f64 / MODEL_RATE_HZ;
    let axes = models.finish(exposure.daily_exposure_s(), t_m_s);
    report(axes, exposure, t_m_s)
}

fn report(
    axes: Xyz<AxisDose>,
    exposure: &Exposure,
    t_m_s: f64,
) -> Result<Iso2631_5Report, Iso2631_5Error> {
    let t_d_s = exposure.daily_exposure_s();
    let s_ed = s_ed_mpa(Xyz::new(
        axes.x.daily_dose_ms2,
        axes.y.daily_dose_ms2,
        axes.z.daily_dose_ms2,
    ));
    let RFactor { r, r_by_year } = r_factor(s_ed, exposure)?;
    Ok(Iso2631_5Report {
        edition: Edition::Iso2631_5_2004,
        axes,
        s_ed_mpa: s_ed,
        s_ed_risk: Risk::from_s_ed_mpa(s_ed),
        r,
        r_risk: Risk::from_r(r),
        r_by_year,
        measured_s: t_m_s,
        daily_exposure_s: t_d_s,
        conventions: Conventions::default(),
    })
}
