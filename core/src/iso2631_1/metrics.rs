//! ISO 2631-1:1997 clause 6 metrics on a weighted signal a_w(t), accumulated in one streaming pass.

use crate::recording::SampleRate;
use serde::{Deserialize, Serialize};

/// ISO 2631-1 6.3.1: integration time τ of the running r.m.s., 1 s.
pub const RUNNING_RMS_TAU_S: f64 = 1.0;
/// ISO 2631-1 6.2.1 note: the basic method may be insufficient when the crest factor exceeds 9.
pub const CREST_FACTOR_LIMIT: f64 = 9.0;
/// ISO 2631-1 6.3.3 eq. (9): MTVV / a_w above 1.5 calls for the additional methods.
pub const MTVV_RATIO_LIMIT: f64 = 1.5;
/// ISO 2631-1 6.3.3 eq. (10): VDV / (a_w T^¼) above 1.75 calls for the additional methods.
pub const VDV_RATIO_LIMIT: f64 = 1.75;

/// The clause 6 metrics of one weighted axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightedMetrics {
    /// ISO 2631-1 eq. (1): a_w = [(1/T) ∫ a_w² dt]^½, T = N/f_s.
    pub a_w_ms2: f64,
    /// max |a_w(t)| over the record.
    pub peak_ms2: f64,
    /// ISO 2631-1 6.2.1: max |a_w| / a_w; None for a zero signal.
    pub crest_factor: Option<f64>,
    /// ISO 2631-1 eq. (2)/(3): MTVV, the maximum of the linear running r.m.s. (τ = 1 s, sliding per
    /// sample, full windows only); None for a record shorter than τ.
    pub mtvv_ms2: Option<f64>,
    /// ISO 2631-1 eq. (4): maximum of the exponential running r.m.s. (τ = 1 s); None when shorter than τ.
    pub mtvv_exp_ms2: Option<f64>,
    /// ISO 2631-1 eq. (5): VDV = [∫ a_w⁴ dt]^¼ in m/s^1.75 (not normalised by T).
    pub vdv_ms175: f64,
    /// T = N/f_s in seconds.
    pub duration_s: f64,
}

impl WeightedMetrics {
    /// MTVV / a_w (ISO 2631-1 eq. (9)); None when either is unavailable or a_w = 0.
    pub fn mtvv_ratio(&self) -> Option<f64> {
        let mtvv = self.mtvv_ms2?;
        (self.a_w_ms2 > 0.0).then(|| mtvv / self.a_w_ms2)
    }

    /// VDV / (a_w T^¼) (ISO 2631-1 eq. (10)); None when a_w = 0.
    pub fn vdv_ratio(&self) -> Option<f64> {
        (self.a_w_ms2 > 0.0).then(|| self.vdv_ms175 / (self.a_w_ms2 * self.duration_s.powf(0.25)))
    }

    /// ISO 2631-1 6.3.3: true when either ratio exceeds its limit (1.5 or 1.75).
    pub fn additional_methods(&self) -> bool {
        self.mtvv_ratio().is_some_and(|r| r > MTVV_RATIO_LIMIT)
            || self.vdv_ratio().is_some_and(|r| r > VDV_RATIO_LIMIT)
    }
}

/// Accumulates the metrics sample by sample: f64 sums, a 1 s ring buffer of a_w² for the linear running
/// r.m.s., and a one-pole exponential average α = 1 − e^(−1/(τ f_s)).
#[derive(Clone, Debug)]
pub struct MetricsAccumulator {
    fs_hz: f64,
    n: u64,
    sum_sq: f64,
    sum_4: f64,
    peak: f64,
    window: Vec<f64>,
    pos: usize,
    window_sum: f64,
    window_full: bool,
    max_window_sum: f64,
    alpha: f64,
    one_minus_alpha: f64,
    exp_ms: f64,
    max_exp_ms: f64,
}

impl MetricsAccumulator {
    pub fn new(fs: SampleRate) -> Self {
        let fs_hz = fs.hz();
        let len = ((RUNNING_RMS_TAU_S * fs_hz).round() as usize).max(1);
        Self {
            fs_hz,
            n: 0,
            sum_sq: 0.0,
            sum_4: 0.0,
            peak: 0.0,
            window: vec![0.0; len],
            pos: 0,
            window_sum: 0.0,
            window_full: false,
            max_window_sum: 0.0,
            alpha: -(-1.0 / (RUNNING_RMS_TAU_S * fs_hz)).exp_m1(),
            one_minus_alpha: (-1.0 / (RUNNING_RMS_TAU_S * fs_hz)).exp(),
            exp_ms: 0.0,
            max_exp_ms: 0.0,
        }
    }

    /// Adds one weighted sample.
    pub fn push(&mut self, a: f64) {
        self.push_block(&[a]);
    }

