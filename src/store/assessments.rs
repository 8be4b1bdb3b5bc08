use super::postgres::PgDb;
use super::recordings::Idempotency;
use super::sqlite::SqliteDb;
use super::{StoreError, now};
use crate::ids::{AssessmentId, RecordingId};
use crate::jobs::{JobFailure, Status};
use crate::timestamp::Timestamp;
use async_trait::async_trait;
use spinedose_core::decimate::SeriesPoints;
use spinedose_core::options::AssessmentInput;
use sqlx::FromRow;

/// What an assessment is to the operator's record.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, utoipa::ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum AssessmentKind {
    /// An assessment of the recording as measured: the newest done one of a recording counts in its
    /// operator's days, working life, fleet figures, PDFs and day webhooks.
    Measured,
    /// A what-if of a measured assessment (`baseline_assessment_id`): never counts as a measurement.
    Scenario,
}

impl AssessmentKind {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Measured => "measured",
            Self::Scenario => "scenario",
        }
    }

    /// The kind of a request: a what-if is a scenario.
    pub fn of(request: &AssessmentInput) -> Self {
        if request.what_if.is_some() {
            Self::Scenario
        } else {
            Self::Measured
        }
    }
}

impl TryFrom<String> for AssessmentKind {
    type Error = StoreError;
    fn try_from(s: String) -> Result<Self, StoreError> {
        match s.as_str() {
            "measured" => Ok(Self::Measured),
            "scenario" => Ok(Self::Scenario),
            _ => Err(StoreError::Corrupt(format!("assessment kind {s:?}"))),
        }
    }
}

/// An assessment with its result, typed (the report stays the stored JSON text: it is sent as stored).
#[derive(Clone, Debug)]
pub struct AssessmentRow {
    pub id: AssessmentId,
    pub recording_id: RecordingId,
    pub created_at: Timestamp,
    pub kind: AssessmentKind,
    /// The measured assessment a scenario varies.
    pub baseline_assessment_id: Option<AssessmentId>,
    /// For a measured assessment: the next done measured assessment of its recording created after it
    /// (none for the current one and for scenarios).
    pub superseded_by: Option<AssessmentId>,
    /// The recording's labels, as the list's summaries and CSV show them.
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    pub measured_at: Option<String>,
    /// The request with every default written out.
    pub request: AssessmentInput,
    pub status: Status,
    pub progress: f64,
    pub attempts: i64,
    pub started_at: Option<Timestamp>,
    pub finished_at: Option<Timestamp>,
    pub failure: Option<JobFailure>,
    /// The report's JSON when done.
    pub report: Option<String>,
}

/// The columns as stored.
#[derive(FromRow)]
struct Row {
    id: AssessmentId,
    recording_id: RecordingId,
    created_at: Timestamp,
    #[sqlx(try_from = "String")]
    kind: AssessmentKind,
    baseline_assessment_id: Option<AssessmentId>,
    superseded_by: Option<AssessmentId>,
    operator_id: Option<String>,
    vehicle_id: Option<String>,
    measured_at: Option<String>,
    request: String,
    #[sqlx(try_from = "String")]
    status: Status,
    progress: f64,
    attempts: i64,
    started_at: Option<Timestamp>,
    finished_at: Option<Timestamp>,
    error: Option<String>,
    report: Option<String>,
}

impl TryFrom<Row> for AssessmentRow {
    type Error = StoreError;
    fn try_from(r: Row) -> Result<Self, StoreError> {
        let corrupt = |what: &str, e: serde_json::Error| {
            StoreError::Corrupt(format!("assessment {}: {what}: {e}", r.id))
        };
        let request = serde_json::from_str(&r.request).map_err(|e| corrupt("request", e))?;
        let failure = r
            .error
            .as_deref()
            .map(serde_json::from_str)
            .transpose()
            .map_err(|e| corrupt("error", e))?;
        Ok(Self {
            id: r.id,
            recording_id: r.recording_id,
            created_at: r.created_at,
            kind: r.kind,
            baseline_assessment_id: r.baseline_assessment_id,
            superseded_by: r.superseded_by,
            operator_id: r.operator_id,
            vehicle_id: r.vehicle_id,
            measured_at: r.measured_at,
            request,
            status: r.status,
            progress: r.progress,
            attempts: r.attempts,
            started_at: r.started_at,
            finished_at: r.finished_at,
            failure,
            report: r.report,
        })
    }
}

