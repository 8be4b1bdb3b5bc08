//! 8-hour, 1 kHz seat z record (28.8 M samples) through the 4-body model: RK4 (sub-stepped, one sub-step
//! per sample at 1 kHz; on linear contact its per-sample map runs in the exact step's fused loop) and the
//! exact first-order-hold step, with and without keeping the series; and RK4's two routes on linear
//! contact side by side, the fused per-sample map against the stage-by-stage loop it equals to rounding
//! (`rk4_route/*`, same sink: the L5/S1 force summed).
//!
//! `cargo bench -p spinedose-core --bench spine`

use criterion::{Criterion, criterion_group, criterion_main};
use spinedose_core::spine::rk4::{Rk4Route, simulate_route};
use spinedose_core::spine::{Integrator, SpineOptions, simulate, simulate_summary};
use spinedose_core::{BodyMass, SampleRate};
use std::hint::black_box;
use std::time::Duration;

fn record() -> Vec<f32> {
    let fs = 1000.0;
    let n = 8 * 3600 * 1000;
    // a broadband-ish signal: three sines and a shock every 10 s (cheap to build, not constant)
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            let shock = if i % 10_000 < 50 {
                8.0 * (std::f64::consts::PI * (i % 10_000) as f64 / 50.0).sin()
            } else {
                0.0
            };
            (0.8 * (2.0 * std::f64::consts::PI * 4.3 * t).sin()
                + 0.5 * (2.0 * std::f64::consts::PI * 11.0 * t).sin()
                + 0.3 * (2.0 * std::f64::consts::PI * 1.7 * t).sin()
                + shock) as f32
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let input = record();
    let fs = SampleRate::new(1000.0).unwrap();
    let mass = BodyMass::default();
    let mut g = c.benchmark_group("spine_8h_1khz");
    g.sample_size(10);
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(20));
    for integrator in [Integrator::Rk4, Integrator::Exact] {
        let o = SpineOptions {
            integrator,
            ..SpineOptions::default()
        };
        g.bench_function(format!("{integrator:?}/summary"), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                let r = simulate_summary(black_box(&input), fs, mass, &o, |f| acc += f).unwrap();
                black_box((r, acc))
            })
        });
        g.bench_function(format!("{integrator:?}/series"), |b| {
            b.iter(|| black_box(simulate(black_box(&input), fs, mass, &o).unwrap()))
        });
    }
    let o = SpineOptions::default();
    for route in [Rk4Route::FusedMap, Rk4Route::StageByStage] {
        g.bench_function(format!("rk4_route/{route:?}"), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                let r = simulate_route(black_box(&input), fs, mass, &o, route, |_, s| {
                    acc += s.l5s1_force_n
                })
                .unwrap();
                black_box((r, acc))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
