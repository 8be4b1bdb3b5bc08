//! Bounds on every request the router sees: the target's length (414), the headers' total size (431), and
//! a body that stops arriving (no byte for the body idle timeout: 408 and the connection closed). hyper
//! bounds the header read time and the head's size before this (see `startup.rs`); these are the limits
//! hyper has no setting for.

use super::error::ApiError;
use axum::body::{Body, Bytes};
use axum::extract::{Request, State};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use http_body::{Body as HttpBody, Frame, SizeHint};
use std::pin::Pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::task::{Context, Poll};
use std::time::Duration;
use tokio::time::Sleep;

/// The longest request target (path and query) read: far above any real query string of this API.
pub const MAX_URI_BYTES: usize = 8 * 1024;
/// The largest total of header names and values read.
pub const MAX_HEADER_BYTES: usize = 32 * 1024;

/// What [`bound_requests`] enforces.
#[derive(Clone, Copy, Debug)]
pub struct RequestLimits {
    pub body_idle: Duration,
}

/// No byte of the body arrived within the idle timeout.
#[derive(Debug, thiserror::Error)]
#[error("no byte of the request body arrived for {0:?}")]
pub struct BodyIdle(Duration);

/// A body that fails with [`BodyIdle`] when its next frame takes longer than `idle` to arrive; the clock
/// runs only while the reader waits, so a handler busy elsewhere never times its own body out.
struct IdleTimeoutBody {
    inner: Body,
    idle: Duration,
    deadline: Option<Pin<Box<Sleep>>>,
    fired: Arc<AtomicBool>,
}

impl HttpBody for IdleTimeoutBody {
    type Data = Bytes;
    type Error = axum::Error;

    fn poll_frame(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Bytes>, axum::Error>>> {
        let this = self.get_mut();
        match Pin::new(&mut this.inner).poll_frame(cx) {
            Poll::Ready(frame) => {
                this.deadline = None;
                Poll::Ready(frame)
            }
            Poll::Pending => {
                let idle = this.idle;
                let deadline = this
                    .deadline
                    .get_or_insert_with(|| Box::pin(tokio::time::sleep(idle)));
                match deadline.as_mut().poll(cx) {
                    Poll::Ready(()) => {
                        this.fired.store(true, Ordering::Relaxed);
                        this.deadline = None;
                        Poll::Ready(Some(Err(axum::Error::new(BodyIdle(idle)))))
                    }
                    Poll::Pending => Poll::Pending,
                }
            }
        }
    }

    fn is_end_stream(&self) -> bool {
        self.inner.is_end_stream()
    }

    fn size_hint(&self) -> SizeHint {
        self.inner.size_hint()
    }
}

fn header_bytes(request: &Request) -> usize {
    request
        .headers()
        .iter()
        .map(|(name, value)| name.as_str().len() + value.len())
        .sum()
}

/// Refuses an over-long target or oversized headers, and answers 408 for a body that went idle (whatever
/// the handler made of the failed read).
pub async fn bound_requests(
    State(limits): State<RequestLimits>,
    request: Request,
    next: Next,
) -> Response {
    let target_len = request
        .uri()
        .path_and_query()
        .map_or(0, |pq| pq.as_str().len());
    if target_len > MAX_URI_BYTES {
        return ApiError::UriTooLong {
            limit_bytes: MAX_URI_BYTES,
        }
        .into_response();
    }
    if header_bytes(&request) > MAX_HEADER_BYTES {
        return ApiError::HeadersTooLarge {
            limit_bytes: MAX_HEADER_BYTES,
        }
        .into_response();
    }
    let fired = Arc::new(AtomicBool::new(false));
    let request = {
        let fired = fired.clone();
        request.map(|inner| {
            Body::new(IdleTimeoutBody {
                inner,
                idle: limits.body_idle,
                deadline: None,
                fired,
            })
        })
    };
    let response = next.run(request).await;
    if fired.load(Ordering::Relaxed) {
        return ApiError::RequestTimeout {
            detail: format!(
                "no byte of the request body arrived for {} s (the server's body idle timeout)",
                limits.body_idle.as_secs_f64()
            ),
        }
        .into_response();
    }
    response
}
