//! The evaluation: checks of the recording, one streaming pass that weights the three axes (Wd on x and
//! y, Wk on z) and folds each weighted sample into the clause 6 metrics, then the daily values of
//! [`Iso2631_1Report`].

use super::biquad::{Filter, PairFilter};
use super::daily::{self, Activity, SEATED_HEALTH_K, combine_activities};
use super::limits::{HealthGuidanceZone, LimitProfile};
use super::metrics::{self, MetricsAccumulator, WeightedMetrics};
use super::report::{AxisExposure, Eu2002_44, HealthGuidance, Iso2631_1Report};
use super::weighting::{Weighting, design};
use crate::axes::{Axis, Warning, Xyz};
use crate::exposure::Exposure;
use crate::recording::{Recording, SampleRate};

/// Below this rate the weighting cannot be realised at all (its 12.5 Hz transition would sit near Nyquist).
pub const MIN_SAMPLE_RATE_HZ: f64 = 20.0;
/// Below 2 × 80 Hz the health band 0.5–80 Hz is not covered.
pub const HEALTH_BAND_RATE_HZ: f64 = 160.0;
/// The band-limiting filters ring for 2–3 s; shorter records than this get a warning.
pub const SHORT_RECORD_S: f64 = 20.0;
/// A mean above this on any axis means the signal was not conditioned (gravity or tilt offset left in).
pub const OFFSET_WARNING_MS2: f64 = 0.1;

/// What stops an ISO 2631-1 evaluation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Iso2631_1Error {
    #[error(
        "sample rate {fs_hz} Hz is below {MIN_SAMPLE_RATE_HZ} Hz: the ISO 2631-1 weightings cannot be \
         realised (at least {HEALTH_BAND_RATE_HZ} Hz is needed to cover the 0.5–80 Hz health band)"
    )]
    SampleRateTooLow { fs_hz: f64 },
    #[error("activity {field}: {message}")]
    InvalidActivity {
        field: &'static str,
        message: String,
    },
}

/// The seated health weighting of each axis (ISO 2631-1 7.2.2): Wd on x and y, Wk on z.
pub const SEATED_HEALTH_WEIGHTING: Xyz<Weighting> = Xyz {
    x: Weighting::Wd,
    y: Weighting::Wd,
    z: Weighting::Wk,
};

