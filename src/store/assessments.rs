use super::{Store, StoreError, now_rfc3339};
use crate::ids::{AssessmentId, RecordingId};
use crate::jobs::{JobFailure, Status};
use spinedose_core::decimate::SeriesPoints;
use spinedose_core::options::AssessmentInput;
use sqlx::FromRow;

/// An assessment with its result, typed (the report stays the stored JSON text: it is sent as stored).
#[derive(Clone, Debug)]
pub struct AssessmentRow {
    pub id: AssessmentId,
    pub recording_id: RecordingId,
    pub created_at: String,
    /// The request with every default written out.
    pub request: AssessmentInput,
    pub status: Status,
    pub progress: f64,
    pub attempts: i64,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
    pub failure: Option<JobFailure>,
    /// The report's JSON when done.
    pub report: Option<String>,
}

/// The columns as stored.
#[derive(FromRow)]
struct Row {
    id: AssessmentId,
    recording_id: RecordingId,
    created_at: String,
    request: String,
    status: Status,
    progress: f64,
    attempts: i64,
    started_at: Option<String>,
    finished_at: Option<String>,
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
    NoSuchRecording,
    /// The queue holds `max_queued` jobs already.
    QueueFull,
}

/// Filters and cursor of an assessment list.
#[derive(Clone, Debug, Default)]
pub struct AssessmentFilter {
    pub status: Option<Status>,
    pub recording_id: Option<String>,
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    pub before: Option<String>,
    pub limit: u32,
}

const SELECT_ROW: &str = "SELECT a.id, a.recording_id, a.created_at, a.request, a.status, a.progress, a.attempts, \
     a.started_at, a.finished_at, a.error, r.report FROM assessments a \
     LEFT JOIN assessment_results r ON r.assessment_id = a.id";

impl Store {
    /// Queues an assessment of a tenant's recording unless the queue is full (one write transaction).
    pub async fn enqueue_assessment(
        &self,
        tenant: &str,
        recording_id: &RecordingId,
        request: &AssessmentInput,
        max_queued: u32,
    ) -> Result<Enqueue, StoreError> {
        let request_json = serde_json::to_string(request)
            .map_err(|e| StoreError::Corrupt(format!("request not serialisable: {e}")))?;
        let mut tx = self.begin_immediate().await?;
        let exists: Option<i64> =
            sqlx::query_scalar("SELECT 1 FROM recordings WHERE tenant = $1 AND id = $2")
                .bind(tenant)
                .bind(recording_id)
                .fetch_optional(&mut *tx)
                .await?;
        if exists.is_none() {
            return Ok(Enqueue::NoSuchRecording);
        }
        let queued: i64 =
            sqlx::query_scalar("SELECT COUNT(*) FROM assessments WHERE status = 'queued'")
                .fetch_one(&mut *tx)
                .await?;
        if queued >= i64::from(max_queued) {
            return Ok(Enqueue::QueueFull);
        }
        let id = AssessmentId::new();
        sqlx::query(
            "INSERT INTO assessments (id, tenant, recording_id, created_at, request, status) \
             VALUES ($1, $2, $3, $4, $5, 'queued')",
        )
        .bind(&id)
        .bind(tenant)
        .bind(recording_id)
        .bind(now_rfc3339())
        .bind(&request_json)
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(Enqueue::Queued(id))
    }

    pub async fn assessment(
        &self,
        tenant: &str,
        id: &AssessmentId,
    ) -> Result<Option<AssessmentRow>, StoreError> {
        let row: Option<Row> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
            "{SELECT_ROW} WHERE a.tenant = $1 AND a.id = $2"
        )))
        .bind(tenant)
        .bind(id)
        .fetch_optional(self.pool())
        .await?;
        row.map(AssessmentRow::try_from).transpose()
    }

    /// One page of a tenant's assessments, newest first, plus whether more follow.
    pub async fn list_assessments(
        &self,
        tenant: &str,
        f: &AssessmentFilter,
    ) -> Result<(Vec<AssessmentRow>, bool), StoreError> {
        let limit = f.limit.clamp(1, 500);
        let sql = format!(
            "{SELECT_ROW} JOIN recordings rec ON rec.id = a.recording_id WHERE a.tenant = $1 \
             AND ($2 IS NULL OR a.status = $2) AND ($3 IS NULL OR a.recording_id = $3) \
             AND ($4 IS NULL OR rec.operator_id = $4) AND ($5 IS NULL OR rec.vehicle_id = $5) \
             AND ($6 IS NULL OR a.id < $6) ORDER BY a.id DESC LIMIT $7"
        );
        let rows: Vec<Row> = sqlx::query_as(sqlx::AssertSqlSafe(sql))
            .bind(tenant)
            .bind(f.status)
            .bind(&f.recording_id)
            .bind(&f.operator_id)
            .bind(&f.vehicle_id)
            .bind(&f.before)
            .bind(i64::from(limit) + 1)
            .fetch_all(self.pool())
            .await?;
        let more = rows.len() > limit as usize;
        let items = rows
            .into_iter()
            .take(limit as usize)
            .map(AssessmentRow::try_from)
            .collect::<Result<_, _>>()?;
        Ok((items, more))
    }

    /// The stored decimated series of a tenant's assessment signal.
    pub async fn assessment_series(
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
        .fetch_optional(self.pool())
        .await?;
        json.map(|j| {
            serde_json::from_str(&j)
                .map_err(|e| StoreError::Corrupt(format!("assessment {id} series {signal}: {e}")))
        })
        .transpose()
    }

    /// Jobs per status (for /metrics).
    pub async fn jobs_by_status(&self) -> Result<Vec<(Status, i64)>, StoreError> {
        Ok(
            sqlx::query_as("SELECT status, COUNT(*) FROM assessments GROUP BY status")
                .fetch_all(self.pool())
                .await?,
        )
    }

    /// Results stored for an assessment (0 or 1; tests check "computed once").
    pub async fn result_count(&self, id: &AssessmentId) -> Result<i64, StoreError> {
        Ok(
            sqlx::query_scalar("SELECT COUNT(*) FROM assessment_results WHERE assessment_id = $1")
                .bind(id)
                .fetch_one(self.pool())
                .await?,
        )
    }
}