    /// Adds consecutive weighted samples. The running values live in locals for the whole block (stores
    /// into the ring buffer would otherwise force them through memory on every sample), and the block is cut
    /// where the ring wraps so the inner loop has no index arithmetic or bounds checks.
    pub fn push_block(&mut self, block: &[f64]) {
        let (alpha, one_minus_alpha) = (self.alpha, self.one_minus_alpha);
        let (mut sum_sq, mut sum_4, mut peak) = (self.sum_sq, self.sum_4, self.peak);
        let (mut exp_ms, mut max_exp_ms) = (self.exp_ms, self.max_exp_ms);
        let (mut window_sum, mut max_window_sum) = (self.window_sum, self.max_window_sum);
        let mut rest = block;
        while !rest.is_empty() {
            let len = rest.len().min(self.window.len() - self.pos);
            let (segment, tail) = rest.split_at(len);
            let Some(slots) = self.window.get_mut(self.pos..self.pos + len) else {
                break;
            };
            let full = self.window_full;
            let mut sample =
                |a: f64, slot: &mut f64, window_sum: &mut f64, max_window_sum: &mut f64| {
                    let a2 = a * a;
                    sum_sq += a2;
                    sum_4 += a2 * a2;
                    // Plain comparisons rather than f64::max: the values are finite, NaN handling costs here.
                    let abs = a.abs();
                    if abs > peak {
                        peak = abs;
                    }
                    *window_sum += a2 - *slot;
                    *slot = a2;
                    if full && *window_sum > *max_window_sum {
                        *max_window_sum = *window_sum;
                    }
                    a2
                };
            // The exponential average r ← (1 − α) r + α a² is a serial chain; two samples per step
            // (r₂ = c² r₀ + (c α a₁² + α a₂²), c = 1 − α) halve its latency. r₁ is still formed for the max.
            let c2 = one_minus_alpha * one_minus_alpha;
            let mut pairs = segment.chunks_exact(2).zip(slots.chunks_exact_mut(2));
            for (a, s) in pairs.by_ref() {
                if let ([a1, a2], [s1, s2]) = (a, s) {
                    let e1 = alpha * sample(*a1, s1, &mut window_sum, &mut max_window_sum);
                    let e2 = alpha * sample(*a2, s2, &mut window_sum, &mut max_window_sum);
                    let r1 = exp_ms * one_minus_alpha + e1;
                    exp_ms = exp_ms * c2 + (e1 * one_minus_alpha + e2);
                    let m = if r1 > exp_ms { r1 } else { exp_ms };
                    if m > max_exp_ms {
                        max_exp_ms = m;
                    }
                }
            }
            let odd = segment.len() % 2 == 1;
            if let (true, Some(a), Some(s)) = (odd, segment.last(), slots.last_mut()) {
                let e = alpha * sample(*a, s, &mut window_sum, &mut max_window_sum);
                exp_ms = exp_ms * one_minus_alpha + e;
                if exp_ms > max_exp_ms {
                    max_exp_ms = exp_ms;
                }
            }
            self.pos += len;
            if self.pos == self.window.len() {
                self.pos = 0;
                // Re-sum once per window so the running sum never drifts (a shock followed by quiet would
                // otherwise leave a rounding residue of order ε·shock² in it).
                window_sum = self.window.iter().sum();
                if !self.window_full {
                    // The first full window ends here.
                    self.window_full = true;
                    max_window_sum = window_sum;
                } else if window_sum > max_window_sum {
                    max_window_sum = window_sum;
                }
            }
            rest = tail;
        }
        self.n += block.len() as u64;
        (self.sum_sq, self.sum_4, self.peak) = (sum_sq, sum_4, peak);
        (self.exp_ms, self.max_exp_ms) = (exp_ms, max_exp_ms);
        (self.window_sum, self.max_window_sum) = (window_sum, max_window_sum);
    }

    pub fn finish(&self) -> WeightedMetrics {
        let n = self.n.max(1) as f64;
        let a_w = (self.sum_sq / n).sqrt();
        let running = self.window_full;
        WeightedMetrics {
            a_w_ms2: a_w,
            peak_ms2: self.peak,
            crest_factor: (a_w > 0.0).then(|| self.peak / a_w),
            mtvv_ms2: running.then(|| (self.max_window_sum / self.window.len() as f64).sqrt()),
            mtvv_exp_ms2: running.then(|| self.max_exp_ms.sqrt()),
            vdv_ms175: (self.sum_4 / self.fs_hz).powf(0.25),
            duration_s: self.n as f64 / self.fs_hz,
        }
    }
}

