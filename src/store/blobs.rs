//! Recording samples in an object store (a directory or an S3 bucket) instead of SQLite BLOB rows, so the
//! database holds only metadata and a recording of hours does not grow the WAL.
//!
//! # Format
//! One object per recording, `<prefix>/recordings/<id>`: the samples as f32 little-endian, interleaved
//! `x0 y0 z0 x1 y1 z1 …` (12 bytes per sample), the same bytes as the `recording_chunks` rows of
//! [`super::recordings`]. A recording with floor or head channels holds them after z in each sample, in
//! the documented order (`x y z floor_z head_z`, 20 bytes); the recording's source summary lists them. The object is cut into chunks of `chunk_samples` samples (the last one shorter);
//! the database keeps each chunk's sample count and CRC-32C ([`ChunkRef`]), and every load checks them,
//! so a damaged object is [`BlobError::Corrupt`] naming the chunk, never a silently wrong dose.
//!
//! # Visibility
//! An object is written by one multipart upload, which the store publishes atomically on completion: a
//! reader never sees half an object. It is still not a recording until the caller commits its metadata
//! row; an object without a row (a crash between the two) is found by [`BlobStore::recordings_older_than`]
//! and deleted by the sweeper. A multipart upload that is neither completed nor aborted (the process
//! died mid-upload) leaves parts on S3 that only a bucket lifecycle rule
//! (`AbortIncompleteMultipartUpload`) removes; on a directory it leaves a `<key>#<n>` staging file that
//! listings skip.

use crate::ids::RecordingId;
use bytes::Bytes;
use futures_util::{StreamExt, TryStreamExt};
use object_store::aws::{AmazonS3Builder, AmazonS3ConfigKey};
use object_store::local::LocalFileSystem;
use object_store::path::Path;
use object_store::{ObjectStore, ObjectStoreExt, WriteMultipart};
use rayon::prelude::*;
use spinedose_core::{Channel, Recording, RecordingError, SampleRate};
use std::ops::Range;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

/// Bytes of one triaxial sample: three f32 (more with extra channels: [`frame_bytes`]).
const BYTES_PER_SAMPLE: usize = 12;

/// Bytes of one sample holding the seat's three axes and `extras` more channels.
fn frame_bytes(extras: usize) -> usize {
    BYTES_PER_SAMPLE + 4 * extras
}
/// S3's minimum size of every multipart part but the last.
const MIN_PART_BYTES: usize = 5 * 1024 * 1024;
/// Parts uploaded at once: enough to keep a link busy while the next part is interleaved, few enough that
/// an upload holds only a handful of parts (≈ 16 MiB) besides the recording.
const PARTS_IN_FLIGHT: usize = 2;
/// Bytes fetched by one ranged get when loading (whole chunks, at least this many): few requests per
/// recording, little memory beside the arrays.
const READ_WINDOW_BYTES: usize = 8 * 1024 * 1024;
/// Ranged gets in flight while loading: the next window downloads while this one is checked.
const WINDOWS_IN_FLIGHT: usize = 2;
/// The readiness probe's deadline: the S3 client retries for minutes by default, and /readyz must answer.
const READY_TIMEOUT: Duration = Duration::from_secs(2);
/// The URL forms [`BlobStore::from_url`] takes, for its error messages.
const ACCEPTED: &str = "accepted: file:///ABSOLUTE/DIR or s3://BUCKET/OPTIONAL/PREFIX";

/// Where sample chunks live: `file:///DIR` or `s3://BUCKET/PREFIX`.
#[derive(Clone)]
pub struct BlobStore {
    pub(super) store: Arc<dyn ObjectStore>,
    /// Prepended to every key (empty for a directory, which is itself the root).
    pub(super) prefix: Path,
    /// The URL without credentials, for logs and /readyz.
    description: String,
    /// The directory of a `file://` store: an empty listing of a missing directory is not an error, so
    /// the readiness probe checks the directory itself.
    local_root: Option<PathBuf>,
}

/// The description only: the S3 client's own `Debug` prints its configuration, access key id included.
impl std::fmt::Debug for BlobStore {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BlobStore")
            .field("store", &self.description)
            .finish_non_exhaustive()
    }
}

/// What went wrong in the blob store.
#[derive(Debug, thiserror::Error)]
pub enum BlobError {
    #[error("blob store URL {url}: {reason}")]
    InvalidUrl { url: String, reason: String },
    #[error("object store, key {key}: {source}")]
    ObjectStore {
        key: String,
        #[source]
        source: object_store::Error,
    },
    /// A checksum mismatch, a short or long object, a missing object or chunk refs that do not fit.
    #[error("recording {recording}, chunk {chunk}: {reason}")]
    Corrupt {
        recording: RecordingId,
        chunk: u32,
        reason: String,
    },
    #[error("blob directory {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// `chunk_samples` that cannot be recorded: 0, or a chunk size or chunk count above `u32::MAX`.
    #[error(
        "chunk_samples {chunk_samples} cannot chunk {samples} samples: it must be 1 to {max}, giving at most {max} chunks",
        max = u32::MAX
    )]
    ChunkSamples {
        chunk_samples: usize,
        samples: usize,
    },
    #[error("{operation} on {store} took longer than {after:?}")]
    Timeout {
        operation: &'static str,
        store: String,
        after: Duration,
    },
}

/// One chunk as the database records it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ChunkRef {
    /// 0, 1, 2, … in object order.
    pub idx: u32,
    /// Samples in the chunk (`chunk_samples`, the last one fewer); the chunk is 12 bytes per sample.
    pub samples: u32,
    /// CRC-32C (Castagnoli) of the chunk's bytes.
    pub crc32c: u32,
}

