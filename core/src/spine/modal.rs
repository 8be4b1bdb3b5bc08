//! Modes of the model: undamped natural frequencies eig(K, M) and the poles of A.
//!
//! Two of the default model's four modes are over-damped, so the complex pole pairs (f_n, ζ) and the real
//! poles are reported separately from the undamped frequencies.

use super::ModelParams;
use super::model::{StateSpace, chain_matrix};
use nalgebra::{Complex, SMatrix, SymmetricEigen, linalg::Schur};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A complex-conjugate pole pair s = −ζω_n ± jω_n√(1−ζ²).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ComplexPole {
    /// f_n = |s| / 2π, Hz.
    pub f_n_hz: f64,
    /// ζ = −Re(s) / |s|.
    pub zeta: f64,
}

/// The poles of A: conjugate pairs (one entry per pair, by f_n) and real poles (s⁻¹, ascending |s|).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Poles {
    pub complex: Vec<ComplexPole>,
    pub real_s: Vec<f64>,
}

/// Modal summary of a parameter set.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Modal {
    /// √eig(K, M) / 2π, ascending, Hz.
    pub natural_frequencies_hz: Vec<f64>,
    pub poles: Poles,
}

const SCHUR_MAX_ITER: usize = 10_000;

/// The eight eigenvalues of A (None if the QR iteration does not converge).
pub(crate) fn poles(p: &ModelParams) -> Option<[Complex<f64>; 8]> {
    let ss = StateSpace::new(p);
    let schur = Schur::try_new(ss.a, f64::EPSILON, SCHUR_MAX_ITER)?;
    let ev = schur.complex_eigenvalues();
    Some(std::array::from_fn(|i| ev[i]))
}

/// Undamped natural frequencies: eig(K, M) via the symmetric M^{-1/2} K M^{-1/2}.
pub fn natural_frequencies_hz(p: &ModelParams) -> Vec<f64> {
    let m = p.masses_kg();
    let k = chain_matrix(p.k_n_m());
    let s = SMatrix::<f64, 4, 4>::from_fn(|i, j| k[(i, j)] / (m[i] * m[j]).sqrt());
    let Some(eig) = SymmetricEigen::try_new(s, f64::EPSILON, SCHUR_MAX_ITER) else {
        return Vec::new();
    };
    let mut f: Vec<f64> = eig
        .eigenvalues
        .iter()
        .map(|&w2| w2.max(0.0).sqrt() / (2.0 * PI))
        .collect();
    f.sort_by(f64::total_cmp);
    f
}

/// Natural frequencies and poles of a parameter set.
pub fn modal(params: &ModelParams) -> Modal {
    let mut out = Modal {
        natural_frequencies_hz: natural_frequencies_hz(params),
        poles: Poles::default(),
    };
    let Some(ev) = poles(params) else {
        return out;
    };
    for s in ev {
        let w = s.norm();
        // a pair shows up twice; keep the upper half-plane member
        if s.im.abs() > 1e-9 * (1.0 + w) {
            if s.im > 0.0 {
                out.poles.complex.push(ComplexPole {
                    f_n_hz: w / (2.0 * PI),
                    zeta: -s.re / w,
                });
            }
        } else {
            out.poles.real_s.push(s.re);
        }
    }
    out.poles
        .complex
        .sort_by(|a, b| a.f_n_hz.total_cmp(&b.f_n_hz));
    out.poles.real_s.sort_by(|a, b| b.total_cmp(a));
    out
}
