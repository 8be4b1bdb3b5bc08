//! Decodes one file with the ingest layer and prints throughput: `parse_file FILE [sample_rate_hz]`.
//! `scripts/bench-parse.sh` runs it under `/usr/bin/time -v` for the peak RSS.

use spinedose_core::SampleRate;
use spinedose_core::ingest::{IngestOptions, decode};
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        eprintln!("usage: parse_file FILE [sample_rate_hz]");
        std::process::exit(2);
    };
    let sample_rate = args
        .next()
        .and_then(|a| a.parse::<f64>().ok())
        .and_then(|hz| SampleRate::new(hz).ok());
    let file = match std::fs::File::open(&path) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(1);
        }
    };
    let bytes = file.metadata().map(|m| m.len()).unwrap_or(0);
    let options = IngestOptions {
        file_name: Some(path.clone()),
        sample_rate,
        size_hint_bytes: Some(bytes),
        ..IngestOptions::default()
    };
    let start = Instant::now();
    match decode(file, &options) {
        Ok(d) => {
            let s = start.elapsed().as_secs_f64();
            let n = d.recording.len();
            let f32_mb = (n * 3 * 4) as f64 / 1e6;
            println!(
                "{path}: {n} samples at {:.3} Hz in {s:.3} s: {:.1} M samples/s, {:.1} MB/s; decoded f32 {f32_mb:.1} MB",
                d.recording.rate().hz(),
                n as f64 / s / 1e6,
                bytes as f64 / s / 1e6,
            );
        }
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(1);
        }
    }
}
