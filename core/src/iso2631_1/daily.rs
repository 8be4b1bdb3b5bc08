//! Daily exposure: A(8), daily VDV, several activities a day, HSE exposure points, time to a value.
//!
//! Seated, health (ISO 2631-1:1997 7.2.3): x and y Wd with k = 1.4, z Wk with k = 1.0. The daily value is the
//! highest axis (Directive 2002/44/EC Annex A.1), never the vector sum.

use super::Iso2631_1Error;
use crate::axes::{Axis, Xyz};
use serde::{Deserialize, Serialize};

/// The reference duration of A(8): 8 h in seconds.
pub const EIGHT_HOURS_S: f64 = 8.0 * 3600.0;
/// ISO 2631-1 7.2.3 multiplying factors k for seated health assessment (x, y, z).
pub const SEATED_HEALTH_K: Xyz<f64> = Xyz {
    x: 1.4,
    y: 1.4,
    z: 1.0,
};
/// HSE exposure points: the action value 0.5 m/s² is 100 points.
pub const HSE_POINTS_AT_ACTION: f64 = 100.0;
const HSE_ACTION_A8_MS2: f64 = 0.5;

/// Directive 2002/44/EC Annex A.1: A_j(8) = k_j a_wj √(T_exp / 8 h), T_exp the daily exposure time.
pub fn a8_ms2(k: f64, a_w_ms2: f64, exposure_s: f64) -> f64 {
    k * a_w_ms2 * (exposure_s / EIGHT_HOURS_S).sqrt()
}

/// VDV_exp,j = k_j VDV_j (T_exp / T_meas)^¼ (ISO 2631-1 Annex B.3.2; BS 6841 estimated VDV scaling).
pub fn vdv_exposure_ms175(k: f64, vdv_ms175: f64, exposure_s: f64, measured_s: f64) -> f64 {
    k * vdv_ms175 * (exposure_s / measured_s).powf(0.25)
}

/// HSE exposure points = 100 (A(8) / 0.5 m/s²)²: action value 100 points, limit value 1.15 m/s² 529 points.
pub fn hse_points(a8_ms2: f64) -> f64 {
    HSE_POINTS_AT_ACTION * (a8_ms2 / HSE_ACTION_A8_MS2).powi(2)
}

/// Daily exposure time in hours at which A(8) reaches `value_ms2`: 8 h (V / (k a_w))². None if k a_w = 0.
pub fn time_to_reach_a8_h(value_ms2: f64, k: f64, a_w_ms2: f64) -> Option<f64> {
    let kaw = k * a_w_ms2;
    (kaw > 0.0).then(|| 8.0 * (value_ms2 / kaw).powi(2))
}

/// Daily exposure time in hours at which the daily VDV reaches `value_ms175`: T_meas (V / (k VDV))⁴.
pub fn time_to_reach_vdv_h(
    value_ms175: f64,
    k: f64,
    vdv_ms175: f64,
    measured_s: f64,
) -> Option<f64> {
    let kv = k * vdv_ms175;
    (kv > 0.0).then(|| measured_s * (value_ms175 / kv).powi(4) / 3600.0)
}

/// The highest axis of a triple; ties go to z, then x, then y (z is the usual dominant seat axis).
pub fn highest_axis(values: &Xyz<f64>) -> (Axis, f64) {
    let mut best = (Axis::Z, values.z);
    for axis in [Axis::X, Axis::Y] {
        let v = *values.get(axis);
        if v > best.1 {
            best = (axis, v);
        }
    }
    best
}

/// One activity of the working day: what was measured (weighted, without k) and for how long it lasts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Activity {
    a_w_ms2: Xyz<f64>,
    vdv_ms175: Xyz<f64>,
    exposure_s: f64,
    measured_s: f64,
}

