//! ISO 2631-5:2004 on an 8-hour triaxial record at 160 Hz (4.6 M samples per axis): the whole `evaluate`
//! (x/y SDOF, z network, peaks, doses, R) and the two lumbar models alone.
//!
//! `cargo bench -p spinedose-core --bench iso2631_5`

use criterion::{Criterion, criterion_group, criterion_main};
use spinedose_core::iso2631_5::{self, LumbarRnn, LumbarSdof, MODEL_RATE_HZ};
use spinedose_core::{Exposure, Recording, SampleRate};
use std::f64::consts::PI;
use std::hint::black_box;

const EIGHT_HOURS_S: f64 = 8.0 * 3600.0;

/// xorshift64*: deterministic pseudo-random numbers in [0, 1) without a dependency.
struct Rng(u64);

impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Random-phase multi-sine (0.5–20 Hz) plus a half-sine shock every ~4 s, in m/s².
fn axis_signal(n: usize, seed: u64, rms_scale: f64, shock_ms2: f64) -> Vec<f32> {
    let mut rng = Rng(seed);
    let tones: Vec<(f64, f64, f64)> = (0..24)
        .map(|i| {
            let f_hz = 0.5 + 19.5 * f64::from(i) / 23.0;
            (
                f_hz,
                rms_scale / (1.0 + f_hz / 4.0),
                2.0 * PI * rng.next_f64(),
            )
        })
        .collect();
    let shock_every = (4.0 * MODEL_RATE_HZ) as usize;
    let shock_len = 16;
    (0..n)
        .map(|i| {
            let t = i as f64 / MODEL_RATE_HZ;
            let mut a: f64 = tones
                .iter()
                .map(|&(f, amp, ph)| amp * (2.0 * PI * f * t + ph).sin())
                .sum();
            let k = i % shock_every;
            if k < shock_len {
                a += shock_ms2 * (PI * k as f64 / shock_len as f64).sin();
            }
            a as f32
        })
        .collect()
}

fn eight_hour_record() -> Recording {
    let n = (EIGHT_HOURS_S * MODEL_RATE_HZ) as usize;
    Recording::new(
        SampleRate::new(MODEL_RATE_HZ).expect("160 Hz is a valid rate"),
        axis_signal(n, 0x9E37_79B9_7F4A_7C15, 0.3, 3.0),
        axis_signal(n, 0xD1B5_4A32_D192_ED03, 0.25, 2.0),
        axis_signal(n, 0x94D0_49BB_1331_11EB, 0.5, 8.0),
    )
    .expect("the synthetic record is finite and triaxial")
}

fn bench(c: &mut Criterion) {
    let record = eight_hour_record();
    let exposure = Exposure::default();
    let mut group = c.benchmark_group("iso2631_5_8h_160hz");
    group.sample_size(10);
    group.bench_function("evaluate", |b| {
        b.iter(|| iso2631_5::evaluate(black_box(&record), &exposure))
    });
    group.bench_function("sdof_one_axis", |b| {
        b.iter(|| {
            let mut sdof = LumbarSdof::new();
            black_box(&record.axes().x)
                .iter()
                .fold(0.0, |acc: f64, &u| acc.max(sdof.step(f64::from(u))))
        })
    });
    group.bench_function("rnn_one_axis", |b| {
        b.iter(|| {
            let mut rnn = LumbarRnn::new();
            black_box(&record.axes().z)
                .iter()
                .fold(0.0, |acc: f64, &u| acc.max(rnn.step(f64::from(u))))
        })
    });
    group.finish();
    if let Ok(report) = iso2631_5::evaluate(&record, &exposure) {
        eprintln!(
            "synthetic 8 h record: peaks x {} y {} z {}, S_ed {:.3} MPa, R {:.3}",
            report.axes.x.peaks,
            report.axes.y.peaks,
            report.axes.z.peaks,
            report.s_ed_mpa,
            report.r
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
