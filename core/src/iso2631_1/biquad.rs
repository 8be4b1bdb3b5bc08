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

    /// A fixed-length filter over this cascade (fully unrolled inner loop), started from rest; None unless
    /// the cascade has exactly `N` sections.
    pub fn fixed_filter<const N: usize>(&self) -> Option<FixedSosFilter<N>> {
        Some(FixedSosFilter {
            c: self.sections.as_slice().try_into().ok()?,
            s: [[0.0; 2]; N],
            gain: self.gain,
        })
    }

    /// Two channels through the same fixed-length cascade in lock-step (x and y share Wd), so each
    /// operation works on both lanes at once (packed SSE2); None unless the cascade has exactly `N` sections.
    pub fn paired_filter<const N: usize>(&self) -> Option<PairedSosFilter<N>> {
        Some(PairedSosFilter {
            c: self.sections.as_slice().try_into().ok()?,
            s: [[[0.0; 2]; 2]; N],
            gain: self.gain,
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

/// A causal filter fed one sample at a time, in order.
pub trait Filter {
    fn step(&mut self, x: f64) -> f64;
}

/// Running state of an [`Sos`] with a compile-time number of sections: the section loop unrolls and
/// needs no bounds checks, which the 28.8 M-sample hot loop of an 8-hour record wants.
#[derive(Clone, Debug)]
pub struct FixedSosFilter<const N: usize> {
    c: [Biquad; N],
    s: [[f64; 2]; N],
    gain: f64,
}

impl<const N: usize> Filter for FixedSosFilter<N> {
    /// Transposed DF-II, as [`SosFilter::step`].
    #[inline(always)]
    fn step(&mut self, x: f64) -> f64 {
        let mut v = x * self.gain;
        for (c, s) in self.c.iter().zip(self.s.iter_mut()) {
            let y = c.b0 * v + s[0];
            // (b1 v + s2) does not wait for y: the loop-carried path s1 → y → s1 is three operations, not four.
            s[0] = (c.b1 * v + s[1]) - c.a1 * y;
            s[1] = c.b2 * v - c.a2 * y;
            v = y;
        }
        v
    }
}

/// Two causal filters fed in lock-step, one sample per lane.
pub trait PairFilter {
    fn step2(&mut self, x: [f64; 2]) -> [f64; 2];
}

impl<F: Filter> PairFilter for [F; 2] {
    #[inline(always)]
    fn step2(&mut self, x: [f64; 2]) -> [f64; 2] {
        let [a, b] = self;
        [a.step(x[0]), b.step(x[1])]
    }
}

/// Two channels through one cascade of `N` sections; state `s[section][s1|s2][lane]`.
#[derive(Clone, Debug)]
pub struct PairedSosFilter<const N: usize> {
    c: [Biquad; N],
    s: [[[f64; 2]; 2]; N],
    gain: f64,
}

impl<const N: usize> PairFilter for PairedSosFilter<N> {
    /// Transposed DF-II on both lanes, as [`SosFilter::step`].
    #[inline(always)]
    fn step2(&mut self, x: [f64; 2]) -> [f64; 2] {
        let mut v = [x[0] * self.gain, x[1] * self.gain];
        for (c, s) in self.c.iter().zip(self.s.iter_mut()) {
            let y = [c.b0 * v[0] + s[0][0], c.b0 * v[1] + s[0][1]];
            s[0] = [
                (c.b1 * v[0] + s[1][0]) - c.a1 * y[0],
                (c.b1 * v[1] + s[1][1]) - c.a1 * y[1],
            ];
            s[1] = [c.b2 * v[0] - c.a2 * y[0], c.b2 * v[1] - c.a2 * y[1]];
            v = y;
        }
        v
    }
}

impl Filter for SosFilter {
    #[inline(always)]
    fn step(&mut self, x: f64) -> f64 {
        SosFilter::step(self, x)
    }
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
            s.s1 = (s.c.b1 * v + s.s2) - s.c.a1 * y;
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

    #[test]
    fn fixed_and_dynamic_filters_agree() {
        let sos = Sos {
            sections: vec![
                Biquad {
                    b0: 0.2,
                    b1: 0.4,
                    b2: 0.2,
                    a1: -0.9,
                    a2: 0.3,
                },
                Biquad {
                    b0: 1.0,
                    b1: -2.0,
                    b2: 1.0,
                    a1: -1.8,
                    a2: 0.82,
                },
            ],
            gain: 1.5,
        };
        assert!(sos.fixed_filter::<3>().is_none());
        assert!(sos.paired_filter::<1>().is_none());
        let (mut fixed, mut dynamic) = (sos.fixed_filter::<2>().unwrap(), sos.filter());
        let (mut paired, mut other) = (sos.paired_filter::<2>().unwrap(), sos.filter());
        for i in 0..100 {
            let x = ((i * 7919) % 13) as f64 - 6.0;
            let y = Filter::step(&mut fixed, x);
            assert_eq!(y, dynamic.step(x));
            assert_eq!(paired.step2([x, -2.0 * x]), [y, other.step(-2.0 * x)]);
        }
    }
}
