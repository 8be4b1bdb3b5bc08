//! ISO 2631-1:1997 frequency weightings Wk, Wd, Wc: the analog definition and its digital realisation.
//!
//! Analog definition (ISO 2631-1 Annex A; parameters ISO 8041-1:2017 Table 3), s = j2πf, ω_i = 2πf_i,
//! Q1 = Q2 = 1/√2:
//! - band-limiting high-pass H_h = s² / (s² + s ω1/Q1 + ω1²)
//! - band-limiting low-pass  H_l = ω2² / (s² + s ω2/Q2 + ω2²)
//! - a–v transition          H_t = K (1 + s/ω3) / (1 + s/(Q4 ω4) + (s/ω4)²)
//! - upward step             H_s = (s² + s ω5/Q5 + ω5²) / (s² + s ω6/Q6 + ω6²)  (Wk only)
//!
//! Digital realisation: one bilinear-transformed second-order section per analog factor, each pre-warped
//! at its own frequency f_p (s = c (1 − z⁻¹)/(1 + z⁻¹), c = 2πf_p / tan(πf_p/f_s)), so the section is exact
//! at f_p. The rule for f_p:
//! - H_h at f1, H_t at f4, H_s at √(f5 f6): each section's own corner.
//! - H_l at 1.25 f2 = 125 Hz (one third-octave above its corner), not at f2. The bilinear map compresses
//!   frequency by tan(πf/f_s)/(πf/f_s) ≈ 1 + (πf/f_s)²/3; on H_t's f⁻¹ slope above f4 that is a gain deficit
//!   of 1.4 % at 80 Hz for f_s = 1 kHz when every section is pre-warped at its corner. Pre-warping the
//!   low-pass above its corner lifts its roll-off in the top band by about as much: the largest deviation
//!   from ISO 8041-1 Annex B over 0.1–80 Hz falls to 0.36 % at 1 kHz, 0.22 % at 1280 Hz, 0.1 % at 2 kHz.
//! - Fallback: a section whose f_p is at or above 0.4 f_s uses the plain bilinear map, c = 2 f_s
//!   (tan(πf_p/f_s) grows without bound as f_p → f_s/2, so a pre-warped 125 Hz or 100 Hz pole breaks near
//!   f_s = 200–300 Hz). Below f_s ≈ 312 Hz the low-pass is therefore plain bilinear; the health band is not
//!   covered there anyway (warned below 160 Hz).
//!
//! Never zero-phase: MTVV, VDV and the crest factor depend on the causal phase, and filtfilt would square
//! the magnitude.

use super::biquad::{Biquad, Sos};
use crate::recording::SampleRate;
use nalgebra::Complex;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// The ISO 2631-1 weightings this module realises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub enum Weighting {
    /// Vertical z on the seat (health, comfort, perception).
    Wk,
    /// Horizontal x and y on the seat (health, comfort, perception).
    Wd,
    /// Fore-aft x on the backrest (comfort; health guidance when the backrest is measured).
    Wc,
}

impl Weighting {
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::Wc => "Wc",
        }
    }

    /// ISO 8041-1:2017 Table 3 parameters.
    fn parameters(self) -> Parameters {
        let band = |f3_hz, f4_hz, step| Parameters {
            f1_hz: 0.4,
            f2_hz: 100.0,
            f3_hz,
            f4_hz,
            q4: 0.63,
            step,
            k: 1.0,
        };
        match self {
            Weighting::Wk => band(
                12.5,
                12.5,
                Some(Step {
                    f5_hz: 2.37,
                    q5: 0.91,
                    f6_hz: 3.35,
                    q6: 0.91,
                }),
            ),
            Weighting::Wd => band(2.0, 2.0, None),
            Weighting::Wc => band(8.0, 8.0, None),
        }
    }

    /// The analog factors H_h, H_l, H_t (and H_s), each with the frequency it is pre-warped at.
    fn analog_sections(self) -> Vec<AnalogSection> {
        let p = self.parameters();
        let w = |f_hz: f64| 2.0 * PI * f_hz;
        let (w1, w2, w3, w4) = (w(p.f1_hz), w(p.f2_hz), w(p.f3_hz), w(p.f4_hz));
        let mut sections = vec![
            AnalogSection {
                b: [1.0, 0.0, 0.0],
                a: [1.0, w1 / FRAC_1_SQRT_2, w1 * w1],
                prewarp_hz: p.f1_hz,
            },
            AnalogSection {
                b: [0.0, 0.0, w2 * w2],
                a: [1.0, w2 / FRAC_1_SQRT_2, w2 * w2],
                prewarp_hz: LOW_PASS_PREWARP_RATIO * p.f2_hz,
            },
            // (1 + s/ω3)/(1 + s/(Q4 ω4) + s²/ω4²) multiplied through by ω4²; K goes to the gain.
            AnalogSection {
                b: [0.0, w4 * w4 / w3, w4 * w4],
                a: [1.0, w4 / p.q4, w4 * w4],
                prewarp_hz: p.f4_hz,
            },
        ];
        if let Some(s) = p.step {
            let (w5, w6) = (w(s.f5_hz), w(s.f6_hz));
            sections.push(AnalogSection {
                b: [1.0, w5 / s.q5, w5 * w5],
                a: [1.0, w6 / s.q6, w6 * w6],
                prewarp_hz: (s.f5_hz * s.f6_hz).sqrt(),
            });
        }
        sections
    }
}

