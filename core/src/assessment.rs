//! The whole pipeline: Recording + Exposure + Subject → Report (and, optionally, the model's time series).
//!
//! Order and conventions (the report names them):
//! 1. clipping is judged on the signal as read; the per-axis whole-record mean is removed (default);
//! 2. ISO 2631-1 runs at the recording's own rate;
//! 3. ISO 2631-5 runs on the conditioned signal resampled to exactly 160 Hz (omitted below 160 Hz);
//! 4. the spine model is driven by the conditioned seat z acceleration at the recording's own rate;
//! 5. the IRF uses the peak conditioned seat z acceleration and the model's total L5/S1 force.
//!
//! A stage that cannot run for this recording leaves its section `null` with a warning saying why; only
//! inputs that make the whole assessment meaningless are errors.

use crate::activity::ActivityLabel;
use crate::axes::{Axis, Warning};
use crate::condition::{self, GravityRemoval};
use crate::exposure::{Exposure, Subject};
use crate::fork;
use crate::irf::{self, IrfParams};
use crate::iso2631_1::{self, LimitProfile};
use crate::iso2631_5;
use crate::iso2631_5_2018::{self, Constants2018, Regime};
use crate::measured_channels;
use crate::options::Limits;
use crate::profile::SubjectSources;
use crate::recording::{Recording, SampleRate};
use crate::report::{ExposureSection, InputSection, Report, SubjectSection};
use crate::spine::{self, SeriesSink, SpineOptions};

/// Named in the ISO 2631-5 conventions (see `condition::resample`).
const RESAMPLER: &str =
    "Kaiser-windowed-sinc polyphase FIR (≥ 60 dB stopband from 80 Hz, zero delay)";

/// How to assess; `AssessmentOptions::new` gives the documented defaults.
#[derive(Clone, Debug)]
pub struct AssessmentOptions {
    pub gravity_removal: GravityRemoval,
    pub exposure: Exposure,
    pub subject: Subject,
    pub spine: SpineOptions,
    pub limits: LimitProfile,
    /// The name `limits` was chosen by (a custom profile keeps the name of the one it started from).
    pub limits_name: Limits,
    /// ISO 2631-5:2018's constants (the reference values unless a user holding the standard corrects them).
    pub constants_2018: Constants2018,
    pub irf: IrfParams,
    /// `exposure.activity`: a label the report repeats; no figure depends on it.
    pub activity: Option<ActivityLabel>,
    /// Whether the independent stages run concurrently (the default) or one after the other on the
    /// caller's thread; the report is bit-identical either way. Not a request field: the caller's choice.
    pub stages: StageScheduling,
    /// Fit the model's stiffness and damping to the measured head (`options.fit_model`; needs `head_z`).
    pub fit_model: bool,
    /// Where each subject and exposure figure came from (the report's `subject.source`).
    pub sources: SubjectSources,
}

/// How [`assess`] schedules its independent stages (ISO 2631-1, ISO 2631-5:2004, the spine model,
/// ISO 2631-5:2018), which only read the conditioned record.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StageScheduling {
    /// On rayon's global pool (sized to the machine, shared by every assessment of the process).
    #[default]
    Concurrent,
    /// In order on the calling thread, touching no pool: for a caller that already runs one assessment
    /// per core (a worker pool with several jobs in flight) and wants no extra threads at all.
    Serial,
}

impl AssessmentOptions {
    pub fn new(exposure: Exposure, subject: Subject) -> Self {
        Self {
            gravity_removal: GravityRemoval::default(),
            exposure,
            subject,
            spine: SpineOptions::default(),
            limits: LimitProfile::default(),
            limits_name: Limits::default(),
            constants_2018: Constants2018::default(),
            irf: IrfParams::default(),
            activity: None,
            stages: StageScheduling::default(),
            fit_model: false,
            sources: SubjectSources::default(),
        }
    }
}

