//! `POST /api/v1/recordings` streams the body (or the multipart `file` part) into the decoder (see
//! [`super::upload`]) and stores the recording in chunks in one write transaction. `DELETE` refuses (409)
//! while assessments refer to the recording: their reports would lose their input.

use super::auth::Tenant;
use super::content_encoding::{self, Coding, Outcome, Stopped};
use super::error::{ApiError, Missing, Problem, ResultExt};
use super::json_body::ApiJson;
use super::query::{ApiQuery, page_limit};
use super::upload::Feeder;
use super::{ApiContext, Page};
use crate::ids::RecordingId;
use crate::jobs::Status;
use crate::store::assessments::{AssessmentFilter, AssessmentKind};
use crate::store::operators::{ExternalId, MAX_EXTERNAL_ID_CHARS as MAX_LABEL_CHARS};
use crate::store::recordings::{
    Deleted, Idempotency, Inserted, Labels, RecordingFilter, RecordingMeta, RecordingStatus,
};
use crate::timestamp::Timestamp;
use axum::Json;
use axum::extract::{FromRequest, Multipart, Path, Request, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use futures_util::StreamExt;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use spinedose_core::ingest::{AxisMap, Format, IngestOptions, SourceInfo, Units, WavChannels};
use spinedose_core::{SampleRate, Warning, Xyz};
use std::str::FromStr;
use utoipa::{IntoParams, ToSchema};

/// Decoding options and labels of an upload (query string).
#[derive(Debug, Default, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct UploadQuery {
    /// `csv`, `json`, `raw-f32le` or `wav`; inferred from the content type or file name when absent.
    #[param(value_type = Option<Format>)]
    pub format: Option<String>,
    /// `m/s2`, `g` or `mg`; inferred from the header or defaulting to m/s². Units that contradict the
    /// file's own (a `_g` header, a `# units=` comment, JSON `units`) are refused (`units_conflict`).
    #[param(value_type = Option<Units>)]
    pub units: Option<String>,
    /// Read the samples in `units` even where the file names others; the report warns
    /// `units_overridden`.
    #[serde(default)]
    pub units_override: bool,
    /// Required for raw-f32le and for CSV without a time column; above 0, at most 100 000 Hz.
    #[param(exclusive_minimum = 0, maximum = 100000)]
    pub sample_rate_hz: Option<f64>,
    /// Axis mapping to ISO basicentric axes, e.g. `x=-y,y=x,z=z`.
    pub axis_map: Option<String>,
    /// WAV calibration in m/s² per sample unit: one value, or one per channel comma-separated
    /// (`0.001,0.001,0.002`). Required for integer PCM WAV; float WAV is in `units` without it.
    pub scale_ms2_per_unit: Option<String>,
    /// What each WAV channel holds, in the file's order, comma-separated: `x`, `y`, `z` (or `seat_x`,
    /// `seat_y`, `seat_z`) each once, `floor_x` … `head_z`, or `-` for an unused channel (`z,x,y`,
    /// `-,x,y,z`). Without it channels 1–3 are x, y, z.
    pub channels: Option<String>,
    /// Resample a recording with irregular timestamps instead of refusing it.
    #[serde(default)]
    pub resample_irregular: bool,
    /// Open an appendable recording instead: the body (possibly empty) is its segment 0, more follow
    /// with `PUT /api/v1/recordings/{id}/segments/{seq}`, and `POST …/close` completes it. Its format must
    /// be known now (`format`, `file_name` or the content type); multipart is not taken.
    #[serde(default)]
    pub open: bool,
    /// The file's name (its extension may tell the format); a label.
    #[param(max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub file_name: Option<String>,
    /// The operator's `external_id`: 1 to 200 characters, no control characters.
    #[param(
        min_length = 1,
        max_length = 200,
        pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$"
    )]
    pub operator_id: Option<String>,
    /// A label: at most 200 characters, no control characters.
    #[param(max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub vehicle_id: Option<String>,
    /// When it was measured (RFC 3339 names the operator's day); a label.
    #[param(max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub measured_at: Option<String>,
}

