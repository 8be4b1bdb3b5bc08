//! Resampling an 8-hour 1 kHz triaxial record (28.8 M samples per axis) to 160 Hz, the ISO 2631-5 input.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use spinedose_core::condition::resample;
use spinedose_core::{Recording, SampleRate};
use std::hint::black_box;

fn record(seconds: usize, fs: f64) -> Recording {
    let n = (seconds as f64 * fs) as usize;
    let w = 2.0 * std::f64::consts::PI / fs;
    let axis = |f: f64, a: f64| -> Vec<f32> {
        (0..n)
            .map(|i| (a * (w * f * i as f64).sin()) as f32)
            .collect()
    };
    let rate = SampleRate::new(fs).unwrap_or_else(|e| panic!("{e}"));
    Recording::new(rate, axis(2.0, 0.5), axis(7.0, 0.2), axis(4.0, 1.0))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn bench(c: &mut Criterion) {
    let target = SampleRate::new(160.0).unwrap_or_else(|e| panic!("{e}"));
    let mut group = c.benchmark_group("resample");
    group.sample_size(10);
    let eight_hours = record(8 * 3600, 1000.0);
    group.throughput(Throughput::Elements(3 * eight_hours.len() as u64));
    group.bench_function("8h_1000hz_to_160hz_xyz", |b| {
        b.iter(|| resample(black_box(&eight_hours), target).len())
    });
    drop(eight_hours);
    let hvm = record(600, 7161.45833);
    group.throughput(Throughput::Elements(3 * hvm.len() as u64));
    group.bench_function("10min_7161hz_to_160hz_xyz", |b| {
        b.iter(|| resample(black_box(&hvm), target).len())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
