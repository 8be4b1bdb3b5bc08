//! ISO 2631-5:2018 (second edition): the vertical multiple-shock method — clause 5's seat-to-spine
//! response, the dose D_z and D_zd, and Annex C's stress S_d, R and Weibull injury probability.
//!
//! Chain: conditioned (DC-removed) seat z signal at the record's rate (≥ 160 Hz) → [`filter`] (clause 5.2
//! H as an impulse-invariant modal filter) → positive half-cycle peaks → [`dose`] D_z, D_zd → [`risk`]
//! S_d, S_stat, R by year, P → [`report`]. [`evaluate`] runs it in one streaming pass.
//!
//! Every number is data ([`Constants2018`], with its provenance) and nothing here reads a constant of the
//! 2004 edition: from `iso2631_5` only the generic [`PeakDetector`](crate::iso2631_5::PeakDetector) and
//! [`SixthPowerNorm`](crate::iso2631_5::SixthPowerNorm) are reused, which hold none.
//!
//! [`filter`]: crate::iso2631_5_2018::filter
//! [`dose`]: crate::iso2631_5_2018::dose
//! [`risk`]: crate::iso2631_5_2018::risk
//! [`report`]: crate::iso2631_5_2018::report
//! [`evaluate`]: crate::iso2631_5_2018::evaluate
//! [`Constants2018`]: crate::iso2631_5_2018::Constants2018

pub mod constants;
pub mod dose;
mod error;
pub mod filter;
pub mod regime;
pub mod report;
pub mod risk;
mod stream;
pub mod transfer;

pub use constants::{
    Constants2018, Constants2018Values, ConstantsError, DEFAULT_SOURCE, QuadraticTerm,
    RiskClassConstants, SubjectConstants, TransferFunctionConstants,
};
pub use dose::{ExposureCondition, combine_daily_doses, daily_dose_ms2, dose_ms2};
pub use error::Iso2631_5_2018Error;
pub use filter::SpinalFilter;
pub use regime::{LESS_SEVERE_NOTE, REGIME_RULE, Regime};
pub use report::{Conventions2018, Edition2018, Iso2631_5_2018Report};
pub use risk::{
    LifetimeRisk, R_RISK_RULE, Risk2018, YearDose, YearR2018, daily_stress_mpa, dose_term_mpa,
    injury_probability, lifetime_risk, lifetime_risk_from_years, r_at_probability,
    static_stress_mpa, ultimate_strength_mpa,
};
pub use transfer::closed_form_response;

use crate::exposure::Exposure;
use crate::recording::SampleRate;
use crate::sex::Sex;

/// Lowest record rate accepted, Hz: the standard's range reaches 80 Hz (its Nyquist frequency), and the
/// filter's departure from the closed form is bounded from here up (≤ 5.7·10⁻³ over 0.1–80 Hz at 160 Hz).
/// The assessment resamples slower records to 160 Hz or reports the section as `null`.
pub const MIN_RATE_HZ: f64 = 160.0;

/// Relative tolerance on [`MIN_RATE_HZ`] (a rate computed as N/T may miss 160 Hz by an ulp).
const RATE_TOLERANCE: f64 = 1e-9;

/// The peak rule, stated in the report's `conventions.peak_rule`.
pub const PEAK_RULE: &str = "ISO 2631-5:2018 clause 5.3: one peak per positive half cycle of A_z: a maximal run \
of samples > 0 (an exact 0 or a negative sample ends it), peak = its largest sample; the first and last runs \
count even when cut by the record";

const TRANSFER_FUNCTION: &str = "clause 5.2 H(jω) (zero 34 rad/s ζ 0.35; poles 31/0.21, 230/0.88, 260/0.80, \
320/0.40, 380/0.75, 420/0.65 unless the constants say otherwise) realised at the record's rate by impulse \
invariance: H's six pole pairs and partial-fraction residues, λ_k = e^{p_k T}, each mode run as a real \
second-order recursion in f64, gain at 0 Hz normalised to 1; no frequency warping or hold droop, the departure \
from the closed form is H's aliasing above Nyquist: |H_d − H| ≤ 5.7e-3 over 0.1–80 Hz at 160 Hz (≤ 3e-4 to \
50 Hz), ≤ 1.3e-4 at 200 Hz, ≤ 2e-7 from 320 Hz, coefficient round-off only from 1 kHz (≤ 4e-9 at 100 kHz)";

