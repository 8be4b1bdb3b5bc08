//! ISO 2631-5:2018 against published values (the Annex C worked example, phonometry's one-call example, the
//! Weibull's Table C.2 levels), the closed form written out here from the reference table, and second
//! methods (rate invariance, hand-summed doses, a response computed outside `evaluate`).

use nalgebra::Complex;
use spinedose_core::iso2631_5_2018::{
    self, Constants2018, Constants2018Values, ExposureCondition, Iso2631_5_2018Error,
    LESS_SEVERE_NOTE, LifetimeRisk, MIN_RATE_HZ, Regime, Risk2018, SpinalFilter, YearDose,
    closed_form_response, combine_daily_doses, daily_dose_ms2, daily_stress_mpa, dose_ms2,
    injury_probability, lifetime_risk, lifetime_risk_from_years, r_at_probability,
    static_stress_mpa,
};
use spinedose_core::{Exposure, SampleRate, Sex};
use std::f64::consts::PI;

fn rate(hz: f64) -> SampleRate {
    SampleRate::new(hz).unwrap()
}

fn assert_close(actual: f64, expected: f64, abs: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= abs,
        "{what}: {actual} vs {expected} (±{abs})"
    );
}

/// The reference table, typed in here independently of the crate:
/// H(jω) = (1 + 2·0.35·(jω/34) + (jω/34)²) / Π_k (1 + 2ζ_k (jω/ω_k) + (jω/ω_k)²).
fn reference_h(f_hz: f64) -> Complex<f64> {
    const POLES: [(f64, f64); 6] = [
        (31.0, 0.21),
        (230.0, 0.88),
        (260.0, 0.80),
        (320.0, 0.40),
        (380.0, 0.75),
        (420.0, 0.65),
    ];
    let jw = Complex::new(0.0, 2.0 * PI * f_hz);
    let q = |omega: f64, zeta: f64| 1.0 + 2.0 * zeta * jw / omega + (jw / omega) * (jw / omega);
    POLES
        .iter()
        .fold(q(34.0, 0.35), |h, &(omega, zeta)| h / q(omega, zeta))
}

// --- Annex C worked example -------------------------------------------------------------------------

/// Five 40 m/s² peaks a day, b = 20, n = 20, N = 120; the day is the measurement (t_d = t_m).
fn worked_example(sex: Sex) -> (f64, f64, f64, LifetimeRisk) {
    let c = Constants2018::default();
    let d_z = dose_ms2(&[40.0; 5], &c);
    let day_s = 8.0 * 3600.0;
    let d_zd = daily_dose_ms2(d_z, day_s, day_s);
    let s_d = daily_stress_mpa(d_zd, sex, &c);
    let exposure = Exposure::new(8.0, 120.0, 20.0, 20.0).unwrap();
    let risk = lifetime_risk(s_d, &exposure, sex, &c).unwrap();
    (d_z, d_zd, s_d, risk)
}

#[test]
fn annex_c_worked_example_male() {
    let (d_z, d_zd, s_d, risk) = worked_example(Sex::Male);
    assert_close(d_z, 55.97, 0.005, "D_z");
    assert_eq!(d_zd, d_z, "t_d = t_m leaves D_zd = D_z");
    assert_close(s_d, 1.62, 0.005, "S_d");
    assert_close(risk.r, 1.22, 0.005, "R");
    assert_close(risk.p_injury, 0.37, 0.005, "P");
    assert_eq!(risk.r_by_year.len(), 20);
    let first = &risk.r_by_year[0];
    assert_eq!((first.year, first.age), (1, 20.0));
    assert_close(first.s_u_mpa, 6.75 - 0.052 * 20.0, 1e-12, "S_u,0");
    let last = &risk.r_by_year[19];
    assert_eq!(
        (last.year, last.age, last.r, last.p_injury),
        (20, 39.0, risk.r, risk.p_injury)
    );
    assert!(
        risk.r_by_year
            .windows(2)
            .all(|w| w[1].r > w[0].r && w[1].p_injury > w[0].p_injury),
        "R and P grow every year"
    );
    assert_eq!(
        Risk2018::from_p_injury(risk.p_injury, &Constants2018::default()),
        Risk2018::Moderate
    );
}

#[test]
fn annex_c_worked_example_female() {
    let (d_z, _, s_d, risk) = worked_example(Sex::Female);
    assert_close(d_z, 55.97, 0.005, "D_z");
    assert_close(s_d, 0.025 * d_z, 1e-12, "S_d = 0.025 D_zd");
    assert_close(risk.r, 0.962, 0.0005, "R");
    assert_close(
        static_stress_mpa(Sex::Female, &Constants2018::default()),
        0.025 * 9.81,
        1e-15,
        "S_stat",
    );
}

