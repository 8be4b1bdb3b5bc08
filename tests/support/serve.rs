//! The real `spinedose serve` binary on port 0, for tests that need a process (kill it, restart it, point
//! it at another store), and polling an assessment over HTTP until it ends.

// Each test file uses a part of these helpers.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// Starts `spinedose serve --bind 127.0.0.1:0 ARGS` with `envs`; returns the child and its address (read
/// from the "listening on" line; stdout keeps being drained so the child never blocks on it).
pub fn spawn_serve(args: &[&str], envs: &[(&str, &str)]) -> (Child, String) {
    spawn_command(serve_command(args, envs))
}

/// The `spinedose serve --bind 127.0.0.1:0 ARGS` command, for a test to adjust (limits, a pre-exec hook).
pub fn serve_command(args: &[&str], envs: &[(&str, &str)]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_spinedose"));
    command
        .args(["serve", "--bind", "127.0.0.1:0"])
        .args(args)
        .envs(envs.iter().copied())
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    command
}

/// Spawns a [`serve_command`] and waits for its "listening on" line.
pub fn spawn_command(mut command: Command) -> (Child, String) {
    let mut child = command.spawn().expect("spinedose starts");
    let mut lines = BufReader::new(child.stdout.take().expect("stdout piped")).lines();
    let address = loop {
        let line = lines.next().expect("a line before exit").expect("utf-8");
        if let Some(a) = line.strip_prefix("listening on ") {
            break a.trim().to_owned();
        }
    };
    std::thread::spawn(move || for _ in lines {});
    (child, address)
}

/// Polls `GET /api/v1/assessments/{id}` until `done` or `failed` (at most ~30 s); returns the last view.
pub async fn poll_finished(
    client: &reqwest::Client,
    address: &str,
    key: &str,
    id: &str,
) -> serde_json::Value {
    let mut last = serde_json::Value::Null;
    for _ in 0..600 {
        last = client
            .get(format!("{address}/api/v1/assessments/{id}"))
            .bearer_auth(key)
            .send()
            .await
            .expect("poll")
            .json()
            .await
            .unwrap_or_default();
        if last["status"] == "done" || last["status"] == "failed" {
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    last
}

/// The key `serve` wrote to `<data-dir>/initial-api-key` on its first start.
pub fn initial_key(data_dir: &std::path::Path) -> String {
    std::fs::read_to_string(data_dir.join("initial-api-key"))
        .expect("initial-api-key written")
        .trim()
        .to_owned()
}
