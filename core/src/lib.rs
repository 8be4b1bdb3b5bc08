//! spinedose-core: the pure numerical core of spinedose.
//!
//! No I/O beyond `std::io::Read` for parsers, no async, no database: every function here is a computation on
//! values, so the service, the CLI, the tests and the benchmarks all call the same code.

/// Axis names, per-axis triples and quality warnings shared by every stage.
pub mod axes;
/// Exposure (daily hours, days per year, working life) and subject (age, body mass) inputs, parsed.
pub mod exposure;
/// Ayari et al. Injury Risk Factor: IRF = 100·σ/σ_u(age), from the seat peak (Eq. 2) or the model's L5/S1 force.
pub mod irf;
/// `Recording`: a validated triaxial seat acceleration signal in m/s² at a uniform rate.
pub mod recording;
/// The 4-body lumped spine model: parameters, state space, RK4 and exact step, forces, modes, FRFs.
pub mod spine;

pub use axes::{Axis, Warning, Xyz};
pub use exposure::{BodyMass, Exposure, ExposureError, ExposureInput, Subject, SubjectInput};
pub use recording::{Recording, RecordingError, SampleRate};

/// Standard gravity, m/s² (ISO 80000-3; used for unit conversion and static forces everywhere).
pub const G_MS2: f64 = 9.80665;
