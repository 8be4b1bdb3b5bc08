//! Security headers on every response: the dashboard loads only its own scripts, styles and images (no
//! inline code: CSP `default-src 'self'`), no page may frame it, browsers do not sniff types, and no
//! referrer (which could carry an id) leaves the site. Swagger UI at `/docs` ships its own inline bootstrap,
//! so it gets the framing and sniffing rules without the script policy.
//!
//! A tower layer rather than `axum::middleware::from_fn`, which clones and boxes the inner service and
//! boxes its future on every request: this one maps the inner future with one of two plain functions.

use axum::extract::Request;
use axum::http::{HeaderName, HeaderValue, header};
use axum::response::Response;
use futures_util::FutureExt;
use futures_util::future::Map;
use std::task::{Context, Poll};
use tower::{Layer, Service};

// blob: — the dashboard reads back files it made itself (downloads of the report).
const CSP: &str = "default-src 'self'; connect-src 'self' blob:; img-src 'self' data: blob:; frame-ancestors 'none'; base-uri 'none'; form-action 'self'";
const CSP_DOCS: &str = "frame-ancestors 'none'";

/// Adds the headers to every response of the service it wraps.
#[derive(Clone, Copy, Debug, Default)]
pub struct SecurityHeadersLayer;

impl<S> Layer<S> for SecurityHeadersLayer {
    type Service = SecurityHeaders<S>;

    fn layer(&self, inner: S) -> Self::Service {
        SecurityHeaders { inner }
    }
}

#[derive(Clone, Debug)]
pub struct SecurityHeaders<S> {
    inner: S,
}

type Finish<E> = fn(Result<Response, E>) -> Result<Response, E>;

impl<S> Service<Request> for SecurityHeaders<S>
where
    S: Service<Request, Response = Response>,
{
    type Response = Response;
    type Error = S::Error;
    type Future = Map<S::Future, Finish<S::Error>>;

    fn poll_ready(&mut self, cx: &mut Context<'_>) -> Poll<Result<(), Self::Error>> {
        self.inner.poll_ready(cx)
    }

    fn call(&mut self, request: Request) -> Self::Future {
        let finish: Finish<S::Error> = if request.uri().path().starts_with("/docs") {
            |r| r.map(|response| with_headers(response, CSP_DOCS))
        } else {
            |r| r.map(|response| with_headers(response, CSP))
        };
        self.inner.call(request).map(finish)
    }
}

fn with_headers(mut response: Response, csp: &'static str) -> Response {
    let h = response.headers_mut();
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(csp),
    );
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(header::X_FRAME_OPTIONS, HeaderValue::from_static("DENY"));
    h.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    h.insert(
        HeaderName::from_static("cross-origin-opener-policy"),
        HeaderValue::from_static("same-origin"),
    );
    response
}
