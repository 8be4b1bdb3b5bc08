//! `POST /api/v1/recordings` streams the body (or the multipart `file` part) through a channel into the
//! decoder on a blocking thread, hashing it on the way for `Idempotency-Key`, then stores the recording in
//! chunks in one write transaction. `DELETE` refuses (409) while assessments refer to the recording:
//! their reports would lose their input.

use super::auth::Tenant;
use super::error::{ApiError, Problem, ResultExt};
use super::{ApiContext, Page};
use crate::pipeline::{self, DecodeFailure, DecodeRequest, DecodedUpload};
use crate::store::recordings::{Inserted, Labels, NewRecording, RecordingFilter};
use crate::store::{new_id, now_rfc3339};
use axum::Json;
use axum::body::Bytes;
use axum::extract::{FromRequest, Multipart, Path, Query, Request, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use futures_util::StreamExt;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::io::Read;
use tokio::sync::mpsc;
use utoipa::{IntoParams, ToSchema};

/// Decoding options and labels of an upload (query string).
#[derive(Debug, Default, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct UploadQuery {
    /// `csv`, `json` or `raw-f32le`; inferred from the content type or file name when absent.
    pub format: Option<String>,
    /// `m/s2`, `g` or `mg`; inferred from the header or defaulting to m/s².
    pub units: Option<String>,
    /// Required for raw-f32le and for CSV without a time column.
    pub sample_rate_hz: Option<f64>,
    /// Axis mapping to ISO basicentric axes, e.g. `x=-y,y=x,z=z`.
    pub axis_map: Option<String>,
    /// Resample a recording with irregular timestamps instead of refusing it.
    #[serde(default)]
    pub resample_irregular: bool,
    pub file_name: Option<String>,
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    pub measured_at: Option<String>,
}

/// A warning that did not stop decoding.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct WarningView {
    pub code: String,
    pub message: String,
}

/// Mean per axis in m/s² (≈ 9.81 on z for a DC-coupled sensor: the detected gravity).
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct AxisMeans {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// What the service stored.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct RecordingSummary {
    pub id: String,
    pub created_at: String,
    #[serde(flatten)]
    pub labels: Labels,
    pub file_name: Option<String>,
    pub format: String,
    pub units: String,
    pub sample_rate_hz: f64,
    pub samples: u64,
    pub duration_s: f64,
    pub detected_gravity_ms2: AxisMeans,
    pub warnings: Vec<WarningView>,
    /// What the decoder learnt about the source (time column, start time, columns, …).
    #[schema(value_type = spinedose_core::ingest::SourceInfo)]
    pub source: serde_json::Value,
}

/// Labels sent as the multipart `metadata` part.
#[derive(Debug, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct UploadMetadata {
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    pub measured_at: Option<String>,
}

/// A blocking `Read` over body chunks sent from the async side.
struct ChannelReader {
    rx: mpsc::Receiver<Bytes>,
    current: Bytes,
}

impl Read for ChannelReader {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        while self.current.is_empty() {
            match self.rx.blocking_recv() {
                Some(b) => self.current = b,
                None => return Ok(0),
            }
        }
        let n = buf.len().min(self.current.len());
        buf[..n].copy_from_slice(&self.current[..n]);
        self.current = self.current.slice(n..);
        Ok(n)
    }
}

/// The decoder running on a blocking thread, fed chunk by chunk.
struct Feeder {
    tx: Option<mpsc::Sender<Bytes>>,
    task: tokio::task::JoinHandle<Result<DecodedUpload, DecodeFailure>>,
    hasher: Sha256,
    bytes: usize,
    limit: usize,
}

/// Why feeding stopped early.
enum FeedStop {
    TooLarge,
}

impl Feeder {
    fn start(request: DecodeRequest, limit: usize, preamble: &[u8]) -> Self {
        let (tx, rx) = mpsc::channel::<Bytes>(8);
        let task = tokio::task::spawn_blocking(move || {
            let mut reader = ChannelReader {
                rx,
                current: Bytes::new(),
            };
            let decoded = pipeline::decode(&mut reader, &request)?;
            // Read to the end so the async side's hash covers the whole body.
            let _ = std::io::copy(&mut reader, &mut std::io::sink());
            Ok(decoded)
        });
        let mut hasher = Sha256::new();
        hasher.update(preamble);
        Self {
            tx: Some(tx),
            task,
            hasher,
            bytes: 0,
            limit,
        }
    }

