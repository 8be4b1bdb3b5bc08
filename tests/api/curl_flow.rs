//! `tests/curl_flow.sh` (the README's curl walkthrough) against a real server.

use crate::helpers::spawn_app;
use std::path::Path;

#[tokio::test]
async fn the_readme_curl_flow_runs() {
    if std::process::Command::new("curl")
        .arg("--version")
        .output()
        .is_err()
    {
        panic!("curl is needed for this test (apt-get install curl)");
    }
    let app = spawn_app().await;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let work = tempfile::tempdir().unwrap();
    let out = tokio::process::Command::new("bash")
        .arg(root.join("tests/curl_flow.sh"))
        .arg(root.join("tests/fixtures/seatpad_generic_1000Hz_ms2.csv"))
        .env("SPINEDOSE_URL", &app.address)
        .env("SPINEDOSE_KEY", &app.api_key)
        .current_dir(work.path())
        .output()
        .await
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "curl_flow.sh failed: {stderr}");
    let result: serde_json::Value =
        serde_json::from_slice(&out.stdout).expect("the script prints the assessment");
    assert_eq!(result["status"], "done");
    assert!(result["report"]["iso2631_5"]["s_ed_mpa"].is_number());
    let svg = std::fs::read_to_string(work.path().join("r_by_year.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    app.stop().await;
}
