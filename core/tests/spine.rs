//! The 4-body spine model against closed forms, a second integration method, the frequency-domain
//! solution and the human-data envelopes of Boileau & Rakheja's validation.

use spinedose_core::spine::rk4::{Rk4Route, simulate_route};
use spinedose_core::spine::{
    Body, Integrator, MassScaling, ModelParams, SeatContact, Series, Simulation, SpineError,
    SpineOptions, SpineReport, frequency_response, modal, simulate, simulate_summary,
};
use spinedose_core::{BodyMass, G_MS2, SampleRate};
use std::f64::consts::PI;

const M_KG: [f64; 4] = [12.78, 8.62, 28.49, 5.31];

fn rate(hz: f64) -> SampleRate {
    SampleRate::new(hz).unwrap()
}

fn mass(kg: f64) -> BodyMass {
    BodyMass::new(kg).unwrap()
}

fn opts(integrator: Integrator) -> SpineOptions {
    SpineOptions {
        integrator,
        ..SpineOptions::default()
    }
}

fn run(input: &[f32], fs: f64, o: &SpineOptions) -> Simulation {
    simulate(input, rate(fs), mass(75.0), o).unwrap()
}

/// A half-sine shock of `peak` m/s² lasting `width_s`, starting at `t0_s`, in a record of `n` samples.
fn half_sine(fs: f64, n: usize, t0_s: f64, width_s: f64, peak: f64) -> Vec<f32> {
    (0..n)
        .map(|i| {
            let t = i as f64 / fs - t0_s;
            if (0.0..=width_s).contains(&t) {
                (peak * (PI * t / width_s).sin()) as f32
            } else {
                0.0
            }
        })
        .collect()
}

fn sine(fs: f64, n: usize, f_hz: f64, amp: f64) -> Vec<f32> {
    (0..n)
        .map(|i| (amp * (2.0 * PI * f_hz * i as f64 / fs).sin()) as f32)
        .collect()
}

fn dynamic(v: &[f32], static_n: f64) -> Vec<f64> {
    v.iter().map(|&f| f64::from(f) - static_n).collect()
}

/// max |a − b| / max |b|.
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let peak = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    diff / peak
}

fn to_f64(v: &[f32]) -> Vec<f64> {
    v.iter().map(|&x| f64::from(x)).collect()
}

#[test]
fn rk4_sub_stepped_agrees_with_the_exact_step() {
    let static_l5s1 = G_MS2 * (M_KG[1] + M_KG[2] + M_KG[3]);
    for (fs, input) in [
        (1000.0, half_sine(1000.0, 3000, 0.5, 0.05, 10.0)),
        (1000.0, sine(1000.0, 4000, 5.0, 1.0)),
        // 500 Hz: two RK4 sub-steps per sample, input interpolated linearly inside
        (500.0, half_sine(500.0, 1500, 0.5, 0.08, 8.0)),
    ] {
        let rk = run(&input, fs, &opts(Integrator::Rk4));
        let ex = run(&input, fs, &opts(Integrator::Exact));
        let f_rk = dynamic(&rk.series.l5s1_force_n, static_l5s1);
        let f_ex = dynamic(&ex.series.l5s1_force_n, static_l5s1);
        let d_force = rel_diff(&f_rk, &f_ex);
        let d_head = rel_diff(
            &to_f64(&rk.series.head_neck_z_ms2),
            &to_f64(&ex.series.head_neck_z_ms2),
        );
        println!("fs {fs}: l5s1 {d_force:.2e}, head {d_head:.2e}");
        assert!(
            d_force < 1e-4,
            "l5s1 force differs by {d_force:e} at {fs} Hz"
        );
        assert!(
            d_head < 1e-4,
            "head acceleration differs by {d_head:e} at {fs} Hz"
        );
        // not trivially equal: the responses are real
        assert!(f_ex.iter().fold(0.0f64, |m, v| m.max(v.abs())) > 50.0);
    }
}

