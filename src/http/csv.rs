//! CSV answers for `Accept: text/csv` (spreadsheets): one helper for every list that offers them.

use axum::http::{HeaderMap, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;

/// Whether the client asked for CSV.
pub(crate) fn wants_csv(headers: &HeaderMap) -> bool {
    headers
        .get(header::ACCEPT)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.to_ascii_lowercase().contains("text/csv"))
}

/// A JSON value's text as a CSV cell (enums serialise as strings, absent values are empty), quoted as
/// RFC 4180 says when it holds a comma, a quote or a line break.
pub(crate) fn cell<T: Serialize>(v: &Option<T>) -> String {
    let text = match v.as_ref().map(serde_json::to_value) {
        Some(Ok(serde_json::Value::String(s))) => s,
        Some(Ok(serde_json::Value::Null)) | None | Some(Err(_)) => String::new(),
        Some(Ok(other)) => other.to_string(),
    };
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text
    }
}

/// A header line and rows of cells as a `text/csv` response.
pub(crate) fn csv_response(header_line: &str, rows: impl IntoIterator<Item = Vec<String>>) -> Response {
    let mut out = format!("{header_line}\n");
    for row in rows {
        out.push_str(&row.join(","));
        out.push('\n');
    }
    ([(header::CONTENT_TYPE, "text/csv; charset=utf-8")], out).into_response()
}

#[cfg(test)]
mod tests {
    use super::cell;

    #[test]
    fn cells_are_quoted_only_when_they_must_be() {
        assert_eq!(cell(&Some(0.25)), "0.25");
        assert_eq!(cell(&Some("op-17")), "op-17");
        assert_eq!(cell(&Some("a,b")), "\"a,b\"");
        assert_eq!(cell(&Some("say \"hi\"")), "\"say \"\"hi\"\"\"");
        assert_eq!(cell::<f64>(&None), "");
    }
}