const INITIAL_STATE: &str = "the filter starts at rest; A_z is taken at the record's samples only (the response \
ringing after the last sample is not counted, the record is not treated as periodic)";

const DOSE_SCALING: &str =
    "t_m = N / f_s of the record; D_zd = D_z (t_d/t_m)^(1/6) with t_d the exposure's daily time";

/// ISO 2631-5:2018 for one exposure condition: clause 4 regime, clause 5 response, peaks, D_z and D_zd,
/// Annex C S_d, S_stat, R by year and P, for the reference subject of `sex`.
///
/// `z_ms2` is the conditioned seat z signal at `rate`, with its DC/gravity already removed: H has unity gain
/// at 0 Hz, so an offset left in passes into A_z and corrupts the peaks (the caller's conditioning does the
/// removal and states it in `conventions.gravity_removal`). t_m = N/f_s and t_d is the exposure's daily time.
/// `seat_contact_lost` is the spine model's contact-lost flag (clause 4: severe regime).
///
/// Refuses rates below [`MIN_RATE_HZ`], an empty or non-finite signal, and a working life whose S_u,i falls
/// to S_stat.
pub fn evaluate(
    z_ms2: &[f32],
    rate: SampleRate,
    exposure: &Exposure,
    sex: Sex,
    seat_contact_lost: bool,
    constants: &Constants2018,
) -> Result<Iso2631_5_2018Report, Iso2631_5_2018Error> {
    let rate_hz = rate.hz();
    if rate_hz < MIN_RATE_HZ * (1.0 - RATE_TOLERANCE) {
        return Err(Iso2631_5_2018Error::RateTooLow {
            rate_hz,
            min_rate_hz: MIN_RATE_HZ,
        });
    }
    if z_ms2.is_empty() {
        return Err(Iso2631_5_2018Error::Empty);
    }
    let pass = stream::spinal_pass(z_ms2, SpinalFilter::new(rate, constants));
    if !pass.finite {
        let index = z_ms2.iter().position(|v| !v.is_finite()).unwrap_or(0);
        return Err(Iso2631_5_2018Error::NonFinite { index });
    }
    let t_m_s = z_ms2.len() as f64 / rate_hz;
    let t_d_s = exposure.daily_exposure_s();
    let d_z_ms2 = dose::dose_from_norm_ms2(pass.peaks.value(), constants);
    let d_zd_ms2 = daily_dose_ms2(d_z_ms2, t_d_s, t_m_s);
    let s_d_mpa = daily_stress_mpa(d_zd_ms2, sex, constants);
    let LifetimeRisk {
        r,
        p_injury,
        r_by_year,
    } = lifetime_risk(s_d_mpa, exposure, sex, constants)?;
    let regime = Regime::classify(seat_contact_lost, pass.max_abs_seat_z_ms2, constants);
    let offset = constants.values().first_year_age_offset_years;
    Ok(Iso2631_5_2018Report {
        edition: Edition2018::Iso2631_5_2018,
        regime,
        regime_note: regime.note().map(str::to_owned),
        sex,
        peaks: pass.peaks.count(),
        d_z_ms2,
        d_zd_ms2,
        s_d_mpa,
        s_stat_mpa: static_stress_mpa(sex, constants),
        r,
        r_risk: Risk2018::from_p_injury(p_injury, constants),
        p_injury,
        r_by_year,
        conventions: Conventions2018 {
            peak_rule: PEAK_RULE.to_owned(),
            sampling_rate_hz: rate_hz,
            transfer_function: TRANSFER_FUNCTION.to_owned(),
            initial_state: INITIAL_STATE.to_owned(),
            dose_scaling: DOSE_SCALING.to_owned(),
            measured_s: t_m_s,
            daily_exposure_s: t_d_s,
            year_ages: format!(
                "year k = 1..n is taken at age b + {offset} + (k − 1): S_u = 6.75 − S_age · that age \
                 (first_year_age_offset_years = {offset}; 0 sums i = 0..n−1 as the reference's worked example, \
                 1 sums i = 1..n as its formula is printed)"
            ),
            regime_rule: REGIME_RULE.to_owned(),
            max_abs_seat_z_ms2: pass.max_abs_seat_z_ms2,
            seat_contact_lost,
            r_risk_rule: R_RISK_RULE.to_owned(),
            gravity_removal: None,
            resampler: None,
        },
        constants_source: constants.source().to_owned(),
    })
}
