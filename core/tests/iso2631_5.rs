//! ISO 2631-5:2004 against published values (Project Chrono's unit test, the reference's R figures), closed
//! forms (analog gain, hand-summed doses) and second methods (scaling laws, buffered vs streamed chain).

use spinedose_core::iso2631_5::{
    self, Edition, ExposureCondition, Iso2631_5Error, LumbarRnn, LumbarSdof, MODEL_RATE_HZ, Risk,
    SdofCoefficients, combine_daily_doses, daily_dose_ms2, dose_ms2, lumbar_response_xy,
    lumbar_response_z, peaks_xy, peaks_z, r_factor, s_ed_mpa, sdof,
};
use spinedose_core::{Exposure, Recording, SampleRate, Xyz};
use std::f64::consts::PI;

/// Chrono `utest_CH_ISO2631.cpp` shock: 0 → 2 m/s² over 0–0.05 s, 2 until 0.2 s, ramp to −2 at 0.4 s, −2 until
/// 0.5 s, back to 0 at 0.55 s, 0 until 2 s; 321 samples at t = i/160.
fn chrono_trapezoid() -> Vec<f32> {
    (0..=320)
        .map(|i| {
            let t = f64::from(i) / 160.0;
            let a = if t <= 0.05 {
                40.0 * t
            } else if t <= 0.2 {
                2.0
            } else if t <= 0.4 {
                -20.0 * t + 6.0
            } else if t <= 0.5 {
                -2.0
            } else if t <= 0.55 {
                40.0 * t - 22.0
            } else {
                0.0
            };
            a as f32
        })
        .collect()
}

/// Chrono's three figures: global max, global min, max from t = 0.5 s (sample 80) on.
fn chrono_figures(response: &[f64]) -> (f64, f64, f64) {
    let max = response.iter().copied().fold(f64::MIN, f64::max);
    let min = response.iter().copied().fold(f64::MAX, f64::min);
    let after = response[80..].iter().copied().fold(f64::MIN, f64::max);
    (max, min, after)
}

fn assert_within(actual: f64, expected: f64, rel: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= rel * expected.abs(),
        "{what}: {actual} vs {expected} (±{}%)",
        rel * 100.0
    );
}

#[test]
fn sdof_reproduces_chrono_trapezoid_values() {
    let (max, min, after) = chrono_figures(&lumbar_response_xy(&chrono_trapezoid()));
    eprintln!("SDOF trapezoid: max {max:.4} min {min:.4} max after 0.5 s {after:.4}");
    assert_within(max, 3.025, 0.03, "SDOF global max");
    assert_within(min, -4.048, 0.03, "SDOF global min");
    assert_within(after, 2.065, 0.03, "SDOF max after 0.5 s");
}

#[test]
fn rnn_reproduces_chrono_trapezoid_values() {
    let (max, min, after) = chrono_figures(&lumbar_response_z(&chrono_trapezoid()));
    eprintln!("RNN trapezoid: max {max:.4} min {min:.4} max after 0.5 s {after:.4}");
    assert_within(max, 1.661, 0.03, "RNN global max");
    assert_within(min, -1.512, 0.03, "RNN global min");
    assert_within(after, 0.308, 0.03, "RNN max after 0.5 s");
}

#[test]
fn sdof_coefficients_match_the_published_digits() {
    let c = SdofCoefficients::iso2631_5();
    // Half a unit of the last printed digit.
    for (name, got, printed, half_ulp) in [
        ("b0", c.b0, 0.0192752, 5e-8),
        ("b1", c.b1, 0.00433451, 5e-9),
        ("b2", c.b2, -0.0167763, 5e-8),
        ("a1", c.a1, -1.957115, 5e-7),
        ("a2", c.a2, 0.963949, 5e-7),
    ] {
        assert!(
            (got - printed).abs() <= half_ulp,
            "{name}: {got} vs {printed}"
        );
    }
}

/// Amplitude of the f_hz component of `y` over a window holding whole periods (Fourier projection).
fn amplitude(y: &[f64], f_hz: f64) -> f64 {
    let n = y.len() as f64;
    let (s, c) = y.iter().enumerate().fold((0.0, 0.0), |(s, c), (i, v)| {
        let ph = 2.0 * PI * f_hz * i as f64 / MODEL_RATE_HZ;
        (s + v * ph.sin(), c + v * ph.cos())
    });
    2.0 / n * s.hypot(c)
}