    async fn feed(&mut self, chunk: Bytes) -> Result<(), FeedStop> {
        self.bytes += chunk.len();
        if self.bytes > self.limit {
            self.tx = None;
            return Err(FeedStop::TooLarge);
        }
        self.hasher.update(&chunk);
        if let Some(tx) = &self.tx
            && tx.send(chunk).await.is_err()
        {
            // The decoder stopped (a located error): drop the rest of the body.
            self.tx = None;
        }
        Ok(())
    }

    async fn finish(mut self) -> Result<(DecodedUpload, String), ApiError> {
        self.tx = None;
        let decoded = self
            .task
            .await
            .map_err(|e| ApiError::Internal(format!("decoder task: {e}")))?
            .map_err(decode_error)?;
        Ok((decoded, hex::encode(self.hasher.finalize())))
    }
}

fn decode_error(f: DecodeFailure) -> ApiError {
    if f.bad_parameter {
        ApiError::BadRequest {
            detail: f.message,
            field: f.field,
        }
    } else {
        ApiError::Unprocessable {
            detail: f.message,
            field: f.field,
            line: f.line,
            column: f.column,
        }
    }
}

fn format_for(content_type: &str) -> Option<&'static str> {
    match content_type {
        "text/csv" | "text/plain" | "text/tab-separated-values" => Some("csv"),
        "application/json" => Some("json"),
        "application/octet-stream" => Some("raw-f32le"),
        _ => None,
    }
}

fn too_large(ctx: &ApiContext) -> ApiError {
    ApiError::PayloadTooLarge {
        limit_mb: ctx.config.max_upload_mb,
    }
}