fn query_value<T: FromStr>(field: &str, value: Option<&str>) -> Result<Option<T>, ApiError>
where
    T::Err: std::fmt::Display,
{
    value
        .map(|v| {
            v.parse::<T>().map_err(|e| ApiError::InvalidQuery {
                field: field.to_owned(),
                detail: format!("{field}: {e}"),
            })
        })
        .transpose()
}

impl UploadQuery {
    /// The decoder's options (the same type `spinedose analyze` fills from its flags).
    pub(super) fn ingest_options(
        &self,
        size_hint_bytes: Option<u64>,
    ) -> Result<IngestOptions, ApiError> {
        Ok(IngestOptions {
            format: query_value::<Format>("format", self.format.as_deref())?,
            file_name: self.file_name.clone(),
            units: query_value::<Units>("units", self.units.as_deref())?,
            units_override: self.units_override,
            sample_rate: self
                .sample_rate_hz
                .map(SampleRate::new)
                .transpose()
                .map_err(|e| ApiError::InvalidQuery {
                    field: "sample_rate_hz".into(),
                    detail: format!("sample_rate_hz: {e}"),
                })?,
            axis_map: query_value::<AxisMap>("axis_map", self.axis_map.as_deref())?
                .unwrap_or_default(),
            resample_irregular: self.resample_irregular,
            size_hint_bytes,
            scale_ms2_per_unit: self.scales()?,
            wav_channels: query_value::<WavChannels>("channels", self.channels.as_deref())?,
        })
    }

    /// `scale_ms2_per_unit` as a list of finite numbers (empty when absent).
    fn scales(&self) -> Result<Vec<f64>, ApiError> {
        let Some(text) = self.scale_ms2_per_unit.as_deref() else {
            return Ok(Vec::new());
        };
        text.split(',')
            .map(|v| match v.trim().parse::<f64>() {
                Ok(s) if s.is_finite() && s != 0.0 => Ok(s),
                _ => Err(ApiError::InvalidQuery {
                    field: "scale_ms2_per_unit".into(),
                    detail: format!(
                        "scale_ms2_per_unit: {v:?} is not a finite non-zero number (one value, or one per \
                         channel separated by commas)"
                    ),
                }),
            })
            .collect()
    }

    pub(super) fn check_labels(&self) -> Result<(), ApiError> {
        check_label("operator_id", self.operator_id.as_deref())?;
        check_label("vehicle_id", self.vehicle_id.as_deref())?;
        check_label("measured_at", self.measured_at.as_deref())?;
        check_label("file_name", self.file_name.as_deref())
    }

    pub(super) fn labels(&self) -> Labels {
        Labels::new(
            self.operator_id.clone(),
            self.vehicle_id.clone(),
            self.measured_at.clone(),
        )
    }
}

/// What the service stored.
#[derive(Clone, Debug, Serialize, ToSchema)]
pub struct RecordingSummary {
    pub id: RecordingId,
    pub created_at: Timestamp,
    #[serde(flatten)]
    pub labels: Labels,
    pub file_name: Option<String>,
    pub format: Format,
    pub units: Units,
    pub sample_rate_hz: f64,
    pub samples: u64,
    pub duration_s: f64,
    /// Mean per axis in m/s² as decoded (≈ 9.81 on z for a DC-coupled sensor: the detected gravity).
    #[schema(value_type = spinedose_core::Xyz<f64>)]
    pub detected_gravity_ms2: Xyz<f64>,
    pub warnings: Vec<Warning>,
    /// The channels held: the seat's `x`, `y`, `z`, then any floor and head channels (`floor_z`,
    /// `head_x`, …) in the documented order.
    pub channels: Vec<String>,
    /// What the decoder learnt about the source (time column, start time, columns, …).
    pub source: SourceInfo,
    /// SHA-256 (hex) of the uploaded file's bytes (the `file` part of a multipart upload), so whoever holds
    /// the file can check that this recording is that file; `null` for recordings stored before it was kept.
    #[schema(pattern = "^[0-9a-f]{64}$")]
    pub content_sha256: Option<String>,
    /// `open` while an appendable recording takes segments (not assessable yet), `complete` once stored
    /// whole, `failed` when an idle close found its segments do not decode.
    pub status: RecordingStatus,
    /// Segments stored (an appendable recording; 0 for a file uploaded in one piece). While open, the
    /// next segment's number; `samples`, `duration_s` and the means are then running figures.
    pub segments: u64,
    /// Why the segments did not decode (status `failed`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub close_error: Option<String>,
}

