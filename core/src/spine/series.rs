//! The model's full-rate time series (the CLI's `--series` CSV, the dashboard's plots).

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

    pub(crate) fn with_capacity(rate_hz: f64, n: usize) -> Self {
        let v = || Vec::with_capacity(n);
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
