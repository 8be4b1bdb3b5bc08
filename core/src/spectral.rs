//! Welch-averaged cross-spectral estimates of a transfer function between two channels (floor → seat,
//! seat → head): the H1 estimator and the ordinary coherence.
//!
//! Bendat & Piersol, *Random Data* (4th ed.), §9.2: with segment spectra X_i, Y_i (Hann window, 50 %
//! overlap, each segment's mean removed),
//! - G_xx = Σ |X_i|², G_yy = Σ |Y_i|², G_xy = Σ X_i* Y_i (the common scale factors cancel below);
//! - H1 = G_xy / G_xx (unbiased by noise on the output);
//! - γ² = |G_xy|² / (G_xx G_yy), between 0 and 1 (identically 1 for a single segment, hence ≥ 8 averages).
//!
//! Segment length rule ([`segment_len`]): L = the smallest power of two with f_s / L ≤ 0.125 Hz (so the
//! resolution is 0.0625–0.125 Hz: a Hann window's resolution bias on |H| at a resonance grows as
//! (Δf / bandwidth)², and at 0.2 Hz it already takes 4 % off the peak of a ζ = 0.3, 2 Hz seat
//! suspension); while the record holds fewer than 8 averages at 50 % overlap
//! (N < 4.5 L) L is halved, down to [`MIN_SEGMENT_LEN`] samples; below that length a record must still hold
//! 3 averages (N ≥ 2 L), else there is no estimate. Shorter segments trade resolution for variance: a
//! short record gets a coarser but still averaged estimate rather than a fine, noisy one.
//!
//! Each segment's mean is removed before windowing: a residual offset (gravity, tilt) would otherwise leak
//! through the Hann window's main lobe into the lowest bins and swamp the 0.5 Hz end of the band.

use crate::recording::SampleRate;
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;
use std::f64::consts::PI;

/// Target frequency resolution of a segment: f_s / L at most this, Hz.
pub const TARGET_RESOLUTION_HZ: f64 = 0.125;
/// Averages a record should hold before the segment is shortened.
pub const MIN_AVERAGES: usize = 8;
/// Averages required at the shortest segment (fewer: no estimate).
pub const MIN_AVERAGES_SHORTEST: usize = 3;
/// Shortest segment, samples.
pub const MIN_SEGMENT_LEN: usize = 64;

/// A Welch estimate of the transfer function from `input` to `output` on the bins k·f_s/L, k = 0..=L/2.
#[derive(Clone, Debug, PartialEq)]
pub struct TransferEstimate {
    /// Bin frequencies k·f_s/L, Hz.
    pub f_hz: Vec<f64>,
    /// H1 = G_xy / G_xx (0 where the input has no power).
    pub h1: Vec<Complex<f64>>,
    /// γ² = |G_xy|² / (G_xx G_yy) in [0, 1] (0 where either channel has no power).
    pub coherence: Vec<f64>,
    /// Number of averaged segments.
    pub averages: usize,
    /// Segment length L, samples.
    pub segment_len: usize,
}

/// Number of 50 %-overlapping segments of length `l` in `n` samples.
fn averages(n: usize, l: usize) -> usize {
    if n < l { 0 } else { (n - l) / (l / 2) + 1 }
}

/// The segment length for `n` samples at `fs` by the rule in the module documentation; None when the
/// record is too short for [`MIN_AVERAGES_SHORTEST`] segments of [`MIN_SEGMENT_LEN`].
pub fn segment_len(n: usize, fs: SampleRate) -> Option<usize> {
    let target = (fs.hz() / TARGET_RESOLUTION_HZ).ceil().max(1.0);
    // f_s ≤ 100 kHz, so this is at most 2^19.
    let mut l = (target as usize).next_power_of_two().max(MIN_SEGMENT_LEN);
    while l > MIN_SEGMENT_LEN && averages(n, l) < MIN_AVERAGES {
        l /= 2;
    }
    (averages(n, l) >= MIN_AVERAGES_SHORTEST).then_some(l)
}

