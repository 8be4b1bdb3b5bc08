//! The shape of a delimited file, read from its first lines: the separator, whether a line is a header or
//! data, and the [`Layout`] every data row is then read by (decided once, at the first data row).

use super::cell::parse_cell;
use crate::ingest::IngestOptions;
use crate::ingest::columns::{HeaderLayout, layout_from_header};
use crate::ingest::error::{IngestError, IngestErrorKind};
use crate::ingest::time::{TimeColumn, TimeKind, parse_iso8601};
use crate::ingest::units::{FileUnits, Units, UnitsChoice, choose};

/// What a column of a data row feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Role {
    Skip,
    Time,
    Accel(usize),
    /// An extra channel, by position in [`crate::Channel::EXTRA`].
    Extra(usize),
}

/// A header line: its column names, its separator and what the names say.
pub(super) struct Header {
    /// Its physical line.
    pub line_no: u64,
    pub names: Vec<String>,
    pub sep: u8,
    pub layout: HeaderLayout,
}

/// Decided at the first data row.
pub(super) struct Layout {
    pub sep: u8,
    /// The decimal mark, `.` or `,`.
    pub decimal: u8,
    /// Roles up to the last column read (trailing unread columns are only counted).
    pub roles: Vec<Role>,
    pub expected_fields: usize,
    pub names: Vec<String>,
    pub accel_columns: [usize; 3],
    /// The column of each extra channel present, by position in [`crate::Channel::EXTRA`].
    pub extra_columns: [Option<usize>; 6],
    /// The units read in, and what the report says of them.
    pub units: UnitsChoice,
    /// To m/s².
    pub scale: f64,
    pub time: Option<TimeColumn>,
    /// A time column holding numbers (not ISO 8601 text): the hot path.
    pub numeric_time: bool,
    /// Set for the common `t,x,y,z` shape: the axis each of columns 1–3 feeds.
    pub fast_axes: Option<[usize; 3]>,
}

/// Separator priority tab > `;` > `,`: a `;` or tab file may use `,` as its decimal mark.
pub(super) fn sniff_separator(line: &[u8]) -> u8 {
    if line.contains(&b'\t') {
        b'\t'
    } else if line.contains(&b';') {
        b';'
    } else {
        b','
    }
}

/// Every cell a number or an ISO 8601 stamp: a data row, not a header.
pub(super) fn looks_like_data(fields: &[Vec<u8>], sep: u8) -> bool {
    let decimal = if sep != b',' { b',' } else { b'.' };
    fields.iter().all(|f| {
        parse_cell(f, decimal).is_some() || parse_iso8601(&String::from_utf8_lossy(f)).is_some()
    })
}

impl Header {
    /// The header at physical line `line_no`, split into `fields` with separator `sep`.
    pub(super) fn read(line_no: u64, fields: &[Vec<u8>], sep: u8) -> Result<Self, IngestError> {
        let names: Vec<String> = fields
            .iter()
            .map(|f| String::from_utf8_lossy(f.trim_ascii()).into_owned())
            .collect();
        let layout = layout_from_header(&names)
            .map_err(|m| IngestError::new(IngestErrorKind::MissingColumns, m).at_line(line_no))?;
        Ok(Self {
            line_no,
            names,
            sep,
            layout,
        })
    }
}

impl Layout {
    /// Decides the layout at the first data row (`line`, split into `fields` with `sep`), from the header
    /// if there was one, else from the column count (`t,x,y,z` or `x,y,z`). Units: the request, then the
    /// header's hint, then a `#` comment's (at its line); m/s² assumed when nothing says. A request that
    /// contradicts the file is refused unless overridden.
    pub(super) fn decide(
        line_no: u64,
        line: &[u8],
        sep: u8,
        fields: &[Vec<u8>],
        header: Option<Header>,
        options: &IngestOptions,
        comment_units: Option<(Units, u64)>,
    ) -> Result<Self, IngestError> {
        let decimal_comma = sep != b',' && line.contains(&b',');
        let decimal = if decimal_comma { b',' } else { b'.' };
        let (header_line, names, header_layout) = match header {
            Some(h) => (Some(h.line_no), h.names, h.layout),
            None => {
                let (names, layout) = headless(line_no, fields.len())?;
                (None, names, layout)
            }
        };
        let from_header = header_layout.units_hint.map(|units| {
            let column = header_layout.units_hint_column;
            FileUnits {
                units,
                place: "the header",
                line: header_line,
                column: column.map(|c| c as u64 + 1),
                field: column.and_then(|c| names.get(c).cloned()),
            }
        });
        let from_comment = comment_units.map(|(units, line)| FileUnits {
            units,
            place: "a # comment",
            line: Some(line),
            column: None,
            field: None,
        });
        let units = choose(
            options.units,
            from_header.or(from_comment),
            options.units_override,
        )?;
        let expected_fields = names.len();
        let mut roles = vec![Role::Skip; expected_fields];
        for (axis, &col) in header_layout.accel.iter().enumerate() {
            if let Some(r) = roles.get_mut(col) {
                *r = Role::Accel(axis);
            }
        }
        for (k, col) in header_layout.extras.iter().enumerate() {
            if let Some(r) = col.and_then(|c| roles.get_mut(c)) {
                *r = Role::Extra(k);
            }
        }
        let time = match header_layout.time {
            Some(index) => {
                if let Some(r) = roles.get_mut(index) {
                    *r = Role::Time;
                }
                let cell = fields
                    .get(index)
                    .map(|f| f.trim_ascii())
                    .unwrap_or_default();
                let kind = if parse_iso8601(&String::from_utf8_lossy(cell)).is_some() {
                    TimeKind::Iso8601
                } else {
                    match parse_cell(cell, decimal) {
                        Some(v) => TimeKind::from_numeric(v, header_layout.time_name_says_ms),
                        // Reported with its location by the row parser.
                        None => TimeKind::RelativeSeconds,
                    }
                };
                let field = names.get(index).cloned().unwrap_or_else(|| "t".to_string());
                Some(TimeColumn::new(
                    index,
                    field,
                    kind,
                    options.resample_irregular,
                ))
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
        Ok(Self {
            numeric_time,
            fast_axes,
            sep,
            decimal,
            roles,
            expected_fields,
            accel_columns: header_layout.accel,
            extra_columns: header_layout.extras,
            names,
            scale: units.units.to_ms2(),
            units,
            time,
        })
    }
}

/// Without a header the columns must be `t,x,y,z` (4) or `x,y,z` (3).
fn headless(line_no: u64, fields: usize) -> Result<(Vec<String>, HeaderLayout), IngestError> {
    let names: Vec<String> = match fields {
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
        time: (fields == 4).then_some(0),
        accel: if fields == 4 { [1, 2, 3] } else { [0, 1, 2] },
        extras: [None; 6],
        units_hint: None,
        units_hint_column: None,
        time_name_says_ms: false,
    };
    Ok((names, layout))
}
