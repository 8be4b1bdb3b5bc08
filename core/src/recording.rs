use crate::axes::{Axis, Xyz};
use crate::channels::{Channel, Site};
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
    #[error("channel {channel} has {len} samples where the seat has {seat}")]
    ChannelLength {
        channel: Channel,
        len: usize,
        seat: usize,
    },
    #[error("sample {index} of channel {channel} is not a finite number")]
    ChannelNonFinite { channel: Channel, index: usize },
    #[error("channel {0} is given twice")]
    ChannelTwice(Channel),
    #[error("channel {0} is a seat axis, not an extra channel")]
    SeatAsExtra(Channel),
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
///
/// It may also hold floor and head channels ([`Channel::EXTRA`]), each as long as the seat's and finite,
/// in [`Channel::EXTRA`] order; every stage that reads only the seat ignores them.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    rate: SampleRate,
    axes: Xyz<Vec<f32>>,
    extras: Vec<(Channel, Vec<f32>)>,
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
        Ok(Self {
            rate,
            axes,
            extras: Vec::new(),
        })
    }

    /// Adds floor and head channels (any subset, any order); each must be as long as the seat's axes and
    /// finite, and no channel may be given twice.
    pub fn with_extras(mut self, extras: Vec<(Channel, Vec<f32>)>) -> Result<Self, RecordingError> {
        for (channel, samples) in extras {
            if channel.site == Site::Seat {
                return Err(RecordingError::SeatAsExtra(channel));
            }
            if self.extras.iter().any(|(c, _)| *c == channel) {
                return Err(RecordingError::ChannelTwice(channel));
            }
            if samples.len() != self.len() {
                return Err(RecordingError::ChannelLength {
                    channel,
                    len: samples.len(),
                    seat: self.len(),
                });
            }
            if let Some(index) = samples.iter().position(|v| !v.is_finite()) {
                return Err(RecordingError::ChannelNonFinite { channel, index });
            }
            self.extras.push((channel, samples));
        }
        self.extras.sort_by_key(|(c, _)| c.extra_index());
        Ok(self)
    }

    /// The samples of an extra channel, if the recording has it.
    pub fn extra(&self, channel: Channel) -> Option<&[f32]> {
        self.extras
            .iter()
            .find(|(c, _)| *c == channel)
            .map(|(_, v)| v.as_slice())
    }

    /// The extra channels held, in [`Channel::EXTRA`] order.
    pub fn extra_channels(&self) -> Vec<Channel> {
        self.extras.iter().map(|(c, _)| *c).collect()
    }

    /// The extra channels and their samples, in [`Channel::EXTRA`] order.
    pub fn extras(&self) -> &[(Channel, Vec<f32>)] {
        &self.extras
    }

    /// Removes and returns the extra channels (the seat signal stays).
    pub fn take_extras(&mut self) -> Vec<(Channel, Vec<f32>)> {
        std::mem::take(&mut self.extras)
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

    /// The rate and the seat axes (any extra channels are dropped).
    pub fn into_axes(self) -> (SampleRate, Xyz<Vec<f32>>) {
        (self.rate, self.axes)
    }

    /// Applies `f` to every sample of every seat axis, keeping the invariants: a non-finite result is
    /// refused. Extra channels are kept as they are.
    pub fn try_map_samples(
        self,
        mut f: impl FnMut(Axis, f32) -> f32,
    ) -> Result<Self, RecordingError> {
        let Self { rate, axes, extras } = self;
        let axes = axes.map(|axis, v| v.into_iter().map(|s| f(axis, s)).collect::<Vec<_>>());
        Self::new(rate, axes.x, axes.y, axes.z)?.with_extras(extras)
    }

    /// x − c on every sample, c = `seat`'s per axis and `extras`' per extra channel (in [`Self::extras`]
    /// order, 0 past its end): the mean removal. Clamped to the f32 range, so every sample stays finite
    /// and nothing needs checking again; in place, split over rayon's pool when on it ([`crate::fork`]).
    pub(crate) fn subtract(mut self, seat: Xyz<f64>, extras: &[f64]) -> Self {
        let shift = |c: f64| {
            move |v: f32| (f64::from(v) - c).clamp(f32::MIN as f64, f32::MAX as f64) as f32
        };
        let Xyz { x, y, z } = &mut self.axes;
        crate::fork::join(
            || crate::fork::map_in_place(x, &shift(seat.x)),
            || {
                crate::fork::join(
                    || crate::fork::map_in_place(y, &shift(seat.y)),
                    || crate::fork::map_in_place(z, &shift(seat.z)),
                )
            },
        );
        for (i, (_, v)) in self.extras.iter_mut().enumerate() {
            crate::fork::map_in_place(v, &shift(extras.get(i).copied().unwrap_or(0.0)));
        }
        self
    }

    /// Applies `f` to every sample of every extra channel, keeping the invariants.
    pub fn try_map_extras(
        mut self,
        mut f: impl FnMut(Channel, f32) -> f32,
    ) -> Result<Self, RecordingError> {
        let extras = self
            .take_extras()
            .into_iter()
            .map(|(c, v)| (c, v.into_iter().map(|s| f(c, s)).collect()))
            .collect();
        self.with_extras(extras)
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
    fn extras_must_match_the_seat_and_be_finite_and_single() {
        let r = Recording::new(rate(10.0), vec![0.0; 3], vec![0.0; 3], vec![0.0; 3]).unwrap();
        let head = Channel::new(Site::Head, Axis::Z);
        let floor = Channel::new(Site::Floor, Axis::Z);
        let ok = r
            .clone()
            .with_extras(vec![(head, vec![1.0; 3]), (floor, vec![2.0; 3])])
            .unwrap();
        assert_eq!(ok.extra_channels(), vec![floor, head], "documented order");
        assert_eq!(ok.extra(floor), Some(&[2.0f32; 3][..]));
        assert!(matches!(
            r.clone().with_extras(vec![(head, vec![1.0; 2])]),
            Err(RecordingError::ChannelLength {
                len: 2,
                seat: 3,
                ..
            })
        ));
        assert!(matches!(
            r.clone()
                .with_extras(vec![(head, vec![1.0, f32::NAN, 0.0])]),
            Err(RecordingError::ChannelNonFinite { index: 1, .. })
        ));
        assert!(matches!(
            r.clone()
                .with_extras(vec![(head, vec![0.0; 3]), (head, vec![0.0; 3])]),
            Err(RecordingError::ChannelTwice(_))
        ));
        assert!(matches!(
            r.with_extras(vec![(Channel::new(Site::Seat, Axis::X), vec![0.0; 3])]),
            Err(RecordingError::SeatAsExtra(_))
        ));
        // Mapping the seat keeps the extras.
        let mapped = ok.try_map_samples(|_, v| v + 1.0).unwrap();
        assert_eq!(mapped.extra(head), Some(&[1.0f32; 3][..]));
    }

    #[test]
    fn duration_is_n_over_fs() {
        let r =
            Recording::new(rate(160.0), vec![0.0; 320], vec![0.0; 320], vec![0.0; 320]).unwrap();
        assert_eq!(r.duration_s(), 2.0);
        assert_eq!(r.len(), 320);
    }
}