fn check_identities(s: &Series) {
    let tol = |f: f64| 1e-3 + 2e-6 * f.abs();
    for i in 0..s.len() {
        let a: Vec<f64> = (0..4)
            .map(|b| f64::from(s.body_acceleration_ms2(b).unwrap()[i]))
            .collect();
        let f0: f64 = (0..4).map(|b| M_KG[b] * (a[b] + G_MS2)).sum();
        let f1: f64 = (1..4).map(|b| M_KG[b] * (a[b] + G_MS2)).sum();
        let seat = f64::from(s.seat_force_n[i]);
        let l5s1 = f64::from(s.l5s1_force_n[i]);
        assert!(
            (seat - f0).abs() < tol(f0),
            "sample {i}: F_0 {seat} vs Σ m(z''+g) {f0}"
        );
        assert!(
            (l5s1 - f1).abs() < tol(f1),
            "sample {i}: F_1 {l5s1} vs Σ_{{i≥1}} m(z''+g) {f1}"
        );
    }
}

#[test]
fn forces_equal_the_momentum_balance_at_every_sample() {
    let fs = 1000.0;
    let mut input = sine(fs, 3000, 4.3, 1.5);
    for (x, s) in input.iter_mut().zip(half_sine(fs, 3000, 1.2, 0.04, 12.0)) {
        *x += s;
    }
    for integrator in [Integrator::Rk4, Integrator::Exact] {
        let sim = run(&input, fs, &opts(integrator));
        check_identities(&sim.series);
        assert!(sim.summary.l5s1_force_n.max - sim.summary.l5s1_force_n.static_n > 100.0);
    }
}

#[test]
fn a_silent_record_carries_the_static_weight() {
    let sim = run(&[0.0; 500], 1000.0, &SpineOptions::default());
    let seat_static = G_MS2 * 55.2;
    let l5s1_static = G_MS2 * 42.42;
    assert!((sim.summary.seat_force_n.static_n - seat_static).abs() < 1e-9);
    assert!((sim.summary.l5s1_force_n.static_n - l5s1_static).abs() < 1e-9);
    for (&s, &l) in sim.series.seat_force_n.iter().zip(&sim.series.l5s1_force_n) {
        assert_eq!(s, seat_static as f32);
        assert_eq!(l, l5s1_static as f32);
    }
    assert!(sim.series.head_neck_z_ms2.iter().all(|&a| a == 0.0));
    assert_eq!(sim.summary.seat_contact_lost_s, 0.0);
    assert!(!sim.summary.negative_seat_force);
    let json = serde_json::to_value(&sim.summary).unwrap();
    assert_eq!(
        json["seat_force_n"]["static"],
        serde_json::json!(seat_static)
    );
    assert_eq!(json["integrator"], "rk4");
    assert_eq!(json["model"], "boileau-rakheja-1998");
}

/// Scans |FRF| on 0.5–20 Hz in 0.005 Hz steps; returns (f at peak, peak) for a magnitude.
fn peak_of(f: impl Fn(f64) -> f64) -> (f64, f64) {
    (100..4000)
        .map(|i| i as f64 * 0.005)
        .map(|hz| (hz, f(hz)))
        .fold((0.0, 0.0), |best, p| if p.1 > best.1 { p } else { best })
}

#[test]
fn default_model_falls_in_the_human_data_envelopes() {
    let p = ModelParams::boileau_rakheja_1998();
    let seated = M_KG.iter().sum::<f64>();
    // static limit: the apparent mass is the seated mass
    let am0 = frequency_response(&p, 0.001).apparent_mass_kg;
    assert!((am0.norm() - seated).abs() < 1e-3 * seated, "AM(0) {am0}");
    let (f_am, am) = peak_of(|f| frequency_response(&p, f).apparent_mass_kg.norm());
    let ratio = am / seated;
    println!("apparent mass peak {ratio:.3} × static at {f_am} Hz");
    assert!((4.0..=6.0).contains(&f_am), "AM resonance at {f_am} Hz");
    assert!((1.3..=1.9).contains(&ratio), "AM peak {ratio} × static");
    let (f_t, t) = peak_of(|f| frequency_response(&p, f).transmissibility_head.norm());
    println!("seat-to-head transmissibility peak {t:.3} at {f_t} Hz");
    assert!((4.0..=6.0).contains(&f_t), "STHT resonance at {f_t} Hz");
    assert!((1.2..=2.0).contains(&t), "STHT peak {t}");
    let m = modal(&p);
    println!("{m:?}");
    assert!((4.0..=8.0).contains(&m.natural_frequencies_hz[0]));
    assert_eq!(m.natural_frequencies_hz.len(), 4);
    // two of the four modes are over-damped: 2 complex pairs + 4 real poles, the fastest near −1343 s⁻¹
    assert_eq!(m.poles.complex.len(), 2);
    assert_eq!(m.poles.real_s.len(), 4);
    let fastest = m.poles.real_s.iter().fold(0.0f64, |a, &s| a.min(s));
    assert!(
        (fastest + 1343.0).abs() < 2.0,
        "fastest real pole {fastest}"
    );
}

