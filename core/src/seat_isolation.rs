//! ISO 10326-1 SEAT value of a seat from simultaneous floor and seat z accelerations, with the measured
//! floor-to-seat transmissibility and its resonance (report section `seat_isolation`).
//!
//! - SEAT (ISO 10326-1:2016 §3 / eq. (1), ISO 2631-1 weighting Wk for z):
//!   `seat_value_percent` = 100 · a_w,seat / a_w,floor, and `seat_value_vdv_percent` = 100 · VDV_seat /
//!   VDV_floor. Both channels are weighted with [`crate::iso2631_1::design`] at the recording's own rate
//!   and measured with [`crate::iso2631_1::MetricsAccumulator`] (the same realisation and metrics as the
//!   `iso2631_1` section); each channel's mean is removed first, as `iso2631_1::evaluate` expects of a
//!   conditioned signal. The rate must be at least [`crate::iso2631_1::MIN_SAMPLE_RATE_HZ`], as there.
//! - Transmissibility: |H1| floor → seat from [`crate::spectral::h1_estimate`] on the bins within
//!   0.5–20 Hz ([`spectral::BAND_HZ`]), thinned to at most [`spectral::MAX_POINTS`] points by
//!   [`spectral::band_indices`] (every m-th bin), each with its coherence γ².
//! - Resonance: among the in-band bins (all of them, before thinning) whose coherence is at least
//!   [`RESONANCE_MIN_COHERENCE`], the one of largest |H1|; refined by the vertex of the parabola through
//!   that bin and its two neighbours (equal spacing Δf: f = f_0 + Δf·½(m₋ − m₊)/(m₋ − 2m₀ + m₊), the
//!   shift clamped to ±Δf/2). None when no bin is coherent enough, or when the largest coherent modulus
//!   lies on the first or last in-band bin (a curve falling or rising across the whole band has no
//!   resonance in it), or when it stands less than [`RESONANCE_MIN_PROMINENCE`] times above the median
//!   coherent modulus (a flat curve, such as a rigid seat's, has no resonance either: its largest bin is
//!   where the estimate's noise happens to peak).

use crate::iso2631_1::WeightedMetrics;
use crate::iso2631_1::{MIN_SAMPLE_RATE_HZ, MetricsAccumulator, Weighting, design};
use crate::recording::SampleRate;
use crate::spectral::{self, TransferEstimate};
use serde::{Deserialize, Serialize};

/// Least coherence γ² of a bin that may carry the resonance.
pub const RESONANCE_MIN_COHERENCE: f64 = 0.8;

/// How far the resonance's modulus must stand above the median coherent in-band modulus (a suspension
/// seat's peak is several times its median; a flat curve's largest bin is within a few per cent of it).
pub const RESONANCE_MIN_PROMINENCE: f64 = 1.2;

/// One point of a measured transmissibility curve.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct TransmissibilityPoint {
    pub f_hz: f64,
    /// |H1|, output over input acceleration.
    pub modulus: f64,
    /// Ordinary coherence γ², 0–1.
    pub coherence: f64,
}

/// The report's `seat_isolation` section.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SeatIsolationReport {
    /// ISO 10326-1 SEAT: 100 · a_w,seat / a_w,floor (Wk), %.
    pub seat_value_percent: f64,
    /// 100 · VDV_seat / VDV_floor (Wk), %.
    pub seat_value_vdv_percent: f64,
    /// |H1| floor → seat, 0.5–20 Hz.
    pub transmissibility: Vec<TransmissibilityPoint>,
    /// Frequency of the largest coherent (γ² ≥ 0.8) |H1| in 0.5–20 Hz, Hz; None if there is none.
    pub resonance_hz: Option<f64>,
}

/// Why a SEAT value cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SeatIsolationError {
    #[error(
        "sample rate {fs_hz} Hz is below {MIN_SAMPLE_RATE_HZ} Hz: the ISO 2631-1 Wk weighting of the SEAT \
         value cannot be realised"
    )]
    SampleRateTooLow { fs_hz: f64 },
    #[error("seat_z has {seat} samples but floor_z has {floor}: the channels must be simultaneous")]
    LengthMismatch { seat: usize, floor: usize },
    #[error(
        "the record of {samples} samples is too short for a transmissibility estimate: at least {needed} \
         samples are needed"
    )]
    TooShort { samples: usize, needed: usize },
    #[error("{channel} sample {index} is not a finite number")]
    NonFinite { channel: &'static str, index: usize },
    #[error(
        "the floor's weighted acceleration a_w is zero (at most {FLOOR_ZERO_MS2} m/s^2): the SEAT value (seat \
         over floor) is undefined"
    )]
    FloorZero,
}

