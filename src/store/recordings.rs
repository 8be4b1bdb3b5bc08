use super::blobs::ChunkRef;
use super::postgres::PgDb;
use super::sqlite::SqliteDb;
use super::{Store, StoreError, now};
use crate::ids::RecordingId;
use crate::timestamp::Timestamp;
use async_trait::async_trait;
use spinedose_core::ingest::SourceInfo;
use spinedose_core::{Axis, Channel, Recording, SampleRate, Site, Warning, Xyz};
use std::collections::HashSet;

/// Samples per chunk: 64 Ki triaxial f32 samples = 768 KiB, the unit a checksum covers.
pub const CHUNK_SAMPLES: usize = 64 * 1024;

/// Labels a client attaches to a recording.
#[derive(
    Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize, utoipa::ToSchema,
)]
pub struct Labels {
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    /// When the recording was measured (RFC 3339 or free text, as the client sent it, or the first
    /// sample's time when the file's time column is absolute and the client sent none).
    pub measured_at: Option<String>,
    /// Where `measured_at` came from: `request` (the upload or a PATCH) or `file`; null when undated.
    #[serde(default)]
    pub measured_at_source: Option<MeasuredAtSource>,
}

/// Where a recording's `measured_at` came from.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, utoipa::ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum MeasuredAtSource {
    /// The upload's label (or `PATCH /api/v1/recordings/{id}`).
    Request,
    /// The file's first absolute timestamp (ISO 8601 or epoch time column).
    File,
}

impl MeasuredAtSource {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Request => "request",
            Self::File => "file",
        }
    }

    fn parse(s: &str) -> Option<Self> {
        match s {
            "request" => Some(Self::Request),
            "file" => Some(Self::File),
            _ => None,
        }
    }
}

impl Labels {
    /// The labels a client sent (`measured_at` from the request when it names one).
    pub fn new(
        operator_id: Option<String>,
        vehicle_id: Option<String>,
        measured_at: Option<String>,
    ) -> Self {
        Self {
            measured_at_source: measured_at.as_ref().map(|_| MeasuredAtSource::Request),
            operator_id,
            vehicle_id,
            measured_at,
        }
    }

    /// These labels, dated by the file's first absolute timestamp when the client named no time.
    pub fn dated_by(mut self, source: &SourceInfo) -> Self {
        if self.measured_at.is_none()
            && let Some(start) = &source.start_time
        {
            self.measured_at = Some(start.clone());
            self.measured_at_source = Some(MeasuredAtSource::File);
        }
        self
    }
}

/// What the store knows of a recording besides its samples (typed; the HTTP layer builds its view).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordingMeta {
    pub id: RecordingId,
    pub created_at: Timestamp,
    pub labels: Labels,
    pub file_name: Option<String>,
    pub sample_rate_hz: f64,
    pub samples: u64,
    pub duration_s: f64,
    /// Each axis' mean as decoded (≈ +9.81 on z for a DC-coupled sensor).
    pub mean_ms2: Xyz<f64>,
    /// What the decoder learnt (format, units, columns, time column) and its warnings.
    pub source: SourceInfo,
    /// SHA-256 (hex) of the uploaded file's bytes; none for recordings stored before it was kept.
    pub content_sha256: Option<String>,
    /// Open while an appendable recording takes segments; complete for every uploaded file.
    pub status: RecordingStatus,
    /// Segments stored (appendable recordings; 0 for a file uploaded in one piece).
    pub segments: u64,
    /// Why the joined segments did not decode when an idle recording was closed (status `failed`).
    pub close_error: Option<String>,
}

/// Where a recording is in its life: only a complete one can be assessed.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, utoipa::ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum RecordingStatus {
    /// An appendable recording taking segments (`PUT …/segments/{seq}`), not yet assessable.
    Open,
    /// Stored whole: uploaded in one piece, or closed.
    Complete,
    /// Closed for idleness, but its joined segments do not decode (`close_error` says why).
    Failed,
}

impl RecordingStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Open => "open",
            Self::Complete => "complete",
            Self::Failed => "failed",
        }
    }

    fn parse(s: &str) -> Option<Self> {
        match s {
            "open" => Some(Self::Open),
            "complete" => Some(Self::Complete),
            "failed" => Some(Self::Failed),
            _ => None,
        }
    }
}

