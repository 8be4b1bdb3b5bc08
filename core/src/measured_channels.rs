//! The assessment stages that read the floor and head channels: the seat's isolation (with `floor_z`),
//! the model against the measured head (with `head_z`) and, when asked, the model fitted to the person.
//!
//! Each runs on the conditioned recording (means removed from every channel) at its own rate, and like
//! every stage yields `None` with a warning when it cannot run.

use crate::assessment::AssessmentOptions;
use crate::head_validation::{self, HeadValidationReport};
use crate::irf;
use crate::model_fit::{self, ModelFitReport};
use crate::recording::Recording;
use crate::seat_isolation::{self, SeatIsolationReport};
use crate::spine::{self, SpineOptions};
use crate::{Axis, Channel, Site, Warning};
use serde::{Deserialize, Serialize};

/// The report's `validation` section: the model's predictions against what was measured on the person.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ValidationSection {
    /// The 4-body model's head/neck acceleration against the measured `head_z` (seed 000's plan).
    pub head_z: HeadValidationReport,
    /// Both signals around the largest measured head shock, for the overlay plot.
    pub head_z_window: SignalWindow,
}

/// Two signals over the same short window: sample i is at `start_s + i · step_s`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SignalWindow {
    pub start_s: f64,
    pub step_s: f64,
    pub measured_ms2: Vec<f32>,
    pub predicted_ms2: Vec<f32>,
}

/// Half the overlay window, s: a shock and the body's ring-down (the slowest mode is ~4 Hz).
const WINDOW_HALF_S: f64 = 1.0;
/// Points per signal in the window at most (a plot, not an archive).
const WINDOW_POINTS: usize = 1000;

/// The window of ±[`WINDOW_HALF_S`] around the largest |measured| sample, every k-th sample kept.
fn window(measured: &[f32], predicted: &[f32], rate_hz: f64) -> SignalWindow {
    let n = measured.len().min(predicted.len());
    let peak = measured
        .iter()
        .take(n)
        .enumerate()
        .fold(
            (0, 0.0f32),
            |(i, m), (j, &v)| if v.abs() > m { (j, v.abs()) } else { (i, m) },
        )
        .0;
    let half = (WINDOW_HALF_S * rate_hz).round() as usize;
    let (from, to) = (peak.saturating_sub(half), (peak + half + 1).min(n));
    let stride = (to - from).div_ceil(WINDOW_POINTS).max(1);
    let pick = |s: &[f32]| s[from..to].iter().step_by(stride).copied().collect();
    SignalWindow {
        start_s: from as f64 / rate_hz,
        step_s: stride as f64 / rate_hz,
        measured_ms2: pick(measured),
        predicted_ms2: pick(predicted),
    }
}

/// A figure with the default model and with the model fitted to the person.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DefaultAndFitted {
    pub default: Option<f64>,
    pub fitted: Option<f64>,
}

/// The report's `model_fit` section (asked with `options.fit_model`): the stiffness and damping scale
/// factors that best reproduce the measured seat-to-head transmissibility, and the model-based figures
/// with the fitted model beside the default ones. ISO 2631-1 and ISO 2631-5 do not use the model, so
/// they do not change.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ModelFitSection {
    pub fit: ModelFitReport,
    /// The maximum L5/S1 compression force, N.
    pub l5s1_force_max_n: DefaultAndFitted,
    /// The model route's maximum IRF, %.
    pub irf_max_percent: DefaultAndFitted,
    /// The r.m.s. error of the predicted head acceleration against the measured one, m/s².
    pub head_rms_error_ms2: DefaultAndFitted,
}

const FLOOR_Z: Channel = Channel::new(Site::Floor, Axis::Z);
const HEAD_Z: Channel = Channel::new(Site::Head, Axis::Z);

