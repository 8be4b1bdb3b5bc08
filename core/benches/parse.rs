//! CSV decoding throughput (MB/s) on a generated 1 kHz `t,x,y,z` table, against a baseline that uses
//! the `csv` crate's record path with fast-float2 and none of the ingest checks (time regularity, located
//! errors, units). The 8-hour file and peak RSS: `scripts/bench-parse.sh`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use spinedose_core::ingest::{IngestOptions, decode};
use std::hint::black_box;
use std::io::Write;

/// 20 minutes at 1 kHz, 6 decimals (~48 MB): the same row shape as the 8-hour benchmark file.
fn table() -> Vec<u8> {
    let rows = 20 * 60 * 1000;
    let mut out = Vec::with_capacity(rows * 42);
    out.extend_from_slice(b"t,x,y,z\n");
    for i in 0..rows {
        let t = i as f64 / 1000.0;
        let w = 2.0 * std::f64::consts::PI * t;
        let _ = writeln!(
            out,
            "{t:.6},{:.6},{:.6},{:.6}",
            0.5 * (2.0 * w).sin(),
            0.2 * (7.0 * w).sin(),
            9.80665 + (4.0 * w).sin()
        );
    }
    out
}

/// Baseline: `csv::ByteRecord` per row, fast-float2 per field.
fn csv_crate(bytes: &[u8]) -> usize {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(bytes);
    let mut record = csv::ByteRecord::new();
    let mut cols: [Vec<f32>; 4] = Default::default();
    while reader.read_byte_record(&mut record).unwrap_or(false) {
        for (c, field) in cols.iter_mut().zip(record.iter()) {
            c.push(fast_float2::parse::<f64, _>(field).unwrap_or(f64::NAN) as f32);
        }
    }
    cols[0].len()
}

fn bench(c: &mut Criterion) {
    let bytes = table();
    let mut group = c.benchmark_group("parse");
    group.throughput(Throughput::Bytes(bytes.len() as u64));
    group.sample_size(10);
    let options = IngestOptions {
        file_name: Some("bench.csv".into()),
        size_hint_bytes: Some(bytes.len() as u64),
        ..IngestOptions::default()
    };
    group.bench_function("ingest_csv_1khz_txyz", |b| {
        b.iter(|| decode(black_box(bytes.as_slice()), &options).map(|d| d.recording.len()))
    });
    group.bench_function("csv_crate_records_baseline", |b| {
        b.iter(|| csv_crate(black_box(bytes.as_slice())))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
