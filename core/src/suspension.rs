//! A linear base-excited vertical seat suspension: one suspended mass on a spring and a viscous damper,
//! driven by the floor (the what-if scenario `{"seat": {"suspension": {natural_frequency_hz,
//! damping_ratio}}}`).
//!
//! Equation of motion in absolute terms, floor displacement u, mass displacement x, ω = 2π f_n:
//!   x'' = −2ζω (x' − u') − ω² (x − u).
//! With the relative coordinate z = x − u it is driven by the floor acceleration a = u'' alone:
//!   z'' = −2ζω z' − ω² z − a,   x'' = −2ζω z' − ω² z  (the seat's absolute acceleration, no direct term),
//! so the state [z, z'] has A = [[0, 1], [−ω², −2ζω]], B = [0, −1], C = [−ω², −2ζω], D = 0.
//! Closed form (e.g. Rao, *Mechanical Vibrations*, §3.6): T(jω') = (ω² + j2ζωω') / (ω² − ω'² + j2ζωω'),
//! |T(r)| = √((1 + (2ζr)²) / ((1 − r²)² + (2ζr)²)), r = f / f_n.
//!
//! Discretisation: the floor samples are joined by the Catmull-Rom cubic (the interpolating cubic whose
//! slope at sample k is (a_{k+1} − a_{k−1})/2), and the state equation is integrated exactly over each
//! sample interval for that cubic input through the matrix exponential of the augmented system
//!   dw/dτ = [[hA, hB, 0, 0, 0], [0, 0, 1, 0, 0], [0, 0, 0, 1, 0], [0, 0, 0, 0, 1], [0; 6]] w,
//! w = [z, z', q0, q1, q2, q3], τ = t/h ∈ [0, 1], where q0(τ) = c0 + c1 τ + c2 τ² + c3 τ³ is the cubic
//! (q0 = c0, q1 = c1, q2 = 2c2, q3 = 6c3 at τ = 0). This is the spine model's first-order-hold step one
//! interpolation order up: the linear hold's baseband gain is sinc²(f/f_s), 3.2 % low at f_s/10, which
//! the closed form would not match; Catmull-Rom's is 0.19 % low there (0.012 % at f_s/20), and the
//! interpolation is symmetric, so it adds no phase. The step uses a_{k+2}: the filter is for recorded
//! (offline) signals. Before the first and after the last sample the floor is held at its edge value.

use crate::recording::SampleRate;
use nalgebra::{Complex, Matrix2, SMatrix, Vector2};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Accepted natural frequencies, Hz: seat suspensions sit at 1–3 Hz, cab and chassis mounts up to ~15 Hz.
pub const NATURAL_FREQUENCY_RANGE_HZ: (f64, f64) = (0.5, 20.0);
/// Accepted damping ratios: from a nearly undamped spring to twice critical.
pub const DAMPING_RATIO_RANGE: (f64, f64) = (0.01, 2.0);

/// Why a suspension description is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SuspensionError {
    #[error(
        "natural_frequency_hz must be a finite number between {lo} and {hi} Hz, got {0}",
        lo = NATURAL_FREQUENCY_RANGE_HZ.0,
        hi = NATURAL_FREQUENCY_RANGE_HZ.1
    )]
    NaturalFrequency(f64),
    #[error(
        "damping_ratio must be a finite number between {lo} and {hi}, got {0}",
        lo = DAMPING_RATIO_RANGE.0,
        hi = DAMPING_RATIO_RANGE.1
    )]
    DampingRatio(f64),
}

/// A validated linear suspension: f_n and ζ within [`NATURAL_FREQUENCY_RANGE_HZ`] and
/// [`DAMPING_RATIO_RANGE`] once constructed (also when deserialised).
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(try_from = "SuspensionInput", into = "SuspensionInput")]
pub struct Suspension {
    /// f_n, Hz, 0.5 to 20 ([`NATURAL_FREQUENCY_RANGE_HZ`]).
    #[cfg_attr(feature = "openapi", schema(minimum = 0.5, maximum = 20.0))]
    natural_frequency_hz: f64,
    /// ζ = c / (2 √(k m)), 0.01 to 2 ([`DAMPING_RATIO_RANGE`]).
    #[cfg_attr(feature = "openapi", schema(minimum = 0.01, maximum = 2.0))]
    damping_ratio: f64,
}

/// The unvalidated, serialised form of [`Suspension`].
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SuspensionInput {
    /// f_n, Hz, 0.5 to 20.
    #[cfg_attr(feature = "openapi", schema(minimum = 0.5, maximum = 20.0))]
    pub natural_frequency_hz: f64,
    /// ζ = c / (2 √(k m)), 0.01 to 2.
    #[cfg_attr(feature = "openapi", schema(minimum = 0.01, maximum = 2.0))]
    pub damping_ratio: f64,
}

