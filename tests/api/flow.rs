//! The service against the real core: the report over HTTP is the one `spinedose analyze` prints.

use crate::helpers::{problem, spawn_app};
use std::path::Path;
use std::process::Command;

fn fixture(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

#[tokio::test]
async fn upload_assess_poll_report_equals_the_cli() {
    let app = spawn_app().await;
    let path = fixture("seatpad_generic_1000Hz_ms2.csv");
    let csv = std::fs::read(&path).unwrap();
    let id = app.upload_ok(csv, "text/csv", "?vehicle_id=loader-1").await;
    let summary: serde_json::Value = app.get_json(&format!("/api/v1/recordings/{id}")).await;
    assert_eq!(summary["sample_rate_hz"], 1000.0);
    assert_eq!(summary["samples"], 2000);
    assert_eq!(summary["format"], "csv");

    let body = serde_json::json!({
        "recording_id": id,
        "exposure": {"daily_exposure_h": 6, "days_per_year": 220, "age_start_years": 25, "exposure_years": 30},
        "subject": {"body_mass_kg": 82}
    });
    let r = app.assess(body).await;
    assert_eq!(r.status(), 202);
    let aid = r.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let done = app.wait_finished(&aid).await;
    assert_eq!(done["status"], "done", "{done}");

    let out = Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .args([
            "analyze",
            path.to_str().unwrap(),
            "--daily-exposure-h",
            "6",
            "--days-per-year",
            "220",
        ])
        .args([
            "--age-start",
            "25",
            "--exposure-years",
            "30",
            "--body-mass-kg",
            "82",
        ])
        // The service keeps the model series (for plots); so does `--series`. (Without it the core's IRF
        // model route currently differs in the 9th digit: it integrates in f64 instead of the f32 series.)
        .arg("--series")
        .arg(app.data_dir.path().join("series.csv"))
        .output()
        .unwrap();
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
        "the API report differs from `spinedose analyze`: {differences:?}"
    );
    assert_eq!(done["report"]["exposure"]["age_years"], 55.0);

    // Plots from the report sections exist for a 1 kHz recording.
    for name in [
        "r_by_year",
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
    let p = problem(
        app.upload("1,2,3\n", "text/csv", "?units=furlongs").await,
        400,
    )
    .await;
    assert_eq!(p["field"], "units");
    app.stop().await;
}

/// Paths where two JSON documents differ, with both values.
fn diff(path: &str, a: &serde_json::Value, b: &serde_json::Value, out: &mut Vec<String>) {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for k in x.keys().chain(y.keys().filter(|k| !x.contains_key(*k))) {
                diff(
                    &format!("{path}.{k}"),
                    &x[k],
                    y.get(k).unwrap_or(&Value::Null),
                    out,
                );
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