/// ISO 2631-1 evaluation of a conditioned (mean-removed) seat recording at its own sample rate.
///
/// Refuses rates below 20 Hz; warns for records under 20 s (`iso2631_1_short_record`), rates under
/// 160 Hz (`iso2631_1_health_band_not_covered`), records under 1 s (`iso2631_1_mtvv_unavailable`) and a
/// mean above 0.1 m/s² left in the signal (`iso2631_1_offset_present`).
pub fn evaluate(
    recording: &Recording,
    exposure: &Exposure,
    profile: &LimitProfile,
    warnings: &mut Vec<Warning>,
) -> Result<Iso2631_1Report, Iso2631_1Error> {
    let fs = recording.rate();
    let fs_hz = fs.hz();
    if fs_hz < MIN_SAMPLE_RATE_HZ {
        return Err(Iso2631_1Error::SampleRateTooLow { fs_hz });
    }
    let measured_s = recording.duration_s();
    if fs_hz < HEALTH_BAND_RATE_HZ {
        warnings.push(Warning::new(
            "iso2631_1_health_band_not_covered",
            format!(
                "sample rate {fs_hz} Hz is below {HEALTH_BAND_RATE_HZ} Hz: the ISO 2631-1 health band up to 80 Hz is \
                 not covered, weighted values miss content above {:.0} Hz",
                fs_hz / 2.0
            ),
        ));
    }
    if measured_s < metrics::RUNNING_RMS_TAU_S {
        warnings.push(Warning::new(
            "iso2631_1_mtvv_unavailable",
            format!(
                "record of {measured_s:.3} s is shorter than the 1 s running r.m.s. window: no MTVV"
            ),
        ));
    }
    if measured_s < SHORT_RECORD_S {
        warnings.push(Warning::new(
            "iso2631_1_short_record",
            format!(
                "record of {measured_s:.1} s is shorter than {SHORT_RECORD_S} s: the band-limiting filters ring for \
                 2–3 s, so ISO 2631-1 values are uncertain"
            ),
        ));
    }

    let (metrics, means) = weigh(recording);
    for (axis, &mean) in means.iter() {
        if mean.abs() > OFFSET_WARNING_MS2 {
            warnings.push(Warning::new(
                "iso2631_1_offset_present",
                format!(
                    "axis {axis} has a mean of {mean:.3} m/s^2: the signal was not mean-removed, so the weighting \
                     starts on a step and crest factor and MTVV are inflated"
                ),
            ));
        }
    }

    let exposure_s = exposure.daily_exposure_s();
    let activity = Activity::new(
        metrics.map(|_, m| m.a_w_ms2),
        metrics.map(|_, m| m.vdv_ms175),
        exposure_s,
        measured_s,
    )?;
    let daily = combine_activities(&[activity]);

    let axes = Xyz::from_fn(|axis| {
        let m = metrics.get(axis);
        let k = *SEATED_HEALTH_K.get(axis);
        let a8 = *daily.a8_axes_ms2.get(axis);
        AxisExposure {
            weighting: *SEATED_HEALTH_WEIGHTING.get(axis),
            k,
            a_w_ms2: m.a_w_ms2,
            peak_ms2: m.peak_ms2,
            crest_factor: m.crest_factor,
            crest_factor_above_9: m
                .crest_factor
                .is_some_and(|c| c > metrics::CREST_FACTOR_LIMIT),
            mtvv_ms2: m.mtvv_ms2,
            mtvv_exp_ms2: m.mtvv_exp_ms2,
            vdv_ms175: m.vdv_ms175,
            mtvv_ratio: m.mtvv_ratio(),
            vdv_ratio: m.vdv_ratio(),
            additional_methods: m.additional_methods(),
            a8_ms2: a8,
            vdv_daily_ms175: *daily.vdv_axes_ms175.get(axis),
            hse_points: daily::hse_points(a8),
            time_to_action_h: daily::time_to_reach_a8_h(
                *profile.a8_action_ms2.get(axis),
                k,
                m.a_w_ms2,
            ),
            time_to_limit_h: daily::time_to_reach_a8_h(
                *profile.a8_limit_ms2.get(axis),
                k,
                m.a_w_ms2,
            ),
            time_to_vdv_action_h: daily::time_to_reach_vdv_h(
                *profile.vdv_action_ms175.get(axis),
                k,
                m.vdv_ms175,
                measured_s,
            ),
            time_to_vdv_limit_h: daily::time_to_reach_vdv_h(
                *profile.vdv_limit_ms175.get(axis),
                k,
                m.vdv_ms175,
                measured_s,
            ),
        }
    });

    let vector_sum_ms2 = Axis::ALL
        .iter()
        .map(|&axis| (SEATED_HEALTH_K.get(axis) * metrics.get(axis).a_w_ms2).powi(2))
        .sum::<f64>()
        .sqrt();
    let zone = HealthGuidanceZone::default();
    let additional_methods = axes.iter().any(|(_, a)| a.additional_methods);
    Ok(Iso2631_1Report {
        additional_methods,
        axes,
        a8_ms2: daily.a8_ms2,
        a8_axis: daily.a8_axis,
        vdv_daily_ms175: daily.vdv_daily_ms175,
        vdv_axis: daily.vdv_axis,
        vector_sum_ms2,
        hse_points: daily::hse_points(daily.a8_ms2),
        eu_2002_44: Eu2002_44 {
            a8: profile.classify_a8(&daily.a8_axes_ms2),
            vdv: profile.classify_vdv(&daily.vdv_axes_ms175),
        },
        profile: profile.name.clone(),
        thresholds: profile.clone(),
        health_guidance: HealthGuidance {
            a8: zone.a8_position(daily.a8_ms2),
            vdv: zone.vdv_position(daily.vdv_daily_ms175),
            zone,
        },
        measured_s,
        exposure_s,
    })
}

/// Weighs the three axes in one pass and returns their clause 6 metrics and the input means.
fn weigh(recording: &Recording) -> (Xyz<WeightedMetrics>, Xyz<f64>) {
    let rate = recording.rate();
    let (wd, wk) = (design(Weighting::Wd, rate), design(Weighting::Wk, rate));
    // x and y share Wd (3 sections): one packed two-lane cascade; z Wk (4 sections) unrolled. The dynamic
    // filters only if the designs ever change length.
    match (wd.paired_filter::<3>(), wk.fixed_filter::<4>()) {
        (Some(xy), Some(z)) => weigh_with(recording, xy, z),
        _ => weigh_with(recording, [wd.filter(), wd.filter()], wk.filter()),
    }
}

/// Samples per block of the weighting loop (3 × 512 f64 = 12 KiB, in L1).
const BLOCK: usize = 512;