impl TryFrom<SuspensionInput> for Suspension {
    type Error = SuspensionError;
    fn try_from(input: SuspensionInput) -> Result<Self, Self::Error> {
        Self::new(input.natural_frequency_hz, input.damping_ratio)
    }
}

impl From<Suspension> for SuspensionInput {
    fn from(s: Suspension) -> Self {
        Self {
            natural_frequency_hz: s.natural_frequency_hz,
            damping_ratio: s.damping_ratio,
        }
    }
}

fn within(v: f64, (lo, hi): (f64, f64)) -> bool {
    v.is_finite() && v >= lo && v <= hi
}

impl Suspension {
    pub fn new(natural_frequency_hz: f64, damping_ratio: f64) -> Result<Self, SuspensionError> {
        if !within(natural_frequency_hz, NATURAL_FREQUENCY_RANGE_HZ) {
            return Err(SuspensionError::NaturalFrequency(natural_frequency_hz));
        }
        if !within(damping_ratio, DAMPING_RATIO_RANGE) {
            return Err(SuspensionError::DampingRatio(damping_ratio));
        }
        Ok(Self {
            natural_frequency_hz,
            damping_ratio,
        })
    }

    pub fn natural_frequency_hz(&self) -> f64 {
        self.natural_frequency_hz
    }

    pub fn damping_ratio(&self) -> f64 {
        self.damping_ratio
    }

    /// T(j2πf) = (ω² + j2ζωω') / (ω² − ω'² + j2ζωω'), ω' = 2πf: seat over floor acceleration.
    pub fn transmissibility(&self, f_hz: f64) -> Complex<f64> {
        let w = 2.0 * PI * self.natural_frequency_hz;
        let wf = 2.0 * PI * f_hz;
        let damping = 2.0 * self.damping_ratio * w * wf;
        Complex::new(w * w, damping) / Complex::new(w * w - wf * wf, damping)
    }

    /// Frequency of the maximum of |T|: f_n √(√(1 + 8ζ²) − 1) / (2ζ) (d|T|²/dr = 0), below f_n.
    pub fn peak_frequency_hz(&self) -> f64 {
        let z = self.damping_ratio;
        self.natural_frequency_hz * ((1.0 + 8.0 * z * z).sqrt() - 1.0).sqrt() / (2.0 * z)
    }

    /// The seat's absolute acceleration (m/s²) for the floor acceleration `floor_ms2` sampled at `fs`,
    /// starting at rest (z = z' = 0 at the first sample); one output per input sample.
    pub fn seat_acceleration_ms2(&self, fs: SampleRate, floor_ms2: &[f32]) -> Vec<f32> {
        let step = CubicHoldStep::new(self, fs.period_s());
        let n = floor_ms2.len();
        let at = |i: isize| -> f64 {
            let i = i.clamp(0, n as isize - 1) as usize;
            floor_ms2.get(i).map_or(0.0, |&v| f64::from(v))
        };
        let mut x = Vector2::zeros();
        let mut out = Vec::with_capacity(n);
        for k in 0..n as isize {
            out.push(step.c.dot(&x) as f32);
            x = step.phi * x
                + step.gamma[0] * at(k - 1)
                + step.gamma[1] * at(k)
                + step.gamma[2] * at(k + 1)
                + step.gamma[3] * at(k + 2);
        }
        out
    }
}

/// x_{k+1} = Φ x_k + Σ_j Γ_j a_{k−1+j} (j = 0..3) for the Catmull-Rom input; output C x_k.
struct CubicHoldStep {
    phi: Matrix2<f64>,
    gamma: [Vector2<f64>; 4],
    c: Vector2<f64>,
}