impl RecordingMeta {
    /// The metadata of a freshly decoded recording.
    pub fn new(
        labels: Labels,
        file_name: Option<String>,
        recording: &Recording,
        source: SourceInfo,
    ) -> Self {
        let mean = |axis| {
            let s: &[f32] = recording.axis(axis);
            s.iter().map(|&v| f64::from(v)).sum::<f64>() / s.len().max(1) as f64
        };
        Self {
            id: RecordingId::new(),
            created_at: now(),
            labels: labels.dated_by(&source),
            file_name,
            sample_rate_hz: recording.rate().hz(),
            samples: recording.len() as u64,
            duration_s: recording.duration_s(),
            mean_ms2: Xyz::new(mean(Axis::X), mean(Axis::Y), mean(Axis::Z)),
            source,
            content_sha256: None,
            status: RecordingStatus::Complete,
            segments: 0,
            close_error: None,
        }
    }

    /// The same metadata, naming the SHA-256 (hex) of the file it was decoded from.
    pub fn with_content_sha256(mut self, sha256_hex: String) -> Self {
        self.content_sha256 = Some(sha256_hex);
        self
    }

    /// The floor and head channels stored with the seat's samples, in their stored order.
    pub fn extra_channels(&self) -> Result<Vec<Channel>, StoreError> {
        self.source
            .extra_channels
            .iter()
            .map(|name| {
                Channel::parse(name)
                    .filter(|c| c.site != Site::Seat)
                    .ok_or_else(|| {
                        StoreError::Corrupt(format!("recording {}: channel {name:?}", self.id))
                    })
            })
            .collect()
    }

    /// The decoder's warnings, which every assessment of the recording repeats.
    pub fn warnings(&self) -> &[Warning] {
        &self.source.warnings
    }
}

/// The columns of `recordings` as stored.
#[derive(sqlx::FromRow)]
struct MetaRow {
    id: RecordingId,
    created_at: Timestamp,
    operator_id: Option<String>,
    vehicle_id: Option<String>,
    measured_at: Option<String>,
    measured_at_source: Option<String>,
    file_name: Option<String>,
    sample_rate_hz: f64,
    samples: i64,
    duration_s: f64,
    mean_x_ms2: f64,
    mean_y_ms2: f64,
    mean_z_ms2: f64,
    source: String,
    content_sha256: Option<String>,
    status: String,
    segments: i64,
    close_error: Option<String>,
}

pub(super) const META_COLUMNS: &str = "id, created_at, operator_id, vehicle_id, measured_at, measured_at_source, \
     file_name, sample_rate_hz, \
     samples, duration_s, mean_x_ms2, mean_y_ms2, mean_z_ms2, source, content_sha256, status, \
     (SELECT COUNT(*) FROM recording_segments s WHERE s.recording_id = recordings.id) AS segments, close_error";

impl TryFrom<MetaRow> for RecordingMeta {
    type Error = StoreError;
    fn try_from(r: MetaRow) -> Result<Self, StoreError> {
        let source: SourceInfo = serde_json::from_str(&r.source)
            .map_err(|e| StoreError::Corrupt(format!("recording {}: source: {e}", r.id)))?;
        let samples = u64::try_from(r.samples).map_err(|_| {
            StoreError::Corrupt(format!("recording {}: samples {}", r.id, r.samples))
        })?;
        let status = RecordingStatus::parse(&r.status).ok_or_else(|| {
            StoreError::Corrupt(format!("recording {}: status {:?}", r.id, r.status))
        })?;
        let measured_at_source = r
            .measured_at_source
            .as_deref()
            .map(|s| {
                MeasuredAtSource::parse(s).ok_or_else(|| {
                    StoreError::Corrupt(format!("recording {}: measured_at_source {s:?}", r.id))
                })
            })
            .transpose()?;
        Ok(Self {
            id: r.id,
            created_at: r.created_at,
            labels: Labels {
                operator_id: r.operator_id,
                vehicle_id: r.vehicle_id,
                measured_at: r.measured_at,
                measured_at_source,
            },
            file_name: r.file_name,
            sample_rate_hz: r.sample_rate_hz,
            samples,
            duration_s: r.duration_s,
            mean_ms2: Xyz::new(r.mean_x_ms2, r.mean_y_ms2, r.mean_z_ms2),
            source,
            content_sha256: r.content_sha256,
            status,
            segments: u64::try_from(r.segments).unwrap_or(0),
            close_error: r.close_error,
        })
    }
}

