//! `operator.day_above_action` and `operator.day_above_limit`. Combining an operator's day reads every
//! activity of that day, which does not belong inside the job's completion transaction; so that
//! transaction only inserts a *day check* for the assessment (when its recording names an operator and a
//! webhook of the tenant takes operator-day events), and the check runs right after the commit: the day is
//! combined as `GET /api/v1/operators/{id}/days` combines it ([`crate::days`]) and its EU 2002/44/EC class
//! (the higher of its A(8)'s and its VDV's) compared with the level the day was last announced at. A day
//! is announced once per level it reaches; the check's deletion, the new level and the event's deliveries
//! are one transaction. A crash between the completion and its check leaves the check row, which the
//! delivery loop of any node sweeps ([`sweep`]).

use crate::days::{DaysError, day_of, days_from_rows};
use crate::ids::AssessmentId;
use crate::store::webhooks::{DayCheckSubject, DayNotice};
use crate::store::{Store, StoreError, now};
use crate::webhooks::event::{self, EventType, OperatorDayData};
use spinedose_core::iso2631_1::Class;

/// A check older than this is the sweep's: the worker that inserted it should have run it already.
pub const SWEEP_AFTER_MS: i64 = 10_000;

/// Runs the day check of a done assessment, if it has one; true when this call finished it.
pub async fn check(store: &Store, assessment: &AssessmentId) -> Result<bool, StoreError> {
    let Some(subject) = store.day_check_subject(assessment).await? else {
        return Ok(false);
    };
    let notice = notice(store, assessment, &subject).await?;
    store.finish_day_check(assessment, notice.as_ref()).await
}

/// [`check`], logging a failure (the check stays and is swept later).
pub async fn check_logged(store: &Store, assessment: &AssessmentId) {
    if let Err(e) = check(store, assessment).await {
        tracing::warn!(assessment = %assessment, error = %e, "operator-day check failed; it is retried");
    }
}

/// Checks the day of the recording whose current assessment is `assessment` again (the recording was just
/// dated into a day): a day check when a webhook takes operator-day events, run at once.
pub async fn recheck_logged(store: &Store, tenant: &str, assessment: &AssessmentId) {
    match store.request_day_check(tenant, assessment).await {
        Ok(true) => check_logged(store, assessment).await,
        Ok(false) => {}
        Err(e) => {
            tracing::warn!(assessment = %assessment, error = %e, "queueing an operator-day check failed")
        }
    }
}

/// Runs the checks a crash left behind (older than [`SWEEP_AFTER_MS`]).
pub async fn sweep(store: &Store) -> Result<u64, StoreError> {
    let due = store
        .due_day_checks(crate::store::now_ms() - SWEEP_AFTER_MS, 100)
        .await?;
    let mut n = 0;
    for assessment in due {
        if check(store, &assessment).await? {
            n += 1;
        }
    }
    Ok(n)
}

/// The notice the day calls for: `None` when the recording or operator is gone, `measured_at` names no
/// day, the day cannot be combined or is below the action values.
async fn notice(
    store: &Store,
    assessment: &AssessmentId,
    subject: &DayCheckSubject,
) -> Result<Option<DayNotice>, StoreError> {
    let (Some(recording_id), Some((operator_id, external_id))) =
        (subject.recording_id.clone(), subject.operator.clone())
    else {
        return Ok(None);
    };
    let Some(date) = day_of(subject.measured_at.as_deref()) else {
        return Ok(None);
    };
    let rows = store
        .operator_activities(&subject.tenant, &external_id)
        .await?;
    let day = match days_from_rows(&rows, Some(date), Some(date)) {
        Ok(days) => days.into_iter().next(),
        Err(DaysError::Store(e)) => return Err(e),
        Err(e) => {
            // The days endpoint answers this day with the same problem; there is nothing to announce.
            tracing::warn!(assessment = %assessment, error = %e, "the operator's day cannot be combined");
            None
        }
    };
    let Some((_, day)) = day else {
        return Ok(None);
    };
    let Some(eu) = day.eu_2002_44 else {
        return Ok(None);
    };
    let (level, event) = match eu.a8.max(eu.vdv) {
        Class::BelowAction => return Ok(None),
        Class::AboveAction => (1, EventType::OperatorDayAboveAction),
        Class::AboveLimit => (2, EventType::OperatorDayAboveLimit),
    };
    let data = OperatorDayData {
        operator_id: operator_id.clone(),
        date: day.date.clone(),
        a8_ms2: day.a8_ms2,
        vdv_ms175: day.vdv_ms175,
        eu_2002_44: eu,
        assessment_id: assessment.clone(),
        recording_id,
    };
    let payload = event::body(event, now(), data)
        .map_err(|e| StoreError::Corrupt(format!("event not serialisable: {e}")))?;
    Ok(Some(DayNotice {
        tenant: subject.tenant.clone(),
        operator_id,
        day: day.date,
        level,
        event,
        payload,
    }))
}
