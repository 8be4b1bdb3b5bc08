//! The `Content-Encoding` of an upload (RFC 9110 §8.4): `gzip` and `zstd` bodies are decompressed as a
//! stream in front of the upload bridge, so what follows (the decoder, the idempotency hash, the upload
//! limit) sees the document itself. A few kilobytes of gzip can stand for gigabytes of zeros, so the limit
//! counts decompressed bytes and the stream stops at the first chunk past it: a zip bomb costs one chunk
//! of memory and a 413. The compressed bytes are held to the same limit (a stream of empty gzip members
//! decompresses to nothing, forever).

use super::error::ApiError;
use async_compression::tokio::bufread::{GzipDecoder, ZstdDecoder};
use axum::body::Body;
use axum::http::{HeaderMap, header};
use futures_util::{Stream, StreamExt, future};
use std::io;
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use tokio::io::AsyncRead;
use tokio_util::io::{ReaderStream, StreamReader};

/// The codings an upload may carry, as a 415's `Accept-Encoding` lists them.
pub const ACCEPTED: &str = "gzip, zstd, identity";

/// The largest chunk of decompressed bytes handed on at once (the decoder's output buffer).
const CHUNK_BYTES: usize = 64 * 1024;

/// The longest coding name a problem repeats (the header itself may be 32 KiB).
const MAX_NAME_CHARS: usize = 64;

/// The `Content-Encoding` values an upload may carry (matched case-blind); any other value is a 415.
#[derive(serde::Serialize, utoipa::ToSchema)]
#[serde(rename_all = "lowercase")]
#[allow(dead_code)]
pub enum UploadCoding {
    Gzip,
    #[serde(rename = "x-gzip")]
    XGzip,
    Zstd,
    Identity,
}

/// The compression of an upload (none is the `identity` coding).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coding {
    Gzip,
    Zstd,
}

impl Coding {
    /// The request's coding: `None` without the header or for `identity`; `gzip` (also `x-gzip`, RFC
    /// 9110 §8.4.1.3) or `zstd` (RFC 8878); anything else, or two codings stacked, is refused (415).
    pub fn of(headers: &HeaderMap) -> Result<Option<Self>, ApiError> {
        let mut codings = Vec::new();
        for value in headers.get_all(header::CONTENT_ENCODING) {
            let text = String::from_utf8_lossy(value.as_bytes());
            codings.extend(
                text.split(',')
                    .map(|c| c.trim().to_ascii_lowercase())
                    .filter(|c| !c.is_empty() && c != "identity"),
            );
        }
        match codings.as_slice() {
            [] => Ok(None),
            [one] if one == "gzip" || one == "x-gzip" => Ok(Some(Self::Gzip)),
            [one] if one == "zstd" => Ok(Some(Self::Zstd)),
            _ => Err(ApiError::UnsupportedEncoding(
                codings.join(", ").chars().take(MAX_NAME_CHARS).collect(),
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Gzip => "gzip",
            Self::Zstd => "zstd",
        }
    }
}

/// Why a decompressed body ended early.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Stopped {
    /// The compressed or the decompressed bytes went past the limit.
    TooLarge,
    /// The compressed data is corrupt or cut short (`detail`: the decoder's words).
    Corrupt { coding: Coding, detail: String },
}

/// What stopped a decompressed body, shared between its stream and the handler reading it: the error that
/// reaches the handler may have passed through the multipart parser, which keeps only its text.
#[derive(Clone, Debug, Default)]
pub struct Outcome(Arc<Mutex<Option<Stopped>>>);

impl Outcome {
    pub fn stopped(&self) -> Option<Stopped> {
        self.0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()
    }