/// An upload's key and the SHA-256 of its request: a retry with both equal returns the first recording.
#[derive(Clone, Debug)]
pub struct Idempotency {
    pub key: String,
    pub request_sha256: String,
}

/// The outcome of an insert under an idempotency key.
#[derive(Debug)]
pub enum Inserted {
    New,
    /// The key was used before for the same request: that recording.
    Repeat(Box<RecordingMeta>),
    /// The key was used before for a different request.
    KeyReused,
}

/// Filters and cursor of a recording list.
#[derive(Clone, Debug, Default)]
pub struct RecordingFilter {
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    /// Only ids before this one (the previous page's `next_cursor`).
    pub before: Option<RecordingId>,
    pub limit: u32,
}

/// Why a recording was not deleted.
#[derive(Debug, PartialEq, Eq)]
pub enum Deleted {
    Yes,
    NotFound,
    /// `n` assessments refer to it and no cascade was asked.
    InUse(i64),
    /// `n` of its assessments are queued or running: a cascade waits until they finish.
    Busy(i64),
}

/// Deletes one recording (`$1`) and everything derived from it, in the caller's transaction: its
/// assessments with their jobs, results and series, its idempotency keys and chunk references.
pub(super) const RECORDING_CASCADE: [&str; 9] = [
    "DELETE FROM assessment_idempotency_keys WHERE assessment_id IN \
     (SELECT id FROM assessments WHERE recording_id = $1)",
    "DELETE FROM assessment_series WHERE assessment_id IN \
     (SELECT id FROM assessments WHERE recording_id = $1)",
    "DELETE FROM assessment_results WHERE assessment_id IN \
     (SELECT id FROM assessments WHERE recording_id = $1)",
    "DELETE FROM jobs WHERE assessment_id IN (SELECT id FROM assessments WHERE recording_id = $1)",
    "DELETE FROM assessments WHERE recording_id = $1",
    "DELETE FROM idempotency_keys WHERE recording_id = $1",
    "DELETE FROM recording_chunks WHERE recording_id = $1",
    "DELETE FROM recording_segments WHERE recording_id = $1",
    "DELETE FROM recordings WHERE id = $1",
];

fn chunk_ref(
    id: &RecordingId,
    (idx, samples, crc): (i64, i64, i64),
) -> Result<ChunkRef, StoreError> {
    let field = |v: i64, what: &str| {
        u32::try_from(v)
            .map_err(|_| StoreError::Corrupt(format!("recording {id}: chunk {idx}: {what} {v}")))
    };
    Ok(ChunkRef {
        idx: field(idx, "index")?,
        samples: field(samples, "samples")?,
        crc32c: field(crc, "crc32c")?,
    })
}

/// The recording queries, one implementation for both backends.
#[async_trait]
pub trait RecordingRows {
    /// What an upload under this key is: a repeat of an earlier request, a reuse of the key for another
    /// request, or (None) the key's first use.
    async fn idempotent_recording(
        &self,
        tenant: &str,
        idem: &Idempotency,
    ) -> Result<Option<Inserted>, StoreError>;

    /// Inserts the row, its chunk references and the idempotency key in one transaction: the recording
    /// is visible from the commit on. A concurrent first use of the same key gives that request's outcome.
    async fn insert_recording_row(
        &self,
        tenant: &str,
        meta: &RecordingMeta,
        chunks: &[ChunkRef],
        idempotency: Option<&Idempotency>,
    ) -> Result<Inserted, StoreError>;

    /// A tenant's recording.
    async fn recording(
        &self,
        tenant: &str,
        id: &RecordingId,
    ) -> Result<Option<RecordingMeta>, StoreError>;

    /// One page of a tenant's recordings, newest first, plus whether more follow.
    async fn list_recordings(
        &self,
        tenant: &str,
        filter: &RecordingFilter,
    ) -> Result<(Vec<RecordingMeta>, bool), StoreError>;

    /// Dates a tenant's recording (`measured_at_source` becomes `request`); false when there is none.
    async fn set_measured_at(
        &self,
        tenant: &str,
        id: &RecordingId,
        measured_at: &str,
    ) -> Result<bool, StoreError>;

    /// Deletes a recording's row and chunk references, unless assessments refer to it.
    /// With `cascade`, its assessments go too (unless one is queued or running).
    async fn delete_recording_row(
        &self,
        tenant: &str,
        id: &RecordingId,
        cascade: bool,
    ) -> Result<Deleted, StoreError>;

