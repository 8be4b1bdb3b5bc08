//! Delimited text (CSV, `;`-separated with decimal commas, tab-separated) → samples.
//!
//! Why a hand-written row parser: data rows are split in place over a fixed buffer (memchr for newlines,
//! a SWAR decimal parser that also finds where each field ends, see `number.rs`), so locating an error
//! (physical line, field, column name) costs nothing on the good path and nothing but the f32 samples
//! grows with the file. The `csv` crate reads the header and any quoted row, where quoting rules matter
//! and speed does not. After the first 1000 rows, a plain `t,x,y,z` row (1–7 digits either side of the
//! mark, nothing else in the cells, `\n` or `\r\n` after it) takes `fast_row` straight from the read
//! buffer, before any newline search: four `number::parse_fixed` calls and the common-bin time step, no
//! per-column dispatch, and it reports where the row ends; anything else falls back, before anything is
//! recorded, to the general path, whose errors are the ones users see. Measured (contended 2-core dev
//! VM, best of 3, same session): 8-hour 1 kHz file (1.18 GB), user 3.16 → 2.38 s (374 → 497 MB/s of
//! user CPU), sys 0.34 → 0.25 s, wall 4.26 → 2.72 s (278 → 435 MB/s), peak RSS 333 MiB both (≈ 1.0×
//! the decoded f32 samples). Earlier: user 4.79 → 3.13 s for the fixed-shape parser; criterion
//! 20-minute table 207 → 306 MiB/s wall; `csv::ByteRecord` + fast-float2 with no checks ~230 MB/s.
//! Tried and slower (user 2.36 → 2.75 s): finding the three separators and the `\n` first (SWAR masks
//! over 64 bytes) so the four number parses are independent: the loop is bound by instructions, not
//! by the chained loads. A 4 MiB read buffer changed nothing.
//! Only the decoded f32 samples grow with the file (plus the timestamps, and only when interpolation
//! of irregular stamps was asked for).

use super::columns::{HeaderLayout, layout_from_header};
use super::error::{IngestError, IngestErrorKind};
use super::lines::{LineSink, for_each_row};
use super::number;
use super::time::{IsoStamp, TimeChecker, TimeKind, decimal_resolution, parse_iso8601};
use super::units::{Units, hint_from_comment};
use super::{Columns, IngestOptions, TimeInfo};
use std::io::Read;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    Skip,
    Time,
    Accel(usize),
}

/// The first ISO stamp; later stamps are seconds after it.
#[derive(Clone, Copy, Debug)]
struct IsoOrigin {
    unix_s: i64,
    nanos: u32,
}

struct TimeColumn {
    index: usize,
    kind: TimeKind,
    checker: TimeChecker,
    iso_origin: Option<IsoOrigin>,
    first_value: Option<f64>,
}

/// Decided at the first data row.
struct Layout {
    sep: u8,
    decimal_comma: bool,
    roles: Vec<Role>,
    expected_fields: usize,
    names: Vec<String>,
    accel_columns: [usize; 3],
    scale: f64,
    time: Option<TimeColumn>,
    /// A time column holding numbers (not ISO 8601 text): the hot path.
    numeric_time: bool,
    /// Set for the common `t,x,y,z` shape: the axis each of columns 1–3 feeds.
    fast_axes: Option<[usize; 3]>,
}

struct State<'o> {
    options: &'o IngestOptions,
    comment_units: Option<Units>,
    header: Option<(Vec<String>, u8, HeaderLayout)>,
    layout: Option<Layout>,
    units: Option<(Units, bool)>,
    samples: [Vec<f32>; 3],
    rows: u64,
}

fn is_blank(line: &[u8]) -> bool {
    line.iter().all(u8::is_ascii_whitespace)
}

fn show(cell: &[u8]) -> String {
    let s = String::from_utf8_lossy(cell);
    let s = s.trim();
    if s.chars().count() > 40 {
        format!("{}…", s.chars().take(40).collect::<String>())
    } else {
        s.to_string()
    }
}

