//! ISO 2631-1 against independent values: ISO 8041-1 Annex B factors, the ISO 8041-2 burst test, closed
//! forms, and daily-exposure arithmetic done by hand.

use serde_json::Value;
use spinedose_core::iso2631_1::{
    self, Activity, Class, LimitProfile, Weighting, analog_response, combine_activities, design,
};
use spinedose_core::{Axis, Exposure, Recording, SampleRate, Xyz};
use std::f64::consts::PI;

fn fixture() -> Value {
    serde_json::from_str(include_str!("fixtures/iso8041-annex-b.json")).expect("fixture is JSON")
}

/// (n, |W|) pairs of ISO 8041-1 Annex B for one weighting; f = 10^(n/10) Hz.
fn annex_b(name: &str) -> Vec<(f64, f64)> {
    fixture()["annex_b_factors"][name]
        .as_array()
        .expect("table")
        .iter()
        .map(|row| {
            let n = row[0].as_f64().expect("n");
            (10f64.powf(n / 10.0), row[1].as_f64().expect("factor"))
        })
        .collect()
}

fn rate(hz: f64) -> SampleRate {
    SampleRate::new(hz).unwrap()
}

const ALL: [Weighting; 3] = [Weighting::Wk, Weighting::Wd, Weighting::Wc];

