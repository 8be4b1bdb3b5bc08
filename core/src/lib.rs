//! spinedose-core: the pure numerical core of spinedose.
//!
//! No I/O beyond `std::io::Read` for parsers, no async, no database: every function here is a computation on
//! values, so the service, the CLI, the tests and the benchmarks all call the same code.

/// Axis names, per-axis triples and quality warnings shared by every stage.
pub mod axes;
/// Exposure (daily hours, days per year, working life) and subject (age, body mass) inputs, parsed.
pub mod exposure;
/// ISO 2631-1:1997 weightings (Wk, Wd, Wc), a_w, MTVV, VDV, A(8) and Directive 2002/44/EC classes.
pub mod iso2631_1;
/// `Recording`: a validated triaxial seat acceleration signal in m/s² at a uniform rate.
pub mod recording;

pub use axes::{Axis, Warning, Xyz};
pub use exposure::{BodyMass, Exposure, ExposureError, ExposureInput, Subject, SubjectInput};
pub use recording::{Recording, RecordingError, SampleRate};

/// Standard gravity, m/s² (ISO 80000-3; used for unit conversion and static forces everywhere).
pub const G_MS2: f64 = 9.80665;