/// The periodic Hann window of length `l` (Welch's choice: its 50 % overlaps sum to a constant).
fn hann(l: usize) -> Vec<f64> {
    (0..l)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / l as f64).cos())
        .collect()
}

/// H1 and coherence from `input` to `output` (same rate, same length); None when the lengths differ or the
/// record is too short (see [`segment_len`]).
pub fn h1_estimate(input: &[f32], output: &[f32], fs: SampleRate) -> Option<TransferEstimate> {
    if input.len() != output.len() {
        return None;
    }
    let n = input.len();
    let l = segment_len(n, fs)?;
    let hop = l / 2;
    let window = hann(l);
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(l);
    let bins = l / 2 + 1;
    let mut buf_x = fft.make_input_vec();
    let mut buf_y = fft.make_input_vec();
    let mut spec_x = fft.make_output_vec();
    let mut spec_y = fft.make_output_vec();
    let mut scratch = fft.make_scratch_vec();
    let mut gxx = vec![0.0; bins];
    let mut gyy = vec![0.0; bins];
    let mut gxy = vec![Complex::new(0.0, 0.0); bins];
    let count = averages(n, l);
    let prepare = |src: &[f32], buf: &mut [f64]| {
        let mean = src.iter().map(|&v| f64::from(v)).sum::<f64>() / src.len() as f64;
        for ((b, &v), w) in buf.iter_mut().zip(src).zip(&window) {
            *b = (f64::from(v) - mean) * w;
        }
    };
    for s in 0..count {
        let range = s * hop..s * hop + l;
        let (Some(x), Some(y)) = (input.get(range.clone()), output.get(range)) else {
            break;
        };
        prepare(x, &mut buf_x);
        prepare(y, &mut buf_y);
        // The lengths come from the same plan, so the FFTs cannot fail.
        if fft
            .process_with_scratch(&mut buf_x, &mut spec_x, &mut scratch)
            .is_err()
            || fft
                .process_with_scratch(&mut buf_y, &mut spec_y, &mut scratch)
                .is_err()
        {
            return None;
        }
        for k in 0..bins {
            let (a, b) = (spec_x[k], spec_y[k]);
            gxx[k] += a.norm_sqr();
            gyy[k] += b.norm_sqr();
            gxy[k] += a.conj() * b;
        }
    }
    let h1 = gxy
        .iter()
        .zip(&gxx)
        .map(|(&g, &xx)| {
            if xx > 0.0 {
                g / xx
            } else {
                Complex::new(0.0, 0.0)
            }
        })
        .collect();
    let coherence = gxy
        .iter()
        .zip(gxx.iter().zip(&gyy))
        .map(|(g, (&xx, &yy))| {
            let d = xx * yy;
            if d > 0.0 {
                (g.norm_sqr() / d).clamp(0.0, 1.0)
            } else {
                0.0
            }
        })
        .collect();
    Some(TransferEstimate {
        f_hz: (0..bins).map(|k| k as f64 * fs.hz() / l as f64).collect(),
        h1,
        coherence,
        averages: count,
        segment_len: l,
    })
}

/// Lower and upper edge of the band transmissibilities are reported in (ISO 10326-1's seat range), Hz.
pub const BAND_HZ: (f64, f64) = (0.5, 20.0);
/// Most points a reported transmissibility curve holds.
pub const MAX_POINTS: usize = 200;

