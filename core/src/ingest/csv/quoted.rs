//! Lines with quotes (the header, and any data row holding a `"`) split by the `csv` crate's quoting
//! rules, where quoting matters and speed does not; the cells then go through the same checks as the
//! general rows.

use super::cell::{bad_number, parse_cell, time_cell, to_sample, truncated};
use super::general::push_extras;
use super::sniff::{Layout, Role};
use crate::ingest::error::IngestError;

/// Splits one line with real CSV quoting rules.
pub(super) fn split_quoted(line: &[u8], sep: u8) -> Vec<Vec<u8>> {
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

/// Data row `row` (1-based) at physical line `line_no`, holding a quote: split, then the cell checks.
pub(super) fn parse_quoted_row(
    layout: &mut Layout,
    samples: &mut [Vec<f32>; 3],
    extras: &mut [Vec<f32>; 6],
    line: &[u8],
    line_no: u64,
    row: u64,
) -> Result<(), IngestError> {
    let fields = split_quoted(line, layout.sep);
    if fields.len() < layout.expected_fields {
        return Err(truncated(layout, line_no, fields.len()));
    }
    let mut accel = [0f32; 3];
    let mut extra = [0f32; 6];
    for (col, cell) in fields.iter().enumerate().take(layout.roles.len()) {
        match layout.roles.get(col).copied().unwrap_or(Role::Skip) {
            Role::Skip => {}
            Role::Time => time_cell(layout, cell, line_no, row)?,
            Role::Accel(axis) => match parse_cell(cell, layout.decimal) {
                Some(v) => accel[axis] = to_sample(layout, v, line_no, col)?,
                None => return Err(bad_number(layout, cell, line_no, col)),
            },
            Role::Extra(k) => match parse_cell(cell, layout.decimal) {
                Some(v) => extra[k] = to_sample(layout, v, line_no, col)?,
                None => return Err(bad_number(layout, cell, line_no, col)),
            },
        }
    }
    for (s, v) in samples.iter_mut().zip(accel) {
        s.push(v);
    }
    push_extras(layout, extras, extra);
    Ok(())
}
