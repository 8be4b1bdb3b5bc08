//! Acceleration dose D_k, daily dose D_kd, several exposure conditions in one day, and S_ed.

use super::Iso2631_5Error;
use crate::axes::Xyz;

/// m_k, MPa per m/s²: ISO 2631-5:2004 eq. (3) constants relating the daily dose to compressive stress.
pub const M_MPA_PER_MS2: Xyz<f64> = Xyz {
    x: 0.015,
    y: 0.035,
    z: 0.032,
};

/// Streaming sixth-power norm (Σ v_i⁶)^(1/6) of non-negative values.
///
/// Kept as scale · (Σ (v_i/scale)⁶)^(1/6) with scale = max v_i, so that it neither overflows nor underflows
/// where the plain sum would (a 300 m/s² shock to the sixth is already 7·10¹⁴).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SixthPowerNorm {
    scale: f64,
    sum: f64,
    count: u64,
}

impl SixthPowerNorm {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds |v|; NaN is ignored (it cannot arise from a valid recording).
    #[inline]
    pub fn push(&mut self, v: f64) {
        let v = v.abs();
        self.count += 1;
        if v > self.scale {
            self.sum = self.sum * (self.scale / v).powi(6) + 1.0;
            self.scale = v;
        } else if v > 0.0 {
            self.sum += (v / self.scale).powi(6);
        }
    }

    /// How many values were pushed (for peaks: the peak count).
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The largest value pushed (0 when none).
    pub fn max(&self) -> f64 {
        self.scale
    }

    /// (Σ v_i⁶)^(1/6); 0 for an empty set.
    pub fn value(&self) -> f64 {
        if self.scale > 0.0 {
            self.scale * self.sum.powf(1.0 / 6.0)
        } else {
            0.0
        }
    }
}

fn sixth_power_norm(values: impl IntoIterator<Item = f64>) -> f64 {
    let mut norm = SixthPowerNorm::new();
    values.into_iter().for_each(|v| norm.push(v));
    norm.value()
}

/// ISO 2631-5:2004 eq. (1): D_k = [Σ_i A_ik⁶]^(1/6), m/s²; 0 for no peaks.
pub fn dose_ms2(peaks: &[f64]) -> f64 {
    sixth_power_norm(peaks.iter().copied())
}

/// ISO 2631-5:2004 eq. (2): D_kd = D_k (t_d / t_m)^(1/6), m/s².
///
/// t_m_s > 0 and t_d_s ≥ 0 (as `Recording::duration_s` and `Exposure::daily_exposure_s` guarantee); other
/// durations give NaN or infinity. Use [`ExposureCondition::new`] to have them checked.
pub fn daily_dose_ms2(d_k: f64, t_d_s: f64, t_m_s: f64) -> f64 {
    d_k * (t_d_s / t_m_s).powf(1.0 / 6.0)
}

/// One exposure condition of a working day: its measured dose D_kj over t_mj, and t_dj spent in it daily.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExposureCondition {
    dose_ms2: f64,
    daily_exposure_s: f64,
    measured_s: f64,
}

impl ExposureCondition {
    /// D_kj ≥ 0, t_dj ≥ 0 and t_mj > 0, all finite.
    pub fn new(
        dose_ms2: f64,
        daily_exposure_s: f64,
        measured_s: f64,
    ) -> Result<Self, Iso2631_5Error> {
        let bad = |field: &'static str, value: f64, rule: &'static str| {
            Err(Iso2631_5Error::InvalidCondition { field, value, rule })
        };
        if !(dose_ms2.is_finite() && dose_ms2 >= 0.0) {
            return bad("dose_ms2", dose_ms2, "a finite dose ≥ 0 m/s^2");
        }
        if !(daily_exposure_s.is_finite() && daily_exposure_s >= 0.0) {
            return bad("daily_exposure_s", daily_exposure_s, "a finite time ≥ 0 s");
        }
        if !(measured_s.is_finite() && measured_s > 0.0) {
            return bad("measured_s", measured_s, "a finite time > 0 s");
        }
        Ok(Self {
            dose_ms2,
            daily_exposure_s,
            measured_s,
        })
    }

    pub fn dose_ms2(&self) -> f64 {
        self.dose_ms2
    }

    pub fn daily_exposure_s(&self) -> f64 {
        self.daily_exposure_s
    }

    pub fn measured_s(&self) -> f64 {
        self.measured_s
    }

    /// This condition's contribution D_kj (t_dj / t_mj)^(1/6).
    pub fn daily_dose_ms2(&self) -> f64 {
        daily_dose_ms2(self.dose_ms2, self.daily_exposure_s, self.measured_s)
    }
}

/// ISO 2631-5:2004, several exposure conditions in one day: D_kd = [Σ_j D_kj⁶ t_dj / t_mj]^(1/6), m/s².
pub fn combine_daily_doses(conditions: &[ExposureCondition]) -> f64 {
    sixth_power_norm(conditions.iter().map(ExposureCondition::daily_dose_ms2))
}

/// ISO 2631-5:2004 eq. (3): S_ed = [Σ_{k=x,y,z} (m_k D_kd)⁶]^(1/6), MPa, from the daily doses D_kd (m/s²).
pub fn s_ed_mpa(daily_doses: Xyz<f64>) -> f64 {
    let m = M_MPA_PER_MS2;
    sixth_power_norm([
        m.x * daily_doses.x,
        m.y * daily_doses.y,
        m.z * daily_doses.z,
    ])
}
