//! One cell of a data row → a sample, a time step or an error located by line, column and column name
//! (the rules the general and the quoted rows share).

use super::sniff::Layout;
use crate::ingest::error::{IngestError, IngestErrorKind, show_cell};
use crate::ingest::number;

/// Parses a whole cell as a number, surrounding quotes allowed (header sniffing, quoted rows).
pub(super) fn parse_cell(cell: &[u8], decimal: u8) -> Option<f64> {
    let cell = cell.trim_ascii();
    let cell = cell
        .strip_prefix(b"\"")
        .and_then(|c| c.strip_suffix(b"\""))
        .unwrap_or(cell);
    let cell = cell.trim_ascii();
    match number::parse_partial(cell, decimal) {
        Some((v, used)) if used == cell.len() => Some(v),
        _ => None,
    }
}

/// An acceleration value in m/s² as the stored f32; beyond the f32 range is an error.
#[inline]
pub(super) fn to_sample(
    layout: &Layout,
    v: f64,
    line_no: u64,
    col: usize,
) -> Result<f32, IngestError> {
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

/// A time cell's text through the time column's rules (without a time column there is nothing to read).
pub(super) fn time_cell(
    layout: &mut Layout,
    cell: &[u8],
    line_no: u64,
    row: u64,
) -> Result<(), IngestError> {
    let decimal = layout.decimal;
    match &mut layout.time {
        Some(time) => time.push_cell(cell, decimal, row, line_no),
        None => Ok(()),
    }
}

#[cold]
pub(super) fn truncated(layout: &Layout, line_no: u64, have: usize) -> IngestError {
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

/// `cell` (column `col`, 0-based) should hold a number and does not.
#[cold]
pub(super) fn bad_number(layout: &Layout, cell: &[u8], line_no: u64, col: usize) -> IngestError {
    let message = if cell.trim_ascii().is_empty() {
        "empty cell where a number is expected".to_string()
    } else {
        format!("not a number: {:?}", show_cell(cell))
    };
    cell_error(IngestErrorKind::NotANumber, layout, line_no, col, message)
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
