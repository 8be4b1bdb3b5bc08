//! ISO 2631-5:2018 on an 8-hour seat z record at 1 kHz (28.8 M samples): the whole `evaluate` (spinal
//! filter, peaks, doses, R) and the filter alone.
//!
//! `cargo bench -p spinedose-core --bench iso2631_5_2018`

use criterion::{Criterion, criterion_group, criterion_main};
use spinedose_core::iso2631_5_2018::{self, Constants2018, SpinalFilter};
use spinedose_core::{Exposure, SampleRate, Sex};
use std::f64::consts::PI;
use std::hint::black_box;

const RATE_HZ: f64 = 1000.0;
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

/// Ten minutes of random-phase multi-sine (0.5–20 Hz) with a raised-cosine shock every ~4 s, repeated to
/// 8 hours (synthesising every sample would take longer than the benchmark).
fn eight_hour_seat_z() -> Vec<f32> {
    let mut rng = Rng(0x94D0_49BB_1331_11EB);
    let tones: Vec<(f64, f64, f64)> = (0..24)
        .map(|i| {
            let f_hz = 0.5 + 19.5 * f64::from(i) / 23.0;
            (f_hz, 0.5 / (1.0 + f_hz / 4.0), 2.0 * PI * rng.next_f64())
        })
        .collect();
    let block_len = (600.0 * RATE_HZ) as usize;
    let shock_every = (4.0 * RATE_HZ) as usize;
    let shock_len = 80;
    let block: Vec<f32> = (0..block_len)
        .map(|i| {
            let t = i as f64 / RATE_HZ;
            let mut a: f64 = tones
                .iter()
                .map(|&(f, amp, ph)| amp * (2.0 * PI * f * t + ph).sin())
                .sum();
            let k = i % shock_every;
            if k < shock_len {
                a += 8.0 * 0.5 * (1.0 - (2.0 * PI * k as f64 / shock_len as f64).cos());
            }
            a as f32
        })
        .collect();
    let n = (EIGHT_HOURS_S * RATE_HZ) as usize;
    block.iter().copied().cycle().take(n).collect()
}

fn bench(c: &mut Criterion) {
    let z = eight_hour_seat_z();
    let rate = SampleRate::new(RATE_HZ).expect("1 kHz is a valid rate");
    let exposure = Exposure::default();
    let constants = Constants2018::default();
    let mut group = c.benchmark_group("iso2631_5_2018_8h_1khz");
    group.sample_size(10);
    group.bench_function("evaluate", |b| {
        b.iter(|| {
            iso2631_5_2018::evaluate(black_box(&z), rate, &exposure, Sex::Male, false, &constants)
        })
    });
    group.bench_function("spinal_filter", |b| {
        b.iter(|| {
            let mut filter = SpinalFilter::new(rate, &constants);
            black_box(&z)
                .iter()
                .fold(0.0, |acc: f64, &u| acc.max(filter.step(f64::from(u))))
        })
    });
    group.finish();
    if let Ok(report) = iso2631_5_2018::evaluate(&z, rate, &exposure, Sex::Male, false, &constants)
    {
        eprintln!(
            "synthetic 8 h record at 1 kHz: {} peaks, D_z {:.3} m/s², R {:.3}, P {:.3}, {:?}",
            report.peaks, report.d_z_ms2, report.r, report.p_injury, report.regime
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
