//! The 4-body lumped spine model (seed 000: pelvis, lower torso, upper torso, head/neck on springs and
//! dampers, seat acceleration in, body motions and seat/L5/S1 compression forces out), integrated with RK4
//! as in the seed or with the exact first-order-hold step.
//!
//! Default parameters: Boileau & Rakheja (1998), see [`ModelParams::boileau_rakheja_1998`]. The model's
//! accelerations are not the ISO 2631-5 network's and must not feed S_ed; its forces feed the IRF.

pub mod exact;
pub mod forces;
pub mod frfs;
pub mod modal;
pub mod model;
pub mod params;
pub mod rk4;
pub mod series;
pub mod sink;

pub use forces::{BodySummary, Extremes, ForceSummary};
pub use frfs::{Frf, FrfPoint, frequency_response, frequency_response_curve};
pub use modal::{ComplexPole, Modal, Poles, modal};
pub use params::{Body, MassScaling, ModelParams, ModelParamsInput};
pub use series::Series;
pub use sink::{DecimatingSink, SIGNALS, SeriesRow, SeriesSink, unit};

use crate::exposure::BodyMass;
use crate::recording::SampleRate;
use exact::{ExactStep, Fused, Outputs};
use forces::{Sample, Tracker};
use model::{State, StateSpace};
use rk4::Rk4;
use serde::{Deserialize, Serialize};

/// Lowest sample rate the model accepts, Hz.
pub const MIN_RATE_HZ: f64 = 1.0;

/// What was wrong with a model run's inputs, or the run itself.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpineError {
    #[error("spine model parameters: {0}")]
    InvalidParams(String),
    #[error("spine model options: {0}")]
    InvalidOptions(String),
    #[error("the seat acceleration is empty: no samples")]
    EmptyInput,
    #[error("seat acceleration sample {index} is not a finite number")]
    NonFiniteInput { index: usize },
    #[error(
        "sample rate {rate_hz} Hz is below {MIN_RATE_HZ} Hz: the model's modes (5–42 Hz) cannot be followed"
    )]
    RateTooLow { rate_hz: f64 },
    #[error(
        "the {integrator:?} integration diverged (step {step_s} s): RK4 needs h·|λ_max| below about 2.5 \
         (h ≤ 2.07 ms on the default set); leave sub-stepping on"
    )]
    Diverged { integrator: Integrator, step_s: f64 },
}

/// Time integration scheme.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Classical RK4 (the seed's), sub-stepped to h ≤ 1 ms with linear input interpolation.
    #[default]
    Rk4,
    /// Exact matrix-exponential step for piecewise-linear input (linear contact only).
    Exact,
}

/// Buttock–seat contact law.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "kebab-case")]
pub enum SeatContact {
    /// The seat element is linear and may pull (negative F_0 is flagged, its duration reported).
    #[default]
    Linear,
    /// The seat can only push: while the linear element would pull, F_0 = 0 (lift-off, then landing).
    /// Non-linear, so always integrated with RK4. (`compression_only`, round 1's report spelling, is
    /// still read.)
    #[serde(alias = "compression_only")]
    CompressionOnly,
}

/// An option value that is not one of the documented names.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown value {value:?}: expected one of {}", expected.join(", "))]
pub struct UnknownName {
    pub value: String,
    pub expected: &'static [&'static str],
}

