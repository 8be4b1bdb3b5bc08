//! `POST /api/v1/assessments/{id}/what-if`: a new assessment of the baseline's recording and request under
//! a scenario (a suspension seat driven by the floor channel, another daily duration, another body mass);
//! its report adds `comparison`, the headline figures beside the baseline's.

use super::ApiContext;
use super::assessments::{assessment_id, idempotency_key, queue};
use super::auth::Tenant;
use super::error::{ApiError, Missing, Problem, ResultExt};
use super::json_body::ApiJson;
use crate::jobs::Status;
use axum::extract::{Path, State};
use axum::http::HeaderMap;
use axum::response::Response;
use spinedose_core::options::WhatIfInput;
use spinedose_core::what_if::{Scenario, ScenarioError};

/// Queue a what-if assessment of a done assessment.
///
/// The body is one scenario: `{"seat": {"suspension": {"natural_frequency_hz": 1.5, "damping_ratio":
/// 0.3}}}` (with optional `fore_aft` and `lateral` suspensions; needs the recording's `floor_z`, and
/// `floor_x` / `floor_y` for those), `{"daily_exposure_h": 4}` or `{"body_mass_kg": 95}`. The new
/// assessment has `baseline_assessment_id`; its report adds `comparison`. `Idempotency-Key` works as for
/// `POST /api/v1/assessments`.
#[utoipa::path(
    post, path = "/api/v1/assessments/{id}/what-if", tag = "assessments", operation_id = "create_what_if",
    params(("id" = String, Path, description = "The baseline assessment's id"),
           ("Idempotency-Key" = Option<String>, Header, min_length = 1, max_length = 255, pattern = r"^[!-~]+$", description = "Makes a retried submission return the first assessment (1–255 visible ASCII characters; anything else is a 400)")),
    request_body = Scenario,
    responses(
        (status = 202, description = "Queued (or, for a replayed Idempotency-Key, the first assessment)", body = super::assessments::AssessmentView,
         headers(("Location" = String, description = "Path to poll"))),
        (status = 400, description = "The body is not JSON, or the Idempotency-Key is malformed", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such assessment for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "The baseline is not done yet (`assessment_not_done`)", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is larger than 64 KiB", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Not application/json", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A field is unknown or out of range (`field` names it); the recording lacks the floor channel a seat scenario needs (`scenario_needs_floor`); the baseline is itself a what-if (`invalid_scenario`)", body = Problem, content_type = "application/problem+json"),
        (status = 429, description = "The tenant has as many assessments queued or running as it may", body = Problem, content_type = "application/problem+json",
         headers(("Retry-After" = u64, description = "Seconds to wait"))),
        (status = 503, description = "Queue full (see Retry-After)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn create_what_if(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
    headers: HeaderMap,
    ApiJson(scenario): ApiJson<Scenario>,
) -> Result<Response, ApiError> {
    let key = idempotency_key(&headers)?;
    let baseline_id = assessment_id(&id)?;
    let baseline = ctx
        .store
        .assessment(&tenant, &baseline_id)
        .await
        .or_not_found(Missing::Assessment)?;
    if baseline.request.what_if.is_some() {
        return Err(ApiError::InvalidScenario {
            field: "id".into(),
            detail: "the baseline is itself a what-if: vary the measured assessment (its \
                     baseline_assessment_id) instead"
                .into(),
        });
    }
    if baseline.status != Status::Done {
        return Err(ApiError::AssessmentNotDone {
            status: baseline.status,
            what: "what-if scenarios",
        });
    }
    let options = baseline.request.parse()?;
    scenario.options(&options).map_err(|e| scenario_error(&e))?;
    let recording = ctx
        .store
        .recording(&tenant, &baseline.recording_id)
        .await?
        .ok_or(ApiError::NotFound(Missing::Recording))?;
    let has = recording.extra_channels()?;
    if let Some(missing) = scenario
        .needs_channels()
        .into_iter()
        .find(|c| !has.contains(c))
    {
        return Err(scenario_error(&ScenarioError::NeedsFloor(missing)));
    }
    let mut request = baseline.request.clone();
    request.what_if = Some(WhatIfInput {
        baseline_assessment_id: baseline_id.to_string(),
        scenario,
    });
    queue(&ctx, &tenant, &baseline.recording_id, &request, key).await
}

/// A scenario that cannot apply, as the problem naming its part.
fn scenario_error(e: &ScenarioError) -> ApiError {
    match e {
        ScenarioError::NeedsFloor(channel) => ApiError::ScenarioNeedsFloor {
            field: match channel.axis {
                spinedose_core::Axis::X => "seat.fore_aft",
                spinedose_core::Axis::Y => "seat.lateral",
                spinedose_core::Axis::Z => "seat.suspension",
            }
            .into(),
            detail: e.to_string(),
        },
        ScenarioError::Exposure(x) => ApiError::InvalidScenario {
            field: x.field.to_owned(),
            detail: x.to_string(),
        },
        ScenarioError::Recording(_) => ApiError::InvalidScenario {
            field: "seat".into(),
            detail: e.to_string(),
        },
    }
}