/// Separator priority tab > `;` > `,`: a `;` or tab file may use `,` as its decimal mark.
fn sniff_separator(line: &[u8]) -> u8 {
    if line.contains(&b'\t') {
        b'\t'
    } else if line.contains(&b';') {
        b';'
    } else {
        b','
    }
}

/// Splits one line with real CSV quoting rules (header and quoted rows only).
fn split_quoted(line: &[u8], sep: u8) -> Vec<Vec<u8>> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .delimiter(sep)
        .flexible(true)
        .from_reader(line);
    let mut record = csv::ByteRecord::new();
    match reader.read_byte_record(&mut record) {
        Ok(true) => record.iter().map(|f| f.to_vec()).collect(),
        _ => line.split(|&b| b == sep).map(<[u8]>::to_vec).collect(),
    }
}

fn trim(cell: &[u8]) -> &[u8] {
    let start = cell
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(cell.len());
    let end = cell
        .iter()
        .rposition(|b| !b.is_ascii_whitespace())
        .map_or(start, |e| e + 1);
    &cell[start..end.max(start)]
}

/// Parses a whole cell as a number (slow path: header sniffing, quoted rows).
fn parse_cell(cell: &[u8], decimal_comma: bool) -> Option<f64> {
    let cell = trim(cell);
    let cell = cell
        .strip_prefix(b"\"")
        .and_then(|c| c.strip_suffix(b"\""))
        .unwrap_or(cell);
    let cell = trim(cell);
    let decimal = if decimal_comma { b',' } else { b'.' };
    match number::parse_partial(cell, decimal) {
        Some((v, used)) if used == cell.len() => Some(v),
        _ => None,
    }
}

fn looks_like_data(fields: &[Vec<u8>], sep: u8) -> bool {
    let decimal_comma = sep != b',';
    fields.iter().all(|f| {
        parse_cell(f, decimal_comma).is_some()
            || parse_iso8601(&String::from_utf8_lossy(f)).is_some()
    })
}

