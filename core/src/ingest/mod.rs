//! Reading recordings: CSV (`,` `;` tab, decimal comma, header hints, `#` comments), telematics JSON
//! raw f32 little-endian and WAV, from any `std::io::Read`, into a [`Recording`] with located errors.
//!
//! Every path streams: only the decoded f32 samples grow with the file. Units are converted to m/s²
//! (g = 9.80665 m/s²) and axes mapped to ISO 2631-1 basicentric axes here, so later stages see one
//! kind of signal.

mod axis_map;
mod columns;
mod csv;
mod error;
mod json;
mod lines;
mod number;
mod raw;
mod time;
mod units;
mod wav;
mod wav_channels;

pub use axis_map::{AxisMap, AxisMapError};
pub use csv::{CsvPreamble, csv_preamble};
pub use error::{IngestError, IngestErrorKind};
pub use time::TimeKind;
pub use units::{Units, UnknownUnits};
pub use wav_channels::{ChannelUse, WavChannels, WavChannelsError};

use crate::{Axis, Channel, Recording, RecordingError, SampleRate, Warning};
use serde::{Deserialize, Serialize};
use std::io::Read;
use time::TimeChecker;

/// Layout of an uploaded file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub enum Format {
    #[serde(rename = "csv")]
    Csv,
    #[serde(rename = "json")]
    Json,
    /// f32 little-endian, x,y,z interleaved, 12 bytes per sample (the HVM200 RAW layout).
    #[serde(rename = "raw-f32le")]
    RawF32Le,
    /// RIFF/WAVE: PCM 16/24/32-bit or IEEE float 32/64-bit, plain or WAVE_FORMAT_EXTENSIBLE.
    #[serde(rename = "wav")]
    Wav,
}

impl Format {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Csv => "csv",
            Self::Json => "json",
            Self::RawF32Le => "raw-f32le",
            Self::Wav => "wav",
        }
    }

    /// `.csv`/`.txt`/`.tsv` → csv, `.json` → json, `.bin`/`.raw` → raw-f32le, `.wav` → wav.
    pub fn from_file_name(name: &str) -> Option<Self> {
        let ext = name.rsplit_once('.')?.1.to_ascii_lowercase();
        match ext.as_str() {
            "csv" | "txt" | "tsv" | "dat" => Some(Self::Csv),
            "json" => Some(Self::Json),
            "bin" | "raw" | "f32" => Some(Self::RawF32Le),
            "wav" | "wave" => Some(Self::Wav),
            _ => None,
        }
    }

    /// Guess from the first bytes: `RIFF....WAVE` → WAV, `{` → JSON, mostly non-text → raw, else CSV.
    pub fn sniff(prefix: &[u8]) -> Self {
        if prefix.len() >= 12 && prefix.starts_with(b"RIFF") && &prefix[8..12] == b"WAVE" {
            return Self::Wav;
        }
        let body = prefix.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(prefix);
        if body.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{') {
            return Self::Json;
        }
        let text = match std::str::from_utf8(body) {
            Ok(s) => s.len(),
            // A multi-byte character cut at the end of the prefix is still text.
            Err(e) if e.error_len().is_none() => e.valid_up_to(),
            Err(_) => 0,
        };
        let control = body
            .iter()
            .filter(|&&b| b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r'))
            .count();
        if !body.is_empty() && (text + 4 < body.len() || control * 20 > body.len()) {
            Self::RawF32Le
        } else {
            Self::Csv
        }
    }
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Error of [`Format::from_str`](std::str::FromStr).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown format {0:?}: expected \"csv\", \"json\", \"raw-f32le\" or \"wav\"")]
pub struct UnknownFormat(pub String);

impl std::str::FromStr for Format {
    type Err = UnknownFormat;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "csv" | "txt" | "tsv" => Ok(Self::Csv),
            "json" => Ok(Self::Json),
            "raw-f32le" | "raw" | "bin" | "f32le" => Ok(Self::RawF32Le),
            "wav" | "wave" => Ok(Self::Wav),
            _ => Err(UnknownFormat(s.to_string())),
        }
    }
}