/// `NAMES`, `as_str` and `FromStr` by exactly the documented names (the serde spelling, the CLI value).
macro_rules! named {
    ($ty:ty { $($variant:ident => $name:literal),+ $(,)? }) => {
        impl $ty {
            /// The accepted spellings, as `--help`, the README and the API document them.
            pub const NAMES: &'static [&'static str] = &[$($name),+];

            pub fn as_str(self) -> &'static str {
                match self {
                    $(Self::$variant => $name),+
                }
            }
        }

        impl std::str::FromStr for $ty {
            type Err = UnknownName;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s {
                    $($name => Ok(Self::$variant),)+
                    _ => Err(UnknownName {
                        value: s.to_owned(),
                        expected: Self::NAMES,
                    }),
                }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

named!(Integrator { Rk4 => "rk4", Exact => "exact" });
named!(SeatContact { Linear => "linear", CompressionOnly => "compression-only" });
named!(MassScaling { Proportional => "proportional", MassesOnly => "masses-only" });

/// How to run the model.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default, deny_unknown_fields)]
pub struct SpineOptions {
    pub integrator: Integrator,
    pub contact: SeatContact,
    pub scaling: MassScaling,
    pub params: ModelParams,
    /// RK4's largest sub-step, s (default 1 ms). `f64::INFINITY` turns sub-stepping off, one RK4 step per
    /// sample: only to demonstrate the instability above 2.07 ms.
    pub rk4_max_step_s: f64,
}

impl Default for SpineOptions {
    fn default() -> Self {
        Self {
            integrator: Integrator::default(),
            contact: SeatContact::default(),
            scaling: MassScaling::default(),
            params: ModelParams::default(),
            rk4_max_step_s: rk4::MAX_STEP_S,
        }
    }
}

/// The report's `spine` section.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SpineReport {
    /// Parameter set name, e.g. "boileau-rakheja-1998".
    pub model: String,
    pub body_mass_kg: f64,
    pub mass_scaling: MassScaling,
    /// The integrator actually used (RK4 when contact is compression-only).
    pub integrator: Integrator,
    pub contact: SeatContact,
    /// Integration step h, s (RK4: the sub-step).
    pub step_s: f64,
    pub sub_steps_per_sample: u32,
    /// Undamped natural frequencies eig(K, M) of the scaled model, Hz.
    pub natural_frequencies_hz: Vec<f64>,
    pub poles: Poles,
    pub seated_mass_kg: f64,
    pub mass_above_l5s1_kg: f64,
    pub seat_force_n: ForceSummary,
    pub l5s1_force_n: ForceSummary,
    /// Bottom-up: pelvis, lower_torso, upper_torso, head_neck (absolute acceleration, dynamic part).
    pub bodies: Vec<BodySummary>,
    /// Time the linear seat element spends in tension (linear contact) or off the seat (compression-only), s.
    pub seat_contact_lost_s: f64,
    /// Whether the linear seat element would pull at any sample (F_0 < 0).
    pub negative_seat_force: bool,
}

/// A model run: the full-rate series and the summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    pub series: Series,
    pub summary: SpineReport,
}

/// Runs the model on `seat_z_ms2` (gravity-removed seat z acceleration, m/s², z up), starting at rest in
/// static equilibrium, with the parameter set scaled to `body_mass`.
pub fn simulate(
    seat_z_ms2: &[f32],
    fs: SampleRate,
    body_mass: BodyMass,
    options: &SpineOptions,
) -> Result<Simulation, SpineError> {
    let mut series = Series::zeroed(fs.hz(), seat_z_ms2.len());
    let mut columns = series.columns_mut();
    let summary = run(seat_z_ms2, fs, body_mass, options, |u, s| {
        columns.write(u, s)
    })?;
    Ok(Simulation { series, summary })
}

/// As [`simulate`] but keeps no series: `sink` receives each sample's outputs in order as f32 (what a
/// stored or decimated series holds), so an 8-hour record needs no 800 MB of series.
pub fn simulate_into(
    seat_z_ms2: &[f32],
    fs: SampleRate,
    body_mass: BodyMass,
    options: &SpineOptions,
    mut sink: impl FnMut(&SeriesRow),
) -> Result<SpineReport, SpineError> {
    run(seat_z_ms2, fs, body_mass, options, |u, s| {
        let [a0, a1, a2, a3] = s.acceleration_ms2;
        sink(&[
            u as f32,
            a0 as f32,
            a1 as f32,
            a2 as f32,
            a3 as f32,
            s.seat_force_n as f32,
            s.l5s1_force_n as f32,
        ])
    })
}

