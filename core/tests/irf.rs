//! The Injury Risk Factor against the numbers Ayari et al. print: Table 4, Eqs. 6–8, the Fig. 10 densities,
//! the §3.4 forces and the conclusion's "12 % to 30 %", copied with their places into
//! `fixtures/ayari-irf.json`. Expected values are the paper's printed numbers, with tolerances from their
//! printed digits; where a test checks a relation instead (ρ linear between the Fig. 10 ages, as irf.md
//! prescribes; one route against another) it says so. Each test names where its numbers come from.

use serde_json::Value;
use spinedose_core::irf::{
    self, IrfParams, ModelRoute, a30_ms2, density_g_cm3, irf_curve, irf_percent, irf_seat_percent,
    sdof_dynamic_stress_mpa, sigma_u_mpa,
};
use spinedose_core::spine::{SpineOptions, simulate, simulate_summary};
use spinedose_core::{BodyMass, Exposure, SampleRate, Subject};

fn paper() -> Value {
    serde_json::from_str(include_str!("fixtures/ayari-irf.json")).expect("fixture is JSON")
}

fn num(v: &Value) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("not a number in the fixture: {v}"))
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array in the fixture")
        .iter()
        .map(num)
        .collect()
}

fn subject(age: f64) -> Subject {
    Subject::new(Some(age), Some(75.0), &Exposure::default()).unwrap()
}

/// The paper's S = 1500 mm² and θ = 15° (the defaults, read from the fixture so a changed default shows).
fn papers_params(p: &Value) -> IrfParams {
    let body = &p["average_body"];
    IrfParams::new(num(&body["disc_area_mm2"]), num(&body["posture_deg"])).unwrap()
}

/// |x − published| within half a unit of the published last digit.
fn rounds_to(x: f64, published: f64, unit: f64) -> bool {
    (x - published).abs() <= 0.5 * unit + 1e-9
}

/// Least-squares line through (x, y) points: (slope, intercept).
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
fn table_4_from_the_papers_stresses() {
    // Table 4: each row's σ_u, σ_dyn and σ_stat (MPa, or N for the whole vertebra) give its printed IRF.
    let p = paper();
    let rows = p["table_4"]["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for row in rows {
        let v = irf_percent(
            num(&row["sigma_stat"]),
            num(&row["sigma_dyn"]),
            num(&row["sigma_u"]),
        );
        let published = num(&row["irf_percent"]);
        assert!(
            rounds_to(v, published, num(&row["printed_to"])),
            "{}: {v} vs {published}",
            row["component"]
        );
    }
}

#[test]
fn eq_6_slope_needs_the_57_percent_mass() {
    // Eq. 5 with the §5 inputs (M = 57 % of 75 kg, ξ = 0.1, S = 1500 mm², θ = 15°) against Eq. 6,
    // σ_tot = 0.14 A + 0.26: the slope is printed to 0.01, so σ_dyn stays within 0.005·A of 0.14·A at every
    // Fig. 7 amplitude. The text's "≈ 40 kg" rounds to 0.13 instead (irf.md), so the tolerance sees the mass.
    let p = paper();
    let body = &p["average_body"];
    let params = papers_params(&p);
    let xi = num(&body["damping_ratio"]);
    let m57 = num(&body["upper_body_fraction"]) * num(&body["body_mass_kg"]);
    let slope = num(&p["eq_6"]["slope"]);
    let half_digit = 0.5 * num(&p["eq_6"]["printed_to"]);
    for a in nums(&p["fig_7_amplitudes_ms2"]["values"]) {
        let dynamic = sdof_dynamic_stress_mpa(a, m57, xi, &params);
        assert!(
            (dynamic - slope * a).abs() <= half_digit * a + 1e-12,
            "A = {a}: σ_dyn {dynamic} vs Eq. 6 {}",
            slope * a
        );
    }
    let s_40 = sdof_dynamic_stress_mpa(1.0, num(&body["applied_mass_text_kg"]), xi, &params);
    println!("Eq. 5 slope at 40 kg: {s_40:.5} MPa per m/s²");
    assert!(rounds_to(s_40, 0.13, 0.01), "40 kg: {s_40}");
    assert!(!rounds_to(s_40, slope, 0.01), "40 kg: {s_40}");
}

