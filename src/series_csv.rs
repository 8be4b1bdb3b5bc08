//! `--series OUT.csv`: the spine model's full-rate time series as CSV (columns of DESIGN.md), written row by
//! row while the model runs, so an 8-hour record's series is never held in memory.

use spinedose_core::spine::{Series, SeriesRow, SeriesSink};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// Streams rows to a file; the first write error stops writing and is returned by [`CsvSink::finish`].
pub struct CsvSink {
    out: BufWriter<File>,
    rate_hz: f64,
    next: u64,
    error: Option<std::io::Error>,
}

impl CsvSink {
    /// Creates the file and writes the header.
    pub fn create(path: &Path, rate_hz: f64) -> std::io::Result<Self> {
        let mut out = BufWriter::with_capacity(1 << 20, File::create(path)?);
        writeln!(out, "{}", Series::COLUMNS.join(","))?;
        Ok(Self {
            out,
            rate_hz,
            next: 0,
            error: None,
        })
    }

    fn write_row(&mut self, row: &SeriesRow) -> std::io::Result<()> {
        write!(self.out, "{:.6}", self.next as f64 / self.rate_hz)?;
        // The series are f32: print each value's shortest round-trip form, not f64 noise digits.
        for v in row {
            write!(self.out, ",{v}")?;
        }
        self.out.write_all(b"\n")
    }

    /// Flushes the file; the first error met while writing, if any.
    pub fn finish(mut self) -> std::io::Result<()> {
        match self.error.take() {
            Some(e) => Err(e),
            None => self.out.flush(),
        }
    }
}

impl SeriesSink for CsvSink {
    fn push(&mut self, row: &SeriesRow) {
        if self.error.is_none()
            && let Err(e) = self.write_row(row)
        {
            self.error = Some(e);
        }
        self.next += 1;
    }
}
