use super::{FailureKind, JobFailure};
use crate::ids::{AssessmentId, RecordingId};
use crate::store::{Store, StoreError, now_ms, now_rfc3339};
use spinedose_core::decimate::SeriesPoints;
use spinedose_core::options::AssessmentInput;
use spinedose_core::report::Report;
use std::time::Duration;

/// A job a worker holds the lease of.
#[derive(Clone, Debug)]
pub struct ClaimedJob {
    pub id: AssessmentId,
    pub tenant: String,
    pub recording_id: RecordingId,
    pub request: AssessmentInput,
    /// This claim's attempt number (1 for the first).
    pub attempt: i64,
}

/// The job life cycle over the store.
#[derive(Clone, Debug)]
pub struct Queue {
    store: Store,
    lease: Duration,
    max_attempts: u32,
}

/// The lease was lost (expired and claimed by another worker): the result is discarded.
#[derive(Debug, thiserror::Error)]
pub enum FinishError {
    #[error("lease on job {0} lost; result discarded")]
    LeaseLost(AssessmentId),
    #[error(transparent)]
    Store(#[from] StoreError),
}

impl From<sqlx::Error> for FinishError {
    fn from(e: sqlx::Error) -> Self {
        Self::Store(StoreError::Db(e))
    }
}

fn lease_ms(d: Duration) -> i64 {
    i64::try_from(d.as_millis()).unwrap_or(i64::MAX / 2)
}

impl Queue {
    pub fn new(store: Store, lease: Duration, max_attempts: u32) -> Self {
        Self {
            store,
            lease,
            max_attempts: max_attempts.max(1),
        }
    }

    pub fn lease(&self) -> Duration {
        self.lease
    }

    /// Claims the oldest queued job, or a running one whose lease expired. A job that has used all its
    /// attempts is marked failed instead of claimed.
    pub async fn claim(&self, worker: &str) -> Result<Option<ClaimedJob>, StoreError> {
        loop {
            let mut tx = self.store.begin_immediate().await?;
            let now = now_ms();
            let row: Option<(AssessmentId, String, RecordingId, String, i64)> = sqlx::query_as(
                "SELECT id, tenant, recording_id, request, attempts FROM assessments \
                 WHERE status = 'queued' OR (status = 'running' AND lease_until_ms < $1) \
                 ORDER BY id LIMIT 1",
            )
            .bind(now)
            .fetch_optional(&mut *tx)
            .await?;
            let Some((id, tenant, recording_id, request, attempts)) = row else {
                return Ok(None);
            };
            let request = serde_json::from_str::<AssessmentInput>(&request);
            let failure = if attempts >= i64::from(self.max_attempts) {
                Some(JobFailure::new(
                    FailureKind::AttemptsExhausted,
                    format!(
                        "the job was started {attempts} times without finishing (worker crashes or lost leases)"
                    ),
                ))
            } else {
                request.as_ref().err().map(|e| {
                    JobFailure::new(
                        FailureKind::InvalidStoredRequest,
                        format!("the stored request does not parse: {e}"),
                    )
                })
            };
            if let Some(failure) = failure {
                sqlx::query(
                    "UPDATE assessments SET status = 'failed', error = $1, finished_at = $2, lease_owner = NULL, \
                     lease_until_ms = NULL WHERE id = $3",
                )
                .bind(encode_failure(&failure)?)
                .bind(now_rfc3339())
                .bind(&id)
                .execute(&mut *tx)
                .await?;
                tx.commit().await?;
                tracing::warn!(job = %id, attempts, kind = ?failure.kind, "job failed before it ran");
                continue;
            }
            let Ok(request) = request else { continue };
            sqlx::query(
                "UPDATE assessments SET status = 'running', attempts = attempts + 1, lease_owner = $1, \
                 lease_until_ms = $2, started_at = COALESCE(started_at, $3) WHERE id = $4",
            )
            .bind(worker)
            .bind(now + lease_ms(self.lease))
            .bind(now_rfc3339())
            .bind(&id)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            return Ok(Some(ClaimedJob {
                id,
                tenant,
                recording_id,
                request,
                attempt: attempts + 1,
            }));
        }
    }

