//! Per-sample outputs from the state (body accelerations, seat and L5/S1 forces) and their summaries.
//!
//! Forces are compression-positive totals, static + dynamic: F_0 = g·Σm + k0(−y0) + c0(−y0') on the seat,
//! F_1 = g·Σ_{i≥1} m_i + k1(y0 − y1) + c1(y0' − y1') at L5/S1.

use super::model::{State, StateSpace};
use serde::{Deserialize, Serialize};
use wide::f64x4;

/// Extremes of a total force over the record.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ForceSummary {
    /// The static part g·Σ m_i of the bodies the element carries, N.
    #[serde(rename = "static")]
    pub static_n: f64,
    pub max: f64,
    pub min: f64,
    /// Time of the maximum (first occurrence), s from the first sample.
    pub t_max_s: f64,
    /// Time of the minimum (first occurrence), s.
    pub t_min_s: f64,
}

/// Maximum and minimum of a signal.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Extremes {
    pub max: f64,
    pub min: f64,
}

/// One body's absolute (dynamic, z up) acceleration extremes.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct BodySummary {
    pub name: String,
    pub acceleration_ms2: Extremes,
}

/// The outputs at one sample instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// z_i'', m/s², bottom-up.
    pub acceleration_ms2: [f64; 4],
    pub seat_force_n: f64,
    pub l5s1_force_n: f64,
    /// The linear seat element is in tension here (F_0 < 0); with compression-only contact F_0 is then 0.
    pub contact_lost: bool,
}

/// Outputs at state x, given the body accelerations there. With compression-only contact a would-be
/// tension is removed from F_0; the caller's accelerations carry the same clamp (the integrator's
/// right-hand side applies it to body 0), so F_0 = Σ m_i (z_i'' + g) still holds.
#[inline(always)]
pub fn sample(
    ss: &StateSpace,
    x: &State,
    acceleration_ms2: [f64; 4],
    compression_only: bool,
) -> Sample {
    let mut seat = ss.static_seat_n + ss.seat_force_dynamic(x);
    let contact_lost = seat < 0.0;
    if compression_only && contact_lost {
        seat = 0.0;
    }
    Sample {
        acceleration_ms2,
        seat_force_n: seat,
        l5s1_force_n: ss.static_l5s1_n + ss.l5s1_force_dynamic(x),
        contact_lost,
    }
}

#[derive(Clone, Copy)]
struct Track {
    max: f64,
    min: f64,
    i_max: usize,
    i_min: usize,
}

impl Track {
    const EMPTY: Self = Self {
        max: f64::NEG_INFINITY,
        min: f64::INFINITY,
        i_max: 0,
        i_min: 0,
    };

    #[inline(always)]
    fn push(&mut self, i: usize, v: f64) {
        if v > self.max {
            self.max = v;
            self.i_max = i;
        }
        if v < self.min {
            self.min = v;
            self.i_min = i;
        }
    }
}

/// Running extremes of every output, and the number of samples without seat contact. The accelerations'
/// extremes need no time, so they are lane-wise vector max/min (a non-finite value only arises in a
/// diverged run, which is reported as an error instead).
pub(crate) struct Tracker {
    acc_max: f64x4,
    acc_min: f64x4,
    seat: Track,
    l5s1: Track,
    lost_samples: u64,
}

impl Tracker {
    pub fn new() -> Self {
        Self {
            acc_max: f64x4::splat(f64::NEG_INFINITY),
            acc_min: f64x4::splat(f64::INFINITY),
            seat: Track::EMPTY,
            l5s1: Track::EMPTY,
            lost_samples: 0,
        }
    }

    #[inline(always)]
    pub fn push(&mut self, i: usize, s: &Sample) {
        self.push_parts(i, f64x4::new(s.acceleration_ms2), s);
    }

    /// [`Tracker::push`] with the accelerations already in a vector.
    #[inline(always)]
    pub fn push_parts(&mut self, i: usize, acceleration_ms2: f64x4, s: &Sample) {
        self.acc_max = acceleration_ms2.fast_max(self.acc_max);
        self.acc_min = acceleration_ms2.fast_min(self.acc_min);
        self.seat.push(i, s.seat_force_n);
        self.l5s1.push(i, s.l5s1_force_n);
        self.lost_samples += u64::from(s.contact_lost);
    }

    /// (seat, l5s1, per-body extremes, samples without contact), times at dt per sample.
    pub fn finish(
        &self,
        ss: &StateSpace,
        names: [&str; 4],
        dt_s: f64,
    ) -> (ForceSummary, ForceSummary, Vec<BodySummary>, u64) {
        let force = |t: &Track, static_n: f64| ForceSummary {
            static_n,
            max: t.max,
            min: t.min,
            t_max_s: t.i_max as f64 * dt_s,
            t_min_s: t.i_min as f64 * dt_s,
        };
        let (max, min) = (self.acc_max.to_array(), self.acc_min.to_array());
        let bodies = names
            .iter()
            .zip(max.iter().zip(&min))
            .map(|(name, (&max, &min))| BodySummary {
                name: (*name).to_owned(),
                acceleration_ms2: Extremes { max, min },
            })
            .collect();
        (
            force(&self.seat, ss.static_seat_n),
            force(&self.l5s1, ss.static_l5s1_n),
            bodies,
            self.lost_samples,
        )
    }
}
