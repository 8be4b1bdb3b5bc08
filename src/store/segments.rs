//! Rows of appendable recordings: the open recording (a `recordings` row with `status = 'open'` and the
//! decoding options of its open request), one `recording_segments` row per segment, and the close that
//! turns the row complete with its chunk references in one transaction. The segments' bytes are in the
//! blob store ([`super::segment_blobs`]).

use super::StoreError;
use super::blobs::ChunkRef;
use super::postgres::PgDb;
use super::recordings::RecordingMeta;
use super::sqlite::SqliteDb;
use crate::ids::RecordingId;
use crate::timestamp::Timestamp;
use async_trait::async_trait;
use spinedose_core::Xyz;

/// What the store keeps of one segment.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentRow {
    pub seq: u32,
    /// SHA-256 (hex) of its bytes as decoded (after `Content-Encoding`).
    pub sha256: String,
    pub bytes: u64,
    /// CSV: where its data rows begin; 0 for other formats.
    pub data_offset: u64,
    /// CSV: its lines before the data (comments, header); empty when it has none.
    pub preamble: Vec<u8>,
    /// Whether it holds any sample (a header-only or empty segment does not).
    pub has_data: bool,
    pub samples: u64,
    /// CSV: its last data line.
    pub tail: Option<Vec<u8>>,
    pub received_at: Timestamp,
}

/// The running figures a segment adds to its open recording's row (what the list shows while it is
/// open; the close replaces them with the whole decode's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentTotals {
    pub samples: u64,
    /// Σ of each axis' samples (m/s²), for the running mean.
    pub sum_ms2: Xyz<f64>,
    /// The rate the segment decoded at, if it held samples.
    pub sample_rate_hz: Option<f64>,
}

/// An open recording with what appending to it needs.
#[derive(Clone, Debug)]
pub struct AppendState {
    pub meta: RecordingMeta,
    /// The decoding options of the open request (JSON of [`crate::segments::StoredOptions`]).
    pub options_json: String,
    /// Every segment so far, in `seq` order.
    pub segments: Vec<SegmentRow>,
}

/// What an insert of a segment found.
#[derive(Debug, PartialEq)]
pub enum SegmentInserted {
    Stored,
    /// Another request stored this `seq` first, with these bytes (SHA-256).
    Exists(String),
    /// The recording is no longer open.
    NotOpen,
}

#[derive(sqlx::FromRow)]
struct SegmentDbRow {
    seq: i64,
    sha256: String,
    bytes: i64,
    data_offset: i64,
    preamble: Option<Vec<u8>>,
    has_data: bool,
    samples: i64,
    tail: Option<Vec<u8>>,
    received_at: Timestamp,
}

impl SegmentDbRow {
    fn into_row(self, id: &RecordingId) -> Result<SegmentRow, StoreError> {
        let corrupt = |what: &str, v: i64| {
            StoreError::Corrupt(format!("recording {id}: segment {}: {what} {v}", self.seq))
        };
        Ok(SegmentRow {
            seq: u32::try_from(self.seq).map_err(|_| corrupt("seq", self.seq))?,
            bytes: u64::try_from(self.bytes).map_err(|_| corrupt("bytes", self.bytes))?,
            data_offset: u64::try_from(self.data_offset)
                .map_err(|_| corrupt("data_offset", self.data_offset))?,
            samples: u64::try_from(self.samples).map_err(|_| corrupt("samples", self.samples))?,
            sha256: self.sha256,
            preamble: self.preamble.unwrap_or_default(),
            has_data: self.has_data,
            tail: self.tail,
            received_at: self.received_at,
        })
    }
}

fn as_i64(v: u64, what: &str) -> Result<i64, StoreError> {
    i64::try_from(v).map_err(|_| StoreError::Corrupt(format!("{what} {v} out of range")))
}

/// The queries of appendable recordings, one implementation for both backends.
#[async_trait]
pub trait SegmentRows {
    /// Inserts the open recording's row with its decoding options (`meta.status` is open).
    async fn insert_open_recording(
        &self,
        tenant: &str,
        meta: &RecordingMeta,
        options_json: &str,
        now_ms: i64,
    ) -> Result<(), StoreError>;

    /// A tenant's recording with its options and segments (None when there is no such recording).
    async fn append_state(
        &self,
        tenant: &str,
        id: &RecordingId,
    ) -> Result<Option<AppendState>, StoreError>;

    /// Stores a segment's row and adds its totals to the recording, in one transaction, if the recording
    /// is still open and the `seq` is free.
    async fn insert_segment(
        &self,
        id: &RecordingId,
        segment: &SegmentRow,
        totals: &SegmentTotals,
        now_ms: i64,
    ) -> Result<SegmentInserted, StoreError>;

