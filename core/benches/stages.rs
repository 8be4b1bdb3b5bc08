//! The pipeline's stages as the service runs them, on an 8-hour triaxial record at 1 kHz (28.8 M samples
//! per axis): the ISO 2631-5 stage (resampling to 160 Hz + lumbar models + peaks + doses), and the whole
//! `assess` without series, its stages concurrent (the default) and serial.
//!
//! `cargo bench -p spinedose-core --bench stages`

use criterion::{Criterion, criterion_group, criterion_main};
use spinedose_core::assessment::{AssessmentOptions, StageScheduling, assess};
use spinedose_core::condition::resample;
use spinedose_core::iso2631_5;
use spinedose_core::{Exposure, Recording, SampleRate, Subject};
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Duration;

const FS_HZ: f64 = 1000.0;
const EIGHT_HOURS_S: f64 = 8.0 * 3600.0;

/// A few incommensurate tones (0.7–11 Hz) plus a half-sine jolt every 5 s: deterministic, mean ≈ 0.
fn axis(n: usize, tones: &[(f64, f64)], jolt_ms2: f64) -> Vec<f32> {
    let jolt_every = (5.0 * FS_HZ) as usize;
    let jolt_len = 60;
    (0..n)
        .map(|i| {
            let t = i as f64 / FS_HZ;
            let mut a: f64 = tones
                .iter()
                .map(|&(f, amp)| amp * (2.0 * PI * f * t).sin())
                .sum();
            let k = i % jolt_every;
            if k < jolt_len {
                a += jolt_ms2 * (PI * k as f64 / jolt_len as f64).sin();
            }
            a as f32
        })
        .collect()
}

fn record() -> Recording {
    let n = (EIGHT_HOURS_S * FS_HZ) as usize;
    Recording::new(
        SampleRate::new(FS_HZ).expect("1 kHz is a valid rate"),
        axis(n, &[(0.7, 0.3), (2.3, 0.2), (6.1, 0.1)], 1.5),
        axis(n, &[(0.9, 0.2), (3.7, 0.1)], 1.0),
        axis(n, &[(1.9, 0.4), (4.4, 0.5), (11.0, 0.2)], 6.0),
    )
    .expect("the synthetic record is finite and triaxial")
}

fn bench(c: &mut Criterion) {
    let rec = record();
    let exposure = Exposure::default();
    let subject = Subject::new(None, None, &exposure).expect("defaults are valid");
    let at_160 = SampleRate::new(iso2631_5::MODEL_RATE_HZ).expect("160 Hz is a valid rate");
    let mut group = c.benchmark_group("stages_8h_1khz");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    group.bench_function("iso2631_5_stage", |b| {
        b.iter(|| iso2631_5::evaluate(&resample(black_box(&rec), at_160), &exposure))
    });
    for stages in [StageScheduling::Concurrent, StageScheduling::Serial] {
        group.bench_function(format!("assess_without_series/{stages:?}"), |b| {
            let mut options = AssessmentOptions::new(exposure, subject);
            options.stages = stages;
            b.iter(|| assess(black_box(rec.clone()), vec![], &options, None, &mut |_| {}))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
