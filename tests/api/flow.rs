//! The service against the real core: the report over HTTP is the one `spinedose analyze` prints.

use crate::helpers::{problem, spawn_app};
use std::path::Path;
use std::process::Command;

fn fixture(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// One non-default value of every option, as the API body and as `spinedose analyze` flags.
struct OptionSet {
    body: serde_json::Value,
    flags: &'static [&'static str],
}

fn option_sets() -> [OptionSet; 2] {
    [
        // Every option away from its default (compression-only contact runs RK4 whatever the integrator).
        OptionSet {
            body: serde_json::json!({
                "exposure": {"daily_exposure_h": 6, "activity": "grader, quarry B", "days_per_year": 220, "age_start_years": 25, "exposure_years": 30},
                "subject": {"age_years": 50, "body_mass_kg": 82, "sex": "female"},
                "options": {"gravity_removal": "none", "integrator": "exact", "seat_contact": "compression-only",
                            "mass_scaling": "masses-only", "limits": "de"}
            }),
            flags: &[
                "--daily-exposure-h",
                "6",
                "--activity",
                "grader, quarry B",
                "--days-per-year",
                "220",
                "--age-start",
                "25",
                "--exposure-years",
                "30",
                "--age",
                "50",
                "--body-mass-kg",
                "82",
                "--sex",
                "female",
                "--gravity-removal",
                "none",
                "--integrator",
                "exact",
                "--seat-contact",
                "compression-only",
                "--mass-scaling",
                "masses-only",
                "--limits",
                "de",
            ],
        },
        // The exact step with linear contact (where the integrator choice takes effect).
        OptionSet {
            body: serde_json::json!({
                "exposure": {"daily_exposure_h": 2.5},
                "subject": {"body_mass_kg": 60},
                "options": {"integrator": "exact", "limits": "de", "mass_scaling": "masses-only"}
            }),
            flags: &[
                "--daily-exposure-h",
                "2.5",
                "--body-mass-kg",
                "60",
                "--integrator",
                "exact",
                "--limits",
                "de",
                "--mass-scaling",
                "masses-only",
            ],
        },
    ]
}

#[tokio::test]
async fn upload_assess_poll_report_equals_the_cli_for_every_option() {
    let app = spawn_app().await;
    let path = fixture("seatpad_generic_1000Hz_ms2.csv");
    let csv = std::fs::read(&path).unwrap();
    let id = app.upload_ok(csv, "text/csv", "?vehicle_id=loader-1").await;
    let summary: serde_json::Value = app.get_json(&format!("/api/v1/recordings/{id}")).await;
    assert_eq!(summary["sample_rate_hz"], 1000.0);
    assert_eq!(summary["samples"], 2000);
    assert_eq!(summary["format"], "csv");

    for (i, set) in option_sets().into_iter().enumerate() {
        let mut body = set.body.clone();
        body["recording_id"] = serde_json::json!(id);
        let r = app.assess(body).await;
        assert_eq!(r.status(), 202);
        let queued: serde_json::Value = r.json().await.unwrap();
        // The stored request echoes every option as sent.
        for (name, value) in set.body["options"].as_object().unwrap() {
            assert_eq!(
                &queued["request"]["options"][name], value,
                "set {i}: {name}"
            );
        }
        let aid = queued["id"].as_str().unwrap().to_owned();
        let done = app.wait_finished(&aid).await;
        assert_eq!(done["status"], "done", "{done}");

        let mut cli = Command::new(env!("CARGO_BIN_EXE_spinedose"));
        cli.arg("analyze").arg(&path).args(set.flags);
        if i == 0 {
            // Streaming the series to a file does not change the report.
            cli.arg("--series")
                .arg(app.data_dir.path().join("series.csv"));
        }
        let out = cli.output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let mut differences = Vec::new();
        diff("", &done["report"], &cli, &mut differences);
        assert!(
            differences.is_empty(),
            "set {i}: the API report differs from `spinedose analyze`: {differences:?}"
        );
    }
    let last = app
        .get_json(&format!(
            "/api/v1/assessments?recording_id={id}&limit=1&include=report"
        ))
        .await;
    let report = &last["items"][0]["report"];
    assert_eq!(report["spine"]["integrator"], "exact");
    assert_eq!(report["spine"]["mass_scaling"], "masses-only");
    assert_eq!(report["iso2631_1"]["profile"], "de");
    assert_eq!(report["iso2631_5_2018"]["edition"], "2018");
    assert_eq!(report["iso2631_5"]["edition"], "2004");
    assert_eq!(report["iso2631_1"]["thresholds"]["a8_limit_ms2"]["z"], 0.8);
    let aid = last["items"][0]["id"].as_str().unwrap().to_owned();

    // Plots from the report sections exist for a 1 kHz recording.
    for name in [
        "r_by_year",
        "r_by_year_2018",
        "irf_curve",
        "l5s1_force",
        "seat_force",
        "seat_acceleration",
    ] {
        let r = app
            .get(&format!("/api/v1/assessments/{aid}/plots/{name}.svg"))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200, "{name}");
        let svg = r.text().await.unwrap();
        assert!(svg.contains("<svg") && svg.contains("polyline"), "{name}");
    }
    let r_plot = app
        .get(&format!("/api/v1/assessments/{aid}/plots/r_by_year.svg"))
        .send()
        .await
        .unwrap();
    assert!(r_plot.text().await.unwrap().contains("R = 1.2"));
    let r_plot = app
        .get(&format!(
            "/api/v1/assessments/{aid}/plots/r_by_year_2018.svg"
        ))
        .send()
        .await
        .unwrap();
    let svg = r_plot.text().await.unwrap();
    assert!(
        svg.contains("P = 50 %") && svg.contains("R = 1.42"),
        "male 50 % at R 1.42"
    );
    app.stop().await;
}

#[tokio::test]
async fn bad_csv_is_422_with_line_and_column() {
    let app = spawn_app().await;
    let csv = "time_s,ax_m_s2,ay_m_s2,az_m_s2\n0.000,0,0,0\n0.001,0,abc,0\n0.002,0,0,0\n";
    let p = problem(app.upload(csv, "text/csv", "").await, 422).await;
    assert_eq!(p["line"], 3, "{p}");
    assert_eq!(p["column"], 3, "{p}");
    assert_eq!(p["type"], "/problems/invalid-recording");
    assert_eq!(p["code"], "non_numeric_cell");
    let p = problem(
        app.upload("1,2,3\n", "text/csv", "?units=furlongs").await,
        400,
    )
    .await;
    assert_eq!(p["field"], "units");
    assert_eq!(p["code"], "invalid_query");
    app.stop().await;
}

/// Paths where two JSON documents differ, with both values.
fn diff(path: &str, a: &serde_json::Value, b: &serde_json::Value, out: &mut Vec<String>) {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for k in x.keys().chain(y.keys().filter(|k| !x.contains_key(*k))) {
                let here = format!("{path}.{k}");
                match (x.get(k), y.get(k)) {
                    (Some(u), Some(v)) => diff(&here, u, v, out),
                    (Some(_), None) => out.push(format!("{here}: missing from the second")),
                    (None, _) => out.push(format!("{here}: missing from the first")),
                }
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                diff(&format!("{path}[{i}]"), u, v, out);
            }
        }
        _ if a != b => out.push(format!("{path}: {a} vs {b}")),
        _ => {}
    }
}