    /// Makes the open recording complete with the whole decode's metadata and its chunk references, if it
    /// is still open with exactly `segments` segments; false when it was not (closed by another request,
    /// or a segment arrived meanwhile).
    async fn complete_recording(
        &self,
        meta: &RecordingMeta,
        chunks: &[ChunkRef],
        segments: u64,
    ) -> Result<bool, StoreError>;

    /// Marks an open recording whose joined segments do not decode as failed, with why.
    async fn fail_recording(
        &self,
        id: &RecordingId,
        error: &str,
        segments: u64,
    ) -> Result<bool, StoreError>;

    /// Open recordings whose last segment (or open request) is older than `before_ms`, oldest first.
    async fn idle_recordings(
        &self,
        before_ms: i64,
        limit: i64,
    ) -> Result<Vec<(String, RecordingId)>, StoreError>;

    /// How many recordings are open in the whole store.
    async fn open_recordings(&self) -> Result<i64, StoreError>;
}

macro_rules! segment_rows {
    ($backend:ty) => {
        #[async_trait]
        impl SegmentRows for $backend {
            async fn insert_open_recording(
                &self,
                tenant: &str,
                meta: &RecordingMeta,
                options_json: &str,
                now_ms: i64,
            ) -> Result<(), StoreError> {
                let mut tx = self.begin_write().await?;
                Self::insert_recording_tx(&mut tx, tenant, meta, &[]).await?;
                sqlx::query(
                    "UPDATE recordings SET append_options = $2, last_segment_ms = $3 WHERE id = $1",
                )
                .bind(&meta.id)
                .bind(options_json)
                .bind(now_ms)
                .execute(&mut *tx)
                .await?;
                tx.commit().await?;
                Ok(())
            }

            async fn append_state(
                &self,
                tenant: &str,
                id: &RecordingId,
            ) -> Result<Option<AppendState>, StoreError> {
                let Some(meta) = super::recordings::RecordingRows::recording(self, tenant, id).await?
                else {
                    return Ok(None);
                };
                let options_json: Option<String> =
                    sqlx::query_scalar("SELECT append_options FROM recordings WHERE id = $1")
                        .bind(id)
                        .fetch_one(&self.pool)
                        .await?;
                let rows: Vec<SegmentDbRow> = sqlx::query_as(
                    "SELECT seq, sha256, bytes, data_offset, preamble, has_data, samples, tail, received_at \
                     FROM recording_segments WHERE recording_id = $1 ORDER BY seq",
                )
                .bind(id)
                .fetch_all(&self.pool)
                .await?;
                let segments = rows
                    .into_iter()
                    .map(|r| r.into_row(id))
                    .collect::<Result<_, _>>()?;
                Ok(Some(AppendState {
                    meta,
                    options_json: options_json.unwrap_or_default(),
                    segments,
                }))
            }

            async fn insert_segment(
                &self,
                id: &RecordingId,
                segment: &SegmentRow,
                totals: &SegmentTotals,
                now_ms: i64,
            ) -> Result<SegmentInserted, StoreError> {
                let mut tx = self.begin_write().await?;
                let n = as_i64(totals.samples, "samples")?;
                // Locks the row (PostgreSQL) so appends to one recording and its close take turns.
                let updated = sqlx::query(
                    "UPDATE recordings SET \
                     mean_x_ms2 = CASE WHEN samples + $2 > 0 THEN (mean_x_ms2 * samples + $3) / (samples + $2) ELSE 0 END, \
                     mean_y_ms2 = CASE WHEN samples + $2 > 0 THEN (mean_y_ms2 * samples + $4) / (samples + $2) ELSE 0 END, \
                     mean_z_ms2 = CASE WHEN samples + $2 > 0 THEN (mean_z_ms2 * samples + $5) / (samples + $2) ELSE 0 END, \
                     sample_rate_hz = COALESCE($6, sample_rate_hz), \
                     duration_s = CASE WHEN COALESCE($6, sample_rate_hz) > 0 \
                       THEN (samples + $2) / COALESCE($6, sample_rate_hz) ELSE 0 END, \
                     samples = samples + $2, last_segment_ms = $7 \
                     WHERE id = $1 AND status = 'open'",
                )
                .bind(id)
                .bind(n)
                .bind(totals.sum_ms2.x)
                .bind(totals.sum_ms2.y)
                .bind(totals.sum_ms2.z)
                .bind(totals.sample_rate_hz)
                .bind(now_ms)
                .execute(&mut *tx)
                .await?;
                if updated.rows_affected() == 0 {
                    return Ok(SegmentInserted::NotOpen);
                }
                let inserted = sqlx::query(
                    "INSERT INTO recording_segments (recording_id, seq, sha256, bytes, data_offset, preamble, \
                     has_data, samples, tail, received_at) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10)",
                )
                .bind(id)
                .bind(i64::from(segment.seq))
                .bind(&segment.sha256)
                .bind(as_i64(segment.bytes, "bytes")?)
                .bind(as_i64(segment.data_offset, "data_offset")?)
                .bind((!segment.preamble.is_empty()).then_some(&segment.preamble))
                .bind(segment.has_data)
                .bind(as_i64(segment.samples, "samples")?)
                .bind(&segment.tail)
                .bind(segment.received_at)
                .execute(&mut *tx)
                .await;
                match inserted {
                    Ok(_) => {}
                    Err(sqlx::Error::Database(e)) if e.is_unique_violation() => {
                        drop(tx);
                        let sha: String = sqlx::query_scalar(
                            "SELECT sha256 FROM recording_segments WHERE recording_id = $1 AND seq = $2",
                        )
                        .bind(id)
                        .bind(i64::from(segment.seq))
                        .fetch_one(&self.pool)
                        .await?;
                        return Ok(SegmentInserted::Exists(sha));
                    }
                    Err(e) => return Err(e.into()),
                }
                tx.commit().await?;
                Ok(SegmentInserted::Stored)
            }

            async fn complete_recording(
                &self,
                meta: &RecordingMeta,
                chunks: &[ChunkRef],
                segments: u64,
            ) -> Result<bool, StoreError> {
                let source = serde_json::to_string(&meta.source)
                    .map_err(|e| StoreError::Corrupt(format!("source not serialisable: {e}")))?;
                let mut tx = self.begin_write().await?;
                let updated = sqlx::query(
                    "UPDATE recordings SET status = 'complete', sample_rate_hz = $2, samples = $3, \
                     duration_s = $4, mean_x_ms2 = $5, mean_y_ms2 = $6, mean_z_ms2 = $7, source = $8, \
                     content_sha256 = $9, close_error = NULL, measured_at = $11, measured_at_source = $12 \
                     WHERE id = $1 AND status = 'open' \
                     AND (SELECT COUNT(*) FROM recording_segments WHERE recording_id = $1) = $10",
                )
                .bind(&meta.id)
                .bind(meta.sample_rate_hz)
                .bind(as_i64(meta.samples, "samples")?)
                .bind(meta.duration_s)
                .bind(meta.mean_ms2.x)
                .bind(meta.mean_ms2.y)
                .bind(meta.mean_ms2.z)
                .bind(source)
                .bind(&meta.content_sha256)
                .bind(as_i64(segments, "segments")?)
                .bind(&meta.labels.measured_at)
                .bind(meta.labels.measured_at_source.map(|s| s.as_str()))
                .execute(&mut *tx)
                .await?;
                if updated.rows_affected() == 0 {
                    return Ok(false);
                }
                Self::insert_chunk_refs(&mut tx, &meta.id, chunks).await?;
                tx.commit().await?;
                Ok(true)
            }

            async fn fail_recording(
                &self,
                id: &RecordingId,
                error: &str,
                segments: u64,
            ) -> Result<bool, StoreError> {
                let mut tx = self.begin_write().await?;
                let updated = sqlx::query(
                    "UPDATE recordings SET status = 'failed', close_error = $2 \
                     WHERE id = $1 AND status = 'open' \
                     AND (SELECT COUNT(*) FROM recording_segments WHERE recording_id = $1) = $3",
                )
                .bind(id)
                .bind(error)
                .bind(as_i64(segments, "segments")?)
                .execute(&mut *tx)
                .await?;
                tx.commit().await?;
                Ok(updated.rows_affected() > 0)
            }

            async fn idle_recordings(
                &self,
                before_ms: i64,
                limit: i64,
            ) -> Result<Vec<(String, RecordingId)>, StoreError> {
                Ok(sqlx::query_as(
                    "SELECT tenant, id FROM recordings WHERE status = 'open' AND last_segment_ms < $1 \
                     ORDER BY last_segment_ms LIMIT $2",
                )
                .bind(before_ms)
                .bind(limit)
                .fetch_all(&self.pool)
                .await?)
            }

            async fn open_recordings(&self) -> Result<i64, StoreError> {
                Ok(
                    sqlx::query_scalar("SELECT COUNT(*) FROM recordings WHERE status = 'open'")
                        .fetch_one(&self.pool)
                        .await?,
                )
            }
        }
    };
}

segment_rows!(SqliteDb);
segment_rows!(PgDb);