impl State<'_> {
    fn line(&mut self, line_no: u64, line: &[u8], padded: &[u8]) -> Result<(), IngestError> {
        if let Some(layout) = &mut self.layout {
            // Hottest path: a plain row after the first 1000 (which also measure the time resolution).
            // Comment and blank lines never pass it.
            // Hot path: data rows.
            if line.first() == Some(&b'#') || is_blank(line) {
                return Ok(());
            }
            self.rows += 1;
            return parse_row(layout, &mut self.samples, line, padded, line_no, self.rows);
        }
        let trimmed = trim(line);
        if trimmed.is_empty() {
            return Ok(());
        }
        if let Some(comment) = trimmed.strip_prefix(b"#") {
            if self.comment_units.is_none() && self.header.is_none() {
                self.comment_units = hint_from_comment(&String::from_utf8_lossy(comment));
            }
            return Ok(());
        }
        let sep = match &self.header {
            Some((_, sep, _)) => *sep,
            None => sniff_separator(line),
        };
        let fields = split_quoted(line, sep);
        if self.header.is_none() && !looks_like_data(&fields, sep) {
            let names: Vec<String> = fields
                .iter()
                .map(|f| String::from_utf8_lossy(trim(f)).into_owned())
                .collect();
            let layout = layout_from_header(&names).map_err(|m| {
                IngestError::new(IngestErrorKind::MissingColumns, m).at_line(line_no)
            })?;
            self.header = Some((names, sep, layout));
            return Ok(());
        }
        self.layout = Some(self.decide_layout(line_no, line, sep, &fields)?);
        self.rows += 1;
        match &mut self.layout {
            Some(layout) => parse_row(layout, &mut self.samples, line, padded, line_no, self.rows),
            None => Ok(()),
        }
    }

    fn decide_layout(
        &mut self,
        line_no: u64,
        line: &[u8],
        sep: u8,
        fields: &[Vec<u8>],
    ) -> Result<Layout, IngestError> {
        let decimal_comma = sep != b',' && line.contains(&b',');
        let (names, header_layout) = match self.header.take() {
            Some((names, _, layout)) => (names, layout),
            None => {
                let names: Vec<String> = match fields.len() {
                    4 => ["t", "x", "y", "z"].map(String::from).to_vec(),
                    3 => ["x", "y", "z"].map(String::from).to_vec(),
                    n => {
                        return Err(IngestError::new(
                            IngestErrorKind::MissingColumns,
                            format!(
                                "no header and {n} columns: without a header the columns must be \
                                 t,x,y,z (4) or x,y,z (3)"
                            ),
                        )
                        .at_line(line_no));
                    }
                };
                let layout = HeaderLayout {
                    time: (fields.len() == 4).then_some(0),
                    accel: if fields.len() == 4 {
                        [1, 2, 3]
                    } else {
                        [0, 1, 2]
                    },
                    units_hint: None,
                    time_name_says_ms: false,
                };
                (names, layout)
            }
        };
        let (units, assumed) = match (
            self.options.units,
            header_layout.units_hint,
            self.comment_units,
        ) {
            (Some(u), _, _) => (u, false),
            (None, Some(u), _) | (None, None, Some(u)) => (u, false),
            (None, None, None) => (Units::Ms2, true),
        };
        self.units = Some((units, assumed));
        let expected_fields = names.len();
        let mut roles = vec![Role::Skip; expected_fields];
        for (axis, &col) in header_layout.accel.iter().enumerate() {
            if let Some(r) = roles.get_mut(col) {
                *r = Role::Accel(axis);
            }
        }
        let time = match header_layout.time {
            Some(index) => {
                if let Some(r) = roles.get_mut(index) {
                    *r = Role::Time;
                }
                let cell = fields.get(index).map(|f| trim(f)).unwrap_or_default();
                let kind = if parse_iso8601(&String::from_utf8_lossy(cell)).is_some() {
                    TimeKind::Iso8601
                } else {
                    match parse_cell(cell, decimal_comma) {
                        Some(v) => TimeKind::from_numeric(v, header_layout.time_name_says_ms),
                        // Reported with its location by the row parser.
                        None => TimeKind::RelativeSeconds,
                    }
                };
                Some(TimeColumn {
                    index,
                    kind,
                    checker: TimeChecker::new(self.options.resample_irregular),
                    iso_origin: None,
                    first_value: None,
                })
            }
            None => None,
        };
        // Trailing columns nobody reads need not be split, only counted.
        let last_used = roles.iter().rposition(|r| *r != Role::Skip).unwrap_or(0);
        roles.truncate(last_used + 1);
        let numeric_time = time.as_ref().is_some_and(|t| t.kind != TimeKind::Iso8601);
        let fast_axes = match roles.as_slice() {
            [Role::Time, Role::Accel(a), Role::Accel(b), Role::Accel(c)]
                if numeric_time && expected_fields == 4 =>
            {
                Some([*a, *b, *c])
            }
            _ => None,
        };
        Ok(Layout {
            numeric_time,
            fast_axes,
            sep,
            decimal_comma,
            roles,
            expected_fields,
            accel_columns: header_layout.accel,
            names,
            scale: units.to_ms2(),
            time,
        })
    }

    fn finish(self) -> Result<(Columns, Units, bool, Option<TimeInfo>), IngestError> {
        let Some(layout) = self.layout else {
            return Err(IngestError::empty());
        };
        let (units, assumed) = self.units.unwrap_or((Units::Ms2, true));
        let names = layout.accel_columns.map(|c| {
            layout
                .names
                .get(c)
                .cloned()
                .unwrap_or_else(|| format!("column {}", c + 1))
        });
        let time = layout.time.map(|t| {
            let field = layout.names.get(t.index).cloned().unwrap_or_default();
            let start_unix_s = match (t.kind, t.iso_origin, t.first_value) {
                (TimeKind::Iso8601, Some(o), _) => {
                    Some(o.unix_s as f64 + f64::from(o.nanos) * 1e-9)
                }
                (TimeKind::EpochMillis, _, Some(v)) => Some(v * 1e-3),
                (TimeKind::EpochSeconds, _, Some(v)) => Some(v),
                _ => None,
            };
            TimeInfo {
                kind: t.kind,
                checker: t.checker,
                field,
                column: t.index as u64 + 1,
                start_unix_s,
            }
        });
        let [x, y, z] = self.samples;
        Ok((
            Columns {
                samples: [x, y, z],
                names,
            },
            units,
            assumed,
            time,
        ))
    }
}