/// The metrics of a whole (already weighted) signal.
pub fn weighted_metrics(a_w: &[f64], fs: SampleRate) -> WeightedMetrics {
    let mut acc = MetricsAccumulator::new(fs);
    acc.push_block(a_w);
    acc.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn rate(hz: f64) -> SampleRate {
        SampleRate::new(hz).unwrap()
    }

    fn sine(amplitude: f64, f_hz: f64, fs_hz: f64, duration_s: f64) -> Vec<f64> {
        let n = (duration_s * fs_hz).round() as usize;
        (0..n)
            .map(|i| amplitude * (2.0 * PI * f_hz * i as f64 / fs_hz).sin())
            .collect()
    }

    #[test]
    fn sine_rms_crest_and_mtvv_match_closed_forms() {
        // A sin: r.m.s. A/√2, crest √2; a 1 s window over whole periods of 4 Hz holds the same r.m.s.
        let m = weighted_metrics(&sine(2.0, 4.0, 1000.0, 30.0), rate(1000.0));
        let rms = 2.0 / 2f64.sqrt();
        assert!((m.a_w_ms2 / rms - 1.0).abs() < 1e-9, "{m:?}");
        assert!((m.crest_factor.unwrap() / 2f64.sqrt() - 1.0).abs() < 1e-4);
        assert!((m.mtvv_ms2.unwrap() / rms - 1.0).abs() < 0.01);
        // The exponential average ripples at 2f around the mean square: max within 2 % of the r.m.s.
        assert!((m.mtvv_exp_ms2.unwrap() / rms - 1.0).abs() < 0.02);
        assert!(!m.additional_methods());
    }

    #[test]
    fn mtvv_of_a_non_integer_period_sine_has_the_closed_form_ripple() {
        // Mean of sin²(ωt) over [t − τ, t] = ½ − cos(2ωt − ωτ) sin(ωτ)/(2ωτ): with 3.3 periods in the window
        // MTVV = A √(½ + |sin ωτ|/(2ωτ)), 2.3 % above the r.m.s.
        let (a, f_hz) = (1.0, 3.3);
        let m = weighted_metrics(&sine(a, f_hz, 800.0, 20.0), rate(800.0));
        let wt = 2.0 * PI * f_hz * RUNNING_RMS_TAU_S;
        let expected = a * (0.5 + wt.sin().abs() / (2.0 * wt)).sqrt();
        assert!(
            (m.mtvv_ms2.unwrap() / expected - 1.0).abs() < 1e-4,
            "{m:?} vs {expected}"
        );
    }

    #[test]
    fn vdv_of_a_sine_is_the_closed_form() {
        // ∫ A⁴ sin⁴ = A⁴ T · 3/8 over whole periods: VDV = (3/8)^¼ A T^¼.
        let (a, t) = (1.5, 40.0);
        let m = weighted_metrics(&sine(a, 5.0, 1000.0, t), rate(1000.0));
        let expected = (3.0f64 / 8.0).powf(0.25) * a * t.powf(0.25);
        assert!(
            (m.vdv_ms175 / expected - 1.0).abs() < 1e-6,
            "{} vs {expected}",
            m.vdv_ms175
        );
        // VDV ratio of a sine: (3/8)^¼ √2 ≈ 1.107, below 1.75.
        let r = m.vdv_ratio().unwrap();
        assert!((r - (3.0f64 / 8.0).powf(0.25) * 2f64.sqrt()).abs() < 1e-6);
    }

    #[test]
    fn a_single_shock_raises_the_flags_and_mtvv_sees_one_window() {
        // 60 s of silence with one 1 m/s² sample: a_w = √(1/N), MTVV = √(1/M), VDV = (1/f_s)^¼.
        let fs = 100.0;
        let mut s = vec![0.0; 6000];
        s[3000] = 1.0;
        let m = weighted_metrics(&s, rate(fs));
        assert!((m.a_w_ms2 - (1.0f64 / 6000.0).sqrt()).abs() < 1e-12);
        assert!((m.mtvv_ms2.unwrap() - 0.1).abs() < 1e-12);
        assert!((m.vdv_ms175 - 0.01f64.powf(0.25)).abs() < 1e-12);
        assert!((m.mtvv_exp_ms2.unwrap() - (1.0 - (-0.01f64).exp()).sqrt()).abs() < 1e-12);
        assert!(m.additional_methods());
        assert!(m.crest_factor.unwrap() > CREST_FACTOR_LIMIT);
    }

    #[test]
    fn blocks_of_any_size_give_the_per_sample_result() {
        let s: Vec<f64> = (0..2345)
            .map(|i| ((i * 7919 % 101) as f64 - 50.0) / 10.0)
            .collect();
        let mut one = MetricsAccumulator::new(rate(100.0));
        for &a in &s {
            one.push(a);
        }
        for block in [1, 7, 100, 333, 2345] {
            let mut acc = MetricsAccumulator::new(rate(100.0));
            for chunk in s.chunks(block) {
                acc.push_block(chunk);
            }
            let (got, want) = (acc.finish(), one.finish());
            // The exponential average pairs samples within a block: equal up to rounding.
            let (ge, we) = (got.mtvv_exp_ms2.unwrap(), want.mtvv_exp_ms2.unwrap());
            assert!((ge / we - 1.0).abs() < 1e-12, "block {block}: {ge} vs {we}");
            assert_eq!(
                WeightedMetrics {
                    mtvv_exp_ms2: None,
                    ..got
                },
                WeightedMetrics {
                    mtvv_exp_ms2: None,
                    ..want
                }
            );
        }
    }

    #[test]
    fn shorter_than_tau_has_no_mtvv_and_zero_has_no_crest_factor() {
        let m = weighted_metrics(&[0.0; 50], rate(100.0));
        assert_eq!(
            (m.mtvv_ms2, m.mtvv_exp_ms2, m.crest_factor),
            (None, None, None)
        );
        assert!(!m.additional_methods());
    }
}
