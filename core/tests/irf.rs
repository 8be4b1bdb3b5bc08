//! The Injury Risk Factor against Ayari et al.'s published numbers (Table 4, Eqs. 6–8, the text's
//! "12 % to 30 %") and the model route against hand computations.

use spinedose_core::irf::{
    self, IrfParams, ModelRoute, a30_ms2, density_g_cm3, irf_curve, irf_percent, irf_seat_percent,
    sdof_dynamic_stress_mpa, sigma_u_mpa,
};
use spinedose_core::spine::{SpineOptions, simulate, simulate_summary};
use spinedose_core::{BodyMass, Exposure, G_MS2, SampleRate, Subject};

fn subject(age: f64) -> Subject {
    Subject::new(Some(age), Some(75.0), &Exposure::default()).unwrap()
}

/// |x − published| within half a unit of the published last digit.
fn rounds_to(x: f64, published: f64, unit: f64) -> bool {
    (x - published).abs() <= 0.5 * unit + 1e-9
}

#[test]
fn table_4_from_the_papers_stresses() {
    // (σ_u, σ_dyn, σ_stat, IRF %) at A = 3.15 m/s²
    for (name, su, dy, st, published, unit) in [
        ("cortical shell", 160.0, 6.0, 3.36, 5.8, 0.1),
        ("cancellous bone", 3.0, 0.48, 0.26, 25.0, 1.0),
        ("end-plate", 3.3, 0.42, 0.38, 24.0, 1.0),
        ("whole vertebra (N)", 5400.0, 630.0, 400.0, 19.0, 1.0),
    ] {
        let v = irf_percent(st, dy, su);
        assert!(rounds_to(v, published, unit), "{name}: {v} vs {published}");
    }
}

#[test]
fn eq_6_slope_needs_the_57_percent_mass() {
    let p = IrfParams::default();
    let slope = |m: f64| sdof_dynamic_stress_mpa(1.0, m, 0.1, &p);
    let s_4275 = slope(0.57 * 75.0);
    let s_40 = slope(40.0);
    println!("Eq. 5 slope: {s_4275:.5} MPa per m/s² at 42.75 kg, {s_40:.5} at 40 kg");
    assert!(rounds_to(s_4275, 0.14, 0.01));
    assert!(rounds_to(s_40, 0.13, 0.01));
    assert!(!rounds_to(s_40, 0.14, 0.01));
    // linear in A through the origin
    assert!((sdof_dynamic_stress_mpa(3.0, 42.75, 0.1, &p) - 3.0 * s_4275).abs() < 1e-12);
}

#[test]
fn eq_7_is_eq_2_over_3_mpa_at_45_years() {
    assert_eq!(sigma_u_mpa(45.0), 3.0);
    for a in [0.0, 1.0, 2.0, 3.15, 4.5, 10.0] {
        let v = irf_seat_percent(a, 45.0);
        let exact = 100.0 * (0.16 * a + 0.27) / 3.0;
        assert!((v - exact).abs() < 1e-12, "{a}: {v} vs {exact}");
        // the published rounding 5.3 A + 9
        assert!((v - (5.3 * a + 9.0)).abs() <= 0.05 * a + 1e-9);
        // sign of the peak does not matter
        assert_eq!(irf_seat_percent(-a, 45.0), v);
    }
}

#[test]
fn eq_8_from_the_density_law() {
    // Fig. 11 / Eq. 8 is a straight line through A_30 read off the three Fig. 10 curves (25, 45, 65 years).
    // With ρ through the paper's three points, σ_u ∝ ρ² and Eq. 2 this fit gives −0.153·age + 11.42:
    // the slope to the paper's precision, the intercept 0.06 below 11.48 (a fit over every year gives 11.15,
    // because A_30(age) is convex). σ_u ∝ ρ or ρ³, or Eq. 3 / Eq. 6 in place of Eq. 2, give intercepts
    // of 7.4, 16.3, 14.4 and 13.1: the ±0.1 band still tells the right law from every other. The paper's
    // own route (its rounded Eq. 7) lands within ±0.05: `eq_8_reproduced_through_the_papers_rounded_eq_7`.
    let ages = [25.0, 45.0, 65.0];
    let pts: Vec<(f64, f64)> = ages.iter().map(|&y| (y, a30_ms2(y))).collect();
    let (slope, intercept) = fit(&pts);
    println!("A_30 = {slope:.4}·age + {intercept:.4}");
    assert!((slope + 0.15).abs() <= 0.01, "slope {slope}");
    assert!((intercept - 11.48).abs() <= 0.1, "intercept {intercept}");
    // at the ends of the range Eq. 8 and the density law agree to 0.2 m/s²
    for age in [25.0, 65.0] {
        let eq8 = -0.15 * age + 11.48;
        assert!(
            (a30_ms2(age) - eq8).abs() < 0.2,
            "{age}: {} vs Eq. 8 {eq8}",
            a30_ms2(age)
        );
    }
    // A_30 gives IRF 30 % by construction of Eq. 2
    for age in ages {
        assert!((irf_seat_percent(a30_ms2(age), age) - 30.0).abs() < 1e-9);
    }
}

