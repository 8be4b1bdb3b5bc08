use super::{Store, StoreError, new_id, now_rfc3339};
use sqlx::FromRow;

/// An assessment row with its result, as the API shows it.
#[derive(Clone, Debug, FromRow)]
pub struct AssessmentRow {
    pub id: String,
    pub recording_id: String,
    pub created_at: String,
    pub request: String,
    pub status: String,
    pub progress: f64,
    pub attempts: i64,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
    pub error: Option<String>,
    pub report: Option<String>,
}

/// Why an assessment was not queued.
#[derive(Debug)]
pub enum Enqueue {
    Queued(String),
    NoSuchRecording,
    /// The queue holds `max_queued` jobs already.
    QueueFull,
}

/// Filters and cursor of an assessment list.
#[derive(Clone, Debug, Default)]
pub struct AssessmentFilter {
    pub status: Option<String>,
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
        recording_id: &str,
        request_json: &str,
        max_queued: u32,
    ) -> Result<Enqueue, StoreError> {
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
        let id = new_id();
        sqlx::query(
            "INSERT INTO assessments (id, tenant, recording_id, created_at, request, status) \
             VALUES ($1, $2, $3, $4, $5, 'queued')",
        )
        .bind(&id)
        .bind(tenant)
        .bind(recording_id)
        .bind(now_rfc3339())
        .bind(request_json)
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(Enqueue::Queued(id))
    }

    pub async fn assessment(
        &self,
        tenant: &str,
        id: &str,
    ) -> Result<Option<AssessmentRow>, StoreError> {
        Ok(sqlx::query_as(sqlx::AssertSqlSafe(format!(
            "{SELECT_ROW} WHERE a.tenant = $1 AND a.id = $2"
        )))
        .bind(tenant)
        .bind(id)
        .fetch_optional(self.pool())
        .await?)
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
        let rows: Vec<AssessmentRow> = sqlx::query_as(sqlx::AssertSqlSafe(sql))
            .bind(tenant)
            .bind(&f.status)
            .bind(&f.recording_id)
            .bind(&f.operator_id)
            .bind(&f.vehicle_id)
            .bind(&f.before)
            .bind(i64::from(limit) + 1)
            .fetch_all(self.pool())
            .await?;
        let more = rows.len() > limit as usize;
        Ok((rows.into_iter().take(limit as usize).collect(), more))
    }

    /// The stored decimated series (JSON `SeriesPoints`) of a tenant's assessment signal.
    pub async fn assessment_series(
        &self,
        tenant: &str,
        id: &str,
        signal: &str,
    ) -> Result<Option<String>, StoreError> {
        Ok(sqlx::query_scalar(
            "SELECT s.data FROM assessment_series s JOIN assessments a ON a.id = s.assessment_id \
             WHERE a.tenant = $1 AND a.id = $2 AND s.signal = $3",
        )
        .bind(tenant)
        .bind(id)
        .bind(signal)
        .fetch_optional(self.pool())
        .await?)
    }

    /// Jobs per status (for /metrics).
    pub async fn jobs_by_status(&self) -> Result<Vec<(String, i64)>, StoreError> {
        Ok(
            sqlx::query_as("SELECT status, COUNT(*) FROM assessments GROUP BY status")
                .fetch_all(self.pool())
                .await?,
        )
    }

    /// Results stored for an assessment (0 or 1; tests check "computed once").
    pub async fn result_count(&self, id: &str) -> Result<i64, StoreError> {
        Ok(
            sqlx::query_scalar("SELECT COUNT(*) FROM assessment_results WHERE assessment_id = $1")
                .bind(id)
                .fetch_one(self.pool())
                .await?,
        )
    }
}
