//! What an operator's record shows beside the days: recordings that name no day (so count in none), and
//! current assessments whose subject the operator's profile no longer gives (edited since), which a
//! re-assessment would change. Both are computed from the rows on every request, like the days.

use crate::days::day_of;
use crate::ids::{AssessmentId, RecordingId};
use crate::store::StoreError;
use crate::store::operators::{ActivityRow, Operator, RecordingDate};
use crate::timestamp::Timestamp;
use chrono::Datelike;
use serde::Serialize;
use spinedose_core::Warning;
use spinedose_core::report::Report;
use std::collections::HashSet;
use utoipa::ToSchema;

/// A recording of the operator whose `measured_at` names no day.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct UndatedRecording {
    pub recording_id: RecordingId,
    pub created_at: Timestamp,
    pub file_name: Option<String>,
    /// The label as sent, when it is not an RFC 3339 time.
    pub measured_at: Option<String>,
}

/// A current assessment whose figures the operator's profile would now give otherwise.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct ProfileMismatch {
    pub assessment_id: AssessmentId,
    pub recording_id: RecordingId,
    /// The subject and exposure fields (`body_mass_kg`, `age_years`, …) that were not requested and
    /// differ from what the profile gives now.
    pub fields: Vec<String>,
}

/// The recordings of `dates` that name no day, oldest first.
pub fn undated(dates: Vec<RecordingDate>) -> Vec<UndatedRecording> {
    dates
        .into_iter()
        .filter(|d| day_of(d.measured_at.as_deref()).is_none())
        .map(|d| UndatedRecording {
            recording_id: d.id,
            created_at: d.created_at,
            file_name: d.file_name,
            measured_at: d.measured_at,
        })
        .collect()
}

/// The warning the operator's view carries while recordings are undated.
pub fn undated_warning(undated: &[UndatedRecording]) -> Option<Warning> {
    (!undated.is_empty()).then(|| {
        Warning::new(
            "undated_recordings",
            format!(
                "{} recording(s) name no day (no measured_at, and no absolute time column in the file), so \
                 they count in no day and no working life; date each with PATCH /api/v1/recordings/{{id}} \
                 {{\"measured_at\": \"2026-03-04T08:00:00Z\"}}",
                undated.len()
            ),
        )
    })
}

/// The current assessments (the first row of each recording) of `rows` that the operator's profile no
/// longer matches; reports stored before their sources were kept are not judged.
pub fn profile_mismatches(
    operator: &Operator,
    rows: &[ActivityRow],
) -> Result<Vec<ProfileMismatch>, StoreError> {
    let profile = operator.profile.as_core();
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    for row in rows {
        if !seen.insert(&row.recording_id) {
            continue;
        }
        let report: Report = serde_json::from_str(&row.report).map_err(|e| {
            StoreError::Corrupt(format!("assessment {}: report: {e}", row.assessment_id))
        })?;
        let Some(subject) = &report.subject else {
            continue;
        };
        let year = day_of(row.measured_at.as_deref()).map(|d| d.year());
        let fields = profile.mismatches(&report.exposure, &subject.source, year);
        if !fields.is_empty() {
            out.push(ProfileMismatch {
                assessment_id: row.assessment_id.clone(),
                recording_id: row.recording_id.clone(),
                fields: fields.into_iter().map(str::to_owned).collect(),
            });
        }
    }
    Ok(out)
}
