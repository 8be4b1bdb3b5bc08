//! Assessments run as durable jobs: the assessment row is the job (status, attempts, lease), claimed by a
//! worker in a `BEGIN IMMEDIATE` transaction, kept alive by heartbeats, claimed again when its lease
//! expires (the worker crashed), and finished in the same transaction that inserts its only result row.

/// Claim, heartbeat, complete, fail and release: the SQL of the job life cycle.
pub mod queue;
/// A worker's dedicated OS thread for the computation.
pub mod threads;
/// The bounded pool: async loops that claim jobs and run the computation on their own threads.
pub mod worker;

use serde::{Deserialize, Serialize};

/// Where an assessment's job is in its life.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Queued,
    Running,
    Done,
    Failed,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Queued => "queued",
            Self::Running => "running",
            Self::Done => "done",
            Self::Failed => "failed",
        }
    }
}

/// Not one of the four statuses.
#[derive(Debug, thiserror::Error)]
#[error("unknown job status {0:?}")]
pub struct UnknownStatus(String);

impl std::str::FromStr for Status {
    type Err = UnknownStatus;
    fn from_str(s: &str) -> Result<Self, UnknownStatus> {
        [Self::Queued, Self::Running, Self::Done, Self::Failed]
            .into_iter()
            .find(|v| v.as_str() == s)
            .ok_or_else(|| UnknownStatus(s.to_owned()))
    }
}

/// The `status` column as stored (TEXT in both backends).
impl TryFrom<String> for Status {
    type Error = UnknownStatus;
    fn try_from(s: String) -> Result<Self, UnknownStatus> {
        s.parse()
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Why a job ended `failed` (stored with the job; the HTTP layer renders it as a problem document).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// The stored request no longer parses (written by an incompatible version).
    InvalidStoredRequest,
    /// The computation panicked: a defect, reported and not retried.
    ComputationPanicked,
    /// The job was claimed `max_attempts` times without finishing (crashes or lost leases).
    AttemptsExhausted,
    /// The blocking task could not be joined.
    Internal,
    /// The recording's samples fail their checksum or are missing from the blob store.
    CorruptSamples,
}

/// A failed job's reason.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, thiserror::Error)]
#[error("{detail}")]
pub struct JobFailure {
    pub kind: FailureKind,
    pub detail: String,
}

impl JobFailure {
    pub fn new(kind: FailureKind, detail: impl Into<String>) -> Self {
        Self {
            kind,
            detail: detail.into(),
        }
    }
}