/// Runs every stage; `series` (when given) receives the spine model's every output row while it runs;
/// `progress` receives the completed fraction (0..=1) after each stage. The independent stages run
/// concurrently unless `options.stages` is [`StageScheduling::Serial`]; the report is the same either way.
///
/// Infallible by design: the inputs are parsed types, and a stage that cannot run for this recording
/// yields a `null` section and a warning rather than failing the others.
pub fn assess(
    recording: Recording,
    source_warnings: Vec<Warning>,
    options: &AssessmentOptions,
    series: Option<&mut (dyn SeriesSink + Send)>,
    progress: &mut dyn FnMut(f64),
) -> Report {
    let mut warnings = source_warnings;
    // Each axis' passes (extremes and runs, mean, its removal) run on their own pool threads when
    // concurrent (crate::fork); every axis is read in order either way.
    let removal = options.gravity_removal;
    let prepare = move || {
        let clipping = condition::detect_clipping(&recording);
        (clipping, condition::condition(recording, removal))
    };
    let (clipping, conditioned) = match options.stages {
        StageScheduling::Concurrent => fork::on_pool(prepare),
        StageScheduling::Serial => prepare(),
    };
    warnings.extend(clipping);
    warnings.extend(conditioned.warnings);
    let rec = conditioned.recording;
    progress(0.05);

    // The stages only read the conditioned record: by default they run concurrently on rayon's pool
    // (sized to the machine and shared by every assessment in the process, so several jobs never
    // oversubscribe the cores). Each keeps its own warnings, appended below in the serial order, and no
    // stage reads another's result, so the report is the same bit for bit whatever the scheduling.
    // The spine model is one sequential recurrence, the longest stage: one thread takes it (after the
    // short 2018 stage) while the other runs ISO 2631-1 and ISO 2631-5, whose axes and halves split
    // further (crate::fork) so the first thread to finish takes what is left.
    let ((iso2631_1, w1), ((iso2631_5, w5), ((spine_run, w_spine), (iso2631_5_2018, w18)))) =
        match options.stages {
            StageScheduling::Concurrent => {
                let ((spine, s2018), (s1, s5)) = rayon::join(
                    || {
                        let s2018 = stage_iso2631_5_2018(&rec, options);
                        (stage_spine(&rec, options, series), s2018)
                    },
                    || {
                        rayon::join(
                            || stage_iso2631_1(&rec, options),
                            || stage_iso2631_5(&rec, options),
                        )
                    },
                );
                (s1, (s5, (spine, s2018)))
            }
            StageScheduling::Serial => (
                stage_iso2631_1(&rec, options),
                (
                    stage_iso2631_5(&rec, options),
                    (
                        stage_spine(&rec, options, series),
                        stage_iso2631_5_2018(&rec, options),
                    ),
                ),
            ),
        };
    let (spine_report, route) = spine_run;
    let iso2631_5_2018 = iso2631_5_2018
        .map(|section| with_seat_contact(section, spine_report.as_ref(), &options.constants_2018));
    warnings.extend(w1);
    warnings.extend(w5);
    warnings.extend(w_spine);
    if spine_report.is_none() && iso2631_5_2018.is_some() {
        warnings.push(Warning::new(
            "iso2631_5_2018_contact_unknown",
            "ISO 2631-5:2018 regime judged by the seat peaks alone: the spine model did not run, so loss of seat contact is unknown",
        ));
    }
    warnings.extend(w18);
    progress(0.9);

    let peak_seat_z_ms2 = rec
        .axis(Axis::Z)
        .iter()
        .fold(0.0_f64, |m, &v| m.max(f64::from(v).abs()));
    // Without a model run the IRF keeps its seat route only.
    let model_route = spine_report
        .as_ref()
        .and_then(|s| route.finish(s.l5s1_force_n.static_n));
    let irf = irf::report(peak_seat_z_ms2, model_route, &options.subject, &options.irf);

    // Only recordings with floor or head channels pay for these.
    let (seat_isolation, w_iso) = measured_channels::stage_seat_isolation(&rec);
    warnings.extend(w_iso);
    let (validation, w_val) = measured_channels::stage_validation(&rec, options);
    warnings.extend(w_val);
    let model_fit = if options.fit_model {
        let (section, w_fit) = measured_channels::stage_model_fit(
            &rec,
            options,
            spine_report.as_ref(),
            irf.model.as_ref().map(|m| m.max_percent),
            validation.as_ref().map(|v| v.head_z.rms_error_ms2),
        );
        warnings.extend(w_fit);
        section
    } else {
        None
    };
    progress(1.0);

    Report {
        software: concat!("spinedose ", env!("CARGO_PKG_VERSION")).to_string(),
        input: InputSection {
            sample_rate_hz: rec.rate().hz(),
            samples: rec.len() as u64,
            duration_s: rec.duration_s(),
            offsets_removed_ms2: conditioned.offsets_removed_ms2,
            gravity_removal: options.gravity_removal,
            gravity_detected: conditioned.gravity_detected,
            warnings,
        },
        exposure: ExposureSection::new(&options.exposure, &options.subject)
            .with_activity(options.activity.as_ref()),
        subject: Some(SubjectSection {
            source: options.sources,
        }),
        iso2631_1,
        iso2631_5,
        iso2631_5_2018,
        spine: spine_report,
        irf: Some(irf),
        seat_isolation,
        validation,
        model_fit,
        comparison: None,
    }
}