/// Why an assessment was not queued.
#[derive(Debug)]
pub enum Enqueue {
    Queued(AssessmentId),
    /// The `Idempotency-Key` was used before with this request: the first assessment.
    Replayed(AssessmentId),
    /// The `Idempotency-Key` was used before with another request.
    KeyReused,
    NoSuchRecording,
    /// The recording is open (appendable) or failed: not assessable.
    RecordingNotComplete,
    /// The queue holds `max_queued` jobs already.
    QueueFull,
}

/// The outcome of deleting an assessment.
#[derive(Debug, PartialEq, Eq)]
pub enum AssessmentDeleted {
    /// Deleted, with these scenarios of it.
    Yes {
        scenarios: Vec<AssessmentId>,
    },
    NotFound,
    /// It (or one of its scenarios) is queued or running, and no erasure was asked.
    Busy,
}

/// Filters and cursor of an assessment list.
#[derive(Clone, Debug, Default)]
pub struct AssessmentFilter {
    pub status: Option<Status>,
    pub kind: Option<AssessmentKind>,
    pub recording_id: Option<RecordingId>,
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    pub before: Option<AssessmentId>,
    pub limit: u32,
}

/// An assessment with its job, result and recording labels. `superseded_by` is derived, never stored: the
/// next done measured assessment of the same recording, so deleting one re-links the others by itself.
const SELECT_ROW: &str = "SELECT a.id, a.recording_id, a.created_at, a.kind, a.baseline_assessment_id, \
     (SELECT b.id FROM assessments b JOIN jobs jb ON jb.assessment_id = b.id \
      WHERE a.kind = 'measured' AND b.recording_id = a.recording_id AND b.kind = 'measured' \
      AND jb.status = 'done' AND b.id > a.id ORDER BY b.id LIMIT 1) AS superseded_by, \
     rec.operator_id, rec.vehicle_id, rec.measured_at, \
     a.request, j.status, j.progress, j.attempts, \
     j.started_at, j.finished_at, j.error, r.report FROM assessments a \
     JOIN jobs j ON j.assessment_id = a.id \
     JOIN recordings rec ON rec.id = a.recording_id \
     LEFT JOIN assessment_results r ON r.assessment_id = a.id";

/// Deletes one assessment (`$1`) and what refers to it, in the caller's transaction.
const ASSESSMENT_CASCADE: [&str; 5] = [
    "DELETE FROM assessment_idempotency_keys WHERE assessment_id = $1",
    "DELETE FROM assessment_series WHERE assessment_id = $1",
    "DELETE FROM assessment_results WHERE assessment_id = $1",
    "DELETE FROM jobs WHERE assessment_id = $1",
    "DELETE FROM assessments WHERE id = $1",
];

/// The assessment queries, one implementation for both backends.
#[async_trait]
pub trait AssessmentRows {
    /// Queues an assessment of a tenant's recording unless the queue is full (one write transaction;
    /// on PostgreSQL the bound is approximate under concurrent submissions, by at most the number of nodes).
    /// With `idempotency` (built by [`Idempotency::for_assessment`] from the request as stored), a key seen
    /// before answers `Replayed` or `KeyReused` and queues nothing.
    async fn enqueue_assessment(
        &self,
        tenant: &str,
        recording_id: &RecordingId,
        request: &AssessmentInput,
        max_queued: u32,
        idempotency: Option<&Idempotency>,
    ) -> Result<Enqueue, StoreError>;

