//! The 8-state linear state space of the 4-body chain in seat-relative coordinates.
//!
//! y_i = z_i − z_seat (z up, from static equilibrium), measured seat acceleration a_s as input:
//!   M y'' + C y' + K y = −M·1·a_s,   x = [y; y'],   x' = A x + B a_s,
//!   A = [[0, I], [−M⁻¹K, −M⁻¹C]],   B = [0; −1].
//! The absolute (dynamic) acceleration of body i is z_i'' = y_i'' + a_s = (−M⁻¹(K y + C y'))_i: no
//! feed-through, so it is a row of A. Element j's compression force is
//! F_j = g·Σ_{i≥j} m_i + k_j (y_{j−1} − y_j) + c_j (y'_{j−1} − y'_j), y_{−1} = 0 (the seat).

use super::ModelParams;
use crate::G_MS2;
use nalgebra::{SMatrix, SVector};

pub type State = SVector<f64, 8>;
pub type Matrix8 = SMatrix<f64, 8, 8>;

/// M⁻¹K-style matrices of the chain: [[k0+k1, −k1, 0, 0], [−k1, k1+k2, −k2, 0], [0, −k2, k2+k3, −k3], [0, 0, −k3, k3]].
pub fn chain_matrix(e: [f64; 4]) -> SMatrix<f64, 4, 4> {
    let mut m = SMatrix::<f64, 4, 4>::zeros();
    for j in 0..4 {
        // element j joins body j−1 (the seat for j = 0) and body j
        m[(j, j)] += e[j];
        if j > 0 {
            m[(j - 1, j - 1)] += e[j];
            m[(j - 1, j)] -= e[j];
            m[(j, j - 1)] -= e[j];
        }
    }
    m
}

/// The model's matrices, built once per run.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// A (8×8).
    pub a: Matrix8,
    /// B = [0; −1].
    pub b: State,
    /// The lower half of A, −M⁻¹[K C]: absolute body accelerations z'' = accel · x.
    pub accel: SMatrix<f64, 4, 8>,
    /// k_0, c_0, k_1, c_1: the seat and L5/S1 elements (their forces are sparse in x).
    pub k0: f64,
    pub c0: f64,
    pub k1: f64,
    pub c1: f64,
    /// g·Σ m_i (seat) and g·Σ_{i≥1} m_i (L5/S1), N.
    pub static_seat_n: f64,
    pub static_l5s1_n: f64,
    pub m0_kg: f64,
}

impl StateSpace {
    pub fn new(p: &ModelParams) -> Self {
        let m = p.masses_kg();
        let k = chain_matrix(p.k_n_m());
        let c = chain_matrix(p.c_ns_m());
        let mut accel = SMatrix::<f64, 4, 8>::zeros();
        for i in 0..4 {
            for j in 0..4 {
                accel[(i, j)] = -k[(i, j)] / m[i];
                accel[(i, j + 4)] = -c[(i, j)] / m[i];
            }
        }
        let mut a = Matrix8::zeros();
        for i in 0..4 {
            a[(i, i + 4)] = 1.0;
        }
        a.fixed_view_mut::<4, 8>(4, 0).copy_from(&accel);
        let mut b = State::zeros();
        for i in 4..8 {
            b[i] = -1.0;
        }
        let (kk, cc) = (p.k_n_m(), p.c_ns_m());
        Self {
            a,
            b,
            accel,
            k0: kk[0],
            c0: cc[0],
            k1: kk[1],
            c1: cc[1],
            static_seat_n: G_MS2 * p.seated_mass_kg(),
            static_l5s1_n: G_MS2 * p.mass_above_l5s1_kg(),
            m0_kg: m[0],
        }
    }

    /// Dynamic seat element force F_0 − g·Σm = k0 (0 − y0) + c0 (0 − y0') (tension negative).
    #[inline(always)]
    pub fn seat_force_dynamic(&self, x: &State) -> f64 {
        -self.k0 * x[0] - self.c0 * x[4]
    }

    /// Dynamic L5/S1 force F_1 − g·Σ_{i≥1} m_i = k1 (y0 − y1) + c1 (y0' − y1').
    #[inline(always)]
    pub fn l5s1_force_dynamic(&self, x: &State) -> f64 {
        self.k1 * (x[0] - x[1]) + self.c1 * (x[4] - x[5])
    }

    /// Absolute body accelerations z'' = −M⁻¹(K y + C y') of the linear model.
    #[inline(always)]
    pub fn accelerations(&self, x: &State) -> [f64; 4] {
        let a = self.accel * x;
        [a[0], a[1], a[2], a[3]]
    }
}
