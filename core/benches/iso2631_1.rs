//! ISO 2631-1 evaluation of an 8-hour 1 kHz triaxial record (28.8 M samples per axis): weighting of the
//! three axes and every metric in one streaming pass. Target ≤ 1 s on one core.

use criterion::{Criterion, criterion_group, criterion_main};
use spinedose_core::iso2631_1::{self, LimitProfile};
use spinedose_core::{Exposure, Recording, SampleRate};
use std::hint::black_box;

fn eight_hour_record() -> Recording {
    let fs_hz = 1000.0;
    let n = 8 * 3600 * 1000;
    let mut state: u32 = 0x9E37_79B9;
    let mut noise = move || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        state as f32 / u32::MAX as f32 - 0.5
    };
    let (mut x, mut y, mut z) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for i in 0..n {
        let t = i as f32 / fs_hz as f32;
        x.push(0.3 * (6.9 * t).sin() + 0.2 * noise());
        y.push(0.2 * (14.5 * t).sin() + 0.2 * noise());
        z.push(0.8 * (29.5 * t).sin() + 0.5 * noise());
    }
    Recording::new(SampleRate::new(fs_hz).unwrap(), x, y, z).unwrap()
}

fn bench(c: &mut Criterion) {
    let recording = eight_hour_record();
    let exposure = Exposure::default();
    let profile = LimitProfile::eu();
    let mut group = c.benchmark_group("iso2631_1");
    group.sample_size(10);
    group.bench_function("evaluate_8h_1khz_triaxial", |b| {
        b.iter(|| {
            let mut warnings = Vec::new();
            black_box(
                iso2631_1::evaluate(black_box(&recording), &exposure, &profile, &mut warnings)
                    .unwrap(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