impl Activity {
    /// a_w and VDV finite and ≥ 0 on each axis, exposure_s finite and ≥ 0, measured_s finite and > 0.
    pub fn new(
        a_w_ms2: Xyz<f64>,
        vdv_ms175: Xyz<f64>,
        exposure_s: f64,
        measured_s: f64,
    ) -> Result<Self, Iso2631_1Error> {
        let bad = |field: &'static str, message: String| Iso2631_1Error::InvalidActivity {
            field,
            message,
        };
        for (name, triple) in [("a_w_ms2", &a_w_ms2), ("vdv_ms175", &vdv_ms175)] {
            for (axis, &v) in triple.iter() {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(bad(
                        name,
                        format!("axis {axis} must be finite and ≥ 0, got {v}"),
                    ));
                }
            }
        }
        if !(exposure_s.is_finite() && exposure_s >= 0.0) {
            return Err(bad(
                "exposure_s",
                format!("must be finite and ≥ 0, got {exposure_s}"),
            ));
        }
        if !(measured_s.is_finite() && measured_s > 0.0) {
            return Err(bad(
                "measured_s",
                format!("must be finite and > 0, got {measured_s}"),
            ));
        }
        Ok(Self {
            a_w_ms2,
            vdv_ms175,
            exposure_s,
            measured_s,
        })
    }

    pub fn a_w_ms2(&self) -> Xyz<f64> {
        self.a_w_ms2
    }

    pub fn vdv_ms175(&self) -> Xyz<f64> {
        self.vdv_ms175
    }

    pub fn exposure_s(&self) -> f64 {
        self.exposure_s
    }

    pub fn measured_s(&self) -> f64 {
        self.measured_s
    }
}

/// A working day's exposure per axis (k included) and the governing axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DailyExposure {
    /// A_j(8) per axis, k included.
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub a8_axes_ms2: Xyz<f64>,
    /// Daily A(8): the highest axis.
    pub a8_ms2: f64,
    #[cfg_attr(feature = "openapi", schema(value_type = String))]
    pub a8_axis: Axis,
    /// Daily VDV_j per axis, k included.
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub vdv_axes_ms175: Xyz<f64>,
    /// Daily VDV: the highest axis.
    pub vdv_daily_ms175: f64,
    #[cfg_attr(feature = "openapi", schema(value_type = String))]
    pub vdv_axis: Axis,
}

/// Several activities in a day (Directive 2002/44/EC Annex A.1; HSE L141 Appendix):
/// per axis A_j(8) = k_j √(Σ_i a_wj,i² T_i / 8 h) and VDV_j = (Σ_i VDV_exp,j,i⁴)^¼ with
/// VDV_exp,j,i = k_j VDV_j,i (T_i / T_meas,i)^¼; then the daily value is the highest axis.
/// Combining each activity's dominant axis instead overestimates the exposure.
pub fn combine_activities(activities: &[Activity]) -> DailyExposure {
    let a8_axes_ms2 = Xyz::from_fn(|axis| {
        let k = *SEATED_HEALTH_K.get(axis);
        let energy: f64 = activities
            .iter()
            .map(|a| a.a_w_ms2.get(axis).powi(2) * a.exposure_s)
            .sum();
        k * (energy / EIGHT_HOURS_S).sqrt()
    });
    let vdv_axes_ms175 = Xyz::from_fn(|axis| {
        let k = *SEATED_HEALTH_K.get(axis);
        let sum4: f64 = activities
            .iter()
            .map(|a| {
                vdv_exposure_ms175(k, *a.vdv_ms175.get(axis), a.exposure_s, a.measured_s).powi(4)
            })
            .sum();
        sum4.powf(0.25)
    });
    let (a8_axis, a8_ms2) = highest_axis(&a8_axes_ms2);
    let (vdv_axis, vdv_daily_ms175) = highest_axis(&vdv_axes_ms175);
    DailyExposure {
        a8_axes_ms2,
        a8_ms2,
        a8_axis,
        vdv_axes_ms175,
        vdv_daily_ms175,
        vdv_axis,
    }
}