impl BlobStore {
    /// Opens `file:///abs/dir` (creating the directory when missing) or `s3://bucket/optional/prefix`,
    /// configured from the `AWS_*` environment ([`AmazonS3Builder::from_env`]: `AWS_ACCESS_KEY_ID`,
    /// `AWS_SECRET_ACCESS_KEY`, `AWS_REGION`, `AWS_ENDPOINT` or `AWS_ENDPOINT_URL`, `AWS_ALLOW_HTTP`, …).
    /// Relative directories are refused: they would depend on the working directory of whoever starts
    /// the service. Nothing here touches the network.
    pub fn from_url(url: &str) -> Result<Self, BlobError> {
        Self::from_url_with(url, AmazonS3Builder::from_env)
    }

    /// [`Self::from_url`] with the S3 settings from `s3` instead of the environment (tests).
    fn from_url_with(url: &str, s3: impl FnOnce() -> AmazonS3Builder) -> Result<Self, BlobError> {
        let invalid = |reason: String| BlobError::InvalidUrl {
            url: redact_userinfo(url),
            reason,
        };
        let parsed =
            url::Url::parse(url).map_err(|e| invalid(format!("not a URL ({e}); {ACCEPTED}")))?;
        if parsed.query().is_some() || parsed.fragment().is_some() {
            return Err(invalid(format!(
                "no query or fragment is taken (S3 options come from AWS_* variables); {ACCEPTED}"
            )));
        }
        match parsed.scheme() {
            "file" => {
                // The URL parser reads `file:data` and `file://data/x` as absolute paths or a host; only
                // the unambiguous `file:///…` says what the operator meant.
                let has_three_slashes = url
                    .get(..8)
                    .is_some_and(|head| head.eq_ignore_ascii_case("file:///"));
                if !has_three_slashes {
                    return Err(invalid(
                        "a file:// URL needs an absolute directory, with three slashes: \
                         file:///var/lib/spinedose/blobs (relative paths are refused)"
                            .into(),
                    ));
                }
                let dir = parsed
                    .to_file_path()
                    .map_err(|()| invalid("not a local directory path".into()))?;
                std::fs::create_dir_all(&dir).map_err(|source| BlobError::Io {
                    path: dir.clone(),
                    source,
                })?;
                let store = LocalFileSystem::new_with_prefix(&dir).map_err(|source| {
                    BlobError::ObjectStore {
                        key: String::new(),
                        source,
                    }
                })?;
                Ok(Self {
                    store: Arc::new(store),
                    prefix: Path::default(),
                    description: parsed.to_string(),
                    local_root: Some(dir),
                })
            }
            "s3" => {
                if !parsed.username().is_empty() || parsed.password().is_some() {
                    return Err(invalid(
                        "credentials do not belong in the URL: set AWS_ACCESS_KEY_ID and \
                         AWS_SECRET_ACCESS_KEY"
                            .into(),
                    ));
                }
                let bucket = match parsed.host_str() {
                    Some(bucket) if !bucket.is_empty() => bucket.to_owned(),
                    _ => return Err(invalid("no bucket: s3://BUCKET/OPTIONAL/PREFIX".into())),
                };
                let prefix = Path::from_url_path(parsed.path())
                    .map_err(|e| invalid(format!("prefix: {e}")))?;
                let builder = s3().with_bucket_name(&bucket);
                let endpoint = builder
                    .get_config_value(&AmazonS3ConfigKey::Endpoint)
                    .map(|e| redact_userinfo(&e));
                let store = builder
                    .build()
                    .map_err(|e| invalid(format!("S3 configuration: {e}")))?;
                let mut description = format!("s3://{bucket}/{prefix}");
                if let Some(endpoint) = endpoint {
                    description.push_str(" at ");
                    description.push_str(&endpoint);
                }
                Ok(Self {
                    store: Arc::new(store),
                    prefix,
                    description,
                    local_root: None,
                })
            }
            other => Err(invalid(format!(
                "scheme {other}: is not a blob store; {ACCEPTED}"
            ))),
        }
    }

    /// The `file://` URL of `<data_dir>/blobs`, made absolute against the working directory now, so the
    /// store stays where it was meant when the service later runs from elsewhere.
    pub fn default_url(data_dir: &std::path::Path) -> String {
        let dir = data_dir.join("blobs");
        let dir = std::path::absolute(&dir).unwrap_or(dir);
        match url::Url::from_file_path(&dir) {
            Ok(url) => url.to_string(),
            // Still relative (no working directory): from_url refuses it with its message.
            Err(()) => format!("file://{}", dir.display()),
        }
    }

    /// The URL without credentials, for logs and /readyz.
    pub fn describe(&self) -> &str {
        &self.description
    }

