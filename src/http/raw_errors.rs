//! The errors hyper answers by itself, before any request reaches the router: a request head that does not
//! parse (a control character in a header value, a bad method or version) is 400, a URI of 64 KiB or more
//! 414, more than 100 headers or a head larger than the read buffer 431. hyper writes those as a bare status
//! line with `content-length: 0` and lets no one set their body, so [`ProblemIo`] sits between hyper and the
//! socket and replaces exactly such a response by a problem+json document with a `code`. A response of the
//! router never matches: it always carries content-type, request-id and security headers.

use super::error::raw_problem;
use axum::http::StatusCode;
use std::io::{self, IoSlice};
use std::pin::Pin;
use std::task::{Context, Poll, ready};
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};

/// A connection whose automatic error responses from hyper are rewritten as problem documents.
pub struct ProblemIo<T> {
    inner: T,
    /// A rewritten response not yet fully written, and how much of it is.
    pending: Option<(Vec<u8>, usize)>,
}

impl<T> ProblemIo<T> {
    pub fn new(inner: T) -> Self {
        Self {
            inner,
            pending: None,
        }
    }
}

/// The status of a head-only response hyper writes for a parse error, or `None` for any other bytes.
fn automatic_error(buf: &[u8]) -> Option<StatusCode> {
    if !(buf.starts_with(b"HTTP/1.1 ") || buf.starts_with(b"HTTP/1.0 ")) {
        return None;
    }
    let head_len = buf.windows(4).position(|w| w == b"\r\n\r\n")? + 4;
    if head_len != buf.len() {
        return None;
    }
    let head = std::str::from_utf8(&buf[..head_len - 4]).ok()?;
    let mut lines = head.split("\r\n");
    let status: u16 = lines.next()?.get(9..12)?.parse().ok()?;
    if !matches!(status, 400 | 414 | 431) {
        return None;
    }
    for line in lines {
        let (name, value) = line.split_once(':')?;
        match name.trim().to_ascii_lowercase().as_str() {
            "content-length" if value.trim() == "0" => {}
            "date" | "connection" => {}
            _ => return None,
        }
    }
    StatusCode::from_u16(status).ok()
}

/// hyper's bare error heads are a status line, content-length, date and perhaps connection: under 200 bytes.
const MAX_BARE_HEAD: usize = 512;

fn response_bytes(status: StatusCode) -> Vec<u8> {
    let body = raw_problem(status);
    let mut out = format!(
        "HTTP/1.1 {} {}\r\ncontent-type: application/problem+json\r\ncontent-length: {}\r\n\
         connection: close\r\nx-content-type-options: nosniff\r\ncache-control: no-store\r\n\r\n",
        status.as_u16(),
        status.canonical_reason().unwrap_or("Error"),
        body.len()
    )
    .into_bytes();
    out.extend_from_slice(&body);
    out
}

impl<T: AsyncWrite + Unpin> ProblemIo<T> {
    /// Writes what is left of a rewritten response; ready once all of it is written.
    fn drain(&mut self, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        while let Some((bytes, written)) = &mut self.pending {
            if *written == bytes.len() {
                self.pending = None;
                break;
            }
            let n = ready!(Pin::new(&mut self.inner).poll_write(cx, &bytes[*written..]))?;
            if n == 0 {
                return Poll::Ready(Err(io::ErrorKind::WriteZero.into()));
            }
            *written += n;
        }
        Poll::Ready(Ok(()))
    }
}

impl<T: AsyncWrite + Unpin> ProblemIo<T> {
    /// The answer to a write of `len` bytes whose contents are `bytes` (`None`: too long to be a bare head)
    /// when it is, or continues, a replaced response; `None` when it goes to the socket as it is.
    fn replace_bare_error(
        &mut self,
        cx: &mut Context<'_>,
        bytes: Option<&[u8]>,
        len: usize,
    ) -> Option<Poll<io::Result<usize>>> {
        if self.pending.is_none() {
            let status = automatic_error(bytes?)?;
            self.pending = Some((response_bytes(status), 0));
        }
        // hyper retries the same bytes after a Pending: they are the response being replaced.
        Some(self.drain(cx).map_ok(|()| len))
    }
}

impl<T: AsyncRead + Unpin> AsyncRead for ProblemIo<T> {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        Pin::new(&mut self.inner).poll_read(cx, buf)
    }
}

impl<T: AsyncWrite + Unpin> AsyncWrite for ProblemIo<T> {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        if let Some(replaced) = self.replace_bare_error(cx, Some(buf), buf.len()) {
            return replaced;
        }
        Pin::new(&mut self.inner).poll_write(cx, buf)
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        ready!(self.drain(cx))?;
        Pin::new(&mut self.inner).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        ready!(self.drain(cx))?;
        Pin::new(&mut self.inner).poll_shutdown(cx)
    }

    /// A response's head and body go out as they are (the body is not copied into hyper's buffer first);
    /// a write short enough to be one of hyper's bare error heads is joined to be recognised.
    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        let total: usize = bufs.iter().map(|b| b.len()).sum();
        let joined: Option<Vec<u8>> =
            (total <= MAX_BARE_HEAD).then(|| bufs.iter().flat_map(|b| b.iter().copied()).collect());
        if let Some(replaced) = self.replace_bare_error(cx, joined.as_deref(), total) {
            return replaced;
        }
        Pin::new(&mut self.inner).poll_write_vectored(cx, bufs)
    }

    fn is_write_vectored(&self) -> bool {
        self.inner.is_write_vectored()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recognises_only_hyper_bare_error_heads() {
        let hyper_431 = b"HTTP/1.1 431 Request Header Fields Too Large\r\ncontent-length: 0\r\ndate: Wed, 16 Dec 2026 21:00:00 GMT\r\n\r\n";
        assert_eq!(
            automatic_error(hyper_431),
            Some(StatusCode::REQUEST_HEADER_FIELDS_TOO_LARGE)
        );
        let hyper_400 = b"HTTP/1.1 400 Bad Request\r\ncontent-length: 0\r\n\r\n";
        assert_eq!(automatic_error(hyper_400), Some(StatusCode::BAD_REQUEST));
        // The router's own 400: a content type and a body.
        let app_400 = b"HTTP/1.1 400 Bad Request\r\ncontent-type: application/problem+json\r\ncontent-length: 90\r\n\r\n";
        assert_eq!(automatic_error(app_400), None);
        // A 404 with an empty body is not one of hyper's.
        assert_eq!(
            automatic_error(b"HTTP/1.1 404 Not Found\r\ncontent-length: 0\r\n\r\n"),
            None
        );
        // A head followed by body bytes is not hyper's bare head.
        assert_eq!(
            automatic_error(b"HTTP/1.1 400 Bad Request\r\ncontent-length: 0\r\n\r\nx"),
            None
        );
    }

    #[test]
    fn the_replacement_is_a_complete_problem_response() {
        let bytes = response_bytes(StatusCode::URI_TOO_LONG);
        let text = String::from_utf8(bytes).unwrap();
        let (head, body) = text.split_once("\r\n\r\n").unwrap();
        assert!(head.starts_with("HTTP/1.1 414 URI Too Long\r\n"));
        assert!(head.contains(&format!("content-length: {}", body.len())));
        let p: serde_json::Value = serde_json::from_str(body).unwrap();
        assert_eq!(p["status"], 414);
        assert_eq!(p["code"], "uri_too_long");
    }
}
