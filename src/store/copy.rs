//! `spinedose store copy`: a whole installation (keys, operators, recordings with their samples, assessments with
//! their jobs, results and series) from one store into another — typically the embedded SQLite default
//! into PostgreSQL and an object store.
//!
//! Resumable: rows are copied in id order, each recording (blob, then row, chunk references and
//! idempotency keys) and each assessment (row, job, result, series) in one transaction of the target, and
//! rows the target already holds are skipped, so an interrupted copy is simply run again. Verified: every
//! copied blob is read back from the target and checked chunk by chunk against the source's CRC-32Cs, and
//! the row counts of both sides are compared at the end. Jobs that were running are copied as queued: a
//! lease from another installation means nothing here.

use super::postgres::PgDb;
use super::recordings::RecordingMeta;
use super::sqlite::SqliteDb;
use super::{Store, StoreError};
use crate::ids::{AssessmentId, KeyId, RecordingId};
use crate::timestamp::Timestamp;
use async_trait::async_trait;
use spinedose_core::SampleRate;

/// An API key row, hash included (the keys keep working after the copy).
#[derive(Clone, Debug, sqlx::FromRow)]
pub struct KeyExport {
    pub id: KeyId,
    pub tenant: String,
    pub key_sha256: String,
    pub prefix: String,
    pub created_at: Timestamp,
    pub revoked_at: Option<Timestamp>,
}

/// An operator row, as stored.
#[derive(Clone, Debug, sqlx::FromRow)]
pub struct OperatorExport {
    pub id: crate::ids::OperatorId,
    pub tenant: String,
    pub external_id: String,
    pub display_name: Option<String>,
    pub sex: Option<String>,
    pub birth_year: Option<i64>,
    pub exposure_start_year: Option<i64>,
    pub body_mass_kg: Option<f64>,
    pub retirement_age: i64,
    pub days_per_year: i64,
    pub created_at: Timestamp,
}

/// An assessment with its job, result and series, as stored.
#[derive(Clone, Debug, sqlx::FromRow)]
pub struct AssessmentExport {
    pub id: AssessmentId,
    pub tenant: String,
    pub recording_id: RecordingId,
    pub created_at: Timestamp,
    pub request: String,
    pub kind: String,
    pub baseline_assessment_id: Option<AssessmentId>,
    pub status: String,
    pub progress: f64,
    pub attempts: i64,
    pub started_at: Option<Timestamp>,
    pub finished_at: Option<Timestamp>,
    pub error: Option<String>,
    pub report: Option<String>,
    pub computed_by: Option<String>,
    pub computed_at: Option<Timestamp>,
    #[sqlx(skip)]
    pub series: Vec<(String, String)>,
}

/// Rows of each table, for the final comparison.
pub const COUNTED_TABLES: [&str; 12] = [
    "api_keys",
    "operators",
    "recordings",
    "recording_chunks",
    "idempotency_keys",
    "assessments",
    "jobs",
    "assessment_results",
    "assessment_series",
    "audit_events",
    "webhooks",
    "tenant_limits",
];

