//! `--series OUT.csv`: the spine model's full-rate time series as CSV (columns of DESIGN.md).

use spinedose_core::spine::Series;
use std::io::{BufWriter, Write};
use std::path::Path;

pub fn write_file(path: &Path, series: &Series) -> std::io::Result<()> {
    let file = std::fs::File::create(path)?;
    write(BufWriter::with_capacity(1 << 20, file), series)
}

pub fn write<W: Write>(mut out: W, series: &Series) -> std::io::Result<()> {
    writeln!(out, "{}", Series::COLUMNS.join(","))?;
    for row in series.rows() {
        write!(out, "{:.6}", row[0])?;
        // The series are f32: print each value's shortest round-trip form, not f64 noise digits.
        for v in &row[1..] {
            write!(out, ",{}", *v as f32)?;
        }
        out.write_all(b"\n")?;
    }
    out.flush()
}