/// What the caller knows about an upload; everything else is read from the file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct IngestOptions {
    /// `None`: from `file_name`'s extension, else sniffed from the content.
    pub format: Option<Format>,
    pub file_name: Option<String>,
    /// `None`: from header hints or JSON `units`; m/s² with a warning when nothing says. Units the file
    /// contradicts are refused (`units_conflict`) unless `units_override`.
    pub units: Option<Units>,
    /// Read in `units` even where the file names others (the report warns `units_overridden`).
    pub units_override: bool,
    /// Needed without a time column and for raw; with timestamps it must agree within 1 %.
    pub sample_rate: Option<SampleRate>,
    pub axis_map: AxisMap,
    /// Irregular timestamps (gaps, jitter) are linearly interpolated onto a uniform grid (with a
    /// warning) instead of refused. Duplicate and backward times are refused either way.
    pub resample_irregular: bool,
    /// Size of the input in bytes if known: lets the parser reserve the sample vectors once.
    pub size_hint_bytes: Option<u64>,
    /// WAV calibration, m/s² per sample unit: empty (none), one value for every channel or one per
    /// channel. Required for integer PCM; float WAV is in `units` (m/s² by default) when empty.
    pub scale_ms2_per_unit: Vec<f64>,
    /// What each WAV channel holds, in the file's order; `None`: x, y, z, then extras.
    pub wav_channels: Option<WavChannels>,
}

/// Where the samples came from and what the parser decided.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SourceInfo {
    pub format: Format,
    pub units: Units,
    /// Data rows (samples) read from the file.
    pub rows: u64,
    pub time_column: Option<TimeKind>,
    /// True when the rate came from the timestamps, false when it was declared.
    pub sample_rate_inferred: bool,
    /// ISO 8601 time of the first sample when the file had absolute times.
    pub start_time: Option<String>,
    /// Source columns used for x, y, z (before axis mapping).
    pub columns: Vec<String>,
    /// Floor and head channels read besides the seat (`floor_z`, `head_x`, … on ISO axes, after the axis
    /// map), in the documented order; empty for a seat-only recording.
    #[serde(default)]
    pub extra_channels: Vec<String>,
    // `Warning` (axes.rs) has no ToSchema derive yet; described as objects until it does.
    #[cfg_attr(feature = "openapi", schema(value_type = Vec<Object>))]
    pub warnings: Vec<Warning>,
}

/// A decoded upload.
#[derive(Clone, Debug, PartialEq)]
pub struct Decoded {
    pub recording: Recording,
    pub source: SourceInfo,
}

/// Samples of the three source axes, in m/s², with the names of their columns, and any floor and head
/// channels (on source axes, before the axis map).
pub(crate) struct Columns {
    pub samples: [Vec<f32>; 3],
    pub names: [String; 3],
    pub extras: Vec<(Channel, Vec<f32>)>,
}

/// What a CSV time column said, for [`assemble`].
pub(crate) struct TimeInfo {
    pub kind: TimeKind,
    pub checker: TimeChecker,
    pub field: String,
    pub column: u64,
    pub start_unix_s: Option<f64>,
}

/// Decodes one upload. Never panics on any bytes; every content error is located.
pub fn decode<R: Read>(mut reader: R, options: &IngestOptions) -> Result<Decoded, IngestError> {
    let named = options.format.or_else(|| {
        options
            .file_name
            .as_deref()
            .and_then(Format::from_file_name)
    });
    let (format, prefix) = match named {
        Some(f) => (f, Vec::new()),
        None => {
            let mut prefix = Vec::with_capacity(4096);
            (&mut reader)
                .take(4096)
                .read_to_end(&mut prefix)
                .map_err(|e| IngestError::io(&e))?;
            (Format::sniff(&prefix), prefix)
        }
    };
    let reader = std::io::Cursor::new(prefix).chain(reader);
    match format {
        Format::Csv => {
            let (columns, units, time) = csv::read_csv(reader, options)?;
            assemble(columns, units, time, None, Format::Csv, options)
        }
        Format::Json => {
            let (columns, units, rate) = json::read_json(reader, options)?;
            assemble(columns, units, None, rate, Format::Json, options)
        }
        Format::RawF32Le => {
            let columns = raw::read_raw(reader, options)?;
            // Raw samples carry no units of their own: nothing to contradict.
            let units = units::choose(options.units, None, false)?;
            assemble(columns, units, None, None, Format::RawF32Le, options)
        }
        Format::Wav => {
            let wav = wav::read_wav(reader, options)?;
            let units = units::UnitsChoice {
                units: wav.units,
                assumed: wav.units_assumed,
                overridden: None,
            };
            let mut decoded = assemble(
                wav.columns,
                units,
                None,
                Some(wav.rate_hz),
                Format::Wav,
                options,
            )?;
            if !wav.ignored.is_empty() {
                decoded.source.warnings.push(Warning::new(
                    "wav_channels_ignored",
                    format!(
                        "x, y, z are {}; {} ignored (a channels list such as \
                         x,y,z,floor_z,head_z reads floor and head channels)",
                        decoded.source.columns.join(", "),
                        wav.ignored.join(", ")
                    ),
                ));
            }
            Ok(decoded)
        }
    }
}

