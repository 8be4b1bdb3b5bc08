use super::JobFailure;
use crate::ids::{AssessmentId, RecordingId};
use crate::store::jobs::{JobResult, Worker};
use crate::store::{Store, StoreError};
use spinedose_core::decimate::SeriesPoints;
use spinedose_core::options::AssessmentInput;
use spinedose_core::report::Report;
use std::sync::Arc;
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
    heartbeat: Duration,
    max_attempts: u32,
    /// This process's stable identity (`serve --node-id`), recorded with every lease it takes.
    node: Arc<str>,
}

/// How long leases last and how often a running job renews its own.
#[derive(Clone, Copy, Debug)]
pub struct LeaseTiming {
    pub lease: Duration,
    /// Clamped to a third of the lease, so two heartbeats may be lost before the lease expires.
    pub heartbeat: Duration,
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
    pub fn new(store: Store, timing: LeaseTiming, max_attempts: u32, node: &str) -> Self {
        Self {
            store,
            lease: timing.lease,
            heartbeat: timing.heartbeat.min(timing.lease / 3),
            max_attempts: max_attempts.max(1),
            node: node.into(),
        }
    }

    pub fn lease(&self) -> Duration {
        self.lease
    }

    /// How often a running job's lease is renewed.
    pub fn heartbeat_every(&self) -> Duration {
        self.heartbeat
    }

    pub fn node(&self) -> &str {
        &self.node
    }

    /// Requeues the jobs this node's previous life held (see [`crate::store::jobs::JobRows::requeue_node_jobs`]).
    pub async fn reclaim_own(&self) -> Result<u64, StoreError> {
        self.store.requeue_node_jobs(&self.node).await
    }

    /// Claims the oldest queued job, or a running one whose lease expired. A job that has used all its
    /// attempts is marked failed instead of claimed.
    pub async fn claim(&self, worker: &str) -> Result<Option<ClaimedJob>, StoreError> {
        self.store
            .claim_job(
                &Worker {
                    id: worker,
                    node: &self.node,
                },
                lease_ms(self.lease),
                self.max_attempts,
            )
            .await
    }

    /// Extends the lease and records progress; false when the lease is no longer this worker's.
    pub async fn heartbeat(
        &self,
        job: &AssessmentId,
        worker: &str,
        progress: f64,
    ) -> Result<bool, StoreError> {
        self.store
            .heartbeat_job(job, worker, lease_ms(self.lease), progress)
            .await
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
        self.store
            .complete_job(
                job,
                worker,
                JobResult {
                    report_json: &report_json,
                    series_json: &series_json,
                },
            )
            .await
    }

    /// Marks the job failed (not retried).
    pub async fn fail(
        &self,
        job: &AssessmentId,
        worker: &str,
        failure: &JobFailure,
    ) -> Result<(), FinishError> {
        self.store.fail_job(job, worker, failure).await
    }

    /// Gives the job back to the queue (shutdown, or a transient error); its attempt still counts.
    pub async fn release(&self, job: &AssessmentId, worker: &str) -> Result<(), StoreError> {
        self.store.release_job(job, worker).await
    }
}