/// Amplitude of the component at f_hz over a whole number of cycles at the end of the record.
fn amplitude(v: &[f64], fs: f64, f_hz: f64, cycles: usize) -> f64 {
    let n = (cycles as f64 * fs / f_hz).round() as usize;
    let start = v.len() - n;
    let (mut s, mut c) = (0.0, 0.0);
    for (k, x) in v[start..].iter().enumerate() {
        let ph = 2.0 * PI * f_hz * (start + k) as f64 / fs;
        s += x * ph.sin();
        c += x * ph.cos();
    }
    2.0 * (s * s + c * c).sqrt() / n as f64
}

#[test]
fn a_steady_sine_reproduces_the_frequency_response() {
    let p = ModelParams::boileau_rakheja_1998();
    let fs = 1000.0;
    for f_hz in [2.0, 4.7, 10.0] {
        let input = sine(fs, 8000, f_hz, 1.0);
        for integrator in [Integrator::Rk4, Integrator::Exact] {
            let sim = run(&input, fs, &opts(integrator));
            let h = frequency_response(&p, f_hz);
            let t_time = amplitude(&to_f64(&sim.series.head_neck_z_ms2), fs, f_hz, 10);
            let seat = dynamic(&sim.series.seat_force_n, sim.summary.seat_force_n.static_n);
            let am_time = amplitude(&seat, fs, f_hz, 10);
            let l5 = dynamic(&sim.series.l5s1_force_n, sim.summary.l5s1_force_n.static_n);
            let l5_time = amplitude(&l5, fs, f_hz, 10);
            for (what, time, freq) in [
                ("|T_head|", t_time, h.transmissibility_head.norm()),
                ("|AM|", am_time, h.apparent_mass_kg.norm()),
                ("|F_L5S1/a|", l5_time, h.l5s1_force_per_ms2.norm()),
            ] {
                let e = (time / freq - 1.0).abs();
                println!("{f_hz} Hz {integrator:?} {what}: time {time:.5}, frf {freq:.5}, {e:.1e}");
                assert!(
                    e < 0.01,
                    "{what} at {f_hz} Hz: time domain {time}, FRF {freq}"
                );
            }
        }
    }
}

#[test]
fn rk4_without_sub_stepping_diverges_at_2_1_ms() {
    let fs = 1.0 / 2.1e-3;
    let input = half_sine(fs, (5.0 * fs) as usize, 0.1, 0.05, 5.0);
    let plain = SpineOptions {
        rk4_max_step_s: f64::INFINITY,
        ..SpineOptions::default()
    };
    let unstable = run(&input, fs, &plain).summary;
    assert_eq!(unstable.sub_steps_per_sample, 1);
    // the unstable pole is real with RK4 amplification ≈ +1.05 per step: a monotone run-away
    let excursion = (unstable.l5s1_force_n.max - unstable.l5s1_force_n.static_n)
        .abs()
        .max((unstable.l5s1_force_n.min - unstable.l5s1_force_n.static_n).abs());
    assert!(
        excursion > 1e9,
        "no sub-stepping at 2.1 ms should blow up, excursion {excursion} N"
    );
    let stable = run(&input, fs, &SpineOptions::default());
    assert_eq!(stable.summary.sub_steps_per_sample, 3);
    assert!((stable.summary.step_s - 0.7e-3).abs() < 1e-12);
    assert!(stable.summary.l5s1_force_n.max < 1000.0);
    let last_second = &stable.series.l5s1_force_n[stable.series.len() - 476..];
    let static_n = stable.summary.l5s1_force_n.static_n;
    assert!(
        last_second
            .iter()
            .all(|&f| (f64::from(f) - static_n).abs() < 1e-3)
    );
    // long enough, the state overflows and the run is refused
    let long = half_sine(fs, (60.0 * fs) as usize, 0.1, 0.05, 5.0);
    assert!(matches!(
        simulate(&long, rate(fs), mass(75.0), &plain),
        Err(SpineError::Diverged { .. })
    ));
}