struct Sink<'o> {
    state: State<'o>,
    reserved: bool,
}

impl LineSink for Sink<'_> {
    /// A plain row after the first 1000 (which also measure the time resolution), parsed straight
    /// from the read buffer. Comment and blank lines never pass it.
    #[inline(always)]
    fn whole_line(&mut self, rest: &[u8], valid: usize) -> Option<usize> {
        let state = &mut self.state;
        if state.rows < 1000 {
            return None;
        }
        let layout = state.layout.as_mut()?;
        let len = fast_row(layout, &mut state.samples, rest, valid)?;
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
}

/// Decodes delimited text; samples are in m/s² on the source axes (the caller maps them).
pub(super) fn read_csv<R: Read>(
    reader: R,
    options: &IngestOptions,
) -> Result<(Columns, Units, bool, Option<TimeInfo>), IngestError> {
    let mut state = State {
        options,
        comment_units: None,
        header: None,
        layout: None,
        units: None,
        samples: [Vec::new(), Vec::new(), Vec::new()],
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
    };
    for_each_row(reader, &mut sink)?;
    let state = sink.state;
    if state.rows == 0 {
        return Err(IngestError::empty());
    }
    state.finish()
}

#[cold]
fn cell_error(
    kind: IngestErrorKind,
    layout: &Layout,
    line_no: u64,
    col: usize,
    message: String,
) -> IngestError {
    let mut e = IngestError::new(kind, message)
        .at_line(line_no)
        .at_column(col as u64 + 1);
    if let Some(name) = layout.names.get(col) {
        e = e.with_field(name.clone());
    }
    e
}

/// End of the field that starts at `pos`.
#[inline]
fn field_end(line: &[u8], pos: usize, sep: u8) -> usize {
    match line.get(pos..).and_then(|rest| memchr::memchr(sep, rest)) {
        Some(i) => pos + i,
        None => line.len(),
    }
}

/// Parses the number at `pos`; returns it and the position of the separator (or line end) after it.
/// `padded` is `line` plus read-ahead bytes starting with a line break (see [`for_each_line`]).
#[inline]
fn number_at(
    line: &[u8],
    padded: &[u8],
    mut pos: usize,
    sep: u8,
    decimal_comma: bool,
) -> Option<(f64, usize)> {
    while line.get(pos) == Some(&b' ') {
        pos += 1;
    }
    let decimal = if decimal_comma { b',' } else { b'.' };
    let (v, used) = number::parse_partial(padded.get(pos..)?, decimal)?;
    if pos + used > line.len() {
        return None;
    }
    let mut end = pos + used;
    while line.get(end) == Some(&b' ') {
        end += 1;
    }
    match line.get(end) {
        None => Some((v, end)),
        Some(&b) if b == sep => Some((v, end)),
        Some(_) => None,
    }
}

