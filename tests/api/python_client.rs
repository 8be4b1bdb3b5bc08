//! A Python client generated from `openapi.yaml` (`scripts/python-client.sh`: openapi-python-client from
//! PyPI) drives the API flow (`tests/python_client_flow.py`) against a real server.

use crate::helpers::spawn_app;
use std::path::{Path, PathBuf};

#[tokio::test]
async fn a_generated_python_client_runs_the_flow() {
    if std::process::Command::new("python3")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("SKIPPED a_generated_python_client_runs_the_flow: python3 is not installed");
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let generated = tokio::process::Command::new("bash")
        .arg(root.join("scripts/python-client.sh"))
        .current_dir(root)
        .output()
        .await
        .unwrap();
    let output = format!(
        "{}{}",
        String::from_utf8_lossy(&generated.stdout),
        String::from_utf8_lossy(&generated.stderr)
    );
    assert!(
        generated.status.success(),
        "python-client.sh failed:\n{output}"
    );
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let target = if target.is_absolute() {
        target
    } else {
        root.join(target)
    };
    // The generator's own output: a warning means a part of the document it skipped or misread.
    let log = std::fs::read_to_string(target.join("py-client.log")).unwrap();
    let lower = log.to_lowercase();
    assert!(
        !lower.contains("warning") && !lower.contains("unable to parse"),
        "the generator warned about openapi.yaml:\n{log}"
    );

    let app = spawn_app().await;
    let out = tokio::process::Command::new(target.join("py-client-venv/bin/python"))
        .arg(root.join("tests/python_client_flow.py"))
        .arg(root.join("tests/fixtures/seatpad_generic_1000Hz_ms2.csv"))
        .env("SPINEDOSE_URL", &app.address)
        .env("SPINEDOSE_KEY", &app.api_key)
        .output()
        .await
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "python_client_flow.py failed: {stderr}"
    );
    let figures: serde_json::Value =
        serde_json::from_slice(&out.stdout).expect("the script prints its figures");
    // The script compared them with plain HTTP itself; again here, so a script comparing nothing fails.
    let id = figures["assessment_id"].as_str().unwrap();
    let view: serde_json::Value = app
        .client
        .get(app.url(&format!("/api/v1/assessments/{id}")))
        .bearer_auth(&app.api_key)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let report = &view["report"];
    for (name, value) in [
        ("a8_ms2", &report["iso2631_1"]["a8_ms2"]),
        ("vdv_ms175", &report["iso2631_1"]["vdv_daily_ms175"]),
        ("s_ed_mpa", &report["iso2631_5"]["s_ed_mpa"]),
    ] {
        let server = value.as_f64().unwrap();
        let client = figures[name].as_f64().unwrap();
        assert!(
            (client - server).abs() <= 1e-12 * server.abs().max(1.0),
            "{name}: client {client}, server {server}"
        );
    }
    app.stop().await;
}
