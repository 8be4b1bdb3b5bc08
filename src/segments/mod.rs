//! Appendable recordings: a telematics gateway opens a recording, appends it in numbered segments as
//! they come (each stored, with its bytes, before the answer: a crash loses at most the segment in
//! flight), and closes it; the closed recording holds exactly the samples of the same bytes sent in one
//! piece ([`join`]). Appends are idempotent per `seq` (the same bytes again are the same segment) and
//! strictly in order. The HTTP layer reads bodies and maps [`SegmentError`] to problems; this module
//! owns the rules.

/// Closing recordings whose gateway went quiet.
pub mod idle;
/// How segments join into one document.
pub mod join;
/// The decoding options kept with an open recording.
pub mod options;
/// Reading the joined document of a closing recording from the blob store.
mod reader;

use crate::ids::RecordingId;
use crate::pipeline;
use crate::store::recordings::{Labels, RecordingMeta, RecordingStatus};
use crate::store::segments::{SegmentInserted, SegmentRow, SegmentTotals};
use crate::store::{Store, StoreError, now, now_ms};
use bytes::Bytes;
use join::{Joining, Shape};
pub use options::StoredOptions;
use sha2::{Digest, Sha256};
use spinedose_core::ingest::{Decoded, Format, IngestError, IngestErrorKind, SourceInfo, Units};
use spinedose_core::{Axis, Recording, Xyz};

/// Why a segment or a close was refused.
#[derive(Debug, thiserror::Error)]
pub enum SegmentError {
    #[error("no recording with this id")]
    NotFound,
    /// The segment does not decode, or does not continue the previous one (`error` is located in the
    /// segment as sent).
    #[error("segment {seq}: {error}")]
    Invalid { seq: u32, error: IngestError },
    #[error(
        "segment {seq} is stored already with other bytes (SHA-256 {stored}); a stored segment is never replaced"
    )]
    Conflict { seq: u32, stored: String },
    #[error("segment {got} does not follow the stored ones: the next segment is {expected}")]
    OutOfOrder { expected: u32, got: u32 },
    #[error("the recording is {}: it takes no more segments", .status.as_str())]
    NotOpen { status: RecordingStatus },
    #[error("a segment arrived while the recording was closing; close it again")]
    ClosingRaced,
    #[error("the recording's segments would exceed {limit_bytes} bytes, the upload limit")]
    TooLarge { limit_bytes: u64 },
    #[error("{0}")]
    Store(#[from] StoreError),
    #[error("{0}")]
    Internal(String),
}

/// An appended (or repeated) segment and the recording as it now stands.
#[derive(Debug)]
pub struct Appended {
    pub meta: RecordingMeta,
    /// The segment was stored before with the same bytes.
    pub repeat: bool,
}

/// What a segment's check learnt.
struct Checked {
    row: SegmentRow,
    totals: SegmentTotals,
    /// The source summary of its decode (the open row's, while nothing better is known).
    source: Option<SourceInfo>,
}

fn sha256_hex(bytes: &[u8]) -> String {
    hex::encode(Sha256::digest(bytes))
}

fn totals_of(recording: &Recording, from: usize) -> SegmentTotals {
    let sum = |axis| {
        recording
            .axis(axis)
            .get(from..)
            .unwrap_or_default()
            .iter()
            .map(|&v| f64::from(v))
            .sum::<f64>()
    };
    SegmentTotals {
        samples: recording.len().saturating_sub(from) as u64,
        sum_ms2: Xyz::new(sum(Axis::X), sum(Axis::Y), sum(Axis::Z)),
        sample_rate_hz: Some(recording.rate().hz()),
    }
}

