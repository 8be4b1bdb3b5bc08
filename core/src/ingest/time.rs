//! Time columns: what kind of time they hold, reading ISO 8601 stamps, and judging regularity.
//!
//! Rate: f_s = (N − 1)/(t_last − t_first). Regularity is judged per step d_i = t_i − t_{i−1} against the
//! nominal period T = 1/f_s once the whole column is read. A step is regular when |d − T| ≤ 1 % of T, or,
//! when T is not a whole multiple of the stamps' resolution r, when |d − T| < r: rounded stamps move a
//! step by up to one unit of their own resolution (ms ISO stamps at 400 Hz step 2 or 3 ms). Steps are kept as a histogram of distinct values (regular files have
//! one to three), so the check streams in constant memory and still names the first line of a bad step.
//!
//! A time cell is read by one set of rules ([`TimeColumn`]), whichever path of the CSV reader meets it: an
//! ISO 8601 stamp is seconds after the first stamp, a number must be finite, the first
//! [`RESOLUTION_ROWS`] rows measure the stamps' resolution r, and every value steps the checker.

use super::error::{IngestError, IngestErrorKind, show_cell};
use super::number;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// How a file's time column is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum TimeKind {
    /// Seconds from the start of the recording (or any origin).
    RelativeSeconds,
    /// Milliseconds from an arbitrary origin (name says ms, values small).
    RelativeMillis,
    /// Unix time in seconds (values between 1e8 and 1e11).
    EpochSeconds,
    /// Unix time in milliseconds, possibly fractional (Shimmer `_Timestamp_Unix_CAL`).
    EpochMillis,
    /// ISO 8601 / RFC 3339 date-times.
    Iso8601,
}

impl TimeKind {
    /// Seconds per unit of the numeric value.
    pub fn seconds_per_unit(self) -> f64 {
        match self {
            Self::RelativeMillis | Self::EpochMillis => 1e-3,
            _ => 1.0,
        }
    }

    /// Chooses the kind of a numeric time column from its name and its first value: ≥ 1e11 is Unix ms
    /// (after 1973), ≥ 1e8 Unix seconds unless the name says ms, smaller values are relative.
    pub fn from_numeric(first: f64, name_says_ms: bool) -> Self {
        let a = first.abs();
        if a >= 1e11 {
            Self::EpochMillis
        } else if name_says_ms {
            Self::RelativeMillis
        } else if a >= 1e8 {
            Self::EpochSeconds
        } else {
            Self::RelativeSeconds
        }
    }
}

/// Resolution of a decimal time cell, in its own units: `12.345` → 0.001; exponent notation → 0.
pub fn decimal_resolution(cell: &[u8]) -> f64 {
    if cell.iter().any(|&b| b == b'e' || b == b'E') {
        return 0.0;
    }
    match cell.iter().position(|&b| b == b'.' || b == b',') {
        Some(p) => {
            let decimals = cell[p + 1..]
                .iter()
                .take_while(|b| b.is_ascii_digit())
                .count();
            10f64.powi(-(decimals.min(300) as i32))
        }
        None => 1.0,
    }
}

/// A parsed ISO 8601 stamp: whole Unix seconds, nanoseconds and the digits of fractional seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsoStamp {
    pub unix_s: i64,
    pub nanos: u32,
    pub fraction_digits: u32,
}

/// Reads `2026-03-02T07:15:00.002Z`, with an offset, a space instead of `T`, or no zone (taken as UTC).
pub fn parse_iso8601(text: &str) -> Option<IsoStamp> {
    let text = text.trim().trim_matches('"');
    if text.len() < 10 || !text.as_bytes().first()?.is_ascii_digit() {
        return None;
    }
    let dt = chrono::DateTime::parse_from_rfc3339(text)
        .map(|d| d.naive_utc())
        .or_else(|_| chrono::NaiveDateTime::parse_from_str(text, "%Y-%m-%dT%H:%M:%S%.f"))
        .or_else(|_| chrono::NaiveDateTime::parse_from_str(text, "%Y-%m-%d %H:%M:%S%.f"))
        .or_else(|_| {
            chrono::DateTime::parse_from_str(text, "%Y-%m-%d %H:%M:%S%.f%:z").map(|d| d.naive_utc())
        })
        .ok()?;
    let fraction_digits = text
        .find('.')
        .map(|p| text[p + 1..].bytes().take_while(u8::is_ascii_digit).count() as u32)
        .unwrap_or(0);
    let utc = dt.and_utc();
    Some(IsoStamp {
        unix_s: utc.timestamp(),
        nanos: utc.timestamp_subsec_nanos(),
        fraction_digits,
    })
}