#[test]
fn proportional_scaling_keeps_frequencies_and_scales_forces() {
    let p = ModelParams::boileau_rakheja_1998();
    let base = modal(&p).natural_frequencies_hz;
    let heavy = p.scaled(mass(100.0), MassScaling::Proportional);
    for (a, b) in modal(&heavy).natural_frequencies_hz.iter().zip(&base) {
        assert!((a / b - 1.0).abs() < 1e-9);
    }
    let fs = 1000.0;
    let input = half_sine(fs, 2000, 0.3, 0.05, 10.0);
    let o = opts(Integrator::Exact);
    let s75 = run(&input, fs, &o);
    let s100 = simulate(&input, rate(fs), mass(100.0), &o).unwrap();
    let r = 100.0 / 75.0;
    for i in 0..input.len() {
        let (f75, f100) = (s75.series.l5s1_force_n[i], s100.series.l5s1_force_n[i]);
        assert!((f64::from(f100) - r * f64::from(f75)).abs() < 1e-5 * f64::from(f100));
        assert!((s100.series.head_neck_z_ms2[i] - s75.series.head_neck_z_ms2[i]).abs() < 1e-5);
    }
    assert!((s100.summary.l5s1_force_n.static_n - r * G_MS2 * 42.42).abs() < 1e-9);
    assert_eq!(s100.summary.body_mass_kg, 100.0);
}

#[test]
fn masses_only_scaling_shifts_frequencies_by_root_mass_ratio() {
    let p = ModelParams::boileau_rakheja_1998();
    let base = modal(&p).natural_frequencies_hz;
    for kg in [50.0, 100.0] {
        let q = p.scaled(mass(kg), MassScaling::MassesOnly);
        let expect = (75.0f64 / kg).sqrt();
        for (a, b) in modal(&q).natural_frequencies_hz.iter().zip(&base) {
            assert!(
                (a / b - expect).abs() < 1e-9,
                "{kg} kg: {a} vs {b}·{expect}"
            );
        }
    }
    // and through simulate: the report's frequencies follow the rule asked for
    let o = SpineOptions {
        scaling: MassScaling::MassesOnly,
        ..SpineOptions::default()
    };
    let s = simulate(&[0.0; 10], rate(1000.0), mass(100.0), &o).unwrap();
    assert!((s.summary.natural_frequencies_hz[0] / base[0] - (0.75f64).sqrt()).abs() < 1e-9);
}

#[test]
fn compression_only_contact_lets_the_occupant_fall_freely() {
    // the seat drops at 2 g for 1 s: a linear seat would pull the occupant down; a real one cannot
    let fs = 1000.0;
    let input = vec![(-2.0 * G_MS2) as f32; 1000];
    let linear = run(&input, fs, &SpineOptions::default());
    assert!(linear.summary.negative_seat_force);
    assert!(linear.summary.seat_force_n.min < -100.0);
    let free = run(
        &input,
        fs,
        &SpineOptions {
            contact: SeatContact::CompressionOnly,
            integrator: Integrator::Exact,
            ..SpineOptions::default()
        },
    );
    // the exact step cannot follow the non-linear contact: RK4 ran, and says so
    assert_eq!(free.summary.integrator, Integrator::Rk4);
    assert!(free.series.seat_force_n.iter().all(|&f| f >= 0.0));
    assert!(free.summary.negative_seat_force);
    assert!(free.summary.seat_contact_lost_s > 0.9);
    check_identities(&free.series);
    // free fall: every body accelerates at −g and the spine unloads (closed form)
    let end = free.series.len() - 1;
    assert!(
        free.series.l5s1_force_n[end].abs() < 0.5,
        "F_L5S1 {}",
        free.series.l5s1_force_n[end]
    );
    for b in 0..4 {
        let a = f64::from(free.series.body_acceleration_ms2(b).unwrap()[end]);
        assert!((a + G_MS2).abs() < 0.01, "body {b}: {a}");
    }
}

