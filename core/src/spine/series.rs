//! The model's full-rate time series (the CLI's `--series` CSV, the dashboard's plots).

use super::forces::Sample;
use std::slice::IterMut;

/// One value per input sample: the seat input, absolute body accelerations (dynamic part, z up) and the
/// total (static + dynamic) seat and L5/S1 compression forces.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Series {
    pub rate_hz: f64,
    pub seat_z_ms2: Vec<f32>,
    pub pelvis_z_ms2: Vec<f32>,
    pub lower_torso_z_ms2: Vec<f32>,
    pub upper_torso_z_ms2: Vec<f32>,
    pub head_neck_z_ms2: Vec<f32>,
    pub seat_force_n: Vec<f32>,
    pub l5s1_force_n: Vec<f32>,
}

impl Series {
    /// CSV header of [`Series::row`], in order.
    pub const COLUMNS: [&'static str; 8] = [
        "t_s",
        "seat_z_ms2",
        "pelvis_z_ms2",
        "lower_torso_z_ms2",
        "upper_torso_z_ms2",
        "head_neck_z_ms2",
        "seat_force_n",
        "l5s1_force_n",
    ];

    /// n zero samples per column (calloc'd: the pages are only touched when written).
    pub(crate) fn zeroed(rate_hz: f64, n: usize) -> Self {
        let v = || vec![0.0f32; n];
        Self {
            rate_hz,
            seat_z_ms2: v(),
            pelvis_z_ms2: v(),
            lower_torso_z_ms2: v(),
            upper_torso_z_ms2: v(),
            head_neck_z_ms2: v(),
            seat_force_n: v(),
            l5s1_force_n: v(),
        }
    }

    /// A cursor writing one sample into every column at a time, in order.
    pub(crate) fn columns_mut(&mut self) -> ColumnsMut<'_> {
        ColumnsMut {
            seat: self.seat_z_ms2.iter_mut(),
            bodies: [
                self.pelvis_z_ms2.iter_mut(),
                self.lower_torso_z_ms2.iter_mut(),
                self.upper_torso_z_ms2.iter_mut(),
                self.head_neck_z_ms2.iter_mut(),
            ],
            seat_force: self.seat_force_n.iter_mut(),
            l5s1_force: self.l5s1_force_n.iter_mut(),
        }
    }

    pub fn len(&self) -> usize {
        self.seat_z_ms2.len()
    }

    pub fn is_empty(&self) -> bool {
        self.seat_z_ms2.is_empty()
    }

    /// Row i in [`Series::COLUMNS`] order (t_s = i / rate_hz); None past the end.
    pub fn row(&self, i: usize) -> Option<[f64; 8]> {
        let at = |v: &[f32]| v.get(i).map(|&x| f64::from(x));
        Some([
            i as f64 / self.rate_hz,
            at(&self.seat_z_ms2)?,
            at(&self.pelvis_z_ms2)?,
            at(&self.lower_torso_z_ms2)?,
            at(&self.upper_torso_z_ms2)?,
            at(&self.head_neck_z_ms2)?,
            at(&self.seat_force_n)?,
            at(&self.l5s1_force_n)?,
        ])
    }

    /// Every row in order.
    pub fn rows(&self) -> impl Iterator<Item = [f64; 8]> + '_ {
        (0..self.len()).map_while(|i| self.row(i))
    }

    /// Body i's acceleration series, bottom-up (0 pelvis … 3 head/neck).
    pub fn body_acceleration_ms2(&self, i: usize) -> Option<&[f32]> {
        match i {
            0 => Some(&self.pelvis_z_ms2),
            1 => Some(&self.lower_torso_z_ms2),
            2 => Some(&self.upper_torso_z_ms2),
            3 => Some(&self.head_neck_z_ms2),
            _ => None,
        }
    }
}

/// Writes samples into a [`Series`] sized beforehand; samples past the end are dropped.
pub(crate) struct ColumnsMut<'a> {
    seat: IterMut<'a, f32>,
    bodies: [IterMut<'a, f32>; 4],
    seat_force: IterMut<'a, f32>,
    l5s1_force: IterMut<'a, f32>,
}

impl ColumnsMut<'_> {
    #[inline(always)]
    pub fn write(&mut self, seat_z_ms2: f64, s: &Sample) {
        let put = |it: &mut IterMut<'_, f32>, v: f64| {
            if let Some(slot) = it.next() {
                *slot = v as f32;
            }
        };
        put(&mut self.seat, seat_z_ms2);
        for (it, &a) in self.bodies.iter_mut().zip(&s.acceleration_ms2) {
            put(it, a);
        }
        put(&mut self.seat_force, s.seat_force_n);
        put(&mut self.l5s1_force, s.l5s1_force_n);
    }
}