/// Decodes a segment as its format demands and checks that it continues the stored ones (blocking).
fn check_segment(
    options: &StoredOptions,
    segments: &[SegmentRow],
    seq: u32,
    bytes: &[u8],
    established_rate_hz: Option<f64>,
) -> Result<Checked, SegmentError> {
    let shape: Shape = join::shape(options.format, bytes);
    let mut row = SegmentRow {
        seq,
        sha256: sha256_hex(bytes),
        bytes: bytes.len() as u64,
        data_offset: shape.data_offset as u64,
        preamble: bytes.get(..shape.data_offset).unwrap_or_default().to_vec(),
        has_data: shape.has_data,
        samples: 0,
        tail: shape.tail.clone(),
        received_at: now(),
    };
    let empty = SegmentTotals {
        samples: 0,
        sum_ms2: Xyz::new(0.0, 0.0, 0.0),
        sample_rate_hz: None,
    };
    if !shape.has_data {
        return Ok(Checked {
            row,
            totals: empty,
            source: None,
        });
    }
    let ingest = options
        .ingest_options()
        .map_err(|e| SegmentError::Internal(format!("recording's options: {e}")))?;
    let invalid = |error| SegmentError::Invalid { seq, error };
    let (decoded, borrowed) = if options.format == Format::Csv {
        let probe = join::csv_probe(segments, bytes, &shape).map_err(|m| {
            invalid(IngestError::new(
                IngestErrorKind::MissingColumns,
                format!(
                    "the segment's header {:?} differs from the recording's {:?}; a segment may repeat \
                     the header of the first, not change it",
                    m.got.unwrap_or_default(),
                    m.expected.unwrap_or_else(|| "(none)".into())
                ),
            )
            .at_line(shape.lines_before_data))
        })?;
        let decoded =
            pipeline::decode(std::io::Cursor::new(&probe.doc), &ingest).map_err(|mut e| {
                e.line = e.line.map(|l| probe.segment_line(l, &shape));
                invalid(e)
            })?;
        (decoded, probe.borrowed_rows as usize)
    } else {
        let decoded = pipeline::decode(std::io::Cursor::new(bytes), &ingest).map_err(invalid)?;
        (decoded, 0)
    };
    let rate = decoded.recording.rate().hz();
    if Joining::of(options.format) == Joining::Documents
        && let Some(expected) = established_rate_hz
        && rate != expected
    {
        return Err(invalid(
            IngestError::new(
                IngestErrorKind::SampleRateMismatch,
                format!(
                    "the segment is at {rate} Hz, the recording at {expected} Hz; every segment of a \
                     recording has its rate"
                ),
            )
            .with_field("sample_rate_hz"),
        ));
    }
    let totals = totals_of(&decoded.recording, borrowed);
    row.samples = totals.samples;
    Ok(Checked {
        row,
        totals,
        source: Some(decoded.source),
    })
}

/// The rate every later segment of a document format must have: the first segment with samples'.
fn established_rate(meta: &RecordingMeta, segments: &[SegmentRow]) -> Option<f64> {
    segments
        .iter()
        .any(|s| s.samples > 0)
        .then_some(meta.sample_rate_hz)
}

async fn check_blocking(
    options: StoredOptions,
    segments: Vec<SegmentRow>,
    seq: u32,
    bytes: Bytes,
    established_rate_hz: Option<f64>,
) -> Result<Checked, SegmentError> {
    tokio::task::spawn_blocking(move || {
        check_segment(&options, &segments, seq, &bytes, established_rate_hz)
    })
    .await
    .map_err(|e| SegmentError::Internal(format!("segment check: {e}")))?
}

/// What the open row says before any sample: the format and units asked for, no rows.
fn placeholder_source(options: &StoredOptions) -> SourceInfo {
    SourceInfo {
        format: options.format,
        units: options.units.unwrap_or(Units::Ms2),
        rows: 0,
        time_column: None,
        sample_rate_inferred: false,
        start_time: None,
        columns: Vec::new(),
        extra_channels: Vec::new(),
        warnings: Vec::new(),
    }
}

/// Opens an appendable recording whose segment 0 is `body` (possibly empty).
pub async fn open(
    store: &Store,
    tenant: &str,
    labels: Labels,
    options: StoredOptions,
    body: Bytes,
) -> Result<RecordingMeta, SegmentError> {
    // Raw samples carry no rate: opened without one, no segment could ever be read, nor the close.
    if options.format == Format::RawF32Le && options.sample_rate_hz.is_none() {
        return Err(SegmentError::Invalid {
            seq: 0,
            error: IngestError::new(
                IngestErrorKind::SampleRateRequired,
                "raw samples carry no rate: declare sample_rate_hz when opening the recording",
            )
            .with_field("sample_rate_hz"),
        });
    }
    let checked = check_blocking(options.clone(), Vec::new(), 0, body.clone(), None).await?;
    let id = RecordingId::new();
    let declared_hz = options.sample_rate_hz.map_or(0.0, |r| r.hz());
    let meta = RecordingMeta {
        id: id.clone(),
        created_at: now(),
        labels,
        file_name: options.file_name.clone(),
        sample_rate_hz: declared_hz,
        samples: 0,
        duration_s: 0.0,
        mean_ms2: Xyz::new(0.0, 0.0, 0.0),
        source: checked
            .source
            .clone()
            .unwrap_or_else(|| placeholder_source(&options)),
        content_sha256: None,
        status: RecordingStatus::Open,
        segments: 0,
        close_error: None,
    };
    let options_json = options.to_json().map_err(SegmentError::Internal)?;
    store
        .insert_open_recording(tenant, &meta, &options_json, now_ms())
        .await?;
    store_segment(store, &id, checked, body).await?;
    current(store, tenant, &id).await
}