/// Upload a recording.
///
/// The body is the file (`text/csv`, `application/json`, `application/octet-stream` = raw f32 LE x,y,z) or
/// `multipart/form-data` with a `file` part and an optional `metadata` JSON part (labels). Decoding options
/// and labels are query parameters. With `Idempotency-Key`, a repeat of the same request returns the first
/// result; the same key with a different request is 422.
#[utoipa::path(
    post, path = "/api/v1/recordings", tag = "recordings",
    params(
        UploadQuery,
        ("Idempotency-Key" = Option<String>, Header, description = "Makes a retried upload return the first result"),
    ),
    request_body(description = "The recording file, or multipart with `file` and `metadata`", content(
        (String = "text/csv"), (Object = "application/json"), (Vec<u8> = "application/octet-stream"),
        (Object = "multipart/form-data"),
    )),
    responses(
        (status = 201, description = "Stored", body = RecordingSummary,
         headers(("Location" = String, description = "Path of the recording"))),
        (status = 200, description = "A repeat of an idempotent upload", body = RecordingSummary),
        (status = 400, description = "Bad query parameter", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or invalid API key", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "Larger than the upload limit", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Unsupported content type", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "The file is not a valid recording (with line, column, field)", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn upload(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Query(q): Query<UploadQuery>,
    request: Request,
) -> Result<Response, ApiError> {
    let limit = ctx.config.max_upload_bytes();
    let headers = request.headers().clone();
    if let Some(len) = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok()?.parse::<usize>().ok())
        && len > limit
    {
        return Err(too_large(&ctx));
    }
    let content_type = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_owned();
    let mime = content_type
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    let idempotency_key = headers
        .get("idempotency-key")
        .and_then(|v| v.to_str().ok())
        .map(str::to_owned);
    let query_string = request.uri().query().unwrap_or("").to_owned();
    let mut labels = Labels {
        operator_id: q.operator_id.clone(),
        vehicle_id: q.vehicle_id.clone(),
        measured_at: q.measured_at.clone(),
    };
    let mut decode = DecodeRequest {
        format: q.format.clone(),
        units: q.units.clone(),
        sample_rate_hz: q.sample_rate_hz,
        axis_map: q.axis_map.clone(),
        file_name: q.file_name.clone(),
        resample_irregular: q.resample_irregular,
        size_hint_bytes: headers
            .get(header::CONTENT_LENGTH)
            .and_then(|v| v.to_str().ok()?.parse().ok()),
    };
    let preamble = format!("{query_string}\n");

    let (decoded, body_sha) = if mime == "multipart/form-data" {
        let mut multipart =
            Multipart::from_request(request, &ctx)
                .await
                .map_err(|e| ApiError::BadRequest {
                    detail: e.body_text(),
                    field: None,
                })?;
        let mut result = None;
        let mut metadata_hash = String::new();
        while let Some(mut field) = multipart.next_field().await.map_err(multipart_error)? {
            match field.name() {
                Some("metadata") => {
                    let text = field.text().await.map_err(multipart_error)?;
                    metadata_hash = hex::encode(Sha256::digest(text.as_bytes()));
                    let m: UploadMetadata = serde_json::from_str(&text).map_err(|e| {
                        ApiError::unprocessable(format!("metadata: {e}"), Some("metadata"))
                    })?;
                    labels = Labels {
                        operator_id: m.operator_id.or(labels.operator_id),
                        vehicle_id: m.vehicle_id.or(labels.vehicle_id),
                        measured_at: m.measured_at.or(labels.measured_at),
                    };
                }
                Some("file") if result.is_none() => {
                    if decode.file_name.is_none() {
                        decode.file_name = field.file_name().map(str::to_owned);
                    }
                    if decode.format.is_none() {
                        let part_mime = field.content_type().unwrap_or("").to_ascii_lowercase();
                        decode.format = format_for(&part_mime).map(str::to_owned);
                    }
                    let mut feeder = Feeder::start(decode.clone(), limit, preamble.as_bytes());
                    while let Some(chunk) = field.chunk().await.map_err(multipart_error)? {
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
            field: Some("file".into()),
        })?;
        (decoded, format!("{sha}{metadata_hash}"))
    } else {
        let Some(inferred) = format_for(&mime) else {
            return Err(ApiError::UnsupportedMediaType(content_type));
        };
        // A file name's extension wins over the generic content type; an explicit format over both.
        if decode.format.is_none() && decode.file_name.is_none() {
            decode.format = Some(inferred.to_owned());
        }
        let mut feeder = Feeder::start(decode.clone(), limit, preamble.as_bytes());
        let mut stream = request.into_body().into_data_stream();
        while let Some(chunk) = stream.next().await {
            let chunk = chunk.map_err(|e| ApiError::BadRequest {
                detail: format!("reading the body: {e}"),
                field: None,
            })?;
            if feeder.feed(chunk).await.is_err() {
                return Err(too_large(&ctx));
            }
        }
        feeder.finish().await?
    };

    let request_sha = hex::encode(Sha256::digest(format!("{mime}\n{body_sha}").as_bytes()));
    let id = new_id();
    let summary = summarise(&id, &labels, decode.file_name.as_deref(), &decoded);
    let summary_json =
        serde_json::to_string(&summary).map_err(|e| ApiError::Internal(e.to_string()))?;
    let inserted = ctx
        .store
        .insert_recording(NewRecording {
            id: id.clone(),
            tenant: &tenant,
            created_at: summary.created_at.clone(),
            labels: &labels,
            file_name: decode.file_name.as_deref(),
            summary_json,
            recording: &decoded.recording,
            idempotency: idempotency_key
                .as_deref()
                .map(|k| (k, request_sha.as_str())),
        })
        .await?;
    match inserted {
        Inserted::New => {
            tracing::info!(recording = %id, samples = summary.samples, "recording stored");
            Ok(created(&id, summary))
        }
        Inserted::Repeat(first) => {
            let json = ctx
                .store
                .recording_summary(&tenant, &first)
                .await
                .or_not_found("recording")?;
            let summary: RecordingSummary =
                serde_json::from_str(&json).map_err(|e| ApiError::Internal(e.to_string()))?;
            let mut response = (StatusCode::OK, Json(summary)).into_response();
            set_location(response.headers_mut(), &first);
            Ok(response)
        }
        Inserted::KeyReused => Err(ApiError::IdempotencyKeyReused),
    }
}

fn multipart_error(e: axum::extract::multipart::MultipartError) -> ApiError {
    if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
        ApiError::PayloadTooLarge { limit_mb: 0 }
    } else {
        ApiError::BadRequest {
            detail: e.body_text(),
            field: None,
        }
    }
}

fn set_location(headers: &mut HeaderMap, id: &str) {
    if let Ok(v) = HeaderValue::from_str(&format!("/api/v1/recordings/{id}")) {
        headers.insert(header::LOCATION, v);
    }
}

fn created(id: &str, summary: RecordingSummary) -> Response {
    let mut response = (StatusCode::CREATED, Json(summary)).into_response();
    set_location(response.headers_mut(), id);
    response
}

fn summarise(
    id: &str,
    labels: &Labels,
    file_name: Option<&str>,
    d: &DecodedUpload,
) -> RecordingSummary {
    let mean = |axis| {
        let s: &[f32] = d.recording.axis(axis);
        s.iter().map(|&v| f64::from(v)).sum::<f64>() / s.len().max(1) as f64
    };
    use spinedose_core::Axis;
    RecordingSummary {
        id: id.to_owned(),
        created_at: now_rfc3339(),
        labels: labels.clone(),
        file_name: file_name.map(str::to_owned),
        format: d.format.clone(),
        units: d.units.clone(),
        sample_rate_hz: d.recording.rate().hz(),
        samples: d.recording.len() as u64,
        duration_s: d.recording.duration_s(),
        detected_gravity_ms2: AxisMeans {
            x: mean(Axis::X),
            y: mean(Axis::Y),
            z: mean(Axis::Z),
        },
        warnings: d
            .warnings
            .iter()
            .map(|w| WarningView {
                code: w.code.clone(),
                message: w.message.clone(),
            })
            .collect(),
        source: d.source.clone(),
    }
}

/// Get a recording's summary.
#[utoipa::path(
    get, path = "/api/v1/recordings/{id}", tag = "recordings",
    params(("id" = String, Path, description = "Recording id")),
    responses(
        (status = 200, body = RecordingSummary),
        (status = 401, body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such recording for this tenant", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn get_recording(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
) -> Result<Json<RecordingSummary>, ApiError> {
    let json = ctx
        .store
        .recording_summary(&tenant, &id)
        .await
        .or_not_found("recording")?;
    Ok(Json(
        serde_json::from_str(&json).map_err(|e| ApiError::Internal(e.to_string()))?,
    ))
}

/// Filters and cursor of the recording list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ListRecordingsQuery {
    pub operator_id: Option<String>,
    pub vehicle_id: Option<String>,
    /// The previous page's `next_cursor`.
    pub cursor: Option<String>,
    /// Page size, 1..=500 (default 50).
    pub limit: Option<u32>,
}

/// List recordings, newest first.
#[utoipa::path(
    get, path = "/api/v1/recordings", tag = "recordings",
    params(ListRecordingsQuery),
    responses(
        (status = 200, body = Page<RecordingSummary>),
        (status = 401, body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn list_recordings(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Query(q): Query<ListRecordingsQuery>,
) -> Result<Json<Page<RecordingSummary>>, ApiError> {
    let filter = RecordingFilter {
        operator_id: q.operator_id,
        vehicle_id: q.vehicle_id,
        before: q.cursor,
        limit: q.limit.unwrap_or(50),
    };
    let (rows, more) = ctx.store.list_recordings(&tenant, &filter).await?;
    let items: Vec<RecordingSummary> = rows
        .iter()
        .map(|j| serde_json::from_str(j))
        .collect::<Result<_, _>>()
        .map_err(|e| ApiError::Internal(e.to_string()))?;
    let next_cursor = if more {
        items.last().map(|s| s.id.clone())
    } else {
        None
    };
    Ok(Json(Page { items, next_cursor }))
}

/// Delete a recording. Refused with 409 while assessments refer to it (delete is not cascaded to them).
#[utoipa::path(
    delete, path = "/api/v1/recordings/{id}", tag = "recordings",
    params(("id" = String, Path, description = "Recording id")),
    responses(
        (status = 204, description = "Deleted"),
        (status = 401, body = Problem, content_type = "application/problem+json"),
        (status = 404, body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "Assessments refer to the recording", body = Problem, content_type = "application/problem+json"),
    ),
    security(("bearer" = []))
)]
pub async fn delete_recording(
    State(ctx): State<ApiContext>,
    Tenant(tenant): Tenant,
    Path(id): Path<String>,
) -> Result<StatusCode, ApiError> {
    match ctx.store.delete_recording(&tenant, &id).await? {
        Ok(true) => Ok(StatusCode::NO_CONTENT),
        Ok(false) => Err(ApiError::NotFound("recording")),
        Err(n) => Err(ApiError::Conflict(format!(
            "{n} assessment(s) refer to this recording; it cannot be deleted while they exist"
        ))),
    }
}