    /// Writes the recording as one object `recordings/<id>` via a multipart upload, one part per group of
    /// chunks (at least 5 MiB, as S3 requires of every part but the last: 7 chunks of 64 Ki samples), and
    /// returns each chunk's ref. Chunks are interleaved and checksummed one at a time, so the upload
    /// holds a few parts, never a second copy of the recording. On any error the multipart upload is
    /// aborted. The object is not a recording for readers until the caller commits its metadata row.
    pub async fn put_recording(
        &self,
        id: &RecordingId,
        recording: &Recording,
        chunk_samples: usize,
    ) -> Result<Vec<ChunkRef>, BlobError> {
        let n = recording.len();
        let bad_chunking = || BlobError::ChunkSamples {
            chunk_samples,
            samples: n,
        };
        if chunk_samples == 0
            || u32::try_from(chunk_samples).is_err()
            || u32::try_from(n.div_ceil(chunk_samples)).is_err()
        {
            return Err(bad_chunking());
        }
        let chunk_bytes = chunk_samples
            .checked_mul(frame_bytes(recording.extras().len()))
            .ok_or_else(bad_chunking)?;
        let part_bytes = MIN_PART_BYTES
            .div_ceil(chunk_bytes)
            .checked_mul(chunk_bytes)
            .ok_or_else(bad_chunking)?;

        let key = self.recording_key(id);
        let upload = self
            .store
            .put_multipart(&key)
            .await
            .map_err(store_error(&key))?;
        let mut writer = WriteMultipart::new_with_chunk_size(upload, part_bytes);
        let mut refs = Vec::with_capacity(n.div_ceil(chunk_samples));
        for (idx, start) in (0u32..).zip((0..n).step_by(chunk_samples)) {
            let end = n.min(start + chunk_samples);
            if let Err(e) = writer.wait_for_capacity(PARTS_IN_FLIGHT).await {
                abort(writer, &key).await;
                return Err(store_error(&key)(e));
            }
            let blob = interleave(recording, start..end);
            refs.push(ChunkRef {
                idx,
                // Fits: end - start <= chunk_samples, checked above.
                samples: (end - start) as u32,
                crc32c: crc32c::crc32c(&blob),
            });
            writer.put(Bytes::from(blob));
            // Interleaving runs on the async thread; a turn per chunk keeps other requests served.
            tokio::task::yield_now().await;
        }
        // `finish` aborts the upload itself when a part or the completion fails.
        writer.finish().await.map_err(store_error(&key))?;
        Ok(refs)
    }

    /// Reads the recording back in ranged gets of whole chunks (a few MiB each, the next one fetched
    /// while this one is checked), verifying each chunk's length and CRC-32C before its samples join the
    /// arrays, so the whole byte object and the arrays are never held at once. Any mismatch, a missing
    /// object or an object of the wrong size is [`BlobError::Corrupt`] naming the chunk and its bytes.
    pub async fn load_recording(
        &self,
        id: &RecordingId,
        rate: SampleRate,
        chunks: &[ChunkRef],
    ) -> Result<Recording, BlobError> {
        self.load_recording_with(id, rate, chunks, &[]).await
    }

    /// [`Self::load_recording`] of a recording whose samples also hold the `extras` channels.
    pub async fn load_recording_with(
        &self,
        id: &RecordingId,
        rate: SampleRate,
        chunks: &[ChunkRef],
        extras: &[Channel],
    ) -> Result<Recording, BlobError> {
        let frame = frame_bytes(extras.len());
        let corrupt = |chunk: u32, reason: String| BlobError::Corrupt {
            recording: id.clone(),
            chunk,
            reason,
        };
        let layout =
            ChunkLayout::new(chunks, frame).map_err(|(chunk, reason)| corrupt(chunk, reason))?;
        let key = self.recording_key(id);

        let meta = match self.store.head(&key).await {
            Ok(meta) => meta,
            Err(object_store::Error::NotFound { .. }) => {
                return Err(corrupt(0, format!("object {key} is missing")));
            }
            Err(e) => return Err(store_error(&key)(e)),
        };
        layout
            .check_size(meta.size)
            .map_err(|(chunk, reason)| corrupt(chunk, reason))?;

        let samples = usize::try_from(layout.samples).map_err(|_| {
            corrupt(
                0,
                format!("{} samples do not fit in memory", layout.samples),
            )
        })?;
        // x, y, z, then the extras in their order.
        let mut channels: Vec<Vec<f32>> = (0..3 + extras.len())
            .map(|_| Vec::with_capacity(samples))
            .collect();
        let windows = layout.windows(READ_WINDOW_BYTES);
        let store = &self.store;
        let key = &key;
        let mut fetched = futures_util::stream::iter(windows)
            .map(|window| async move {
                let got = store.get_range(key, window.bytes.clone()).await;
                (window, got)
            })
            .buffered(WINDOWS_IN_FLIGHT);
        while let Some((window, got)) = fetched.next().await {
            let got = got.map_err(store_error(key))?;
            let expected: Vec<(u32, u32, Range<u64>)> = window
                .chunks
                .map(|k| (chunks[k].idx, chunks[k].crc32c, layout.byte_range(k)))
                .collect();
            // Checked and split into channels on rayon's pool (both cores), so the async side only
            // waits, and the next window's read goes on meanwhile.
            let (back, checked) = tokio::sync::oneshot::channel();
            rayon::spawn(move || {
                let checked = decode_window(&got, &expected, frame, &mut channels);
                let _ = back.send((channels, checked));
            });
            let (returned, checked) = checked
                .await
                .map_err(|_| corrupt(0, "the decoding task stopped".into()))?;
            channels = returned;
            checked.map_err(|(chunk, reason)| corrupt(chunk, reason))?;
        }
        let mut channels = channels.into_iter();
        let (x, y, z) = (
            channels.next().unwrap_or_default(),
            channels.next().unwrap_or_default(),
            channels.next().unwrap_or_default(),
        );
        let extra: Vec<Vec<f32>> = channels.collect();
        let extras = extras.iter().copied().zip(extra).collect();
        Recording::new(rate, x, y, z)
            .and_then(|r| r.with_extras(extras))
            .map_err(|e| {
                let chunk = match &e {
                    RecordingError::NonFinite { index, .. } => {
                        layout.chunk_of_sample(*index as u64)
                    }
                    _ => 0,
                };
                corrupt(
                    chunk,
                    format!("checksums match but the samples are not a recording: {e}"),
                )
            })
    }