#[test]
fn eq_7_is_the_seat_route_at_the_healthy_3_mpa() {
    // Eq. 7, IRF = 5.3 A + 9, is the paper's seat route at σ_u = 3 MPa (healthy cancellous bone, Table 4),
    // which Fig. 10 and §5 give the 45-year density 0.23 g/cm³. A line through the seat route at the Fig. 7
    // amplitudes must round to Eq. 7's printed coefficients (0.1 and 1) and hold every point (Eq. 7 is a line).
    let p = paper();
    let eq7 = &p["eq_7"];
    let pts: Vec<(f64, f64)> = nums(&p["fig_7_amplitudes_ms2"]["values"])
        .into_iter()
        .map(|a| (a, irf_seat_percent(a, 45.0)))
        .collect();
    let (slope, intercept) = fit(&pts);
    println!("seat route at 45 years: IRF = {slope:.4}·A + {intercept:.4}");
    assert!(
        rounds_to(slope, num(&eq7["slope"]), num(&eq7["slope_printed_to"])),
        "slope {slope}"
    );
    assert!(
        rounds_to(
            intercept,
            num(&eq7["intercept"]),
            num(&eq7["intercept_printed_to"])
        ),
        "intercept {intercept}"
    );
    for (a, v) in pts {
        assert!((v - (slope * a + intercept)).abs() < 1e-9, "{a}: {v}");
        // irf.md: A is the peak |seat z acceleration|, so the sign of the peak does not matter.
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
    let p = paper();
    let (eq8_slope, eq8_intercept) = (num(&p["eq_8"]["slope"]), num(&p["eq_8"]["intercept"]));
    let ages = nums(&p["fig_10"]["ages_years"]);
    let pts: Vec<(f64, f64)> = ages.iter().map(|&y| (y, a30_ms2(y))).collect();
    let (slope, intercept) = fit(&pts);
    println!("A_30 = {slope:.4}·age + {intercept:.4}");
    assert!((slope - eq8_slope).abs() <= 0.01, "slope {slope}");
    assert!(
        (intercept - eq8_intercept).abs() <= 0.1,
        "intercept {intercept}"
    );
    // at the ends of the range Eq. 8 and the density law agree to 0.2 m/s²
    for age in [25.0, 65.0] {
        let eq8 = eq8_slope * age + eq8_intercept;
        assert!(
            (a30_ms2(age) - eq8).abs() < 0.2,
            "{age}: {} vs Eq. 8 {eq8}",
            a30_ms2(age)
        );
    }
    // Fig. 11 defines A_30 as the amplitude at which the IRF reaches the 30 % endurance limit (§4): the seat
    // route's IRF and its A_30 must agree at every age.
    let limit = num(&p["endurance_limit_percent"]["value"]);
    for age in ages {
        assert!((irf_seat_percent(a30_ms2(age), age) - limit).abs() < 1e-9);
    }
}

#[test]
fn eq_8_reproduced_through_the_papers_rounded_eq_7() {
    // The paper draws Fig. 10 from its rounded Eq. 7 (IRF = 5.3 A + 9 at σ_u = 3 MPa, i.e. 45 years) scaled
    // by σ_u(45)/σ_u(age), reads A_30 at 25, 45 and 65 years and fits Eq. 8 through them. Doing the same
    // with our σ_u(age) must land on −0.15·age + 11.48 to the issue's tolerances (slope ±0.01,
    // intercept ±0.05); σ_u ∝ ρ or ρ³ would miss the intercept by more than 3 m/s².
    let p = paper();
    let (eq7_slope, eq7_intercept) = (num(&p["eq_7"]["slope"]), num(&p["eq_7"]["intercept"]));
    let limit = num(&p["endurance_limit_percent"]["value"]);
    let pts: Vec<(f64, f64)> = nums(&p["fig_10"]["ages_years"])
        .iter()
        .map(|&age| {
            let scale = sigma_u_mpa(45.0) / sigma_u_mpa(age);
            (age, (limit / scale - eq7_intercept) / eq7_slope)
        })
        .collect();
    let (slope, intercept) = fit(&pts);
    assert!(
        (slope - num(&p["eq_8"]["slope"])).abs() <= 0.01,
        "slope {slope}"
    );
    assert!(
        (intercept - num(&p["eq_8"]["intercept"])).abs() <= 0.05,
        "intercept {intercept}"
    );
}

#[test]
fn twelve_to_thirty_percent_at_2_ms2() {
    // §6: "For the acceleration threshold of 2 m/s², the IRF was found ranging from 12 percent for a young
    // driver to 30 percent for an old driver": the Fig. 10 ages 25 and 65. 12 is read to 1 %, the round 30
    // to 5 %. σ_u ∝ ρ gives 15 % and 25 %, σ_u ∝ ρ³ gives 9 % and 41 %: only ρ² lands on both.
    let p = paper();
    let c = &p["conclusion_2_ms2"];
    let a = num(&c["acceleration_ms2"]);
    let young = irf_seat_percent(a, num(&c["young_age_years"]));
    let old = irf_seat_percent(a, num(&c["old_age_years"]));
    println!("IRF at 2 m/s²: {young:.2} % at 25, {old:.2} % at 65");
    assert!(
        rounds_to(young, num(&c["young_percent"]), 1.0),
        "young {young}"
    );
    assert!(rounds_to(old, num(&c["old_percent"]), 5.0), "old {old}");
}

#[test]
fn density_is_piecewise_linear_through_the_papers_points() {
    let p = paper();
    let ages = nums(&p["fig_10"]["ages_years"]);
    let rho = nums(&p["fig_10"]["density_g_cm3"]);
    // Fig. 10's three (age, ρ) pairs are the law's anchors.
    for (&age, &r) in ages.iter().zip(&rho) {
        assert!(
            (density_g_cm3(age) - r).abs() < 1e-12,
            "{age}: {}",
            density_g_cm3(age)
        );
    }
    // irf.md: between the three ages ρ is interpolated linearly, so the midpoints are the pairs' means.
    for w in 0..2 {
        let (age, r) = ((ages[w] + ages[w + 1]) / 2.0, (rho[w] + rho[w + 1]) / 2.0);
        assert!(
            (density_g_cm3(age) - r).abs() < 1e-12,
            "{age}: {}",
            density_g_cm3(age)
        );
    }
    // §5: over the samples' 20–80 years ρ decreases with age, and no sample is below 0.05 g/cm³.
    let range = &p["density_range"];
    let span = nums(&range["ages_years"]);
    let lowest = num(&range["lowest_g_cm3"]);
    let mut prev = f64::INFINITY;
    for age in (span[0] as u32..=span[1] as u32).map(f64::from) {
        let r = density_g_cm3(age);
        assert!(r < prev && r >= lowest, "{age}: {r}");
        prev = r;
    }
    assert_eq!(density_g_cm3(200.0), lowest);
}

#[test]
fn fig_10_risk_rises_with_age_at_every_amplitude() {
    // Fig. 10 and §5: "the risk of damage increases with age due to the corresponding decrease in osseous
    // density", at every seat amplitude; the curve is the seat route's IRF at the amplitudes asked for.
    let p = paper();
    let amps = nums(&p["fig_7_amplitudes_ms2"]["values"]);
    let curves: Vec<Vec<(f64, f64)>> = nums(&p["fig_10"]["ages_years"])
        .into_iter()
        .map(|age| irf_curve(age, &amps))
        .collect();
    for curve in &curves {
        assert_eq!(curve.iter().map(|c| c.0).collect::<Vec<_>>(), amps);
    }
    for (i, &a) in amps.iter().enumerate() {
        let [y25, y45, y65] = [0, 1, 2].map(|k| curves[k][i].1);
        assert!(y25 < y45 && y45 < y65, "A = {a}: {y25} {y45} {y65}");
        assert_eq!(y45, irf_seat_percent(a, 45.0));
    }
}

#[test]
fn model_route_stress_from_the_papers_forces() {
    // §3.4 and Table 4: the static force of the average body is 400 N and its static stress 0.26 MPa (§5);
    // σ = F cos θ / S with S = 1500 mm², θ = 15° must give 0.26 to its printed digit (without cos θ it
    // would be 0.267). The paper's own 630 N is 0.42 MPa × 1500 mm² with no angle: θ = 0 gives it exactly.
    let p = paper();
    let forces = &p["forces_l3_l4"];
    let fs = SampleRate::new(100.0).unwrap();
    let stress = |force_n: f64, params: &IrfParams| {
        let mut route = ModelRoute::new(45.0, fs, params);
        route.push(force_n);
        route.finish(force_n).unwrap()
    };
    let f_stat = num(&forces["static_force_n"]);
    let s = stress(f_stat, &papers_params(&p));
    println!("400 N → {:.5} MPa", s.static_stress_mpa);
    assert!(
        rounds_to(
            s.static_stress_mpa,
            num(&p["average_body"]["static_stress_mpa"]),
            0.01
        ),
        "{}",
        s.static_stress_mpa
    );
    assert_eq!(s.max_stress_mpa, s.static_stress_mpa);
    let flat = IrfParams::new(num(&p["average_body"]["disc_area_mm2"]), 0.0).unwrap();
    let d = stress(num(&forces["dynamic_force_n"]), &flat);
    assert!((d.max_stress_mpa - num(&forces["endplate_stress_mpa"])).abs() < 1e-12);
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
    let p = paper();
    let r = irf::evaluate(0.0, &sim.series.l5s1_force_n, fs, &s, &papers_params(&p));
    let m = r.model.clone().unwrap();
    println!(
        "static L5/S1 stress {:.4} MPa (paper: 0.26), IRF {:.3} %",
        m.static_stress_mpa, m.max_percent
    );
    // The paper prints the average body's static stress twice: 0.26 MPa (§5, Eq. 6) and 0.27 MPa (Eq. 2 at
    // A = 0). The 4-body model's static L5/S1 force must land between them, each ± half its last digit;
    // no cos θ (0.277) or the pelvis mass on top (0.349) would not.
    let (lo, hi) = (
        num(&p["eq_6"]["intercept_mpa"]) - 0.005,
        num(&p["eq_2"]["intercept_mpa"]) + 0.005,
    );
    assert!(
        (lo..=hi).contains(&m.static_stress_mpa),
        "{}",
        m.static_stress_mpa
    );
    // The model starts in static equilibrium: a silent record never leaves its static stress.
    assert!((m.max_stress_mpa / m.static_stress_mpa - 1.0).abs() < 1e-6);
    // Both routes divide by the same σ_u(age): on silence the model route's IRF is the seat route's at
    // A = 0 (Eq. 2's 0.27 MPa) scaled by the static stress over 0.27, so within the band above over 0.27.
    let ratio = m.max_percent / r.seat.percent;
    let eq2_static = num(&p["eq_2"]["intercept_mpa"]);
    assert!(
        (lo / eq2_static..=hi / eq2_static).contains(&ratio),
        "{ratio}"
    );
    // Static load alone stays below the 30 % endurance limit (§4) even at 65 years.
    assert!(m.max_percent < num(&p["endurance_limit_percent"]["value"]));
    assert_eq!(m.peaks_above_30, 0);
    assert_eq!(m.time_above_30_s, 0.0);
    assert_eq!(r.age_years, 65.0);
    assert_eq!(r.seat.a30_ms2, a30_ms2(65.0));
    // The report's curve: 41 points in 0.25 m/s² steps to 10 m/s² (or to the peak), bounded for any peak.
    assert_eq!(r.seat.curve.len(), 41);
    assert_eq!(r.seat.curve[1].acceleration_ms2, 0.25);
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
}

#[test]
fn peaks_above_30_percent_are_counted_once_per_excursion() {
    // At 45 years σ_u = 3 MPa (Table 4's healthy bone) and the 30 % limit is 0.9 MPa, i.e. 1397.6 N at
    // S = 1500 mm², θ = 15°: the 1390 N and 1400 N samples sit either side of it. The series starts at
    // the paper's static force, 400 N (§3.4).
    let f: Vec<f32> = vec![
        400.0, 900.0, 2000.0, 2100.0, 1500.0, 400.0, // excursion 1 (3 samples above)
        1300.0, 1390.0, 400.0, // close, not above
        1500.0, 1450.0, 1600.0, 1420.0, 900.0, // excursion 2 with ripple (4 samples above)
        400.0, 1400.0, // excursion 3 at the end (1 sample above)
    ];
    let fs = SampleRate::new(100.0).unwrap();
    let p = IrfParams::default();
    let r = irf::evaluate(1.0, &f, fs, &subject(45.0), &p);
    let m = r.model.unwrap();
    assert_eq!(m.peaks_above_30, 3);
    assert!((m.time_above_30_s - 8.0 / 100.0).abs() < 1e-12);
    // The static part is the first sample (the model starts in static equilibrium): 400 N is the paper's
    // static stress, 0.26 MPa (§5), to its printed digit.
    let pp = paper();
    assert_eq!(f[0] as f64, num(&pp["forces_l3_l4"]["static_force_n"]));
    assert!(
        rounds_to(
            m.static_stress_mpa,
            num(&pp["average_body"]["static_stress_mpa"]),
            0.01
        ),
        "{}",
        m.static_stress_mpa
    );
    // The maximum is the 2100 N sample's stress, and its IRF is Eq. 1 (checked against Table 4 above) of
    // that stress over the report's σ_u.
    let mut peak = ModelRoute::new(45.0, fs, &p);
    peak.push(2100.0);
    let peak = peak.finish(2100.0).unwrap();
    assert_eq!(m.max_stress_mpa, peak.max_stress_mpa);
    assert!((m.max_percent - irf_percent(0.0, m.max_stress_mpa, r.sigma_u_mpa)).abs() < 1e-12);
    // no force series: no model route
    assert!(
        irf::evaluate(1.0, &[], fs, &subject(45.0), &p)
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
    assert_eq!((p.disc_area_mm2(), p.posture_deg()), (1200.0, 0.0));
    let d: IrfParams = serde_json::from_str("{}").unwrap();
    assert_eq!(d, IrfParams::default());
    assert_eq!(d, papers_params(&paper()));
    assert!(serde_json::from_str::<IrfParams>(r#"{"disc_area_mm2": -1}"#).is_err());
}
