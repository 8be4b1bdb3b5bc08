//! The streaming pass of `evaluate`: each seat z sample goes through the spinal filter and the peak rule
//! into (Σ A_z,i⁶)^(1/6) at once, so no response buffer is allocated and the record is read once.

use super::filter::SpinalFilter;
use crate::iso2631_5::{PeakDetector, Polarity, SixthPowerNorm};

/// What one pass over the seat z signal yields.
pub(super) struct SpinalPass {
    /// (Σ A_z,i⁶)^(1/6) over the positive peaks, and their count.
    pub peaks: SixthPowerNorm,
    /// max |a_z| of the input, m/s².
    pub max_abs_seat_z_ms2: f64,
    /// Whether every input sample was finite (else the state is poisoned).
    pub finite: bool,
}

/// Filters `z_ms2` through `filter` (at rest) and collects the positive half-cycle peaks of A_z.
pub(super) fn spinal_pass(z_ms2: &[f32], mut filter: SpinalFilter) -> SpinalPass {
    let mut detector = PeakDetector::new(Polarity::PositiveOnly);
    let mut peaks = SixthPowerNorm::new();
    let mut max_abs = 0.0f32;
    for &a in z_ms2 {
        max_abs = max_abs.max(a.abs());
        if let Some(peak) = detector.push(filter.step(f64::from(a))) {
            peaks.push(peak);
        }
    }
    if let Some(peak) = detector.finish() {
        peaks.push(peak);
    }
    SpinalPass {
        peaks,
        max_abs_seat_z_ms2: f64::from(max_abs),
        finite: filter.is_finite(),
    }
}