fn parse_row(
    layout: &mut Layout,
    samples: &mut [Vec<f32>; 3],
    line: &[u8],
    padded: &[u8],
    line_no: u64,
    row: u64,
) -> Result<(), IngestError> {
    // A quote anywhere sends the whole row to the quoting rules up front: found only at a later cell,
    // the row's time would already have been pushed, and the quoted path would push it again (a bogus
    // "duplicate timestamp").
    if memchr::memchr(b'"', line).is_some() {
        return parse_quoted_row(layout, samples, line, line_no, row);
    }
    let sep = layout.sep;
    let mut pos = 0usize;
    let mut accel = [0f32; 3];
    for col in 0..layout.roles.len() {
        if col > 0 {
            if pos >= line.len() {
                return Err(truncated(layout, line_no, col));
            }
            pos += 1;
        }
        let role = layout.roles.get(col).copied().unwrap_or(Role::Skip);
        match role {
            Role::Skip => {
                if line.get(pos) == Some(&b'"') {
                    return parse_quoted_row(layout, samples, line, line_no, row);
                }
                pos = field_end(line, pos, sep);
            }
            Role::Time if layout.numeric_time => {
                match number_at(line, padded, pos, sep, layout.decimal_comma) {
                    Some((v, end)) => {
                        if row <= 1000
                            && let Some(t) = &mut layout.time
                        {
                            let cell = line.get(pos..end).unwrap_or_default();
                            t.checker.note_resolution(decimal_resolution(trim(cell)));
                        }
                        numeric_time(layout, v, line_no, col)?;
                        pos = end;
                    }
                    None if line.contains(&b'"') => {
                        return parse_quoted_row(layout, samples, line, line_no, row);
                    }
                    None => {
                        let end = field_end(line, pos, sep);
                        let cell = line.get(pos..end).unwrap_or_default();
                        return Err(time_cell(layout, cell, line_no, col, row)
                            .err()
                            .unwrap_or_else(|| bad_number(layout, line, pos, end, line_no, col)));
                    }
                }
            }
            Role::Time => {
                let end = field_end(line, pos, sep);
                let cell = line.get(pos..end).unwrap_or_default();
                time_cell(layout, cell, line_no, col, row)?;
                pos = end;
            }
            Role::Accel(axis) => match number_at(line, padded, pos, sep, layout.decimal_comma) {
                Some((v, end)) => {
                    accel[axis] = to_sample(layout, v, line_no, col)?;
                    pos = end;
                }
                None if line.contains(&b'"') => {
                    return parse_quoted_row(layout, samples, line, line_no, row);
                }
                None => {
                    let end = field_end(line, pos, sep);
                    return Err(bad_number(layout, line, pos, end, line_no, col));
                }
            },
        }
    }
    // Fields after the last one read still have to be there.
    if layout.expected_fields > layout.roles.len() {
        let rest = line.get(pos..).unwrap_or_default();
        let have = layout.roles.len() + memchr::memchr_iter(sep, rest).count();
        if have < layout.expected_fields {
            return Err(truncated(layout, line_no, have));
        }
    }
    for (s, v) in samples.iter_mut().zip(accel) {
        s.push(v);
    }
    Ok(())
}