/// ISO 10326-1 SEAT value and the floor-to-seat transmissibility, with a `floor_z` channel.
pub fn stage_seat_isolation(rec: &Recording) -> (Option<SeatIsolationReport>, Vec<Warning>) {
    let Some(floor_z) = rec.extra(FLOOR_Z) else {
        return (None, Vec::new());
    };
    match seat_isolation::seat_isolation(rec.rate(), rec.axis(Axis::Z), floor_z) {
        Ok(section) => (Some(section), Vec::new()),
        Err(e) => (
            None,
            vec![Warning::new(
                "seat_isolation_omitted",
                format!("seat isolation not evaluated: {e}"),
            )],
        ),
    }
}

/// The model's predicted head acceleration against the measured `head_z`; the prediction is also
/// returned for the fit's comparison.
pub fn stage_validation(
    rec: &Recording,
    options: &AssessmentOptions,
) -> (Option<ValidationSection>, Vec<Warning>) {
    let Some(head_z) = rec.extra(HEAD_Z) else {
        return (None, Vec::new());
    };
    match validate(rec, head_z, options, &options.spine) {
        Ok((report, predicted)) => (
            Some(ValidationSection {
                head_z: report,
                head_z_window: window(head_z, &predicted, rec.rate().hz()),
            }),
            Vec::new(),
        ),
        Err(message) => (
            None,
            vec![Warning::new(
                "validation_omitted",
                format!("the model was not compared with the measured head: {message}"),
            )],
        ),
    }
}

fn validate(
    rec: &Recording,
    head_z: &[f32],
    options: &AssessmentOptions,
    spine_options: &SpineOptions,
) -> Result<(HeadValidationReport, Vec<f32>), String> {
    let body_mass = options.subject.body_mass();
    let seat_z = rec.axis(Axis::Z);
    let predicted =
        head_validation::predicted_head_z_ms2(seat_z, rec.rate(), body_mass, spine_options)
            .map_err(|e| e.to_string())?;
    let params = spine_options
        .params
        .scaled(body_mass, spine_options.scaling);
    let report = head_validation::validate_head(rec.rate(), seat_z, head_z, &predicted, &params)
        .map_err(|e| e.to_string())?;
    Ok((report, predicted))
}