#[test]
fn r_is_formula_c3_summed_by_hand() {
    // Male, S_d = 0.9 MPa, N = 200, b = 35, n = 12: ages 35..46 (i = 0..n−1).
    let c = Constants2018::default();
    let exposure = Exposure::new(8.0, 200.0, 35.0, 12.0).unwrap();
    let risk = lifetime_risk(0.9, &exposure, Sex::Male, &c).unwrap();
    let sum: f64 = (0..12)
        .map(|i| {
            (0.9 * 200f64.powf(1.0 / 6.0) / (6.75 - 0.052 * (35.0 + f64::from(i)) - 0.029 * 9.81))
                .powi(6)
        })
        .sum();
    assert_close(risk.r, sum.powf(1.0 / 6.0), 1e-12, "R");
    assert_close(
        risk.p_injury,
        1.0 - (-(risk.r / 1.613).powf(2.799)).exp(),
        1e-12,
        "P",
    );
}

#[test]
fn r_from_a_list_of_different_years() {
    let c = Constants2018::default();
    // Three years at ages 30, 31, 33 (a gap at 32) with different stresses and day counts.
    let years = [
        YearDose::new(30.0, 0.8, 200.0),
        YearDose::new(31.0, 1.1, 150.0),
        YearDose::new(33.0, 0.0, 0.0),
        YearDose::new(34.0, 0.5, 220.0),
    ];
    let risk = lifetime_risk_from_years(&years, Sex::Female, &c).unwrap();
    let term = |s_d: f64, n: f64, age: f64| {
        (s_d * n.powf(1.0 / 6.0) / (6.75 - 0.039 * age - 0.025 * 9.81)).powi(6)
    };
    let two = (term(0.8, 200.0, 30.0) + term(1.1, 150.0, 31.0)).powf(1.0 / 6.0);
    let all =
        (term(0.8, 200.0, 30.0) + term(1.1, 150.0, 31.0) + term(0.5, 220.0, 34.0)).powf(1.0 / 6.0);
    assert_close(risk.r_by_year[1].r, two, 1e-12, "R after year 2");
    assert_eq!(
        risk.r_by_year[2].r, risk.r_by_year[1].r,
        "a year without exposure adds nothing"
    );
    assert_close(risk.r, all, 1e-12, "R");
    assert_close(
        risk.p_injury,
        1.0 - (-(all / 0.959).powf(3.709)).exp(),
        1e-12,
        "P",
    );
    // A constant list is what `lifetime_risk` builds.
    let exposure = Exposure::new(8.0, 120.0, 20.0, 20.0).unwrap();
    let list: Vec<YearDose> = (0..20)
        .map(|i| YearDose::new(20.0 + f64::from(i), 1.3, 120.0))
        .collect();
    assert_eq!(
        lifetime_risk_from_years(&list, Sex::Male, &c).unwrap(),
        lifetime_risk(1.3, &exposure, Sex::Male, &c).unwrap()
    );
    assert_eq!(lifetime_risk_from_years(&[], Sex::Male, &c).unwrap().r, 0.0);
}

#[test]
fn refuses_years_where_strength_reaches_the_static_stress() {
    let c = Constants2018::default();
    // Male: 6.75 − 0.052·age ≤ 0.029·9.81 from age (6.75 − 0.28449)/0.052 = 124.34.
    let years = [
        YearDose::new(124.0, 1.0, 100.0),
        YearDose::new(125.0, 1.0, 100.0),
    ];
    let err = lifetime_risk_from_years(&years, Sex::Male, &c).unwrap_err();
    assert_eq!(
        err,
        Iso2631_5_2018Error::StrengthExhausted {
            year: 2,
            age_years: 125.0,
            s_u_mpa: 6.75 - 0.052 * 125.0,
            s_stat_mpa: 0.029 * 9.81,
        }
    );
    assert!(err.to_string().contains("year 2"), "{err}");
    assert!(lifetime_risk_from_years(&years[..1], Sex::Male, &c).is_ok());
    assert!(matches!(
        lifetime_risk_from_years(&[YearDose::new(f64::NAN, 1.0, 100.0)], Sex::Male, &c),
        Err(Iso2631_5_2018Error::InvalidYear {
            year: 1,
            field: "age_years",
            ..
        })
    ));
    let exposure = Exposure::new(8.0, 120.0, 20.0, 20.0).unwrap();
    assert!(matches!(
        lifetime_risk(-0.1, &exposure, Sex::Male, &c),
        Err(Iso2631_5_2018Error::InvalidInput {
            field: "s_d_mpa",
            ..
        })
    ));
}

