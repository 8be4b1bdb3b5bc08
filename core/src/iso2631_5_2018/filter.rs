//! The clause 5.2 transfer function as a streaming digital filter: the impulse-invariant discretisation of
//! H(s) in modal (parallel first-order complex) form.
//!
//! H(s) = Σ_k [r_k/(s − p_k) + conj] (six underdamped pole pairs, [`partial_fractions`]) has the impulse
//! response h(t) = Σ_k 2 Re(r_k e^{p_k t}). The filter's impulse response is T·h(nT) exactly, so
//!
//! ```text
//! H_d(e^{jωT}) = Σ_m H(j(ω + m ω_s))        (Poisson summation; h(0+) = 0 as H has relative degree 10)
//! ```
//!
//! and the only departure from the closed form is the aliasing of H above the Nyquist frequency:
//! |H_d − H| ≤ Σ_{m≠0} |H(j(ω + m ω_s))|, which H's 1/ω¹⁰ roll-off makes small. Measured over 0.1–80 Hz
//! (`core/tests/iso2631_5_2018.rs`): at 160 Hz ≤ 5.7·10⁻³ (the alias at Nyquist equals |H(80 Hz)| =
//! 0.0056) and ≤ 3·10⁻⁴ up to 50 Hz; at 200 Hz ≤ 1.3·10⁻⁴; at ≥ 320 Hz ≤ 2·10⁻⁷; at ≥ 1 kHz the f64
//! round-off (~10⁻¹³). The digital gain at 0 Hz is normalised to exactly 1 (a 10⁻⁵ correction at 160 Hz).
//!
//! Each mode k is one complex recursion w_k[n+1] = λ_k w_k[n] + b_k u[n] with λ_k = e^{p_k T}, and the
//! output A_z[n] = Σ_k Re w_k[n]: 6 complex multiply-adds per sample, O(1) memory, no record copy. Unlike
//! a bilinear transform there is no frequency warping (the 420 rad/s pole sits at 0.84 of Nyquist at
//! 160 Hz), and unlike a hold equivalent no sinc droop; it stays exact for any rate, because every pole is
//! mapped by the exponential. Poles a user moves far above the record's Nyquist frequency would alias:
//! [`SpinalFilter::frequency_response`] shows by how much.

use super::constants::Constants2018;
use super::transfer::partial_fractions;
use crate::recording::SampleRate;
use nalgebra::Complex;
use std::f64::consts::PI;

/// Number of complex modes (one per pole pair).
const MODES: usize = 6;

/// Streaming realisation of H at one sample rate, started from rest.
#[derive(Clone, Debug, PartialEq)]
pub struct SpinalFilter {
    rate: SampleRate,
    /// λ_k = e^{p_k T}: real and imaginary parts.
    lambda_re: [f64; MODES],
    lambda_im: [f64; MODES],
    /// b_k = 2 T r_k λ_k / g, g the un-normalised digital DC gain.
    b_re: [f64; MODES],
    b_im: [f64; MODES],
    /// State w_k.
    w_re: [f64; MODES],
    w_im: [f64; MODES],
}

impl SpinalFilter {
    /// The impulse-invariant filter of the clause 5.2 H at `rate`, with unity gain at 0 Hz, at rest.
    pub fn new(rate: SampleRate, constants: &Constants2018) -> Self {
        let t_s = rate.period_s();
        let modes = partial_fractions(&constants.values().transfer_function);
        let lambda = modes.map(|(p, _)| (p * t_s).exp());
        let mut b = [Complex::new(0.0, 0.0); MODES];
        for (k, &(_, r)) in modes.iter().enumerate() {
            b[k] = r * lambda[k] * (2.0 * t_s);
        }
        // H_d(1) = Σ_k Re(b_k / (1 − λ_k)) (see `frequency_response`), ≈ 1 + Σ_{m≠0} H(j m ω_s).
        let dc: f64 = (0..MODES).map(|k| (b[k] / (1.0 - lambda[k])).re).sum();
        Self {
            rate,
            lambda_re: lambda.map(|l| l.re),
            lambda_im: lambda.map(|l| l.im),
            b_re: b.map(|v| v.re / dc),
            b_im: b.map(|v| v.im / dc),
            w_re: [0.0; MODES],
            w_im: [0.0; MODES],
        }
    }

    pub fn rate(&self) -> SampleRate {
        self.rate
    }

    /// A_z[n] from the past inputs, then takes the seat sample a_z[n] (m/s²): the response is strictly
    /// causal (h(0) = 0), so sample n's own input first shows in the next output.
    #[inline(always)]
    pub fn step(&mut self, a_ms2: f64) -> f64 {
        let mut y = 0.0;
        for k in 0..MODES {
            y += self.w_re[k];
        }
        for k in 0..MODES {
            let (re, im) = (self.w_re[k], self.w_im[k]);
            let (lr, li) = (self.lambda_re[k], self.lambda_im[k]);
            self.w_re[k] = (lr * re - li * im) + self.b_re[k] * a_ms2;
            self.w_im[k] = (lr * im + li * re) + self.b_im[k] * a_ms2;
        }
        y
    }

    /// Whether the state is finite (a non-finite input poisons it for good).
    pub fn is_finite(&self) -> bool {
        self.w_re.iter().chain(&self.w_im).all(|v| v.is_finite())
    }

    /// The digital filter's own frequency response at `f_hz` (z = e^{j2πf/f_s}):
    /// H_d(z) = Σ_k ½ [b_k z⁻¹/(1 − λ_k z⁻¹) + b̄_k z⁻¹/(1 − λ̄_k z⁻¹)], what [`step`](Self::step) realises.
    pub fn frequency_response(&self, f_hz: f64) -> Complex<f64> {
        let z1 = Complex::from_polar(1.0, -2.0 * PI * f_hz / self.rate.hz());
        (0..MODES)
            .map(|k| {
                let l = Complex::new(self.lambda_re[k], self.lambda_im[k]);
                let b = Complex::new(self.b_re[k], self.b_im[k]);
                (b * z1 / (1.0 - l * z1) + b.conj() * z1 / (1.0 - l.conj() * z1)) * 0.5
            })
            .sum()
    }
}