/// x and y (one paired cascade) beside z: two independent passes, concurrent on rayon's pool
/// ([`crate::fork`]); each axis is filtered and summed in the same order either way.
fn weigh_with(
    recording: &Recording,
    fxy: impl PairFilter + Send,
    fz: impl Filter + Send,
) -> (Xyz<WeightedMetrics>, Xyz<f64>) {
    let axes = recording.axes();
    let fs = recording.rate();
    let (([mx, my], [sx, sy]), (mz, sz)) = crate::fork::join(
        || weigh_pair(fs, &axes.x, &axes.y, fxy),
        || weigh_one(fs, &axes.z, fz),
    );
    let n = recording.len() as f64;
    (Xyz::new(mx, my, mz), Xyz::new(sx / n, sy / n, sz / n))
}

/// The metrics and the sum of two axes through one paired filter.
fn weigh_pair(
    fs: SampleRate,
    x: &[f32],
    y: &[f32],
    mut f: impl PairFilter,
) -> ([WeightedMetrics; 2], [f64; 2]) {
    let (mut ax, mut ay) = (MetricsAccumulator::new(fs), MetricsAccumulator::new(fs));
    let mut sums = [0.0f64; 2];
    // Two short loops per block instead of one long one: each body fits the CPU's reorder window, so
    // consecutive samples' independent filter sections and metric sums overlap.
    let (mut bx, mut by) = ([0.0f64; BLOCK], [0.0f64; BLOCK]);
    for (cx, cy) in x.chunks(BLOCK).zip(y.chunks(BLOCK)) {
        let outputs = bx.iter_mut().zip(by.iter_mut());
        for ((ox, oy), (&x, &y)) in outputs.zip(cx.iter().zip(cy)) {
            let (x, y) = (f64::from(x), f64::from(y));
            sums[0] += x;
            sums[1] += y;
            [*ox, *oy] = f.step2([x, y]);
        }
        let len = cx.len();
        ax.push_block(bx.get(..len).unwrap_or_default());
        ay.push_block(by.get(..len).unwrap_or_default());
    }
    ([ax.finish(), ay.finish()], sums)
}

/// The metrics and the sum of one axis through its filter.
fn weigh_one(fs: SampleRate, z: &[f32], mut f: impl Filter) -> (WeightedMetrics, f64) {
    let mut az = MetricsAccumulator::new(fs);
    let mut sum = 0.0f64;
    let mut bz = [0.0f64; BLOCK];
    for cz in z.chunks(BLOCK) {
        for (oz, &z) in bz.iter_mut().zip(cz) {
            let z = f64::from(z);
            sum += z;
            *oz = f.step(z);
        }
        az.push_block(bz.get(..cz.len()).unwrap_or_default());
    }
    (az.finish(), sum)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::iso2631_1::Class;
    use crate::recording::SampleRate;

    fn quiet(fs_hz: f64, n: usize) -> Recording {
        Recording::new(
            SampleRate::new(fs_hz).unwrap(),
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
        )
        .unwrap()
    }

    #[test]
    fn refuses_below_20_hz_and_warns_for_short_and_slow_records() {
        let mut w = Vec::new();
        let e = evaluate(
            &quiet(19.9, 100),
            &Exposure::default(),
            &LimitProfile::eu(),
            &mut w,
        );
        assert!(matches!(e, Err(Iso2631_1Error::SampleRateTooLow { .. })));
        let r = evaluate(
            &quiet(100.0, 50),
            &Exposure::default(),
            &LimitProfile::eu(),
            &mut w,
        )
        .unwrap();
        let codes: Vec<_> = w.iter().map(|w| w.code.as_str()).collect();
        assert_eq!(
            codes,
            [
                "iso2631_1_health_band_not_covered",
                "iso2631_1_mtvv_unavailable",
                "iso2631_1_short_record"
            ]
        );
        assert_eq!(r.axes.z.mtvv_ms2, None);
        assert_eq!(r.axes.z.time_to_action_h, None);
        assert_eq!(r.eu_2002_44.a8, Class::BelowAction);
        let mut w = Vec::new();
        evaluate(
            &quiet(1000.0, 20_000),
            &Exposure::default(),
            &LimitProfile::eu(),
            &mut w,
        )
        .unwrap();
        assert!(w.is_empty(), "{w:?}");
    }

    #[test]
    fn warns_when_gravity_was_left_in() {
        let n = 30_000;
        let r = Recording::new(
            SampleRate::new(1000.0).unwrap(),
            vec![0.0; n],
            vec![0.0; n],
            vec![9.81; n],
        )
        .unwrap();
        let mut w = Vec::new();
        evaluate(&r, &Exposure::default(), &LimitProfile::eu(), &mut w).unwrap();
        assert_eq!(w.len(), 1);
        assert_eq!(w[0].code, "iso2631_1_offset_present");
        assert!(w[0].message.contains("axis z"));
    }
}