#[test]
fn summary_only_run_matches_the_full_run() {
    let fs = 1000.0;
    let input = half_sine(fs, 1500, 0.2, 0.05, 9.0);
    let full = run(&input, fs, &SpineOptions::default());
    let mut forces = Vec::new();
    let summary = simulate_summary(
        &input,
        rate(fs),
        mass(75.0),
        &SpineOptions::default(),
        |f| forces.push(f as f32),
    )
    .unwrap();
    assert_eq!(summary, full.summary);
    assert_eq!(forces, full.series.l5s1_force_n);
    let (i_max, _) = full
        .series
        .l5s1_force_n
        .iter()
        .enumerate()
        .fold((0, f32::MIN), |b, (i, &f)| if f > b.1 { (i, f) } else { b });
    assert!((summary.l5s1_force_n.t_max_s - i_max as f64 / fs).abs() < 1e-12);
    let row = full.series.row(i_max).unwrap();
    assert_eq!(row[7], f64::from(full.series.l5s1_force_n[i_max]));
    assert!((row[0] - i_max as f64 / fs).abs() < 1e-12);
    assert!(full.series.row(full.series.len()).is_none());
    assert_eq!(full.series.rows().count(), input.len());
    assert_eq!(Series::COLUMNS[7], "l5s1_force_n");
}

#[test]
fn bad_inputs_and_parameters_are_refused() {
    let o = SpineOptions::default();
    assert_eq!(
        simulate(&[], rate(100.0), mass(75.0), &o),
        Err(SpineError::EmptyInput)
    );
    assert_eq!(
        simulate(&[0.0, f32::NAN], rate(100.0), mass(75.0), &o),
        Err(SpineError::NonFiniteInput { index: 1 })
    );
    assert_eq!(
        simulate(&[0.0; 4], rate(0.5), mass(75.0), &o),
        Err(SpineError::RateTooLow { rate_hz: 0.5 })
    );
    let bad_step = SpineOptions {
        rk4_max_step_s: 0.0,
        ..SpineOptions::default()
    };
    assert!(matches!(
        simulate(&[0.0], rate(100.0), mass(75.0), &bad_step),
        Err(SpineError::InvalidOptions(_))
    ));
    let good = ModelParams::boileau_rakheja_1998().bodies().clone();
    assert!(ModelParams::new(good.clone()).is_ok());
    let with = |i: usize, f: &dyn Fn(&mut Body)| {
        let mut b = good.clone();
        f(&mut b[i]);
        ModelParams::new(b)
    };
    assert!(with(2, &|b| b.mass_kg = 0.0).is_err());
    assert!(with(1, &|b| b.k_below_n_m = -1.0).is_err());
    assert!(with(3, &|b| b.c_below_ns_m = f64::NAN).is_err());
    // no seat spring: the occupant floats (a zero pole)
    assert!(with(0, &|b| b.k_below_n_m = 0.0).is_err());
    // no damping anywhere: never settles
    let mut undamped = good.clone();
    for b in &mut undamped {
        b.c_below_ns_m = 0.0;
    }
    assert!(ModelParams::new(undamped).is_err());
    // serde validates too
    let json = serde_json::to_value(ModelParams::boileau_rakheja_1998()).unwrap();
    let back: ModelParams = serde_json::from_value(json.clone()).unwrap();
    assert_eq!(back, ModelParams::boileau_rakheja_1998());
    let mut broken = json;
    broken["bodies"][0]["mass_kg"] = serde_json::json!(-3.0);
    assert!(serde_json::from_value::<ModelParams>(broken).is_err());
}

