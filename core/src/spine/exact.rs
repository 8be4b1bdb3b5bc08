//! Exact discretisation for piecewise-linear input (first-order hold).
//!
//! With u(τ) = u_k + (u_{k+1} − u_k) τ/h, the augmented system w = [x; u; Δu], τ' = τ/h,
//!   dw/dτ' = [[hA, hB, 0], [0, 0, 1], [0, 0, 0]] w,
//! gives exp(·) = [[Φ, E_u, E_Δ], …] and x_{k+1} = Φ x_k + (E_u − E_Δ) u_k + E_Δ u_{k+1}
//! = Φ x_k + Γ0 u_k + Γ1 u_{k+1}, exact for a linear model whatever h.

use super::ModelParams;
use super::model::{Matrix8, State, StateSpace};
use nalgebra::SMatrix;
use wide::f64x4;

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

    /// Any per-sample map of the form x_{k+1} = Φ x_k + Γ0 u_k + Γ1 u_{k+1}, e.g. sub-stepped RK4 on the
    /// linear model ([`super::rk4::per_sample_map`]), so that it runs in the same [`Fused`] loop.
    pub(crate) fn from_map(phi: Matrix8, gamma0: State, gamma1: State) -> Self {
        Self {
            phi,
            gamma0,
            gamma1,
        }
    }

    /// Γ0 and Γ1, the weights of u_k and u_{k+1}.
    pub fn gammas(&self) -> (&State, &State) {
        (&self.gamma0, &self.gamma1)
    }

    #[inline]
    pub fn step(&self, x: &mut State, u0: f64, u1: f64) {
        *x = self.phi * *x + self.gamma0 * u0 + self.gamma1 * u1;
    }

    pub fn phi(&self) -> &Matrix8 {
        &self.phi
    }
}

/// The exact step and the per-sample outputs in plain f64x4 lanes for the per-sample loop: Φ column-major
/// (two lane groups per column), and the outputs from the chain's element forces, which are sparse in x:
/// f_j = k_j (y_{j−1} − y_j) + c_j (y'_{j−1} − y'_j) (y_{−1} = 0, the seat), and m_i z_i'' = f_i − f_{i+1}
/// (f_4 = 0), the same z'' = −M⁻¹(K y + C y') as A's lower rows at a fraction of a dense 4×8 product.
#[derive(Clone, Debug)]
pub(crate) struct Fused {
    /// Column j of Φ: rows 0–3, rows 4–7.
    phi: [[f64x4; 2]; 8],
    gamma0: [f64x4; 2],
    gamma1: [f64x4; 2],
    k_n_m: f64x4,
    c_ns_m: f64x4,
    inv_m_kg: f64x4,
    /// The static seat and L5/S1 forces, lanes 0–1.
    static_n: f64x4,
}

/// Outputs at x_k: body accelerations z_i'' (m/s²), and the total seat and L5/S1 forces (N) in lanes 0–1.
pub(crate) struct Outputs {
    pub acceleration_ms2: f64x4,
    pub forces_n: f64x4,
}

impl Fused {
    pub fn new(step: &ExactStep, ss: &StateSpace, p: &ModelParams) -> Self {
        let half = |g: usize, at: &dyn Fn(usize) -> f64| {
            f64x4::new(std::array::from_fn(|l| at(4 * g + l)))
        };
        let phi = std::array::from_fn(|c| [0, 1].map(|g| half(g, &|r| step.phi[(r, c)])));
        let state = |v: &State| [0, 1].map(|g| half(g, &|r| v[r]));
        Self {
            phi,
            gamma0: state(&step.gamma0),
            gamma1: state(&step.gamma1),
            k_n_m: f64x4::new(p.k_n_m()),
            c_ns_m: f64x4::new(p.c_ns_m()),
            inv_m_kg: f64x4::new(p.masses_kg().map(|m| 1.0 / m)),
            static_n: f64x4::new([ss.static_seat_n, ss.static_l5s1_n, 0.0, 0.0]),
        }
    }

    /// Outputs at x (y in lanes group 0, y' in group 1).
    #[inline(always)]
    pub fn outputs(&self, x: &[f64x4; 2]) -> Outputs {
        let below = |v: f64x4| {
            let a = v.to_array();
            f64x4::new([0.0, a[0], a[1], a[2]])
        };
        let f = self.k_n_m * (below(x[0]) - x[0]) + self.c_ns_m * (below(x[1]) - x[1]);
        let fa = f.to_array();
        let above = f64x4::new([fa[1], fa[2], fa[3], 0.0]);
        Outputs {
            acceleration_ms2: (f - above) * self.inv_m_kg,
            forces_n: self.static_n + f,
        }
    }

    /// Outputs at x, then x ← Φ x + Γ0 u0 + Γ1 u1. Pairwise sums keep the state's sample-to-sample
    /// dependency chain short.
    #[inline(always)]
    pub fn step(&self, x: &mut [f64x4; 2], u0: f64, u1: f64) -> Outputs {
        let out = self.outputs(x);
        let (lo, hi) = (x[0].to_array(), x[1].to_array());
        let p = &self.phi;
        let (u0, u1) = (f64x4::splat(u0), f64x4::splat(u1));
        let row = |g: usize| {
            let t = |j: usize, v: f64| p[j][g] * f64x4::splat(v);
            (((t(0, lo[0]) + t(1, lo[1])) + (t(2, lo[2]) + t(3, lo[3])))
                + ((t(4, hi[0]) + t(5, hi[1])) + (t(6, hi[2]) + t(7, hi[3]))))
                + (self.gamma0[g] * u0 + self.gamma1[g] * u1)
        };
        *x = [row(0), row(1)];
        out
    }
}
