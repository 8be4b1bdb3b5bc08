//! Streaming line splitter over any `Read`: a fixed buffer, memchr to find newlines, no whole-file text.

use super::error::{IngestError, IngestErrorKind};
use std::io::{ErrorKind, Read};

const CHUNK: usize = 1 << 20;
/// Longer lines are refused: no text recording has them, binary data read as text does.
const MAX_LINE: usize = 16 << 20;

/// Bytes readable after every line: the number parser loads 8 bytes at a time.
pub const SLACK: usize = 8;

/// What [`for_each_row`] feeds.
pub trait LineSink {
    /// Offered every line first, before the newline search: `rest` starts at the line and runs to the end
    /// of the buffer, of which only the first `valid` bytes were read (the rest is slack or stale).
    /// `Some(len)` means the sink took the line whole and `rest[len]` is the `\n` that ends it, with
    /// `len < valid`; `None` hands the line to [`LineSink::line`] as usual. Never offered the last line
    /// of a file without a final newline.
    fn whole_line(&mut self, rest: &[u8], valid: usize) -> Option<usize>;

    /// Every line `whole_line` did not take (1-based physical number; `\n` or `\r\n` stripped, a UTF-8
    /// byte-order mark stripped from line 1); `padded` starts where `line` does and holds at least
    /// [`SLACK`] more bytes, the first of them `\r` or `\n`.
    fn line(&mut self, line_no: u64, line: &[u8], padded: &[u8]) -> Result<(), IngestError>;
}

/// The closure form of a sink (the tests use it; the CSV reader has its own sink).
#[cfg(test)]
struct Plain<F>(F);

#[cfg(test)]
impl<F: FnMut(u64, &[u8], &[u8]) -> Result<(), IngestError>> LineSink for Plain<F> {
    #[inline(always)]
    fn whole_line(&mut self, _rest: &[u8], _valid: usize) -> Option<usize> {
        None
    }

    #[inline(always)]
    fn line(&mut self, line_no: u64, line: &[u8], padded: &[u8]) -> Result<(), IngestError> {
        (self.0)(line_no, line, padded)
    }
}

/// Calls `f(line_number, line, padded)` for every line (1-based physical numbers; `\n` or `\r\n`
/// stripped, a UTF-8 byte-order mark stripped from line 1). `padded` starts where `line` does and holds at
/// least [`SLACK`] more bytes, the first of them `\r` or `\n`, so a scanner may read ahead without a bounds
/// check per byte. Stops at the first error `f` returns.
#[cfg(test)]
pub fn for_each_line<R: Read>(
    reader: R,
    f: impl FnMut(u64, &[u8], &[u8]) -> Result<(), IngestError>,
) -> Result<(), IngestError> {
    for_each_row(reader, &mut Plain(f))
}

/// Feeds every line to `sink` (see [`LineSink`]), stopping at its first error; the sink may take a line straight from the buffer and say where it ends,
/// which skips the newline search for it (the CSV fast path: ~10 % of the time on the 8-hour file).
pub fn for_each_row<R: Read, S: LineSink>(mut reader: R, sink: &mut S) -> Result<(), IngestError> {
    let mut buf = vec![0u8; CHUNK + SLACK];
    let mut start = 0usize;
    let mut end = 0usize;
    let mut line_no = 0u64;
    let emit = |sink: &mut S, line_no: u64, padded: &[u8], len: usize| {
        let (mut padded, mut len) = (padded, len);
        if line_no == 1
            && padded
                .get(..len)
                .is_some_and(|l| l.starts_with(b"\xEF\xBB\xBF"))
        {
            padded = padded.get(3..).unwrap_or_default();
            len -= 3;
        }
        if len > 0 && padded.get(len - 1) == Some(&b'\r') {
            len -= 1;
        }
        LineSink::line(sink, line_no, padded.get(..len).unwrap_or_default(), padded)
    };
    loop {
        if start > 0 {
            buf.copy_within(start..end, 0);
            end -= start;
            start = 0;
        }
        if end + SLACK == buf.len() {
            if buf.len() >= MAX_LINE {
                return Err(IngestError::new(
                    IngestErrorKind::LineTooLong,
                    format!(
                        "line longer than {} MiB (is this a text file?)",
                        MAX_LINE >> 20
                    ),
                )
                .at_line(line_no + 1));
            }
            buf.resize(buf.len() * 2, 0);
        }
        let room = buf.len() - SLACK;
        let n = loop {
            match reader.read(&mut buf[end..room]) {
                Ok(n) => break n,
                Err(e) if e.kind() == ErrorKind::Interrupted => continue,
                Err(e) => return Err(IngestError::io(&e)),
            }
        };
        if n == 0 {
            if start < end {
                line_no += 1;
                buf[end] = b'\n';
                emit(sink, line_no, &buf[start..end + SLACK], end - start)?;
            }
            return Ok(());
        }
        end += n;
        loop {
            let valid = end - start;
            if let Some(len) = sink.whole_line(&buf[start..], valid) {
                debug_assert!(len < valid);
                line_no += 1;
                start += len + 1;
                continue;
            }
            let Some(i) = memchr::memchr(b'\n', &buf[start..end]) else {
                break;
            };
            line_no += 1;
            emit(sink, line_no, &buf[start..start + i + SLACK], i)?;
            start += i + 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reader that hands out one byte per call, to cross every buffer boundary.
    struct Trickle<'a>(&'a [u8]);
    impl Read for Trickle<'_> {
        fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
            match (self.0.split_first(), out.first_mut()) {
                (Some((b, rest)), Some(o)) => {
                    *o = *b;
                    self.0 = rest;
                    Ok(1)
                }
                _ => Ok(0),
            }
        }
    }

    #[test]
    fn splits_crlf_bom_and_a_last_line_without_newline() {
        let text = b"\xEF\xBB\xBFa,b\r\n\r\n1,2\n3,4";
        let mut got = Vec::new();
        for_each_line(Trickle(text), |n, l, padded| {
            assert!(padded.len() >= l.len() + SLACK && padded.starts_with(l));
            assert!(matches!(padded[l.len()], b'\r' | b'\n'));
            got.push((n, String::from_utf8_lossy(l).into_owned()));
            Ok(())
        })
        .unwrap();
        let want: Vec<(u64, String)> = [(1, "a,b"), (2, ""), (3, "1,2"), (4, "3,4")]
            .iter()
            .map(|(n, s)| (*n, s.to_string()))
            .collect();
        assert_eq!(got, want);
    }
}
