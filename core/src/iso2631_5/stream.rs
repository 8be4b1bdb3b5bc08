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
    run_models(seat).map(|_, a| a.finish(t_d_s, t_m_s))
}

/// Picks the widest vector unit the CPU has for the network's 8-lane hidden layer. Both paths perform the
/// same IEEE operations in the same order (no FMA contraction), so their results are bit-identical.
fn run_models(seat: &Xyz<Vec<f32>>) -> Xyz<AxisAccumulator> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: AVX2 support was detected on this CPU just above.
        return unsafe { run_models_avx2(seat) };
    }
    run_models_portable(seat)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_models_avx2(seat: &Xyz<Vec<f32>>) -> Xyz<AxisAccumulator> {
    run_models_portable(seat)
}

/// One pass over the three axes: the x/y filters' work overlaps the z network's sample-to-sample
/// dependency chain, and each seat sample is read once.
#[inline(always)]
fn run_models_portable(seat: &Xyz<Vec<f32>>) -> Xyz<AxisAccumulator> {
    let (mut sdof_x, mut sdof_y, mut rnn_z) =
        (LumbarSdof::new(), LumbarSdof::new(), LumbarRnn::new());
    let mut acc = Xyz::new(
        AxisAccumulator::new(Polarity::BothSigns),
        AxisAccumulator::new(Polarity::BothSigns),
        AxisAccumulator::new(Polarity::PositiveOnly),
    );
    for ((&x, &y), &z) in seat.x.iter().zip(&seat.y).zip(&seat.z) {
        acc.x.push(sdof_x.step(f64::from(x)));
        acc.y.push(sdof_y.step(f64::from(y)));
        acc.z.push(rnn_z.step(f64::from(z)));
    }
    acc
}
