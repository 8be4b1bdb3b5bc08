//! `Accept: text/csv` responses for spreadsheets: content negotiation and RFC 4180 cells, shared by every
//! list that offers CSV.

use axum::http::{HeaderMap, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;

/// Whether the client asked for CSV (`Accept` naming `text/csv`).
pub fn wants_csv(headers: &HeaderMap) -> bool {
    headers
        .get(header::ACCEPT)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.to_ascii_lowercase().contains("text/csv"))
}

/// A finished CSV document as a response.
pub fn csv_response(body: String) -> Response {
    ([(header::CONTENT_TYPE, "text/csv; charset=utf-8")], body).into_response()
}

/// A value as a CSV cell: numbers as JSON writes them, enums and text as their string (quoted when it
/// holds a comma, quote or line break), absent as empty.
pub fn cell<T: Serialize>(v: &Option<T>) -> String {
    match v.as_ref().map(serde_json::to_value) {
        Some(Ok(serde_json::Value::String(s))) => text(&s),
        Some(Ok(serde_json::Value::Null)) | None | Some(Err(_)) => String::new(),
        Some(Ok(other)) => other.to_string(),
    }
}

/// Text as an RFC 4180 field.
pub fn text(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells() {
        assert_eq!(cell(&Some(1.5)), "1.5");
        assert_eq!(cell::<f64>(&None), "");
        assert_eq!(cell(&Some("loader")), "loader");
        assert_eq!(cell(&Some("a, \"b\"")), "\"a, \"\"b\"\"\"");
    }
}