#[test]
fn sdof_steady_state_gain_matches_the_analog_model() {
    // Independent value: |H(j2πf)| of the analog transfer function; measured: a simulated sine's amplitude
    // after 30 s of settling over a 16 s window (whole periods at every test frequency).
    let (settle, window): (u32, usize) = (4800, 2560);
    for f_hz in [0.5, 1.0, 2.125, 5.0, 8.0] {
        let mut model = LumbarSdof::new();
        let y: Vec<f64> = (0..settle + window as u32)
            .map(|i| model.step((2.0 * PI * f_hz * f64::from(i) / MODEL_RATE_HZ).sin()))
            .collect();
        let measured = amplitude(&y[settle as usize..], f_hz);
        let analog = sdof::analog_gain(f_hz);
        assert_within(measured, analog, 0.01, &format!("gain at {f_hz} Hz"));
        assert_within(
            SdofCoefficients::iso2631_5().gain(f_hz),
            measured,
            1e-6,
            "closed-form discrete gain vs simulation",
        );
    }
    // Resonance near f_n: the analog peak gain there is ≈ 2.48, a wrong ζ or f_n would move it.
    assert_within(sdof::analog_gain(2.125), 2.483, 0.001, "analog gain at f_n");
}

#[test]
fn rnn_rests_below_zero_and_a_silent_record_has_no_peaks() {
    let mut rnn = LumbarRnn::new();
    let response: Vec<f64> = (0..160 * 60).map(|_| rnn.step(0.0)).collect();
    let last = response[response.len() - 1];
    eprintln!("RNN zero-input fixed point {last:.6} m/s²");
    assert!((-0.03..=-0.01).contains(&last), "fixed point {last}");
    assert!(
        (last - response[response.len() - 2]).abs() < 1e-12,
        "settled"
    );
    assert!(response.iter().all(|&a| a < 0.0));
    assert!(peaks_z(&response).is_empty());

    let silent = Recording::new(
        SampleRate::new(160.0).unwrap(),
        vec![0.0; 16_000],
        vec![0.0; 16_000],
        vec![0.0; 16_000],
    )
    .unwrap();
    let report = iso2631_5::evaluate(&silent, &Exposure::default()).unwrap();
    assert_eq!(
        (
            report.axes.x.peaks,
            report.axes.y.peaks,
            report.axes.z.peaks
        ),
        (0, 0, 0)
    );
    assert_eq!((report.s_ed_mpa, report.r), (0.0, 0.0));
    assert_eq!(report.s_ed_risk, Risk::Low);
}

#[test]
fn peak_rule_on_hand_made_sequences() {
    let seq = [1.0, 3.0, 2.0, -1.0, -4.0, 0.0, 0.0, 2.0, 0.0, -0.5];
    assert_eq!(peaks_xy(&seq), vec![3.0, 4.0, 2.0, 0.5]);
    assert_eq!(peaks_z(&seq), vec![3.0, 2.0]);
    // Cut first and last runs count.
    assert_eq!(peaks_xy(&[-2.0, -1.0, 1.0, 5.0]), vec![2.0, 5.0]);
    assert_eq!(peaks_z(&[4.0, -1.0, 0.5, 0.7]), vec![4.0, 0.7]);
    // An exact zero splits a run and is never a peak.
    assert_eq!(peaks_xy(&[1.0, 0.0, 1.0]), vec![1.0, 1.0]);
    assert_eq!(peaks_z(&[1.0, 0.0, 1.0]), vec![1.0, 1.0]);
    assert!(peaks_xy(&[0.0; 5]).is_empty());
    // z: negative runs never count.
    assert!(peaks_z(&[-1.0, -2.0, 0.0, -3.0]).is_empty());
    assert_eq!(peaks_xy(&[-1.0, -2.0, 0.0, -3.0]), vec![2.0, 3.0]);
    assert_eq!(peaks_xy(&[-0.25]), vec![0.25]);
    assert!(peaks_xy(&[]).is_empty());
}

#[test]
fn dose_is_the_sixth_power_sum() {
    // 1⁶ + 2⁶ + 3⁶ = 1 + 64 + 729 = 794.
    assert_within(
        dose_ms2(&[1.0, 2.0, 3.0]),
        794f64.powf(1.0 / 6.0),
        1e-14,
        "D_k",
    );
    // Order and sign do not matter.
    assert_within(
        dose_ms2(&[3.0, -1.0, 2.0]),
        794f64.powf(1.0 / 6.0),
        1e-14,
        "D_k",
    );
    assert_eq!(dose_ms2(&[]), 0.0);
    // Huge peaks would overflow a plain Σ A⁶ (1e60⁶ = inf): 2 × 1e360 → 1e60 · 2^(1/6).
    assert_within(
        dose_ms2(&[1e60, 1e60]),
        1e60 * 2f64.powf(1.0 / 6.0),
        1e-14,
        "D_k large",
    );
}

