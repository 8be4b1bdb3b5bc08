//! ISO 2631-1:1997 whole-body vibration and Directive 2002/44/EC daily exposure.
//!
//! [`evaluate`] weights the conditioned (mean-removed) seat signal at its own rate, seated health axes
//! (x, y Wd with k = 1.4; z Wk with k = 1.0), and reports per axis a_w, crest factor, MTVV, VDV, A(8), daily
//! VDV, the additional-method flags and the time to reach the action and limit values; then the daily A(8)
//! and VDV (highest axis), the vector sum (informative), HSE points and the class under a [`LimitProfile`].
//! One streaming pass over the record: each sample is weighted and folded into f64 sums at once.

pub mod biquad;
pub mod daily;
pub mod limits;
pub mod metrics;
pub mod weighting;

pub use biquad::{Biquad, Filter, FixedSosFilter, PairFilter, PairedSosFilter, Sos, SosFilter};
pub use daily::{Activity, DailyExposure, SEATED_HEALTH_K, combine_activities};
pub use limits::{Class, HealthGuidanceZone, LimitProfile, UnknownProfile, ZonePosition};
pub use metrics::{MetricsAccumulator, WeightedMetrics, weighted_metrics};
pub use weighting::{Weighting, analog_response, design};

use crate::axes::{Axis, Warning, Xyz};
use crate::exposure::Exposure;
use crate::recording::Recording;
use serde::{Deserialize, Serialize};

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

/// One axis of the report. `a_w_ms2` and `vdv_ms175` are without k; `a8_ms2` and `vdv_daily_ms175` include k.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AxisExposure {
    /// "Wd" or "Wk".
    pub weighting: Weighting,
    /// ISO 2631-1 7.2.3 multiplying factor k.
    pub k: f64,
    /// Weighted r.m.s. over the record, ISO 2631-1 eq. (1), without k.
    pub a_w_ms2: f64,
    /// max |a_w(t)| of the weighted signal.
    pub peak_ms2: f64,
    /// max |a_w| / a_w (weighted signal); null for a zero signal.
    pub crest_factor: Option<f64>,
    /// ISO 2631-1 6.2.1: crest factor above 9 (the basic method may underestimate).
    pub crest_factor_above_9: bool,
    /// Maximum transient vibration value: max of the linear 1 s running r.m.s.; null under 1 s.
    pub mtvv_ms2: Option<f64>,
    /// Max of the exponential running r.m.s., τ = 1 s; null under 1 s.
    pub mtvv_exp_ms2: Option<f64>,
    /// Vibration dose value of the record, ISO 2631-1 eq. (5), without k.
    pub vdv_ms175: f64,
    /// MTVV / a_w (ISO 2631-1 eq. (9)).
    pub mtvv_ratio: Option<f64>,
    /// VDV / (a_w T^¼) (ISO 2631-1 eq. (10)).
    pub vdv_ratio: Option<f64>,
    /// MTVV ratio > 1.5 or VDV ratio > 1.75: ISO 2631-1 6.3.3 additional methods apply.
    pub additional_methods: bool,
    /// A_j(8) = k a_w √(T_exp / 8 h).
    pub a8_ms2: f64,
    /// k VDV (T_exp / T_meas)^¼.
    pub vdv_daily_ms175: f64,
    /// 100 (A_j(8) / 0.5)².
    pub hse_points: f64,
    /// Daily exposure time at which A_j(8) reaches the profile's action value; null if a_w = 0.
    pub time_to_action_h: Option<f64>,
    /// Daily exposure time at which A_j(8) reaches the profile's limit value; null if a_w = 0.
    pub time_to_limit_h: Option<f64>,
    /// Daily exposure time at which the daily VDV reaches the profile's VDV action value.
    pub time_to_vdv_action_h: Option<f64>,
    /// Daily exposure time at which the daily VDV reaches the profile's VDV limit value.
    pub time_to_vdv_limit_h: Option<f64>,
}

/// Directive 2002/44/EC classes (strict >) under the report's profile.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Eu2002_44 {
    pub a8: Class,
    pub vdv: Class,
}

/// Where the daily values sit against the ISO 2631-1 Annex B caution zone (guidance, not a limit).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct HealthGuidance {
    pub zone: HealthGuidanceZone,
    pub a8: ZonePosition,
    pub vdv: ZonePosition,
}

/// The report's `iso2631_1` section.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Iso2631_1Report {
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub axes: Xyz<AxisExposure>,
    /// Daily A(8): the highest axis A_j(8) (k included).
    pub a8_ms2: f64,
    #[cfg_attr(feature = "openapi", schema(value_type = String))]
    pub a8_axis: Axis,
    /// Daily VDV: the highest axis (k included).
    pub vdv_daily_ms175: f64,
    #[cfg_attr(feature = "openapi", schema(value_type = String))]
    pub vdv_axis: Axis,
    /// a_v = (Σ k_j² a_wj²)^½ with k = (1.4, 1.4, 1.0): informative only, never used for A(8).
    pub vector_sum_ms2: f64,
    /// HSE exposure points of the daily A(8).
    pub hse_points: f64,
    pub eu_2002_44: Eu2002_44,
    /// Name of the threshold profile used (`eu`, `de`).
    pub profile: String,
    /// The thresholds used.
    pub thresholds: LimitProfile,
    pub health_guidance: HealthGuidance,
    /// Any axis calls for the additional methods.
    pub additional_methods: bool,
    /// T_meas = N / f_s.
    pub measured_s: f64,
    /// T_exp, the daily exposure time.
    pub exposure_s: f64,
}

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
                    "axis {axis} has a mean of {mean:.3} m/s²: the signal was not mean-removed, so the weighting \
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

fn weigh_with(
    recording: &Recording,
    mut fxy: impl PairFilter,
    mut fz: impl Filter,
) -> (Xyz<WeightedMetrics>, Xyz<f64>) {
    let fs = recording.rate();
    let (mut ax, mut ay, mut az) = (
        MetricsAccumulator::new(fs),
        MetricsAccumulator::new(fs),
        MetricsAccumulator::new(fs),
    );
    let mut sums = [0.0f64; 3];
    let axes = recording.axes();
    // Two short loops per block instead of one long one: each body fits the CPU's reorder window, so
    // consecutive samples' independent filter sections and metric sums overlap.
    let (mut bx, mut by, mut bz) = ([0.0f64; BLOCK], [0.0f64; BLOCK], [0.0f64; BLOCK]);
    for ((cx, cy), cz) in axes
        .x
        .chunks(BLOCK)
        .zip(axes.y.chunks(BLOCK))
        .zip(axes.z.chunks(BLOCK))
    {
        let outputs = bx.iter_mut().zip(by.iter_mut()).zip(bz.iter_mut());
        for (((ox, oy), oz), ((&x, &y), &z)) in outputs.zip(cx.iter().zip(cy).zip(cz)) {
            let (x, y, z) = (f64::from(x), f64::from(y), f64::from(z));
            sums[0] += x;
            sums[1] += y;
            sums[2] += z;
            [*ox, *oy] = fxy.step2([x, y]);
            *oz = fz.step(z);
        }
        let len = cx.len();
        ax.push_block(bx.get(..len).unwrap_or_default());
        ay.push_block(by.get(..len).unwrap_or_default());
        az.push_block(bz.get(..len).unwrap_or_default());
    }
    let n = recording.len() as f64;
    (
        Xyz::new(ax.finish(), ay.finish(), az.finish()),
        Xyz::new(sums[0] / n, sums[1] / n, sums[2] / n),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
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