/// Reading and writing whole rows for the copy.
#[async_trait]
pub trait CopyRows {
    async fn export_keys(&self) -> Result<Vec<KeyExport>, StoreError>;
    /// Inserts the key unless its id is there; true when inserted.
    async fn import_key(&self, key: &KeyExport) -> Result<bool, StoreError>;
    async fn export_operators(&self) -> Result<Vec<OperatorExport>, StoreError>;
    /// Inserts the operator unless its id is there; true when inserted.
    async fn import_operator(&self, o: &OperatorExport) -> Result<bool, StoreError>;
    /// Recording ids after `after`, in id order, at most `limit`.
    async fn recording_ids_after(
        &self,
        after: Option<&RecordingId>,
        limit: i64,
    ) -> Result<Vec<RecordingId>, StoreError>;
    async fn has_recording(&self, id: &RecordingId) -> Result<bool, StoreError>;
    /// The tenant and idempotency keys `(key, request_sha256)` of a recording.
    async fn recording_owner(
        &self,
        id: &RecordingId,
    ) -> Result<(String, Vec<(String, String)>), StoreError>;
    /// Inserts a recording's row, chunk references and idempotency keys in one transaction.
    async fn import_recording(
        &self,
        tenant: &str,
        meta: &RecordingMeta,
        chunks: &[super::blobs::ChunkRef],
        idempotency: &[(String, String)],
    ) -> Result<(), StoreError>;
    /// Assessments after `after`, in id order, at most `limit`, with their series.
    async fn assessments_after(
        &self,
        after: Option<&AssessmentId>,
        limit: i64,
    ) -> Result<Vec<AssessmentExport>, StoreError>;
    /// Inserts the assessment, its job, result and series in one transaction unless its id is there;
    /// true when inserted.
    async fn import_assessment(&self, a: &AssessmentExport) -> Result<bool, StoreError>;
    async fn count_rows(&self, table: &'static str) -> Result<i64, StoreError>;
}

macro_rules! copy_rows {
    ($backend:ty) => {
        #[async_trait]
        impl CopyRows for $backend {
            async fn export_keys(&self) -> Result<Vec<KeyExport>, StoreError> {
                Ok(sqlx::query_as(
                    "SELECT id, tenant, key_sha256, prefix, created_at, revoked_at FROM api_keys ORDER BY id",
                )
                .fetch_all(&self.pool)
                .await?)
            }

            async fn import_key(&self, k: &KeyExport) -> Result<bool, StoreError> {
                let done = sqlx::query(
                    "INSERT INTO api_keys (id, tenant, key_sha256, prefix, created_at, revoked_at) \
                     VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT (id) DO NOTHING",
                )
                .bind(&k.id)
                .bind(&k.tenant)
                .bind(&k.key_sha256)
                .bind(&k.prefix)
                .bind(k.created_at)
                .bind(k.revoked_at)
                .execute(&self.pool)
                .await?;
                Ok(done.rows_affected() == 1)
            }

            async fn export_operators(&self) -> Result<Vec<OperatorExport>, StoreError> {
                Ok(sqlx::query_as(
                    "SELECT id, tenant, external_id, display_name, sex, birth_year, exposure_start_year, \
                     body_mass_kg, retirement_age, days_per_year, created_at FROM operators ORDER BY id",
                )
                .fetch_all(&self.pool)
                .await?)
            }

            async fn import_operator(&self, o: &OperatorExport) -> Result<bool, StoreError> {
                let done = sqlx::query(
                    "INSERT INTO operators (id, tenant, external_id, display_name, sex, birth_year, \
                     exposure_start_year, body_mass_kg, retirement_age, days_per_year, created_at) \
                     VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11) ON CONFLICT (id) DO NOTHING",
                )
                .bind(&o.id)
                .bind(&o.tenant)
                .bind(&o.external_id)
                .bind(&o.display_name)
                .bind(&o.sex)
                .bind(o.birth_year)
                .bind(o.exposure_start_year)
                .bind(o.body_mass_kg)
                .bind(o.retirement_age)
                .bind(o.days_per_year)
                .bind(o.created_at)
                .execute(&self.pool)
                .await?;
                Ok(done.rows_affected() == 1)
            }

            async fn recording_ids_after(
                &self,
                after: Option<&RecordingId>,
                limit: i64,
            ) -> Result<Vec<RecordingId>, StoreError> {
                Ok(sqlx::query_scalar(
                    "SELECT id FROM recordings WHERE ($1 IS NULL OR id > $1) ORDER BY id LIMIT $2",
                )
                .bind(after)
                .bind(limit)
                .fetch_all(&self.pool)
                .await?)
            }

            async fn has_recording(&self, id: &RecordingId) -> Result<bool, StoreError> {
                let n: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM recordings WHERE id = $1")
                    .bind(id)
                    .fetch_one(&self.pool)
                    .await?;
                Ok(n > 0)
            }

            async fn recording_owner(
                &self,
                id: &RecordingId,
            ) -> Result<(String, Vec<(String, String)>), StoreError> {
                let tenant: String = sqlx::query_scalar("SELECT tenant FROM recordings WHERE id = $1")
                    .bind(id)
                    .fetch_one(&self.pool)
                    .await?;
                let keys = sqlx::query_as(
                    "SELECT key, request_sha256 FROM idempotency_keys WHERE recording_id = $1 ORDER BY key",
                )
                .bind(id)
                .fetch_all(&self.pool)
                .await?;
                Ok((tenant, keys))
            }

            async fn import_recording(
                &self,
                tenant: &str,
                meta: &RecordingMeta,
                chunks: &[super::blobs::ChunkRef],
                idempotency: &[(String, String)],
            ) -> Result<(), StoreError> {
                let mut tx = self.begin_write().await?;
                Self::insert_recording_tx(&mut tx, tenant, meta, chunks).await?;
                for (key, sha) in idempotency {
                    sqlx::query(
                        "INSERT INTO idempotency_keys (tenant, key, request_sha256, recording_id) VALUES ($1, $2, $3, $4)",
                    )
                    .bind(tenant)
                    .bind(key)
                    .bind(sha)
                    .bind(&meta.id)
                    .execute(&mut *tx)
                    .await?;
                }
                tx.commit().await?;
                Ok(())
            }

            async fn assessments_after(
                &self,
                after: Option<&AssessmentId>,
                limit: i64,
            ) -> Result<Vec<AssessmentExport>, StoreError> {
                let mut rows: Vec<AssessmentExport> = sqlx::query_as(
                    "SELECT a.id, a.tenant, a.recording_id, a.created_at, a.request, a.kind, \
                     a.baseline_assessment_id, j.status, j.progress, \
                     j.attempts, j.started_at, j.finished_at, j.error, r.report, r.computed_by, r.computed_at \
                     FROM assessments a JOIN jobs j ON j.assessment_id = a.id \
                     LEFT JOIN assessment_results r ON r.assessment_id = a.id \
                     WHERE ($1 IS NULL OR a.id > $1) ORDER BY a.id LIMIT $2",
                )
                .bind(after)
                .bind(limit)
                .fetch_all(&self.pool)
                .await?;
                for a in &mut rows {
                    a.series = sqlx::query_as(
                        "SELECT signal, data FROM assessment_series WHERE assessment_id = $1 ORDER BY signal",
                    )
                    .bind(&a.id)
                    .fetch_all(&self.pool)
                    .await?;
                }
                Ok(rows)
            }

            async fn import_assessment(&self, a: &AssessmentExport) -> Result<bool, StoreError> {
                let mut tx = self.begin_write().await?;
                let done = sqlx::query(
                    "INSERT INTO assessments (id, tenant, recording_id, created_at, request, kind, \
                     baseline_assessment_id) VALUES ($1, $2, $3, $4, $5, $6, $7) ON CONFLICT (id) DO NOTHING",
                )
                .bind(&a.id)
                .bind(&a.tenant)
                .bind(&a.recording_id)
                .bind(a.created_at)
                .bind(&a.request)
                .bind(&a.kind)
                .bind(&a.baseline_assessment_id)
                .execute(&mut *tx)
                .await?;
                if done.rows_affected() == 0 {
                    return Ok(false);
                }
                let running = a.status == "running";
                sqlx::query(
                    "INSERT INTO jobs (assessment_id, status, progress, attempts, started_at, finished_at, error) \
                     VALUES ($1, $2, $3, $4, $5, $6, $7)",
                )
                .bind(&a.id)
                .bind(if running { "queued" } else { a.status.as_str() })
                .bind(if running { 0.0 } else { a.progress })
                .bind(a.attempts)
                .bind(a.started_at)
                .bind(a.finished_at)
                .bind(&a.error)
                .execute(&mut *tx)
                .await?;
                if let (Some(report), Some(by), Some(at)) = (&a.report, &a.computed_by, a.computed_at) {
                    sqlx::query(
                        "INSERT INTO assessment_results (assessment_id, report, computed_by, computed_at) \
                         VALUES ($1, $2, $3, $4)",
                    )
                    .bind(&a.id)
                    .bind(report)
                    .bind(by)
                    .bind(at)
                    .execute(&mut *tx)
                    .await?;
                }
                for (signal, data) in &a.series {
                    sqlx::query(
                        "INSERT INTO assessment_series (assessment_id, signal, data) VALUES ($1, $2, $3)",
                    )
                    .bind(&a.id)
                    .bind(signal)
                    .bind(data)
                    .execute(&mut *tx)
                    .await?;
                }
                tx.commit().await?;
                Ok(true)
            }

            async fn count_rows(&self, table: &'static str) -> Result<i64, StoreError> {
                // `table` is one of COUNTED_TABLES, never input.
                Ok(sqlx::query_scalar(sqlx::AssertSqlSafe(format!("SELECT COUNT(*) FROM {table}")))
                    .fetch_one(&self.pool)
                    .await?)
            }
        }
    };
}

copy_rows!(SqliteDb);
copy_rows!(PgDb);

/// What a copy did, and the row counts of both sides afterwards.
#[derive(Debug, Default)]
pub struct CopyReport {
    pub keys_copied: u64,
    pub operators_copied: u64,
    pub recordings_copied: u64,
    pub recordings_skipped: u64,
    pub samples_copied: u64,
    pub assessments_copied: u64,
    pub assessments_skipped: u64,
    pub audit_events_copied: u64,
    /// Webhook subscriptions and tenant limits.
    pub settings_copied: u64,
    /// `(table, source rows, target rows)`.
    pub counts: Vec<(&'static str, i64, i64)>,
}

impl CopyReport {
    /// Tables whose target holds fewer rows than the source (a fresh target must hold exactly as many).
    pub fn short_tables(&self) -> Vec<&'static str> {
        self.counts
            .iter()
            .filter(|(_, s, t)| t < s)
            .map(|(name, _, _)| *name)
            .collect()
    }
}

const PAGE: i64 = 200;

/// Copies everything `from` holds that `to` does not; `progress` hears about each recording.
pub async fn copy_store(
    from: &Store,
    to: &Store,
    mut progress: impl FnMut(&str),
) -> Result<CopyReport, StoreError> {
    let open = from.open_recordings().await?;
    if open > 0 {
        // Their segments live apart from the samples the copy moves; closing them first loses nothing.
        return Err(StoreError::NotNow(format!(
            "{open} recording(s) are open (appendable): close them (POST /api/v1/recordings/{{id}}/close) \
             or wait for the idle close, then copy"
        )));
    }
    let mut report = CopyReport::default();
    for key in from.export_keys().await? {
        if to.import_key(&key).await? {
            report.keys_copied += 1;
        }
    }
    for operator in from.export_operators().await? {
        if to.import_operator(&operator).await? {
            report.operators_copied += 1;
        }
    }
    let mut after: Option<RecordingId> = None;
    loop {
        let ids = from.recording_ids_after(after.as_ref(), PAGE).await?;
        let Some(last) = ids.last().cloned() else {
            break;
        };
        for id in &ids {
            if to.has_recording(id).await? {
                report.recordings_skipped += 1;
                continue;
            }
            let (meta, chunks) = from.recording_with_chunks(id).await?;
            let (tenant, idempotency) = from.recording_owner(id).await?;
            from.blobs().copy_recording_to(id, to.blobs()).await?;
            // Read back through the target: every chunk against the source's checksum.
            let rate = SampleRate::new(meta.sample_rate_hz)
                .map_err(|e| StoreError::Corrupt(format!("recording {id}: {e}")))?;
            let copied = to
                .blobs()
                .load_recording_with(id, rate, &chunks, &meta.extra_channels()?)
                .await?;
            if copied.len() as u64 != meta.samples {
                return Err(StoreError::Corrupt(format!(
                    "recording {id}: {} of {} samples arrived",
                    copied.len(),
                    meta.samples
                )));
            }
            to.import_recording(&tenant, &meta, &chunks, &idempotency)
                .await?;
            report.recordings_copied += 1;
            report.samples_copied += meta.samples;
            progress(&format!("recording {id}: {} samples", meta.samples));
        }
        after = Some(last);
    }
    let mut after: Option<AssessmentId> = None;
    loop {
        let rows = from.assessments_after(after.as_ref(), PAGE).await?;
        let Some(last) = rows.last().map(|a| a.id.clone()) else {
            break;
        };
        for a in &rows {
            if to.import_assessment(a).await? {
                report.assessments_copied += 1;
            } else {
                report.assessments_skipped += 1;
            }
        }
        after = Some(last);
    }
    for w in from.export_webhooks().await? {
        if to.import_webhook(&w).await? {
            report.settings_copied += 1;
        }
    }
    for l in from.export_tenant_limits().await? {
        if to.import_tenant_limits(&l).await? {
            report.settings_copied += 1;
        }
    }
    let mut after: Option<crate::ids::AuditId> = None;
    loop {
        let events = from.export_audit(after.as_ref(), PAGE).await?;
        let Some(last) = events.last().map(|(_, e)| e.id.clone()) else {
            break;
        };
        for (tenant, event) in &events {
            if to.import_audit(tenant, event).await? {
                report.audit_events_copied += 1;
            }
        }
        after = Some(last);
    }
    for table in COUNTED_TABLES {
        report.counts.push((
            table,
            from.count_rows(table).await?,
            to.count_rows(table).await?,
        ));
    }
    Ok(report)
}