#[test]
fn daily_dose_scales_with_the_sixth_root_of_time() {
    // t_d = 64 t_m → (64)^(1/6) = 2.
    assert_within(daily_dose_ms2(3.5, 64.0 * 450.0, 450.0), 7.0, 1e-14, "D_kd");
    assert_eq!(daily_dose_ms2(3.5, 450.0, 450.0), 3.5);
    // 8 h from 10 min: 48^(1/6) = 1.906368...
    assert_within(
        daily_dose_ms2(1.0, 28_800.0, 600.0),
        1.906_368,
        1e-6,
        "D_kd",
    );
}

#[test]
fn combining_conditions() {
    let one = ExposureCondition::new(5.0, 28_800.0, 600.0).unwrap();
    assert_within(
        combine_daily_doses(&[one]),
        daily_dose_ms2(5.0, 28_800.0, 600.0),
        1e-14,
        "one condition",
    );
    let half = ExposureCondition::new(5.0, 14_400.0, 600.0).unwrap();
    assert_within(
        combine_daily_doses(&[half, half]),
        combine_daily_doses(&[one]),
        1e-14,
        "two half days",
    );
    // Hand value: D = 2 over 100 s for 1600 s (ratio 16), D = 1 over 50 s for 3200 s (ratio 64):
    // 2⁶·16 + 1⁶·64 = 1024 + 64 = 1088.
    let a = ExposureCondition::new(2.0, 1600.0, 100.0).unwrap();
    let b = ExposureCondition::new(1.0, 3200.0, 50.0).unwrap();
    assert_within(
        combine_daily_doses(&[a, b]),
        1088f64.powf(1.0 / 6.0),
        1e-14,
        "two conditions",
    );
    assert_eq!(combine_daily_doses(&[]), 0.0);
    for (d, td, tm) in [
        (-1.0, 1.0, 1.0),
        (1.0, -1.0, 1.0),
        (1.0, 1.0, 0.0),
        (f64::NAN, 1.0, 1.0),
    ] {
        assert!(matches!(
            ExposureCondition::new(d, td, tm),
            Err(Iso2631_5Error::InvalidCondition { .. })
        ));
    }
}

#[test]
fn s_ed_combines_weighted_daily_doses() {
    // m·D = (0.015·10, 0.035·5, 0.032·20) = (0.15, 0.175, 0.64) MPa.
    let sixth = 0.15f64.powi(6) + 0.175f64.powi(6) + 0.64f64.powi(6);
    assert_within(
        s_ed_mpa(Xyz::new(10.0, 5.0, 20.0)),
        sixth.powf(1.0 / 6.0),
        1e-14,
        "S_ed",
    );
    assert_within(s_ed_mpa(Xyz::new(0.0, 0.0, 25.0)), 0.8, 1e-14, "z only");
    assert_within(s_ed_mpa(Xyz::new(0.0, 10.0, 0.0)), 0.35, 1e-14, "y only");
}

#[test]
fn r_matches_the_reference_consistency_values() {
    let e = Exposure::default();
    let low = r_factor(0.5, &e).unwrap();
    let high = r_factor(0.8, &e).unwrap();
    eprintln!("R(0.5) {:.4}  R(0.8) {:.4}", low.r, high.r);
    assert!((low.r - 0.78).abs() <= 0.01, "{}", low.r);
    assert!((high.r - 1.25).abs() <= 0.01, "{}", high.r);
    for rf in [&low, &high] {
        assert_eq!(rf.r_by_year.len(), 45);
        assert!(rf.r_by_year.windows(2).all(|w| w[1].r > w[0].r));
        assert_eq!(rf.r_by_year.last().map(|y| y.r), Some(rf.r));
        assert_eq!(rf.r_by_year[0].year, 1);
        assert_eq!(rf.r_by_year[0].age, 21.0);
    }
    // R is linear in S_ed.
    assert_within(
        r_factor(1.0, &e).unwrap().r,
        2.0 * low.r,
        1e-12,
        "R(2 S_ed)",
    );
}