/// Least-squares line through (age, A_30) points: (slope, intercept).
fn fit(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

#[test]
fn eq_8_reproduced_through_the_papers_rounded_eq_7() {
    // The paper draws Fig. 10 from its rounded Eq. 7 (IRF = 5.3 A + 9 at σ_u = 3 MPa, i.e. 45 years) scaled
    // by σ_u(45)/σ_u(age), reads A_30 at 25, 45 and 65 years and fits Eq. 8 through them. Doing the same
    // with our σ_u(age) must land on −0.15·age + 11.48 to the issue's tolerances (slope ±0.01,
    // intercept ±0.05); σ_u ∝ ρ or ρ³ would miss the intercept by more than 3 m/s².
    let pts: Vec<(f64, f64)> = [25.0, 45.0, 65.0]
        .iter()
        .map(|&age| {
            let scale = sigma_u_mpa(45.0) / sigma_u_mpa(age);
            (age, (30.0 / scale - 9.0) / 5.3)
        })
        .collect();
    let (slope, intercept) = fit(&pts);
    assert!((slope + 0.15).abs() <= 0.01, "slope {slope}");
    assert!((intercept - 11.48).abs() <= 0.05, "intercept {intercept}");
}

#[test]
fn twelve_to_thirty_percent_at_2_ms2() {
    // "For the acceleration threshold of 2 m/s², the IRF was found ranging from 12 percent for a young
    // driver to 30 percent for an old driver": the Fig. 10 ages 25 and 65. σ_u ∝ ρ gives 15 % and 25 %,
    // σ_u ∝ ρ³ gives 9 % and 41 %: only ρ² lands on both.
    let young = irf_seat_percent(2.0, 25.0);
    let old = irf_seat_percent(2.0, 65.0);
    println!("IRF at 2 m/s²: {young:.2} % at 25, {old:.2} % at 65");
    assert!(rounds_to(young, 12.0, 1.0), "young {young}");
    assert!(rounds_to(old, 30.0, 5.0), "old {old}");
}

#[test]
fn density_is_piecewise_linear_through_the_papers_points() {
    for (age, rho) in [
        (25.0, 0.30),
        (45.0, 0.23),
        (65.0, 0.18),
        (35.0, 0.265),
        (55.0, 0.205),
        (15.0, 0.335),
        (75.0, 0.155),
    ] {
        assert!(
            (density_g_cm3(age) - rho).abs() < 1e-12,
            "{age}: {}",
            density_g_cm3(age)
        );
    }
    assert_eq!(density_g_cm3(200.0), irf::MIN_DENSITY_G_CM3);
    assert!((sigma_u_mpa(25.0) - 3.0 * (0.30f64 / 0.23).powi(2)).abs() < 1e-12);
    let curve = irf_curve(65.0, &[0.0, 2.0]);
    assert_eq!(curve.len(), 2);
    assert!((curve[0].1 - 100.0 * 0.27 / sigma_u_mpa(65.0)).abs() < 1e-12);
}

#[test]
fn model_route_on_a_silent_record_is_the_static_stress() {
    let fs = SampleRate::new(1000.0).unwrap();
    let sim = simulate(
        &[0.0; 200],
        fs,
        BodyMass::default(),
        &SpineOptions::default(),
    )
    .unwrap();
    let s = subject(65.0);
    let r = irf::evaluate(0.0, &sim.series.l5s1_force_n, fs, &s, &IrfParams::default());
    // by hand: F = g (8.62 + 28.49 + 5.31) kg, σ = F cos 15° / 1500 mm², σ_u(65) = 3 (0.18/0.23)² MPa
    let force = G_MS2 * (8.62 + 28.49 + 5.31);
    let stress = force * (15.0f64).to_radians().cos() / 1500.0;
    let su = 3.0 * (0.18f64 / 0.23).powi(2);
    let m = r.model.clone().unwrap();
    println!(
        "static L5/S1 stress {stress:.4} MPa (paper: 0.26), IRF {:.3} %",
        m.max_percent
    );
    assert!((m.max_stress_mpa / stress - 1.0).abs() < 1e-6);
    assert!((m.max_percent / (100.0 * stress / su) - 1.0).abs() < 1e-6);
    assert!((m.static_stress_mpa / stress - 1.0).abs() < 1e-6);
    assert_eq!(m.peaks_above_30, 0);
    assert_eq!(m.time_above_30_s, 0.0);
    assert!((r.sigma_u_mpa - su).abs() < 1e-12);
    assert_eq!(r.age_years, 65.0);
    // the seat route at A = 0 is Eq. 2's intercept
    assert!((r.seat.percent - 100.0 * 0.27 / su).abs() < 1e-9);
    assert_eq!(r.seat.curve.len(), 41);
    assert_eq!(r.seat.curve[1].acceleration_ms2, 0.25);
    // a huge peak keeps the curve bounded
    let big = irf::evaluate(1e30, &[], fs, &s, &IrfParams::default());
    assert_eq!(big.seat.curve.len(), 41);
    assert_eq!(big.seat.curve[40].acceleration_ms2, 1e30);
    assert!(!r.assumptions.is_empty());
    // the JSON contract
    let json = serde_json::to_value(&r).unwrap();
    for key in ["sigma_u_mpa", "density_g_cm3", "age_years", "seat", "model"] {
        assert!(json.get(key).is_some(), "{key}");
    }
    assert!(json["model"]["peaks_above_30"].is_u64());
    assert!(json["seat"]["a30_ms2"].is_f64());
    // the static stress is the paper's σ_stat = 0.26 MPa to its precision
    assert!((stress - 0.26).abs() < 0.01);
}

#[test]
fn peaks_above_30_percent_are_counted_once_per_excursion() {
    // age 45: σ_u = 3 MPa, the 30 % limit 0.9 MPa ⇔ F = 0.9·1500/cos 15° = 1397.6 N
    let limit_n = 0.9 * 1500.0 / (15.0f64).to_radians().cos();
    assert!((limit_n - 1397.6).abs() < 0.1);
    let f: Vec<f32> = vec![
        400.0, 900.0, 2000.0, 2100.0, 1500.0, 400.0, // excursion 1 (3 samples above)
        1300.0, 1390.0, 400.0, // close, not above
        1500.0, 1450.0, 1600.0, 1420.0, 900.0, // excursion 2 with ripple (4 samples above)
        400.0, 1400.0, // excursion 3 at the end (1 sample above)
    ];
    let fs = SampleRate::new(100.0).unwrap();
    let r = irf::evaluate(1.0, &f, fs, &subject(45.0), &IrfParams::default());
    let m = r.model.unwrap();
    assert_eq!(m.peaks_above_30, 3);
    assert!((m.time_above_30_s - 8.0 / 100.0).abs() < 1e-12);
    let max = 2100.0 * (15.0f64).to_radians().cos() / 1500.0;
    assert!((m.max_stress_mpa - max).abs() < 1e-12);
    assert!((m.max_percent - 100.0 * max / 3.0).abs() < 1e-10);
    // no force series: no model route
    assert!(
        irf::evaluate(1.0, &[], fs, &subject(45.0), &IrfParams::default())
            .model
            .is_none()
    );
}

#[test]
fn streaming_route_equals_the_series_route() {
    let fs = SampleRate::new(1000.0).unwrap();
    let input: Vec<f32> = (0..3000)
        .map(|i| {
            let t = i as f64 / 1000.0 - 1.0;
            if (0.0..0.1).contains(&t) {
                (25.0 * (std::f64::consts::PI * t / 0.1).sin()) as f32
            } else {
                0.0
            }
        })
        .collect();
    let s = subject(60.0);
    let p = IrfParams::default();
    let o = SpineOptions::default();
    let sim = simulate(&input, fs, BodyMass::default(), &o).unwrap();
    let from_series = irf::evaluate(25.0, &sim.series.l5s1_force_n, fs, &s, &p);
    let mut route = ModelRoute::new(s.age_years(), fs, &p);
    let summary = simulate_summary(&input, fs, BodyMass::default(), &o, |f| route.push(f)).unwrap();
    let streamed = route.finish(summary.l5s1_force_n.static_n).unwrap();
    let m = from_series.model.unwrap();
    assert_eq!(streamed.peaks_above_30, m.peaks_above_30);
    assert!(
        m.peaks_above_30 >= 1,
        "a 25 m/s² shock at 60 years passes 30 %"
    );
    assert!((streamed.max_stress_mpa / m.max_stress_mpa - 1.0).abs() < 1e-6);
    assert_eq!(streamed.time_above_30_s, m.time_above_30_s);
}

#[test]
fn parameters_are_validated() {
    assert!(IrfParams::new(0.0, 15.0).is_err());
    assert!(IrfParams::new(1500.0, f64::NAN).is_err());
    assert!(IrfParams::new(1500.0, 90.0).is_err());
    let p = IrfParams::new(1200.0, 0.0).unwrap();
    assert_eq!(p.stress_per_force_mpa_n(), 1.0 / 1200.0);
    let d: IrfParams = serde_json::from_str("{}").unwrap();
    assert_eq!(d, IrfParams::default());
    assert!(serde_json::from_str::<IrfParams>(r#"{"disc_area_mm2": -1}"#).is_err());
}
