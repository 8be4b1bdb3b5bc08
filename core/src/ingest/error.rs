//! The one error type of the ingest layer: what was wrong and exactly where in the file.

use serde::{Deserialize, Serialize};

/// Stable, machine-readable reason an upload was refused (the problem document's `code`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum IngestErrorKind {
    /// The file holds no samples.
    Empty,
    /// Reading the input failed (not a content problem).
    Io,
    /// A row has fewer fields than the layout needs.
    TruncatedRow,
    /// A cell that should hold a number does not.
    #[serde(rename = "non_numeric_cell")]
    NotANumber,
    /// A cell holds NaN or ±infinity.
    NonFinite,
    /// A timestamp cell cannot be read as a time.
    BadTimestamp,
    /// Two consecutive rows carry the same time.
    DuplicateTimestamp,
    /// Time goes backwards.
    NonMonotonicTime,
    /// A step between timestamps is a missing-samples gap.
    TimestampGap,
    /// Steps between timestamps vary by more than 1 % beyond the stamps' resolution.
    TimestampJitter,
    /// No time column and no declared rate (or raw data without a rate).
    SampleRateRequired,
    /// The declared rate and the timestamps disagree by more than 1 %.
    SampleRateMismatch,
    /// A rate that is not a finite number above 0 Hz.
    InvalidSampleRate,
    /// The x, y, z columns cannot be identified.
    MissingColumns,
    /// The units are not m/s², g or mg.
    UnknownUnits,
    /// Malformed JSON or a JSON value of the wrong type.
    InvalidJson,
    /// Raw binary (or a WAV data chunk) whose length is not a whole number of samples (frames).
    PartialSample,
    /// A line longer than the parser accepts (binary data read as text, or a broken file).
    LineTooLong,
    /// The format could not be recognised.
    UnknownFormat,
    /// A WAV file whose RIFF structure is broken or truncated, or whose encoding is not read.
    InvalidWav,
    /// Integer PCM WAV without `scale_ms2_per_unit`, or a scale that does not fit the channels.
    InvalidScale,
    /// A WAV channel list (`channels`) that does not fit the file.
    InvalidChannels,
    /// The request names units the file contradicts (a header hint, a `units=` comment, JSON `units`).
    UnitsConflict,
}

impl IngestErrorKind {
    /// The stable snake_case code (same string as the serde form).
    pub fn code(self) -> &'static str {
        match self {
            Self::Empty => "empty",
            Self::Io => "io",
            Self::TruncatedRow => "truncated_row",
            Self::NotANumber => "non_numeric_cell",
            Self::NonFinite => "non_finite",
            Self::BadTimestamp => "bad_timestamp",
            Self::DuplicateTimestamp => "duplicate_timestamp",
            Self::NonMonotonicTime => "non_monotonic_time",
            Self::TimestampGap => "timestamp_gap",
            Self::TimestampJitter => "timestamp_jitter",
            Self::SampleRateRequired => "sample_rate_required",
            Self::SampleRateMismatch => "sample_rate_mismatch",
            Self::InvalidSampleRate => "invalid_sample_rate",
            Self::MissingColumns => "missing_columns",
            Self::UnknownUnits => "unknown_units",
            Self::InvalidJson => "invalid_json",
            Self::PartialSample => "partial_sample",
            Self::LineTooLong => "line_too_long",
            Self::UnknownFormat => "unknown_format",
            Self::InvalidWav => "invalid_wav",
            Self::InvalidScale => "invalid_scale",
            Self::InvalidChannels => "invalid_channels",
            Self::UnitsConflict => "units_conflict",
        }
    }
}

impl std::fmt::Display for IngestErrorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.code())
    }
}

/// Why a file could not be decoded, located for an RFC 9457 problem document.
///
/// `line` and `column` are 1-based; `line` is the physical line in the file (comment and blank lines
/// count), `column` the 1-based field index in CSV or the character column in JSON. `byte_offset` locates
/// problems in raw binary. Display: `line 12, column 3 (z_g): not a number: "abc"`, or
/// `empty: the file holds no samples` when there is no location.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, thiserror::Error)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct IngestError {
    pub kind: IngestErrorKind,
    pub line: Option<u64>,
    pub column: Option<u64>,
    /// The column header or JSON path (`z[123]`) of the offending value.
    pub field: Option<String>,
    pub byte_offset: Option<u64>,
    pub message: String,
}

impl IngestError {
    pub fn new(kind: IngestErrorKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            line: None,
            column: None,
            field: None,
            byte_offset: None,
            message: message.into(),
        }
    }

    pub fn at_line(mut self, line: u64) -> Self {
        self.line = Some(line);
        self
    }

    pub fn at_column(mut self, column: u64) -> Self {
        self.column = Some(column);
        self
    }

    pub fn with_field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }

    pub fn at_byte(mut self, offset: u64) -> Self {
        self.byte_offset = Some(offset);
        self
    }

    pub(crate) fn empty() -> Self {
        Self::new(IngestErrorKind::Empty, "the file holds no samples")
    }

    pub(crate) fn io(err: &std::io::Error) -> Self {
        Self::new(
            IngestErrorKind::Io,
            format!("reading the input failed: {err}"),
        )
    }
}

/// A cell as an error message quotes it: trimmed, cut to 40 characters.
pub(super) fn show_cell(cell: &[u8]) -> String {
    let s = String::from_utf8_lossy(cell);
    let s = s.trim();
    if s.chars().count() > 40 {
        format!("{}…", s.chars().take(40).collect::<String>())
    } else {
        s.to_string()
    }
}

impl std::fmt::Display for IngestError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut located = false;
        if let Some(line) = self.line {
            write!(f, "line {line}")?;
            located = true;
        }
        if let Some(column) = self.column {
            if located {
                f.write_str(", ")?;
            }
            write!(f, "column {column}")?;
            located = true;
        }
        if let Some(offset) = self.byte_offset {
            if located {
                f.write_str(", ")?;
            }
            write!(f, "byte offset {offset}")?;
            located = true;
        }
        match (&self.field, located) {
            (Some(field), true) => write!(f, " ({field})")?,
            (Some(field), false) => f.write_str(field)?,
            (None, true) => {}
            (None, false) => f.write_str(self.kind.code())?,
        }
        write!(f, ": {}", self.message)
    }
}