#[test]
fn r_by_hand_for_two_years() {
    // b = 30, N = 200, n = 2, S_ed = 0.4: S_u1 − c = 6.75 − 0.066·31 − 0.25 = 4.454,
    // S_u2 − c = 6.75 − 0.066·32 − 0.25 = 4.388.
    let e = Exposure::new(8.0, 200.0, 30.0, 2.0).unwrap();
    let rf = r_factor(0.4, &e).unwrap();
    let q = 0.4 * 200f64.powf(1.0 / 6.0);
    let r1 = q / 4.454;
    let r2 = (r1.powi(6) + (q / 4.388).powi(6)).powf(1.0 / 6.0);
    assert_within(rf.r_by_year[0].r, r1, 1e-12, "R year 1");
    assert_within(rf.r, r2, 1e-12, "R year 2");
    assert_within(rf.r_by_year[1].s_u_mpa, 4.638, 1e-12, "S_u year 2");
}

/// A deterministic test signal: a few sines plus two shocks, in m/s².
fn multi_sine(n: usize, scale: f32) -> Vec<f32> {
    (0..n)
        .map(|i| {
            let t = i as f64 / MODEL_RATE_HZ;
            let mut a = 0.8 * (2.0 * PI * 1.3 * t).sin()
                + 0.5 * (2.0 * PI * 3.7 * t + 1.0).sin()
                + 0.3 * (2.0 * PI * 7.9 * t + 2.0).sin();
            for (t0, amp) in [(3.0, 12.0), (7.5, -9.0)] {
                let d = (t - t0) / 0.03;
                a += amp * (-d * d).exp();
            }
            (a as f32) * scale
        })
        .collect()
}

#[test]
fn doubling_a_linear_input_doubles_the_xy_peaks_but_not_z() {
    let base = multi_sine(1600, 1.0);
    let double = multi_sine(1600, 2.0);
    let p1 = peaks_xy(&lumbar_response_xy(&base));
    let p2 = peaks_xy(&lumbar_response_xy(&double));
    assert!(p1.len() > 10);
    assert_eq!(p1.len(), p2.len());
    for (a, b) in p1.iter().zip(&p2) {
        assert!((b - 2.0 * a).abs() <= 1e-12 * b.abs(), "{a} {b}");
    }
    // The z network is nonlinear: twice the input does not give twice the dose.
    let dz1 = dose_ms2(&peaks_z(&lumbar_response_z(&base)));
    let dz2 = dose_ms2(&peaks_z(&lumbar_response_z(&double)));
    assert!((dz2 / dz1 - 2.0).abs() > 0.02, "{dz1} {dz2}");
}

fn record(n: usize) -> Recording {
    let x = multi_sine(n, 1.0);
    let y: Vec<f32> = multi_sine(n, 0.6).into_iter().rev().collect();
    let z = multi_sine(n, 1.5);
    Recording::new(SampleRate::new(160.0).unwrap(), x, y, z).unwrap()
}

#[test]
fn streamed_evaluate_equals_the_buffered_chain() {
    let rec = record(160 * 20);
    let e = Exposure::default();
    let report = iso2631_5::evaluate(&rec, &e).unwrap();
    let t_m = 20.0;
    let t_d = 8.0 * 3600.0;
    let px = peaks_xy(&lumbar_response_xy(&rec.axes().x));
    let py = peaks_xy(&lumbar_response_xy(&rec.axes().y));
    let pz = peaks_z(&lumbar_response_z(&rec.axes().z));
    let daily = Xyz::new(
        daily_dose_ms2(dose_ms2(&px), t_d, t_m),
        daily_dose_ms2(dose_ms2(&py), t_d, t_m),
        daily_dose_ms2(dose_ms2(&pz), t_d, t_m),
    );
    assert_eq!(report.axes.x.peaks, px.len() as u64);
    assert_eq!(report.axes.y.peaks, py.len() as u64);
    assert_eq!(report.axes.z.peaks, pz.len() as u64);
    assert_within(report.axes.z.daily_dose_ms2, daily.z, 1e-12, "D_zd");
    // Bit-identical: evaluate may run on a wider vector unit (AVX2), but performs the same IEEE operations.
    assert_eq!(report.axes.z.dose_ms2, dose_ms2(&pz));
    assert_eq!(report.axes.y.dose_ms2, dose_ms2(&py));
    assert_within(report.axes.x.dose_ms2, dose_ms2(&px), 1e-12, "D_x");
    let s_ed = s_ed_mpa(daily);
    assert_within(report.s_ed_mpa, s_ed, 1e-12, "S_ed");
    assert_within(report.r, r_factor(s_ed, &e).unwrap().r, 1e-12, "R");
    assert_eq!(report.s_ed_risk, Risk::from_s_ed_mpa(s_ed));
    assert_eq!(report.measured_s, t_m);
    assert_eq!(
        report.axes.z.max_peak_ms2,
        pz.iter().copied().fold(0.0, f64::max)
    );
}