/// Below this rate the bilinear weightings lose accuracy near 80 Hz (Wk −3.4 % at 400 Hz, −55 % at 256 Hz),
/// so ISO 2631-1 runs on the record upsampled to it; the anti-aliased resampler adds no content.
const ISO2631_1_MIN_FILTER_RATE_HZ: f64 = 1000.0;

/// ISO 2631-1 at the recording's rate, or upsampled to 1 kHz when the record is between 160 Hz and 1 kHz.
/// Below 160 Hz the health band is not covered anyway: evaluated as recorded, with the module's warning.
fn evaluate_iso2631_1(
    rec: &Recording,
    options: &AssessmentOptions,
    warnings: &mut Vec<Warning>,
) -> Result<iso2631_1::Iso2631_1Report, iso2631_1::Iso2631_1Error> {
    let fs = rec.rate().hz();
    match SampleRate::new(ISO2631_1_MIN_FILTER_RATE_HZ) {
        Ok(target) if (iso2631_5::MODEL_RATE_HZ..ISO2631_1_MIN_FILTER_RATE_HZ).contains(&fs) => {
            let upsampled = condition::resample(rec, target);
            iso2631_1::evaluate(&upsampled, &options.exposure, &options.limits, warnings)
        }
        _ => iso2631_1::evaluate(rec, &options.exposure, &options.limits, warnings),
    }
}

/// 160 Hz outputs per piece of the streamed resampling (12 MiB for the three axes).
const RESAMPLE_PIECE: usize = 1 << 20;

/// ISO 2631-5:2004 defines its lumbar models at 160 Hz only: resample to it, and omit the section below it.
fn evaluate_iso2631_5(
    rec: &Recording,
    options: &AssessmentOptions,
    warnings: &mut Vec<Warning>,
) -> Option<iso2631_5::Iso2631_5Report> {
    let model_rate = match SampleRate::new(iso2631_5::MODEL_RATE_HZ) {
        Ok(rate) => rate,
        Err(_) => return None,
    };
    if rec.rate().hz() < iso2631_5::MODEL_RATE_HZ {
        warnings.push(Warning::new(
            "iso2631_5_omitted",
            format!(
                "ISO 2631-5 needs at least {} Hz (its lumbar models are defined at 160 Hz); this recording is {} Hz",
                iso2631_5::MODEL_RATE_HZ,
                rec.rate().hz()
            ),
        ));
        return None;
    }
    // Resampled a piece at a time straight into the models: the 160 Hz signal (55 MB for 8 hours) is
    // never held whole.
    let evaluated = iso2631_5::evaluate_streamed(&options.exposure, |models| {
        condition::resample_pieces(rec, model_rate, RESAMPLE_PIECE, |x, y, z| {
            models.push(x, y, z)
        })
    });
    match evaluated {
        Ok(mut section) => {
            section.conventions.gravity_removal = Some(options.gravity_removal.as_str().to_owned());
            section.conventions.resampler = Some(if rec.rate() == model_rate {
                "none: recorded at 160 Hz".to_owned()
            } else {
                format!("{RESAMPLER} from {} Hz", rec.rate().hz())
            });
            Some(section)
        }
        Err(e) => {
            warnings.push(Warning::new(
                "iso2631_5_omitted",
                format!("ISO 2631-5 not evaluated: {e}"),
            ));
            None
        }
    }
}