/// The common shape, `t,x,y,z` with plain decimals and nothing else in the cells, in one pass with
/// [`number::parse_fixed`]. `None` (any other text, a non-finite sample) hands the row to the general
/// path before anything is recorded, so its errors and their locations are the ones users see; the
/// values are bit-identical to the general path's. Only a time step in the common histogram bin is
/// taken here (`TimeChecker::push_fast`); any other step, and every error, is the general path's, so
/// the good path returns no error value. `rest` starts at the row and runs past it; only its first
/// `valid` bytes are data. Returns the index of the `\n` that ends the row (after `\r` for CRLF), below
/// `valid`.
#[inline(always)]
fn fast_row(
    layout: &mut Layout,
    samples: &mut [Vec<f32>; 3],
    padded: &[u8],
    valid: usize,
) -> Option<usize> {
    let axes = layout.fast_axes?;
    let sep = layout.sep;
    let decimal = if layout.decimal_comma { b',' } else { b'.' };
    // A line break ends a digit run and is neither a separator nor a decimal mark: no field runs into
    // the next line, and bytes past `valid` (stale) are only ever read ahead, never taken.
    let (t, mut end) = number::parse_fixed(padded, decimal)?;
    let mut accel = [0f64; 3];
    for a in &mut accel {
        if *padded.get(end)? != sep {
            return None;
        }
        let (v, used) = number::parse_fixed(padded.get(end + 1..)?, decimal)?;
        *a = v;
        end += 1 + used;
    }
    // A number cannot run into a `\n` (not a digit), so every byte up to it is data once it is < valid.
    let len = match *padded.get(end)? {
        b'\n' => end,
        b'\r' if padded.get(end + 1) == Some(&b'\n') => end + 1,
        _ => return None,
    };
    if len >= valid {
        return None;
    }
    let scale = layout.scale;
    let accel = accel.map(|v| (v * scale) as f32);
    if !accel.iter().all(|s| s.is_finite()) {
        return None;
    }
    let time = layout.time.as_mut()?;
    if time.first_value.is_none() {
        time.first_value = Some(t);
    }
    if !time.checker.push_fast(t) {
        return None;
    }
    for (axis, v) in axes.into_iter().zip(accel) {
        if let Some(s) = samples.get_mut(axis) {
            s.push(v);
        }
    }
    Some(len)
}

#[cold]
fn truncated(layout: &Layout, line_no: u64, have: usize) -> IngestError {
    cell_error(
        IngestErrorKind::TruncatedRow,
        layout,
        line_no,
        have,
        format!(
            "truncated row: {have} field(s) where the layout has {}",
            layout.expected_fields
        ),
    )
}

#[cold]
fn bad_number(
    layout: &Layout,
    line: &[u8],
    pos: usize,
    end: usize,
    line_no: u64,
    col: usize,
) -> IngestError {
    let cell = line.get(pos..end).unwrap_or_default();
    let message = if trim(cell).is_empty() {
        "empty cell where a number is expected".to_string()
    } else {
        format!("not a number: {:?}", show(cell))
    };
    cell_error(IngestErrorKind::NotANumber, layout, line_no, col, message)
}

#[inline]
fn to_sample(layout: &Layout, v: f64, line_no: u64, col: usize) -> Result<f32, IngestError> {
    let s = (v * layout.scale) as f32;
    if s.is_finite() {
        Ok(s)
    } else {
        Err(cell_error(
            IngestErrorKind::NonFinite,
            layout,
            line_no,
            col,
            format!("not a finite number (or beyond the f32 range): {v}"),
        ))
    }
}

/// The hot path of a numeric time cell already parsed as `v`.
#[inline]
fn numeric_time(layout: &mut Layout, v: f64, line_no: u64, col: usize) -> Result<(), IngestError> {
    let Layout { names, time, .. } = layout;
    let Some(time) = time else {
        return Ok(());
    };
    if !v.is_finite() {
        let name = names.get(col).map(String::as_str).unwrap_or("t");
        return Err(IngestError::new(
            IngestErrorKind::NonFinite,
            format!("time is not a finite number: {v}"),
        )
        .at_line(line_no)
        .at_column(col as u64 + 1)
        .with_field(name));
    }
    if time.first_value.is_none() {
        time.first_value = Some(v);
    }
    let name = names.get(col).map(String::as_str).unwrap_or("t");
    time.checker.push(v, line_no, name, col as u64 + 1)
}

