//! The dashboard, embedded in the binary so the server does not depend on its working directory.

use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};

const FALLBACK_INDEX: &str = "<!doctype html><html><head><meta charset=\"utf-8\"><title>spinedose</title></head>\
<body><h1>spinedose</h1><p>API documentation: <a href=\"/docs/\">/docs</a>.</p></body></html>";

/// `GET /` and the dashboard's assets.
pub async fn serve(uri: axum::http::Uri) -> Response {
    let path = uri.path().trim_start_matches('/');
    if path.is_empty() || path == "index.html" {
        let mut r = FALLBACK_INDEX.into_response();
        r.headers_mut().insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static("text/html; charset=utf-8"),
        );
        return r;
    }
    StatusCode::NOT_FOUND.into_response()
}
