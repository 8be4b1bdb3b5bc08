use super::{Store, StoreError, now_rfc3339};
use crate::ids::RecordingId;
use futures_util::TryStreamExt;
use spinedose_core::ingest::SourceInfo;
use spinedose_core::{Axis, Recording, SampleRate, Warning, Xyz};

/// Samples per chunk row: 64 Ki triaxial f32 samples = 768 KiB.
pub const CHUNK_SAMPLES: usize = 64 * 1024;

/// Labels a client attaches to a recording.
#[derive(
    Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize, utoipa::ToSchema,
)]
pub struct Labels {
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    /// When the recording was measured (RFC 3339 or free text, as the client sent it).
    pub measured_at: Option<String>,
}

/// What the store knows of a recording besides its samples (typed; the HTTP layer builds its view).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordingMeta {
    pub id: RecordingId,
    pub created_at: String,
    pub labels: Labels,
    pub file_name: Option<String>,
    pub sample_rate_hz: f64,
    pub samples: u64,
    pub duration_s: f64,
    /// Each axis' mean as decoded (≈ +9.81 on z for a DC-coupled sensor).
    pub mean_ms2: Xyz<f64>,
    /// What the decoder learnt (format, units, columns, time column) and its warnings.
    pub source: SourceInfo,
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
            created_at: now_rfc3339(),
            labels,
            file_name,
            sample_rate_hz: recording.rate().hz(),
            samples: recording.len() as u64,
            duration_s: recording.duration_s(),
            mean_ms2: Xyz::new(mean(Axis::X), mean(Axis::Y), mean(Axis::Z)),
            source,
        }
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
    created_at: String,
    operator_id: Option<String>,
    vehicle_id: Option<String>,
    measured_at: Option<String>,
    file_name: Option<String>,
    sample_rate_hz: f64,
    samples: i64,
    duration_s: f64,
    mean_x_ms2: f64,
    mean_y_ms2: f64,
    mean_z_ms2: f64,
    source: String,
}

const META_COLUMNS: &str = "id, created_at, operator_id, vehicle_id, measured_at, file_name, sample_rate_hz, \
     samples, duration_s, mean_x_ms2, mean_y_ms2, mean_z_ms2, source";

impl TryFrom<MetaRow> for RecordingMeta {
    type Error = StoreError;
    fn try_from(r: MetaRow) -> Result<Self, StoreError> {
        let source: SourceInfo = serde_json::from_str(&r.source)
            .map_err(|e| StoreError::Corrupt(format!("recording {}: source: {e}", r.id)))?;
        let samples = u64::try_from(r.samples).map_err(|_| {
            StoreError::Corrupt(format!("recording {}: samples {}", r.id, r.samples))
        })?;
        Ok(Self {
            id: r.id,
            created_at: r.created_at,
            labels: Labels {
                operator_id: r.operator_id,
                vehicle_id: r.vehicle_id,
                measured_at: r.measured_at,
            },
            file_name: r.file_name,
            sample_rate_hz: r.sample_rate_hz,
            samples,
            duration_s: r.duration_s,
            mean_ms2: Xyz::new(r.mean_x_ms2, r.mean_y_ms2, r.mean_z_ms2),
            source,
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
    pub before: Option<String>,
    pub limit: u32,
}

/// Why a recording was not deleted.
#[derive(Debug, PartialEq, Eq)]
pub enum Deleted {
    Yes,
    NotFound,
    /// `n` assessments refer to it.
    InUse(i64),
}

fn interleave(recording: &Recording, start: usize, end: usize) -> Vec<u8> {
    let axes = recording.axes();
    let mut blob = Vec::with_capacity((end - start) * 12);
    for k in start..end {
        for v in [axes.x[k], axes.y[k], axes.z[k]] {
            blob.extend_from_slice(&v.to_le_bytes());
        }
    }
    blob
}

impl Store {
    /// Inserts the row, its chunks and the idempotency key in one `BEGIN IMMEDIATE` transaction.
    pub async fn insert_recording(
        &self,
        tenant: &str,
        meta: &RecordingMeta,
        recording: &Recording,
        idempotency: Option<&Idempotency>,
    ) -> Result<Inserted, StoreError> {
        let mut tx = self.begin_immediate().await?;
        if let Some(idem) = idempotency {
            let seen: Option<(String, RecordingId)> = sqlx::query_as(
                "SELECT request_sha256, recording_id FROM idempotency_keys WHERE tenant = $1 AND key = $2",
            )
            .bind(tenant)
            .bind(&idem.key)
            .fetch_optional(&mut *tx)
            .await?;
            if let Some((seen_sha, recording_id)) = seen {
                drop(tx);
                if seen_sha != idem.request_sha256 {
                    return Ok(Inserted::KeyReused);
                }
                let first = self
                    .recording(tenant, &recording_id)
                    .await?
                    .ok_or_else(|| {
                        StoreError::Corrupt(format!(
                            "idempotency key for missing recording {recording_id}"
                        ))
                    })?;
                return Ok(Inserted::Repeat(Box::new(first)));
            }
        }
        let source = serde_json::to_string(&meta.source)
            .map_err(|e| StoreError::Corrupt(format!("source not serialisable: {e}")))?;
        let n = recording.len();
        sqlx::query(
            "INSERT INTO recordings (id, tenant, created_at, operator_id, vehicle_id, measured_at, file_name, \
             sample_rate_hz, samples, chunk_samples, duration_s, mean_x_ms2, mean_y_ms2, mean_z_ms2, source) \
             VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15)",
        )
        .bind(&meta.id)
        .bind(tenant)
        .bind(&meta.created_at)
        .bind(&meta.labels.operator_id)
        .bind(&meta.labels.vehicle_id)
        .bind(&meta.labels.measured_at)
        .bind(&meta.file_name)
        .bind(meta.sample_rate_hz)
        .bind(n as i64)
        .bind(CHUNK_SAMPLES as i64)
        .bind(meta.duration_s)
        .bind(meta.mean_ms2.x)
        .bind(meta.mean_ms2.y)
        .bind(meta.mean_ms2.z)
        .bind(source)
        .execute(&mut *tx)
        .await?;
        for (idx, start) in (0..n).step_by(CHUNK_SAMPLES).enumerate() {
            let blob = interleave(recording, start, (start + CHUNK_SAMPLES).min(n));
            sqlx::query(
                "INSERT INTO recording_chunks (recording_id, idx, data) VALUES ($1, $2, $3)",
            )
            .bind(&meta.id)
            .bind(idx as i64)
            .bind(blob)
            .execute(&mut *tx)
            .await?;
        }
        if let Some(idem) = idempotency {
            sqlx::query(
                "INSERT INTO idempotency_keys (tenant, key, request_sha256, recording_id) VALUES ($1, $2, $3, $4)",
            )
            .bind(tenant)
            .bind(&idem.key)
            .bind(&idem.request_sha256)
            .bind(&meta.id)
            .execute(&mut *tx)
            .await?;
        }
        tx.commit().await?;
        Ok(Inserted::New)
    }

    /// A tenant's recording.
    pub async fn recording(
        &self,
        tenant: &str,
        id: &RecordingId,
    ) -> Result<Option<RecordingMeta>, StoreError> {
        let row: Option<MetaRow> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
            "SELECT {META_COLUMNS} FROM recordings WHERE tenant = $1 AND id = $2"
        )))
        .bind(tenant)
        .bind(id)
        .fetch_optional(self.pool())
        .await?;
        row.map(RecordingMeta::try_from).transpose()
    }

