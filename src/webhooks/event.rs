//! The event types and the bodies a receiver gets: Standard Webhooks' `{type, timestamp, data}`, with ids
//! and figures only (never a recording's or an operator's labels, which are health data).

use crate::ids::{AssessmentId, OperatorId, RecordingId};
use crate::jobs::{FailureKind, JobFailure};
use crate::store::assessments::AssessmentKind;
use crate::timestamp::Timestamp;
use serde::{Deserialize, Serialize};
use spinedose_core::iso2631_1::Eu2002_44;
use utoipa::ToSchema;

/// What a webhook can be subscribed to.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, ToSchema,
)]
pub enum EventType {
    /// An assessment finished with its report.
    #[serde(rename = "assessment.done")]
    AssessmentDone,
    /// An assessment failed (its problem's `code` and `detail` in `data.error`).
    #[serde(rename = "assessment.failed")]
    AssessmentFailed,
    /// An operator's day (its combined A(8) or VDV) is now above the EU action value, not the limit.
    #[serde(rename = "operator.day_above_action")]
    OperatorDayAboveAction,
    /// An operator's day (its combined A(8) or VDV) is now above the EU limit value.
    #[serde(rename = "operator.day_above_limit")]
    OperatorDayAboveLimit,
}

impl EventType {
    pub const ALL: [Self; 4] = [
        Self::AssessmentDone,
        Self::AssessmentFailed,
        Self::OperatorDayAboveAction,
        Self::OperatorDayAboveLimit,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Self::AssessmentDone => "assessment.done",
            Self::AssessmentFailed => "assessment.failed",
            Self::OperatorDayAboveAction => "operator.day_above_action",
            Self::OperatorDayAboveLimit => "operator.day_above_limit",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|e| e.as_str() == s)
    }

    /// One of the two operator-day events.
    pub fn is_operator_day(self) -> bool {
        matches!(
            self,
            Self::OperatorDayAboveAction | Self::OperatorDayAboveLimit
        )
    }
}

impl std::fmt::Display for EventType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A webhook's event types as stored: space-separated.
pub fn encode_events(events: &[EventType]) -> String {
    events
        .iter()
        .map(|e| e.as_str())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The stored event types; a name this version does not know is skipped (written by a newer one).
pub fn decode_events(text: &str) -> Vec<EventType> {
    text.split_whitespace()
        .filter_map(EventType::parse)
        .collect()
}

/// Standard Webhooks' body: the type, when the event happened, and its data.
#[derive(Clone, Debug, Serialize)]
pub struct Envelope<D> {
    #[serde(rename = "type")]
    pub type_: EventType,
    pub timestamp: Timestamp,
    pub data: D,
}

/// Why an assessment failed, as its problem document names it.
#[derive(Clone, Debug, Serialize)]
pub struct EventError {
    /// The problem `code` (`corrupt_samples`, `computation_panicked`, …).
    pub code: FailureKind,
    pub detail: String,
}

/// `data` of `assessment.done` and `assessment.failed`.
#[derive(Clone, Debug, Serialize)]
pub struct AssessmentData {
    pub assessment_id: AssessmentId,
    pub recording_id: RecordingId,
    /// `done` or `failed`.
    pub status: crate::jobs::Status,
    /// `measured`, or `scenario` for a what-if (which never counts in an operator's record).
    pub kind: AssessmentKind,
    /// The measured assessment a scenario varies.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub baseline_assessment_id: Option<AssessmentId>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<EventError>,
}

impl AssessmentData {
    pub fn done(assessment_id: AssessmentId, recording_id: RecordingId) -> Self {
        Self {
            assessment_id,
            recording_id,
            status: crate::jobs::Status::Done,
            kind: AssessmentKind::Measured,
            baseline_assessment_id: None,
            error: None,
        }
    }

    /// The same data for an assessment of `kind` (a scenario names its baseline).
    pub fn of_kind(self, kind: AssessmentKind, baseline: Option<AssessmentId>) -> Self {
        Self {
            kind,
            baseline_assessment_id: baseline,
            ..self
        }
    }

    pub fn failed(
        assessment_id: AssessmentId,
        recording_id: RecordingId,
        failure: &JobFailure,
    ) -> Self {
        Self {
            assessment_id,
            recording_id,
            status: crate::jobs::Status::Failed,
            kind: AssessmentKind::Measured,
            baseline_assessment_id: None,
            error: Some(EventError {
                code: failure.kind,
                detail: failure.detail.clone(),
            }),
        }
    }
}

/// `data` of the operator-day events: the day as `GET /api/v1/operators/{id}/days` shows it, and the
/// assessment whose completion put it there.
#[derive(Clone, Debug, Serialize)]
pub struct OperatorDayData {
    pub operator_id: OperatorId,
    /// YYYY-MM-DD (UTC).
    pub date: String,
    /// The day's A(8), m/s² (highest axis).
    pub a8_ms2: Option<f64>,
    /// The day's VDV, m/s^1.75 (highest axis).
    pub vdv_ms175: Option<f64>,
    /// The Directive 2002/44/EC classes of the day's A(8) and VDV.
    pub eu_2002_44: Eu2002_44,
    pub assessment_id: AssessmentId,
    pub recording_id: RecordingId,
}

/// The JSON body of an event (what is stored in the outbox and signed).
pub fn body<D: Serialize>(
    type_: EventType,
    timestamp: Timestamp,
    data: D,
) -> Result<String, serde_json::Error> {
    serde_json::to_string(&Envelope {
        type_,
        timestamp,
        data,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn event_names_round_trip_and_match_their_serde_names() {
        for e in EventType::ALL {
            assert_eq!(EventType::parse(e.as_str()), Some(e));
            assert_eq!(serde_json::to_value(e).unwrap(), e.as_str());
        }
        assert_eq!(EventType::parse("assessment.started"), None);
        let all = encode_events(&EventType::ALL);
        assert_eq!(decode_events(&all), EventType::ALL.to_vec());
    }
}