/// A floor a_w at or below this is zero (rounding of a constant signal's mean removal; accelerometer
/// noise floors are ~10⁻⁴ m/s²), m/s².
pub const FLOOR_ZERO_MS2: f64 = 1e-9;

/// The fewest samples [`spectral::h1_estimate`] accepts at any rate.
pub const MIN_SAMPLES: usize =
    spectral::MIN_SEGMENT_LEN * (spectral::MIN_AVERAGES_SHORTEST + 1) / 2;

/// Wk-weighted clause 6 metrics of `signal` after removing its mean, streamed in blocks (an 8-hour 1 kHz
/// channel is never held weighted in f64).
pub(crate) fn wk_metrics(signal: &[f32], fs: SampleRate) -> WeightedMetrics {
    let n = signal.len().max(1) as f64;
    let mean = signal.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
    let mut filter = design(Weighting::Wk, fs).filter();
    let mut metrics = MetricsAccumulator::new(fs);
    let mut block = Vec::with_capacity(WEIGHTING_BLOCK);
    for chunk in signal.chunks(WEIGHTING_BLOCK) {
        block.clear();
        block.extend(chunk.iter().map(|&v| filter.step(f64::from(v) - mean)));
        metrics.push_block(&block);
    }
    metrics.finish()
}

/// Samples weighted per block of [`wk_metrics`].
const WEIGHTING_BLOCK: usize = 4096;

/// Index of the first non-finite sample, if any.
pub(crate) fn first_non_finite(signal: &[f32]) -> Option<usize> {
    signal.iter().position(|v| !v.is_finite())
}

/// |H1| and γ² at the in-band bins of `e`, thinned (see the module documentation).
pub fn band_points(e: &TransferEstimate) -> Vec<TransmissibilityPoint> {
    let (lo, hi) = spectral::BAND_HZ;
    spectral::band_indices(&e.f_hz, lo, hi, spectral::MAX_POINTS)
        .into_iter()
        .map(|k| TransmissibilityPoint {
            f_hz: e.f_hz[k],
            modulus: e.h1[k].norm(),
            coherence: e.coherence[k],
        })
        .collect()
}