    /// Extends the lease and records progress; false when the lease is no longer this worker's.
    pub async fn heartbeat(
        &self,
        job: &AssessmentId,
        worker: &str,
        progress: f64,
    ) -> Result<bool, StoreError> {
        let done = sqlx::query(
            "UPDATE assessments SET lease_until_ms = $1, progress = $2 \
             WHERE id = $3 AND lease_owner = $4 AND status = 'running'",
        )
        .bind(now_ms() + lease_ms(self.lease))
        .bind(progress.clamp(0.0, 1.0))
        .bind(job)
        .bind(worker)
        .execute(self.store.pool())
        .await?;
        Ok(done.rows_affected() == 1)
    }

    /// Marks the job done and inserts its result and series, only while this worker holds the lease.
    pub async fn complete(
        &self,
        job: &AssessmentId,
        worker: &str,
        report: &Report,
        series: &[(&str, SeriesPoints)],
    ) -> Result<(), FinishError> {
        let encode = |what: &str, e: serde_json::Error| {
            StoreError::Corrupt(format!("{what} not serialisable: {e}"))
        };
        let report_json = serde_json::to_string(report).map_err(|e| encode("report", e))?;
        let series_json = series
            .iter()
            .map(|(name, points)| {
                Ok((
                    *name,
                    serde_json::to_string(points).map_err(|e| encode(name, e))?,
                ))
            })
            .collect::<Result<Vec<_>, StoreError>>()?;
        let mut tx = self.store.begin_immediate().await?;
        let now = now_rfc3339();
        let done = sqlx::query(
            "UPDATE assessments SET status = 'done', progress = 1, finished_at = $1, lease_owner = NULL, \
             lease_until_ms = NULL, error = NULL WHERE id = $2 AND lease_owner = $3 AND status = 'running'",
        )
        .bind(&now)
        .bind(job)
        .bind(worker)
        .execute(&mut *tx)
        .await?;
        if done.rows_affected() != 1 {
            return Err(FinishError::LeaseLost(job.clone()));
        }
        sqlx::query(
            "INSERT INTO assessment_results (assessment_id, report, computed_by, computed_at) VALUES ($1, $2, $3, $4)",
        )
        .bind(job)
        .bind(&report_json)
        .bind(worker)
        .bind(&now)
        .execute(&mut *tx)
        .await?;
        for (signal, json) in &series_json {
            sqlx::query(
                "INSERT INTO assessment_series (assessment_id, signal, data) VALUES ($1, $2, $3)",
            )
            .bind(job)
            .bind(*signal)
            .bind(json)
            .execute(&mut *tx)
            .await?;
        }
        tx.commit().await?;
        Ok(())
    }

    /// Marks the job failed (not retried).
    pub async fn fail(
        &self,
        job: &AssessmentId,
        worker: &str,
        failure: &JobFailure,
    ) -> Result<(), FinishError> {
        let done = sqlx::query(
            "UPDATE assessments SET status = 'failed', error = $1, finished_at = $2, lease_owner = NULL, \
             lease_until_ms = NULL WHERE id = $3 AND lease_owner = $4 AND status = 'running'",
        )
        .bind(encode_failure(failure)?)
        .bind(now_rfc3339())
        .bind(job)
        .bind(worker)
        .execute(self.store.pool())
        .await?;
        if done.rows_affected() != 1 {
            return Err(FinishError::LeaseLost(job.clone()));
        }
        Ok(())
    }

    /// Gives the job back to the queue (shutdown, or a transient error); its attempt still counts.
    pub async fn release(&self, job: &AssessmentId, worker: &str) -> Result<(), StoreError> {
        sqlx::query(
            "UPDATE assessments SET status = 'queued', lease_owner = NULL, lease_until_ms = NULL, progress = 0 \
             WHERE id = $1 AND lease_owner = $2 AND status = 'running'",
        )
        .bind(job)
        .bind(worker)
        .execute(self.store.pool())
        .await?;
        Ok(())
    }
}

fn encode_failure(failure: &JobFailure) -> Result<String, StoreError> {
    serde_json::to_string(failure)
        .map_err(|e| StoreError::Corrupt(format!("failure not serialisable: {e}")))
}
