use crate::axes::{Axis, Xyz};
use serde::{Deserialize, Serialize};

/// Why a set of samples is not a valid recording.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordingError {
    #[error("sample rate must be a finite number above 0 Hz and at most 100 kHz, got {0}")]
    InvalidRate(f64),
    #[error("the recording is empty: no samples")]
    Empty,
    #[error("axes differ in length: x {x}, y {y}, z {z} samples")]
    LengthMismatch { x: usize, y: usize, z: usize },
    #[error("sample {index} of axis {axis} is not a finite number")]
    NonFinite { axis: Axis, index: usize },
}

/// Sample rate f_s in Hz; finite, strictly positive and at most [`SampleRate::MAX_HZ`] once constructed.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Serialize, Deserialize)]
#[serde(try_from = "f64", into = "f64")]
pub struct SampleRate(f64);

impl SampleRate {
    /// 100 kHz: far above any seat accelerometer (an HVM200 records at 7.2 kHz), and it bounds every
    /// per-second buffer (the 1 s MTVV window, resampler phases) so a typo like `--sample-rate 1e30`
    /// is refused instead of asking for exabytes.
    pub const MAX_HZ: f64 = 100_000.0;

    pub fn new(hz: f64) -> Result<Self, RecordingError> {
        if hz.is_finite() && hz > 0.0 && hz <= Self::MAX_HZ {
            Ok(Self(hz))
        } else {
            Err(RecordingError::InvalidRate(hz))
        }
    }

    pub fn hz(self) -> f64 {
        self.0
    }

    /// Sample period 1/f_s in seconds.
    pub fn period_s(self) -> f64 {
        1.0 / self.0
    }
}

impl TryFrom<f64> for SampleRate {
    type Error = RecordingError;
    fn try_from(hz: f64) -> Result<Self, Self::Error> {
        Self::new(hz)
    }
}

impl From<SampleRate> for f64 {
    fn from(rate: SampleRate) -> f64 {
        rate.0
    }
}

/// A triaxial seat acceleration signal in m/s² on ISO basicentric axes, sampled uniformly.
///
/// Invariants (checked by [`Recording::new`], so no later stage re-checks them): at least one sample,
/// three axes of equal length, every sample finite, a valid [`SampleRate`]. Samples are stored as f32
/// (an 8-hour 1 kHz record is 346 MB, not 691 MB); every computation accumulates in f64.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    rate: SampleRate,
    axes: Xyz<Vec<f32>>,
}

impl Recording {
    pub fn new(
        rate: SampleRate,
        x: Vec<f32>,
        y: Vec<f32>,
        z: Vec<f32>,
    ) -> Result<Self, RecordingError> {
        if x.len() != y.len() || x.len() != z.len() {
            return Err(RecordingError::LengthMismatch {
                x: x.len(),
                y: y.len(),
                z: z.len(),
            });
        }
        if x.is_empty() {
            return Err(RecordingError::Empty);
        }
        let axes = Xyz::new(x, y, z);
        for (axis, samples) in axes.iter() {
            if let Some(index) = samples.iter().position(|v| !v.is_finite()) {
                return Err(RecordingError::NonFinite { axis, index });
            }
        }
        Ok(Self { rate, axes })
    }

    pub fn rate(&self) -> SampleRate {
        self.rate
    }

    /// Number of samples N per axis (≥ 1).
    pub fn len(&self) -> usize {
        self.axes.x.len()
    }

    /// Always false: a recording holds at least one sample. Present for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Measured duration t_m = N / f_s in seconds (the ISO 2631-5 convention).
    pub fn duration_s(&self) -> f64 {
        self.len() as f64 / self.rate.hz()
    }

    pub fn axis(&self, axis: Axis) -> &[f32] {
        self.axes.get(axis)
    }

    pub fn axes(&self) -> &Xyz<Vec<f32>> {
        &self.axes
    }

    pub fn into_axes(self) -> (SampleRate, Xyz<Vec<f32>>) {
        (self.rate, self.axes)
    }

    /// Applies `f` to every sample of every axis, keeping the invariants: a non-finite result is refused.
    pub fn try_map_samples(
        self,
        mut f: impl FnMut(Axis, f32) -> f32,
    ) -> Result<Self, RecordingError> {
        let (rate, axes) = self.into_axes();
        let axes = axes.map(|axis, v| v.into_iter().map(|s| f(axis, s)).collect::<Vec<_>>());
        Self::new(rate, axes.x, axes.y, axes.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rate(hz: f64) -> SampleRate {
        SampleRate::new(hz).unwrap()
    }

    #[test]
    fn rejects_bad_rates() {
        for hz in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e30, 100_001.0] {
            assert!(SampleRate::new(hz).is_err(), "{hz}");
        }
    }

    #[test]
    fn rejects_empty_mismatched_and_non_finite() {
        assert_eq!(
            Recording::new(rate(100.0), vec![], vec![], vec![]),
            Err(RecordingError::Empty)
        );
        assert!(matches!(
            Recording::new(rate(100.0), vec![0.0], vec![0.0, 1.0], vec![0.0]),
            Err(RecordingError::LengthMismatch { .. })
        ));
        assert_eq!(
            Recording::new(
                rate(100.0),
                vec![0.0, 0.0],
                vec![0.0, 0.0],
                vec![0.0, f32::NAN]
            ),
            Err(RecordingError::NonFinite {
                axis: Axis::Z,
                index: 1
            })
        );
    }

    #[test]
    fn duration_is_n_over_fs() {
        let r =
            Recording::new(rate(160.0), vec![0.0; 320], vec![0.0; 320], vec![0.0; 320]).unwrap();
        assert_eq!(r.duration_s(), 2.0);
        assert_eq!(r.len(), 320);
    }
}
