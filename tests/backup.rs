//! `spinedose backup` while a real server serves and writes, `spinedose restore` into a fresh data
//! directory, and the restored server serving the same reports; restore's refusals (a file that is not a
//! spinedose database, a database a running server holds open, an existing database without --force).

#[path = "support/serve.rs"]
mod serve;

use serve::{initial_key, poll_finished, spawn_serve};
use std::path::Path;
use std::process::Command;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

fn raw_recording(seconds: usize, rate_hz: usize, amp: f64) -> Vec<u8> {
    let mut out = Vec::with_capacity(seconds * rate_hz * 12);
    for k in 0..seconds * rate_hz {
        let t = k as f64 / rate_hz as f64;
        let z = 9.81 + amp * (2.0 * std::f64::consts::PI * 4.0 * t).sin();
        for v in [0.3 * (2.0 * std::f64::consts::PI * 2.0 * t).sin(), 0.0, z] {
            out.extend_from_slice(&(v as f32).to_le_bytes());
        }
    }
    out
}

fn spinedose(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .args(args)
        .output()
        .expect("spinedose runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

async fn upload(client: &reqwest::Client, address: &str, key: &str, amp: f64) -> String {
    let v: serde_json::Value = client
        .post(format!("{address}/api/v1/recordings?sample_rate_hz=400"))
        .bearer_auth(key)
        .header("content-type", "application/octet-stream")
        .body(raw_recording(20, 400, amp))
        .send()
        .await
        .expect("upload")
        .json()
        .await
        .expect("json");
    v["id"].as_str().expect("stored").to_owned()
}

async fn assess(
    client: &reqwest::Client,
    address: &str,
    key: &str,
    rec: &str,
) -> serde_json::Value {
    let v: serde_json::Value = client
        .post(format!("{address}/api/v1/assessments"))
        .bearer_auth(key)
        .json(&serde_json::json!({"recording_id": rec}))
        .send()
        .await
        .expect("submit")
        .json()
        .await
        .expect("json");
    poll_finished(client, address, key, v["id"].as_str().expect("queued")).await
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 temp path")
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn backup_while_serving_then_restore_serves_the_same_reports() {
    let a = tempfile::tempdir().unwrap();
    let (mut server, address) = spawn_serve(&["--data-dir", s(a.path()), "--workers", "1"], &[]);
    let key = initial_key(a.path());
    let client = reqwest::Client::new();
    let mut done = Vec::new();
    for amp in [1.0, 1.5, 2.0] {
        let rec = upload(&client, &address, &key, amp).await;
        let view = assess(&client, &address, &key, &rec).await;
        assert_eq!(view["status"], "done", "{view}");
        done.push(view);
    }

    // A writer uploads without pause while the backup runs.
    let stop = Arc::new(AtomicBool::new(false));
    let written = Arc::new(AtomicUsize::new(0));
    let writer = {
        let (client, address, key, stop, written) = (
            client.clone(),
            address.clone(),
            key.clone(),
            stop.clone(),
            written.clone(),
        );
        tokio::spawn(async move {
            while !stop.load(Ordering::Relaxed) {
                upload(&client, &address, &key, 3.0).await;
                written.fetch_add(1, Ordering::Relaxed);
            }
        })
    };
    while written.load(Ordering::Relaxed) < 2 {
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }
    let backup = a.path().join("backup.sqlite3");
    let args = ["backup", "--data-dir", s(a.path()), "--to", s(&backup)];
    let args: Vec<String> = args.iter().map(|x| x.to_string()).collect();
    let (ok, stderr) = tokio::task::spawn_blocking(move || {
        spinedose(&args.iter().map(String::as_str).collect::<Vec<_>>())
    })
    .await
    .unwrap();
    assert!(ok, "backup while serving: {stderr}");
    stop.store(true, Ordering::Relaxed);
    writer.await.unwrap();
    assert!(
        written.load(Ordering::Relaxed) >= 2,
        "writes ran during the backup"
    );
    // A second backup to the same file is refused: a backup never overwrites.
    let (ok, stderr) = spinedose(&["backup", "--data-dir", s(a.path()), "--to", s(&backup)]);
    assert!(!ok && stderr.contains("exists"), "{stderr}");
    server.kill().unwrap();
    server.wait().unwrap();

    // Restore into a fresh data directory, with the blob directory copied after the backup.
    let b = tempfile::tempdir().unwrap();
    copy_dir(&a.path().join("blobs"), &b.path().join("blobs"));
    let (ok, stderr) = spinedose(&["restore", "--data-dir", s(b.path()), "--from", s(&backup)]);
    assert!(ok, "restore: {stderr}");
    let (ok, stderr) = spinedose(&["restore", "--data-dir", s(b.path()), "--from", s(&backup)]);
    assert!(
        !ok && stderr.contains("--force"),
        "an existing database needs --force: {stderr}"
    );

    let (mut restored, address) = spawn_serve(&["--data-dir", s(b.path()), "--workers", "1"], &[]);
    // The running server holds the database open: even --force is refused.
    let (ok, stderr) = spinedose(&[
        "restore",
        "--data-dir",
        s(b.path()),
        "--from",
        s(&backup),
        "--force",
    ]);
    assert!(!ok && stderr.contains("running"), "{stderr}");
    for view in &done {
        let id = view["id"].as_str().unwrap();
        let again: serde_json::Value = client
            .get(format!("{address}/api/v1/assessments/{id}"))
            .bearer_auth(&key)
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        assert_eq!(again["status"], "done");
        assert_eq!(
            again["report"], view["report"],
            "assessment {id} after restore"
        );
    }
    // Every restored recording's samples are there (the blob copy): the newest, written during the
    // backup, is assessed on the restored server.
    let page: serde_json::Value = client
        .get(format!("{address}/api/v1/recordings?limit=500"))
        .bearer_auth(&key)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let items = page["items"].as_array().unwrap();
    assert!(items.len() >= 3, "{page}");
    let newest = items[0]["id"].as_str().unwrap();
    let view = assess(&client, &address, &key, newest).await;
    assert_eq!(view["status"], "done", "{view}");
    restored.kill().unwrap();
    restored.wait().unwrap();
}

#[test]
fn restore_refuses_what_is_not_a_spinedose_database() {
    let dir = tempfile::tempdir().unwrap();
    let text = dir.path().join("notes.txt");
    std::fs::write(
        &text,
        "not a database at all, but long enough to look like one maybe",
    )
    .unwrap();
    let target = dir.path().join("data");
    let (ok, stderr) = spinedose(&["restore", "--data-dir", s(&target), "--from", s(&text)]);
    assert!(
        !ok && stderr.contains("not a spinedose database"),
        "{stderr}"
    );
    assert!(!target.join("spinedose.sqlite3").exists());

    // A SQLite file without spinedose's migrations.
    let other = dir.path().join("other.sqlite3");
    let ok = Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .args(["backup", "--data-dir", s(dir.path()), "--to", s(&other)])
        .status()
        .unwrap()
        .success();
    assert!(!ok, "no database to back up yet");
    let rt = tokio::runtime::Runtime::new().unwrap();
    rt.block_on(async {
        use sqlx::ConnectOptions;
        let mut c = sqlx::sqlite::SqliteConnectOptions::new()
            .filename(&other)
            .create_if_missing(true)
            .connect()
            .await
            .unwrap();
        sqlx::query("CREATE TABLE t (x INTEGER)")
            .execute(&mut c)
            .await
            .unwrap();
    });
    let (ok, stderr) = spinedose(&["restore", "--data-dir", s(&target), "--from", s(&other)]);
    assert!(!ok && stderr.contains("no migration table"), "{stderr}");
}
