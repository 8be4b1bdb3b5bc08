//! The fused streaming pass of `evaluate`: each 160 Hz seat sample goes through its lumbar model and the
//! peak rule into D_k at once, so no full-length response is stored.

use super::{
    AxisDose, LumbarRnn, LumbarSdof, PeakDetector, Polarity, SixthPowerNorm, daily_dose_ms2,
};
use crate::axes::Xyz;

/// One axis' peak rule feeding D_k as the response streams past.
struct AxisAccumulator {
    detector: PeakDetector,
    dose: SixthPowerNorm,
}

impl AxisAccumulator {
    fn new(polarity: Polarity) -> Self {
        Self {
            detector: PeakDetector::new(polarity),
            dose: SixthPowerNorm::new(),
        }
    }

    #[inline]
    fn push(&mut self, response_ms2: f64) {
        if let Some(peak) = self.detector.push(response_ms2) {
            self.dose.push(peak);
        }
    }

    fn finish(mut self, t_d_s: f64, t_m_s: f64) -> AxisDose {
        if let Some(peak) = self.detector.finish() {
            self.dose.push(peak);
        }
        let dose_ms2 = self.dose.value();
        AxisDose {
            peaks: self.dose.count(),
            dose_ms2,
            daily_dose_ms2: daily_dose_ms2(dose_ms2, t_d_s, t_m_s),
            max_peak_ms2: self.dose.max(),
        }
    }
}

/// D_k and D_kd on every axis: x, y through the SDOF model (both signs), z through the network (positive).
pub(super) fn axis_doses(seat: &Xyz<Vec<f32>>, t_d_s: f64, t_m_s: f64) -> Xyz<AxisDose> {
    let mut models = Models::new();
    models.push(&seat.x, &seat.y, &seat.z);
    models.finish(t_d_s, t_m_s)
}

/// The three lumbar models and their peak rules, fed piece by piece in time order (a piece continues
/// where the last ended, so any split gives the same doses bit for bit).
pub struct Models {
    sdof_x: LumbarSdof,
    sdof_y: LumbarSdof,
    rnn_z: LumbarRnn,
    acc: Xyz<AxisAccumulator>,
}

impl Default for Models {
    fn default() -> Self {
        Self::new()
    }
}

impl Models {
    pub fn new() -> Self {
        Self {
            sdof_x: LumbarSdof::new(),
            sdof_y: LumbarSdof::new(),
            rnn_z: LumbarRnn::new(),
            acc: Xyz::new(
                AxisAccumulator::new(Polarity::BothSigns),
                AxisAccumulator::new(Polarity::BothSigns),
                AxisAccumulator::new(Polarity::PositiveOnly),
            ),
        }
    }

    /// The next samples of the 160 Hz seat signal, equal lengths (the shortest bounds the piece).
    /// Picks the widest vector unit the CPU has for the network's 8-lane hidden layer. Both paths perform
    /// the same IEEE operations in the same order (no FMA contraction), so their results are bit-identical.
    pub fn push(&mut self, x: &[f32], y: &[f32], z: &[f32]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: AVX2 support was detected on this CPU just above.
            return unsafe { self.push_avx2(x, y, z) };
        }
        self.push_portable(x, y, z)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn push_avx2(&mut self, x: &[f32], y: &[f32], z: &[f32]) {
        self.push_portable(x, y, z)
    }

    /// One pass over the three axes: the x/y filters' work overlaps the z network's sample-to-sample
    /// dependency chain, and each seat sample is read once.
    #[inline(always)]
    fn push_portable(&mut self, x: &[f32], y: &[f32], z: &[f32]) {
        for ((&x, &y), &z) in x.iter().zip(y).zip(z) {
            self.acc.x.push(self.sdof_x.step(f64::from(x)));
            self.acc.y.push(self.sdof_y.step(f64::from(y)));
            self.acc.z.push(self.rnn_z.step(f64::from(z)));
        }
    }

    /// D_k and D_kd per axis over t_m (the samples pushed) scaled to t_d.
    pub fn finish(self, t_d_s: f64, t_m_s: f64) -> Xyz<AxisDose> {
        self.acc.map(|_, a| a.finish(t_d_s, t_m_s))
    }
}
