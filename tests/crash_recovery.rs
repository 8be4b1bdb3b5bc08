//! A server killed with SIGKILL while a job runs: after a restart the node requeues at once the job its
//! previous life held (it does not wait for the lease) and the job finishes with exactly one result; and
//! a small soak (uploads and jobs under random SIGKILLs: nothing lost, nothing doubled, every report equal
//! to a clean run's; `scripts/soak.sh` runs the big one). Real binary, real SQLite file, real HTTP.

#[path = "support/serve.rs"]
mod serve;
#[path = "support/soak.rs"]
mod soak;

use serve::spawn_serve;
use std::path::Path;
use std::process::{Child, Command};
use std::time::Duration;

/// Starts `spinedose serve` on port 0 with one worker and 20 s leases (so a job finishing soon after a
/// restart was requeued by the restarted node, not claimed after its lease); returns the child and its
/// address.
fn start(data_dir: &Path, extra: &[&str]) -> (Child, String) {
    let mut args = vec!["--workers", "1", "--lease-s", "20", "--data-dir"];
    let dir = data_dir.to_str().expect("a UTF-8 temp path");
    args.push(dir);
    args.extend_from_slice(extra);
    spawn_serve(&args, &[])
}

fn raw_recording(seconds: usize, rate_hz: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(seconds * rate_hz * 12);
    for k in 0..seconds * rate_hz {
        let t = k as f64 / rate_hz as f64;
        let z = 9.81 + 1.5 * (2.0 * std::f64::consts::PI * 4.0 * t).sin();
        for v in [0.3 * (2.0 * std::f64::consts::PI * 2.0 * t).sin(), 0.0, z] {
            out.extend_from_slice(&(v as f32).to_le_bytes());
        }
    }
    out
}

async fn status(client: &reqwest::Client, address: &str, key: &str, id: &str) -> serde_json::Value {
    client
        .get(format!("{address}/api/v1/assessments/{id}"))
        .bearer_auth(key)
        .send()
        .await
        .expect("poll")
        .json()
        .await
        .expect("json")
}

#[tokio::test]
async fn sigkill_during_a_job_then_restart_finishes_it_once() {
    let dir = tempfile::tempdir().unwrap();
    // The first process holds each job 30 s before computing: it is surely running when killed.
    let (mut first, address) = start(dir.path(), &["--debug-job-delay-ms", "30000"]);
    let key = std::fs::read_to_string(dir.path().join("initial-api-key"))
        .unwrap()
        .trim()
        .to_owned();
    let client = reqwest::Client::new();
    let upload: serde_json::Value = client
        .post(format!("{address}/api/v1/recordings?sample_rate_hz=1000"))
        .bearer_auth(&key)
        .header("content-type", "application/octet-stream")
        .body(raw_recording(300, 1000))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let recording_id = upload["id"].as_str().expect("uploaded").to_owned();
    let queued: serde_json::Value = client
        .post(format!("{address}/api/v1/assessments"))
        .bearer_auth(&key)
        .json(&serde_json::json!({"recording_id": recording_id}))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let id = queued["id"].as_str().unwrap().to_owned();
    let mut running = false;
    for _ in 0..200 {
        if status(&client, &address, &key, &id).await["status"] == "running" {
            running = true;
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    assert!(running, "the job was claimed");
    first.kill().expect("SIGKILL"); // std's Child::kill sends SIGKILL on Unix
    first.wait().unwrap();

    let restarted = std::time::Instant::now();
    let (mut second, address) = start(dir.path(), &[]);
    let mut last = serde_json::Value::Null;
    for _ in 0..1200 {
        last = status(&client, &address, &key, &id).await;
        if last["status"] == "done" || last["status"] == "failed" {
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    assert_eq!(last["status"], "done", "{last}");
    let recovery_s = restarted.elapsed().as_secs_f64();
    eprintln!("restart → the interrupted job done: {recovery_s:.2} s (lease 20 s)");
    // The lease the first life took runs 20 s from its last heartbeat: finishing well within it means the
    // restarted node requeued the job itself.
    assert!(
        recovery_s < 10.0,
        "recovered after {recovery_s:.1} s: the lease was waited out"
    );
    assert_eq!(last["attempts"], 2, "claimed once by each process");
    assert!(last["report"]["iso2631_5"]["s_ed_mpa"].as_f64().unwrap() > 0.0);
    // SIGTERM: a graceful shutdown, exit status 0.
    let term = Command::new("kill")
        .args(["-TERM", &second.id().to_string()])
        .status()
        .unwrap();
    assert!(term.success());
    assert!(
        second.wait().unwrap().success(),
        "graceful shutdown exits 0"
    );

    let store = spinedose::config::StoreArgs::for_data_dir(dir.path().into())
        .open()
        .await
        .unwrap();
    assert_eq!(
        store.result_count(&id.parse().unwrap()).await.unwrap(),
        1,
        "exactly one result row"
    );
    store.close().await;
}

/// Two lives of one data directory keep one identity; a second live process on it gets its own (so it
/// cannot requeue the first one's running jobs).
#[test]
fn a_node_keeps_its_identity_across_restarts() {
    let dir = tempfile::tempdir().unwrap();
    let (mut first, _) = start(dir.path(), &[]);
    let id = std::fs::read_to_string(dir.path().join("node-id")).unwrap();
    first.kill().unwrap();
    first.wait().unwrap();
    let (mut second, _) = start(dir.path(), &[]);
    assert_eq!(
        std::fs::read_to_string(dir.path().join("node-id")).unwrap(),
        id
    );
    second.kill().unwrap();
    second.wait().unwrap();
}

/// A small soak: 60 uploads and jobs from 4 clients, the server SIGKILLed every 0.3–0.9 s.
#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn soak_under_random_sigkills_loses_and_doubles_nothing() {
    let env = |name: &str, default: u64| {
        std::env::var(name)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    };
    let plan = soak::SoakPlan {
        jobs: env("SPINEDOSE_SOAK_JOBS", 60) as usize,
        distinct: 8,
        kill_every_ms: (
            env("SPINEDOSE_SOAK_KILL_MIN_MS", 300),
            env("SPINEDOSE_SOAK_KILL_MAX_MS", 900),
        ),
        clients: env("SPINEDOSE_SOAK_CLIENTS", 4) as usize,
        seed: env("SPINEDOSE_SOAK_SEED", 18),
        serve_args: [
            "--workers",
            "2",
            "--lease-s",
            &env("SPINEDOSE_SOAK_LEASE_S", 10).to_string(),
            "--max-attempts",
            "1000",
            // Each job holds its lease this long before computing, so kills land while jobs run.
            "--debug-job-delay-ms",
            &env("SPINEDOSE_SOAK_JOB_DELAY_MS", 150).to_string(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    };
    let clean = soak::clean_reports(&plan).await;
    let dir = tempfile::tempdir().unwrap();
    let outcome = soak::soak(&plan, dir.path().to_path_buf(), &clean).await;
    eprintln!("{}", soak::summary(&plan, &outcome));
    assert!(outcome.kills >= 3, "only {} kills", outcome.kills);
    assert!(outcome.interrupted >= 1, "no kill landed on a running job");
}