    /// Copies the raw bytes of one recording object to another store (a migration between a directory
    /// and a bucket), streamed through a multipart upload as [`Self::put_recording`] writes it; on any
    /// error the upload is aborted. A missing source is [`BlobError::ObjectStore`] (not found).
    pub async fn copy_recording_to(
        &self,
        id: &RecordingId,
        to: &BlobStore,
    ) -> Result<(), BlobError> {
        let from_key = self.recording_key(id);
        let to_key = to.recording_key(id);
        let got = self
            .store
            .get(&from_key)
            .await
            .map_err(store_error(&from_key))?;
        let mut source = got.into_stream();
        let upload = to
            .store
            .put_multipart(&to_key)
            .await
            .map_err(store_error(&to_key))?;
        let mut writer = WriteMultipart::new_with_chunk_size(upload, MIN_PART_BYTES);
        loop {
            let next = match source.try_next().await {
                Ok(next) => next,
                Err(e) => {
                    abort(writer, &to_key).await;
                    return Err(store_error(&from_key)(e));
                }
            };
            let Some(bytes) = next else { break };
            if let Err(e) = writer.wait_for_capacity(PARTS_IN_FLIGHT).await {
                abort(writer, &to_key).await;
                return Err(store_error(&to_key)(e));
            }
            writer.put(bytes);
        }
        writer.finish().await.map_err(store_error(&to_key))?;
        Ok(())
    }

    /// Deletes the recording's object and any segments of it still held; a missing one is Ok (the
    /// sweeper and a user may race).
    pub async fn delete_recording(&self, id: &RecordingId) -> Result<(), BlobError> {
        let key = self.recording_key(id);
        match self.store.delete(&key).await {
            Ok(()) | Err(object_store::Error::NotFound { .. }) => {}
            Err(e) => return Err(store_error(&key)(e)),
        }
        self.delete_segments(id).await
    }

    /// Recording objects last modified before `cutoff`, for the sweeper, which deletes those without a
    /// committed row. Keys under `recordings/` that are not a recording id as this service writes it are
    /// logged and skipped: deleting what it did not write is not the sweeper's business.
    pub async fn recordings_older_than(
        &self,
        cutoff: chrono::DateTime<chrono::Utc>,
    ) -> Result<Vec<RecordingId>, BlobError> {
        let dir = self.prefix.clone().join("recordings");
        let mut listing = self.store.list(Some(&dir));
        let mut old = Vec::new();
        while let Some(meta) = listing.try_next().await.map_err(store_error(&dir))? {
            if meta.last_modified >= cutoff {
                continue;
            }
            let parts: Vec<_> = meta
                .location
                .prefix_match(&dir)
                .map(|parts| parts.collect())
                .unwrap_or_default();
            let id = match parts.as_slice() {
                [name] => name
                    .as_ref()
                    .parse::<RecordingId>()
                    .ok()
                    // Only the canonical spelling: another would name an object other than the id's key.
                    .filter(|id| id.as_str() == name.as_ref()),
                _ => None,
            };
            match id {
                Some(id) => old.push(id),
                None => tracing::warn!(
                    key = %meta.location,
                    store = %self.description,
                    "an object under recordings/ that is not a recording id; left alone"
                ),
            }
        }
        Ok(old)
    }

    /// Reachability probe for /readyz: one listing of the prefix (one request on S3, one directory read
    /// on disk) within 2 s, and for a directory that it exists. It proves the store answers and lets this
    /// service list; not that a write would succeed (a disk that is full still lists).
    pub async fn ready(&self) -> Result<(), BlobError> {
        if let Some(root) = &self.local_root {
            match tokio::fs::metadata(root).await {
                Ok(meta) if meta.is_dir() => {}
                Ok(_) => {
                    return Err(BlobError::Io {
                        path: root.clone(),
                        source: std::io::Error::other("not a directory"),
                    });
                }
                Err(source) => {
                    return Err(BlobError::Io {
                        path: root.clone(),
                        source,
                    });
                }
            }
        }
        match tokio::time::timeout(
            READY_TIMEOUT,
            self.store.list_with_delimiter(Some(&self.prefix)),
        )
        .await
        {
            Ok(Ok(_)) => Ok(()),
            Ok(Err(e)) => Err(store_error(&self.prefix)(e)),
            Err(_) => Err(BlobError::Timeout {
                operation: "listing",
                store: self.description.clone(),
                after: READY_TIMEOUT,
            }),
        }
    }

    /// `<prefix>/recordings/<id>`.
    fn recording_key(&self, id: &RecordingId) -> Path {
        self.prefix.clone().join("recordings").join(id.as_str())
    }
}

/// Where each chunk of a recording object lies, from the refs the database holds.
/// One ranged get's bytes: each chunk's CRC-32C checked (`expected`: index, CRC, byte range in the
/// object) beside the samples appended to `channels` (one channel per thread), whole frames of `frame`
/// bytes, x, y, z then the extras. The error names the chunk.
fn decode_window(
    got: &[u8],
    expected: &[(u32, u32, Range<u64>)],
    frame: usize,
    channels: &mut [Vec<f32>],
) -> Result<(), (u32, String)> {
    let base = expected.first().map_or(0, |(_, _, r)| r.start);
    let check = || {
        expected.iter().try_for_each(|(idx, want, range)| {
            let (start, end) = ((range.start - base) as usize, (range.end - base) as usize);
            let Some(bytes) = got.get(start..end) else {
                return Err((
                    *idx,
                    format!(
                        "bytes {}..{}: the store returned {} of its {} bytes",
                        range.start,
                        range.end,
                        got.len().saturating_sub(start),
                        end - start
                    ),
                ));
            };
            let crc = crc32c::crc32c(bytes);
            if crc == *want {
                Ok(())
            } else {
                Err((
                    *idx,
                    format!(
                        "bytes {}..{}: CRC-32C {crc:08x}, recorded {want:08x}",
                        range.start, range.end
                    ),
                ))
            }
        })
    };
    let end = expected
        .last()
        .map_or(0, |(_, _, r)| (r.end - base) as usize);
    let frames = got.get(..end).unwrap_or(got);
    let split = || {
        channels
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, samples)| {
                samples.extend(frames.chunks_exact(frame).map(|f| {
                    let b = f.get(4 * c..4 * c + 4).unwrap_or(&[0; 4]);
                    f32::from_le_bytes([b[0], b[1], b[2], b[3]])
                }));
            })
    };
    let (checked, ()) = rayon::join(check, split);
    checked
}

