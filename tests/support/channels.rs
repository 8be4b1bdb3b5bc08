//! A synthetic measurement with seat, floor and head channels whose answers are known in closed form.
//!
//! - The floor is a multisine: tones every 0.1 Hz from 0.3 to 25 Hz with seeded random phases (vertical
//!   amplitude `FLOOR_Z_AMP` each, horizontal a tenth of it), plus a few half-sine shocks on z.
//! - The seat is the floor through a base-excited suspension (natural frequency `f_n`, damping ratio ζ),
//!   integrated here with classical RK4 at 20 sub-steps per sample: a second method, independent of the
//!   service's discretisation. Seat x and y are the floor's.
//! - The head is the 4-body model's prediction from the seat signal plus Gaussian noise of r.m.s.
//!   `noise_rms_ms2` (seeded).
//!
//! Closed forms: |T(f)| = √((1 + (2ζr)²)/((1 − r²)² + (2ζr)²)), r = f/f_n; the Wk-weighted r.m.s. of a
//! multisine is √(Σ A_i²/2 · |W_k(f_i)|²) (with |T(f_i)|² for the seat).

#![allow(dead_code)]

use spinedose_core::iso2631_1::{Weighting, analog_response};
use std::f64::consts::PI;

/// Each floor tone's vertical amplitude, m/s².
pub const FLOOR_Z_AMP: f64 = 0.08;

pub struct Measurement {
    pub rate_hz: f64,
    /// x, y, z.
    pub seat: [Vec<f64>; 3],
    pub floor: [Vec<f64>; 3],
    pub head_z: Vec<f64>,
    pub tones_hz: Vec<f64>,
}

/// A small deterministic generator (SplitMix64): reproducible without a dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(1e-300);
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}

/// |T(f)| of the base-excited suspension, closed form.
pub fn suspension_modulus(f_hz: f64, f_n: f64, zeta: f64) -> f64 {
    let r = f_hz / f_n;
    let c = (2.0 * zeta * r).powi(2);
    ((1.0 + c) / ((1.0 - r * r).powi(2) + c)).sqrt()
}

/// The frequency of the modulus' peak: f_n · √(√(1 + 8ζ²) − 1) / (2ζ).
pub fn suspension_peak_hz(f_n: f64, zeta: f64) -> f64 {
    f_n * ((1.0 + 8.0 * zeta * zeta).sqrt() - 1.0).sqrt() / (2.0 * zeta)
}

/// Wk-weighted r.m.s. of the floor's vertical multisine through `through` (1 for the floor itself).
pub fn weighted_rms_closed_form(tones_hz: &[f64], through: impl Fn(f64) -> f64) -> f64 {
    tones_hz
        .iter()
        .map(|&f| {
            let w = analog_response(Weighting::Wk, f).norm();
            FLOOR_Z_AMP * FLOOR_Z_AMP / 2.0 * (w * through(f)).powi(2)
        })
        .sum::<f64>()
        .sqrt()
}