// --- Weibull ------------------------------------------------------------------------------------------

#[test]
fn weibull_levels_are_table_c2() {
    let c = Constants2018::default();
    for (sex, levels) in [
        (Sex::Male, [0.72, 1.42, 2.17]),
        (Sex::Female, [0.52, 0.87, 1.20]),
    ] {
        for (p, printed) in [0.1, 0.5, 0.9].into_iter().zip(levels) {
            let r = r_at_probability(p, sex, &c).unwrap();
            assert_close(r, printed, 0.005, &format!("{sex} R at {p}"));
            assert_close(injury_probability(r, sex, &c), p, 1e-12, "P(R(p)) = p");
        }
    }
    assert_eq!(r_at_probability(1.0, Sex::Male, &c), None);
    assert_eq!(r_at_probability(0.0, Sex::Male, &c), None);
    assert_eq!(injury_probability(0.0, Sex::Female, &c), 0.0);
    // Classes: P < 10 % low, > 50 % high.
    let r10 = r_at_probability(0.1, Sex::Male, &c).unwrap();
    let r50 = r_at_probability(0.5, Sex::Male, &c).unwrap();
    let class = |r| Risk2018::from_p_injury(injury_probability(r, Sex::Male, &c), &c);
    assert_eq!(class(r10 * 0.99), Risk2018::Low);
    assert_eq!(class(r10 * 1.01), Risk2018::Moderate);
    assert_eq!(class(r50 * 0.99), Risk2018::Moderate);
    assert_eq!(class(r50 * 1.01), Risk2018::High);
}

// --- Clause 5.3 doses ---------------------------------------------------------------------------------

#[test]
fn several_daily_conditions_combine_as_formula_5() {
    let a = ExposureCondition::new(30.0, 3.0 * 3600.0, 600.0).unwrap();
    let b = ExposureCondition::new(12.0, 5.0 * 3600.0, 1200.0).unwrap();
    let expected = (30f64.powi(6) * 18.0 + 12f64.powi(6) * 15.0).powf(1.0 / 6.0);
    assert_close(
        combine_daily_doses(&[a, b]),
        expected,
        1e-12 * expected,
        "D_zd",
    );
    assert_close(
        combine_daily_doses(&[a]),
        daily_dose_ms2(30.0, 3.0 * 3600.0, 600.0),
        1e-12,
        "one condition",
    );
    assert_eq!(combine_daily_doses(&[]), 0.0);
    assert!(matches!(
        ExposureCondition::new(30.0, 3600.0, 0.0),
        Err(Iso2631_5_2018Error::InvalidInput {
            field: "measured_s",
            ..
        })
    ));
    // D_z = 1.07 (Σ A⁶)^(1/6) and D_zd = D_z (t_d/t_m)^(1/6).
    let c = Constants2018::default();
    let d_z = dose_ms2(&[3.0, 5.0, 4.0], &c);
    assert_close(
        d_z,
        1.07 * (729.0f64 + 15625.0 + 4096.0).powf(1.0 / 6.0),
        1e-12,
        "D_z",
    );
    assert_close(daily_dose_ms2(d_z, 64.0, 1.0), 2.0 * d_z, 1e-12, "D_zd");
    assert_eq!(dose_ms2(&[], &c), 0.0);
}

// --- Clause 5.2 transfer function ---------------------------------------------------------------------

#[test]
fn closed_form_is_the_reference_product() {
    let c = Constants2018::default();
    for f_hz in [
        0.0, 0.1, 1.0, 2.0, 4.93, 5.0, 10.0, 20.0, 40.0, 51.0, 80.0, 200.0,
    ] {
        let h = closed_form_response(f_hz, &c);
        let expected = reference_h(f_hz);
        assert!(
            (h - expected).norm() <= 1e-14 * expected.norm().max(1e-3),
            "{f_hz} Hz: {h} vs {expected}"
        );
    }
    assert_eq!(closed_form_response(0.0, &c), Complex::new(1.0, 0.0));
    // phonometry's printed transmissibilities: |H(2 Hz)| = 1.06, |H(5 Hz)| = 1.54.
    assert_close(
        closed_form_response(2.0, &c).norm(),
        1.06,
        0.005,
        "|H(2 Hz)|",
    );
    assert_close(
        closed_form_response(5.0, &c).norm(),
        1.54,
        0.005,
        "|H(5 Hz)|",
    );
}