/// As [`simulate`] but keeps no series: `l5s1_force_n` receives each sample's total L5/S1 force (N) in
/// order, e.g. for [`crate::irf::ModelRoute::push`].
pub fn simulate_summary(
    seat_z_ms2: &[f32],
    fs: SampleRate,
    body_mass: BodyMass,
    options: &SpineOptions,
    mut l5s1_force_n: impl FnMut(f64),
) -> Result<SpineReport, SpineError> {
    run(seat_z_ms2, fs, body_mass, options, |_, s| {
        l5s1_force_n(s.l5s1_force_n)
    })
}

fn run(
    input: &[f32],
    fs: SampleRate,
    body_mass: BodyMass,
    options: &SpineOptions,
    sink: impl FnMut(f64, &Sample),
) -> Result<SpineReport, SpineError> {
    run_with(input, fs, body_mass, options, rk4::Rk4Route::FusedMap, sink)
}

/// [`run`] on a chosen RK4 route for linear contact (the stage-by-stage one only for the equality test).
fn run_with(
    input: &[f32],
    fs: SampleRate,
    body_mass: BodyMass,
    options: &SpineOptions,
    rk4_route: rk4::Rk4Route,
    sink: impl FnMut(f64, &Sample),
) -> Result<SpineReport, SpineError> {
    if input.is_empty() {
        return Err(SpineError::EmptyInput);
    }
    // branch-free blocks vectorise; the index is only searched for when there is one
    let all_finite = input
        .chunks(256)
        .all(|c| c.iter().fold(true, |ok, v| ok & v.is_finite()));
    if !all_finite && let Some(index) = input.iter().position(|v| !v.is_finite()) {
        return Err(SpineError::NonFiniteInput { index });
    }
    if fs.hz() < MIN_RATE_HZ {
        // also bounds RK4's sub-steps per sample (≤ 1000)
        return Err(SpineError::RateTooLow { rate_hz: fs.hz() });
    }
    let max_step = options.rk4_max_step_s;
    if max_step.is_nan() || max_step <= 0.0 {
        return Err(SpineError::InvalidOptions(format!(
            "rk4_max_step_s must be above 0 s, got {max_step}"
        )));
    }
    let params = options.params.scaled(body_mass, options.scaling);
    let ss = StateSpace::new(&params);
    let dt = fs.period_s();
    let compression_only = options.contact == SeatContact::CompressionOnly;
    let integrator = if compression_only {
        Integrator::Rk4
    } else {
        options.integrator
    };
    let (step_s, sub_steps, x_end, tracker) = match integrator {
        Integrator::Rk4 => {
            // h ≤ 1 ms suits the default set; a scaled or user-supplied set can have a faster pole
            // (masses-only at 20 kg: −5142 s⁻¹), so the step also stays inside RK4's stability region.
            let limit = max_step.min(rk4::stable_step_s(&params));
            let n = rk4::sub_steps(
                dt,
                if max_step.is_finite() {
                    limit
                } else {
                    max_step
                },
            );
            let rk = Rk4::new(&ss, dt, n, compression_only);
            if !compression_only && rk4_route == rk4::Rk4Route::FusedMap {
                // linear contact: RK4 is one fixed linear map per sample, x_{k+1} = Φ x_k + Γ0 u_k +
                // Γ1 u_{k+1} with Φ = P(hA)ⁿ, so it runs in the exact step's fused loop (equal to the
                // stage-by-stage loop below to rounding; see rk4::per_sample_map)
                let map = rk4::per_sample_map(&ss, dt, n);
                let fused = Fused::new(&map, &ss, &params);
                let (x, t) = integrate_exact(input, &fused, sink);
                (rk.h_s(), n, x, t)
            } else {
                let advance = |x: &mut State, u0: f64, u1: Option<f64>| {
                    let k1 = rk.derivative(x, u0);
                    let acc = Rk4::accelerations(&k1, u0);
                    if let Some(u1) = u1 {
                        rk.step_from(x, k1, u0, u1);
                    }
                    acc
                };
                let (x, t) = integrate(input, &ss, compression_only, advance, sink);
                (rk.h_s(), n, x, t)
            }
        }
        Integrator::Exact => {
            let fused = Fused::new(&ExactStep::new(&ss.a, &ss.b, dt), &ss, &params);
            let (x, t) = integrate_exact(input, &fused, sink);
            (dt, 1, x, t)
        }
    };
    if !x_end.iter().all(|v| v.is_finite()) {
        return Err(SpineError::Diverged { integrator, step_s });
    }
    let names = params.bodies().each_ref().map(|b| b.name.as_str());
    let (seat_force_n, l5s1_force_n, bodies, lost) = tracker.finish(&ss, names, dt);
    let modal = modal::modal(&params);
    Ok(SpineReport {
        model: params.name().to_owned(),
        body_mass_kg: body_mass.kg(),
        mass_scaling: options.scaling,
        integrator,
        contact: options.contact,
        step_s,
        sub_steps_per_sample: sub_steps,
        natural_frequencies_hz: modal.natural_frequencies_hz,
        poles: modal.poles,
        seated_mass_kg: params.seated_mass_kg(),
        mass_above_l5s1_kg: params.mass_above_l5s1_kg(),
        seat_force_n,
        l5s1_force_n,
        bodies,
        seat_contact_lost_s: lost as f64 * dt,
        negative_seat_force: lost > 0,
    })
}

