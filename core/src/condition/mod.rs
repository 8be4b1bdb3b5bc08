//! Conditioning between ingest and the assessments: DC/gravity removal, resampling to the rate a
//! standard needs (160 Hz for ISO 2631-5), and quality flags (clipping, a DC-coupled sensor's 1 g).

mod clipping;
mod gravity;
mod resample;

pub use clipping::detect_clipping;
pub use gravity::{GravityRemoval, UnknownGravityRemoval, condition};
pub use resample::{resample, resample_pieces};

use crate::{Axis, Recording, Warning, Xyz};

/// A recording after DC removal, with what was removed and what was noticed.
#[derive(Clone, Debug, PartialEq)]
pub struct Conditioned {
    pub recording: Recording,
    /// The per-axis mean that was subtracted, m/s² (0 with [`GravityRemoval::None`]).
    pub offsets_removed_ms2: Xyz<f64>,
    /// The axis whose mean is within ±15 % of 1 g (either sign): a DC-coupled sensor.
    pub gravity_detected: Option<Axis>,
    pub warnings: Vec<Warning>,
}