/// max |H_d − H| of the digital filter against the closed form over [f_lo, f_hi], 0.05 Hz steps.
fn max_response_error(fs_hz: f64, f_lo: f64, f_hi: f64) -> f64 {
    let filter = SpinalFilter::new(rate(fs_hz), &Constants2018::default());
    let steps = ((f_hi - f_lo) / 0.05).round() as usize;
    (0..=steps)
        .map(|i| f_lo + (f_hi - f_lo) * i as f64 / steps as f64)
        .map(|f| (filter.frequency_response(f) - reference_h(f)).norm())
        .fold(0.0, f64::max)
}

#[test]
fn digital_response_is_bounded_against_the_closed_form() {
    // (rate, bound over 0.1–80 Hz, bound over 0.1–50 Hz). At 160 Hz the bound is H's alias at Nyquist,
    // |H(80 Hz)| = 0.0056; it falls as H's 1/f¹⁰ roll-off with the rate, down to the f64 round-off of the
    // second-order coefficients (10⁻¹² at 1 kHz, 4·10⁻⁹ at the 100 kHz rate ceiling).
    for (fs, full, to_50) in [
        (160.0, 5.7e-3, 3.0e-4),
        (200.0, 1.3e-4, 2.0e-5),
        (256.0, 1e-5, 2e-6),
        (320.0, 2e-7, 1e-7),
        (1000.0, 1e-11, 1e-11),
        (1280.0, 1e-11, 1e-11),
        (10_000.0, 1e-10, 1e-10),
        (100_000.0, 1e-8, 1e-8),
    ] {
        let e_full = max_response_error(fs, 0.1, 80.0);
        let e_50 = max_response_error(fs, 0.1, 50.0);
        eprintln!("{fs} Hz: max |H_d − H| {e_full:.3e} over 0.1–80 Hz, {e_50:.3e} to 50 Hz");
        assert!(e_full <= full, "{fs} Hz: {e_full} > {full}");
        assert!(e_50 <= to_50, "{fs} Hz: {e_50} > {to_50}");
    }
}

/// Gain and phase of the running filter measured from its steady-state response to a unit sine: 3 s to
/// settle (the slowest mode decays as e^{−6.5 t}), then 10 s, a whole number of periods for f·10 s integer.
fn measured_response(fs_hz: f64, f_hz: f64) -> Complex<f64> {
    let mut filter = SpinalFilter::new(rate(fs_hz), &Constants2018::default());
    let (settle, n) = ((3.0 * fs_hz) as usize, (10.0 * fs_hz) as usize);
    let mut acc = Complex::new(0.0, 0.0);
    for i in 0..settle + n {
        let t = i as f64 / fs_hz;
        let y = filter.step((2.0 * PI * f_hz * t).sin());
        if i >= settle {
            acc += Complex::from_polar(y, -2.0 * PI * f_hz * t);
        }
    }
    // y = Im(H e^{jωt}), so the mean of y e^{−jωt} over whole periods is H / (2j).
    acc * Complex::new(0.0, 2.0) / n as f64
}

#[test]
fn running_filter_has_the_closed_form_gain_and_phase() {
    for (fs, tol) in [(160.0, 4e-4), (1280.0, 1e-9)] {
        for f_hz in [1.0, 4.9, 12.5, 40.0] {
            let measured = measured_response(fs, f_hz);
            let expected = reference_h(f_hz);
            assert!(
                (measured - expected).norm() <= tol,
                "{fs} Hz, {f_hz} Hz: measured |{:.6}| ∠{:.5} vs |{:.6}| ∠{:.5}",
                measured.norm(),
                measured.arg(),
                expected.norm(),
                expected.arg()
            );
        }
    }
}

#[test]
fn unity_gain_at_zero_hz() {
    for fs in [160.0, 256.0, 1000.0, 1280.0, 5000.0] {
        let mut filter = SpinalFilter::new(rate(fs), &Constants2018::default());
        assert_close(filter.frequency_response(0.0).re, 1.0, 1e-13, "H_d(1)");
        assert_close(filter.frequency_response(0.0).im, 0.0, 1e-13, "Im H_d(1)");
        // A step of 9.81 m/s² (gravity left in) settles to A_z = 9.81: why the caller removes DC first.
        let settled = (0..(5.0 * fs) as usize)
            .map(|_| filter.step(9.81))
            .last()
            .unwrap();
        assert_close(settled, 9.81, 1e-9, "step response");
    }
}

