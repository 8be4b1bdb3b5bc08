//! ISO 2631-5:2018 clause 5.3: the acceleration dose D_z from the spinal response's peaks, the daily dose
//! D_zd, and several exposure conditions in one day.

use super::Iso2631_5_2018Error;
use super::constants::Constants2018;
use crate::iso2631_5::SixthPowerNorm;

/// ISO 2631-5:2018 clause 5.3, Formula 3: D_z = 1.07 (Σ_i A_z,i⁶)^(1/6), m/s², from the positive peaks
/// A_z,i (m/s²) of the spinal response; 0 without peaks. (Σ v⁶)^(1/6) is the generic [`SixthPowerNorm`],
/// which carries no constant of either edition.
pub fn dose_ms2(peaks_ms2: &[f64], constants: &Constants2018) -> f64 {
    let mut norm = SixthPowerNorm::new();
    peaks_ms2.iter().for_each(|&a| norm.push(a));
    dose_from_norm_ms2(norm.value(), constants)
}

/// 1.07 times an already summed (Σ A⁶)^(1/6).
pub(super) fn dose_from_norm_ms2(norm_ms2: f64, constants: &Constants2018) -> f64 {
    constants.values().dose_factor * norm_ms2
}

/// ISO 2631-5:2018 clause 5.3, Formula 4: D_zd = D_z (t_d / t_m)^(1/6), m/s².
///
/// t_m_s > 0 and t_d_s ≥ 0 (as the record's N/f_s and `Exposure::daily_exposure_s` are); other durations
/// give NaN or infinity. Use [`ExposureCondition::new`] to have them checked.
pub fn daily_dose_ms2(d_z_ms2: f64, t_d_s: f64, t_m_s: f64) -> f64 {
    d_z_ms2 * (t_d_s / t_m_s).powf(1.0 / 6.0)
}

/// One exposure condition j of a working day: its dose D_zj measured over t_mj, and t_dj spent in it daily.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExposureCondition {
    d_z_ms2: f64,
    daily_exposure_s: f64,
    measured_s: f64,
}

impl ExposureCondition {
    /// D_zj ≥ 0, t_dj ≥ 0 and t_mj > 0, all finite.
    pub fn new(
        d_z_ms2: f64,
        daily_exposure_s: f64,
        measured_s: f64,
    ) -> Result<Self, Iso2631_5_2018Error> {
        let bad =
            |field, value, rule| Err(Iso2631_5_2018Error::InvalidInput { field, value, rule });
        if !(d_z_ms2.is_finite() && d_z_ms2 >= 0.0) {
            return bad("d_z_ms2", d_z_ms2, "a finite dose ≥ 0 m/s^2");
        }
        if !(daily_exposure_s.is_finite() && daily_exposure_s >= 0.0) {
            return bad("daily_exposure_s", daily_exposure_s, "a finite time ≥ 0 s");
        }
        if !(measured_s.is_finite() && measured_s > 0.0) {
            return bad("measured_s", measured_s, "a finite time > 0 s");
        }
        Ok(Self {
            d_z_ms2,
            daily_exposure_s,
            measured_s,
        })
    }

    pub fn d_z_ms2(&self) -> f64 {
        self.d_z_ms2
    }

    pub fn daily_exposure_s(&self) -> f64 {
        self.daily_exposure_s
    }

    pub fn measured_s(&self) -> f64 {
        self.measured_s
    }

    /// This condition's D_zj (t_dj / t_mj)^(1/6), m/s².
    pub fn daily_dose_ms2(&self) -> f64 {
        daily_dose_ms2(self.d_z_ms2, self.daily_exposure_s, self.measured_s)
    }
}

/// ISO 2631-5:2018 clause 5.3, Formula 5 (several daily conditions j):
/// D_zd = [Σ_j D_zj⁶ t_dj / t_mj]^(1/6), m/s²; 0 for no condition.
pub fn combine_daily_doses(conditions: &[ExposureCondition]) -> f64 {
    let mut norm = SixthPowerNorm::new();
    conditions
        .iter()
        .for_each(|c| norm.push(c.daily_dose_ms2()));
    norm.value()
}
