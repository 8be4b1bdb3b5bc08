//! spinedose-core: the pure numerical core of spinedose.
//!
//! No I/O beyond `std::io::Read` for parsers, no async, no database: every function here is a computation on
//! values, so the service, the CLI, the tests and the benchmarks all call the same code.

/// The label of the activity an assessed recording stands for (`exposure.activity`).
pub mod activity;
/// The whole pipeline: Recording + Exposure + Subject → Report (and the model's series).
pub mod assessment;
/// Axis names, per-axis triples and quality warnings shared by every stage.
pub mod axes;
/// Floor and head channels measured besides the seat: their sites, names and order.
pub mod channels;
/// Conditioning: DC/gravity removal, anti-aliased resampling, clipping and gravity flags.
pub mod condition;
/// Min/max decimation of time series, streaming and on stored points.
pub mod decimate;
/// Exposure (daily hours, days per year, working life) and subject (age, body mass) inputs, parsed.
pub mod exposure;
/// Fork-join inside a stage, concurrent only on rayon's pool.
pub mod fork;
/// Seed 000's validation: the 4-body model's predicted head acceleration against a measured one.
pub mod head_validation;
/// Reading CSV, telematics JSON and raw f32 recordings into a `Recording`, with located errors.
pub mod ingest;
/// Ayari et al.'s Injury Risk Factor: σ_u(age), the seat route and the spine-model route.
pub mod irf;
/// ISO 2631-1:1997 / Directive 2002/44/EC: Wk/Wd/Wc weightings, a_w, MTVV, VDV, A(8), daily VDV, classes.
pub mod iso2631_1;
/// ISO 2631-5:2004: lumbar SDOF/RNN responses, peaks, D_k, D_kd, S_ed and R by year.
pub mod iso2631_5;
/// ISO 2631-5:2018: clause 5 seat-to-spine filter, D_z, D_zd, Annex C S_d, R by year and injury probability.
pub mod iso2631_5_2018;
/// The stages that read the floor and head channels: seat isolation, the model against the head, the fit.
pub mod measured_channels;
/// Fitting the spine model's stiffness and damping scales to a measured seat-to-head transmissibility.
pub mod model_fit;
/// An operator's day from several activities: per-axis A(8), VDV, HSE points, ISO 2631-5 D_kd and S_ed.
pub mod operator_day;
/// The assessment request as clients write it (exposure, subject, options) and its one parser.
pub mod options;
/// The operator's profile as an assessment sees it: the fields it fills and where each figure came from.
pub mod profile;
/// `Recording`: a validated triaxial seat acceleration signal in m/s² at a uniform rate.
pub mod recording;
/// The report contract: the JSON object `analyze` prints and the API returns.
pub mod report;
/// ISO 10326-1 SEAT value (a_w and VDV forms), floor-to-seat transmissibility and its resonance.
pub mod seat_isolation;
/// The subject's sex (male | female), which selects ISO 2631-5:2018 Annex C's reference subject.
pub mod sex;
/// Welch cross-spectra: the H1 transfer estimate and coherence between two channels (floor → seat, seat → head).
pub mod spectral;
/// The 4-body seated-occupant spine model: parameters, state space, RK4 and exact integrators, forces, modes, FRFs.
pub mod spine;
/// A linear base-excited vertical seat suspension (f_n, ζ): its closed-form transmissibility and exact filter.
pub mod suspension;
#[cfg(test)]
/// Seeded noise for the tests (SplitMix64, Gaussian white noise).
mod test_signals;
/// What-if scenarios (a suspension seat, a shorter day, another body mass) and their comparison.
pub mod what_if;
/// An operator's working life: ISO 2631-5:2004 R year by year from the recorded days' S_ed, with projections.
pub mod working_life;

pub use activity::ActivityLabel;
pub use axes::{Axis, Warning, Xyz};
pub use channels::{Channel, Site};
pub use exposure::{BodyMass, Exposure, ExposureError, ExposureInput, Subject, SubjectInput};
pub use recording::{Recording, RecordingError, SampleRate};
pub use sex::Sex;

/// Standard gravity, m/s² (ISO 80000-3; used for unit conversion and static forces everywhere).
pub const G_MS2: f64 = 9.80665;