// --- evaluate -----------------------------------------------------------------------------------------

/// phonometry's one-call example: 10 s at 256 Hz, zeros with five 60 m/s² samples at 256 + 512 k (passed
/// as given, not mean-removed), b = 20, n = 20, N = 120, t_d = t_m: D_z 20.94, R 0.46, P 0.03.
#[test]
fn phonometry_one_call_example() {
    let mut z = vec![0.0f32; 2560];
    for i in (256..2560).step_by(512) {
        z[i] = 60.0;
    }
    let exposure = Exposure::new(10.0 / 3600.0, 120.0, 20.0, 20.0).unwrap();
    let c = Constants2018::default();
    let report =
        iso2631_5_2018::evaluate(&z, rate(256.0), &exposure, Sex::Male, false, &c).unwrap();
    assert_close(report.d_z_ms2, 20.94, 0.005, "D_z");
    assert_close(report.d_zd_ms2, report.d_z_ms2, 1e-12, "D_zd");
    assert_close(report.r, 0.46, 0.005, "R");
    assert_close(report.p_injury, 0.03, 0.005, "P");
    assert_eq!(report.regime, Regime::Severe, "60 m/s² > 1 g");
    assert_eq!(report.regime_note, None);
}

/// Random-phase multi-sine 0.5–20 Hz plus raised-cosine shocks (40–120 ms, 5–20 m/s²), a continuous-time
/// signal sampled at `fs_hz`, in m/s².
fn synthetic_seat_z(fs_hz: f64, duration_s: f64) -> Vec<f32> {
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        seed ^= seed >> 12;
        seed ^= seed << 25;
        seed ^= seed >> 27;
        (seed.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    };
    let tones: Vec<(f64, f64, f64)> = (0..24)
        .map(|i| {
            let f = 0.5 + 19.5 * f64::from(i) / 23.0;
            (f, 0.5 / (1.0 + f / 4.0), 2.0 * PI * next())
        })
        .collect();
    let shocks: Vec<(f64, f64, f64)> = (0..15)
        .map(|_| {
            (
                1.0 + (duration_s - 2.0) * next(),
                5.0 + 15.0 * next(),
                0.04 + 0.08 * next(),
            )
        })
        .collect();
    (0..(duration_s * fs_hz) as usize)
        .map(|i| {
            let t = i as f64 / fs_hz;
            let mut a: f64 = tones
                .iter()
                .map(|&(f, amp, ph)| amp * (2.0 * PI * f * t + ph).sin())
                .sum();
            for &(t0, amp, width) in &shocks {
                let x = t - t0;
                if (0.0..width).contains(&x) {
                    a += amp * 0.5 * (1.0 - (2.0 * PI * x / width).cos());
                }
            }
            a as f32
        })
        .collect()
}

#[test]
fn rate_invariance_160_vs_1280_hz() {
    let exposure = Exposure::default();
    let c = Constants2018::default();
    let run = |fs: f64| {
        iso2631_5_2018::evaluate(
            &synthetic_seat_z(fs, 60.0),
            rate(fs),
            &exposure,
            Sex::Male,
            false,
            &c,
        )
        .unwrap()
    };
    let (slow, fast, mid) = (run(160.0), run(1280.0), run(1000.0));
    for (other, what) in [(&slow, "160 Hz"), (&mid, "1000 Hz")] {
        let rel = other.d_z_ms2 / fast.d_z_ms2 - 1.0;
        eprintln!(
            "{what}: D_z {:.4} vs {:.4} at 1280 Hz ({:+.3} %)",
            other.d_z_ms2,
            fast.d_z_ms2,
            rel * 100.0
        );
        assert!(
            rel.abs() < 0.01,
            "{what}: D_z differs by {:.3} %",
            rel * 100.0
        );
        assert!((other.r / fast.r - 1.0).abs() < 0.01, "{what}: R");
    }
    assert!(
        fast.d_z_ms2 > 10.0,
        "the shocks dominate: D_z {}",
        fast.d_z_ms2
    );
}

