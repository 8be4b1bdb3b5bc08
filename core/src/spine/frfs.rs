//! Frequency responses per unit seat acceleration, for validation against human data and for plots.
//!
//! Y(ω) = −(K + jωC − ω²M)⁻¹ M·1 (relative displacement per unit a_s);
//! transmissibility T_i = 1 − ω² Y_i (seat-to-head is T_3); apparent mass AM = F_0/a_s = −(k0 + jωc0) Y_0;
//! L5/S1 force per unit acceleration = (k1 + jωc1)(Y_0 − Y_1).

use super::ModelParams;
use super::model::chain_matrix;
use nalgebra::{Complex, SMatrix, SVector};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

type C64 = Complex<f64>;

/// Complex responses at one frequency (NaN everywhere if the dynamic stiffness is singular).
#[derive(Clone, Debug, PartialEq)]
pub struct Frf {
    pub f_hz: f64,
    /// T_i = Z_i'' / A_s, bottom-up.
    pub transmissibility: [C64; 4],
    /// T_3, seat to head.
    pub transmissibility_head: C64,
    /// F_0 / A_s, kg (→ Σm as f → 0).
    pub apparent_mass_kg: C64,
    /// F_1 / A_s, N per m/s² (kg).
    pub l5s1_force_per_ms2: C64,
}

/// Magnitudes of [`Frf`] at one frequency, for reports and plots.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FrfPoint {
    pub f_hz: f64,
    pub transmissibility_head: f64,
    pub apparent_mass_kg: f64,
    pub l5s1_force_per_ms2: f64,
}

/// Y(ω) and derived responses at f_hz.
pub fn frequency_response(params: &ModelParams, f_hz: f64) -> Frf {
    let w = 2.0 * PI * f_hz;
    let m = params.masses_kg();
    let (kv, cv) = (params.k_n_m(), params.c_ns_m());
    let (k, c) = (chain_matrix(kv), chain_matrix(cv));
    let dyn_stiffness = SMatrix::<C64, 4, 4>::from_fn(|i, j| {
        let mass = if i == j { m[i] } else { 0.0 };
        C64::new(k[(i, j)] - w * w * mass, w * c[(i, j)])
    });
    let rhs = SVector::<C64, 4>::from_fn(|i, _| C64::new(-m[i], 0.0));
    let nan = C64::new(f64::NAN, f64::NAN);
    let y = dyn_stiffness
        .lu()
        .solve(&rhs)
        .unwrap_or_else(|| SVector::<C64, 4>::repeat(nan));
    let t: [C64; 4] = std::array::from_fn(|i| C64::new(1.0, 0.0) - y[i] * (w * w));
    let element = |j: usize| C64::new(kv[j], w * cv[j]);
    Frf {
        f_hz,
        transmissibility: t,
        transmissibility_head: t[3],
        apparent_mass_kg: -element(0) * y[0],
        l5s1_force_per_ms2: element(1) * (y[0] - y[1]),
    }
}

impl Frf {
    pub fn magnitudes(&self) -> FrfPoint {
        FrfPoint {
            f_hz: self.f_hz,
            transmissibility_head: self.transmissibility_head.norm(),
            apparent_mass_kg: self.apparent_mass_kg.norm(),
            l5s1_force_per_ms2: self.l5s1_force_per_ms2.norm(),
        }
    }
}

/// |FRF| on a set of frequencies (the dashboard's curves).
pub fn frequency_response_curve(params: &ModelParams, f_hz: &[f64]) -> Vec<FrfPoint> {
    f_hz.iter()
        .map(|&f| frequency_response(params, f).magnitudes())
        .collect()
}