    /// One page of a tenant's recordings, newest first, plus whether more follow.
    pub async fn list_recordings(
        &self,
        tenant: &str,
        filter: &RecordingFilter,
    ) -> Result<(Vec<RecordingMeta>, bool), StoreError> {
        let limit = filter.limit.clamp(1, 500);
        let rows: Vec<MetaRow> = sqlx::query_as(sqlx::AssertSqlSafe(format!(
            "SELECT {META_COLUMNS} FROM recordings WHERE tenant = $1 \
             AND ($2 IS NULL OR operator_id = $2) AND ($3 IS NULL OR vehicle_id = $3) AND ($4 IS NULL OR id < $4) \
             ORDER BY id DESC LIMIT $5"
        )))
        .bind(tenant)
        .bind(&filter.operator_id)
        .bind(&filter.vehicle_id)
        .bind(&filter.before)
        .bind(i64::from(limit) + 1)
        .fetch_all(self.pool())
        .await?;
        let more = rows.len() > limit as usize;
        let items = rows
            .into_iter()
            .take(limit as usize)
            .map(RecordingMeta::try_from)
            .collect::<Result<_, _>>()?;
        Ok((items, more))
    }

    /// Deletes a recording and its chunks, unless assessments refer to it.
    pub async fn delete_recording(
        &self,
        tenant: &str,
        id: &RecordingId,
    ) -> Result<Deleted, StoreError> {
        let mut tx = self.begin_immediate().await?;
        let n: i64 = sqlx::query_scalar(
            "SELECT COUNT(*) FROM assessments WHERE tenant = $1 AND recording_id = $2",
        )
        .bind(tenant)
        .bind(id)
        .fetch_one(&mut *tx)
        .await?;
        if n > 0 {
            return Ok(Deleted::InUse(n));
        }
        let done = sqlx::query("DELETE FROM recordings WHERE tenant = $1 AND id = $2")
            .bind(tenant)
            .bind(id)
            .execute(&mut *tx)
            .await?;
        tx.commit().await?;
        Ok(if done.rows_affected() == 1 {
            Deleted::Yes
        } else {
            Deleted::NotFound
        })
    }

    /// Reassembles a stored recording with its metadata (any tenant: the job row already names it).
    pub async fn load_recording(
        &self,
        id: &RecordingId,
    ) -> Result<(Recording, RecordingMeta), StoreError> {
        let row: MetaRow = sqlx::query_as(sqlx::AssertSqlSafe(format!(
            "SELECT {META_COLUMNS} FROM recordings WHERE id = $1"
        )))
        .bind(id)
        .fetch_one(self.pool())
        .await?;
        let meta = RecordingMeta::try_from(row)?;
        let n = usize::try_from(meta.samples)
            .map_err(|_| StoreError::Corrupt(format!("samples {}", meta.samples)))?;
        let (mut x, mut y, mut z) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        // One chunk at a time: holding every blob and the arrays at once would double the peak memory.
        let mut chunks = sqlx::query_scalar::<_, Vec<u8>>(
            "SELECT data FROM recording_chunks WHERE recording_id = $1 ORDER BY idx",
        )
        .bind(id)
        .fetch(self.pool());
        while let Some(blob) = chunks.try_next().await? {
            for triple in blob.chunks_exact(12) {
                let f = |i: usize| {
                    f32::from_le_bytes([triple[i], triple[i + 1], triple[i + 2], triple[i + 3]])
                };
                x.push(f(0));
                y.push(f(4));
                z.push(f(8));
            }
        }
        if x.len() != n {
            return Err(StoreError::Corrupt(format!(
                "recording {id}: {} of {n} samples in chunks",
                x.len()
            )));
        }
        let rate =
            SampleRate::new(meta.sample_rate_hz).map_err(|e| StoreError::Corrupt(e.to_string()))?;
        let recording =
            Recording::new(rate, x, y, z).map_err(|e| StoreError::Corrupt(e.to_string()))?;
        Ok((recording, meta))
    }
}
