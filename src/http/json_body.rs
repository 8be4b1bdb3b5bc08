//! `ApiJson<T>`: a JSON body extractor whose refusals are this API's problems, with the failing field's path
//! (`options.integrator`) in `field`, instead of axum's plain-text rejections.

use super::error::ApiError;
use axum::body::{Body, Bytes};
use axum::extract::{FromRequest, Request};
use axum::http::{StatusCode, header};
use http_body_util::Limited;
use serde::de::DeserializeOwned;

/// The largest JSON body: an assessment or operator is a few hundred bytes, so 64 KiB leaves room for any
/// honest client and none for a memory-filling one.
pub const JSON_BODY_LIMIT_BYTES: usize = 64 * 1024;

/// A deserialised JSON request body.
pub struct ApiJson<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> FromRequest<S> for ApiJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        let content_type = req
            .headers()
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
            .to_owned();
        let mime = content_type.split(';').next().unwrap_or("").trim();
        if !(mime.eq_ignore_ascii_case("application/json") || mime.ends_with("+json")) {
            return Err(ApiError::UnsupportedMediaType(content_type));
        }
        let req = req.map(|body| Body::new(Limited::new(body, JSON_BODY_LIMIT_BYTES)));
        let bytes = Bytes::from_request(req, state).await.map_err(|e| {
            if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
                ApiError::PayloadTooLarge {
                    what: "JSON body",
                    limit_bytes: JSON_BODY_LIMIT_BYTES as u64,
                }
            } else {
                ApiError::BadRequest {
                    detail: e.body_text(),
                }
            }
        })?;
        // Every body of this API is an object; serde would also take a struct from an array of its fields.
        if let Some(&first) = bytes.iter().find(|b| !b.is_ascii_whitespace())
            && first == b'['
        {
            return Err(ApiError::InvalidBody {
                field: None,
                detail: "the body must be a JSON object, not an array".into(),
            });
        }
        let mut de = serde_json::Deserializer::from_slice(&bytes);
        let parsed = serde_path_to_error::deserialize::<_, T>(&mut de);
        if parsed.is_ok()
            && let Err(e) = de.end()
        {
            return Err(ApiError::InvalidJson {
                detail: e.to_string(),
            });
        }
        match parsed {
            Ok(v) => Ok(Self(v)),
            Err(e) => {
                let path = e.path().to_string();
                let inner = e.into_inner();
                if inner.is_syntax() || inner.is_eof() {
                    Err(ApiError::InvalidJson {
                        detail: inner.to_string(),
                    })
                } else {
                    let field = (path != ".").then_some(path);
                    let detail = match &field {
                        Some(f) => format!("{f}: {inner}"),
                        None => inner.to_string(),
                    };
                    Err(ApiError::InvalidBody { field, detail })
                }
            }
        }
    }
}