#[test]
fn a_constant_seat_acceleration_settles_to_the_added_weight() {
    // steady state under a_s = 1 m/s²: every body accelerates with the seat, so F_0 = Σm (g + 1) and
    // F_1 = Σ_{i≥1} m_i (g + 1) (closed form), and the static deflection is −K⁻¹M·1 (a_s = const)
    let input = vec![1.0f32; 3000];
    for integrator in [Integrator::Rk4, Integrator::Exact] {
        let sim = run(&input, 1000.0, &opts(integrator));
        let end = sim.series.len() - 1;
        let seat = f64::from(sim.series.seat_force_n[end]);
        let l5s1 = f64::from(sim.series.l5s1_force_n[end]);
        assert!(
            (seat - 55.2 * (G_MS2 + 1.0)).abs() < 1e-3,
            "{integrator:?} seat {seat}"
        );
        assert!(
            (l5s1 - 42.42 * (G_MS2 + 1.0)).abs() < 1e-3,
            "{integrator:?} l5s1 {l5s1}"
        );
        let head = f64::from(sim.series.head_neck_z_ms2[end]);
        assert!((head - 1.0).abs() < 1e-5);
    }
}

/// Every f64 output of one run, per sample: seat and L5/S1 forces, then the four body accelerations.
fn route_outputs(
    input: &[f32],
    fs: f64,
    o: &SpineOptions,
    m: BodyMass,
    route: Rk4Route,
) -> (SpineReport, [Vec<f64>; 6]) {
    let mut out: [Vec<f64>; 6] = Default::default();
    let report = simulate_route(input, rate(fs), m, o, route, |_, s| {
        out[0].push(s.seat_force_n);
        out[1].push(s.l5s1_force_n);
        for (c, a) in out[2..].iter_mut().zip(s.acceleration_ms2) {
            c.push(a);
        }
    })
    .unwrap();
    (report, out)
}

/// A deterministic broadband signal: a 32-bit LCG's white noise plus three sines, `rms`-ish m/s².
fn broadband(fs: f64, n: usize, rms: f64) -> Vec<f32> {
    let mut state = 0x2545_f491_u32;
    (0..n)
        .map(|i| {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let noise = f64::from(state >> 8) / f64::from(1u32 << 24) - 0.5;
            let t = i as f64 / fs;
            (rms * (1.7 * noise
                + 0.6 * (2.0 * PI * 4.3 * t).sin()
                + 0.4 * (2.0 * PI * 11.0 * t).sin()
                + 0.3 * (2.0 * PI * 37.0 * t).sin())) as f32
        })
        .collect()
}

/// A step of `amp` m/s² at `t0_s`.
fn step(fs: f64, n: usize, t0_s: f64, amp: f64) -> Vec<f32> {
    (0..n)
        .map(|i| {
            if i as f64 / fs >= t0_s {
                amp as f32
            } else {
                0.0
            }
        })
        .collect()
}

/// |a − b| relative to the larger of |b| and the channel's peak |b| (a body acceleration crosses zero,
/// where a pointwise ratio means nothing).
fn rel_to_peak(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let peak = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / peak.max(y.abs())))
}

/// A summary extreme and its time: equal to `tol`, and the time is the same sample unless the two
/// samples tie to `tol` in both runs' series.
fn same_extreme(
    what: &str,
    (v, t): (f64, f64),
    (w, u): (f64, f64),
    a: &[f64],
    b: &[f64],
    fs: f64,
    tol: f64,
) -> f64 {
    let d = (v - w).abs() / w.abs().max(f64::MIN_POSITIVE);
    assert!(d <= tol, "{what}: {v} vs {w}, relative {d:e}");
    if t != u {
        let (i, j) = ((t * fs).round() as usize, (u * fs).round() as usize);
        assert!(
            (a[i] - a[j]).abs() <= tol * w.abs() && (b[i] - b[j]).abs() <= tol * w.abs(),
            "{what}: at {t} s vs {u} s without a tie"
        );
    }
    d
}

