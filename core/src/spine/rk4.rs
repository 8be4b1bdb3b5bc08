//! Classical fourth-order Runge–Kutta (the seed's integrator), sub-stepped so that h ≤ 1 ms.
//!
//! RK4's real-axis stability limit is h·|λ| ≈ 2.785; the default model has a real pole near −1343 s⁻¹,
//! so steps above ≈ 2.07 ms diverge (500 Hz data sits on that edge). Inside a sample interval the input is
//! interpolated linearly, which is the same first-order hold the exact step assumes.

use super::model::{State, StateSpace};

/// Largest sub-step the automatic sub-stepping allows, s.
pub const MAX_STEP_S: f64 = 1e-3;

/// Number of equal sub-steps so that dt / n ≤ max_step_s (at least one; an infinite limit means none).
pub fn sub_steps(dt_s: f64, max_step_s: f64) -> u32 {
    // the 1e-9 keeps 1 kHz data (dt = 1 ms, up to rounding) at one sub-step
    let n = (dt_s / max_step_s - 1e-9).ceil();
    if n.is_finite() && n >= 1.0 {
        n.min(f64::from(u32::MAX)) as u32
    } else {
        1
    }
}

/// RK4 over the model, with the optional compression-only seat contact (a non-linear right-hand side).
pub struct Rk4<'a> {
    ss: &'a StateSpace,
    sub_steps: u32,
    h_s: f64,
    compression_only: bool,
}

impl<'a> Rk4<'a> {
    pub fn new(ss: &'a StateSpace, dt_s: f64, sub_steps: u32, compression_only: bool) -> Self {
        Self {
            ss,
            sub_steps,
            h_s: dt_s / f64::from(sub_steps),
            compression_only,
        }
    }

    /// x' = A x + B u, with the seat element clamped at zero total force when contact is compression-only:
    /// the seat cannot pull, so body 0 gets back the tension −W − f_0 the linear element would have applied.
    #[inline(always)]
    pub fn derivative(&self, x: &State, u: f64) -> State {
        let acc = self.ss.accel * x;
        let mut a0 = acc[0] - u;
        if self.compression_only {
            let f0 = self.ss.seat_force_dynamic(x);
            if f0 < -self.ss.static_seat_n {
                a0 += (-self.ss.static_seat_n - f0) / self.ss.m0_kg;
            }
        }
        State::from([
            x[4],
            x[5],
            x[6],
            x[7],
            a0,
            acc[1] - u,
            acc[2] - u,
            acc[3] - u,
        ])
    }

    /// Absolute body accelerations at x from the right-hand side there: z'' = y'' + u (clamp included).
    #[inline(always)]
    pub fn accelerations(k1: &State, u: f64) -> [f64; 4] {
        [k1[4] + u, k1[5] + u, k1[6] + u, k1[7] + u]
    }

    /// Advances one sample interval, input going linearly from u0 to u1; `k1` = f(x, u0), which the
    /// caller has already computed for the outputs at x.
    #[inline(always)]
    pub fn step_from(&self, x: &mut State, mut k1: State, u0: f64, u1: f64) {
        let h = self.h_s;
        let n = f64::from(self.sub_steps);
        let du = (u1 - u0) / n;
        for s in 0..self.sub_steps {
            let ua = u0 + du * f64::from(s);
            let um = ua + 0.5 * du;
            let ub = ua + du;
            if s > 0 {
                k1 = self.derivative(x, ua);
            }
            let k2 = self.derivative(&(*x + k1 * (0.5 * h)), um);
            let k3 = self.derivative(&(*x + k2 * (0.5 * h)), um);
            let k4 = self.derivative(&(*x + k3 * h), ub);
            *x += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        }
    }

    /// Advances one sample interval, input going linearly from u0 to u1.
    #[inline]
    pub fn step(&self, x: &mut State, u0: f64, u1: f64) {
        let k1 = self.derivative(x, u0);
        self.step_from(x, k1, u0, u1);
    }

    pub fn h_s(&self) -> f64 {
        self.h_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sub_steps_keep_h_at_most_1_ms() {
        assert_eq!(sub_steps(1e-3, MAX_STEP_S), 1);
        assert_eq!(sub_steps(1.0 / 1000.0, MAX_STEP_S), 1);
        assert_eq!(sub_steps(1.0 / 500.0, MAX_STEP_S), 2);
        assert_eq!(sub_steps(2.1e-3, MAX_STEP_S), 3);
        assert_eq!(sub_steps(1.0 / 160.0, MAX_STEP_S), 7);
        assert_eq!(sub_steps(1e-4, MAX_STEP_S), 1);
        assert_eq!(sub_steps(2.1e-3, f64::INFINITY), 1);
    }
}
