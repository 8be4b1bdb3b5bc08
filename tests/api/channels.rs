//! Seat, floor and head channels through the API: upload, the seat's isolation, the model against the
//! head, the fit, and what-if scenarios. Every figure is checked against a closed form (tests/support/
//! channels.rs): the suspension's transmissibility and peak, the Wk-weighted r.m.s. of a multisine, the
//! noise added to the head, and the exposure-time laws of A(8), VDV and S_ed.

use super::channels_data::{self, Measurement, suspension_modulus, suspension_peak_hz};
use super::helpers::{location, problem, spawn_app};
use serde_json::{Value, json};
use spinedose_core::head_validation::predicted_head_z_ms2;
use spinedose_core::spine::SpineOptions;
use spinedose_core::{BodyMass, SampleRate};

const F_N: f64 = 2.0;
const ZETA: f64 = 0.3;
const NOISE_MS2: f64 = 0.05;

fn model_head(seat_z: &[f32], rate_hz: f64) -> Vec<f32> {
    predicted_head_z_ms2(
        seat_z,
        SampleRate::new(rate_hz).unwrap(),
        BodyMass::default(),
        &SpineOptions::default(),
    )
    .unwrap()
}

fn measured(shocks: bool) -> Measurement {
    channels_data::measurement(120.0, 200.0, F_N, ZETA, NOISE_MS2, shocks, model_head)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number, got {v}"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

async fn assess_done(app: &super::helpers::TestApp, body: Value) -> Value {
    let r = app.assess(body).await;
    assert_eq!(r.status(), 202);
    let id = location(&r).rsplit('/').next().unwrap().to_owned();
    let done = app.wait_finished(&id).await;
    assert_eq!(done["status"], "done", "{done}");
    done
}

async fn what_if(app: &super::helpers::TestApp, id: &str, scenario: Value) -> reqwest::Response {
    app.post(&format!("/api/v1/assessments/{id}/what-if"))
        .json(&scenario)
        .send()
        .await
        .expect("sent")
}

#[tokio::test]
async fn a_seat_floor_head_recording_gives_isolation_validation_and_what_ifs() {
    let app = spawn_app().await;
    let m = measured(false);
    let rec = app.upload_ok(m.csv(true, true), "text/csv", "").await;
    let summary = app.get_json(&format!("/api/v1/recordings/{rec}")).await;
    assert_eq!(
        summary["channels"],
        json!(["x", "y", "z", "floor_x", "floor_y", "floor_z", "head_z"])
    );

    let done = assess_done(&app, json!({"recording_id": rec})).await;
    let id = done["id"].as_str().unwrap().to_owned();
    let report = &done["report"];

    // SEAT = 100 a_w,seat / a_w,floor (Wk), against the multisine's closed form.
    let iso = &report["seat_isolation"];
    let floor_aw = channels_data::weighted_rms_closed_form(&m.tones_hz, |_| 1.0);
    let seat_aw =
        channels_data::weighted_rms_closed_form(&m.tones_hz, |f| suspension_modulus(f, F_N, ZETA));
    let seat_value = 100.0 * seat_aw / floor_aw;
    assert!(
        rel(f(&iso["seat_value_percent"]), seat_value) < 0.02,
        "SEAT {} vs closed form {seat_value}",
        iso["seat_value_percent"]
    );
    let peak = suspension_peak_hz(F_N, ZETA);
    assert!(
        (f(&iso["resonance_hz"]) - peak).abs() < 0.2,
        "resonance {} vs {peak}",
        iso["resonance_hz"]
    );
    let mut compared = 0;
    for p in iso["transmissibility"].as_array().unwrap() {
        let fr = f(&p["f_hz"]);
        if f(&p["coherence"]) > 0.95 && (0.5..=20.0).contains(&fr) {
            let want = suspension_modulus(fr, F_N, ZETA);
            assert!(
                rel(f(&p["modulus"]), want) < 0.05,
                "|T({fr})| {} vs {want}",
                p["modulus"]
            );
            compared += 1;
        }
    }
    assert!(compared >= 20, "only {compared} coherent points");

    // The model against the head it generated plus noise of known r.m.s.
    let head = &report["validation"]["head_z"];
    assert!(f(&head["correlation"]) > 0.99, "{head}");
    assert!(
        rel(f(&head["rms_error_ms2"]), NOISE_MS2) < 0.1,
        "rms error {} vs noise {NOISE_MS2}",
        head["rms_error_ms2"]
    );
    for name in [
        "seat_transmissibility",
        "head_transmissibility",
        "head_overlay",
    ] {
        let r = app
            .get(&format!("/api/v1/assessments/{id}/plots/{name}.svg"))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200, "{name}");
        assert!(r.text().await.unwrap().contains("<svg"), "{name}");
    }

    // The same suspension again: the measured seat's figures (a second integrator made the seat).
    let r = what_if(
        &app,
        &id,
        json!({"seat": {"suspension": {"natural_frequency_hz": F_N, "damping_ratio": ZETA}}}),
    )
    .await;
    assert_eq!(r.status(), 202);
    let same_id = location(&r).rsplit('/').next().unwrap().to_owned();
    let same = app.wait_finished(&same_id).await;
    assert_eq!(same["status"], "done", "{same}");
    assert_eq!(same["baseline_assessment_id"], json!(id));
    let c = &same["report"]["comparison"];
    for figure in ["a8_ms2", "vdv_ms175", "s_ed_mpa", "l5s1_force_max_n"] {
        assert!(
            f(&c[figure]["change_percent"]).abs() < 1.0,
            "{figure}: {}",
            c[figure]
        );
    }

    // A softer seat: its z a_w is the closed form through the softer suspension.
    let (soft_hz, soft_zeta) = (1.0, 0.4);
    let r = what_if(
        &app,
        &id,
        json!({"seat": {"suspension": {"natural_frequency_hz": soft_hz, "damping_ratio": soft_zeta}}}),
    )
    .await;
    assert_eq!(r.status(), 202);
    let soft = app
        .wait_finished(location(&r).rsplit('/').next().unwrap())
        .await;
    let soft_aw = channels_data::weighted_rms_closed_form(&m.tones_hz, |f| {
        suspension_modulus(f, soft_hz, soft_zeta)
    });
    let got = f(&soft["report"]["iso2631_1"]["axes"]["z"]["a_w_ms2"]);
    assert!(rel(got, soft_aw) < 0.03, "soft seat a_w {got} vs {soft_aw}");
    assert!(f(&soft["report"]["comparison"]["a8_ms2"]["change_percent"]) < 0.0);

    // Refusals name what is wrong.
    let p = problem(
        what_if(&app, &same_id, json!({"daily_exposure_h": 4})).await,
        422,
    )
    .await;
    assert_eq!(p["code"], "invalid_scenario", "{p}");
    let p = problem(
        what_if(&app, &id, json!({"daily_exposure_h": 30})).await,
        422,
    )
    .await;
    assert_eq!(p["field"], "daily_exposure_h", "{p}");
    let p = problem(
        what_if(
            &app,
            &id,
            json!({"seat": {"suspension": {"natural_frequency_hz": 2, "damping_ratio": -1}}}),
        )
        .await,
        422,
    )
    .await;
    assert!(p["detail"].as_str().unwrap().contains("damping"), "{p}");
    let p = problem(what_if(&app, &id, json!({"colour": "red"})).await, 422).await;
    assert_eq!(p["status"], 422);
    app.stop().await;
}

