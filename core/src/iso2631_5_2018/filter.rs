//! The clause 5.2 transfer function as a streaming digital filter: the impulse-invariant discretisation of
//! H(s) in modal (parallel first-order complex) form.
//!
//! H(s) = Σ_k [r_k/(s − p_k) + conj] (six underdamped pole pairs and their partial-fraction residues) has
//! the impulse response h(t) = Σ_k 2 Re(r_k e^{p_k t}). The filter's impulse response is T·h(nT) exactly, so
//!
//! ```text
//! H_d(e^{jωT}) = Σ_m H(j(ω + m ω_s))        (Poisson summation; h(0+) = 0 as H has relative degree 10)
//! ```
//!
//! and the only departure from the closed form is the aliasing of H above the Nyquist frequency:
//! |H_d − H| ≤ Σ_{m≠0} |H(j(ω + m ω_s))|, which H's 1/ω¹⁰ roll-off makes small. Measured over 0.1–80 Hz
//! (`core/tests/iso2631_5_2018.rs`): at 160 Hz ≤ 5.7·10⁻³ (the alias at Nyquist equals |H(80 Hz)| =
//! 0.0056) and ≤ 3·10⁻⁴ up to 50 Hz; at 200 Hz ≤ 1.3·10⁻⁴; at ≥ 320 Hz ≤ 2·10⁻⁷; from 1 kHz only the
//! f64 round-off of the coefficients is left (10⁻¹² at 1 kHz, 4·10⁻⁹ at 100 kHz). The digital gain at
//! 0 Hz is normalised to exactly 1 (a 10⁻⁵ correction at 160 Hz).
//!
//! Each mode k is one complex recursion `w_k[n+1] = λ_k w_k[n] + b_k u[n]` with λ_k = e^{p_k T}, and the
//! output `A_z[n] = Σ_k Re w_k[n]`, run as six real second-order recursions (see [`SpinalFilter`]): O(1)
//! memory, no record copy. Unlike a bilinear transform there is no frequency warping (the 420 rad/s pole
//! sits at 0.84 of Nyquist at 160 Hz), and unlike a hold equivalent no sinc droop: every pole is mapped
//! exactly by the exponential at any rate. Poles a user moves far above the record's Nyquist frequency
//! would alias: [`SpinalFilter::frequency_response`] shows by how much.

use super::constants::Constants2018;
use super::transfer::partial_fractions;
use crate::recording::SampleRate;
use nalgebra::Complex;
use std::f64::consts::PI;

/// Number of modes (one per pole pair).
const MODES: usize = 6;

/// Streaming realisation of H at one sample rate, started from rest.
///
/// Mode k's output v_k = Re w_k, with `w_k[n+1] = λ_k w_k[n] + b_k u[n]`, runs as the real recursion
/// `v_k[n+1] = a1_k v_k[n] − a2_k v_k[n−1] + c0_k u[n] + c1_k u[n−1]` (a1 = 2 Re λ, a2 = |λ|², c0 = Re b,
/// c1 = −Re(b λ̄)): the same filter, but 4 multiplies and one multiply-add on the sample-to-sample chain
/// instead of a complex multiply-add.
#[derive(Clone, Debug, PartialEq)]
pub struct SpinalFilter {
    rate: SampleRate,
    a1: [f64; MODES],
    a2: [f64; MODES],
    c0: [f64; MODES],
    c1: [f64; MODES],
    /// `v_k[n]` and `v_k[n−1]`.
    v: [f64; MODES],
    v_prev: [f64; MODES],
    /// `u[n−1]`.
    u_prev: f64,
}

impl SpinalFilter {
    /// The impulse-invariant filter of the clause 5.2 H at `rate`, with unity gain at 0 Hz, at rest.
    pub fn new(rate: SampleRate, constants: &Constants2018) -> Self {
        let t_s = rate.period_s();
        let modes = partial_fractions(&constants.values().transfer_function);
        // b_k = 2 T r_k λ_k: the pair's impulse response T (r λ^n+1 + r̄ λ̄^n+1) = Re(b λ^n), n ≥ 0.
        let lambda = modes.map(|(p, _)| (p * t_s).exp());
        let b: [Complex<f64>; MODES] =
            std::array::from_fn(|k| modes[k].1 * lambda[k] * (2.0 * t_s));
        let a1 = lambda.map(|l| 2.0 * l.re);
        let a2 = lambda.map(|l| l.norm_sqr());
        let c0 = b.map(|v| v.re);
        let c1: [f64; MODES] = std::array::from_fn(|k| -(b[k] * lambda[k].conj()).re);
        // Digital gain at 0 Hz, Σ_k (c0 + c1)/(1 − a1 + a2) ≈ 1 + Σ_{m≠0} H(j m ω_s): normalised to 1.
        let dc: f64 = (0..MODES)
            .map(|k| (c0[k] + c1[k]) / (1.0 - a1[k] + a2[k]))
            .sum();
        Self {
            rate,
            a1,
            a2,
            c0: c0.map(|c| c / dc),
            c1: c1.map(|c| c / dc),
            v: [0.0; MODES],
            v_prev: [0.0; MODES],
            u_prev: 0.0,
        }
    }

    pub fn rate(&self) -> SampleRate {
        self.rate
    }

    /// `A_z[n]` from the past inputs, then takes the seat sample `a_z[n]` (m/s²): the response is strictly
    /// causal (h(0) = 0), so sample n's own input first shows in the next output.
    #[inline(always)]
    pub fn step(&mut self, a_ms2: f64) -> f64 {
        let v = &self.v;
        let y = ((v[0] + v[1]) + (v[2] + v[3])) + (v[4] + v[5]);
        for k in 0..MODES {
            let forced =
                (self.c0[k] * a_ms2 + self.c1[k] * self.u_prev) - self.a2[k] * self.v_prev[k];
            let next = self.a1[k] * self.v[k] + forced;
            self.v_prev[k] = self.v[k];
            self.v[k] = next;
        }
        self.u_prev = a_ms2;
        y
    }

    /// Whether the state is finite (a non-finite input poisons it for good).
    pub fn is_finite(&self) -> bool {
        self.v.iter().chain(&self.v_prev).all(|v| v.is_finite()) && self.u_prev.is_finite()
    }

    /// The digital filter's own frequency response at `f_hz` (z = e^{j2πf/f_s}), from the coefficients
    /// [`step`](Self::step) runs: H_d(z) = Σ_k z⁻¹ (c0_k + c1_k z⁻¹) / (1 − a1_k z⁻¹ + a2_k z⁻²).
    pub fn frequency_response(&self, f_hz: f64) -> Complex<f64> {
        let z1 = Complex::from_polar(1.0, -2.0 * PI * f_hz / self.rate.hz());
        (0..MODES)
            .map(|k| {
                z1 * (self.c0[k] + z1 * self.c1[k]) / (1.0 - z1 * self.a1[k] + z1 * z1 * self.a2[k])
            })
            .sum()
    }
}