    async fn assessment(
        &self,
        tenant: &str,
        id: &AssessmentId,
    ) -> Result<Option<AssessmentRow>, StoreError>;

    /// One page of a tenant's assessments, newest first, plus whether more follow.
    async fn list_assessments(
        &self,
        tenant: &str,
        f: &AssessmentFilter,
    ) -> Result<(Vec<AssessmentRow>, bool), StoreError>;

    /// The stored decimated series of a tenant's assessment signal.
    async fn assessment_series(
        &self,
        tenant: &str,
        id: &AssessmentId,
        signal: &str,
    ) -> Result<Option<SeriesPoints>, StoreError>;

    /// Deletes a tenant's assessment with its scenarios (their jobs, results, series, idempotency keys and
    /// day checks), in one transaction; one queued or running is `Busy` unless `erase`.
    async fn delete_assessment_rows(
        &self,
        tenant: &str,
        id: &AssessmentId,
        erase: bool,
    ) -> Result<AssessmentDeleted, StoreError>;

    /// Jobs per status (for /metrics).
    async fn jobs_by_status(&self) -> Result<Vec<(Status, i64)>, StoreError>;

    /// Results stored for an assessment (0 or 1; tests check "computed once").
    async fn result_count(&self, id: &AssessmentId) -> Result<i64, StoreError>;
}