impl CubicHoldStep {
    fn new(s: &Suspension, h_s: f64) -> Self {
        let w = 2.0 * PI * s.natural_frequency_hz;
        let two_zw = 2.0 * s.damping_ratio * w;
        let mut aug = SMatrix::<f64, 6, 6>::zeros();
        aug[(0, 1)] = h_s;
        aug[(1, 0)] = -w * w * h_s;
        aug[(1, 1)] = -two_zw * h_s;
        aug[(1, 2)] = -h_s; // B = [0, −1]
        aug[(2, 3)] = 1.0;
        aug[(3, 4)] = 1.0;
        aug[(4, 5)] = 1.0;
        let e = aug.exp();
        let phi: Matrix2<f64> = e.fixed_view::<2, 2>(0, 0).into_owned();
        let col = |j: usize| Vector2::new(e[(0, j)], e[(1, j)]);
        // weights of the cubic's coefficients c0..c3 (q2 = 2 c2, q3 = 6 c3 at τ = 0)
        let (g0, g1, g2, g3) = (col(2), col(3), col(4) * 2.0, col(5) * 6.0);
        // Catmull-Rom on p_{−1}, p0, p1, p2: c0 = p0, c1 = (p1 − p_{−1})/2,
        // c2 = p_{−1} − 2.5 p0 + 2 p1 − 0.5 p2, c3 = −0.5 p_{−1} + 1.5 p0 − 1.5 p1 + 0.5 p2.
        let gamma = [
            g1 * -0.5 + g2 - g3 * 0.5,
            g0 - g2 * 2.5 + g3 * 1.5,
            g1 * 0.5 + g2 * 2.0 - g3 * 1.5,
            g2 * -0.5 + g3 * 0.5,
        ];
        Self {
            phi,
            gamma,
            c: Vector2::new(-w * w, -two_zw),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rate(hz: f64) -> SampleRate {
        SampleRate::new(hz).unwrap()
    }

    /// Complex amplitude of the steady-state response to sin(2πf t): least squares a sin + b cos over
    /// the last `tail_s` seconds, returned as b + j a relative to the input's sine (→ T).
    fn steady_state(s: &Suspension, fs_hz: f64, f_hz: f64) -> Complex<f64> {
        // transients decay as e^(−ζω t): 12 time constants, at least 20 s
        let settle_s = (12.0 / (s.damping_ratio * 2.0 * PI * s.natural_frequency_hz)).max(20.0);
        let (tail_s, n) = (10.0, ((settle_s + 10.0) * fs_hz) as usize);
        let input: Vec<f32> = (0..n)
            .map(|i| (2.0 * PI * f_hz * i as f64 / fs_hz).sin() as f32)
            .collect();
        let out = s.seat_acceleration_ms2(rate(fs_hz), &input);
        let (mut ss, mut cc, mut sc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (i, &y) in out.iter().enumerate().skip(n - (tail_s * fs_hz) as usize) {
            let ph = 2.0 * PI * f_hz * i as f64 / fs_hz;
            let (si, co, y) = (ph.sin(), ph.cos(), f64::from(y));
            ss += si * si;
            cc += co * co;
            sc += si * co;
            ys += y * si;
            yc += y * co;
        }
        let det = ss * cc - sc * sc;
        let a = (ys * cc - yc * sc) / det;
        let b = (yc * ss - ys * sc) / det;
        // y = a sin + b cos = Re/Im of T e^{jωt}: T = a + j b for input sin.
        Complex::new(a, b)
    }

    fn closed_form_modulus(r: f64, z: f64) -> f64 {
        ((1.0 + (2.0 * z * r).powi(2)) / ((1.0 - r * r).powi(2) + (2.0 * z * r).powi(2))).sqrt()
    }

    #[test]
    fn sine_steady_state_matches_the_closed_form_below_a_tenth_of_fs() {
        let fs_hz = 200.0;
        let mut worst: f64 = 0.0;
        for &z in &[0.05, 0.3, 1.0] {
            let s = Suspension::new(2.0, z).unwrap();
            for &r in &[0.25, 0.5, 0.9, 1.0, 2f64.sqrt(), 2.0, 5.0, 10.0] {
                let f_hz = r * 2.0;
                let got = steady_state(&s, fs_hz, f_hz);
                let want = s.transmissibility(f_hz);
                assert!(
                    (want.norm() / closed_form_modulus(r, z) - 1.0).abs() < 1e-12,
                    "closed forms disagree at r {r}"
                );
                let rel = (got - want).norm() / want.norm();
                worst = worst.max(rel);
                assert!(rel < 5e-3, "ζ {z} r {r}: {got} vs {want} ({rel:.2e})");
            }
        }
        eprintln!("suspension sine: worst complex relative error {worst:.2e} up to f_s/10");
    }

    #[test]
    fn dc_passes_unchanged_and_the_r_sqrt2_crossover_is_unity() {
        let s = Suspension::new(1.5, 0.3).unwrap();
        let out = s.seat_acceleration_ms2(rate(100.0), &vec![1.0; 6000]);
        assert!((f64::from(out[5999]) - 1.0).abs() < 1e-6, "{}", out[5999]);
        assert_eq!(out[0], 0.0);
        // |T(√2 f_n)| = 1 for every ζ.
        for z in [0.05, 0.5, 2.0] {
            let t = Suspension::new(1.5, z)
                .unwrap()
                .transmissibility(1.5 * 2f64.sqrt());
            assert!((t.norm() - 1.0).abs() < 1e-12);
        }
        // The peak frequency formula is the maximum of |T|.
        let p = Suspension::new(2.0, 0.3).unwrap();
        let fp = p.peak_frequency_hz();
        let m = |f: f64| p.transmissibility(f).norm();
        assert!(m(fp) > m(fp - 1e-3) && m(fp) > m(fp + 1e-3), "{fp}");
    }

    #[test]
    fn agrees_with_fine_rk4_on_a_smooth_broadband_input() {
        // Five sines (0.7–15 Hz), known analytically between samples: RK4 at h = 1/(50 f_s) on the
        // continuous input against the filter on the samples.
        let (fs_hz, duration_s) = (200.0, 20.0);
        let tones = [
            (0.7, 1.0, 0.1),
            (1.9, 0.8, 1.3),
            (3.1, 0.6, 2.0),
            (6.5, 0.5, 0.4),
            (15.0, 0.3, 2.9),
        ];
        let u = |t: f64| -> f64 {
            tones
                .iter()
                .map(|&(f, a, p)| a * (2.0 * PI * f * t + p).sin())
                .sum()
        };
        let s = Suspension::new(1.8, 0.25).unwrap();
        let n = (duration_s * fs_hz) as usize;
        let input: Vec<f32> = (0..n).map(|i| u(i as f64 / fs_hz) as f32).collect();
        let got = s.seat_acceleration_ms2(rate(fs_hz), &input);
        let w = 2.0 * PI * 1.8;
        let two_zw = 2.0 * 0.25 * w;
        let f = |t: f64, z: [f64; 2]| [z[1], -two_zw * z[1] - w * w * z[0] - u(t)];
        let sub = 50;
        let h = 1.0 / (fs_hz * sub as f64);
        let mut z = [0.0, 0.0];
        let (mut err2, mut ref2) = (0.0, 0.0);
        for (i, &g) in got.iter().enumerate() {
            let want = -w * w * z[0] - two_zw * z[1];
            // skip the first second: the filter holds the first sample before t = 0, RK4 sees u(t)
            if i as f64 >= fs_hz {
                err2 += (f64::from(g) - want).powi(2);
                ref2 += want * want;
            }
            for j in 0..sub {
                let t = i as f64 / fs_hz + j as f64 * h;
                let k1 = f(t, z);
                let k2 = f(
                    t + h / 2.0,
                    [z[0] + h / 2.0 * k1[0], z[1] + h / 2.0 * k1[1]],
                );
                let k3 = f(
                    t + h / 2.0,
                    [z[0] + h / 2.0 * k2[0], z[1] + h / 2.0 * k2[1]],
                );
                let k4 = f(t + h, [z[0] + h * k3[0], z[1] + h * k3[1]]);
                for d in 0..2 {
                    z[d] += h / 6.0 * (k1[d] + 2.0 * k2[d] + 2.0 * k3[d] + k4[d]);
                }
            }
        }
        let rel = (err2 / ref2).sqrt();
        eprintln!("suspension vs RK4: relative rms difference {rel:.2e}");
        assert!(rel < 2e-3, "{rel}");
    }

    #[test]
    fn construction_and_deserialisation_refuse_out_of_range_values() {
        assert!(Suspension::new(2.0, 0.3).is_ok());
        assert_eq!(
            Suspension::new(0.4, 0.3),
            Err(SuspensionError::NaturalFrequency(0.4))
        );
        assert_eq!(
            Suspension::new(2.0, f64::NAN).map_err(|e| e.to_string()),
            Err("damping_ratio must be a finite number between 0.01 and 2, got NaN".to_owned())
        );
        let ok: Suspension =
            serde_json::from_str(r#"{"natural_frequency_hz": 2, "damping_ratio": 0.3}"#).unwrap();
        assert_eq!(ok, Suspension::new(2.0, 0.3).unwrap());
        assert_eq!(
            serde_json::to_value(ok).unwrap(),
            serde_json::json!({"natural_frequency_hz": 2.0, "damping_ratio": 0.3})
        );
        assert!(
            serde_json::from_str::<Suspension>(
                r#"{"natural_frequency_hz": 25, "damping_ratio": 0.3}"#
            )
            .is_err()
        );
        assert!(
            serde_json::from_str::<Suspension>(
                r#"{"natural_frequency_hz": 2, "damping_ratio": 0.3, "mass": 1}"#
            )
            .is_err()
        );
    }
}
