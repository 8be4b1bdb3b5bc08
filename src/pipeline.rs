//! The one place that calls `spinedose-core`: decoding an upload into a `Recording` and assessing it.
//! Both are blocking computations; callers run them on blocking threads.

use serde::{Deserialize, Serialize};
use spinedose_core::assessment::{self, Assessment, AssessmentOptions};
use spinedose_core::condition::GravityRemoval;
use spinedose_core::ingest::{self, AxisMap, Decoded, Format, IngestOptions, Units};
use spinedose_core::{ExposureInput, Recording, SampleRate, SubjectInput, Warning};
use std::io::Read;

/// Decoding options from the upload's query string (all optional; inferred when absent).
#[derive(Clone, Debug, Default)]
pub struct DecodeRequest {
    pub format: Option<String>,
    pub units: Option<String>,
    pub sample_rate_hz: Option<f64>,
    pub axis_map: Option<String>,
    pub file_name: Option<String>,
    pub resample_irregular: bool,
    /// Content-Length when known (lets the decoder reserve its vectors once).
    pub size_hint_bytes: Option<u64>,
}

/// A decoded upload: the recording, what the decoder learnt about the source, its warnings.
#[derive(Debug)]
pub struct DecodedUpload {
    pub recording: Recording,
    pub format: String,
    pub units: String,
    pub source: serde_json::Value,
    pub warnings: Vec<Warning>,
}

/// Why an upload was refused, located in the file where the decoder could say.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{message}")]
pub struct DecodeFailure {
    /// True when a query parameter (not the file) was wrong.
    pub bad_parameter: bool,
    pub message: String,
    pub line: Option<u64>,
    pub column: Option<u64>,
    pub field: Option<String>,
}

impl DecodeFailure {
    fn parameter(field: &str, message: impl Into<String>) -> Self {
        Self {
            bad_parameter: true,
            message: message.into(),
            line: None,
            column: None,
            field: Some(field.to_owned()),
        }
    }
}

/// What an assessment was asked to compute (stored with the job; inputs validated at submission).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct AssessRequest {
    #[serde(default)]
    pub exposure: ExposureInput,
    #[serde(default)]
    pub subject: SubjectInput,
    #[serde(default)]
    pub gravity_removal: GravityRemoval,
}

/// Model time series names (the CLI's `--series` columns without unit suffix).
pub const SERIES_SIGNALS: [&str; 7] = [
    "seat_z",
    "pelvis_z",
    "lower_torso_z",
    "upper_torso_z",
    "head_neck_z",
    "seat_force",
    "l5s1_force",
];

/// One full-rate model signal.
#[derive(Debug)]
pub struct Signal {
    pub name: &'static str,
    pub rate_hz: f64,
    pub values: Vec<f32>,
}

/// An assessment's outcome: the report (JSON, the contract) and the model signals.
#[derive(Debug)]
pub struct Computed {
    pub report: serde_json::Value,
    pub series: Vec<Signal>,
}

/// Why an assessment could not be computed (a property of the input: retrying will not help).
#[derive(Debug, Clone, thiserror::Error)]
#[error("{0}")]
pub struct AssessFailure(pub String);

/// Validates exposure and subject as the core will (so a bad request is a 422 at submission, not a failed job).
pub fn validate(request: &AssessRequest) -> Result<(), spinedose_core::ExposureError> {
    let exposure = request.exposure.parse()?;
    request.subject.parse(&exposure)?;
    Ok(())
}

fn parameter<T: std::str::FromStr>(
    field: &str,
    value: Option<&str>,
) -> Result<Option<T>, DecodeFailure>
where
    T::Err: std::fmt::Display,
{
    value
        .map(|v| {
            v.parse::<T>()
                .map_err(|e| DecodeFailure::parameter(field, e.to_string()))
        })
        .transpose()
}

/// Decodes an upload (blocking: reads `reader` to its end).
pub fn decode(reader: impl Read, request: &DecodeRequest) -> Result<DecodedUpload, DecodeFailure> {
    let options = IngestOptions {
        format: parameter::<Format>("format", request.format.as_deref())?,
        file_name: request.file_name.clone(),
        units: parameter::<Units>("units", request.units.as_deref())?,
        sample_rate: request
            .sample_rate_hz
            .map(SampleRate::new)
            .transpose()
            .map_err(|e| DecodeFailure::parameter("sample_rate_hz", e.to_string()))?,
        axis_map: parameter::<AxisMap>("axis_map", request.axis_map.as_deref())?
            .unwrap_or_default(),
        resample_irregular: request.resample_irregular,
        size_hint_bytes: request.size_hint_bytes,
    };
    let Decoded { recording, source } =
        ingest::decode(reader, &options).map_err(|e| DecodeFailure {
            bad_parameter: false,
            message: e.to_string(),
            line: e.line,
            column: e.column,
            field: e.field.clone(),
        })?;
    let warnings = source.warnings.clone();
    Ok(DecodedUpload {
        recording,
        format: source.format.as_str().to_owned(),
        units: source.units.to_string(),
        source: serde_json::to_value(&source).unwrap_or_default(),
        warnings,
    })
}

/// Runs the whole assessment (blocking); `progress` receives 0..1. Keeps the model series for plots.
pub fn assess(
    recording: Recording,
    source_warnings: Vec<Warning>,
    request: &AssessRequest,
    progress: &mut dyn FnMut(f64),
) -> Result<Computed, AssessFailure> {
    let exposure = request
        .exposure
        .parse()
        .map_err(|e| AssessFailure(e.to_string()))?;
    let subject = request
        .subject
        .parse(&exposure)
        .map_err(|e| AssessFailure(e.to_string()))?;
    let mut options = AssessmentOptions::new(exposure, subject);
    options.gravity_removal = request.gravity_removal;
    options.keep_series = true;
    let Assessment { report, series } =
        assessment::assess(recording, source_warnings, &options, progress);
    let report =
        serde_json::to_value(&report).map_err(|e| AssessFailure(format!("report: {e}")))?;
    let series = series
        .map(|s| {
            let rate_hz = s.rate_hz;
            let signal = |name, values| Signal {
                name,
                rate_hz,
                values,
            };
            vec![
                signal("seat_z", s.seat_z_ms2),
                signal("pelvis_z", s.pelvis_z_ms2),
                signal("lower_torso_z", s.lower_torso_z_ms2),
                signal("upper_torso_z", s.upper_torso_z_ms2),
                signal("head_neck_z", s.head_neck_z_ms2),
                signal("seat_force", s.seat_force_n),
                signal("l5s1_force", s.l5s1_force_n),
            ]
        })
        .unwrap_or_default();
    Ok(Computed { report, series })
}
