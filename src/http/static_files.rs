//! The dashboard (`static/`), embedded in the binary at build time (also in debug builds), so the server
//! does not depend on its working directory. `/` is `index.html`.

use axum::http::{HeaderValue, StatusCode, Uri, header};
use axum::response::{IntoResponse, Response};
use rust_embed::RustEmbed;

#[derive(RustEmbed)]
#[folder = "static/"]
#[allow_missing = true]
struct Dashboard;

/// Shown at `/` when the binary was built without a dashboard.
const FALLBACK_INDEX: &str = "<!doctype html><html><head><meta charset=\"utf-8\"><title>spinedose</title></head>\
<body><h1>spinedose</h1><p>API documentation: <a href=\"/docs/\">/docs</a>.</p></body></html>";

/// `GET /` and the dashboard's assets; anything else is a 404 problem.
pub async fn serve(uri: Uri) -> Response {
    let path = uri.path().trim_start_matches('/');
    let path = if path.is_empty() { "index.html" } else { path };
    match Dashboard::get(path) {
        Some(file) => {
            let mime = file.metadata.mimetype().to_owned();
            let mut response = file.data.into_owned().into_response();
            if let Ok(v) = HeaderValue::from_str(&mime) {
                response.headers_mut().insert(header::CONTENT_TYPE, v);
            }
            response
        }
        None if path == "index.html" => {
            let mut r = FALLBACK_INDEX.into_response();
            r.headers_mut().insert(
                header::CONTENT_TYPE,
                HeaderValue::from_static("text/html; charset=utf-8"),
            );
            r
        }
        None => StatusCode::NOT_FOUND.into_response(),
    }
}