/// Formats Unix seconds as RFC 3339 UTC with millisecond precision.
pub fn format_unix_s(unix_s: f64) -> Option<String> {
    let whole = unix_s.floor();
    let nanos = ((unix_s - whole) * 1e9).round().clamp(0.0, 999_999_999.0) as u32;
    if !whole.is_finite() || whole.abs() > 1e13 {
        return None;
    }
    chrono::DateTime::from_timestamp(whole as i64, nanos)
        .map(|d| d.to_rfc3339_opts(chrono::SecondsFormat::Millis, true))
}

#[derive(Clone, Copy, Debug)]
struct Bin {
    count: u64,
    first_line: u64,
    min: f64,
    max: f64,
    sum: f64,
}

/// Streams a time column (values in its own units, any origin) and judges it at the end.
#[derive(Debug)]
pub struct TimeChecker {
    first: f64,
    prev: f64,
    n: u64,
    /// Reciprocal of the bin width of the step histogram (0.1 % of the first step).
    inv_quantum: f64,
    bins: Vec<(i64, Bin)>,
    index: HashMap<i64, usize>,
    last_bin: usize,
    /// Finest resolution seen in the cells (own units).
    resolution: f64,
    /// Timestamps kept only when the caller may need to interpolate.
    kept: Option<Vec<f64>>,
}

/// Too many distinct step sizes to be a uniformly sampled record.
const MAX_BINS: usize = 4096;

/// What a time column says about the sampling.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeVerdict {
    /// Nominal sample rate (N − 1)/(t_last − t_first), Hz.
    pub rate_hz: f64,
    /// `Some(error)` when the steps are not regular (gap or jitter), with the first bad line.
    pub irregular: Option<IngestError>,
    /// The most common step, s (the grid for interpolation of an irregular record).
    pub typical_step_s: f64,
}

impl TimeChecker {
    pub fn new(keep_values: bool) -> Self {
        Self {
            first: 0.0,
            prev: 0.0,
            n: 0,
            inv_quantum: 0.0,
            bins: Vec::new(),
            index: HashMap::new(),
            last_bin: 0,
            resolution: f64::INFINITY,
            kept: keep_values.then(Vec::new),
        }
    }

    pub fn note_resolution(&mut self, r: f64) {
        if r < self.resolution {
            self.resolution = r;
        }
    }

    pub fn values(&mut self) -> Option<Vec<f64>> {
        self.kept.take()
    }

    /// Adds the time `t` of the row at physical line `line`; duplicates and backward steps fail at once.
    #[inline(always)]
    pub fn push(&mut self, t: f64, line: u64, field: &str, column: u64) -> Result<(), IngestError> {
        if self.push_fast(t) {
            return Ok(());
        }
        self.push_general(t, line, field, column)
    }

    /// The hot path of [`Self::push`]: a step in the same histogram bin as the previous one. `false`
    /// records nothing (the caller then goes through `push`), so the common case returns no error value.
    #[inline(always)]
    pub fn push_fast(&mut self, t: f64) -> bool {
        if self.kept.is_none() && self.n >= 2 {
            let d = t - self.prev;
            if d > 0.0 {
                let key = (d * self.inv_quantum + 0.5) as i64;
                if let Some((k, bin)) = self.bins.get_mut(self.last_bin)
                    && *k == key
                {
                    bin.count += 1;
                    bin.sum += d;
                    bin.min = bin.min.min(d);
                    bin.max = bin.max.max(d);
                    self.prev = t;
                    self.n += 1;
                    return true;
                }
            }
        }
        false
    }