impl std::fmt::Display for Weighting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// H_l is pre-warped one third-octave above f2 (see the module documentation for why).
const LOW_PASS_PREWARP_RATIO: f64 = 1.25;
/// At or above this fraction of f_s a section falls back to the plain bilinear map.
const PREWARP_LIMIT_OF_FS: f64 = 0.4;

#[derive(Clone, Copy, Debug)]
struct Step {
    f5_hz: f64,
    q5: f64,
    f6_hz: f64,
    q6: f64,
}

#[derive(Clone, Copy, Debug)]
struct Parameters {
    f1_hz: f64,
    f2_hz: f64,
    f3_hz: f64,
    f4_hz: f64,
    q4: f64,
    step: Option<Step>,
    k: f64,
}

/// (b[0] s² + b[1] s + b[2]) / (a[0] s² + a[1] s + a[2]).
#[derive(Clone, Copy, Debug)]
struct AnalogSection {
    b: [f64; 3],
    a: [f64; 3],
    prewarp_hz: f64,
}

impl AnalogSection {
    fn response(&self, s: Complex<f64>) -> Complex<f64> {
        let poly = |c: &[f64; 3]| s * s * c[0] + s * c[1] + c[2];
        poly(&self.b) / poly(&self.a)
    }

    /// Bilinear transform s = c (1 − z⁻¹)/(1 + z⁻¹), normalised to a0 = 1.
    fn bilinear(&self, c: f64) -> Biquad {
        let c2 = c * c;
        let map = |p: &[f64; 3]| {
            [
                p[0] * c2 + p[1] * c + p[2],
                2.0 * (p[2] - p[0] * c2),
                p[0] * c2 - p[1] * c + p[2],
            ]
        };
        let b = map(&self.b);
        let a = map(&self.a);
        Biquad {
            b0: b[0] / a[0],
            b1: b[1] / a[0],
            b2: b[2] / a[0],
            a1: a[1] / a[0],
            a2: a[2] / a[0],
        }
    }
}

/// The analog weighting H(j2πf) of ISO 2631-1 Annex A (the definition the digital filter approximates).
pub fn analog_response(weighting: Weighting, f_hz: f64) -> Complex<f64> {
    let s = Complex::new(0.0, 2.0 * PI * f_hz);
    weighting
        .analog_sections()
        .iter()
        .fold(Complex::new(weighting.parameters().k, 0.0), |h, sec| {
            h * sec.response(s)
        })
}

/// Digital second-order sections for `weighting` at sample rate `fs` (bilinear, pre-warped per section;
/// see the module documentation for the pre-warping rule and its plain-bilinear fallback).
pub fn design(weighting: Weighting, fs: SampleRate) -> Sos {
    let fs_hz = fs.hz();
    let sections = weighting
        .analog_sections()
        .iter()
        .map(|sec| {
            let c = if sec.prewarp_hz < PREWARP_LIMIT_OF_FS * fs_hz {
                2.0 * PI * sec.prewarp_hz / (PI * sec.prewarp_hz / fs_hz).tan()
            } else {
                2.0 * fs_hz
            };
            sec.bilinear(c)
        })
        .collect();
    Sos {
        sections,
        gain: weighting.parameters().k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rate(hz: f64) -> SampleRate {
        SampleRate::new(hz).unwrap()
    }

    #[test]
    fn bilinear_is_exact_at_the_prewarp_frequency() {
        // The high-pass alone, pre-warped at f1 = 0.4 Hz: |H| = 1/√2 there for any f_s.
        let sos = design(Weighting::Wd, rate(500.0));
        let h = sos.sections[0].response(0.4, 500.0).norm();
        assert!((h - FRAC_1_SQRT_2).abs() < 1e-9, "{h}");
        // The low-pass pre-warped at 125 Hz: its analog value there, 1/√(1 + 1.25⁴).
        let h = sos.sections[1].response(125.0, 500.0).norm();
        assert!(
            (h - 1.0 / (1.0 + 1.25f64.powi(4)).sqrt()).abs() < 1e-9,
            "{h}"
        );
    }

    #[test]
    fn falls_back_to_plain_bilinear_near_nyquist_and_stays_stable() {
        for fs_hz in [20.0, 160.0, 200.0, 250.0, 312.0] {
            for w in [Weighting::Wk, Weighting::Wd, Weighting::Wc] {
                let sos = design(w, rate(fs_hz));
                for s in &sos.sections {
                    assert!(s.b0.is_finite() && s.a1.is_finite() && s.a2.is_finite());
                    // Stability triangle of a second-order denominator.
                    assert!(
                        s.a2.abs() < 1.0 && s.a1.abs() < 1.0 + s.a2,
                        "{w} {fs_hz}: {s:?}"
                    );
                }
            }
        }
        // At 200 Hz the plain map puts the low-pass zero pair at Nyquist: |H| = 0 there.
        let sos = design(Weighting::Wk, rate(200.0));
        assert!(sos.sections[1].response(100.0, 200.0).norm() < 1e-9);
    }
}
