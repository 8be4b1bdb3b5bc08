//! Any data row of the decided layout, split in place: skipped columns are only stepped over, numbers
//! are read where they start (the parser also finds where each field ends), and every failure is an
//! error located by line, column and column name. These are the errors users see: the fast path
//! hands every row it cannot take to this one before recording anything.

use super::cell::{bad_number, time_cell, to_sample, truncated};
use super::quoted::parse_quoted_row;
use super::sniff::{Layout, Role};
use crate::ingest::error::IngestError;
use crate::ingest::number;

/// Parses data row `row` (1-based) at physical line `line_no` and records its samples. `padded` is
/// `line` plus read-ahead bytes starting with a line break (see [`LineSink::line`]).
///
/// [`LineSink::line`]: crate::ingest::lines::LineSink::line
pub(super) fn parse_row(
    layout: &mut Layout,
    samples: &mut [Vec<f32>; 3],
    extras: &mut [Vec<f32>; 6],
    line: &[u8],
    padded: &[u8],
    line_no: u64,
    row: u64,
) -> Result<(), IngestError> {
    // A quote anywhere sends the whole row to the quoting rules up front: found only at a later cell,
    // the row's time would already have been pushed, and the quoted path would push it again (a bogus
    // "duplicate timestamp"). Past this check the row holds no quote.
    if memchr::memchr(b'"', line).is_some() {
        return parse_quoted_row(layout, samples, extras, line, line_no, row);
    }
    let sep = layout.sep;
    let mut pos = 0usize;
    let mut accel = [0f32; 3];
    let mut extra = [0f32; 6];
    for col in 0..layout.roles.len() {
        if col > 0 {
            if pos >= line.len() {
                return Err(truncated(layout, line_no, col));
            }
            pos += 1;
        }
        let role = layout.roles.get(col).copied().unwrap_or(Role::Skip);
        match role {
            Role::Skip => pos = field_end(line, pos, sep),
            Role::Time if layout.numeric_time => {
                match number_at(line, padded, pos, sep, layout.decimal) {
                    Some((v, end)) => {
                        if let Some(time) = &mut layout.time {
                            let cell = line.get(pos..end).unwrap_or_default();
                            time.push_number(v, cell, row, line_no)?;
                        }
                        pos = end;
                    }
                    None => {
                        // Not a plain number: the time rules name what is wrong with the cell.
                        let end = field_end(line, pos, sep);
                        let cell = line.get(pos..end).unwrap_or_default();
                        return Err(time_cell(layout, cell, line_no, row)
                            .err()
                            .unwrap_or_else(|| bad_number(layout, cell, line_no, col)));
                    }
                }
            }
            Role::Time => {
                let end = field_end(line, pos, sep);
                let cell = line.get(pos..end).unwrap_or_default();
                time_cell(layout, cell, line_no, row)?;
                pos = end;
            }
            Role::Accel(axis) => match number_at(line, padded, pos, sep, layout.decimal) {
                Some((v, end)) => {
                    accel[axis] = to_sample(layout, v, line_no, col)?;
                    pos = end;
                }
                None => {
                    let end = field_end(line, pos, sep);
                    let cell = line.get(pos..end).unwrap_or_default();
                    return Err(bad_number(layout, cell, line_no, col));
                }
            },
            Role::Extra(k) => match number_at(line, padded, pos, sep, layout.decimal) {
                Some((v, end)) => {
                    extra[k] = to_sample(layout, v, line_no, col)?;
                    pos = end;
                }
                None => {
                    let end = field_end(line, pos, sep);
                    let cell = line.get(pos..end).unwrap_or_default();
                    return Err(bad_number(layout, cell, line_no, col));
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
    push_extras(layout, extras, extra);
    Ok(())
}

/// Records a row's extra-channel samples, for the channels the layout has.
#[inline]
pub(super) fn push_extras(layout: &Layout, extras: &mut [Vec<f32>; 6], row: [f32; 6]) {
    for ((s, v), col) in extras.iter_mut().zip(row).zip(layout.extra_columns) {
        if col.is_some() {
            s.push(v);
        }
    }
}

/// End of the field that starts at `pos`.
#[inline]
fn field_end(line: &[u8], pos: usize, sep: u8) -> usize {
    match line.get(pos..).and_then(|rest| memchr::memchr(sep, rest)) {
        Some(i) => pos + i,
        None => line.len(),
    }
}

/// Parses the number at `pos` (spaces around it allowed); returns it and the position of the separator
/// (or line end) after it. `None` when anything else is in the cell.
#[inline]
fn number_at(
    line: &[u8],
    padded: &[u8],
    mut pos: usize,
    sep: u8,
    decimal: u8,
) -> Option<(f64, usize)> {
    while line.get(pos) == Some(&b' ') {
        pos += 1;
    }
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
