//! The one place that calls `spinedose-core`: decoding an upload into a `Recording` and assessing it.
//! Both are blocking computations; callers run them on blocking threads.

use serde::{Deserialize, Serialize};
use spinedose_core::{ExposureInput, Recording, SubjectInput, Warning};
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

/// How gravity/DC is removed before the assessment (`mean` by default, as the CLI).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum GravityRemovalName {
    #[default]
    Mean,
    None,
}

/// What an assessment was asked to compute (stored with the job; inputs validated at submission).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct AssessRequest {
    #[serde(default)]
    pub exposure: ExposureInput,
    #[serde(default)]
    pub subject: SubjectInput,
    #[serde(default)]
    pub gravity_removal: GravityRemovalName,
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

/// Decodes an upload (blocking: reads `reader` to its end).
pub fn decode(
    mut reader: impl Read,
    request: &DecodeRequest,
) -> Result<DecodedUpload, DecodeFailure> {
    interim::decode(&mut reader, request)
}

/// Runs the whole assessment (blocking); `progress` receives 0..1.
pub fn assess(
    recording: Recording,
    source_warnings: Vec<Warning>,
    request: &AssessRequest,
    progress: &mut dyn FnMut(f64),
) -> Result<Computed, AssessFailure> {
    interim::assess(recording, source_warnings, request, progress)
}

/// Stand-in until the core's ingest and assessment land on main.
mod interim {
    use super::*;

    #[derive(Deserialize)]
    struct JsonLayout {
        sample_rate_hz: f64,
        #[serde(default)]
        units: Option<String>,
        x: Vec<f32>,
        y: Vec<f32>,
        z: Vec<f32>,
    }

    pub fn decode(
        reader: &mut dyn Read,
        request: &DecodeRequest,
    ) -> Result<DecodedUpload, DecodeFailure> {
        let json: JsonLayout = serde_json::from_reader(reader).map_err(|e| DecodeFailure {
            bad_parameter: false,
            message: e.to_string(),
            line: Some(e.line() as u64),
            column: Some(e.column() as u64),
            field: None,
        })?;
        let rate =
            spinedose_core::SampleRate::new(request.sample_rate_hz.unwrap_or(json.sample_rate_hz))
                .map_err(|e| DecodeFailure::parameter("sample_rate_hz", e.to_string()))?;
        let recording =
            Recording::new(rate, json.x, json.y, json.z).map_err(|e| DecodeFailure {
                bad_parameter: false,
                message: e.to_string(),
                line: None,
                column: None,
                field: None,
            })?;
        Ok(DecodedUpload {
            recording,
            format: "json".into(),
            units: json.units.unwrap_or_else(|| "m/s2".into()),
            source: serde_json::json!({}),
            warnings: vec![],
        })
    }

    pub fn assess(
        recording: Recording,
        _w: Vec<Warning>,
        _r: &AssessRequest,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Computed, AssessFailure> {
        progress(0.5);
        let z = recording.axis(spinedose_core::Axis::Z).to_vec();
        Ok(Computed {
            report: serde_json::json!({"input": {"samples": recording.len()}}),
            series: vec![Signal {
                name: "seat_z",
                rate_hz: recording.rate().hz(),
                values: z,
            }],
        })
    }
}
