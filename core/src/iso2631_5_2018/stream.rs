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
///
/// Picks the widest vector unit the CPU has for the six modes. Both paths perform the same IEEE operations
/// in the same order (no FMA contraction), so their results are bit-identical.
pub(super) fn spinal_pass(z_ms2: &[f32], filter: SpinalFilter) -> SpinalPass {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: AVX2 support was detected on this CPU just above.
        return unsafe { spinal_pass_avx2(z_ms2, filter) };
    }
    spinal_pass_portable(z_ms2, filter)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn spinal_pass_avx2(z_ms2: &[f32], filter: SpinalFilter) -> SpinalPass {
    spinal_pass_portable(z_ms2, filter)
}

#[inline(always)]
fn spinal_pass_portable(z_ms2: &[f32], mut filter: SpinalFilter) -> SpinalPass {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::iso2631_5_2018::Constants2018;
    use crate::recording::SampleRate;

    #[test]
    fn vector_and_portable_paths_agree_bit_for_bit() {
        let z: Vec<f32> = (0..20_000)
            .map(|i| {
                let t = f64::from(i) / 500.0;
                ((2.0 * std::f64::consts::PI * 3.7 * t).sin() * 4.0
                    + (t * 1.3).cos() * (t * 17.0).sin()) as f32
            })
            .collect();
        let filter = SpinalFilter::new(SampleRate::new(500.0).unwrap(), &Constants2018::default());
        let portable = spinal_pass_portable(&z, filter.clone());
        let chosen = spinal_pass(&z, filter);
        assert!(portable.peaks.count() > 100);
        assert_eq!(chosen.peaks, portable.peaks);
        assert_eq!(chosen.max_abs_seat_z_ms2, portable.max_abs_seat_z_ms2);
    }
}