struct ChunkLayout {
    /// Byte offset of chunk k's start; one more entry, the object's expected size.
    starts: Vec<u64>,
    samples: u64,
    /// Bytes of one sample (all channels).
    frame_bytes: u64,
}

/// Chunks fetched by one ranged get.
struct Window {
    chunks: Range<usize>,
    bytes: Range<u64>,
}

impl ChunkLayout {
    /// Refuses refs that cannot describe an object: none, out of order, or an empty chunk.
    fn new(chunks: &[ChunkRef], frame_bytes: usize) -> Result<Self, (u32, String)> {
        if chunks.is_empty() {
            return Err((
                0,
                "no chunk refs: a recording has at least one sample".into(),
            ));
        }
        let mut starts = Vec::with_capacity(chunks.len() + 1);
        let mut offset = 0u64;
        for (position, chunk) in chunks.iter().enumerate() {
            if usize::try_from(chunk.idx).ok() != Some(position) {
                return Err((
                    chunk.idx,
                    format!(
                        "chunk refs out of order: position {position} holds chunk {}",
                        chunk.idx
                    ),
                ));
            }
            if chunk.samples == 0 {
                return Err((chunk.idx, "recorded with 0 samples".into()));
            }
            starts.push(offset);
            offset += u64::from(chunk.samples) * frame_bytes as u64;
        }
        starts.push(offset);
        Ok(Self {
            starts,
            samples: offset / frame_bytes as u64,
            frame_bytes: frame_bytes as u64,
        })
    }

    fn chunk_count(&self) -> usize {
        self.starts.len() - 1
    }

    fn byte_range(&self, k: usize) -> Range<u64> {
        self.starts[k]..self.starts[k + 1]
    }

    /// The chunk holding byte `offset` (the last one for an offset past the end).
    fn chunk_of_byte(&self, offset: u64) -> u32 {
        let k = self
            .starts
            .partition_point(|&s| s <= offset)
            .saturating_sub(1);
        // Fits: refs carry u32 indices, so there are at most u32::MAX + 1 chunks.
        k.min(self.chunk_count() - 1) as u32
    }

    fn chunk_of_sample(&self, sample: u64) -> u32 {
        self.chunk_of_byte(sample * self.frame_bytes)
    }

    /// An object of `size` bytes holds exactly these chunks, or: which chunk is short, or that there is a
    /// tail past the last one.
    fn check_size(&self, size: u64) -> Result<(), (u32, String)> {
        let expected = self.starts[self.chunk_count()];
        if size == expected {
            return Ok(());
        }
        let chunk = self.chunk_of_byte(size);
        let range = self.byte_range(chunk as usize);
        let reason = if size < expected {
            format!(
                "bytes {}..{}: the object ends at byte {size} (its chunks need {expected})",
                range.start, range.end
            )
        } else {
            format!(
                "bytes {}..{} are the last chunk, but the object has {size} bytes ({} too many)",
                range.start,
                range.end,
                size - expected
            )
        };
        Err((chunk, reason))
    }

    /// Consecutive runs of whole chunks of at least `min_bytes` each (the last one less).
    fn windows(&self, min_bytes: usize) -> Vec<Window> {
        let mut windows = Vec::new();
        let mut first = 0;
        for k in 0..self.chunk_count() {
            let end = k + 1;
            if self.starts[end] - self.starts[first] >= min_bytes as u64
                || end == self.chunk_count()
            {
                windows.push(Window {
                    chunks: first..end,
                    bytes: self.starts[first]..self.starts[end],
                });
                first = end;
            }
        }
        windows
    }
}

/// Samples `range` as f32 LE, `x y z` per sample, then any extra channels in their order.
fn interleave(recording: &Recording, range: Range<usize>) -> Vec<u8> {
    let axes = recording.axes();
    let extras = recording.extras();
    let mut blob = Vec::with_capacity(range.len() * frame_bytes(extras.len()));
    for k in range {
        for v in [axes.x[k], axes.y[k], axes.z[k]] {
            blob.extend_from_slice(&v.to_le_bytes());
        }
        for (_, v) in extras {
            blob.extend_from_slice(&v[k].to_le_bytes());
        }
    }
    blob
}

/// Tags an object store error with the key it concerns.
pub(super) fn store_error(key: &Path) -> impl FnOnce(object_store::Error) -> BlobError + '_ {
    move |source| BlobError::ObjectStore {
        key: key.to_string(),
        source,
    }
}

/// Aborts a failed upload; a failure to abort is logged, and the caller reports the error that caused it.
async fn abort(writer: WriteMultipart, key: &Path) {
    if let Err(e) = writer.abort().await {
        tracing::warn!(key = %key, error = %e, "aborting a multipart upload failed; its parts stay until a lifecycle rule removes them");
    }
}