async fn current(
    store: &Store,
    tenant: &str,
    id: &RecordingId,
) -> Result<RecordingMeta, SegmentError> {
    store
        .recording(tenant, id)
        .await?
        .ok_or(SegmentError::NotFound)
}

/// Writes the segment's bytes, then its row; `Err(Exists)` when another request stored the `seq` first.
async fn store_segment(
    store: &Store,
    id: &RecordingId,
    checked: Checked,
    body: Bytes,
) -> Result<SegmentInserted, SegmentError> {
    if !body.is_empty() {
        store
            .blobs()
            .put_segment(id, checked.row.seq, &checked.row.sha256, body)
            .await
            .map_err(StoreError::from)?;
    }
    Ok(store
        .insert_segment(id, &checked.row, &checked.totals, now_ms())
        .await?)
}

/// Appends segment `seq` to an open recording (or recognises a repeat of a stored one).
pub async fn append(
    store: &Store,
    tenant: &str,
    id: &RecordingId,
    seq: u32,
    body: Bytes,
    limit_bytes: u64,
) -> Result<Appended, SegmentError> {
    let state = store
        .append_state(tenant, id)
        .await?
        .ok_or(SegmentError::NotFound)?;
    let sha = sha256_hex(&body);
    let next = u32::try_from(state.segments.len()).unwrap_or(u32::MAX);
    if let Some(stored) = state.segments.get(seq as usize) {
        return if stored.sha256 == sha {
            Ok(Appended {
                meta: state.meta,
                repeat: true,
            })
        } else {
            Err(SegmentError::Conflict {
                seq,
                stored: stored.sha256.clone(),
            })
        };
    }
    if state.meta.status != RecordingStatus::Open {
        return Err(SegmentError::NotOpen {
            status: state.meta.status,
        });
    }
    if seq != next {
        return Err(SegmentError::OutOfOrder {
            expected: next,
            got: seq,
        });
    }
    let stored_bytes: u64 = state.segments.iter().map(|s| s.bytes).sum();
    if stored_bytes + body.len() as u64 > limit_bytes {
        return Err(SegmentError::TooLarge { limit_bytes });
    }
    let options = StoredOptions::from_json(&state.options_json).map_err(SegmentError::Internal)?;
    let established = established_rate(&state.meta, &state.segments);
    let checked = check_blocking(options, state.segments, seq, body.clone(), established).await?;
    match store_segment(store, id, checked, body).await? {
        SegmentInserted::Stored => Ok(Appended {
            meta: current(store, tenant, id).await?,
            repeat: false,
        }),
        SegmentInserted::Exists(stored) if stored == sha => Ok(Appended {
            meta: current(store, tenant, id).await?,
            repeat: true,
        }),
        SegmentInserted::Exists(stored) => Err(SegmentError::Conflict { seq, stored }),
        SegmentInserted::NotOpen => Err(SegmentError::NotOpen {
            status: current(store, tenant, id).await?.status,
        }),
    }
}

/// The whole recording decoded from its segments, and the SHA-256 of the joined document (stream
/// formats only: JSON and WAV segments join as samples, not bytes).
async fn decode_joined(
    store: &Store,
    id: &RecordingId,
    options: &StoredOptions,
    segments: &[SegmentRow],
) -> Result<(Decoded, Option<String>), SegmentError> {
    let ingest = options.ingest_options().map_err(SegmentError::Internal)?;
    match Joining::of(options.format) {
        Joining::Stream => {
            let pieces = join::pieces(options.format, segments);
            reader::decode_stream(store.blobs().clone(), id.clone(), pieces, ingest).await
        }
        Joining::Documents => {
            let mut parts = Vec::new();
            for s in segments.iter().filter(|s| s.has_data) {
                let bytes = store
                    .blobs()
                    .get_segment(id, s.seq, &s.sha256)
                    .await
                    .map_err(StoreError::from)?;
                let ingest = ingest.clone();
                let seq = s.seq;
                let decoded = tokio::task::spawn_blocking(move || {
                    pipeline::decode(std::io::Cursor::new(bytes), &ingest)
                })
                .await
                .map_err(|e| SegmentError::Internal(format!("segment decode: {e}")))?
                .map_err(|error| SegmentError::Invalid { seq, error })?;
                parts.push(decoded);
            }
            Ok((concatenate(parts)?, None))
        }
    }
}

