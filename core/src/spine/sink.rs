//! Where the model's per-sample output goes while it runs, so an 8-hour record never holds its series
//! whole: the service decimates it for plots ([`DecimatingSink`]), the CLI streams it to a CSV file.

use crate::decimate::{RowDecimator, SeriesPoints};

/// The signals of one output row, in order (the `--series` columns without `t_s` and unit suffix).
pub const SIGNALS: [&str; 7] = [
    "seat_z",
    "pelvis_z",
    "lower_torso_z",
    "upper_torso_z",
    "head_neck_z",
    "seat_force",
    "l5s1_force",
];

/// Unit of a signal of [`SIGNALS`]: m/s² for accelerations, N for forces.
pub fn unit(signal: &str) -> &'static str {
    if signal.ends_with("_force") {
        "N"
    } else {
        "m/s^2"
    }
}

/// One output instant in [`SIGNALS`] order: the seat input and absolute body accelerations (dynamic part,
/// z up, m/s²), the total (static + dynamic) seat and L5/S1 compression forces (N); f32, as stored.
pub type SeriesRow = [f32; 7];

/// Receives every row of a model run, in time order (row k at k / f_s).
pub trait SeriesSink {
    fn push(&mut self, row: &SeriesRow);
}

/// Min/max decimation of every signal while the model runs.
#[derive(Clone, Debug)]
pub struct DecimatingSink {
    signals: RowDecimator<7>,
}

impl DecimatingSink {
    /// For a run of `n` samples at `rate_hz`, keeping at most `max_points` points per signal.
    pub fn new(n: usize, rate_hz: f64, max_points: usize) -> Self {
        Self {
            signals: RowDecimator::new(n, rate_hz, max_points),
        }
    }

    /// Each signal's points, named as in [`SIGNALS`].
    pub fn finish(self) -> Vec<(&'static str, SeriesPoints)> {
        SIGNALS
            .iter()
            .zip(self.signals.finish())
            .map(|(&name, points)| (name, points))
            .collect()
    }
}

impl SeriesSink for DecimatingSink {
    #[inline]
    fn push(&mut self, row: &SeriesRow) {
        self.signals.push(row);
    }
}