/// The resonance of `e` by the rule in the module documentation.
pub fn resonance_hz(e: &TransferEstimate, min_coherence: f64) -> Option<f64> {
    let (lo, hi) = spectral::BAND_HZ;
    let band = spectral::band_indices(&e.f_hz, lo, hi, usize::MAX);
    let (&first, &last) = (band.first()?, band.last()?);
    let k = band
        .iter()
        .copied()
        .filter(|&k| e.coherence[k] >= min_coherence)
        .max_by(|&a, &b| e.h1[a].norm().total_cmp(&e.h1[b].norm()))?;
    if k == first || k == last {
        return None;
    }
    let mut coherent: Vec<f64> = band
        .iter()
        .filter(|&&j| e.coherence[j] >= min_coherence)
        .map(|&j| e.h1[j].norm())
        .collect();
    coherent.sort_by(f64::total_cmp);
    let median = coherent.get(coherent.len() / 2).copied().unwrap_or(0.0);
    if e.h1[k].norm() < RESONANCE_MIN_PROMINENCE * median {
        return None;
    }
    let (m_lo, m0, m_hi) = (e.h1[k - 1].norm(), e.h1[k].norm(), e.h1[k + 1].norm());
    let df = e.f_hz[k + 1] - e.f_hz[k];
    let curvature = m_lo - 2.0 * m0 + m_hi;
    let shift = if curvature < 0.0 {
        (0.5 * (m_lo - m_hi) / curvature).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    Some(e.f_hz[k] + shift * df)
}

/// The SEAT values, transmissibility and resonance of a seat (see the module documentation).
pub fn seat_isolation(
    fs: SampleRate,
    seat_z_ms2: &[f32],
    floor_z_ms2: &[f32],
) -> Result<SeatIsolationReport, SeatIsolationError> {
    let fs_hz = fs.hz();
    if fs_hz < MIN_SAMPLE_RATE_HZ {
        return Err(SeatIsolationError::SampleRateTooLow { fs_hz });
    }
    if seat_z_ms2.len() != floor_z_ms2.len() {
        return Err(SeatIsolationError::LengthMismatch {
            seat: seat_z_ms2.len(),
            floor: floor_z_ms2.len(),
        });
    }
    for (channel, s) in [("seat_z", seat_z_ms2), ("floor_z", floor_z_ms2)] {
        if let Some(index) = first_non_finite(s) {
            return Err(SeatIsolationError::NonFinite { channel, index });
        }
    }
    let too_short = SeatIsolationError::TooShort {
        samples: seat_z_ms2.len(),
        needed: MIN_SAMPLES,
    };
    let estimate = spectral::h1_estimate(floor_z_ms2, seat_z_ms2, fs).ok_or(too_short)?;
    let floor = wk_metrics(floor_z_ms2, fs);
    if floor.a_w_ms2 <= FLOOR_ZERO_MS2 {
        return Err(SeatIsolationError::FloorZero);
    }
    let seat = wk_metrics(seat_z_ms2, fs);
    Ok(SeatIsolationReport {
        seat_value_percent: 100.0 * seat.a_w_ms2 / floor.a_w_ms2,
        seat_value_vdv_percent: 100.0 * seat.vdv_ms175 / floor.vdv_ms175,
        transmissibility: band_points(&estimate),
        resonance_hz: resonance_hz(&estimate, RESONANCE_MIN_COHERENCE),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::suspension::Suspension;
    use crate::test_signals::{Rng, white};

    fn rate(hz: f64) -> SampleRate {
        SampleRate::new(hz).unwrap()
    }

    /// 100 · √(∫|T|²|W|² df / ∫|W|² df) over 0–f_s/2: the SEAT of a seat on a white floor, from the
    /// closed-form suspension and the digital Wk's frequency response (trapezoid, 0.005 Hz steps).
    fn seat_white_floor_integral(s: &Suspension, fs_hz: f64) -> f64 {
        let sos = design(Weighting::Wk, rate(fs_hz));
        let n = (fs_hz / 2.0 / 0.005) as usize;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..=n {
            let f = i as f64 * 0.005;
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            let w2 = sos.response(f, fs_hz).norm_sqr();
            num += w * w2 * s.transmissibility(f).norm_sqr();
            den += w * w2;
        }
        100.0 * (num / den).sqrt()
    }

    fn suspended(seed: u64, seconds: f64) -> (SampleRate, Suspension, Vec<f32>, Vec<f32>) {
        let fs = rate(200.0);
        let s = Suspension::new(2.0, 0.3).unwrap();
        let floor = white(&mut Rng::new(seed), (seconds * fs.hz()) as usize, 1.0);
        let seat = s.seat_acceleration_ms2(fs, &floor);
        (fs, s, floor, seat)
    }

    #[test]
    fn seat_value_of_a_known_suspension_on_a_white_floor() {
        let (fs, s, floor, seat) = suspended(11, 1200.0);
        let r = seat_isolation(fs, &seat, &floor).unwrap();
        let want = seat_white_floor_integral(&s, fs.hz());
        eprintln!(
            "SEAT {:.2} % (integral {want:.2} %), VDV form {:.2} %",
            r.seat_value_percent, r.seat_value_vdv_percent
        );
        assert!((r.seat_value_percent / want - 1.0).abs() < 0.03, "{r:?}");
        // Stationary Gaussian signals: VDV⁴ = 3 σ_w⁴ T on both channels, so the VDV form equals the r.m.s.
        // form up to the kurtosis estimates' scatter.
        assert!(
            (r.seat_value_vdv_percent / r.seat_value_percent - 1.0).abs() < 0.05,
            "{r:?}"
        );
    }

    #[test]
    fn transmissibility_and_resonance_match_the_closed_form() {
        let (fs, s, floor, seat) = suspended(5, 600.0);
        let r = seat_isolation(fs, &seat, &floor).unwrap();
        assert!(
            r.transmissibility.len() > 150,
            "{}",
            r.transmissibility.len()
        );
        let first = &r.transmissibility[0];
        let last = r.transmissibility.last().unwrap();
        assert!(first.f_hz >= 0.5 && first.f_hz < 0.75 && last.f_hz <= 20.0 && last.f_hz > 19.8);
        let mut worst: f64 = 0.0;
        let mut checked = 0;
        for p in &r.transmissibility {
            if p.coherence > 0.95 {
                let want = s.transmissibility(p.f_hz).norm();
                let rel = (p.modulus / want - 1.0).abs();
                worst = worst.max(rel);
                checked += 1;
                assert!(rel < 0.03, "{p:?} vs {want}");
            }
        }
        assert!(checked > 150, "{checked}");
        let peak = s.peak_frequency_hz();
        let found = r.resonance_hz.unwrap();
        eprintln!(
            "|H1| worst relative error {worst:.3} over {checked} points; resonance {found:.3} Hz vs {peak:.3} Hz"
        );
        assert!((found - peak).abs() < 0.15, "{found} vs {peak}");
    }

    #[test]
    fn streamed_weighting_equals_the_whole_signal_metrics() {
        let fs = rate(200.0);
        let x = white(&mut Rng::new(13), 10_001, 1.0);
        let mean = x.iter().map(|&v| f64::from(v)).sum::<f64>() / x.len() as f64;
        let mut filter = design(Weighting::Wk, fs).filter();
        let weighted: Vec<f64> = x
            .iter()
            .map(|&v| filter.step(f64::from(v) - mean))
            .collect();
        let whole = crate::iso2631_1::weighted_metrics(&weighted, fs);
        let streamed = wk_metrics(&x, fs);
        assert!((streamed.a_w_ms2 / whole.a_w_ms2 - 1.0).abs() < 1e-12);
        assert!((streamed.vdv_ms175 / whole.vdv_ms175 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_seat_equal_to_the_floor_is_100_percent_and_unit_transmissibility() {
        let fs = rate(200.0);
        let floor = white(&mut Rng::new(3), 40_000, 0.7);
        let r = seat_isolation(fs, &floor, &floor).unwrap();
        assert!((r.seat_value_percent - 100.0).abs() < 1e-9, "{r:?}");
        assert_eq!(r.resonance_hz, None, "a flat curve has no resonance");
        assert!((r.seat_value_vdv_percent - 100.0).abs() < 1e-9);
        for p in &r.transmissibility {
            assert!(
                (p.modulus - 1.0).abs() < 1e-9 && p.coherence > 1.0 - 1e-9,
                "{p:?}"
            );
        }
        // A rigid seat that scales the floor: SEAT is the gain, and still no resonance.
        let scaled: Vec<f32> = floor.iter().map(|v| 0.6 * v).collect();
        let r = seat_isolation(fs, &scaled, &floor).unwrap();
        assert!(
            (r.seat_value_percent - 60.0).abs() < 1e-4,
            "{}",
            r.seat_value_percent
        );
        assert_eq!(r.resonance_hz, None, "a flat curve has no resonance");
    }

    #[test]
    fn refuses_low_rates_mismatched_short_and_silent_floors() {
        let x = vec![0.1f32; 1000];
        assert_eq!(
            seat_isolation(rate(10.0), &x, &x),
            Err(SeatIsolationError::SampleRateTooLow { fs_hz: 10.0 })
        );
        assert_eq!(
            seat_isolation(rate(200.0), &x, &x[..999]),
            Err(SeatIsolationError::LengthMismatch {
                seat: 1000,
                floor: 999
            })
        );
        assert_eq!(
            seat_isolation(rate(200.0), &x[..100], &x[..100]),
            Err(SeatIsolationError::TooShort {
                samples: 100,
                needed: 128
            })
        );
        let zero = vec![0.0f32; 128];
        assert_eq!(
            seat_isolation(rate(200.0), &x[..128], &zero),
            Err(SeatIsolationError::FloorZero)
        );
        let mut bad = x.clone();
        bad[7] = f32::NAN;
        assert_eq!(
            seat_isolation(rate(200.0), &bad, &x),
            Err(SeatIsolationError::NonFinite {
                channel: "seat_z",
                index: 7
            })
        );
        // A constant floor has no weighted acceleration once its mean is removed.
        assert_eq!(
            seat_isolation(rate(200.0), &x, &x),
            Err(SeatIsolationError::FloorZero)
        );
    }
}