    #[inline(never)]
    fn push_general(
        &mut self,
        t: f64,
        line: u64,
        field: &str,
        column: u64,
    ) -> Result<(), IngestError> {
        if let Some(kept) = &mut self.kept {
            kept.push(t);
        }
        if self.n == 0 {
            self.first = t;
            self.prev = t;
            self.n = 1;
            return Ok(());
        }
        let d = t - self.prev;
        if d <= 0.0 {
            let (kind, what) = if d == 0.0 {
                (IngestErrorKind::DuplicateTimestamp, "duplicate timestamp")
            } else {
                (IngestErrorKind::NonMonotonicTime, "time goes backwards")
            };
            return Err(IngestError::new(
                kind,
                format!("{what}: {t} after {} (times must increase)", self.prev),
            )
            .at_line(line)
            .at_column(column)
            .with_field(field));
        }
        if self.n == 1 {
            self.inv_quantum = 1e3 / d;
        }
        self.prev = t;
        self.n += 1;
        // d > 0 here, so adding ½ and truncating rounds (a cast, not a libm call).
        let key = (d * self.inv_quantum + 0.5) as i64;
        let slot = match self.bins.get(self.last_bin) {
            Some((k, _)) if *k == key => self.last_bin,
            _ => match self.index.get(&key) {
                Some(&i) => i,
                None => {
                    if self.bins.len() >= MAX_BINS {
                        return Err(IngestError::new(
                            IngestErrorKind::TimestampJitter,
                            format!(
                                "timestamps are irregular: more than {MAX_BINS} distinct step sizes"
                            ),
                        )
                        .at_line(line)
                        .at_column(column)
                        .with_field(field));
                    }
                    self.bins.push((
                        key,
                        Bin {
                            count: 0,
                            first_line: line,
                            min: d,
                            max: d,
                            sum: 0.0,
                        },
                    ));
                    self.index.insert(key, self.bins.len() - 1);
                    self.bins.len() - 1
                }
            },
        };
        self.last_bin = slot;
        if let Some((_, bin)) = self.bins.get_mut(slot) {
            bin.count += 1;
            bin.sum += d;
            bin.min = bin.min.min(d);
            bin.max = bin.max.max(d);
        }
        Ok(())
    }

    pub fn first(&self) -> f64 {
        self.first
    }

    /// Judges the whole column; `seconds_per_unit` converts its values to seconds. `None` with < 2 rows.
    pub fn finish(&self, seconds_per_unit: f64, field: &str, column: u64) -> Option<TimeVerdict> {
        if self.n < 2 {
            return None;
        }
        let span = self.prev - self.first;
        let period = span / (self.n - 1) as f64;
        let resolution = if self.resolution.is_finite() {
            self.resolution
        } else {
            0.0
        };
        // Rounded stamps step by ⌊T/r⌋·r or ⌈T/r⌉·r, so |d − T| < r. When T/r is (within 1 %) a whole
        // number every regular step is that multiple and the 1 % rule alone applies: a one-sample gap
        // at 1 kHz with ms stamps is then a gap, not rounding of a 999.5 Hz record.
        let q = if resolution > 0.0 {
            period / resolution
        } else {
            f64::INFINITY
        };
        let rounding_matters = q.is_finite() && (q - q.round()).abs() > 0.01 * q;
        let mut worst: Option<(u64, f64)> = None;
        for (_, bin) in &self.bins {
            let dev = (bin.min - period).abs().max((bin.max - period).abs());
            let bad = dev > 0.01 * period && !(rounding_matters && dev < resolution);
            if bad && worst.is_none_or(|(l, _)| bin.first_line < l) {
                let d = if (bin.max - period).abs() >= (bin.min - period).abs() {
                    bin.max
                } else {
                    bin.min
                };
                worst = Some((bin.first_line, d));
            }
        }
        let typical = self
            .bins
            .iter()
            .max_by_key(|(_, b)| b.count)
            .map(|(_, b)| b.sum / b.count as f64)
            .unwrap_or(period);
        let irregular = worst.map(|(line, d)| {
            let (kind, what) = if d > 1.5 * period {
                (IngestErrorKind::TimestampGap, "gap in the timestamps")
            } else {
                (IngestErrorKind::TimestampJitter, "timestamp jitter above 1 %")
            };
            IngestError::new(
                kind,
                format!(
                    "{what}: a step of {:.6} s where the nominal period is {:.6} s \
                     (stamp resolution {:.6} s); ask for resampling of irregular timestamps to interpolate",
                    d * seconds_per_unit,
                    period * seconds_per_unit,
                    resolution * seconds_per_unit
                ),
            )
            .at_line(line)
            .at_column(column)
            .with_field(field)
        });
        Some(TimeVerdict {
            rate_hz: 1.0 / (period * seconds_per_unit),
            irregular,
            typical_step_s: typical * seconds_per_unit,
        })
    }
}

/// Data rows whose time cells measure the stamps' resolution r; later rows only step the checker.
pub const RESOLUTION_ROWS: u64 = 1000;