#[test]
fn rk4_fused_map_equals_the_stage_by_stage_rk4() {
    let tol = 1e-9;
    let mut worst_series = 0.0f64;
    let mut worst_summary = 0.0f64;
    let shocks = |fs: f64, n: usize| {
        let a = half_sine(fs, n, 0.3, 0.04, 12.0);
        let b = half_sine(fs, n, 1.1, 0.1, -9.0);
        a.iter().zip(&b).map(|(x, y)| x + y).collect::<Vec<f32>>()
    };
    let default = SpineOptions::default();
    // masses-only at 20 kg: a pole at −5142 s⁻¹, so RK4's stability limit (0.49 ms) sets the sub-step
    let light = (
        SpineOptions {
            scaling: MassScaling::MassesOnly,
            ..SpineOptions::default()
        },
        mass(20.0),
    );
    let mut cases: Vec<(String, f64, Vec<f32>, SpineOptions, BodyMass)> = Vec::new();
    for fs in [160.0, 1000.0, 7161.458, 500.0, 37.0] {
        let n = (3.0 * fs) as usize;
        let m = mass(75.0);
        cases.push((
            format!("shocks {fs} Hz"),
            fs,
            shocks(fs, n),
            default.clone(),
            m,
        ));
        cases.push((
            format!("broadband {fs} Hz"),
            fs,
            broadband(fs, n, 1.5),
            default.clone(),
            m,
        ));
        cases.push((
            format!("step {fs} Hz"),
            fs,
            step(fs, n, 0.25, 3.0),
            default.clone(),
            m,
        ));
    }
    cases.push((
        "broadband 1000 Hz, 20 kg masses-only".into(),
        1000.0,
        broadband(1000.0, 3000, 1.5),
        light.0.clone(),
        light.1,
    ));
    cases.push((
        "shocks 160 Hz, 20 kg masses-only".into(),
        160.0,
        shocks(160.0, 480),
        light.0,
        light.1,
    ));
    let mut sub_steps_seen = Vec::new();
    for (name, fs, input, o, m) in &cases {
        let (map, a) = route_outputs(input, *fs, o, *m, Rk4Route::FusedMap);
        let (stages, b) = route_outputs(input, *fs, o, *m, Rk4Route::StageByStage);
        // the report's integrator, step and sub-steps are RK4's, whichever route
        assert_eq!(map.integrator, Integrator::Rk4);
        assert_eq!(map.step_s, stages.step_s, "{name}");
        assert_eq!(
            map.sub_steps_per_sample, stages.sub_steps_per_sample,
            "{name}"
        );
        sub_steps_seen.push(map.sub_steps_per_sample);
        for (c, (x, y)) in a.iter().zip(&b).enumerate() {
            assert_eq!(x.len(), input.len());
            let d = rel_to_peak(x, y);
            assert!(d <= tol, "{name}: output {c} differs by {d:e}");
            worst_series = worst_series.max(d);
        }
        let pairs = [
            (&map.seat_force_n, &stages.seat_force_n, &a[0], &b[0]),
            (&map.l5s1_force_n, &stages.l5s1_force_n, &a[1], &b[1]),
        ];
        for (p, q, x, y) in pairs {
            assert_eq!(p.static_n, q.static_n);
            for (v, w) in [
                ((p.max, p.t_max_s), (q.max, q.t_max_s)),
                ((p.min, p.t_min_s), (q.min, q.t_min_s)),
            ] {
                worst_summary = worst_summary.max(same_extreme(name, v, w, x, y, *fs, tol));
            }
        }
        for (p, q) in map.bodies.iter().zip(&stages.bodies) {
            assert_eq!(p.name, q.name);
            let peak = q
                .acceleration_ms2
                .max
                .abs()
                .max(q.acceleration_ms2.min.abs());
            for (v, w) in [
                (p.acceleration_ms2.max, q.acceleration_ms2.max),
                (p.acceleration_ms2.min, q.acceleration_ms2.min),
            ] {
                let d = (v - w).abs() / peak;
                assert!(d <= tol, "{name}: {} extreme {v} vs {w}", p.name);
                worst_summary = worst_summary.max(d);
            }
        }
        assert_eq!(
            map.seat_contact_lost_s, stages.seat_contact_lost_s,
            "{name}"
        );
        assert_eq!(
            map.negative_seat_force, stages.negative_seat_force,
            "{name}"
        );
        // the rest of the report is shared code, identical
        let mut same = map.clone();
        same.seat_force_n = stages.seat_force_n.clone();
        same.l5s1_force_n = stages.l5s1_force_n.clone();
        same.bodies = stages.bodies.clone();
        assert_eq!(same, stages, "{name}");
        // the public route is the fused map
        let public = simulate(input, rate(*fs), *m, o).unwrap();
        assert_eq!(public.summary, map, "{name}");
    }
    // compression-only contact is non-linear: both routes are the stage-by-stage RK4, bit for bit
    let contact = SpineOptions {
        contact: SeatContact::CompressionOnly,
        ..SpineOptions::default()
    };
    let input = half_sine(160.0, 480, 0.3, 0.1, -15.0);
    let m = mass(75.0);
    let (r, a) = route_outputs(&input, 160.0, &contact, m, Rk4Route::FusedMap);
    let (q, b) = route_outputs(&input, 160.0, &contact, m, Rk4Route::StageByStage);
    assert!(r.seat_contact_lost_s > 0.0);
    assert_eq!((r, a), (q, b));
    println!("sub-steps per sample seen: {sub_steps_seen:?}");
    println!("max relative difference: series {worst_series:.3e}, summary {worst_summary:.3e}");
    assert!(
        sub_steps_seen.contains(&7) && sub_steps_seen.contains(&1) && sub_steps_seen.contains(&3)
    );
}