/// At each input instant: the outputs at x, then the step to the next instant (input linear in between).
/// `advance(x, u_k, u_{k+1})` returns the body accelerations at x and steps x when there is a next sample.
#[inline(always)]
fn integrate(
    input: &[f32],
    ss: &StateSpace,
    compression_only: bool,
    mut advance: impl FnMut(&mut State, f64, Option<f64>) -> [f64; 4],
    mut sink: impl FnMut(f64, &Sample),
) -> (State, Tracker) {
    let mut x = State::zeros();
    let mut tracker = Tracker::new();
    let mut it = input.iter().map(|&v| f64::from(v)).enumerate().peekable();
    while let Some((i, u0)) = it.next() {
        let x_k = x;
        let acc = advance(&mut x, u0, it.peek().map(|&(_, u1)| u1));
        let s = forces::sample(ss, &x_k, acc, compression_only);
        tracker.push(i, &s);
        sink(u0, &s);
    }
    (x, tracker)
}

/// [`integrate`] for the exact step, on the fused [Φ; C] block: outputs at x_k and x_{k+1} in one pass.
#[inline(always)]
fn integrate_exact(
    input: &[f32],
    fused: &Fused,
    mut sink: impl FnMut(f64, &Sample),
) -> (State, Tracker) {
    let mut x = [wide::f64x4::ZERO; 2];
    let mut tracker = Tracker::new();
    let mut emit = |i: usize, u0: f64, o: Outputs| {
        let [seat_force_n, l5s1_force_n, _, _] = o.forces_n.to_array();
        let s = Sample {
            acceleration_ms2: o.acceleration_ms2.to_array(),
            seat_force_n,
            l5s1_force_n,
            contact_lost: seat_force_n < 0.0,
        };
        tracker.push_parts(i, o.acceleration_ms2, &s);
        sink(u0, &s);
    };
    for (i, w) in input.windows(2).enumerate() {
        let u0 = f64::from(w[0]);
        let o = fused.step(&mut x, u0, f64::from(w[1]));
        emit(i, u0, o);
    }
    if let Some(&last) = input.last() {
        emit(input.len() - 1, f64::from(last), fused.outputs(&x));
    }
    let (lo, hi) = (x[0].to_array(), x[1].to_array());
    (
        State::from([lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]]),
        tracker,
    )
}