fn rate_error(e: RecordingError) -> IngestError {
    IngestError::new(IngestErrorKind::InvalidSampleRate, e.to_string())
}

/// Rate, interpolation of irregular stamps, axis mapping and the source summary.
fn assemble(
    columns: Columns,
    units: units::UnitsChoice,
    time: Option<TimeInfo>,
    file_rate_hz: Option<f64>,
    format: Format,
    options: &IngestOptions,
) -> Result<Decoded, IngestError> {
    let Columns {
        mut samples,
        names,
        mut extras,
    } = columns;
    let rows = samples[0].len() as u64;
    if rows == 0 {
        return Err(IngestError::empty());
    }
    let units::UnitsChoice {
        units,
        assumed,
        overridden,
    } = units;
    let mut warnings: Vec<Warning> = overridden.into_iter().collect();
    if assumed {
        warnings.push(Warning::new(
            "units_assumed",
            "nothing in the file or the request names the units: m/s^2 assumed",
        ));
    }
    let declared = options.sample_rate;
    let mut start_time = None;
    let mut time_column = None;
    let (rate, inferred) = match time {
        Some(mut t) => {
            time_column = Some(t.kind);
            start_time = t.start_unix_s.and_then(time::format_unix_s);
            let spu = t.kind.seconds_per_unit();
            match t.checker.finish(spu, &t.field, t.column) {
                None => match declared {
                    Some(r) => (r, false),
                    None => {
                        return Err(IngestError::new(
                            IngestErrorKind::SampleRateRequired,
                            "a single timestamped row: the sample rate cannot be inferred; declare it",
                        ));
                    }
                },
                Some(verdict) => {
                    if let Some(irregular) = verdict.irregular {
                        if !options.resample_irregular {
                            return Err(irregular);
                        }
                        let times = t.checker.values().unwrap_or_default();
                        let step_s = declared.map_or(verdict.typical_step_s, |r| r.period_s());
                        let rate = SampleRate::new(1.0 / step_s).map_err(rate_error)?;
                        let mut all: Vec<Vec<f32>> = samples.to_vec();
                        all.extend(extras.iter().map(|(_, v)| v.clone()));
                        let mut grid = interpolate_uniform(&all, &times, t.checker.first(), spu, step_s)
                            .ok_or_else(|| IngestError {
                                message: format!(
                                    "{}; too irregular to interpolate: the uniform grid would hold more \
                                     than {MAX_GRID_PER_ROW} samples per row read",
                                    irregular.message
                                ),
                                ..irregular.clone()
                            })?;
                        let extra_grid = grid.split_off(3);
                        for ((_, v), g) in extras.iter_mut().zip(extra_grid) {
                            *v = g;
                        }
                        let [gx, gy, gz]: [Vec<f32>; 3] = grid
                            .try_into()
                            .map_err(|_| IngestError::new(IngestErrorKind::Empty, "no axes"))?;
                        samples = [gx, gy, gz];
                        warnings.push(Warning::new(
                            "irregular_timestamps_resampled",
                            format!(
                                "{irregular}; the samples were linearly interpolated onto a uniform \
                                 {:.4} Hz grid",
                                rate.hz()
                            ),
                        ));
                        (rate, declared.is_none())
                    } else {
                        let rate = SampleRate::new(verdict.rate_hz).map_err(rate_error)?;
                        match declared {
                            Some(d) if (d.hz() - rate.hz()).abs() > 0.01 * rate.hz() => {
                                return Err(IngestError::new(
                                    IngestErrorKind::SampleRateMismatch,
                                    format!(
                                        "the declared sample rate {} Hz disagrees with the timestamps \
                                         ({:.4} Hz) by more than 1 %",
                                        d.hz(),
                                        rate.hz()
                                    ),
                                )
                                .with_field(t.field.clone()));
                            }
                            // Within 1 %: the declared (nominal) rate wins over clock drift.
                            Some(d) => (d, false),
                            None => (rate, true),
                        }
                    }
                }
            }
        }
        None => match (declared, file_rate_hz) {
            (Some(d), _) => (d, false),
            (None, Some(hz)) => (
                SampleRate::new(hz).map_err(|e| rate_error(e).with_field("sample_rate_hz"))?,
                false,
            ),
            (None, None) => {
                return Err(IngestError::new(
                    IngestErrorKind::SampleRateRequired,
                    "the file has no time column: declare the sample rate",
                ));
            }
        },
    };
    check_physical(rate, samples[0].len())?;
    // ISO axis = ±source axis.
    let mut taken: [Option<Vec<f32>>; 3] = samples.map(Some);
    let mut iso: [Vec<f32>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    let mut used_names = Vec::with_capacity(3);
    for axis in Axis::ALL {
        let (src, negate) = options.axis_map.source(axis);
        let mut v = taken[src.index()].take().unwrap_or_default();
        if negate {
            v.iter_mut().for_each(|s| *s = -*s);
        }
        v.shrink_to_fit();
        iso[axis.index()] = v;
        used_names.push(names[src.index()].clone());
    }
    // A floor or head channel follows the seat's axis map: its ISO axis is the one the map takes from
    // its source axis, with the same sign.
    let extras: Vec<(Channel, Vec<f32>)> = extras
        .into_iter()
        .filter_map(|(channel, mut v)| {
            let (iso_axis, negate) = Axis::ALL.into_iter().find_map(|a| {
                let (src, negate) = options.axis_map.source(a);
                (src == channel.axis).then_some((a, negate))
            })?;
            if negate {
                v.iter_mut().for_each(|s| *s = -*s);
            }
            Some((Channel::new(channel.site, iso_axis), v))
        })
        .collect();
    let [x, y, z] = iso;
    let recording = Recording::new(rate, x, y, z)
        .and_then(|r| r.with_extras(extras))
        .map_err(|e| match e {
            RecordingError::Empty => IngestError::empty(),
            e @ RecordingError::ChannelLength { .. } => {
                IngestError::new(IngestErrorKind::TruncatedRow, e.to_string())
            }
            other => IngestError::new(IngestErrorKind::NonFinite, other.to_string()),
        })?;
    let extra_channels = recording
        .extra_channels()
        .iter()
        .map(|c| c.name())
        .collect();
    Ok(Decoded {
        recording,
        source: SourceInfo {
            format,
            units,
            rows,
            time_column,
            sample_rate_inferred: inferred,
            start_time,
            columns: used_names,
            extra_channels,
            warnings,
        },
    })
}

/// A grid that needs more points than this per row read is a broken clock, not gaps to bridge.
const MAX_GRID_PER_ROW: usize = 10;

/// The rates a seat recording can have: whole-body vibration lives below 80 Hz (ISO 2631-1), shocks are
/// resolved by a few kHz; 1 Hz to 100 kHz leaves room for any logger and refuses timestamps that make no
/// physical sense (`0, 1e300, 2e300`).
pub const SAMPLE_RATE_BOUNDS_HZ: (f64, f64) = (1.0, 100_000.0);

/// The longest recording, s: 31 days (a month of shifts in one file is already beyond any logger's).
pub const MAX_SPAN_S: f64 = 31.0 * 86_400.0;

fn check_physical(rate: SampleRate, rows: usize) -> Result<(), IngestError> {
    let (lo, hi) = SAMPLE_RATE_BOUNDS_HZ;
    let hz = rate.hz();
    if !(lo..=hi).contains(&hz) {
        return Err(IngestError::new(
            IngestErrorKind::InvalidSampleRate,
            format!(
                "the sample rate is {hz:.6e} Hz, outside the {lo} Hz to {hi} Hz a seat recording can have \
                 (check the time column's unit, or declare the rate)"
            ),
        ));
    }
    let span_s = rows as f64 / hz;
    if span_s > MAX_SPAN_S {
        return Err(IngestError::new(
            IngestErrorKind::InvalidSampleRate,
            format!(
                "{rows} samples at {hz} Hz span {:.1} days, more than the 31 a recording may (check the \
                 rate, or split the file)",
                span_s / 86_400.0
            ),
        ));
    }
    Ok(())
}

/// Linear interpolation of irregularly stamped samples onto t_k = k·step (from the first stamp);
/// `None` when the grid would exceed [`MAX_GRID_PER_ROW`] points per row.
fn interpolate_uniform(
    samples: &[Vec<f32>],
    times: &[f64],
    first: f64,
    seconds_per_unit: f64,
    step_s: f64,
) -> Option<Vec<Vec<f32>>> {
    let n = times.len().min(samples.first().map_or(0, Vec::len));
    let span_s = times
        .get(n.saturating_sub(1))
        .map_or(0.0, |t| (t - first) * seconds_per_unit);
    let points = (span_s / step_s + 1e-9).floor();
    if !points.is_finite() || points > (MAX_GRID_PER_ROW * n.max(1)) as f64 {
        return None;
    }
    let m = points.max(0.0) as usize + 1;
    let mut out: Vec<Vec<f32>> = samples.iter().map(|_| Vec::with_capacity(m)).collect();
    let mut j = 0usize;
    for k in 0..m {
        let t = k as f64 * step_s;
        while j + 1 < n
            && times
                .get(j + 1)
                .is_some_and(|&tj| (tj - first) * seconds_per_unit < t)
        {
            j += 1;
        }
        let t0 = (times.get(j).copied().unwrap_or(first) - first) * seconds_per_unit;
        let t1 = (times.get(j + 1).copied().unwrap_or(first) - first) * seconds_per_unit;
        let w = if t1 > t0 {
            ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        for (o, s) in out.iter_mut().zip(samples) {
            let a = f64::from(s.get(j).copied().unwrap_or(0.0));
            let b = f64::from(s.get(j + 1).copied().unwrap_or(a as f32));
            o.push((a + w * (b - a)) as f32);
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_parse_and_serialise() {
        assert_eq!("raw-f32le".parse::<Format>(), Ok(Format::RawF32Le));
        assert_eq!(
            serde_json::to_string(&Format::RawF32Le).unwrap(),
            "\"raw-f32le\""
        );
        assert_eq!(Format::from_file_name("a/b.JSON"), Some(Format::Json));
        assert_eq!(Format::from_file_name("rec.bin"), Some(Format::RawF32Le));
        assert_eq!(Format::from_file_name("rec"), None);
        assert_eq!(Format::from_file_name("Rec.WAV"), Some(Format::Wav));
        assert_eq!("wav".parse::<Format>(), Ok(Format::Wav));
        assert_eq!(Format::sniff(b"RIFF\x24\0\0\0WAVEfmt "), Format::Wav);
        assert_eq!(Format::sniff(b"RIFF\x24\0\0\0AVI "), Format::RawF32Le);
        assert_eq!(Format::sniff(b"  {\"x\":[]}"), Format::Json);
        assert_eq!(Format::sniff(b"t,x,y,z\n0,1,2,3\n"), Format::Csv);
        assert_eq!(
            Format::sniff(&[0x00, 0x00, 0x80, 0x3f, 0x01, 0x02, 0xff, 0xfe]),
            Format::RawF32Le
        );
    }

    #[test]
    fn interpolation_fills_a_gap_on_the_line() {
        let times = [0.0, 1.0, 3.0, 4.0];
        let s = [vec![0.0, 1.0, 3.0, 4.0], vec![0.0; 4], vec![1.0; 4]];
        let out = interpolate_uniform(&s, &times, 0.0, 1.0, 1.0).unwrap();
        assert_eq!(out[0], vec![0.0, 1.0, 2.0, 3.0, 4.0]);
        assert_eq!(out[2], vec![1.0; 5]);
        // A 1e9 s hole in four rows is not bridged.
        assert!(interpolate_uniform(&s, &[0.0, 1.0, 1e9, 1e9 + 1.0], 0.0, 1.0, 1.0).is_none());
    }
}
