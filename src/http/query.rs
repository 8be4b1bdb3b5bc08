//! `ApiQuery<T>`: a query-string extractor whose refusals are this API's problems (400 `invalid_query`
//! naming the parameter in `field`) instead of axum's plain-text rejection, and the typed bounded values
//! the query strings carry.

use super::error::ApiError;
use axum::extract::FromRequestParts;
use axum::http::request::Parts;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer};

/// A deserialised query string.
pub struct ApiQuery<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> FromRequestParts<S> for ApiQuery<T> {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _state: &S) -> Result<Self, ApiError> {
        let query = parts.uri.query().unwrap_or_default();
        refuse_non_utf8(query)?;
        let de = serde_urlencoded::Deserializer::new(form_urlencoded::parse(query.as_bytes()));
        serde_path_to_error::deserialize(de).map(Self).map_err(|e| {
            let field = e.path().to_string();
            let inner = e.into_inner();
            if field == "." {
                ApiError::InvalidQuery {
                    field: String::new(),
                    detail: format!("query string: {inner}"),
                }
            } else {
                ApiError::InvalidQuery {
                    detail: format!("{field}: {inner}"),
                    field,
                }
            }
        })
    }
}

/// A parameter whose name or value is not UTF-8 once percent-decoded is refused naming it: decoded lossily
/// it would be stored with U+FFFD in place of what the client sent.
fn refuse_non_utf8(query: &str) -> Result<(), ApiError> {
    let decoded = |text: &str| {
        let plus_as_space = text.replace('+', " ");
        percent_encoding::percent_decode_str(&plus_as_space)
            .decode_utf8()
            .map(|s| s.into_owned())
    };
    for pair in query.split('&').filter(|p| !p.is_empty()) {
        let (name, value) = pair.split_once('=').unwrap_or((pair, ""));
        let name_text = decoded(name);
        if name_text.is_err() || decoded(value).is_err() {
            let field = name_text.unwrap_or_else(|_| name.to_owned());
            return Err(ApiError::InvalidQuery {
                detail: format!(
                    "{field}: not UTF-8 once percent-decoded (escape UTF-8 bytes, e.g. %C3%A9 for é)"
                ),
                field,
            });
        }
    }
    Ok(())
}

/// The largest page of a list.
pub const MAX_PAGE_LIMIT: u32 = 500;

/// A page size, 1 to [`MAX_PAGE_LIMIT`] (the range the OpenAPI document declares); absent: 50.
pub fn page_limit<'de, D: Deserializer<'de>>(d: D) -> Result<Option<u32>, D::Error> {
    bounded(d, 1, MAX_PAGE_LIMIT)
}

/// A series' most points, 2 to 10 000 (the range the OpenAPI document declares); absent: 2000.
pub fn max_points<'de, D: Deserializer<'de>>(d: D) -> Result<Option<u32>, D::Error> {
    bounded(d, 2, 10_000)
}

fn bounded<'de, D: Deserializer<'de>>(d: D, lo: u32, hi: u32) -> Result<Option<u32>, D::Error> {
    // Query values arrive as text: parse them here so `2147483648` and `1e3` are refused with the range.
    let Some(text) = Option::<String>::deserialize(d)? else {
        return Ok(None);
    };
    text.trim()
        .parse::<u32>()
        .ok()
        .filter(|n| (lo..=hi).contains(n))
        .map(Some)
        .ok_or_else(|| {
            serde::de::Error::custom(format!(
                "must be a whole number from {lo} to {hi}, got {text:?}"
            ))
        })
}