/// ISO 2631-1, or `null` with a warning saying why.
fn stage_iso2631_1(
    rec: &Recording,
    options: &AssessmentOptions,
) -> (Option<iso2631_1::Iso2631_1Report>, Vec<Warning>) {
    let mut warnings = Vec::new();
    let section = match evaluate_iso2631_1(rec, options, &mut warnings) {
        Ok(section) => Some(section),
        Err(e) => {
            warnings.push(Warning::new(
                "iso2631_1_omitted",
                format!("ISO 2631-1 not evaluated: {e}"),
            ));
            None
        }
    };
    (section, warnings)
}

fn stage_iso2631_5(
    rec: &Recording,
    options: &AssessmentOptions,
) -> (Option<iso2631_5::Iso2631_5Report>, Vec<Warning>) {
    let mut warnings = Vec::new();
    let section = evaluate_iso2631_5(rec, options, &mut warnings);
    (section, warnings)
}

/// The spine model, feeding the IRF's model route and the series sink with every output row.
///
/// The route needs every L5/S1 force sample: accumulated on the fly, as the series holds it (f32), so an
/// 8-hour record never holds 800 MB of model output and the report is the same with or without a sink.
fn stage_spine(
    rec: &Recording,
    options: &AssessmentOptions,
    mut series: Option<&mut (dyn SeriesSink + Send)>,
) -> ((Option<spine::SpineReport>, irf::ModelRoute), Vec<Warning>) {
    let mut warnings = Vec::new();
    if options.spine.integrator == spine::Integrator::Exact
        && options.spine.contact == spine::SeatContact::CompressionOnly
    {
        warnings.push(Warning::new(
            "integrator_overridden",
            "the exact step needs a linear model: with compression-only seat contact the spine model runs RK4 (spine.integrator says so)",
        ));
    }
    let mut route = irf::ModelRoute::new(options.subject.age_years(), rec.rate(), &options.irf);
    let simulated = spine::simulate_into(
        rec.axis(Axis::Z),
        rec.rate(),
        options.subject.body_mass(),
        &options.spine,
        |row| {
            route.push(f64::from(row[6]));
            if let Some(sink) = series.as_deref_mut() {
                sink.push(row);
            }
        },
    );
    let report = match simulated {
        Ok(summary) => Some(summary),
        Err(e) => {
            warnings.push(Warning::new(
                "spine_omitted",
                format!("spine model not run: {e}"),
            ));
            None
        }
    };
    ((report, route), warnings)
}

/// ISO 2631-5:2018 at the recording's own rate (its filter needs no resampling). Its clause 4 regime also
/// depends on the spine model's seat contact, which runs concurrently: judged here by the seat peaks, then
/// completed by [`with_seat_contact`].
fn stage_iso2631_5_2018(
    rec: &Recording,
    options: &AssessmentOptions,
) -> (Option<iso2631_5_2018::Iso2631_5_2018Report>, Vec<Warning>) {
    let mut warnings = Vec::new();
    let section = match iso2631_5_2018::evaluate(
        rec.axis(Axis::Z),
        rec.rate(),
        &options.exposure,
        options.subject.sex(),
        false,
        &options.constants_2018,
    ) {
        Ok(mut section) => {
            section.conventions.gravity_removal = Some(options.gravity_removal.as_str().to_owned());
            section.conventions.resampler =
                Some("none: the clause 5 filter runs at the recording's own rate".to_owned());
            if options.gravity_removal == GravityRemoval::None {
                warnings.push(Warning::new(
                    "iso2631_5_2018_gravity_kept",
                    "ISO 2631-5:2018's filter passes 0 Hz with gain 1: with gravity removal `none`, any offset (gravity) in the z signal enters its peaks and doses",
                ));
            }
            Some(section)
        }
        Err(e) => {
            warnings.push(Warning::new(
                "iso2631_5_2018_omitted",
                format!("ISO 2631-5:2018 not evaluated: {e}"),
            ));
            None
        }
    };
    (section, warnings)
}

/// The clause 4 regime with the spine model's seat contact (loss of contact makes it severe).
fn with_seat_contact(
    mut section: iso2631_5_2018::Iso2631_5_2018Report,
    spine: Option<&spine::SpineReport>,
    constants: &Constants2018,
) -> iso2631_5_2018::Iso2631_5_2018Report {
    let lost = spine.is_some_and(|s| s.negative_seat_force);
    section.conventions.seat_contact_lost = lost;
    section.regime = Regime::classify(lost, section.conventions.max_abs_seat_z_ms2, constants);
    section.regime_note = section.regime.note().map(str::to_owned);
    section
}
