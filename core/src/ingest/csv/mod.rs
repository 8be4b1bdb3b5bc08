//! Delimited text (CSV, `;`-separated with decimal commas, tab-separated) → samples.
//!
//! Why a hand-written row parser: data rows are split in place over the line reader's fixed buffer
//! (memchr for newlines, a SWAR decimal parser that also finds where each field ends, see `number.rs`), so
//! locating an error (physical line, field, column name) costs nothing on the good path, and only the
//! decoded f32 samples grow with the file (plus the timestamps, and only when interpolation of irregular
//! stamps was asked for). The `csv` crate reads the header and any quoted row, where quoting rules matter
//! and speed does not.
//!
//! A line is, in this order: a `#` comment or blank (skipped; before the data a comment may name the
//! units), the header, or a data row. The first data row decides the [`Layout`](sniff::Layout); after
//! the first [`RESOLUTION_ROWS`] rows a plain `t,x,y,z` row is taken by the fast path, every other row
//! by the general path, whose errors are the ones users see. In a large file whose rows are plain
//! `t,x,y,z`, the rest after those rows is parsed block by block on the rayon pool and merged in order
//! ([`parallel`]), to the same samples, warnings and located errors.

/// One cell → a sample, a time step or a located error: what the general and quoted rows share.
mod cell;
/// The `t,x,y,z` fast path, straight from the read buffer.
mod fast;
/// Any data row of the layout, split in place, with located errors.
mod general;
/// Large plain files: blocks of lines parsed on the rayon pool, merged in file order.
mod parallel;
#[cfg(test)]
mod parallel_tests;
/// Where a document's data begins (joining the CSV segments of an appendable recording).
mod preamble;
/// Lines with quotes, through the `csv` crate.
mod quoted;
/// Separator, header or data, and the layout decided at the first data row.
mod sniff;
#[cfg(test)]
mod tests;

use super::error::IngestError;
use super::lines::{LineSink, for_each_row};
use super::time::RESOLUTION_ROWS;
use super::units::{Units, UnitsChoice, hint_from_comment};
use super::{Columns, IngestOptions, TimeInfo};
use parallel::Tuning;
pub use preamble::{CsvPreamble, csv_preamble};
use sniff::{Header, Layout, looks_like_data, sniff_separator};
use std::io::Read;

/// The reader's state between lines.
struct State<'o> {
    options: &'o IngestOptions,
    /// Units a `#` comment before the header names, and its line.
    comment_units: Option<(Units, u64)>,
    header: Option<Header>,
    layout: Option<Layout>,
    samples: [Vec<f32>; 3],
    /// Floor and head channels, by position in [`crate::Channel::EXTRA`] (empty when absent).
    extras: [Vec<f32>; 6],
    /// Data rows read so far.
    rows: u64,
}

fn is_blank(line: &[u8]) -> bool {
    line.iter().all(u8::is_ascii_whitespace)
}

impl State<'_> {
    /// Every line the fast path did not take (1-based physical `line_no`; `padded` as in [`LineSink::line`]).
    fn line(&mut self, line_no: u64, line: &[u8], padded: &[u8]) -> Result<(), IngestError> {
        if let Some(layout) = &mut self.layout {
            if line.first() == Some(&b'#') || is_blank(line) {
                return Ok(());
            }
            self.rows += 1;
            return general::parse_row(
                layout,
                &mut self.samples,
                &mut self.extras,
                line,
                padded,
                line_no,
                self.rows,
            );
        }
        let trimmed = line.trim_ascii();
        if trimmed.is_empty() {
            return Ok(());
        }
        if let Some(comment) = trimmed.strip_prefix(b"#") {
            if self.comment_units.is_none() && self.header.is_none() {
                self.comment_units = hint_from_comment(&String::from_utf8_lossy(comment))
                    .map(|units| (units, line_no));
            }
            return Ok(());
        }
        let sep = match &self.header {
            Some(header) => header.sep,
            None => sniff_separator(line),
        };
        let fields = quoted::split_quoted(line, sep);
        if self.header.is_none() && !looks_like_data(&fields, sep) {
            self.header = Some(Header::read(line_no, &fields, sep)?);
            return Ok(());
        }
        let header = self.header.take();
        let layout = self.layout.insert(Layout::decide(
            line_no,
            line,
            sep,
            &fields,
            header,
            self.options,
            self.comment_units,
        )?);
        self.rows += 1;
        general::parse_row(
            layout,
            &mut self.samples,
            &mut self.extras,
            line,
            padded,
            line_no,
            self.rows,
        )
    }

    fn finish(self) -> Result<(Columns, UnitsChoice, Option<TimeInfo>), IngestError> {
        let Some(layout) = self.layout else {
            return Err(IngestError::empty());
        };
        let names = layout.accel_columns.map(|c| {
            layout
                .names
                .get(c)
                .cloned()
                .unwrap_or_else(|| format!("column {}", c + 1))
        });
        let time = layout.time.map(|t| TimeInfo {
            kind: t.kind,
            field: layout.names.get(t.index).cloned().unwrap_or_default(),
            column: t.index as u64 + 1,
            start_unix_s: t.start_unix_s(),
            checker: t.checker,
        });
        let extras = crate::Channel::EXTRA
            .into_iter()
            .zip(self.extras)
            .zip(layout.extra_columns)
            .filter_map(|((c, v), col)| col.map(|_| (c, v)))
            .collect();
        Ok((
            Columns {
                samples: self.samples,
                names,
                extras,
            },
            layout.units,
            time,
        ))
    }
}