#[test]
fn evaluate_matches_a_response_computed_outside_it() {
    let fs = 320.0;
    let z = synthetic_seat_z(fs, 30.0);
    let c = Constants2018::default();
    let exposure = Exposure::new(6.0, 220.0, 25.0, 30.0).unwrap();
    let report = iso2631_5_2018::evaluate(&z, rate(fs), &exposure, Sex::Female, false, &c).unwrap();
    // Second method: response into a buffer, peaks of positive runs, formulas by hand.
    let mut filter = SpinalFilter::new(rate(fs), &c);
    let response: Vec<f64> = z.iter().map(|&a| filter.step(f64::from(a))).collect();
    let mut peaks = Vec::new();
    let mut run: Option<f64> = None;
    for &a in &response {
        if a > 0.0 {
            run = Some(run.map_or(a, |p| p.max(a)));
        } else if let Some(p) = run.take() {
            peaks.push(p);
        }
    }
    peaks.extend(run);
    let d_z = 1.07 * peaks.iter().map(|p| p.powi(6)).sum::<f64>().powf(1.0 / 6.0);
    let d_zd = d_z * (6.0 * 3600.0 / 30.0f64).powf(1.0 / 6.0);
    assert_eq!(report.peaks, peaks.len() as u64);
    assert_close(report.d_z_ms2, d_z, 1e-12 * d_z, "D_z");
    assert_close(report.d_zd_ms2, d_zd, 1e-12 * d_zd, "D_zd");
    assert_close(report.s_d_mpa, 0.025 * d_zd, 1e-12, "S_d");
    assert_close(report.s_stat_mpa, 0.025 * 9.81, 1e-15, "S_stat");
    assert_eq!(report.r_by_year.len(), 30);
    assert_eq!(report.conventions.measured_s, 30.0);
    assert_eq!(report.conventions.daily_exposure_s, 6.0 * 3600.0);
}

#[test]
fn gravity_removed_by_the_caller_gives_the_same_result() {
    let fs = 256.0;
    let z = synthetic_seat_z(fs, 20.0);
    let c = Constants2018::default();
    let exposure = Exposure::default();
    let evaluate =
        |z: &[f32]| iso2631_5_2018::evaluate(z, rate(fs), &exposure, Sex::Male, false, &c).unwrap();
    let base = evaluate(&z);
    // A DC-coupled record (gravity on z) conditioned as the pipeline does: mean in f64, subtracted.
    let raw: Vec<f32> = z.iter().map(|&a| a + 9.81).collect();
    let mean = raw.iter().map(|&a| f64::from(a)).sum::<f64>() / raw.len() as f64;
    let z_mean = z.iter().map(|&a| f64::from(a)).sum::<f64>() / z.len() as f64;
    let conditioned: Vec<f32> = raw
        .iter()
        .map(|&a| (f64::from(a) - mean + z_mean) as f32)
        .collect();
    let again = evaluate(&conditioned);
    assert_close(again.d_z_ms2, base.d_z_ms2, 1e-5 * base.d_z_ms2, "D_z");
    assert_close(again.r, base.r, 1e-5 * base.r, "R");
    // Left in, gravity ruins it: A_z sits at +9.81 and the whole record is one positive half cycle.
    let ruined = evaluate(&raw);
    assert!(
        ruined.peaks <= 2 && ruined.d_z_ms2 > base.d_z_ms2,
        "{} peaks",
        ruined.peaks
    );
}

#[test]
fn regime_follows_contact_and_the_1_g_seat_peak() {
    let c = Constants2018::default();
    let exposure = Exposure::default();
    let fs = 200.0;
    let sine = |amp: f64| -> Vec<f32> {
        (0..2000)
            .map(|i| (amp * (2.0 * PI * 3.0 * f64::from(i) / fs).sin()) as f32)
            .collect()
    };
    let regime = |z: &[f32], lost: bool| {
        iso2631_5_2018::evaluate(z, rate(fs), &exposure, Sex::Male, lost, &c).unwrap()
    };
    let gentle = regime(&sine(0.99 * 9.80665), false);
    assert_eq!(gentle.regime, Regime::LessSevere);
    assert_eq!(gentle.regime_note.as_deref(), Some(LESS_SEVERE_NOTE));
    assert!(LESS_SEVERE_NOTE.contains("Annex A") && LESS_SEVERE_NOTE.contains("approximation"));
    assert_eq!(regime(&sine(0.99 * 9.80665), true).regime, Regime::Severe);
    let hard = regime(&sine(1.01 * 9.80665), false);
    assert_eq!(hard.regime, Regime::Severe);
    assert_eq!(hard.regime_note, None);
    assert!(hard.conventions.max_abs_seat_z_ms2 > 9.80665);
    assert_eq!(
        serde_json::to_string(&Regime::LessSevere).unwrap(),
        "\"less_severe\""
    );
    assert_eq!(
        serde_json::to_string(&Regime::Severe).unwrap(),
        "\"severe\""
    );
}