/// `scheme://user:password@host/…` without `user:password@`, for messages and logs.
fn redact_userinfo(url: &str) -> String {
    let Some((scheme, rest)) = url.split_once("://") else {
        return url.to_owned();
    };
    let authority_end = rest.find(['/', '?', '#']).unwrap_or(rest.len());
    match rest[..authority_end].rfind('@') {
        Some(at) => format!("{scheme}://***@{}", &rest[at + 1..]),
        None => url.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::str::FromStr;

    fn file_store(dir: &std::path::Path) -> BlobStore {
        BlobStore::from_url(&BlobStore::default_url(dir)).unwrap()
    }

    /// The object's file on disk (a file store's root is `<dir>/blobs`).
    fn object_file(dir: &std::path::Path, id: &RecordingId) -> PathBuf {
        dir.join("blobs").join("recordings").join(id.as_str())
    }

    /// `n` samples with awkward values (negative zero, subnormals, extremes) so a bit-exact round trip
    /// means something.
    fn recording(n: usize) -> Recording {
        let special = [
            0.0f32,
            -0.0,
            f32::MIN_POSITIVE,
            f32::MIN_POSITIVE / 4.0,
            f32::MAX,
            f32::MIN,
            9.81,
        ];
        let value = |k: usize, axis: u32| {
            let h = (k as u32)
                .wrapping_mul(2_654_435_761)
                .wrapping_add(axis * 97);
            if h.is_multiple_of(5) {
                special[(h as usize / 5) % special.len()]
            } else {
                (h as f32 / u32::MAX as f32 - 0.5) * 40.0
            }
        };
        let axis = |a| (0..n).map(|k| value(k, a)).collect::<Vec<_>>();
        Recording::new(SampleRate::new(1000.0).unwrap(), axis(0), axis(1), axis(2)).unwrap()
    }

    fn bits(r: &Recording) -> [Vec<u32>; 3] {
        let a = r.axes();
        [&a.x, &a.y, &a.z].map(|v| v.iter().map(|f| f.to_bits()).collect())
    }

    fn rate() -> SampleRate {
        SampleRate::new(1000.0).unwrap()
    }

    async fn round_trip(n: usize, chunk_samples: usize) {
        let dir = tempfile::tempdir().unwrap();
        let blobs = file_store(dir.path());
        let id = RecordingId::new();
        let original = recording(n);
        let refs = blobs
            .put_recording(&id, &original, chunk_samples)
            .await
            .unwrap();

        assert_eq!(refs.len(), n.div_ceil(chunk_samples));
        let bytes = std::fs::read(object_file(dir.path(), &id)).unwrap();
        assert_eq!(bytes.len(), n * 12);
        // The documented layout: x0 y0 z0 x1 … as f32 LE.
        let axes = original.axes();
        assert_eq!(bytes[0..4], axes.x[0].to_le_bytes());
        assert_eq!(bytes[4..8], axes.y[0].to_le_bytes());
        assert_eq!(bytes[8..12], axes.z[0].to_le_bytes());
        let mut start = 0;
        for (k, r) in refs.iter().enumerate() {
            assert_eq!(r.idx as usize, k);
            assert_eq!(r.samples as usize, chunk_samples.min(n - k * chunk_samples));
            let end = start + r.samples as usize * 12;
            assert_eq!(r.crc32c, crc32c::crc32c(&bytes[start..end]));
            start = end;
        }

        let loaded = blobs.load_recording(&id, rate(), &refs).await.unwrap();
        assert_eq!(loaded.len(), n);
        assert_eq!(bits(&loaded), bits(&original));
        assert_eq!(loaded.rate(), rate());
    }

    #[tokio::test]
    async fn round_trip_with_a_short_last_chunk_is_bit_exact() {
        round_trip(1000, 300).await;
    }

    #[tokio::test]
    async fn round_trip_of_fewer_samples_than_one_chunk_is_bit_exact() {
        round_trip(7, super::super::recordings::CHUNK_SAMPLES).await;
    }

    #[tokio::test]
    async fn round_trip_over_several_multipart_parts_and_read_windows_is_bit_exact() {
        // 1000-sample chunks are 12 000 bytes, so a part is 437 chunks (5.24 MB): three parts, and read
        // windows of 700 chunks that end neither on a part nor on the object's end.
        round_trip(1_000_003, 1000).await;
    }

    #[tokio::test]
    async fn a_flipped_byte_is_corrupt_naming_its_chunk() {
        let (n, chunk_samples) = (1000, 300);
        let chunk_bytes = chunk_samples * 12;
        let dir = tempfile::tempdir().unwrap();
        let blobs = file_store(dir.path());
        let original = recording(n);
        for offset in [
            0,
            5,
            chunk_bytes - 1,
            chunk_bytes,
            2 * chunk_bytes + 17,
            n * 12 - 1,
        ] {
            let id = RecordingId::new();
            let refs = blobs
                .put_recording(&id, &original, chunk_samples)
                .await
                .unwrap();
            let path = object_file(dir.path(), &id);
            let mut bytes = std::fs::read(&path).unwrap();
            bytes[offset] ^= 0x10;
            std::fs::write(&path, &bytes).unwrap();

            let expected_chunk = (offset / chunk_bytes) as u32;
            let chunk_start = expected_chunk as usize * chunk_bytes;
            let chunk_end = (chunk_start + chunk_bytes).min(n * 12);
            match blobs.load_recording(&id, rate(), &refs).await {
                Err(BlobError::Corrupt {
                    recording,
                    chunk,
                    reason,
                }) => {
                    assert_eq!(recording, id);
                    assert_eq!(chunk, expected_chunk, "byte {offset}: {reason}");
                    assert!(
                        reason.contains(&format!("bytes {chunk_start}..{chunk_end}")),
                        "{reason}"
                    );
                    assert!(reason.contains("CRC-32C"), "{reason}");
                }
                other => panic!("byte {offset}: {other:?}"),
            }
        }
    }

    #[tokio::test]
    async fn a_truncated_lengthened_or_missing_object_is_corrupt() {
        let (n, chunk_samples) = (1000, 300);
        let chunk_bytes = chunk_samples * 12;
        let dir = tempfile::tempdir().unwrap();
        let blobs = file_store(dir.path());
        let original = recording(n);
        let last = n.div_ceil(chunk_samples) - 1;
        for len in [
            0,
            13,
            chunk_bytes + 100,
            2 * chunk_bytes + 5,
            n * 12 - 1,
            n * 12 + 3,
        ] {
            // The first chunk the new length cuts into; a tail past the end is the last chunk's.
            let expected_chunk = (len / chunk_bytes).min(last) as u32;
            let id = RecordingId::new();
            let refs = blobs
                .put_recording(&id, &original, chunk_samples)
                .await
                .unwrap();
            let path = object_file(dir.path(), &id);
            let mut bytes = std::fs::read(&path).unwrap();
            bytes.resize(len, 0);
            std::fs::write(&path, &bytes).unwrap();
            match blobs.load_recording(&id, rate(), &refs).await {
                Err(BlobError::Corrupt { chunk, reason, .. }) => {
                    assert_eq!(chunk, expected_chunk, "length {len}: {reason}");
                    assert!(reason.contains(&len.to_string()), "{reason}");
                }
                other => panic!("length {len}: {other:?}"),
            }
        }

        let id = RecordingId::new();
        let refs = blobs
            .put_recording(&id, &original, chunk_samples)
            .await
            .unwrap();
        std::fs::remove_file(object_file(dir.path(), &id)).unwrap();
        match blobs.load_recording(&id, rate(), &refs).await {
            Err(BlobError::Corrupt {
                chunk: 0, reason, ..
            }) => {
                assert!(reason.contains("missing"), "{reason}")
            }
            other => panic!("{other:?}"),
        }
    }

    #[tokio::test]
    async fn refs_that_do_not_fit_are_corrupt() {
        let dir = tempfile::tempdir().unwrap();
        let blobs = file_store(dir.path());
        let id = RecordingId::new();
        let mut refs = blobs
            .put_recording(&id, &recording(1000), 300)
            .await
            .unwrap();
        assert!(matches!(
            blobs.load_recording(&id, rate(), &[]).await,
            Err(BlobError::Corrupt { chunk: 0, .. })
        ));
        refs.swap(1, 2);
        assert!(matches!(
            blobs.load_recording(&id, rate(), &refs).await,
            Err(BlobError::Corrupt { chunk: 2, .. })
        ));
    }

    #[tokio::test]
    async fn put_refuses_zero_chunk_samples() {
        let dir = tempfile::tempdir().unwrap();
        let blobs = file_store(dir.path());
        let err = blobs
            .put_recording(&RecordingId::new(), &recording(10), 0)
            .await
            .unwrap_err();
        assert!(matches!(
            err,
            BlobError::ChunkSamples {
                chunk_samples: 0,
                samples: 10
            }
        ));
    }

    #[test]
    fn from_url_refuses_other_schemes_and_relative_paths_saying_what_it_takes() {
        for (url, expected) in [
            ("http://example.com/blobs", "scheme http"),
            ("https://bucket.s3.amazonaws.com/x", "scheme https"),
            ("data/blobs", "not a URL"),
            ("file://data/blobs", "absolute"),
            ("file:data/blobs", "absolute"),
            ("file:///tmp/blobs?x=1", "no query"),
            ("s3:///prefix", "no bucket"),
        ] {
            let err = BlobStore::from_url(url).unwrap_err();
            let message = err.to_string();
            assert!(
                matches!(err, BlobError::InvalidUrl { .. }),
                "{url}: {err:?}"
            );
            assert!(message.contains(expected), "{url}: {message}");
        }
        for url in ["http://example.com/blobs", "data/blobs", "ftp://host/dir"] {
            let message = BlobStore::from_url(url).unwrap_err().to_string();
            assert!(
                message.contains("file:///") && message.contains("s3://"),
                "{url}: {message}"
            );
        }
    }

    #[test]
    fn credentials_in_an_s3_url_are_refused_and_not_repeated() {
        let err = BlobStore::from_url("s3://AKID:hunter2@bucket/prefix").unwrap_err();
        let message = err.to_string();
        assert!(message.contains("AWS_SECRET_ACCESS_KEY"), "{message}");
        assert!(
            !message.contains("hunter2") && !message.contains("AKID"),
            "{message}"
        );
    }

    #[test]
    fn an_s3_url_builds_without_network() {
        let blobs = BlobStore::from_url_with("s3://spinedose-test/some/prefix", || {
            AmazonS3Builder::new()
                .with_endpoint("http://127.0.0.1:9000")
                .with_allow_http(true)
                .with_region("eu-central-1")
                .with_access_key_id("AKIDEXAMPLE")
                .with_secret_access_key("wJalrXUtnFEMI")
        })
        .unwrap();
        assert_eq!(
            blobs.describe(),
            "s3://spinedose-test/some/prefix at http://127.0.0.1:9000"
        );
        for shown in [blobs.describe().to_owned(), format!("{blobs:?}")] {
            assert!(
                !shown.contains("wJalrXUtnFEMI") && !shown.contains("AKIDEXAMPLE"),
                "{shown}"
            );
        }
        let id = RecordingId::from_str("0190f7a1-3c4d-7e5f-8a9b-0c1d2e3f4a5b").unwrap();
        assert_eq!(
            blobs.recording_key(&id).as_ref(),
            "some/prefix/recordings/0190f7a1-3c4d-7e5f-8a9b-0c1d2e3f4a5b"
        );

        let bare = BlobStore::from_url_with("s3://bucket", AmazonS3Builder::new).unwrap();
        assert_eq!(bare.describe(), "s3://bucket/");
        assert_eq!(bare.recording_key(&id).as_ref(), format!("recordings/{id}"));
    }

    #[test]
    fn a_file_url_creates_its_directory_and_the_default_url_is_absolute() {
        let dir = tempfile::tempdir().unwrap();
        let url = BlobStore::default_url(&dir.path().join("with space"));
        assert!(url.starts_with("file:///"), "{url}");
        assert!(url.ends_with("/with%20space/blobs"), "{url}");
        let blobs = BlobStore::from_url(&url).unwrap();
        assert!(dir.path().join("with space").join("blobs").is_dir());
        assert_eq!(blobs.describe(), url);

        let relative = BlobStore::default_url(std::path::Path::new("data"));
        let cwd = std::env::current_dir().unwrap();
        assert_eq!(
            relative,
            url::Url::from_file_path(cwd.join("data").join("blobs"))
                .unwrap()
                .to_string()
        );
    }

    #[tokio::test]
    async fn recordings_older_than_finds_objects_written_before_the_cutoff_only() {
        let dir = tempfile::tempdir().unwrap();
        let blobs = file_store(dir.path());
        let (old, new) = (RecordingId::new(), RecordingId::new());
        blobs.put_recording(&old, &recording(10), 4).await.unwrap();
        // Objects under recordings/ that are not ids as this service writes them: skipped.
        let upper = old.as_str().to_uppercase();
        for name in ["not-an-id", upper.as_str()] {
            std::fs::write(dir.path().join("blobs/recordings").join(name), b"x").unwrap();
        }
        // File times are coarse (a kernel tick): leave a gap, and take the cutoff between the two objects'
        // own times rather than from this process's clock.
        tokio::time::sleep(Duration::from_millis(50)).await;
        blobs.put_recording(&new, &recording(10), 4).await.unwrap();
        let time = |id: &RecordingId| {
            let blobs = blobs.clone();
            let key = blobs.recording_key(id);
            async move { blobs.store.head(&key).await.unwrap().last_modified }
        };
        let (t_old, t_new) = (time(&old).await, time(&new).await);
        assert!(t_old < t_new);
        let cutoff = t_old + (t_new - t_old) / 2;

        assert_eq!(
            blobs.recordings_older_than(cutoff).await.unwrap(),
            vec![old.clone()]
        );
        let mut all = blobs
            .recordings_older_than(t_new + chrono::Duration::seconds(1))
            .await
            .unwrap();
        all.sort();
        let mut expected = vec![old, new];
        expected.sort();
        assert_eq!(all, expected);
    }

    #[tokio::test]
    async fn deleting_removes_the_object_and_a_missing_one_is_ok() {
        let dir = tempfile::tempdir().unwrap();
        let blobs = file_store(dir.path());
        blobs.delete_recording(&RecordingId::new()).await.unwrap();
        let id = RecordingId::new();
        blobs.put_recording(&id, &recording(10), 4).await.unwrap();
        blobs.delete_recording(&id).await.unwrap();
        assert!(!object_file(dir.path(), &id).exists());
        blobs.delete_recording(&id).await.unwrap();
    }

    #[tokio::test]
    async fn copy_between_file_stores_gives_identical_bytes() {
        let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let (from, to) = (file_store(a.path()), file_store(b.path()));
        let id = RecordingId::new();
        // 12 MB: several parts of the copy's upload.
        let refs = from
            .put_recording(&id, &recording(1_000_003), 4096)
            .await
            .unwrap();
        from.copy_recording_to(&id, &to).await.unwrap();
        assert_eq!(
            std::fs::read(object_file(a.path(), &id)).unwrap(),
            std::fs::read(object_file(b.path(), &id)).unwrap()
        );
        to.load_recording(&id, rate(), &refs).await.unwrap();

        let missing = from.copy_recording_to(&RecordingId::new(), &to).await;
        assert!(
            matches!(
                missing,
                Err(BlobError::ObjectStore {
                    source: object_store::Error::NotFound { .. },
                    ..
                })
            ),
            "{missing:?}"
        );
    }

    #[tokio::test]
    async fn ready_answers_for_a_directory_and_fails_once_it_is_gone() {
        let dir = tempfile::tempdir().unwrap();
        let blobs = file_store(dir.path());
        blobs.ready().await.unwrap();
        std::fs::remove_dir_all(dir.path().join("blobs")).unwrap();
        assert!(matches!(blobs.ready().await, Err(BlobError::Io { .. })));
    }

    /// Handlers and workers hold these futures across awaits on a multi-threaded runtime.
    #[test]
    fn the_futures_are_send() {
        fn send<T: Send>(_: &T) {}
        let blobs = BlobStore::from_url_with("s3://bucket", AmazonS3Builder::new).unwrap();
        let id = RecordingId::new();
        let r = recording(1);
        send(&blobs.put_recording(&id, &r, 1));
        send(&blobs.load_recording(&id, rate(), &[]));
        send(&blobs.copy_recording_to(&id, &blobs));
        send(&blobs.delete_recording(&id));
        send(&blobs.recordings_older_than(chrono::Utc::now()));
        send(&blobs.ready());
    }

    /// The check value of CRC-32C (Castagnoli), RFC 3720 B.4 / the CRC catalogue: not CRC-32 (IEEE).
    #[test]
    fn the_checksum_is_crc32c() {
        assert_eq!(crc32c::crc32c(b"123456789"), 0xE306_9283);
    }

    #[test]
    fn userinfo_is_redacted() {
        assert_eq!(redact_userinfo("s3://k:s@b/p"), "s3://***@b/p");
        assert_eq!(redact_userinfo("http://h:9000/a@b"), "http://h:9000/a@b");
        assert_eq!(redact_userinfo("no scheme"), "no scheme");
    }
}