#[test]
fn evaluated_in_pieces_equals_evaluated_whole() {
    let rec = record(160 * 20 + 37);
    let e = Exposure::default();
    let whole = iso2631_5::evaluate(&rec, &e).unwrap();
    for piece in [1, 100, 1601, 10_000] {
        let pieces = iso2631_5::evaluate_streamed(&e, |models| {
            let a = rec.axes();
            for start in (0..rec.len()).step_by(piece) {
                let end = (start + piece).min(rec.len());
                models.push(&a.x[start..end], &a.y[start..end], &a.z[start..end]);
            }
            rec.len()
        })
        .unwrap();
        assert_eq!(pieces, whole, "pieces of {piece}: bit for bit");
    }
}

#[test]
fn refuses_rates_other_than_160_hz() {
    let rec = Recording::new(
        SampleRate::new(200.0).unwrap(),
        vec![0.0; 10],
        vec![0.0; 10],
        vec![0.0; 10],
    )
    .unwrap();
    let err = iso2631_5::evaluate(&rec, &Exposure::default()).unwrap_err();
    assert_eq!(err, Iso2631_5Error::WrongRate { rate_hz: 200.0 });
    assert!(err.to_string().contains("160 Hz"), "{err}");
}

#[test]
fn report_serialises_with_the_contract_names() {
    let report = iso2631_5::evaluate(&record(1600), &Exposure::default()).unwrap();
    assert_eq!(report.edition, Edition::Iso2631_5_2004);
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["edition"], "2004");
    for key in ["peaks", "dose_ms2", "daily_dose_ms2"] {
        assert!(json["axes"]["z"][key].is_number(), "{key}");
    }
    for key in ["s_ed_mpa", "r"] {
        assert!(json[key].is_number(), "{key}");
    }
    assert!(matches!(
        json["s_ed_risk"].as_str(),
        Some("low" | "moderate" | "high")
    ));
    assert_eq!(json["r_by_year"][44]["age"], 65.0);
    assert!(json["r_by_year"][0]["s_u_mpa"].is_number());
    assert_eq!(json["conventions"]["sampling_rate_hz"], 160.0);
    assert!(json["conventions"]["peak_rule"].is_string());
    let back: iso2631_5::Iso2631_5Report = serde_json::from_value(json).unwrap();
    assert_eq!(back, report);
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    /// Second method for the peak rule: split into runs of equal sign with `chunk_by`, drop the zero runs
    /// (and, for z, the negative ones), take each run's largest magnitude.
    fn peaks_by_chunks(v: &[f64], positive_only: bool) -> Vec<f64> {
        v.chunk_by(|a, b| a.signum() == b.signum() && *a != 0.0 && *b != 0.0)
            .filter(|run| run[0] != 0.0 && (!positive_only || run[0] > 0.0))
            .map(|run| run.iter().fold(0.0, |m: f64, a| m.max(a.abs())))
            .collect()
    }

    fn samples() -> impl Strategy<Value = Vec<f64>> {
        // Small integers make exact zeros and repeated values common.
        prop::collection::vec((-3i8..=3).prop_map(|i| f64::from(i) * 0.5), 0..200)
    }

    proptest! {
        #[test]
        fn peak_rule_equals_run_splitting(v in samples()) {
            prop_assert_eq!(peaks_xy(&v), peaks_by_chunks(&v, false));
            prop_assert_eq!(peaks_z(&v), peaks_by_chunks(&v, true));
        }

        #[test]
        fn scaled_dose_equals_the_plain_sum(v in prop::collection::vec(0.0f64..50.0, 0..100)) {
            let plain = v.iter().map(|a| a.powi(6)).sum::<f64>().powf(1.0 / 6.0);
            let d = dose_ms2(&v);
            prop_assert!((d - plain).abs() <= 1e-12 * plain.max(1e-300), "{} vs {}", d, plain);
        }
    }
}