/// The model fitted to the person's seat-to-head transmissibility, and the model-based figures again with
/// it; `default_spine` and `default_head_error` are the assessment's own.
pub fn stage_model_fit(
    rec: &Recording,
    options: &AssessmentOptions,
    default_spine: Option<&spine::SpineReport>,
    default_irf_max_percent: Option<f64>,
    default_head_error_ms2: Option<f64>,
) -> (Option<ModelFitSection>, Vec<Warning>) {
    let omitted = |message: String| {
        (
            None,
            vec![Warning::new(
                "model_fit_omitted",
                format!("the model was not fitted to the person: {message}"),
            )],
        )
    };
    let Some(head_z) = rec.extra(HEAD_Z) else {
        return omitted("the recording has no head_z channel".to_owned());
    };
    let body_mass = options.subject.body_mass();
    let scaled = options
        .spine
        .params
        .scaled(body_mass, options.spine.scaling);
    let (fit, _) = match model_fit::fit_to_head(rec.rate(), rec.axis(Axis::Z), head_z, &scaled) {
        Ok(fitted) => fitted,
        Err(e) => return omitted(e.to_string()),
    };
    // Mass scaling multiplies masses (and, proportionally, k and c) by one ratio, so the factors found on
    // the scaled model apply to the unscaled set the model run scales again.
    let params = match model_fit::scaled_elements(
        &options.spine.params,
        fit.stiffness_scale,
        fit.damping_scale,
    ) {
        Ok(p) => p.with_name(format!("{}-fitted", options.spine.params.name())),
        Err(e) => return omitted(format!("the fitted model is not valid: {e}")),
    };
    let fitted_spine = SpineOptions {
        params,
        ..options.spine.clone()
    };
    let mut route = irf::ModelRoute::new(options.subject.age_years(), rec.rate(), &options.irf);
    let summary = spine::simulate_summary(
        rec.axis(Axis::Z),
        rec.rate(),
        body_mass,
        &fitted_spine,
        |f| route.push(f),
    );
    let summary = match summary {
        Ok(s) => s,
        Err(e) => return omitted(format!("the fitted model does not run: {e}")),
    };
    let fitted_irf = route
        .finish(summary.l5s1_force_n.static_n)
        .map(|m| m.max_percent);
    let fitted_head_error = validate(rec, head_z, options, &fitted_spine)
        .ok()
        .map(|(v, _)| v.rms_error_ms2);
    // A fit that ends on a bound or runs out of iterations is reported, but says so: the 4-body model
    // with scaled springs and dampers does not describe this head signal well.
    let warnings = if fit.converged {
        Vec::new()
    } else {
        vec![Warning::new(
            "model_fit_not_converged",
            format!(
                "the model fit did not converge (stiffness × {:.3}, damping × {:.3}, within {}–{}): \
                 the scaled 4-body model does not describe this head signal well; treat the fitted \
                 figures with care",
                fit.stiffness_scale,
                fit.damping_scale,
                model_fit::SCALE_RANGE.0,
                model_fit::SCALE_RANGE.1
            ),
        )]
    };
    (
        Some(ModelFitSection {
            fit,
            l5s1_force_max_n: DefaultAndFitted {
                default: default_spine.map(|s| s.l5s1_force_n.max),
                fitted: Some(summary.l5s1_force_n.max),
            },
            irf_max_percent: DefaultAndFitted {
                default: default_irf_max_percent,
                fitted: fitted_irf,
            },
            head_rms_error_ms2: DefaultAndFitted {
                default: default_head_error_ms2,
                fitted: fitted_head_error,
            },
        }),
        warnings,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assessment::AssessmentOptions;
    use crate::{Exposure, Recording, SampleRate, Subject};

    /// A seeded broadband seat signal (SplitMix64, uniform in ±1 m/s²).
    fn seat(n: usize) -> Vec<f32> {
        let mut state = 7u64;
        (0..n)
            .map(|_| {
                state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut z = state;
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                ((z ^ (z >> 31)) >> 11) as f32 / (1u64 << 53) as f32 * 2.0 - 1.0
            })
            .collect()
    }

    fn options() -> AssessmentOptions {
        let exposure = Exposure::default();
        let subject = Subject::new(None, None, &exposure).unwrap();
        let mut o = AssessmentOptions::new(exposure, subject);
        o.fit_model = true;
        o
    }

    #[test]
    fn a_head_the_model_cannot_describe_is_fitted_with_a_warning() {
        let rate = SampleRate::new(200.0).unwrap();
        let z = seat(200 * 60);
        // |T| = 2 at every frequency: no 4-body model rises and stays there, so the fit runs to a bound.
        let head: Vec<f32> = z.iter().map(|v| 2.0 * v).collect();
        let n = z.len();
        let rec = Recording::new(rate, vec![0.0; n], vec![0.0; n], z)
            .unwrap()
            .with_extras(vec![(HEAD_Z, head)])
            .unwrap();
        let (section, warnings) = stage_model_fit(&rec, &options(), None, None, None);
        let section = section.expect("a fit");
        assert!(!section.fit.converged);
        assert!(
            warnings.iter().any(|w| w.code == "model_fit_not_converged"),
            "{warnings:?}"
        );

        // The model's own head: a converged fit, no warning.
        let predicted = crate::head_validation::predicted_head_z_ms2(
            rec.axis(Axis::Z),
            rate,
            options().subject.body_mass(),
            &SpineOptions::default(),
        )
        .unwrap();
        let mut own = rec.clone();
        own.take_extras();
        let own = own.with_extras(vec![(HEAD_Z, predicted)]).unwrap();
        let (section, warnings) = stage_model_fit(&own, &options(), None, None, None);
        assert!(section.expect("a fit").fit.converged);
        assert!(warnings.is_empty(), "{warnings:?}");
    }
}
