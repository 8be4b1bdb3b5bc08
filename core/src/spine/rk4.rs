//! Classical fourth-order Runge–Kutta (the seed's integrator), sub-stepped so that h ≤ 1 ms.
//!
//! RK4's real-axis stability limit is h·|λ| ≈ 2.785; the default model has a real pole near −1343 s⁻¹,
//! so steps above ≈ 2.07 ms diverge (500 Hz data sits on that edge). Inside a sample interval the input is
//! interpolated linearly, which is the same first-order hold the exact step assumes.
//!
//! With linear contact the sub-stepped RK4 is one fixed linear map per sample ([`per_sample_map`]:
//! x_{k+1} = Φ x_k + Γ₀ u_k + Γ₁ u_{k+1}, Φ = P(hA)ⁿ), run in the exact step's fused loop at its speed;
//! compression-only contact is non-linear and keeps the stage-by-stage [`Rk4`].

use super::exact::ExactStep;
use super::model::{Matrix8, State, StateSpace};

/// Largest sub-step the automatic sub-stepping allows, s.
pub const MAX_STEP_S: f64 = 1e-3;

/// RK4 stays stable while h·|λ| ≤ 2.785 on the negative real axis (less for lightly damped complex
/// poles); 2.5/|λ_max| keeps a margin for every pole of the set. Infinite if the poles cannot be computed
/// (the caller's own limit then applies).
pub fn stable_step_s(params: &super::params::ModelParams) -> f64 {
    super::modal::poles(params)
        .map(|poles| poles.iter().map(|p| p.norm()).fold(0.0_f64, f64::max))
        .filter(|m| *m > 0.0)
        .map_or(f64::INFINITY, |m| 2.5 / m)
}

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

/// Which RK4 implementation runs linear contact: the production fused per-sample map, or the seed's
/// stage-by-stage loop it must equal to rounding (kept reachable so a test can hold the two together).
#[doc(hidden)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rk4Route {
    /// [`per_sample_map`] in the exact step's fused [Φ; C] loop.
    FusedMap,
    /// [`Rk4::step_from`], four right-hand-side evaluations per sub-step.
    StageByStage,
}

/// As [`super::simulate`] but on the chosen RK4 route, with every sample's outputs in f64 (before the
/// series' f32 rounding): only for holding the fused map equal to the stage-by-stage RK4. Compression-only
/// contact and the exact integrator ignore `route`.
#[doc(hidden)]
pub fn simulate_route(
    seat_z_ms2: &[f32],
    fs: crate::recording::SampleRate,
    body_mass: crate::exposure::BodyMass,
    options: &super::SpineOptions,
    route: Rk4Route,
    sink: impl FnMut(f64, &super::forces::Sample),
) -> Result<super::SpineReport, super::SpineError> {
    super::run_with(seat_z_ms2, fs, body_mass, options, route, sink)
}

