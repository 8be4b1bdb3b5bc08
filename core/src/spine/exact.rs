//! Exact discretisation for piecewise-linear input (first-order hold).
//!
//! With u(τ) = u_k + (u_{k+1} − u_k) τ/h, the augmented system w = [x; u; Δu], τ' = τ/h,
//!   dw/dτ' = [[hA, hB, 0], [0, 0, 1], [0, 0, 0]] w,
//! gives exp(·) = [[Φ, E_u, E_Δ], …] and x_{k+1} = Φ x_k + (E_u − E_Δ) u_k + E_Δ u_{k+1}
//! = Φ x_k + Γ0 u_k + Γ1 u_{k+1}, exact for a linear model whatever h.

use super::model::{Matrix8, State};
use nalgebra::SMatrix;

/// Φ, Γ0, Γ1 for one step h, computed once per run.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactStep {
    phi: Matrix8,
    gamma0: State,
    gamma1: State,
}

impl ExactStep {
    pub fn new(a: &Matrix8, b: &State, h_s: f64) -> Self {
        let mut aug = SMatrix::<f64, 10, 10>::zeros();
        aug.fixed_view_mut::<8, 8>(0, 0).copy_from(&(a * h_s));
        aug.fixed_view_mut::<8, 1>(0, 8).copy_from(&(b * h_s));
        aug[(8, 9)] = 1.0;
        let e = aug.exp();
        let phi: Matrix8 = e.fixed_view::<8, 8>(0, 0).into_owned();
        let e_u: State = e.fixed_view::<8, 1>(0, 8).into_owned();
        let e_d: State = e.fixed_view::<8, 1>(0, 9).into_owned();
        Self {
            phi,
            gamma0: e_u - e_d,
            gamma1: e_d,
        }
    }

    #[inline]
    pub fn step(&self, x: &mut State, u0: f64, u1: f64) {
        *x = self.phi * *x + self.gamma0 * u0 + self.gamma1 * u1;
    }

    pub fn phi(&self) -> &Matrix8 {
        &self.phi
    }
}