impl From<RecordingMeta> for RecordingSummary {
    fn from(m: RecordingMeta) -> Self {
        Self {
            id: m.id,
            created_at: m.created_at,
            labels: m.labels,
            file_name: m.file_name,
            format: m.source.format,
            units: m.source.units,
            sample_rate_hz: m.sample_rate_hz,
            samples: m.samples,
            duration_s: m.duration_s,
            detected_gravity_ms2: m.mean_ms2,
            warnings: m.source.warnings.clone(),
            channels: ["x", "y", "z"]
                .map(String::from)
                .into_iter()
                .chain(m.source.extra_channels.iter().cloned())
                .collect(),
            source: m.source,
            content_sha256: m.content_sha256,
            status: m.status,
            segments: m.segments,
            close_error: m.close_error,
        }
    }
}

/// Labels sent as the multipart `metadata` part.
#[derive(Debug, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct UploadMetadata {
    #[schema(
        min_length = 1,
        max_length = 200,
        pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$"
    )]
    pub operator_id: Option<String>,
    #[schema(max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub vehicle_id: Option<String>,
    #[schema(max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub measured_at: Option<String>,
}

/// A file's bytes, unchanged.
// In the OpenAPI document only: a generated client then takes a file for a raw body, not text or a list of
// numbers.
#[derive(ToSchema)]
#[schema(value_type = String, format = Binary)]
pub struct FileBytes(#[allow(dead_code)] Vec<u8>);

/// A multipart upload: the file and, optionally, its labels.
// In the OpenAPI document only: the handler reads the parts as they stream.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct UploadForm {
    /// The recording; its part's content type or file name tells the format, as for a raw body.
    #[schema(value_type = String, format = Binary)]
    file: Vec<u8>,
    /// Labels as JSON; a label here overrides the same query parameter.
    #[schema(nullable = false)]
    metadata: Option<UploadMetadata>,
}

pub(super) fn format_for(content_type: &str) -> Option<Format> {
    match content_type {
        "text/csv" | "text/plain" | "text/tab-separated-values" => Some(Format::Csv),
        "application/json" => Some(Format::Json),
        "application/octet-stream" => Some(Format::RawF32Le),
        "audio/wav" | "audio/x-wav" | "audio/wave" | "audio/vnd.wave" => Some(Format::Wav),
        _ => None,
    }
}

fn too_large(ctx: &ApiContext) -> ApiError {
    ApiError::PayloadTooLarge {
        what: "upload",
        limit_bytes: ctx.config.max_upload_bytes() as u64,
    }
}

/// A failed read of the body: past the limit or corrupt when decompression stopped it, else `otherwise`
/// (the client's own failure, as the plain body's).
fn read_error(ctx: &ApiContext, outcome: &Outcome, otherwise: ApiError) -> ApiError {
    match outcome.stopped() {
        Some(Stopped::TooLarge) => too_large(ctx),
        Some(Stopped::Corrupt { coding, detail }) => ApiError::InvalidEncoding {
            coding: coding.name(),
            detail,
        },
        None => otherwise,
    }
}

/// The largest multipart `metadata` part: three labels of at most 200 characters need far less.
pub const MAX_METADATA_BYTES: usize = 64 * 1024;

/// The `metadata` part's text, read chunk by chunk and refused (413) past [`MAX_METADATA_BYTES`].
async fn metadata_text(
    ctx: &ApiContext,
    field: &mut axum::extract::multipart::Field<'_>,
) -> Result<String, ApiError> {
    let mut bytes = Vec::new();
    while let Some(chunk) = field.chunk().await.map_err(|e| multipart_error(ctx, e))? {
        if bytes.len() + chunk.len() > MAX_METADATA_BYTES {
            return Err(ApiError::PayloadTooLarge {
                what: "multipart metadata part",
                limit_bytes: MAX_METADATA_BYTES as u64,
            });
        }
        bytes.extend_from_slice(&chunk);
    }
    String::from_utf8(bytes).map_err(|e| ApiError::InvalidBody {
        field: Some("metadata".into()),
        detail: format!("metadata: not UTF-8: {e}"),
    })
}