#[tokio::test]
async fn exposure_scenarios_follow_their_laws_and_a_seat_needs_the_floor() {
    let app = spawn_app().await;
    let m = measured(true);
    // Seat and head only: no floor.
    let rec = app.upload_ok(m.csv(true, false), "text/csv", "").await;
    let done = assess_done(
        &app,
        json!({"recording_id": rec, "exposure": {"daily_exposure_h": 8}, "options": {"fit_model": true}}),
    )
    .await;
    let id = done["id"].as_str().unwrap().to_owned();
    assert!(done["report"].get("seat_isolation").is_none());

    // The head was made by the default model: the fit finds scales near 1 and the residual drops.
    let fit = &done["report"]["model_fit"];
    assert!(
        (f(&fit["fit"]["stiffness_scale"]) - 1.0).abs() < 0.05,
        "{fit}"
    );
    assert!(f(&fit["fit"]["residual_after"]) <= f(&fit["fit"]["residual_before"]) + 1e-12);
    assert_eq!(fit["fit"]["converged"], true, "{fit}");
    let warnings = done["report"]["input"]["warnings"].as_array().unwrap();
    assert!(
        !warnings
            .iter()
            .any(|w| w["code"] == "model_fit_not_converged"),
        "{warnings:?}"
    );

    let p = problem(
        what_if(
            &app,
            &id,
            json!({"seat": {"suspension": {"natural_frequency_hz": 1.5, "damping_ratio": 0.3}}}),
        )
        .await,
        422,
    )
    .await;
    assert_eq!(p["code"], "scenario_needs_floor", "{p}");
    assert_eq!(p["field"], "seat.suspension", "{p}");

    // Half the day: A(8) ∝ √t_d, daily VDV ∝ t_d^¼, S_ed ∝ D_kd ∝ t_d^⅙ (ISO 2631-1 eq. (A.1),
    // 2002/44/EC; ISO 2631-5 eq. (2)).
    let r = what_if(&app, &id, json!({"daily_exposure_h": 4})).await;
    assert_eq!(r.status(), 202);
    let half = app
        .wait_finished(location(&r).rsplit('/').next().unwrap())
        .await;
    let c = &half["report"]["comparison"];
    let laws = [
        ("a8_ms2", 0.5f64.powf(0.5)),
        ("vdv_ms175", 0.5f64.powf(0.25)),
        ("s_ed_mpa", 0.5f64.powf(1.0 / 6.0)),
    ];
    for (figure, ratio) in laws {
        let want = 100.0 * (ratio - 1.0);
        let got = f(&c[figure]["change_percent"]);
        assert!((got - want).abs() < 1e-6, "{figure}: {got} % vs {want} %");
    }
    // The model's figures do not depend on the day's length.
    assert!(f(&c["l5s1_force_max_n"]["change_percent"]).abs() < 1e-9);
    app.stop().await;
}