/// A shock train over broadband vibration: a half-sine jolt of alternating sign every 7 s (as the 8-hour
/// generator writes), on [`broadband`].
fn shock_train(fs: f64, n: usize) -> Vec<f32> {
    let base = broadband(fs, n, 0.8);
    base.iter()
        .enumerate()
        .map(|(i, &b)| {
            let t = i as f64 / fs;
            let phase = t % 7.0;
            let sign = if ((t / 7.0) as u64).is_multiple_of(2) {
                1.0
            } else {
                -0.7
            };
            let jolt = if phase < 0.08 {
                sign * 9.0 * (PI * phase / 0.08).sin()
            } else {
                0.0
            };
            (f64::from(b) + jolt) as f32
        })
        .collect()
}

/// The fused map is the stage-by-stage RK4 to rounding, not merely close: over 10⁵ steps every output
/// series (seat and L5/S1 force, the four body accelerations, each a fixed linear function of the state)
/// agrees to 1e-12 of its peak. A Q matrix off by one Taylor term, or the midpoint input taken as u_k
/// instead of (u_k + u_{k+1})/2, differs by 1e-5 or more here.
#[test]
fn rk4_fused_map_equals_the_stage_by_stage_rk4_to_rounding_over_1e5_steps() {
    let n = 100_000;
    let cases: [(&str, f64, Vec<f32>); 4] = [
        ("shock train 1000 Hz", 1000.0, shock_train(1000.0, n)),
        ("sine 4.5 Hz at 1000 Hz", 1000.0, sine(1000.0, n, 4.5, 2.0)),
        // two and three sub-steps per sample: the composed map, not only P(hA)
        ("shock train 500 Hz", 500.0, shock_train(500.0, n)),
        ("sine 11 Hz at 400 Hz", 400.0, sine(400.0, n, 11.0, 2.0)),
    ];
    let o = SpineOptions::default();
    let mut worst = 0.0f64;
    for (name, fs, input) in &cases {
        let (map, a) = route_outputs(input, *fs, &o, mass(75.0), Rk4Route::FusedMap);
        let (stages, b) = route_outputs(input, *fs, &o, mass(75.0), Rk4Route::StageByStage);
        assert_eq!(map.sub_steps_per_sample, stages.sub_steps_per_sample);
        // forces without their static part, so the comparison is to the dynamic peak, not the weight
        let statics = [
            map.seat_force_n.static_n,
            map.l5s1_force_n.static_n,
            0.0,
            0.0,
            0.0,
            0.0,
        ];
        for (c, ((x, y), s)) in a.iter().zip(&b).zip(statics).enumerate() {
            assert_eq!(x.len(), n);
            let dynamic = |v: &[f64]| v.iter().map(|f| f - s).collect::<Vec<f64>>();
            let d = rel_to_peak(&dynamic(x), &dynamic(y));
            assert!(d <= 1e-12, "{name}: output {c} differs by {d:e}");
            worst = worst.max(d);
        }
    }
    println!("10^5 steps: max relative difference (to each series' peak) {worst:.3e}");
}
