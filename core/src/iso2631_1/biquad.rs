//! Streaming second-order sections in f64, transposed direct form II.
//!
//! Transposed DF-II keeps two state values per section and is the form with the best round-off behaviour
//! for low-frequency poles in f64 (the 0.4 Hz high-pass sits at z ≈ 1 − 2.5·10⁻³ at 1 kHz).

use nalgebra::Complex;

/// One section H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²), normalised so that a0 = 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biquad {
    pub b0: f64,
    pub b1: f64,
    pub b2: f64,
    pub a1: f64,
    pub a2: f64,
}

impl Biquad {
    /// The identity section (passes the signal unchanged).
    pub const IDENTITY: Biquad = Biquad {
        b0: 1.0,
        b1: 0.0,
        b2: 0.0,
        a1: 0.0,
        a2: 0.0,
    };

    /// H(e^{jωT}) at `f_hz` for sample rate `fs_hz`.
    pub fn response(&self, f_hz: f64, fs_hz: f64) -> Complex<f64> {
        let z1 = Complex::from_polar(1.0, -2.0 * std::f64::consts::PI * f_hz / fs_hz);
        let z2 = z1 * z1;
        (self.b0 + z1 * self.b1 + z2 * self.b2) / (1.0 + z1 * self.a1 + z2 * self.a2)
    }
}

/// A cascade of second-order sections with an overall gain: H(z) = gain · Π H_i(z).
#[derive(Clone, Debug, PartialEq)]
pub struct Sos {
    pub sections: Vec<Biquad>,
    pub gain: f64,
}

impl Sos {
    /// H(e^{jωT}) of the whole cascade at `f_hz` for sample rate `fs_hz`.
    pub fn response(&self, f_hz: f64, fs_hz: f64) -> Complex<f64> {
        self.sections
            .iter()
            .fold(Complex::new(self.gain, 0.0), |h, s| {
                h * s.response(f_hz, fs_hz)
            })
    }

    /// A filter over this cascade, started from rest (zero state).
    pub fn filter(&self) -> SosFilter {
        SosFilter {
            sections: self
                .sections
                .iter()
                .map(|&coefficients| Section {
                    c: coefficients,
                    s1: 0.0,
                    s2: 0.0,
                })
                .collect(),
            gain: self.gain,
        }
    }
}

#[derive(Clone, Debug)]
struct Section {
    c: Biquad,
    s1: f64,
    s2: f64,
}

/// Running state of an [`Sos`]: feed samples one at a time, in order.
#[derive(Clone, Debug)]
pub struct SosFilter {
    sections: Vec<Section>,
    gain: f64,
}

impl SosFilter {
    /// Filters one sample (transposed DF-II: y = b0 x + s1; s1 ← b1 x − a1 y + s2; s2 ← b2 x − a2 y).
    #[inline(always)]
    pub fn step(&mut self, x: f64) -> f64 {
        let mut v = x * self.gain;
        for s in self.sections.iter_mut() {
            let y = s.c.b0 * v + s.s1;
            s.s1 = s.c.b1 * v - s.c.a1 * y + s.s2;
            s.s2 = s.c.b2 * v - s.c.a2 * y;
            v = y;
        }
        v
    }

    /// Filters a whole slice (convenience for tests and short signals).
    pub fn run(&mut self, input: &[f64]) -> Vec<f64> {
        input.iter().map(|&x| self.step(x)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_order_average_has_the_closed_form_response() {
        // y_n = (x_n + x_{n-1}) / 2: |H| = |cos(ωT/2)|, zero at Nyquist.
        let avg = Biquad {
            b0: 0.5,
            b1: 0.5,
            b2: 0.0,
            a1: 0.0,
            a2: 0.0,
        };
        let h = avg.response(25.0, 100.0);
        assert!((h.norm() - (std::f64::consts::PI / 4.0).cos()).abs() < 1e-12);
        let mut f = Sos {
            sections: vec![avg],
            gain: 2.0,
        }
        .filter();
        assert_eq!(f.run(&[1.0, 0.0, 3.0]), vec![1.0, 1.0, 3.0]);
    }

    #[test]
    fn recursive_section_matches_its_difference_equation() {
        // y_n = x_n + 0.5 y_{n-1}: impulse response 1, 0.5, 0.25, …
        let mut f = Sos {
            sections: vec![Biquad {
                a1: -0.5,
                ..Biquad::IDENTITY
            }],
            gain: 1.0,
        }
        .filter();
        assert_eq!(f.run(&[1.0, 0.0, 0.0, 0.0]), vec![1.0, 0.5, 0.25, 0.125]);
    }
}