fn time_cell(
    layout: &mut Layout,
    cell: &[u8],
    line_no: u64,
    col: usize,
    row: u64,
) -> Result<(), IngestError> {
    let Layout {
        names,
        time,
        decimal_comma,
        ..
    } = layout;
    let decimal_comma = *decimal_comma;
    let name = names.get(col).map(String::as_str).unwrap_or("t");
    let Some(time) = time else {
        return Ok(());
    };
    let value = if time.kind == TimeKind::Iso8601 {
        let stamp: Option<IsoStamp> = std::str::from_utf8(cell).ok().and_then(parse_iso8601);
        let Some(stamp) = stamp else {
            return Err(IngestError::new(
                IngestErrorKind::BadTimestamp,
                format!("not an ISO 8601 time: {:?}", show(cell)),
            )
            .at_line(line_no)
            .at_column(col as u64 + 1)
            .with_field(name));
        };
        let origin = *time.iso_origin.get_or_insert(IsoOrigin {
            unix_s: stamp.unix_s,
            nanos: stamp.nanos,
        });
        if row <= 1000 {
            time.checker
                .note_resolution(10f64.powi(-(stamp.fraction_digits.min(9) as i32)));
        }
        (stamp.unix_s - origin.unix_s) as f64
            + (f64::from(stamp.nanos) - f64::from(origin.nanos)) * 1e-9
    } else {
        let cell = trim(cell);
        let decimal = if decimal_comma { b',' } else { b'.' };
        let parsed = match number::parse_partial(cell, decimal) {
            Some((v, used)) if used == cell.len() => Some(v),
            _ => None,
        };
        match parsed {
            Some(v) if v.is_finite() => {
                if row <= 1000 {
                    time.checker.note_resolution(decimal_resolution(trim(cell)));
                }
                if time.first_value.is_none() {
                    time.first_value = Some(v);
                }
                v
            }
            Some(v) => {
                return Err(IngestError::new(
                    IngestErrorKind::NonFinite,
                    format!("time is not a finite number: {v}"),
                )
                .at_line(line_no)
                .at_column(col as u64 + 1)
                .with_field(name));
            }
            None => {
                let message = if trim(cell).is_empty() {
                    "empty time cell".to_string()
                } else {
                    format!("time is not a number: {:?}", show(cell))
                };
                return Err(IngestError::new(IngestErrorKind::NotANumber, message)
                    .at_line(line_no)
                    .at_column(col as u64 + 1)
                    .with_field(name));
            }
        }
    };
    time.checker.push(value, line_no, name, col as u64 + 1)
}