/// Document segments' samples end to end, at the first one's rate, with every distinct warning.
fn concatenate(parts: Vec<Decoded>) -> Result<Decoded, SegmentError> {
    let mut parts = parts.into_iter();
    let Some(first) = parts.next() else {
        return Err(SegmentError::Invalid {
            seq: 0,
            error: IngestError::new(IngestErrorKind::Empty, "no segment holds a sample"),
        });
    };
    let rate = first.recording.rate();
    let mut source = first.source;
    let mut axes: [Vec<f32>; 3] = Axis::ALL.map(|a| first.recording.axis(a).to_vec());
    // JSON and WAV segments each name their channels; every segment must hold the first one's.
    let channels = first.recording.extra_channels();
    let mut extras: Vec<Vec<f32>> = first
        .recording
        .extras()
        .iter()
        .map(|(_, v)| v.clone())
        .collect();
    for (seq, part) in (1u32..).zip(parts) {
        if part.recording.extra_channels() != channels {
            return Err(SegmentError::Invalid {
                seq,
                error: IngestError::new(
                    IngestErrorKind::MissingColumns,
                    format!(
                        "segment {seq} has the channels [{}] where the recording has [{}]",
                        spinedose_core::channels::names(&part.recording.extra_channels()),
                        spinedose_core::channels::names(&channels)
                    ),
                ),
            });
        }
        for a in Axis::ALL {
            axes[a.index()].extend_from_slice(part.recording.axis(a));
        }
        for (out, (_, v)) in extras.iter_mut().zip(part.recording.extras()) {
            out.extend_from_slice(v);
        }
        source.rows += part.source.rows;
        for w in part.source.warnings {
            if !source.warnings.iter().any(|s| s.code == w.code) {
                source.warnings.push(w);
            }
        }
    }
    let [x, y, z] = axes;
    let recording = Recording::new(rate, x, y, z)
        .and_then(|r| r.with_extras(channels.into_iter().zip(extras).collect()))
        .map_err(|e| SegmentError::Internal(e.to_string()))?;
    Ok(Decoded { recording, source })
}

/// Closes an open recording: decodes its segments joined, stores the samples and makes it complete. A
/// complete recording is returned as it is (a retried close).
pub async fn close(
    store: &Store,
    tenant: &str,
    id: &RecordingId,
) -> Result<RecordingMeta, SegmentError> {
    let state = store
        .append_state(tenant, id)
        .await?
        .ok_or(SegmentError::NotFound)?;
    match state.meta.status {
        RecordingStatus::Complete => return Ok(state.meta),
        RecordingStatus::Failed => {
            return Err(SegmentError::NotOpen {
                status: state.meta.status,
            });
        }
        RecordingStatus::Open => {}
    }
    let options = StoredOptions::from_json(&state.options_json).map_err(SegmentError::Internal)?;
    let (decoded, sha) = decode_joined(store, id, &options, &state.segments).await?;
    let n = state.segments.len() as u64;
    let mut meta = RecordingMeta::new(
        state.meta.labels.clone(),
        state.meta.file_name.clone(),
        &decoded.recording,
        decoded.source,
    );
    meta.id = state.meta.id.clone();
    meta.created_at = state.meta.created_at;
    meta.content_sha256 = sha;
    let chunks = store
        .blobs()
        .put_recording(
            id,
            &decoded.recording,
            crate::store::recordings::CHUNK_SAMPLES,
        )
        .await
        .map_err(StoreError::from)?;
    if store.complete_recording(&meta, &chunks, n).await? {
        tracing::info!(recording = %id, samples = meta.samples, segments = n, "recording closed");
        if let Err(e) = store.blobs().delete_segments(id).await {
            tracing::warn!(recording = %id, error = %e, "deleting closed segments failed");
        }
        return current(store, tenant, id).await;
    }
    let now = current(store, tenant, id).await?;
    match now.status {
        RecordingStatus::Complete => Ok(now),
        RecordingStatus::Failed => Err(SegmentError::NotOpen { status: now.status }),
        RecordingStatus::Open => Err(SegmentError::ClosingRaced),
    }
}