    /// Any tenant's recording with its chunk references (a job row already names it).
    async fn recording_with_chunks(
        &self,
        id: &RecordingId,
    ) -> Result<(RecordingMeta, Vec<ChunkRef>), StoreError>;

    /// Those of `ids` whose row committed.
    async fn committed_recordings(
        &self,
        ids: &[RecordingId],
    ) -> Result<HashSet<RecordingId>, StoreError>;
}

macro_rules! recording_rows {
    ($backend:ty, $db:ty) => {
        impl $backend {
            /// The row and its chunk references, inside the caller's transaction (uploads, copies).
            pub(super) async fn insert_recording_tx(
                tx: &mut sqlx::Transaction<'static, $db>,
                tenant: &str,
                meta: &RecordingMeta,
                chunks: &[ChunkRef],
            ) -> Result<(), StoreError> {
                let source = serde_json::to_string(&meta.source)
                    .map_err(|e| StoreError::Corrupt(format!("source not serialisable: {e}")))?;
                let samples = i64::try_from(meta.samples)
                    .map_err(|_| StoreError::Corrupt(format!("samples {}", meta.samples)))?;
                sqlx::query(
                    "INSERT INTO recordings (id, tenant, created_at, operator_id, vehicle_id, measured_at, file_name, \
                     sample_rate_hz, samples, chunk_samples, duration_s, mean_x_ms2, mean_y_ms2, mean_z_ms2, source, \
                     content_sha256, status, measured_at_source) \
                     VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17, $18)",
                )
                .bind(&meta.id)
                .bind(tenant)
                .bind(meta.created_at)
                .bind(&meta.labels.operator_id)
                .bind(&meta.labels.vehicle_id)
                .bind(&meta.labels.measured_at)
                .bind(&meta.file_name)
                .bind(meta.sample_rate_hz)
                .bind(samples)
                .bind(CHUNK_SAMPLES as i64)
                .bind(meta.duration_s)
                .bind(meta.mean_ms2.x)
                .bind(meta.mean_ms2.y)
                .bind(meta.mean_ms2.z)
                .bind(source)
                .bind(&meta.content_sha256)
                .bind(meta.status.as_str())
                .bind(meta.labels.measured_at_source.map(MeasuredAtSource::as_str))
                .execute(&mut **tx)
                .await?;
                Self::insert_chunk_refs(tx, &meta.id, chunks).await
            }

            /// One row per chunk: its length and CRC-32C.
            pub(super) async fn insert_chunk_refs(
                tx: &mut sqlx::Transaction<'static, $db>,
                id: &RecordingId,
                chunks: &[ChunkRef],
            ) -> Result<(), StoreError> {
                for c in chunks {
                    sqlx::query(
                        "INSERT INTO recording_chunks (recording_id, idx, samples, crc32c) VALUES ($1, $2, $3, $4)",
                    )
                    .bind(id)
                    .bind(i64::from(c.idx))
                    .bind(i64::from(c.samples))
                    .bind(i64::from(c.crc32c))
                    .execute(&mut **tx)
                    .await?;
                }
                Ok(())
            }
        }

        #[async_trait]
        impl RecordingRows for $backend {
            async fn idempotent_recording(
                &self,
                tenant: &str,
                idem: &Idempotency,
            ) -> Result<Option<Inserted>, StoreError> {
                let seen: Option<(String, RecordingId)> = sqlx::query_as(
                    "SELECT request_sha256, recording_id FROM idempotency_keys WHERE tenant = $1 AND key = $2",
                )
                .bind(tenant)
                .bind(&idem.key)
                .fetch_optional(&self.pool)
                .await?;
                let Some((seen_sha, recording_id)) = seen else {
                    return Ok(None);
                };
                if seen_sha != idem.request_sha256 {
                    return Ok(Some(Inserted::KeyReused));
                }
                let first = self.recording(tenant, &recording_id).await?.ok_or_else(|| {
                    StoreError::Corrupt(format!("idempotency key for missing recording {recording_id}"))
                })?;
                Ok(Some(Inserted::Repeat(Box::new(first))))
            }

            async fn insert_recording_row(
                &self,
                tenant: &str,
                meta: &RecordingMeta,
                chunks: &[ChunkRef],
                idempotency: Option<&Idempotency>,
            ) -> Result<Inserted, StoreError> {
                let mut tx = self.begin_write().await?;
                Self::insert_recording_tx(&mut tx, tenant, meta, chunks).await?;
                if let Some(idem) = idempotency {
                    let inserted = sqlx::query(
                        "INSERT INTO idempotency_keys (tenant, key, request_sha256, recording_id) VALUES ($1, $2, $3, $4)",
                    )
                    .bind(tenant)
                    .bind(&idem.key)
                    .bind(&idem.request_sha256)
                    .bind(&meta.id)
                    .execute(&mut *tx)
                    .await;
                    match inserted {
                        Ok(_) => {}
                        Err(sqlx::Error::Database(e)) if e.is_unique_violation() => {
                            drop(tx);
                            return self.idempotent_recording(tenant, idem).await?.ok_or_else(|| {
                                StoreError::Corrupt(format!("idempotency key {} vanished", idem.key))
                            });
                        }
                        Err(e) => return Err(e.into()),
                    }
                }
                tx.commit().await?;
                Ok(Inserted::New)
            }

            async fn recording(
                &self,
                tenant: &str,
                id: &RecordingId,
            ) -> Result<Option<RecordingMeta>, StoreError> {
                let row: Option<MetaRow> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "SELECT {META_COLUMNS} FROM recordings WHERE tenant = $1 AND id = $2"
                )))
                .bind(tenant)
                .bind(id)
                .fetch_optional(&self.pool)
                .await?;
                row.map(RecordingMeta::try_from).transpose()
            }

            async fn list_recordings(
                &self,
                tenant: &str,
                filter: &RecordingFilter,
            ) -> Result<(Vec<RecordingMeta>, bool), StoreError> {
                let limit = filter.limit.clamp(1, 500);
                let rows: Vec<MetaRow> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "SELECT {META_COLUMNS} FROM recordings WHERE tenant = $1 \
                     AND ($2 IS NULL OR operator_id = $2) AND ($3 IS NULL OR vehicle_id = $3) \
                     AND ($4 IS NULL OR id < $4) ORDER BY id DESC LIMIT $5"
                )))
                .bind(tenant)
                .bind(&filter.operator_id)
                .bind(&filter.vehicle_id)
                .bind(&filter.before)
                .bind(i64::from(limit) + 1)
                .fetch_all(&self.pool)
                .await?;
                let more = rows.len() > limit as usize;
                let items = rows
                    .into_iter()
                    .take(limit as usize)
                    .map(RecordingMeta::try_from)
                    .collect::<Result<_, _>>()?;
                Ok((items, more))
            }

            async fn set_measured_at(
                &self,
                tenant: &str,
                id: &RecordingId,
                measured_at: &str,
            ) -> Result<bool, StoreError> {
                let mut tx = self.begin_write().await?;
                let done = sqlx::query(
                    "UPDATE recordings SET measured_at = $3, measured_at_source = 'request' \
                     WHERE tenant = $1 AND id = $2",
                )
                .bind(tenant)
                .bind(id)
                .bind(measured_at)
                .execute(&mut *tx)
                .await?;
                tx.commit().await?;
                Ok(done.rows_affected() > 0)
            }

            async fn delete_recording_row(
                &self,
                tenant: &str,
                id: &RecordingId,
                cascade: bool,
            ) -> Result<Deleted, StoreError> {
                let mut tx = self.begin_write().await?;
                let (n, busy): (i64, i64) = sqlx::query_as(
                    "SELECT COUNT(*), COALESCE(SUM(CASE WHEN j.status IN ('queued', 'running') \
                     THEN 1 ELSE 0 END), 0) FROM assessments a LEFT JOIN jobs j ON j.assessment_id = a.id \
                     WHERE a.tenant = $1 AND a.recording_id = $2",
                )
                .bind(tenant)
                .bind(id)
                .fetch_one(&mut *tx)
                .await?;
                if n > 0 && !cascade {
                    return Ok(Deleted::InUse(n));
                }
                if busy > 0 {
                    return Ok(Deleted::Busy(busy));
                }
                let exists: i64 = sqlx::query_scalar(
                    "SELECT COUNT(*) FROM recordings WHERE tenant = $1 AND id = $2",
                )
                .bind(tenant)
                .bind(id)
                .fetch_one(&mut *tx)
                .await?;
                if exists == 0 {
                    return Ok(Deleted::NotFound);
                }
                for sql in RECORDING_CASCADE {
                    sqlx::query(sql).bind(id).execute(&mut *tx).await?;
                }
                tx.commit().await?;
                Ok(Deleted::Yes)
            }

            async fn recording_with_chunks(
                &self,
                id: &RecordingId,
            ) -> Result<(RecordingMeta, Vec<ChunkRef>), StoreError> {
                let row: MetaRow = sqlx::query_as(sqlx::AssertSqlSafe(format!(
                    "SELECT {META_COLUMNS} FROM recordings WHERE id = $1"
                )))
                .bind(id)
                .fetch_one(&self.pool)
                .await?;
                let chunks: Vec<(i64, i64, i64)> = sqlx::query_as(
                    "SELECT idx, samples, crc32c FROM recording_chunks WHERE recording_id = $1 ORDER BY idx",
                )
                .bind(id)
                .fetch_all(&self.pool)
                .await?;
                let chunks = chunks
                    .into_iter()
                    .map(|c| chunk_ref(id, c))
                    .collect::<Result<_, _>>()?;
                Ok((RecordingMeta::try_from(row)?, chunks))
            }

            async fn committed_recordings(
                &self,
                ids: &[RecordingId],
            ) -> Result<HashSet<RecordingId>, StoreError> {
                let mut found = HashSet::new();
                for id in ids {
                    let n: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM recordings WHERE id = $1")
                        .bind(id)
                        .fetch_one(&self.pool)
                        .await?;
                    if n > 0 {
                        found.insert(id.clone());
                    }
                }
                Ok(found)
            }
        }
    };
}