/// Amplitude ratio and phase (degrees) of a steady-state sine through the digital filter: run from rest for
/// 12 s (the slowest pole, 0.4 Hz with ζ = 0.71, decays to e⁻²¹), then least-squares fit y = a sin + b cos
/// over ≥ 2 periods: y = R sin(ωt + φ) with R = √(a² + b²), φ = atan2(b, a).
fn measured_response(weighting: Weighting, f_hz: f64, fs_hz: f64) -> (f64, f64) {
    let mut filter = design(weighting, rate(fs_hz)).filter();
    let settle = (12.0 * fs_hz) as usize;
    let measure = ((2.0 / f_hz).max(2.0) * fs_hz) as usize;
    let (mut ss, mut cc, mut sc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..settle + measure {
        let phase = 2.0 * PI * f_hz * i as f64 / fs_hz;
        let (s, c) = phase.sin_cos();
        let y = filter.step(s);
        if i >= settle {
            ss += s * s;
            cc += c * c;
            sc += s * c;
            ys += y * s;
            yc += y * c;
        }
    }
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    (a.hypot(b), b.atan2(a).to_degrees())
}

fn measured_gain(weighting: Weighting, f_hz: f64, fs_hz: f64) -> f64 {
    measured_response(weighting, f_hz, fs_hz).0
}

/// Annex B phase (degrees) tables, same f = 10^(n/10) Hz grid.
fn annex_b_phase(name: &str) -> Vec<(f64, f64)> {
    fixture()["annex_b_phase_deg"][name]
        .as_array()
        .expect("table")
        .iter()
        .map(|row| {
            (
                10f64.powf(row[0].as_f64().unwrap() / 10.0),
                row[1].as_f64().unwrap(),
            )
        })
        .collect()
}

#[test]
fn digital_phase_is_causal_and_matches_annex_b() {
    // A zero-phase (filtfilt) or sign-flipped realisation would miss these by tens of degrees. The bilinear
    // map's frequency compression shifts phase slightly near 80 Hz: 3° covers it at 1 kHz.
    for w in ALL {
        let mut worst = 0.0f64;
        for (f_hz, phase) in annex_b_phase(w.name())
            .into_iter()
            .filter(|&(f, _)| f <= 80.0)
        {
            let (_, got) = measured_response(w, f_hz, 1000.0);
            let diff = (got - phase).rem_euclid(360.0);
            let diff = diff.min(360.0 - diff);
            assert!(
                diff < 3.0,
                "{w} at {f_hz:.3} Hz: phase {got:.2}° vs Annex B {phase}° (mod 360)"
            );
            worst = worst.max(diff);
        }
        eprintln!("{w} fs 1000 Hz: worst phase deviation from Annex B {worst:.2}°");
    }
}

#[test]
fn analog_definition_reproduces_annex_b() {
    for w in ALL {
        let table = annex_b(w.name());
        assert_eq!(table.len(), 37);
        for (f_hz, factor) in table {
            let h = analog_response(w, f_hz).norm();
            assert!(
                (h / factor - 1.0).abs() < 5e-4,
                "{w} at {f_hz:.4} Hz: {h} vs Annex B {factor}"
            );
        }
    }
}

#[test]
fn digital_weightings_match_annex_b_within_1_percent_from_0_1_to_80_hz() {
    for fs_hz in [1000.0, 1280.0, 4096.0] {
        for w in ALL {
            let mut worst = 0.0f64;
            for (f_hz, factor) in annex_b(w.name()).into_iter().filter(|&(f, _)| f <= 80.0) {
                let g = measured_gain(w, f_hz, fs_hz);
                let err = g / factor - 1.0;
                assert!(
                    err.abs() < 0.01,
                    "{w} at fs {fs_hz}: {f_hz:.3} Hz gain {g} vs Annex B {factor}"
                );
                worst = worst.max(err.abs());
            }
            eprintln!(
                "{w} fs {fs_hz} Hz: worst deviation from Annex B {:.3} %",
                worst * 100.0
            );
        }
    }
}

#[test]
fn reference_gains_at_100_rad_s_through_the_digital_filter() {
    let refs = &fixture()["table1_reference_factors_100rad_s"];
    for w in ALL {
        let expected = refs[w.name()].as_f64().unwrap();
        for fs_hz in [1000.0, 2000.0] {
            let g = measured_gain(w, 100.0 / (2.0 * PI), fs_hz);
            // 4 printed digits: ±0.5 in the last place plus the filter's ≤ 0.1 % at 15.9 Hz.
            assert!(
                (g / expected - 1.0).abs() < 1.5e-3,
                "{w} fs {fs_hz}: {g} vs {expected}"
            );
        }
    }
}

/// ISO 8041-2 Table 8 signal: saw-tooth (0 → +A, jump to −A, back to 0) at 100 rad/s, A = 1 m/s²;
/// bursts of `cycles` whole cycles starting at 1 s, every 10 s, in 60 s; None = uninterrupted.
fn burst_signal(cycles: Option<u32>, fs_hz: f64) -> Vec<f32> {
    let period_s = 2.0 * PI / 100.0;
    let saw = |t: f64| {
        let phase = (t / period_s).fract();
        if phase < 0.5 {
            2.0 * phase
        } else {
            2.0 * (phase - 1.0)
        }
    };
    (0..(60.0 * fs_hz) as usize)
        .map(|i| {
            let t = i as f64 / fs_hz;
            let v = match cycles {
                None => saw(t),
                Some(n) => {
                    let since = t - 1.0;
                    let in_burst = since >= 0.0 && since % 10.0 < f64::from(n) * period_s;
                    if in_burst { saw(since % 10.0) } else { 0.0 }
                }
            };
            v as f32
        })
        .collect()
}

#[test]
fn burst_test_of_iso_8041_2_for_wk_and_wd() {
    let fs_hz = 1000.0;
    let values = &fixture()["burst_test"]["values"];
    // The signal on x (Wd) and z (Wk) of one recording; y quiet.
    for (label, cycles) in [
        ("1", Some(1)),
        ("2", Some(2)),
        ("4", Some(4)),
        ("8", Some(8)),
        ("16", Some(16)),
        ("continuous", None),
    ] {
        let s = burst_signal(cycles, fs_hz);
        let rec = Recording::new(rate(fs_hz), s.clone(), vec![0.0; s.len()], s).unwrap();
        let mut warnings = Vec::new();
        let report = iso2631_1::evaluate(
            &rec,
            &Exposure::default(),
            &LimitProfile::eu(),
            &mut warnings,
        )
        .unwrap();
        for (axis, name) in [(Axis::X, "Wd"), (Axis::Z, "Wk")] {
            let a = report.axes.get(axis);
            assert_eq!(a.weighting.name(), name);
            let got = [
                a.a_w_ms2,
                a.vdv_ms175,
                a.mtvv_ms2.unwrap(),
                a.mtvv_exp_ms2.unwrap(),
            ];
            let want: Vec<f64> = values[name][label]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            for (i, metric) in ["rms", "vdv", "mtvv_linear", "mtvv_exponential"]
                .iter()
                .enumerate()
            {
                let err = got[i] / want[i] - 1.0;
                eprintln!(
                    "{name} {label:>10} {metric:>16}: {:.5} vs {:.5} ({:+.2} %)",
                    got[i],
                    want[i],
                    err * 100.0
                );
                assert!(
                    err.abs() < 0.05,
                    "{name} burst {label} {metric}: {} vs {}",
                    got[i],
                    want[i]
                );
            }
        }
    }
}

/// A deterministic vibration record: sines on each axis plus a small linear-congruential noise.
fn vibration(fs_hz: f64, seconds: f64) -> Xyz<Vec<f64>> {
    let n = (fs_hz * seconds) as usize;
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    let mut noise = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let mut axes = Xyz::new(
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for i in 0..n {
        let t = i as f64 / fs_hz;
        axes.x
            .push(0.3 * (2.0 * PI * 1.1 * t).sin() + 0.2 * noise());
        axes.y
            .push(0.2 * (2.0 * PI * 2.3 * t).sin() + 0.2 * noise());
        axes.z.push(
            0.6 * (2.0 * PI * 4.7 * t).sin()
                + 0.4 * noise()
                + if i % 7000 == 3500 { 8.0 } else { 0.0 },
        );
    }
    axes
}

fn recording(fs_hz: f64, axes: &Xyz<Vec<f64>>) -> Recording {
    let f = |v: &Vec<f64>| v.iter().map(|&s| s as f32).collect::<Vec<f32>>();
    Recording::new(rate(fs_hz), f(&axes.x), f(&axes.y), f(&axes.z)).unwrap()
}

fn remove_mean(v: &[f64]) -> Vec<f64> {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    v.iter().map(|s| s - mean).collect()
}

#[test]
fn a_constant_offset_changes_nothing_once_the_mean_is_removed() {
    let fs_hz = 500.0;
    let clean = vibration(fs_hz, 60.0);
    let offsets = Xyz::new(0.35, -0.2, 9.80665);
    let offset = clean
        .clone()
        .map(|axis, v| v.iter().map(|s| s + offsets.get(axis)).collect::<Vec<_>>());
    let conditioned = |a: &Xyz<Vec<f64>>| a.clone().map(|_, v| remove_mean(&v));
    let eval = |a: &Xyz<Vec<f64>>| {
        let mut w = Vec::new();
        let r = iso2631_1::evaluate(
            &recording(fs_hz, a),
            &Exposure::default(),
            &LimitProfile::eu(),
            &mut w,
        )
        .unwrap();
        (r, w)
    };
    let (reference, w_ref) = eval(&conditioned(&clean));
    let (shifted, w_shifted) = eval(&conditioned(&offset));
    assert!(
        w_ref.is_empty() && w_shifted.is_empty(),
        "{w_ref:?} {w_shifted:?}"
    );
    for axis in Axis::ALL {
        let (a, b) = (reference.axes.get(axis), shifted.axes.get(axis));
        let pairs = [
            (a.a_w_ms2, b.a_w_ms2),
            (a.vdv_ms175, b.vdv_ms175),
            (a.mtvv_ms2.unwrap(), b.mtvv_ms2.unwrap()),
            (a.crest_factor.unwrap(), b.crest_factor.unwrap()),
        ];
        for (x, y) in pairs {
            // Only f32 storage of 9.8 + s versus s differs: ≤ 1e-6 relative per sample.
            assert!((x / y - 1.0).abs() < 1e-4, "{axis}: {x} vs {y}");
        }
    }
    // Without conditioning the filter starts on a 9.8 m/s² step: the z transient dominates MTVV.
    let (raw, w_raw) = eval(&offset);
    assert!(w_raw.iter().any(|w| w.code == "iso2631_1_offset_present"));
    assert!(raw.axes.z.mtvv_ms2.unwrap() > 2.0 * reference.axes.z.mtvv_ms2.unwrap());
}

#[test]
fn sine_on_each_axis_gives_annex_b_a_w_a8_from_the_highest_axis_and_the_vector_sum() {
    // Third-octave centres with Annex B factors: x Wd at 1 Hz (1.011), y Wd at 6.31 Hz (0.3226),
    // z Wk at 6.31 Hz (1.054); amplitudes 0.4, 1.0, 0.5 m/s² for 120 s at 1 kHz, 2 h daily exposure.
    let fs_hz = 1000.0;
    let f8 = 10f64.powf(0.8);
    let n = (120.0 * fs_hz) as usize;
    let sine = |a: f64, f: f64| {
        (0..n)
            .map(|i| (a * (2.0 * PI * f * i as f64 / fs_hz).sin()) as f32)
            .collect()
    };
    let rec = Recording::new(rate(fs_hz), sine(0.4, 1.0), sine(1.0, f8), sine(0.5, f8)).unwrap();
    let exposure = Exposure::new(2.0, 240.0, 20.0, 45.0).unwrap();
    let mut w = Vec::new();
    let r = iso2631_1::evaluate(&rec, &exposure, &LimitProfile::eu(), &mut w).unwrap();
    let expected_aw = Xyz::new(1.011 * 0.4, 0.3226 * 1.0, 1.054 * 0.5).map(|_, v| v / 2f64.sqrt());
    for axis in Axis::ALL {
        let got = r.axes.get(axis).a_w_ms2;
        // 1 % covers Annex B rounding, the filter and the start-up transient over 120 s.
        assert!(
            (got / expected_aw.get(axis) - 1.0).abs() < 0.01,
            "{axis}: {got} vs {}",
            expected_aw.get(axis)
        );
    }
    // A_j(8) = k a_w √(2/8): x 1.4·0.2859·0.5 = 0.2001, y 0.1597·…, z 0.3726·0.5 = 0.1863.
    let a8 = Xyz::new(
        1.4 * expected_aw.x * 0.5,
        1.4 * expected_aw.y * 0.5,
        expected_aw.z * 0.5,
    );
    assert_eq!(r.a8_axis, Axis::X);
    assert!(
        (r.a8_ms2 / a8.x - 1.0).abs() < 0.01,
        "{} vs {}",
        r.a8_ms2,
        a8.x
    );
    let av =
        ((1.4 * expected_aw.x).powi(2) + (1.4 * expected_aw.y).powi(2) + expected_aw.z.powi(2))
            .sqrt();
    assert!((r.vector_sum_ms2 / av - 1.0).abs() < 0.01);
    // The daily A(8) is the highest axis, not the vector sum scaled to 8 h (a known public bug).
    let highest = r.axes.x.a8_ms2.max(r.axes.y.a8_ms2).max(r.axes.z.a8_ms2);
    assert_eq!(r.a8_ms2, highest);
    assert!(r.a8_ms2 < 0.8 * r.vector_sum_ms2 * 0.5);
    // Steady sines: MTVV = a_w (whole 1 s windows of a 6.31 Hz sine hold 6.31 periods: ripple < 1.3 %),
    // no additional methods. (The crest factor sees the start-up overshoot, so it is not √2 here.)
    assert!((r.axes.z.mtvv_ms2.unwrap() / r.axes.z.a_w_ms2 - 1.0).abs() < 0.02);
    assert!(!r.additional_methods);
    assert_eq!(r.eu_2002_44.a8, Class::BelowAction);
    // The JSON contract: snake_case names, weightings "Wd"/"Wk", axes "x"/"y"/"z", classes in snake_case.
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["axes"]["x"]["weighting"], "Wd");
    assert_eq!(json["axes"]["z"]["weighting"], "Wk");
    assert_eq!(json["axes"]["x"]["k"], 1.4);
    assert_eq!(json["a8_axis"], "x");
    assert_eq!(json["eu_2002_44"]["a8"], "below_action");
    assert_eq!(json["profile"], "eu");
    for key in [
        "a_w_ms2",
        "crest_factor",
        "mtvv_ms2",
        "vdv_ms175",
        "a8_ms2",
        "vdv_daily_ms175",
    ] {
        assert!(json["axes"]["y"][key].is_number(), "{key}");
    }
    let back: iso2631_1::Iso2631_1Report = serde_json::from_value(json).unwrap();
    assert_eq!(back, r);
}

fn activity(a_w: Xyz<f64>, vdv: Xyz<f64>, exposure_h: f64, measured_h: f64) -> Activity {
    Activity::new(a_w, vdv, exposure_h * 3600.0, measured_h * 3600.0).unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

#[test]
fn a8_vdv_hse_points_and_time_to_action_by_hand() {
    // a_w 0.5 m/s² on x and z, measured 2 h, exposed 4 h: A(8) = k 0.5 √(4/8).
    let d = combine_activities(&[activity(
        Xyz::new(0.5, 0.0, 0.5),
        Xyz::new(5.0, 0.0, 5.0),
        4.0,
        2.0,
    )]);
    assert!(close(d.a8_axes_ms2.z, 0.5 * 0.5f64.sqrt())); // 0.35355
    assert!(close(d.a8_axes_ms2.x, 1.4 * 0.5 * 0.5f64.sqrt())); // 0.49497
    assert_eq!((d.a8_axis, d.vdv_axis), (Axis::X, Axis::X));
    // VDV_exp = k 5 (4/2)^¼ = 1.4 · 5.9460 on x.
    assert!(close(d.vdv_axes_ms175.z, 5.0 * 2f64.powf(0.25)));
    assert!(close(d.vdv_daily_ms175, 1.4 * 5.0 * 2f64.powf(0.25)));
    // HSE points: 100 (0.35355/0.5)² = 50; action value 100, limit value 529.
    assert!(close(iso2631_1::daily::hse_points(d.a8_axes_ms2.z), 50.0));
    assert!(close(iso2631_1::daily::hse_points(0.5), 100.0));
    assert!(close(iso2631_1::daily::hse_points(1.15), 529.0));
    // Time to action: 8 h (0.5/(k 0.5))² = 8 h on z, 8/1.96 = 4.0816 h on x; to the limit on z 8·2.3² h.
    let t = iso2631_1::daily::time_to_reach_a8_h;
    assert!(close(t(0.5, 1.0, 0.5).unwrap(), 8.0));
    assert!(close(t(0.5, 1.4, 0.5).unwrap(), 8.0 / 1.96));
    assert!(close(t(1.15, 1.0, 0.5).unwrap(), 42.32));
    assert_eq!(t(0.5, 1.0, 0.0), None);
    // Time to the VDV action value 9.1: T_meas (9.1/(k VDV))⁴ = 2 h (9.1/5)⁴ = 21.944 h on z.
    let tv = iso2631_1::daily::time_to_reach_vdv_h(9.1, 1.0, 5.0, 7200.0).unwrap();
    assert!(close(tv, 2.0 * (9.1f64 / 5.0).powi(4)));
}

#[test]
fn activities_combine_per_axis_before_taking_the_highest_axis() {
    // Activity 1, 4 h: x 0.5, z 0.3; activity 2, 4 h: x 0.2, z 0.6 (a_w without k; k_x = 1.4).
    // Per axis: A_x(8) = 1.4 √((0.25 + 0.04)·4/8) = 0.53312, A_z(8) = √((0.09 + 0.36)·4/8) = 0.47434 → 0.53312.
    // Dominant axis of each activity first (x 0.7, then z 0.6) would give √((0.49 + 0.36)/2) = 0.65192 (+22 %).
    let a = activity(Xyz::new(0.5, 0.1, 0.3), Xyz::new(3.0, 1.0, 4.0), 4.0, 1.0);
    let b = activity(Xyz::new(0.2, 0.1, 0.6), Xyz::new(2.0, 1.0, 6.0), 4.0, 2.0);
    let d = combine_activities(&[a, b]);
    assert!(close(d.a8_axes_ms2.x, 1.4 * 0.145f64.sqrt()));
    assert!(close(d.a8_axes_ms2.z, 0.225f64.sqrt()));
    assert!(close(d.a8_axes_ms2.y, 1.4 * 0.1 * 1.0f64.sqrt()));
    assert_eq!(d.a8_axis, Axis::X);
    assert!((d.a8_ms2 - 0.533_104_1).abs() < 1e-7, "{}", d.a8_ms2);
    let dominant_first = (0.5f64 * (0.49 + 0.36)).sqrt();
    assert!(dominant_first / d.a8_ms2 > 1.2);
    // VDV_z = ((4·4^¼)⁴ + (6·2^¼)⁴)^¼ = (1024 + 2592)^¼ = 3616^¼ = 7.7546; VDV_x = 1.4 (81·4 + 16·2)^¼.
    assert!(close(d.vdv_axes_ms175.z, 3616f64.powf(0.25)));
    assert!(close(d.vdv_axes_ms175.x, 1.4 * 356f64.powf(0.25)));
    assert_eq!(d.vdv_axis, Axis::Z);
    assert!(
        (d.vdv_daily_ms175 - 7.7546).abs() < 1e-4,
        "{}",
        d.vdv_daily_ms175
    );
}

#[test]
fn class_boundaries_are_strict_and_profiles_differ_on_z() {
    let eight_h = |z: f64| {
        combine_activities(&[activity(
            Xyz::new(0.0, 0.0, z),
            Xyz::new(0.0, 0.0, 1.0),
            8.0,
            8.0,
        )])
    };
    let eu = LimitProfile::eu();
    let de: LimitProfile = "de".parse().unwrap();
    // Exactly 0.5 m/s² is not above the action value.
    assert_eq!(eight_h(0.5).a8_ms2, 0.5);
    assert_eq!(
        eu.classify_a8(&eight_h(0.5).a8_axes_ms2),
        Class::BelowAction
    );
    assert_eq!(
        eu.classify_a8(&eight_h(0.51).a8_axes_ms2),
        Class::AboveAction
    );
    assert_eq!(
        eu.classify_a8(&eight_h(1.15).a8_axes_ms2),
        Class::AboveAction
    );
    assert_eq!(
        eu.classify_a8(&eight_h(1.16).a8_axes_ms2),
        Class::AboveLimit
    );
    // z 0.9 m/s²: above the action value in the EU, above the German z limit 0.8.
    assert_eq!(
        eu.classify_a8(&eight_h(0.9).a8_axes_ms2),
        Class::AboveAction
    );
    assert_eq!(de.classify_a8(&eight_h(0.9).a8_axes_ms2), Class::AboveLimit);
    // The German z limit does not apply to x: 0.9 on x (k 1.4 → 1.26) is above 1.15 in both.
    let x = combine_activities(&[activity(
        Xyz::new(0.6, 0.0, 0.0),
        Xyz::new(0.0, 0.0, 0.0),
        8.0,
        8.0,
    )]);
    assert_eq!(de.classify_a8(&x.a8_axes_ms2), Class::AboveAction); // 0.84 < 1.15
    // VDV: action 9.1, limit 21, strict.
    let vdv = |v: f64| Xyz::new(0.0, 0.0, v);
    assert_eq!(eu.classify_vdv(&vdv(9.1)), Class::BelowAction);
    assert_eq!(eu.classify_vdv(&vdv(21.0)), Class::AboveAction);
    assert_eq!(eu.classify_vdv(&vdv(21.01)), Class::AboveLimit);
}

#[test]
fn invalid_activities_are_refused_with_the_field_named() {
    let ok = Xyz::new(0.1, 0.1, 0.1);
    let e = Activity::new(Xyz::new(0.1, f64::NAN, 0.1), ok, 3600.0, 60.0).unwrap_err();
    assert!(
        e.to_string().contains("a_w_ms2") && e.to_string().contains("axis y"),
        "{e}"
    );
    assert!(
        Activity::new(ok, ok, 3600.0, 0.0)
            .unwrap_err()
            .to_string()
            .contains("measured_s")
    );
    assert!(
        Activity::new(ok, ok, -1.0, 60.0)
            .unwrap_err()
            .to_string()
            .contains("exposure_s")
    );
}
