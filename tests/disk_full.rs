//! A write that fails for lack of space answers 507 `insufficient_storage` and damages nothing stored
//! before. The real binary runs under a file-size limit (`ulimit -f`, with SIGXFSZ ignored so an
//! oversized write fails with EFBIG instead of killing the process): the samples of a recording larger
//! than the limit cannot be written, everything smaller still can.

#[path = "support/serve.rs"]
mod serve;

use serve::{initial_key, poll_finished, spawn_command};
use std::process::{Command, Stdio};

/// The file-size limit of the server, in KiB (bash's `ulimit -f` unit).
const LIMIT_KIB: u64 = 16 * 1024;

fn raw_recording(samples: usize, rate_hz: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(samples * 12);
    for k in 0..samples {
        let t = k as f64 / rate_hz as f64;
        let z = 9.81 + 1.2 * (2.0 * std::f64::consts::PI * 4.0 * t).sin();
        for v in [0.2 * (2.0 * std::f64::consts::PI * 2.0 * t).sin(), 0.0, z] {
            out.extend_from_slice(&(v as f32).to_le_bytes());
        }
    }
    out
}

async fn upload(
    client: &reqwest::Client,
    address: &str,
    key: &str,
    body: Vec<u8>,
) -> reqwest::Response {
    client
        .post(format!("{address}/api/v1/recordings?sample_rate_hz=400"))
        .bearer_auth(key)
        .header("content-type", "application/octet-stream")
        .body(body)
        .send()
        .await
        .expect("upload answered")
}

async fn assess(
    client: &reqwest::Client,
    address: &str,
    key: &str,
    rec: &str,
) -> serde_json::Value {
    let queued: serde_json::Value = client
        .post(format!("{address}/api/v1/assessments"))
        .bearer_auth(key)
        .json(&serde_json::json!({"recording_id": rec}))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    poll_finished(client, address, key, queued["id"].as_str().expect("queued")).await
}

#[tokio::test]
async fn a_write_past_the_space_left_is_507_and_damages_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let mut command = Command::new("bash");
    command
        .args([
            "-c",
            &format!("trap '' XFSZ; ulimit -f {LIMIT_KIB}; exec \"$0\" \"$@\""),
            env!("CARGO_BIN_EXE_spinedose"),
            "serve",
            "--bind",
            "127.0.0.1:0",
            "--workers",
            "1",
            "--data-dir",
        ])
        .arg(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    let (mut server, address) = spawn_command(command);
    let key = initial_key(dir.path());
    let client = reqwest::Client::new();

    // Stored before the disk is "full".
    let small = raw_recording(8_000, 400);
    let r = upload(&client, &address, &key, small.clone()).await;
    assert_eq!(r.status(), 201);
    let kept: serde_json::Value = r.json().await.unwrap();
    let kept_id = kept["id"].as_str().unwrap().to_owned();
    let before = assess(&client, &address, &key, &kept_id).await;
    assert_eq!(before["status"], "done", "{before}");

    // 1.6 M samples of 12 bytes: 19 MB of samples, past the 16 MiB file-size limit.
    let big = raw_recording(1_600_000, 400);
    assert!(big.len() as u64 > LIMIT_KIB * 1024);
    let r = upload(&client, &address, &key, big).await;
    assert_eq!(r.status(), 507);
    assert_eq!(
        r.headers().get("content-type").unwrap(),
        "application/problem+json"
    );
    let p: serde_json::Value = r.json().await.unwrap();
    assert_eq!(p["code"], "insufficient_storage", "{p}");
    assert_eq!(p["status"], 507);

    // Nothing stored before changed; the refused upload left no row; writes that fit still work.
    let list: serde_json::Value = client
        .get(format!("{address}/api/v1/recordings"))
        .bearer_auth(&key)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let items = list["items"].as_array().unwrap();
    assert_eq!(items.len(), 1, "{list}");
    assert_eq!(items[0]["id"], kept_id.as_str());
    let id = before["id"].as_str().unwrap();
    let again: serde_json::Value = client
        .get(format!("{address}/api/v1/assessments/{id}"))
        .bearer_auth(&key)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(again["report"], before["report"]);
    let rerun = assess(&client, &address, &key, &kept_id).await;
    assert_eq!(
        rerun["status"], "done",
        "the stored samples still load: {rerun}"
    );
    assert_eq!(rerun["report"], before["report"]);
    let r = upload(&client, &address, &key, small).await;
    assert_eq!(r.status(), 201, "a write that fits is accepted");
    server.kill().unwrap();
    server.wait().unwrap();
}