struct Sink<'o> {
    state: State<'o>,
    reserved: bool,
    tuning: Tuning,
}

impl LineSink for Sink<'_> {
    /// A plain row after the first [`RESOLUTION_ROWS`] (which also measure the time resolution), parsed
    /// straight from the read buffer. Comment and blank lines never pass it.
    #[inline(always)]
    fn whole_line(&mut self, rest: &[u8], valid: usize) -> Option<usize> {
        let state = &mut self.state;
        if state.rows < RESOLUTION_ROWS {
            return None;
        }
        let layout = state.layout.as_mut()?;
        let len = fast::fast_row(layout, &mut state.samples, rest, valid)?;
        state.rows += 1;
        Some(len)
    }

    fn line(&mut self, line_no: u64, line: &[u8], padded: &[u8]) -> Result<(), IngestError> {
        let state = &mut self.state;
        state.line(line_no, line, padded)?;
        // Once the row length is known, reserve for the whole file from the size hint.
        if !self.reserved && state.rows == 64 {
            self.reserved = true;
            if let Some(bytes) = state.options.size_hint_bytes {
                let per_row = (line.len() as u64 + 1).max(8);
                let rows =
                    usize::try_from((bytes / per_row).saturating_mul(103) / 100).unwrap_or(0);
                for s in &mut state.samples {
                    s.reserve(rows.min(1 << 32).saturating_sub(s.len()));
                }
            }
        }
        Ok(())
    }

    /// Plain `t,x,y,z` rows past the resolution rows in a large input, with a pool to parse on: the
    /// rest goes to [`parallel::read_blocks`].
    fn hand_off(&self, consumed: u64) -> bool {
        let state = &self.state;
        let large = consumed.max(state.options.size_hint_bytes.unwrap_or(0));
        state.rows >= RESOLUTION_ROWS
            && state.layout.as_ref().is_some_and(|l| l.fast_axes.is_some())
            && large >= self.tuning.min_bytes
            && parallel::pool_threads().is_some_and(|n| n >= self.tuning.min_threads)
    }
}

/// Decodes delimited text; samples are in m/s² on the source axes (the caller maps them).
pub(super) fn read_csv<R: Read>(
    reader: R,
    options: &IngestOptions,
) -> Result<(Columns, UnitsChoice, Option<TimeInfo>), IngestError> {
    read_csv_tuned(reader, options, Tuning::default())
}

/// [`read_csv`] with the parallel reader's `tuning` (the tests cross many tiny blocks).
fn read_csv_tuned<R: Read>(
    mut reader: R,
    options: &IngestOptions,
    tuning: Tuning,
) -> Result<(Columns, UnitsChoice, Option<TimeInfo>), IngestError> {
    let mut state = State {
        options,
        comment_units: None,
        header: None,
        layout: None,
        samples: [Vec::new(), Vec::new(), Vec::new()],
        extras: Default::default(),
        rows: 0,
    };
    let reserve = options.size_hint_bytes.map(|b| b / 16).unwrap_or(0);
    let reserve = usize::try_from(reserve.min(1 << 31)).unwrap_or(0);
    for s in &mut state.samples {
        s.reserve(reserve.min(1 << 20));
    }
    let mut sink = Sink {
        state,
        reserved: false,
        tuning,
    };
    if let Some(rest) = for_each_row(&mut reader, &mut sink)? {
        parallel::read_blocks(reader, rest, &mut sink.state, tuning)?;
    }
    let state = sink.state;
    if state.rows == 0 {
        return Err(IngestError::empty());
    }
    state.finish()
}