macro_rules! assessment_rows {
    ($backend:ty) => {
        impl $backend {
            /// What an `Idempotency-Key` seen before answers, if it was.
            async fn idempotent_assessment(
                &self,
                tenant: &str,
                idempotency: Option<&Idempotency>,
            ) -> Result<Option<Enqueue>, StoreError> {
                let Some(i) = idempotency else {
                    return Ok(None);
                };
                let seen: Option<(String, AssessmentId)> = sqlx::query_as(
                    "SELECT request_sha256, assessment_id FROM assessment_idempotency_keys \
                     WHERE tenant = $1 AND key = $2",
                )
                .bind(tenant)
                .bind(&i.key)
                .fetch_optional(&self.pool)
                .await?;
                Ok(seen.map(|(sha, id)| {
                    if sha == i.request_sha256 {
                        Enqueue::Replayed(id)
                    } else {
                        Enqueue::KeyReused
                    }
                }))
            }
        }

        #[async_trait]
        impl AssessmentRows for $backend {
            async fn enqueue_assessment(
                &self,
                tenant: &str,
                recording_id: &RecordingId,
                request: &AssessmentInput,
                max_queued: u32,
                idempotency: Option<&Idempotency>,
            ) -> Result<Enqueue, StoreError> {
                let request_json = serde_json::to_string(request)
                    .map_err(|e| StoreError::Corrupt(format!("request not serialisable: {e}")))?;
                if let Some(seen) = self.idempotent_assessment(tenant, idempotency).await? {
                    return Ok(seen);
                }
                let mut tx = self.begin_write().await?;
                let status: Option<String> =
                    sqlx::query_scalar("SELECT status FROM recordings WHERE tenant = $1 AND id = $2")
                        .bind(tenant)
                        .bind(recording_id)
                        .fetch_optional(&mut *tx)
                        .await?;
                match status.as_deref() {
                    None => return Ok(Enqueue::NoSuchRecording),
                    Some("complete") => {}
                    Some(_) => return Ok(Enqueue::RecordingNotComplete),
                }
                let queued: i64 =
                    sqlx::query_scalar("SELECT COUNT(*) FROM jobs WHERE status = 'queued'")
                        .fetch_one(&mut *tx)
                        .await?;
                if queued >= i64::from(max_queued) {
                    return Ok(Enqueue::QueueFull);
                }
                let id = AssessmentId::new();
                let baseline = request
                    .what_if
                    .as_ref()
                    .map(|w| w.baseline_assessment_id.parse::<AssessmentId>())
                    .transpose()
                    .map_err(|_| StoreError::Corrupt("a what-if's baseline is not an id".into()))?;
                sqlx::query(
                    "INSERT INTO assessments (id, tenant, recording_id, created_at, request, kind, \
                     baseline_assessment_id) VALUES ($1, $2, $3, $4, $5, $6, $7)",
                )
                .bind(&id)
                .bind(tenant)
                .bind(recording_id)
                .bind(now())
                .bind(&request_json)
                .bind(AssessmentKind::of(request).as_str())
                .bind(&baseline)
                .execute(&mut *tx)
                .await?;
                sqlx::query("INSERT INTO jobs (assessment_id, status) VALUES ($1, 'queued')")
                    .bind(&id)
                    .execute(&mut *tx)
                    .await?;
                if let Some(i) = idempotency {
                    let stored = sqlx::query(
                        "INSERT INTO assessment_idempotency_keys \
                         (tenant, key, request_sha256, assessment_id, created_at) \
                         VALUES ($1, $2, $3, $4, $5) ON CONFLICT (tenant, key) DO NOTHING",
                    )
                    .bind(tenant)
                    .bind(&i.key)
                    .bind(&i.request_sha256)
                    .bind(&id)
                    .bind(now())
                    .execute(&mut *tx)
                    .await?;
                    if stored.rows_affected() == 0 {
                        // A concurrent retry with the same key committed first: keep its assessment.
                        drop(tx);
                        return self
                            .idempotent_assessment(tenant, idempotency)
                            .await?
                            .ok_or_else(|| StoreError::Corrupt("idempotency key vanished".into()));
                    }
                }
                Self::job_queued(&mut tx).await?;
                tx.commit().await?;
                Ok(Enqueue::Queued(id))
            }

            async fn assessment(
                &self,
                tenant: &str,
                id: &AssessmentId,
            ) -> Result<Option<AssessmentRow>, StoreError> {
                let row: Option<Row> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "{SELECT_ROW} WHERE a.tenant = $1 AND a.id = $2"
                )))
                .bind(tenant)
                .bind(id)
                .fetch_optional(&self.pool)
                .await?;
                row.map(AssessmentRow::try_from).transpose()
            }

            async fn list_assessments(
                &self,
                tenant: &str,
                f: &AssessmentFilter,
            ) -> Result<(Vec<AssessmentRow>, bool), StoreError> {
                let limit = f.limit.clamp(1, 500);
                let sql = format!(
                    "{SELECT_ROW} WHERE a.tenant = $1 \
                     AND ($2 IS NULL OR j.status = $2) AND ($3 IS NULL OR a.recording_id = $3) \
                     AND ($4 IS NULL OR rec.operator_id = $4) AND ($5 IS NULL OR rec.vehicle_id = $5) \
                     AND ($6 IS NULL OR a.id < $6) AND ($8 IS NULL OR a.kind = $8) \
                     ORDER BY a.id DESC LIMIT $7"
                );
                let rows: Vec<Row> = sqlx::query_as(sqlx::AssertSqlSafe(sql))
                    .bind(tenant)
                    .bind(f.status.map(Status::as_str))
                    .bind(&f.recording_id)
                    .bind(&f.operator_id)
                    .bind(&f.vehicle_id)
                    .bind(&f.before)
                    .bind(i64::from(limit) + 1)
                    .bind(f.kind.map(AssessmentKind::as_str))
                    .fetch_all(&self.pool)
                    .await?;
                let more = rows.len() > limit as usize;
                let items = rows
                    .into_iter()
                    .take(limit as usize)
                    .map(AssessmentRow::try_from)
                    .collect::<Result<_, _>>()?;
                Ok((items, more))
            }

            async fn assessment_series(
                &self,
                tenant: &str,
                id: &AssessmentId,
                signal: &str,
            ) -> Result<Option<SeriesPoints>, StoreError> {
                let json: Option<String> = sqlx::query_scalar(
                    "SELECT s.data FROM assessment_series s JOIN assessments a ON a.id = s.assessment_id \
                     WHERE a.tenant = $1 AND a.id = $2 AND s.signal = $3",
                )
                .bind(tenant)
                .bind(id)
                .bind(signal)
                .fetch_optional(&self.pool)
                .await?;
                json.map(|j| {
                    serde_json::from_str(&j).map_err(|e| {
                        StoreError::Corrupt(format!("assessment {id} series {signal}: {e}"))
                    })
                })
                .transpose()
            }

            async fn delete_assessment_rows(
                &self,
                tenant: &str,
                id: &AssessmentId,
                erase: bool,
            ) -> Result<AssessmentDeleted, StoreError> {
                let mut tx = self.begin_write().await?;
                let found: Option<AssessmentId> =
                    sqlx::query_scalar("SELECT id FROM assessments WHERE tenant = $1 AND id = $2")
                        .bind(tenant)
                        .bind(id)
                        .fetch_optional(&mut *tx)
                        .await?;
                if found.is_none() {
                    return Ok(AssessmentDeleted::NotFound);
                }
                let scenarios: Vec<AssessmentId> = sqlx::query_scalar(
                    "SELECT id FROM assessments WHERE tenant = $1 AND baseline_assessment_id = $2 \
                     ORDER BY id",
                )
                .bind(tenant)
                .bind(id)
                .fetch_all(&mut *tx)
                .await?;
                let all: Vec<&AssessmentId> = std::iter::once(id).chain(&scenarios).collect();
                if !erase {
                    for a in &all {
                        let status: Option<String> = sqlx::query_scalar(
                            "SELECT status FROM jobs WHERE assessment_id = $1",
                        )
                        .bind(*a)
                        .fetch_optional(&mut *tx)
                        .await?;
                        if matches!(status.as_deref(), Some("queued" | "running")) {
                            return Ok(AssessmentDeleted::Busy);
                        }
                    }
                }
                for a in &all {
                    sqlx::query("DELETE FROM webhook_day_checks WHERE assessment_id = $1")
                        .bind(*a)
                        .execute(&mut *tx)
                        .await?;
                    for sql in ASSESSMENT_CASCADE {
                        sqlx::query(sql).bind(*a).execute(&mut *tx).await?;
                    }
                }
                tx.commit().await?;
                Ok(AssessmentDeleted::Yes { scenarios })
            }

            async fn jobs_by_status(&self) -> Result<Vec<(Status, i64)>, StoreError> {
                let rows: Vec<(String, i64)> =
                    sqlx::query_as("SELECT status, COUNT(*) FROM jobs GROUP BY status")
                        .fetch_all(&self.pool)
                        .await?;
                rows.into_iter()
                    .map(|(s, n)| {
                        let status = s
                            .parse()
                            .map_err(|_| StoreError::Corrupt(format!("job status {s:?}")))?;
                        Ok((status, n))
                    })
                    .collect()
            }

            async fn result_count(&self, id: &AssessmentId) -> Result<i64, StoreError> {
                Ok(sqlx::query_scalar(
                    "SELECT COUNT(*) FROM assessment_results WHERE assessment_id = $1",
                )
                .bind(id)
                .fetch_one(&self.pool)
                .await?)
            }
        }
    };
}

assessment_rows!(SqliteDb);
assessment_rows!(PgDb);

impl super::Store {
    /// Deletes an assessment and its scenarios (see [`AssessmentRows::delete_assessment_rows`]); this
    /// node forgets its remembered views at once (a superseded view names the deleted one).
    pub async fn delete_assessment(
        &self,
        tenant: &str,
        id: &AssessmentId,
        erase: bool,
    ) -> Result<AssessmentDeleted, StoreError> {
        let deleted = self.delete_assessment_rows(tenant, id, erase).await?;
        if matches!(deleted, AssessmentDeleted::Yes { .. }) {
            self.forget_done_views();
            if erase {
                self.scrub_after_erasure().await?;
            }
        }
        Ok(deleted)
    }
}