/// The first ISO stamp; later stamps are seconds after it.
#[derive(Clone, Copy, Debug)]
struct IsoOrigin {
    unix_s: i64,
    nanos: u32,
}

/// A time column being read, one cell per data row: its kind, origin and regularity checker.
#[derive(Debug)]
pub struct TimeColumn {
    /// 0-based position of the column in its row.
    pub index: usize,
    pub kind: TimeKind,
    pub checker: TimeChecker,
    /// Column name for located errors.
    field: String,
    iso_origin: Option<IsoOrigin>,
    first_value: Option<f64>,
}

impl TimeColumn {
    /// `keep_values`: keep every stamp for interpolation of an irregular record.
    pub fn new(index: usize, field: String, kind: TimeKind, keep_values: bool) -> Self {
        Self {
            index,
            kind,
            checker: TimeChecker::new(keep_values),
            field,
            iso_origin: None,
            first_value: None,
        }
    }

    /// The text of one time cell of data row `row` (1-based) on physical line `line`: an ISO 8601 stamp
    /// in an [`TimeKind::Iso8601`] column, else a whole decimal number with `decimal` as its mark.
    pub fn push_cell(
        &mut self,
        cell: &[u8],
        decimal: u8,
        row: u64,
        line: u64,
    ) -> Result<(), IngestError> {
        if self.kind == TimeKind::Iso8601 {
            return self.push_iso(cell, row, line);
        }
        let cell = cell.trim_ascii();
        match number::parse_partial(cell, decimal) {
            Some((v, used)) if used == cell.len() => self.push_number(v, cell, row, line),
            _ => {
                let message = if cell.is_empty() {
                    "empty time cell".to_string()
                } else {
                    format!("time is not a number: {:?}", show_cell(cell))
                };
                Err(self.error(IngestErrorKind::NotANumber, message, line))
            }
        }
    }

    /// A numeric time cell already read as `v`; `cell` is its text (its decimals give the resolution).
    #[inline]
    pub fn push_number(
        &mut self,
        v: f64,
        cell: &[u8],
        row: u64,
        line: u64,
    ) -> Result<(), IngestError> {
        if !v.is_finite() {
            return Err(self.error(
                IngestErrorKind::NonFinite,
                format!("time is not a finite number: {v}"),
                line,
            ));
        }
        if row <= RESOLUTION_ROWS {
            self.checker
                .note_resolution(decimal_resolution(cell.trim_ascii()));
        }
        if self.first_value.is_none() {
            self.first_value = Some(v);
        }
        self.checker
            .push(v, line, &self.field, self.index as u64 + 1)
    }

    /// The hot path of [`Self::push_number`] for rows past the first [`RESOLUTION_ROWS`]: a finite
    /// `t` whose step falls in the previous step's bin ([`TimeChecker::push_fast`]). `false`: use
    /// `push_number`, which also reports every error.
    #[inline(always)]
    pub fn push_fast(&mut self, t: f64) -> bool {
        if self.first_value.is_none() {
            self.first_value = Some(t);
        }
        self.checker.push_fast(t)
    }

    fn push_iso(&mut self, cell: &[u8], row: u64, line: u64) -> Result<(), IngestError> {
        let Some(stamp) = std::str::from_utf8(cell).ok().and_then(parse_iso8601) else {
            return Err(self.error(
                IngestErrorKind::BadTimestamp,
                format!("not an ISO 8601 time: {:?}", show_cell(cell)),
                line,
            ));
        };
        let origin = *self.iso_origin.get_or_insert(IsoOrigin {
            unix_s: stamp.unix_s,
            nanos: stamp.nanos,
        });
        if row <= RESOLUTION_ROWS {
            self.checker
                .note_resolution(10f64.powi(-(stamp.fraction_digits.min(9) as i32)));
        }
        let t = (stamp.unix_s - origin.unix_s) as f64
            + (f64::from(stamp.nanos) - f64::from(origin.nanos)) * 1e-9;
        self.checker
            .push(t, line, &self.field, self.index as u64 + 1)
    }

    /// Unix time of the first sample, s, when the column holds absolute times.
    pub fn start_unix_s(&self) -> Option<f64> {
        match (self.kind, self.iso_origin, self.first_value) {
            (TimeKind::Iso8601, Some(o), _) => Some(o.unix_s as f64 + f64::from(o.nanos) * 1e-9),
            (TimeKind::EpochMillis, _, Some(v)) => Some(v * 1e-3),
            (TimeKind::EpochSeconds, _, Some(v)) => Some(v),
            _ => None,
        }
    }