/// Sub-stepped RK4 on the linear model x' = A x + B u as one fixed map per sample interval.
///
/// RK4 is linear in (x, u) on a linear model, so one sub-step of h with stage inputs u_a (start),
/// u_m (midpoint), u_b (end) is, with M = hA,
///   x_{s+1} = P x_s + q_a u_a + q_m u_m + q_b u_b,
///   P = I + M + M²/2 + M³/6 + M⁴/24 (the 4th-order Taylor polynomial of e^{hA}),
///   q_a = h/6 (I + M + M²/2 + M³/4) B,   q_m = h/6 (4I + 2M + M²/2) B,   q_b = h/6 B
/// (k1 = A x + B u_a, k2 = A(x + h/2 k1) + B u_m, k3 = A(x + h/2 k2) + B u_m, k4 = A(x + h k3) + B u_b,
/// x_{s+1} = x + h/6 (k1 + 2k2 + 2k3 + k4), expanded). Inside a sample the input is linear, so sub-step
/// s of n has u_a = (1 − s/n) u_k + (s/n) u_{k+1}, u_m at s + ½, u_b at s + 1, and the n sub-steps compose to
///   x_{k+1} = Φ x_k + Γ₀ u_k + Γ₁ u_{k+1},   Φ = P(hA)ⁿ,
///   Γ_j = Σ_s P^{n−1−s} (q_a w_j(s) + q_m w_j(s + ½) + q_b w_j(s + 1)),   w₀(t) = 1 − t/n, w₁(t) = t/n:
/// the same form as the exact first-order-hold step, so it runs in the same fused loop at the same cost
/// whatever n. Built in f64 by composing the sub-step maps (Horner-like: Γ ← P Γ + …).
pub fn per_sample_map(ss: &StateSpace, dt_s: f64, sub_steps: u32) -> ExactStep {
    let n = sub_steps.max(1);
    let h = dt_s / f64::from(n);
    let m = ss.a * h;
    let m2 = m * m;
    let m3 = m2 * m;
    let m4 = m3 * m;
    let id = Matrix8::identity();
    let p = id + m + m2 * 0.5 + m3 * (1.0 / 6.0) + m4 * (1.0 / 24.0);
    let hb = ss.b * (h / 6.0);
    let q_a = (id + m + m2 * 0.5 + m3 * 0.25) * hb;
    let q_m = (id * 4.0 + m * 2.0 + m2 * 0.5) * hb;
    let q_b = hb;
    let nf = f64::from(n);
    let mut phi = id;
    let mut gamma0 = State::zeros();
    let mut gamma1 = State::zeros();
    for s in 0..n {
        let s = f64::from(s);
        let w1 = |t: f64| t / nf;
        let w0 = |t: f64| 1.0 - t / nf;
        phi = p * phi;
        gamma0 = p * gamma0 + q_a * w0(s) + q_m * w0(s + 0.5) + q_b * w0(s + 1.0);
        gamma1 = p * gamma1 + q_a * w1(s) + q_m * w1(s + 0.5) + q_b * w1(s + 1.0);
    }
    ExactStep::from_map(phi, gamma0, gamma1)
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

    /// The composed map against a second construction: the stage-by-stage [`Rk4::step`] applied to unit
    /// states (columns of Φ) and unit inputs (Γ0: u_k = 1, Γ1: u_{k+1} = 1), which is exact because the
    /// step is linear in (x, u_k, u_{k+1}) on the linear model.
    #[test]
    fn per_sample_map_equals_the_stage_by_stage_step_on_unit_vectors() {
        use crate::exposure::BodyMass;
        use crate::spine::{MassScaling, ModelParams};
        let mut worst = 0.0f64;
        for (kg, scaling) in [
            (75.0, MassScaling::Proportional),
            (20.0, MassScaling::MassesOnly),
        ] {
            let Ok(mass) = BodyMass::new(kg) else {
                panic!("{kg} kg is a valid body mass");
            };
            let params = ModelParams::default().scaled(mass, scaling);
            let ss = StateSpace::new(&params);
            for fs in [1.0, 37.0, 160.0, 500.0, 1000.0, 7161.458] {
                let dt = 1.0 / fs;
                let n = sub_steps(dt, MAX_STEP_S.min(stable_step_s(&params)));
                let map = per_sample_map(&ss, dt, n);
                let rk = Rk4::new(&ss, dt, n, false);
                let probe = |x: State, u0: f64, u1: f64| {
                    let mut x = x;
                    rk.step(&mut x, u0, u1);
                    x
                };
                let (g0, g1) = map.gammas();
                let mut check = |got: State, want: State| {
                    let scale = want.amax().max(f64::MIN_POSITIVE);
                    let d = (got - want).amax() / scale;
                    assert!(d < 1e-12, "{kg} kg, {fs} Hz, n {n}: relative {d:e}");
                    worst = worst.max(d);
                };
                for j in 0..8 {
                    let col: State = map.phi().column(j).into_owned();
                    check(
                        col,
                        probe(State::from_fn(|r, _| f64::from(r == j)), 0.0, 0.0),
                    );
                }
                check(*g0, probe(State::zeros(), 1.0, 0.0));
                check(*g1, probe(State::zeros(), 0.0, 1.0));
            }
        }
        println!("per-sample map vs unit-vector probes: max relative {worst:.3e}");
    }
}