/// Rows with quotes go through the `csv` crate's quoting rules, then the same cell checks.
fn parse_quoted_row(
    layout: &mut Layout,
    samples: &mut [Vec<f32>; 3],
    line: &[u8],
    line_no: u64,
    row: u64,
) -> Result<(), IngestError> {
    let fields = split_quoted(line, layout.sep);
    if fields.len() < layout.expected_fields {
        return Err(truncated(layout, line_no, fields.len()));
    }
    let mut accel = [0f32; 3];
    for (col, cell) in fields.iter().enumerate().take(layout.roles.len()) {
        match layout.roles.get(col).copied().unwrap_or(Role::Skip) {
            Role::Skip => {}
            Role::Time => time_cell(layout, cell, line_no, col, row)?,
            Role::Accel(axis) => match parse_cell(cell, layout.decimal_comma) {
                Some(v) => accel[axis] = to_sample(layout, v, line_no, col)?,
                None => return Err(bad_number(layout, cell, 0, cell.len(), line_no, col)),
            },
        }
    }
    for (s, v) in samples.iter_mut().zip(accel) {
        s.push(v);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{IngestOptions, decode};
    use crate::Axis;

    /// 3000 rows of `t,x,y,z`; `sep` joins the cells (", " keeps every row off the fast path).
    fn table(sep: &str, fault: Option<(usize, usize, &str)>) -> String {
        let mut out = String::from("t,x,y,z\n");
        for i in 0..3000 {
            let t = format!("{:.3}", i as f64 / 1000.0);
            let v = |k: f64| {
                format!(
                    "{:.6}",
                    (k * i as f64).sin() * if k > 0.2 { -1.0 } else { 1.0 }
                )
            };
            let mut cells = [t, v(0.1), v(0.3), v(0.7)];
            if let Some((row, col, text)) = fault
                && row == i
                && let Some(c) = cells.get_mut(col)
            {
                *c = text.to_string();
            }
            out.push_str(&cells.join(sep));
            out.push('\n');
        }
        out
    }

    fn options() -> IngestOptions {
        IngestOptions {
            file_name: Some("t.csv".into()),
            ..IngestOptions::default()
        }
    }

    #[test]
    fn fast_rows_decode_as_the_general_path_does() {
        let fast = decode(table(",", None).as_bytes(), &options()).unwrap();
        let general = decode(table(", ", None).as_bytes(), &options()).unwrap();
        assert_eq!(fast.recording, general.recording);
        assert_eq!(fast.recording.len(), 3000);
        // Row 2500 (line 2502), z = −sin(0.7 · 2500) printed with 6 decimals, against the text.
        let z: f64 = format!("{:.6}", -(0.7f64 * 2500.0).sin()).parse().unwrap();
        assert_eq!(fast.recording.axis(Axis::Z)[2500], z as f32);
    }

    /// A reader handing out `n` bytes per call, so rows straddle the read buffer's refills.
    struct Chunks<'a>(&'a [u8], usize);
    impl std::io::Read for Chunks<'_> {
        fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
            let n = self.1.min(out.len()).min(self.0.len());
            let (head, rest) = self.0.split_at(n);
            out[..n].copy_from_slice(head);
            self.0 = rest;
            Ok(n)
        }
    }

    #[test]
    fn rows_taken_from_the_buffer_match_the_general_path_across_refills_and_crlf() {
        // ~5 MB: rows cross the 1 MiB buffer's refills at every offset the 4093-byte reads give.
        let big = |sep: &str| table(sep, None).repeat(50).replace("t,x,y,z\n", "");
        let header = "t,x,y,z\n";
        let rows = |sep: &str| {
            // Times must increase: renumber the repeated rows with 6-decimal stamps.
            big(sep)
                .lines()
                .enumerate()
                .map(|(i, l)| {
                    let rest = l.split_once(sep).map_or("", |(_, r)| r);
                    format!("{:.6}{sep}{rest}", i as f64 / 1000.0)
                })
                .collect::<Vec<_>>()
        };
        for eol in ["\n", "\r\n"] {
            let fast = format!("{header}{}{eol}", rows(",").join(eol));
            let general = format!("{header}{}{eol}", rows(", ").join(eol));
            let f = decode(Chunks(fast.as_bytes(), 4093), &options()).unwrap();
            let g = decode(general.as_bytes(), &options()).unwrap();
            assert_eq!(f.recording.len(), 150_000);
            assert_eq!(f.recording, g.recording, "{eol:?}");
        }
    }

    #[test]
    fn faults_past_the_first_rows_keep_their_located_errors() {
        // (column index, cell text, expected 1-based column of the error).
        for (col, text, column) in [
            (0, "2.499", 1),
            (0, "2.498", 1),
            (2, "abc", 3),
            (3, "", 4),
            (1, "1e999", 2),
            (0, "t", 1),
        ] {
            let fast = decode(table(",", Some((2500, col, text))).as_bytes(), &options());
            let general = decode(table(", ", Some((2500, col, text))).as_bytes(), &options());
            let (Err(f), Err(g)) = (fast, general) else {
                panic!("{text:?} in column {column} was accepted");
            };
            assert_eq!(
                (f.line, f.column),
                (Some(2502), Some(column)),
                "{text:?}: {f}"
            );
            assert_eq!(
                (f.kind, &f.field),
                (g.kind, &g.field),
                "{text:?}: {f} vs {g}"
            );
        }
        // A quoted cell is not an error: the general path reads it.
        let quoted = decode(
            table(",", Some((2500, 2, "\"0.5\""))).as_bytes(),
            &options(),
        )
        .unwrap();
        assert_eq!(quoted.recording.axis(Axis::Y)[2500], 0.5);
    }
}