recording_rows!(SqliteDb, sqlx::Sqlite);
recording_rows!(PgDb, sqlx::Postgres);

impl Store {
    /// Writes the samples to the blob store, then commits the row: a recording is visible only once both
    /// are there. A repeat under an idempotency key writes nothing; a blob whose row does not commit is
    /// deleted (or, if this process dies first, swept later).
    pub async fn insert_recording(
        &self,
        tenant: &str,
        meta: &RecordingMeta,
        recording: &Recording,
        idempotency: Option<&Idempotency>,
    ) -> Result<Inserted, StoreError> {
        if let Some(idem) = idempotency
            && let Some(earlier) = self.idempotent_recording(tenant, idem).await?
        {
            return Ok(earlier);
        }
        let chunks = self
            .blobs()
            .put_recording(&meta.id, recording, CHUNK_SAMPLES)
            .await?;
        let inserted = self
            .insert_recording_row(tenant, meta, &chunks, idempotency)
            .await;
        if !matches!(inserted, Ok(Inserted::New)) {
            self.delete_blob(&meta.id).await;
        }
        inserted
    }

    /// Reassembles a stored recording, every chunk checked against its CRC-32C.
    pub async fn load_recording(
        &self,
        id: &RecordingId,
    ) -> Result<(Recording, RecordingMeta), StoreError> {
        let (meta, chunks) = self.recording_with_chunks(id).await?;
        let rate =
            SampleRate::new(meta.sample_rate_hz).map_err(|e| StoreError::Corrupt(e.to_string()))?;
        let extras = meta.extra_channels()?;
        let recording = self
            .blobs()
            .load_recording_with(id, rate, &chunks, &extras)
            .await?;
        if recording.len() as u64 != meta.samples {
            return Err(StoreError::Corrupt(format!(
                "recording {id}: {} of {} samples in the blob store",
                recording.len(),
                meta.samples
            )));
        }
        Ok((recording, meta))
    }

    /// Deletes the row (with `cascade` its assessments too), then the samples (a blob left by a failed
    /// delete is swept later).
    pub async fn delete_recording(
        &self,
        tenant: &str,
        id: &RecordingId,
        cascade: bool,
    ) -> Result<Deleted, StoreError> {
        let deleted = self.delete_recording_row(tenant, id, cascade).await?;
        if deleted == Deleted::Yes {
            // Its assessments (with `cascade`) are gone: this node answers none of them from memory.
            self.forget_done_views();
            self.delete_blob(id).await;
        }
        Ok(deleted)
    }

    async fn delete_blob(&self, id: &RecordingId) {
        if let Err(e) = self.blobs().delete_recording(id).await {
            tracing::warn!(recording = %id, error = %e, "deleting samples failed; the sweeper retries");
        }
    }
}