    #[cold]
    fn error(&self, kind: IngestErrorKind, message: String, line: u64) -> IngestError {
        IngestError::new(kind, message)
            .at_line(line)
            .at_column(self.index as u64 + 1)
            .with_field(self.field.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(times: &[f64], res: f64) -> TimeVerdict {
        let mut c = TimeChecker::new(false);
        c.note_resolution(res);
        for (i, &t) in times.iter().enumerate() {
            c.push(t, i as u64 + 2, "t", 1).unwrap();
        }
        c.finish(1.0, "t", 1).unwrap()
    }

    #[test]
    fn millisecond_stamps_at_400_hz_are_regular() {
        // Stamps of a 400 Hz record rounded to whole ms: steps of 2 and 3 ms.
        let t: Vec<f64> = (0..800).map(|i| (i as f64 * 2.5).floor()).collect();
        let v = check(&t, 1.0);
        assert!(v.irregular.is_none(), "{:?}", v.irregular);
        // (N − 1)/(t_last − t_first) in stamp units (ms): 799/1997.
        assert!((v.rate_hz - 799.0 / 1997.0).abs() < 1e-12);
    }

    #[test]
    fn one_ms_gap_at_1_khz_with_ms_stamps_is_a_gap() {
        let mut t: Vec<f64> = (0..1000).map(f64::from).collect();
        for v in t.iter_mut().skip(50) {
            *v += 1.0;
        }
        let v = check(&t, 1.0);
        let e = v.irregular.unwrap();
        assert_eq!(e.kind, IngestErrorKind::TimestampGap);
        assert_eq!(e.line, Some(52), "row 51 (0-based 50) is on line 52");
    }

    #[test]
    fn two_percent_jitter_is_refused_one_half_percent_is_not() {
        let jittered = |amp: f64| -> Vec<f64> {
            (0..200)
                .map(|i| i as f64 * 1e-3 + if i % 2 == 1 { amp * 1e-3 } else { 0.0 })
                .collect()
        };
        assert!(check(&jittered(0.005), 1e-9).irregular.is_none());
        let e = check(&jittered(0.02), 1e-9).irregular.unwrap();
        assert_eq!(e.kind, IngestErrorKind::TimestampJitter);
        assert_eq!(e.line, Some(3));
    }

    #[test]
    fn duplicates_and_backwards_fail_on_their_line() {
        let mut c = TimeChecker::new(false);
        c.push(0.0, 5, "t", 1).unwrap();
        assert_eq!(
            c.push(0.0, 6, "t", 1).unwrap_err().kind,
            IngestErrorKind::DuplicateTimestamp
        );
        let mut c = TimeChecker::new(false);
        c.push(1.0, 5, "t", 1).unwrap();
        let e = c.push(0.5, 7, "t", 1).unwrap_err();
        assert_eq!(
            (e.kind, e.line),
            (IngestErrorKind::NonMonotonicTime, Some(7))
        );
    }

    #[test]
    fn tells_time_kinds_apart() {
        assert_eq!(
            TimeKind::from_numeric(1_732_780_800_000.0, false),
            TimeKind::EpochMillis
        );
        assert_eq!(
            TimeKind::from_numeric(1_732_780_800.0, false),
            TimeKind::EpochSeconds
        );
        assert_eq!(TimeKind::from_numeric(12.5, true), TimeKind::RelativeMillis);
        assert_eq!(
            TimeKind::from_numeric(12.5, false),
            TimeKind::RelativeSeconds
        );
    }

    #[test]
    fn reads_iso_stamps() {
        let s = parse_iso8601("2026-03-02T07:15:00.002Z").unwrap();
        assert_eq!(s.nanos, 2_000_000);
        assert_eq!(s.fraction_digits, 3);
        let t = parse_iso8601("2026-03-02 08:15:00.002+01:00").unwrap();
        assert_eq!(t.unix_s, s.unix_s);
        assert!(parse_iso8601("0.002").is_none());
        assert_eq!(
            format_unix_s(s.unix_s as f64).as_deref(),
            Some("2026-03-02T07:15:00.000Z")
        );
        assert_eq!(decimal_resolution(b"1732780800001.111"), 1e-3);
        assert_eq!(decimal_resolution(b"0,001953"), 1e-6);
    }
}