/// Indices of the bins with `lo_hz ≤ f ≤ hi_hz`, thinned to at most `max_points` by keeping every m-th
/// bin, m = ⌈count / max_points⌉ (bins are not averaged: each kept point is an estimate as computed).
/// With the segment rule above the 0.5–20 Hz band holds up to 313 bins (0.0625 Hz resolution), so a fine
/// estimate is thinned to every second bin.
pub fn band_indices(f_hz: &[f64], lo_hz: f64, hi_hz: f64, max_points: usize) -> Vec<usize> {
    let inside: Vec<usize> = f_hz
        .iter()
        .enumerate()
        .filter(|&(_, &f)| f >= lo_hz && f <= hi_hz)
        .map(|(i, _)| i)
        .collect();
    let step = inside.len().div_ceil(max_points.max(1)).max(1);
    inside.into_iter().step_by(step).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_signals::{Rng, white};

    fn rate(hz: f64) -> SampleRate {
        SampleRate::new(hz).unwrap()
    }

    #[test]
    fn segment_rule_resolution_and_short_records() {
        // 200 Hz: 1600 → 2048 samples (0.098 Hz); 8 averages need 4.5 L = 9216 samples.
        assert_eq!(segment_len(100_000, rate(200.0)), Some(2048));
        assert_eq!(segment_len(9216, rate(200.0)), Some(2048));
        assert_eq!(segment_len(9215, rate(200.0)), Some(1024));
        // 1 kHz: 8192 (0.122 Hz).
        assert_eq!(segment_len(1_000_000, rate(1000.0)), Some(8192));
        // At the shortest segment 3 averages (2 L = 128 samples) are still required.
        assert_eq!(segment_len(128, rate(200.0)), Some(64));
        assert_eq!(segment_len(127, rate(200.0)), None);
        assert!(h1_estimate(&[0.0; 100], &[0.0; 100], rate(200.0)).is_none());
        assert!(h1_estimate(&[0.0; 1000], &[0.0; 999], rate(200.0)).is_none());
    }

    #[test]
    fn pure_gain_and_delay_are_recovered_exactly() {
        // y[n] = 2.5 x[n − 3]: H = 2.5 e^{−j2πf·3/f_s}, γ² = 1 (up to the segment edges' leakage).
        let fs = 200.0;
        let x = white(&mut Rng::new(7), 40_000, 1.0);
        let y: Vec<f32> = (0..x.len())
            .map(|i| if i >= 3 { 2.5 * x[i - 3] } else { 0.0 })
            .collect();
        let e = h1_estimate(&x, &y, rate(fs)).unwrap();
        assert!(e.averages >= 8, "{}", e.averages);
        for k in band_indices(&e.f_hz, 0.5, 20.0, MAX_POINTS) {
            let f = e.f_hz[k];
            let want = Complex::from_polar(2.5, -2.0 * PI * f * 3.0 / fs);
            // A 3-sample delay in a 2048-sample segment loses 3/2048 of the overlap: |H| within 0.5 %.
            assert!(
                (e.h1[k] - want).norm() / 2.5 < 5e-3,
                "{f}: {} vs {want}",
                e.h1[k]
            );
            assert!(e.coherence[k] > 0.99, "{f}: {}", e.coherence[k]);
        }
    }

    #[test]
    fn independent_noise_on_the_output_sets_the_coherence() {
        // y = x + n with independent white n of equal power: γ² = 1/(1 + 1) = 0.5, H1 = 1 (unbiased).
        let x = white(&mut Rng::new(1), 200_000, 1.0);
        let n = white(&mut Rng::new(2), 200_000, 1.0);
        let y: Vec<f32> = x.iter().zip(&n).map(|(a, b)| a + b).collect();
        let e = h1_estimate(&x, &y, rate(200.0)).unwrap();
        let band = band_indices(&e.f_hz, 0.5, 20.0, MAX_POINTS);
        let mean_coh = band.iter().map(|&k| e.coherence[k]).sum::<f64>() / band.len() as f64;
        let mean_h = band.iter().map(|&k| e.h1[k].re).sum::<f64>() / band.len() as f64;
        assert!((mean_coh - 0.5).abs() < 0.02, "{mean_coh}");
        assert!((mean_h - 1.0).abs() < 0.02, "{mean_h}");
    }

    #[test]
    fn band_indices_thin_to_the_limit() {
        let f: Vec<f64> = (0..2000).map(|k| k as f64 * 0.01).collect();
        let idx = band_indices(&f, 0.5, 20.0, 200);
        assert!(idx.len() <= 200 && idx.len() >= 190, "{}", idx.len());
        assert_eq!(idx[0], 50);
        assert!(f[*idx.last().unwrap()] <= 20.0);
        assert_eq!(band_indices(&f, 0.5, 1.0, 200).len(), 51);
    }
}
