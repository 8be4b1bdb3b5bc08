use super::{Store, StoreError};
use spinedose_core::{Recording, SampleRate};

/// Samples per chunk row: 64 Ki triaxial f32 samples = 768 KiB.
pub const CHUNK_SAMPLES: usize = 64 * 1024;

/// Labels a client attaches to a recording.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize, utoipa::ToSchema)]
pub struct Labels {
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    /// When the recording was measured (RFC 3339 or free text, as the client sent it).
    pub measured_at: Option<String>,
}

/// A recording row to insert with its samples.
pub struct NewRecording<'a> {
    pub id: String,
    pub tenant: &'a str,
    pub created_at: String,
    pub labels: &'a Labels,
    pub file_name: Option<&'a str>,
    pub summary_json: String,
    pub recording: &'a Recording,
    /// `(Idempotency-Key, SHA-256 of the request)`.
    pub idempotency: Option<(&'a str, &'a str)>,
}

/// The outcome of an insert under an idempotency key.
#[derive(Debug)]
pub enum Inserted {
    New,
    /// The key was used before for the same request: its recording id.
    Repeat(String),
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
    pub async fn insert_recording(&self, new: NewRecording<'_>) -> Result<Inserted, StoreError> {
        let mut tx = self.begin_immediate().await?;
        if let Some((key, sha)) = new.idempotency {
            let seen: Option<(String, String)> = sqlx::query_as(
                "SELECT request_sha256, recording_id FROM idempotency_keys WHERE tenant = $1 AND key = $2",
            )
            .bind(new.tenant)
            .bind(key)
            .fetch_optional(&mut *tx)
            .await?;
            if let Some((seen_sha, recording_id)) = seen {
                return Ok(if seen_sha == sha {
                    Inserted::Repeat(recording_id)
                } else {
                    Inserted::KeyReused
                });
            }
        }
        let n = new.recording.len();
        sqlx::query(
            "INSERT INTO recordings (id, tenant, created_at, operator_id, vehicle_id, measured_at, file_name, \
             sample_rate_hz, samples, chunk_samples, summary) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11)",
        )
        .bind(&new.id)
        .bind(new.tenant)
        .bind(&new.created_at)
        .bind(&new.labels.operator_id)
        .bind(&new.labels.vehicle_id)
        .bind(&new.labels.measured_at)
        .bind(new.file_name)
        .bind(new.recording.rate().hz())
        .bind(n as i64)
        .bind(CHUNK_SAMPLES as i64)
        .bind(&new.summary_json)
        .execute(&mut *tx)
        .await?;
        for (idx, start) in (0..n).step_by(CHUNK_SAMPLES).enumerate() {
            let blob = interleave(new.recording, start, (start + CHUNK_SAMPLES).min(n));
            sqlx::query(
                "INSERT INTO recording_chunks (recording_id, idx, data) VALUES ($1, $2, $3)",
            )
            .bind(&new.id)
            .bind(idx as i64)
            .bind(blob)
            .execute(&mut *tx)
            .await?;
        }
        if let Some((key, sha)) = new.idempotency {
            sqlx::query(
                "INSERT INTO idempotency_keys (tenant, key, request_sha256, recording_id) VALUES ($1, $2, $3, $4)",
            )
            .bind(new.tenant)
            .bind(key)
            .bind(sha)
            .bind(&new.id)
            .execute(&mut *tx)
            .await?;
        }
        tx.commit().await?;
        Ok(Inserted::New)
    }

    /// The stored summary JSON of a tenant's recording.
    pub async fn recording_summary(
        &self,
        tenant: &str,
        id: &str,
    ) -> Result<Option<String>, StoreError> {
        Ok(
            sqlx::query_scalar("SELECT summary FROM recordings WHERE tenant = $1 AND id = $2")
                .bind(tenant)
                .bind(id)
                .fetch_optional(self.pool())
                .await?,
        )
    }

    /// One page of a tenant's recordings (summary JSON), newest first, plus whether more follow.
    pub async fn list_recordings(
        &self,
        tenant: &str,
        filter: &RecordingFilter,
    ) -> Result<(Vec<String>, bool), StoreError> {
        let limit = filter.limit.clamp(1, 500);
        let rows: Vec<String> = sqlx::query_scalar(
            "SELECT summary FROM recordings WHERE tenant = $1 \
             AND ($2 IS NULL OR operator_id = $2) AND ($3 IS NULL OR vehicle_id = $3) AND ($4 IS NULL OR id < $4) \
             ORDER BY id DESC LIMIT $5",
        )
        .bind(tenant)
        .bind(&filter.operator_id)
        .bind(&filter.vehicle_id)
        .bind(&filter.before)
        .bind(i64::from(limit) + 1)
        .fetch_all(self.pool())
        .await?;
        let more = rows.len() > limit as usize;
        Ok((rows.into_iter().take(limit as usize).collect(), more))
    }

    /// Deletes a recording and its chunks. Refused (Err(n)) while `n` assessments refer to it.
    pub async fn delete_recording(
        &self,
        tenant: &str,
        id: &str,
    ) -> Result<Result<bool, i64>, StoreError> {
        let mut tx = self.begin_immediate().await?;
        let n: i64 = sqlx::query_scalar(
            "SELECT COUNT(*) FROM assessments WHERE tenant = $1 AND recording_id = $2",
        )
        .bind(tenant)
        .bind(id)
        .fetch_one(&mut *tx)
        .await?;
        if n > 0 {
            return Ok(Err(n));
        }
        let done = sqlx::query("DELETE FROM recordings WHERE tenant = $1 AND id = $2")
            .bind(tenant)
            .bind(id)
            .execute(&mut *tx)
            .await?;
        tx.commit().await?;
        Ok(Ok(done.rows_affected() == 1))
    }

    /// Reassembles a stored recording and returns it with its summary JSON.
    pub async fn load_recording(&self, id: &str) -> Result<(Recording, String), StoreError> {
        let (rate_hz, samples, summary): (f64, i64, String) =
            sqlx::query_as("SELECT sample_rate_hz, samples, summary FROM recordings WHERE id = $1")
                .bind(id)
                .fetch_one(self.pool())
                .await?;
        let n = usize::try_from(samples)
            .map_err(|_| StoreError::Corrupt(format!("samples {samples}")))?;
        let (mut x, mut y, mut z) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        let chunks: Vec<Vec<u8>> = sqlx::query_scalar(
            "SELECT data FROM recording_chunks WHERE recording_id = $1 ORDER BY idx",
        )
        .bind(id)
        .fetch_all(self.pool())
        .await?;
        for blob in chunks {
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
        let rate = SampleRate::new(rate_hz).map_err(|e| StoreError::Corrupt(e.to_string()))?;
        let recording =
            Recording::new(rate, x, y, z).map_err(|e| StoreError::Corrupt(e.to_string()))?;
        Ok((recording, summary))
    }
}
