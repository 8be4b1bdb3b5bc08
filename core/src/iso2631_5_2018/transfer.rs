//! ISO 2631-5:2018 clause 5.2: the seat-to-spine transfer function H(jω) in closed form, and its poles and
//! partial-fraction residues (the input of the time-domain realisation in [`filter`](super::filter)).

use super::constants::{Constants2018, QuadraticTerm, TransferFunctionConstants};
use nalgebra::Complex;
use std::f64::consts::PI;

/// 1 + 2ζ (s/ω_n) + (s/ω_n)² at s.
fn quadratic(term: &QuadraticTerm, s: Complex<f64>) -> Complex<f64> {
    let x = s / term.omega_rad_s;
    1.0 + x * (2.0 * term.zeta) + x * x
}

/// H(s) = (1 + 2ζ₀ s/ω₀ + (s/ω₀)²) / Π_k (1 + 2ζ_k s/ω_k + (s/ω_k)²).
fn response_at(tf: &TransferFunctionConstants, s: Complex<f64>) -> Complex<f64> {
    tf.poles
        .iter()
        .fold(quadratic(&tf.zero, s), |h, pole| h / quadratic(pole, s))
}

/// ISO 2631-5:2018 clause 5.2, Formula 1:
/// H(jω) = (1 + 2ζ₀ (jω/ω₀) + (jω/ω₀)²) / Π_{k=1..6} (1 + 2ζ_k (jω/ω_k) + (jω/ω_k)²), ω = 2π f.
///
/// Gain |H| and phase arg H of the seat-to-spine response at `f_hz`; H(0) = 1.
pub fn closed_form_response(f_hz: f64, constants: &Constants2018) -> Complex<f64> {
    response_at(
        &constants.values().transfer_function,
        Complex::new(0.0, 2.0 * PI * f_hz),
    )
}

/// The pole of each quadratic in the upper half plane, p = ω_n (−ζ + j √(1 − ζ²)), rad/s (0 < ζ < 1).
pub(super) fn upper_poles(tf: &TransferFunctionConstants) -> [Complex<f64>; 6] {
    tf.poles
        .map(|t| Complex::new(-t.zeta, (1.0 - t.zeta * t.zeta).sqrt()) * t.omega_rad_s)
}

/// H(s) = Σ_k [r_k / (s − p_k) + r̄_k / (s − p̄_k)] over the six upper poles p_k: returns (p_k, r_k).
///
/// r_k = N(p_k) Π_m ω_m² / Π_{q ≠ p_k} (p_k − q), with N(s) = (s² + 2ζ₀ω₀ s + ω₀²)/ω₀² and q running over
/// the other eleven poles. H is strictly proper (degree 2 over 12), so there is no direct term.
pub(super) fn partial_fractions(
    tf: &TransferFunctionConstants,
) -> [(Complex<f64>, Complex<f64>); 6] {
    let poles = upper_poles(tf);
    let gain: f64 = tf.poles.iter().map(|t| t.omega_rad_s.powi(2)).product();
    poles.map(|p| {
        let numerator = quadratic(&tf.zero, p) * gain;
        let denominator = poles.iter().fold(Complex::new(1.0, 0.0), |d, &q| {
            let d = d * (p - q.conj());
            if q == p { d } else { d * (p - q) }
        });
        (p, numerator / denominator)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partial_fractions_sum_to_the_closed_form() {
        let c = Constants2018::default();
        let tf = &c.values().transfer_function;
        let pf = partial_fractions(tf);
        for f_hz in [0.0, 0.3, 4.9, 20.0, 66.0, 300.0] {
            let s = Complex::new(0.0, 2.0 * PI * f_hz);
            let sum: Complex<f64> = pf
                .iter()
                .map(|&(p, r)| r / (s - p) + r.conj() / (s - p.conj()))
                .sum();
            let h = closed_form_response(f_hz, &c);
            assert!((sum - h).norm() < 1e-11, "{f_hz} Hz: {sum} vs {h}");
        }
        // h(0+) = Σ 2 Re r_k = 0: relative degree 10.
        let h0: f64 = pf.iter().map(|&(_, r)| 2.0 * r.re).sum();
        let scale: f64 = pf.iter().map(|&(_, r)| r.norm()).sum();
        assert!(h0.abs() < 1e-12 * scale, "h(0+) = {h0}");
    }
}