#[test]
fn refuses_low_rates_empty_and_non_finite_signals() {
    let c = Constants2018::default();
    let e = Exposure::default();
    let z = vec![0.5f32; 1000];
    assert_eq!(
        iso2631_5_2018::evaluate(&z, rate(159.0), &e, Sex::Male, false, &c),
        Err(Iso2631_5_2018Error::RateTooLow {
            rate_hz: 159.0,
            min_rate_hz: MIN_RATE_HZ
        })
    );
    assert!(iso2631_5_2018::evaluate(&z, rate(160.0), &e, Sex::Male, false, &c).is_ok());
    assert_eq!(
        iso2631_5_2018::evaluate(&[], rate(160.0), &e, Sex::Male, false, &c),
        Err(Iso2631_5_2018Error::Empty)
    );
    for bad in [f32::NAN, f32::INFINITY] {
        let mut z = z.clone();
        z[999] = bad;
        assert_eq!(
            iso2631_5_2018::evaluate(&z, rate(160.0), &e, Sex::Male, false, &c),
            Err(Iso2631_5_2018Error::NonFinite { index: 999 })
        );
    }
}

#[test]
fn report_has_the_design_fields() {
    let z = synthetic_seat_z(160.0, 10.0);
    let c = Constants2018::default();
    let report = iso2631_5_2018::evaluate(
        &z,
        rate(160.0),
        &Exposure::default(),
        Sex::Female,
        false,
        &c,
    )
    .unwrap();
    let json = serde_json::to_value(&report).unwrap();
    let mut keys: Vec<&str> = json
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    let mut expected = [
        "edition",
        "regime",
        "regime_note",
        "sex",
        "peaks",
        "d_z_ms2",
        "d_zd_ms2",
        "s_d_mpa",
        "s_stat_mpa",
        "r",
        "r_risk",
        "p_injury",
        "r_by_year",
        "conventions",
        "constants_source",
    ];
    expected.sort_unstable();
    assert_eq!(keys, expected);
    assert_eq!(json["edition"], "2018");
    assert_eq!(json["sex"], "female");
    assert_eq!(json["constants_source"], c.source());
    assert!(c.source().contains("standard not consulted"));
    let mut year_keys: Vec<&str> = json["r_by_year"][0]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    year_keys.sort_unstable();
    assert_eq!(year_keys, ["age", "p_injury", "r", "s_u_mpa", "year"]);
    let back: iso2631_5_2018::Iso2631_5_2018Report = serde_json::from_value(json).unwrap();
    assert_eq!(back, report);
}

// --- constants as data --------------------------------------------------------------------------------

#[test]
fn default_constants_are_the_reference_table() {
    let c = Constants2018::default();
    let v = c.values();
    let tf = &v.transfer_function;
    assert_eq!((tf.zero.omega_rad_s, tf.zero.zeta), (34.0, 0.35));
    let poles: Vec<(f64, f64)> = tf.poles.iter().map(|p| (p.omega_rad_s, p.zeta)).collect();
    assert_eq!(
        poles,
        [
            (31.0, 0.21),
            (230.0, 0.88),
            (260.0, 0.80),
            (320.0, 0.40),
            (380.0, 0.75),
            (420.0, 0.65)
        ]
    );
    assert_eq!(
        (v.dose_factor, v.static_gravity_ms2, v.s_u_intercept_mpa),
        (1.07, 9.81, 6.75)
    );
    let m = &v.male;
    assert_eq!(
        (
            m.m_z_mpa_per_ms2,
            m.s_age_mpa_per_year,
            m.weibull_alpha,
            m.weibull_beta
        ),
        (0.029, 0.052, 1.613, 2.799)
    );
    let f = &v.female;
    assert_eq!(
        (
            f.m_z_mpa_per_ms2,
            f.s_age_mpa_per_year,
            f.weibull_alpha,
            f.weibull_beta
        ),
        (0.025, 0.039, 0.959, 3.709)
    );
    assert_eq!(v.severe_seat_peak_ms2, 9.80665);
    assert_eq!(
        c.source(),
        "phonometry docs/multiple-shock-vibration.md; de la Hoz-Torres et al. 2022; standard not consulted"
    );
}

fn modified(edit: impl FnOnce(&mut Constants2018Values)) -> Constants2018 {
    let mut v = Constants2018::default().values().clone();
    edit(&mut v);
    Constants2018::new(v).unwrap()
}