    /// The first reason is kept: a limit error travels on through the decoder as a read error.
    fn set(&self, why: Stopped) {
        self.0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .get_or_insert(why);
    }
}

/// The body decompressed as it is read, the compressed and the decompressed bytes each bounded by
/// `limit_bytes`.
pub fn decompress(body: Body, coding: Coding, limit_bytes: usize) -> (Body, Outcome) {
    let outcome = Outcome::default();
    // A failed read of the body itself (the client went away, the idle timeout) is no encoding error.
    let body_failed = Arc::new(AtomicBool::new(false));
    let compressed = {
        let (outcome, body_failed) = (outcome.clone(), body_failed.clone());
        let mut received = 0usize;
        body.into_data_stream().map(move |chunk| match chunk {
            Ok(chunk) => {
                received = received.saturating_add(chunk.len());
                if received > limit_bytes {
                    outcome.set(Stopped::TooLarge);
                    return Err(io::Error::other(
                        "the compressed body exceeds the upload limit",
                    ));
                }
                Ok(chunk)
            }
            Err(e) => {
                body_failed.store(true, Ordering::Relaxed);
                Err(io::Error::other(e))
            }
        })
    };
    let reader = StreamReader::new(fuse_on_error(compressed));
    let decoder: Pin<Box<dyn AsyncRead + Send>> = match coding {
        Coding::Gzip => {
            let mut d = GzipDecoder::new(reader);
            // RFC 1952 §2.2: a gzip file is a series of members (`cat a.gz b.gz`).
            d.multiple_members(true);
            Box::pin(d)
        }
        Coding::Zstd => {
            // Frames whose window is over 8 MiB (RFC 9659's bound for HTTP) are refused rather than
            // given up to 128 MiB of memory each.
            let mut d = ZstdDecoder::new_for_http(reader);
            d.multiple_members(true);
            Box::pin(d)
        }
    };
    let decompressed = {
        let outcome = outcome.clone();
        let mut produced = 0usize;
        ReaderStream::with_capacity(decoder, CHUNK_BYTES).map(move |chunk| match chunk {
            Ok(chunk) => {
                produced = produced.saturating_add(chunk.len());
                if produced > limit_bytes {
                    outcome.set(Stopped::TooLarge);
                    return Err(io::Error::other(
                        "the decompressed body exceeds the upload limit",
                    ));
                }
                Ok(chunk)
            }
            Err(e) => {
                if !body_failed.load(Ordering::Relaxed) {
                    outcome.set(Stopped::Corrupt {
                        coding,
                        detail: e.to_string(),
                    });
                }
                Err(e)
            }
        })
    };
    (Body::from_stream(fuse_on_error(decompressed)), outcome)
}

/// Ends the stream after its first error, so a reader that polls on does not decompress on.
fn fuse_on_error<T, E>(
    stream: impl Stream<Item = Result<T, E>>,
) -> impl Stream<Item = Result<T, E>> {
    stream.scan(false, |failed, item| {
        if *failed {
            return future::ready(None);
        }
        *failed = item.is_err();
        future::ready(Some(item))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;

    fn coding(values: &[&str]) -> Result<Option<Coding>, String> {
        let mut headers = HeaderMap::new();
        for v in values {
            headers.append(header::CONTENT_ENCODING, HeaderValue::from_str(v).unwrap());
        }
        Coding::of(&headers).map_err(|e| e.to_string())
    }

    #[test]
    fn codings_parse_case_blind_with_identity_ignored() {
        assert_eq!(coding(&[]), Ok(None));
        assert_eq!(coding(&["identity"]), Ok(None));
        assert_eq!(coding(&["GZip"]), Ok(Some(Coding::Gzip)));
        assert_eq!(coding(&["x-gzip"]), Ok(Some(Coding::Gzip)));
        assert_eq!(coding(&[" zstd ", "identity"]), Ok(Some(Coding::Zstd)));
        let br = coding(&["br"]).unwrap_err();
        assert!(br.contains("\"br\""), "{br}");
        let stacked = coding(&["gzip", "zstd"]).unwrap_err();
        assert!(stacked.contains("\"gzip, zstd\""), "{stacked}");
        let long = coding(&[&"x".repeat(1000)]).unwrap_err();
        assert!(long.len() < 300, "{long}");
    }
}