/// A label: at most [`MAX_LABEL_CHARS`] characters, none of them a control character (422 naming it).
pub fn check_label(field: &str, value: Option<&str>) -> Result<(), ApiError> {
    let Some(v) = value else { return Ok(()) };
    let n = v.chars().count();
    if n > MAX_LABEL_CHARS {
        return Err(ApiError::InvalidLabel {
            field: field.to_owned(),
            detail: format!("{field}: must be at most {MAX_LABEL_CHARS} characters, got {n}"),
        });
    }
    if v.chars().any(char::is_control) {
        return Err(ApiError::InvalidLabel {
            field: field.to_owned(),
            detail: format!("{field}: must not contain control characters"),
        });
    }
    Ok(())
}

impl UploadMetadata {
    fn check_labels(&self) -> Result<(), ApiError> {
        check_label("operator_id", self.operator_id.as_deref())?;
        check_label("vehicle_id", self.vehicle_id.as_deref())?;
        check_label("measured_at", self.measured_at.as_deref())
    }
}

fn header_str(headers: &HeaderMap, name: impl header::AsHeaderName) -> Option<&str> {
    headers.get(name).and_then(|v| v.to_str().ok())
}

/// Upload a recording.
///
/// The body is the file (`text/csv`, `application/json`, `application/octet-stream` = raw f32 LE x,y,z,
/// `audio/wav` = WAV, also `audio/x-wav`, `audio/wave`) or
/// `multipart/form-data` with a `file` part and an optional `metadata` JSON part (labels). Decoding options
/// and labels are query parameters. With `Idempotency-Key`, a repeat of the same request returns the first
/// result; the same key with a different request is 422.
///
/// With `open=true` the recording is appendable instead: the body is its segment 0 (201 with `status:
/// open`), `PUT /api/v1/recordings/{id}/segments/{seq}` appends, `POST /api/v1/recordings/{id}/close`
/// completes it.
///
/// `Content-Encoding: gzip` or `zstd` (the whole body, multipart included) is decompressed as it arrives;
/// the upload limit applies to the decompressed bytes, so a body that inflates past it is a 413 however
/// small it was sent. A corrupt or truncated compressed body is a 400 `invalid_encoding`, another coding a
/// 415 `unsupported_encoding`; neither stores anything. The idempotency key compares the decompressed body.
#[utoipa::path(
    post, path = "/api/v1/recordings", tag = "recordings", operation_id = "upload_recording",
    params(
        UploadQuery,
        ("Idempotency-Key" = Option<String>, Header, min_length = 1, max_length = 255, pattern = r"^[!-~]+$", description = "Makes a retried upload return the first result (1–255 visible ASCII characters; anything else is a 400)"),
        ("Content-Encoding" = Option<content_encoding::UploadCoding>, Header, nullable = false, description = "`gzip` or `zstd` for a compressed body (decompressed as it arrives; the upload limit counts the decompressed bytes), or `identity`; any other coding is 415"),
    ),
    request_body(description = "The recording file, or multipart with `file` and `metadata`", content(
        (FileBytes = "text/csv"), (Object = "application/json"), (FileBytes = "application/octet-stream"),
        (FileBytes = "audio/wav"),
        (UploadForm = "multipart/form-data"),
    )),
    responses(
        (status = 201, description = "Stored", body = RecordingSummary,
         headers(("Location" = String, description = "Path of the recording"))),
        (status = 200, description = "A repeat of an idempotent upload", body = RecordingSummary),
        (status = 400, description = "Bad query parameter or multipart body, or a compressed body that is corrupt or cut short (`invalid_encoding`)", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 408, description = "The body stalled past the body idle timeout, or the upload took longer than the upload timeout", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "Larger than the upload limit (`payload_too_large`; for a compressed body, once decompressed), or a `metadata` part over 64 KiB", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Unsupported content type (`unsupported_media_type`) or `Content-Encoding` (`unsupported_encoding`, with `Accept-Encoding` listing the accepted ones)", body = Problem, content_type = "application/problem+json",
         headers(("Accept-Encoding" = String, description = "With `unsupported_encoding`: the codings accepted (`gzip, zstd, identity`)"))),
        (status = 422, description = "The file is not a valid recording (with code, line, column, field), or a label is too long or holds control characters", body = Problem, content_type = "application/problem+json"),
        (status = 429, description = "The tenant has as many uploads in progress as it may (see Retry-After)", body = Problem, content_type = "application/problem+json",
         headers(("Retry-After" = u32, description = "Seconds to wait"))),
        (status = 503, description = "The node has as many uploads in progress as it takes (see Retry-After)", body = Problem, content_type = "application/problem+json",
         headers(("Retry-After" = u32, description = "Seconds to wait"))),
        (status = 507, description = "No room to store it (disk, file-size limit or quota full); nothing stored before changed", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn upload(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    ApiQuery(q): ApiQuery<UploadQuery>,
    request: Request,
) -> Result<Response, ApiError> {
    // Held until the handler ends, however it ends (the deadline drops the upload's future with it).
    let _slot = ctx.uploads.acquire(&tenant)?;
    let deadline = ctx.config.upload_timeout();
    let received = async {
        if q.open {
            super::segments::open(&ctx, &tenant, q, request).await
        } else {
            receive(&ctx, &tenant, q, request).await
        }
    };
    match tokio::time::timeout(deadline, received).await {
        Ok(result) => result,
        Err(_) => Err(ApiError::RequestTimeout {
            detail: format!(
                "the upload took longer than {} s (the server's upload timeout)",
                deadline.as_secs_f64()
            ),
        }),
    }
}

/// The upload itself: decode while the body arrives, then store.
async fn receive(
    ctx: &ApiContext,
    tenant: &str,
    q: UploadQuery,
    request: Request,
) -> Result<Response, ApiError> {
    let ctx = ctx.clone();
    let limit = ctx.config.max_upload_bytes();
    let coding = Coding::of(request.headers())?;
    // The body from here on is the document: the decoder, the hash and the limit see decompressed bytes.
    let (request, outcome) = match coding {
        Some(coding) => {
            let (mut parts, body) = request.into_parts();
            let (body, outcome) = content_encoding::decompress(body, coding, limit);
            parts.headers.remove(header::CONTENT_ENCODING);
            (Request::from_parts(parts, body), outcome)
        }
        None => (request, Outcome::default()),
    };
    let headers = request.headers().clone();
    let content_length =
        header_str(&headers, header::CONTENT_LENGTH).and_then(|v| v.parse::<u64>().ok());
    if content_length.is_some_and(|len| len > limit as u64) {
        return Err(too_large(&ctx));
    }
    q.check_labels()?;
    let content_type = header_str(&headers, header::CONTENT_TYPE)
        .unwrap_or("")
        .to_owned();
    let mime = content_type
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    let idempotency_key = super::assessments::idempotency_key(&headers)?;
    super::tenant_limits::check_storage(&ctx, tenant, 0, idempotency_key.as_deref()).await?;
    let query_string = request.uri().query().unwrap_or("").to_owned();
    let mut labels = q.labels();
    // A compressed length says little of the document's (the decoders reserve memory from the hint).
    let mut options = q.ingest_options(content_length.filter(|_| coding.is_none()))?;

    let (decoded, body_sha, metadata_sha) = if mime == "multipart/form-data" {
        let mut multipart =
            Multipart::from_request(request, &ctx)
                .await
                .map_err(|e| ApiError::BadRequest {
                    detail: e.body_text(),
                })?;
        let mut result = None;
        let mut metadata_sha: Option<String> = None;
        while let Some(mut field) = multipart
            .next_field()
            .await
            .map_err(|e| read_error(&ctx, &outcome, multipart_error(&ctx, e)))?
        {
            match field.name() {
                Some("metadata") => {
                    if metadata_sha.is_some() {
                        return Err(second_part("metadata"));
                    }
                    let text = metadata_text(&ctx, &mut field)
                        .await
                        .map_err(|e| read_error(&ctx, &outcome, e))?;
                    metadata_sha = Some(hex::encode(Sha256::digest(text.as_bytes())));
                    let m: UploadMetadata =
                        serde_json::from_str(&text).map_err(|e| ApiError::InvalidBody {
                            field: Some("metadata".into()),
                            detail: format!("metadata: {e}"),
                        })?;
                    m.check_labels()?;
                    labels = Labels::new(
                        one_label("operator_id", m.operator_id, labels.operator_id)?,
                        one_label("vehicle_id", m.vehicle_id, labels.vehicle_id)?,
                        one_label("measured_at", m.measured_at, labels.measured_at)?,
                    );
                }
                Some("file") if result.is_some() => return Err(second_part("file")),
                Some("file") => {
                    if options.file_name.is_none() {
                        options.file_name = field.file_name().map(str::to_owned);
                        check_label("file_name", options.file_name.as_deref())?;
                    }
                    if options.format.is_none() {
                        let part_mime = field.content_type().unwrap_or("").to_ascii_lowercase();
                        options.format = format_for(&part_mime);
                    }
                    let mut feeder = Feeder::start(options.clone(), limit)?;
                    while let Some(chunk) = field
                        .chunk()
                        .await
                        .map_err(|e| read_error(&ctx, &outcome, multipart_error(&ctx, e)))?
                    {
                        if feeder.feed(chunk).await.is_err() {
                            return Err(too_large(&ctx));
                        }
                    }
                    result = Some(feeder.finish().await?);
                }
                _ => {}
            }
        }
        let (decoded, sha) = result.ok_or_else(|| ApiError::BadRequest {
            detail: "multipart upload without a `file` part".into(),
        })?;
        (decoded, sha, metadata_sha.unwrap_or_default())
    } else {
        let Some(inferred) = format_for(&mime) else {
            return Err(ApiError::UnsupportedMediaType(content_type));
        };
        // A file name's extension wins over the generic content type; an explicit format over both.
        if options.format.is_none() && options.file_name.is_none() {
            options.format = Some(inferred);
        }
        let mut feeder = Feeder::start(options.clone(), limit)?;
        let mut stream = request.into_body().into_data_stream();
        while let Some(chunk) = stream.next().await {
            let chunk = chunk.map_err(|e| {
                read_error(
                    &ctx,
                    &outcome,
                    ApiError::BadRequest {
                        detail: format!("reading the body: {e}"),
                    },
                )
            })?;
            if feeder.feed(chunk).await.is_err() {
                return Err(too_large(&ctx));
            }
        }
        let (decoded, sha) = feeder.finish().await?;
        (decoded, sha, String::new())
    };

    let samples = decoded.recording.len() as u64;
    super::tenant_limits::check_storage(&ctx, tenant, samples, idempotency_key.as_deref()).await?;
    ensure_operator(&ctx, tenant, labels.operator_id.as_deref()).await?;
    let idempotency = idempotency_key
        .map(|key| Idempotency::for_upload(key, &mime, &query_string, &body_sha, &metadata_sha));
    let meta = RecordingMeta::new(
        labels,
        options.file_name.clone(),
        &decoded.recording,
        decoded.source,
    )
    .with_content_sha256(body_sha);
    match ctx
        .store
        .insert_recording(tenant, &meta, &decoded.recording, idempotency.as_ref())
        .await?
    {
        Inserted::New => {
            tracing::info!(recording = %meta.id, samples = meta.samples, "recording stored");
            let id = meta.id.clone();
            Ok(with_location(StatusCode::CREATED, &id, meta.into()))
        }
        Inserted::Repeat(first) => {
            let id = first.id.clone();
            Ok(with_location(StatusCode::OK, &id, (*first).into()))
        }
        Inserted::KeyReused => Err(ApiError::IdempotencyKeyReused),
    }
}

/// A multipart upload takes one `file` and at most one `metadata` part: a second would be dropped silently.
fn second_part(name: &str) -> ApiError {
    ApiError::InvalidBody {
        field: Some(name.into()),
        detail: format!(
            "the multipart body has a second `{name}` part; send one recording (and one metadata part) per upload"
        ),
    }
}

/// A label given both in the metadata part and in the query string must agree: neither silently wins.
fn one_label(
    field: &str,
    metadata: Option<String>,
    query: Option<String>,
) -> Result<Option<String>, ApiError> {
    match (metadata, query) {
        (Some(m), Some(q)) if m != q => Err(ApiError::InvalidLabel {
            field: field.into(),
            detail: format!(
                "{field} is {m:?} in the metadata part but {q:?} in the query string; give it once"
            ),
        }),
        (m, q) => Ok(m.or(q)),
    }
}

/// An upload naming an unknown operator creates it (telematics systems do not pre-register).
pub(super) async fn ensure_operator(
    ctx: &ApiContext,
    tenant: &str,
    operator_id: Option<&str>,
) -> Result<(), ApiError> {
    let operator = operator_id
        .map(ExternalId::parse)
        .transpose()
        .map_err(|e| ApiError::InvalidLabel {
            field: "operator_id".into(),
            detail: format!("operator_id: {e}"),
        })?;
    if let Some(external_id) = &operator {
        ctx.store.ensure_operator(tenant, external_id).await?;
    }
    Ok(())
}

fn multipart_error(ctx: &ApiContext, e: axum::extract::multipart::MultipartError) -> ApiError {
    if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
        too_large(ctx)
    } else {
        ApiError::BadRequest {
            detail: e.body_text(),
        }
    }
}

pub(super) fn with_location(
    status: StatusCode,
    id: &RecordingId,
    summary: RecordingSummary,
) -> Response {
    let mut response = (status, Json(summary)).into_response();
    if let Ok(v) = HeaderValue::from_str(&format!("/api/v1/recordings/{id}")) {
        response.headers_mut().insert(header::LOCATION, v);
    }
    response
}

/// A path id that is not a UUID names no recording.
fn recording_id(id: &str) -> Result<RecordingId, ApiError> {
    id.parse()
        .map_err(|_| ApiError::NotFound(Missing::Recording))
}

/// Get a recording's summary.
#[utoipa::path(
    get, path = "/api/v1/recordings/{id}", tag = "recordings",
    params(("id" = String, Path, description = "Recording id")),
    responses(
        (status = 200, description = "The recording", body = RecordingSummary),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such recording for this tenant", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn get_recording(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
) -> Result<Json<RecordingSummary>, ApiError> {
    let meta = ctx
        .store
        .recording(&tenant, &recording_id(&id)?)
        .await
        .or_not_found(Missing::Recording)?;
    Ok(Json(meta.into()))
}

/// What a PATCH of a recording changes.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RecordingPatch {
    /// When it was measured, RFC 3339 (`2026-03-04T08:00:00Z`): its UTC date is the operator's day the
    /// recording belongs to.
    #[schema(max_length = 200, format = DateTime)]
    pub measured_at: String,
}