#[test]
fn a_modified_constant_changes_the_result() {
    let base = Constants2018::default();
    let z = synthetic_seat_z(256.0, 20.0);
    let e = Exposure::new(8.0, 120.0, 20.0, 20.0).unwrap();
    let run = |c: &Constants2018| {
        iso2631_5_2018::evaluate(&z, rate(256.0), &e, Sex::Male, false, c).unwrap()
    };
    let r0 = run(&base);

    let c = modified(|v| v.dose_factor = 1.0);
    assert_close(
        run(&c).d_z_ms2,
        r0.d_z_ms2 / 1.07,
        1e-12 * r0.d_z_ms2,
        "dose factor",
    );

    let c = modified(|v| v.male.m_z_mpa_per_ms2 = 0.032);
    assert_close(run(&c).s_d_mpa, r0.s_d_mpa * 0.032 / 0.029, 1e-12, "m_z");

    let c = modified(|v| v.transfer_function.poles[0].zeta = 0.3);
    let damped = run(&c);
    assert!(
        damped.d_z_ms2 < 0.95 * r0.d_z_ms2,
        "{} vs {}",
        damped.d_z_ms2,
        r0.d_z_ms2
    );
    assert!((closed_form_response(4.9, &c) - closed_form_response(4.9, &base)).norm() > 0.1);

    let c = modified(|v| v.male.weibull_alpha = 2.0);
    assert!(run(&c).p_injury < r0.p_injury);

    // The worked example with the formula as printed (i = 1..n): R = 1.233 instead of 1.22.
    let c = modified(|v| v.first_year_age_offset_years = 1.0);
    let risk = lifetime_risk(
        daily_stress_mpa(dose_ms2(&[40.0; 5], &c), Sex::Male, &c),
        &e,
        Sex::Male,
        &c,
    )
    .unwrap();
    assert_close(risk.r, 1.2333, 0.0005, "R with ages b+1..b+n");
    assert_eq!(risk.r_by_year[0].age, 21.0);

    let c = modified(|v| v.source = "ISO 2631-5:2018 as purchased".to_owned());
    assert_eq!(run(&c).constants_source, "ISO 2631-5:2018 as purchased");
}

#[test]
fn a_corrected_json_loads_and_bad_ones_are_refused() {
    let json = serde_json::to_value(Constants2018::default()).unwrap();
    let mut corrected = json.clone();
    corrected["female"]["weibull_alpha"] = serde_json::json!(0.97);
    corrected["source"] = serde_json::json!("ISO 2631-5:2018 Table C.1");
    let c: Constants2018 = serde_json::from_value(corrected).unwrap();
    assert_eq!(c.values().female.weibull_alpha, 0.97);

    for (path, value) in [
        (("male", "m_z_mpa_per_ms2"), serde_json::json!(0.0)),
        (("female", "weibull_beta"), serde_json::json!(-1.0)),
    ] {
        let mut bad = json.clone();
        bad[path.0][path.1] = value;
        let err = serde_json::from_value::<Constants2018>(bad)
            .unwrap_err()
            .to_string();
        assert!(err.contains(&format!("{}.{}", path.0, path.1)), "{err}");
    }
    let mut bad = json.clone();
    bad["transfer_function"]["poles"][1]["zeta"] = serde_json::json!(1.2);
    let err = serde_json::from_value::<Constants2018>(bad)
        .unwrap_err()
        .to_string();
    assert!(err.contains("poles[1].zeta"), "{err}");
    let mut bad = json.clone();
    bad["dose_factr"] = serde_json::json!(1.07);
    assert!(
        serde_json::from_value::<Constants2018>(bad).is_err(),
        "unknown field"
    );
    let mut bad = json.clone();
    bad.as_object_mut().unwrap().remove("static_gravity_ms2");
    assert!(
        serde_json::from_value::<Constants2018>(bad).is_err(),
        "missing field"
    );
}

#[test]
fn exhausted_strength_through_evaluate() {
    // A corrected intercept low enough that S_u,i reaches S_stat within the working life.
    let c = modified(|v| v.s_u_intercept_mpa = 3.0);
    let z = synthetic_seat_z(160.0, 5.0);
    let e = Exposure::new(8.0, 240.0, 40.0, 30.0).unwrap();
    // 3.0 − 0.052·age ≤ 0.28449 from age 52.2: year 14 (age 53).
    let err = iso2631_5_2018::evaluate(&z, rate(160.0), &e, Sex::Male, false, &c).unwrap_err();
    assert!(
        matches!(err, Iso2631_5_2018Error::StrengthExhausted { year: 14, .. }),
        "{err}"
    );
}
