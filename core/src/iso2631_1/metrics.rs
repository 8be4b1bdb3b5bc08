//! ISO 2631-1:1997 clause 6 metrics on a weighted signal a_w(t), accumulated in one streaming pass.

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
    exp_ms: f64,
    max_exp_ms: f64,
}

impl MetricsAccumulator {
    /// `fs_hz` must be finite and positive (a [`crate::SampleRate`] value).
    pub fn new(fs_hz: f64) -> Self {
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
            alpha: 1.0 - (-1.0 / (RUNNING_RMS_TAU_S * fs_hz)).exp(),
            exp_ms: 0.0,
            max_exp_ms: 0.0,
        }
    }

    #[inline(always)]
    pub fn push(&mut self, a: f64) {
        let a2 = a * a;
        self.n += 1;
        self.sum_sq += a2;
        self.sum_4 += a2 * a2;
        self.peak = self.peak.max(a.abs());
        self.exp_ms += self.alpha * (a2 - self.exp_ms);
        self.max_exp_ms = self.max_exp_ms.max(self.exp_ms);
        if let Some(slot) = self.window.get_mut(self.pos) {
            self.window_sum += a2 - *slot;
            *slot = a2;
        }
        self.pos += 1;
        if self.pos == self.window.len() {
            self.pos = 0;
            self.window_full = true;
            // Re-sum once per window so the running sum never drifts (a shock followed by quiet would
            // otherwise leave a rounding residue of order ε·shock² in it).
            self.window_sum = self.window.iter().sum();
        }
        if self.window_full {
            self.max_window_sum = self.max_window_sum.max(self.window_sum);
        }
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
pub fn weighted_metrics(a_w: &[f64], fs_hz: f64) -> WeightedMetrics {
    let mut acc = MetricsAccumulator::new(fs_hz);
    for &a in a_w {
        acc.push(a);
    }
    acc.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sine(amplitude: f64, f_hz: f64, fs_hz: f64, duration_s: f64) -> Vec<f64> {
        let n = (duration_s * fs_hz).round() as usize;
        (0..n)
            .map(|i| amplitude * (2.0 * PI * f_hz * i as f64 / fs_hz).sin())
            .collect()
    }

    #[test]
    fn sine_rms_crest_and_mtvv_match_closed_forms() {
        // A sin: r.m.s. A/√2, crest √2; a 1 s window over whole periods of 4 Hz holds the same r.m.s.
        let m = weighted_metrics(&sine(2.0, 4.0, 1000.0, 30.0), 1000.0);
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
        let m = weighted_metrics(&sine(a, f_hz, 800.0, 20.0), 800.0);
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
        let m = weighted_metrics(&sine(a, 5.0, 1000.0, t), 1000.0);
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
        let m = weighted_metrics(&s, fs);
        assert!((m.a_w_ms2 - (1.0f64 / 6000.0).sqrt()).abs() < 1e-12);
        assert!((m.mtvv_ms2.unwrap() - 0.1).abs() < 1e-12);
        assert!((m.vdv_ms175 - 0.01f64.powf(0.25)).abs() < 1e-12);
        assert!((m.mtvv_exp_ms2.unwrap() - (1.0 - (-0.01f64).exp()).sqrt()).abs() < 1e-12);
        assert!(m.additional_methods());
        assert!(m.crest_factor.unwrap() > CREST_FACTOR_LIMIT);
    }

    #[test]
    fn shorter_than_tau_has_no_mtvv_and_zero_has_no_crest_factor() {
        let m = weighted_metrics(&[0.0; 50], 100.0);
        assert_eq!(
            (m.mtvv_ms2, m.mtvv_exp_ms2, m.crest_factor),
            (None, None, None)
        );
        assert!(!m.additional_methods());
    }
}