/// The seat's absolute acceleration through the suspension, by RK4 on y = x − u (relative motion) with
/// y'' = −2ζω y' − ω² y − u'' and the absolute acceleration a = −2ζω y' − ω² y; u'' linear between samples.
fn suspend(floor: &[f64], rate_hz: f64, f_n: f64, zeta: f64) -> Vec<f64> {
    let w = 2.0 * PI * f_n;
    let sub = 20;
    let h = 1.0 / (rate_hz * sub as f64);
    let deriv = |y: f64, v: f64, u: f64| (v, -2.0 * zeta * w * v - w * w * y - u);
    let (mut y, mut v) = (0.0f64, 0.0f64);
    let mut out = Vec::with_capacity(floor.len());
    for k in 0..floor.len() {
        out.push(-2.0 * zeta * w * v - w * w * y);
        let (u0, u1) = (floor[k], *floor.get(k + 1).unwrap_or(&floor[k]));
        for j in 0..sub {
            let at = |s: f64| u0 + (u1 - u0) * (j as f64 + s) / sub as f64;
            let (k1y, k1v) = deriv(y, v, at(0.0));
            let (k2y, k2v) = deriv(y + h / 2.0 * k1y, v + h / 2.0 * k1v, at(0.5));
            let (k3y, k3v) = deriv(y + h / 2.0 * k2y, v + h / 2.0 * k2v, at(0.5));
            let (k4y, k4v) = deriv(y + h * k3y, v + h * k3v, at(1.0));
            y += h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
    }
    out
}

/// The measurement: `seconds` at `rate_hz` through a suspension of `f_n` Hz and damping `zeta`, the head
/// from `head_of(seat_z)` plus noise of r.m.s. `noise_rms_ms2`. `shocks` adds half-sine bumps on z.
pub fn measurement(
    seconds: f64,
    rate_hz: f64,
    f_n: f64,
    zeta: f64,
    noise_rms_ms2: f64,
    shocks: bool,
    head_of: impl Fn(&[f32], f64) -> Vec<f32>,
) -> Measurement {
    let n = (seconds * rate_hz) as usize;
    let mut rng = Rng::new(0x5EA7);
    let tones_hz: Vec<f64> = (3..=250).map(|k| k as f64 * 0.1).collect();
    let mut floor = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    for (axis, amp) in [
        (0, FLOOR_Z_AMP / 10.0),
        (1, FLOOR_Z_AMP / 10.0),
        (2, FLOOR_Z_AMP),
    ] {
        for &f in &tones_hz {
            let phase = 2.0 * PI * rng.uniform();
            let step = 2.0 * PI * f / rate_hz;
            for (i, s) in floor[axis].iter_mut().enumerate() {
                *s += amp * (step * i as f64 + phase).sin();
            }
        }
    }
    if shocks {
        // A 0.1 s half-sine of 6 m/s² every 20 s: peaks for ISO 2631-5.
        let width = (0.1 * rate_hz) as usize;
        for start in (0..n).step_by((20.0 * rate_hz) as usize).skip(1) {
            for j in 0..width.min(n - start) {
                floor[2][start + j] += 6.0 * (PI * j as f64 / width as f64).sin();
            }
        }
    }
    let seat_z = suspend(&floor[2], rate_hz, f_n, zeta);
    let mean = seat_z.iter().sum::<f64>() / n as f64;
    let seat_z: Vec<f64> = seat_z.iter().map(|v| v - mean).collect();
    let seat_z32: Vec<f32> = seat_z.iter().map(|&v| v as f32).collect();
    let predicted = head_of(&seat_z32, rate_hz);
    let head_z = predicted
        .iter()
        .map(|&p| f64::from(p) + noise_rms_ms2 * rng.normal())
        .collect();
    Measurement {
        rate_hz,
        seat: [floor[0].clone(), floor[1].clone(), seat_z],
        floor,
        head_z,
        tones_hz,
    }
}

impl Measurement {
    /// `t,x,y,z,floor_x,floor_y,floor_z[,head_z]` with the floor's gravity on floor_z and the seat's on z
    /// (DC-coupled sensors: the assessment removes both means).
    pub fn csv(&self, with_head: bool, with_floor: bool) -> String {
        let mut text = String::from("t,x,y,z");
        if with_floor {
            text.push_str(",floor_x,floor_y,floor_z");
        }
        if with_head {
            text.push_str(",head_z");
        }
        text.push('\n');
        for i in 0..self.head_z.len() {
            use std::fmt::Write;
            let _ = write!(
                text,
                "{:.6},{:.6},{:.6},{:.6}",
                i as f64 / self.rate_hz,
                self.seat[0][i],
                self.seat[1][i],
                self.seat[2][i] + 9.80665
            );
            if with_floor {
                let _ = write!(
                    text,
                    ",{:.6},{:.6},{:.6}",
                    self.floor[0][i],
                    self.floor[1][i],
                    self.floor[2][i] + 9.80665
                );
            }
            if with_head {
                let _ = write!(text, ",{:.6}", self.head_z[i]);
            }
            text.push('\n');
        }
        text
    }
}