/// Date a recording (`measured_at`), e.g. one uploaded without a time: it joins its operator's day at once.
///
/// `measured_at_source` becomes `request`. The day's `operator.day_*` webhooks are checked as after an
/// assessment. Assessments already done keep their figures; the age an operator's profile gives follows
/// the new year only in a new assessment.
#[utoipa::path(
    patch, path = "/api/v1/recordings/{id}", tag = "recordings", operation_id = "patch_recording",
    params(("id" = String, Path, description = "Recording id")),
    request_body = RecordingPatch,
    responses(
        (status = 200, description = "The recording, dated", body = RecordingSummary),
        (status = 400, description = "The body is not JSON", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such recording for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Not application/json", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "`measured_at` is not an RFC 3339 time, or a field is unknown (`field` names it)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn patch_recording(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
    ApiJson(patch): ApiJson<RecordingPatch>,
) -> Result<Json<RecordingSummary>, ApiError> {
    let id = recording_id(&id)?;
    check_label("measured_at", Some(&patch.measured_at))?;
    if crate::days::day_of(Some(&patch.measured_at)).is_none() {
        return Err(ApiError::InvalidBody {
            field: Some("measured_at".into()),
            detail: format!(
                "measured_at: {:?} is not an RFC 3339 time such as 2026-03-04T08:00:00Z, so it names no day",
                patch.measured_at
            ),
        });
    }
    if !ctx
        .store
        .set_measured_at(&tenant, &id, &patch.measured_at)
        .await?
    {
        return Err(ApiError::NotFound(Missing::Recording));
    }
    let current = ctx
        .store
        .list_assessments(
            &tenant,
            &AssessmentFilter {
                status: Some(Status::Done),
                kind: Some(AssessmentKind::Measured),
                recording_id: Some(id.clone()),
                limit: 1,
                ..AssessmentFilter::default()
            },
        )
        .await?
        .0;
    if let Some(current) = current.first() {
        crate::webhooks::operator_days::recheck_logged(&ctx.store, &tenant, &current.id).await;
    }
    let meta = ctx
        .store
        .recording(&tenant, &id)
        .await
        .or_not_found(Missing::Recording)?;
    Ok(Json(meta.into()))
}

/// Filters and cursor of the recording list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ListRecordingsQuery {
    #[param(max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub operator_id: Option<String>,
    #[param(max_length = 200, pattern = r"^[^\u0000-\u001F\u007F-\u009F]*$")]
    pub vehicle_id: Option<String>,
    /// The previous page's `next_cursor`.
    pub cursor: Option<RecordingId>,
    /// Page size, 1..=500 (default 50).
    #[param(minimum = 1, maximum = 500)]
    #[serde(default, deserialize_with = "page_limit")]
    pub limit: Option<u32>,
}

/// List recordings, newest first.
#[utoipa::path(
    get, path = "/api/v1/recordings", tag = "recordings",
    params(ListRecordingsQuery),
    responses(
        (status = 200, description = "One page of recordings", body = Page<RecordingSummary>),
        (status = 400, description = "A query parameter does not parse or is out of range", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A label filter is too long or holds control characters", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn list_recordings(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    ApiQuery(q): ApiQuery<ListRecordingsQuery>,
) -> Result<Json<Page<RecordingSummary>>, ApiError> {
    check_label("operator_id", q.operator_id.as_deref())?;
    check_label("vehicle_id", q.vehicle_id.as_deref())?;
    let filter = RecordingFilter {
        operator_id: q.operator_id,
        vehicle_id: q.vehicle_id,
        before: q.cursor,
        limit: q.limit.unwrap_or(50),
    };
    let (rows, more) = ctx.store.list_recordings(&tenant, &filter).await?;
    let items: Vec<RecordingSummary> = rows.into_iter().map(RecordingSummary::from).collect();
    let next_cursor = if more {
        items.last().map(|s| s.id.to_string())
    } else {
        None
    };
    Ok(Json(Page { items, next_cursor }))
}

/// Whether a delete takes the recording's assessments with it, or erases everything of it.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct DeleteRecordingQuery {
    /// Also delete its assessments (results, series); refused while one is queued or running.
    #[serde(default)]
    pub cascade: bool,
    /// Erase: delete the recording with its samples and every assessment of it (results, series, even
    /// queued or running ones), so nothing of it remains in the database or the blob store.
    #[serde(default)]
    pub erase: bool,
}

/// Delete a recording. Refused with 409 while assessments refer to it, unless `cascade=true` (the
/// operator's days no longer count it) or `erase=true` (nothing of it remains).
#[utoipa::path(
    delete, path = "/api/v1/recordings/{id}", tag = "recordings",
    params(("id" = String, Path, description = "Recording id"), DeleteRecordingQuery),
    responses(
        (status = 204, description = "Deleted (erased with `erase=true`)"),
        (status = 400, description = "`cascade` or `erase` is not `true` or `false`", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such recording for this tenant", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "Assessments refer to the recording (`recording_in_use`), or with `cascade` one is queued or running (`recording_busy`)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn delete_recording(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<DeleteRecordingQuery>,
) -> Result<StatusCode, ApiError> {
    if q.erase {
        let erased = ctx
            .store
            .erase_recording(&tenant, &recording_id(&id)?)
            .await?;
        return super::audit::erased(erased, Missing::Recording);
    }
    match ctx
        .store
        .delete_recording(&tenant, &recording_id(&id)?, q.cascade)
        .await?
    {
        Deleted::Yes => Ok(StatusCode::NO_CONTENT),
        Deleted::NotFound => Err(ApiError::NotFound(Missing::Recording)),
        Deleted::InUse(n) => Err(ApiError::RecordingInUse { n }),
        Deleted::Busy(n) => Err(ApiError::RecordingBusy { n }),
    }
}
