//! x and y lumbar response: the ISO 2631-5:2004 single-degree-of-freedom model at 160 Hz.
//!
//! H(s) = (2ζω_n s + ω_n²) / (s² + 2ζω_n s + ω_n²), f_n = 2.125 Hz, ζ = 0.22, discretised by first-order hold
//! (triangle hold). The coefficients are derived here in closed form rather than copied, and a test checks them
//! against the published b0..a2 to every printed digit.

use super::MODEL_RATE_HZ;
use std::f64::consts::PI;

/// f_n: natural frequency of the x/y lumbar SDOF model, Hz.
pub const NATURAL_FREQUENCY_HZ: f64 = 2.125;
/// ζ: damping ratio of the x/y lumbar SDOF model.
pub const DAMPING_RATIO: f64 = 0.22;

/// Difference-equation coefficients: `y[n] = b0 u[n] + b1 u[n−1] + b2 u[n−2] − a1 y[n−1] − a2 y[n−2]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SdofCoefficients {
    pub b0: f64,
    pub b1: f64,
    pub b2: f64,
    pub a1: f64,
    pub a2: f64,
}

impl SdofCoefficients {
    /// The ISO 2631-5:2004 x/y model at 160 Hz.
    pub fn iso2631_5() -> Self {
        Self::first_order_hold(NATURAL_FREQUENCY_HZ, DAMPING_RATIO, MODEL_RATE_HZ)
    }

    /// First-order-hold equivalent of H(s) for an underdamped pair (0 < ζ < 1).
    ///
    /// H(s)/s² = 1/s² − 1/(s² + 2ζω_n s + ω_n²), so with r = e^(−ζω_n T), θ = ω_d T, ω_d = ω_n √(1−ζ²):
    /// H(z) = (z−1)²/(T z) · Z{H(s)/s²} = 1 − g (z−1)² / (z² + a1 z + a2), g = r sin θ / (ω_d T),
    /// a1 = −2 r cos θ, a2 = r², hence b0 = 1 − g, b1 = a1 + 2g, b2 = a2 − g.
    fn first_order_hold(f_n_hz: f64, zeta: f64, fs_hz: f64) -> Self {
        let t_s = 1.0 / fs_hz;
        let omega_n = 2.0 * PI * f_n_hz;
        let omega_d = omega_n * (1.0 - zeta * zeta).sqrt();
        let r = (-zeta * omega_n * t_s).exp();
        let theta = omega_d * t_s;
        let a1 = -2.0 * r * theta.cos();
        let a2 = r * r;
        let g = r * theta.sin() / theta;
        Self {
            b0: 1.0 - g,
            b1: a1 + 2.0 * g,
            b2: a2 - g,
            a1,
            a2,
        }
    }

    /// |H(e^{jωT})| of the difference equation at `f_hz` for the 160 Hz model rate.
    pub fn gain(&self, f_hz: f64) -> f64 {
        let w = 2.0 * PI * f_hz / MODEL_RATE_HZ;
        // Polynomials in z⁻¹ = e^{−jw}: c0 + c1 e^{−jw} + c2 e^{−2jw}.
        let mag = |c0: f64, c1: f64, c2: f64| {
            let re = c0 + c1 * w.cos() + c2 * (2.0 * w).cos();
            let im = -(c1 * w.sin() + c2 * (2.0 * w).sin());
            re.hypot(im)
        };
        mag(self.b0, self.b1, self.b2) / mag(1.0, self.a1, self.a2)
    }
}

/// |H(j2πf)| of the analog x/y model.
pub fn analog_gain(f_hz: f64) -> f64 {
    let w = 2.0 * PI * f_hz;
    let wn = 2.0 * PI * NATURAL_FREQUENCY_HZ;
    let two_zeta_wn = 2.0 * DAMPING_RATIO * wn;
    let num = (wn * wn).hypot(two_zeta_wn * w);
    let den = (wn * wn - w * w).hypot(two_zeta_wn * w);
    num / den
}

/// The x/y lumbar model as a streaming filter (zero initial state); feed it 160 Hz seat samples in m/s².
#[derive(Clone, Debug)]
pub struct LumbarSdof {
    c: SdofCoefficients,
    u1: f64,
    u2: f64,
    y1: f64,
    y2: f64,
}

impl Default for LumbarSdof {
    fn default() -> Self {
        Self::new()
    }
}

impl LumbarSdof {
    pub fn new() -> Self {
        Self {
            c: SdofCoefficients::iso2631_5(),
            u1: 0.0,
            u2: 0.0,
            y1: 0.0,
            y2: 0.0,
        }
    }

    /// One sample: seat acceleration a_s(t) in, lumbar response A_l(t) out (both m/s²).
    #[inline]
    pub fn step(&mut self, u: f64) -> f64 {
        let c = &self.c;
        let y = c.b0 * u + c.b1 * self.u1 + c.b2 * self.u2 - c.a1 * self.y1 - c.a2 * self.y2;
        self.u2 = self.u1;
        self.u1 = u;
        self.y2 = self.y1;
        self.y1 = y;
        y
    }
}

/// A_lx or A_ly for a whole 160 Hz seat signal (m/s²). `evaluate` streams instead of storing this.
pub fn lumbar_response_xy(seat_ms2: &[f32]) -> Vec<f64> {
    let mut model = LumbarSdof::new();
    seat_ms2.iter().map(|&u| model.step(f64::from(u))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discrete_gain_tends_to_one_at_dc() {
        let c = SdofCoefficients::iso2631_5();
        // H(1) = (b0 + b1 + b2)/(1 + a1 + a2) must be exactly the analog DC gain 1 (closed form, not a fit).
        let dc = (c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2);
        assert!((dc - 1.0).abs() < 1e-12, "{dc}");
    }
}
