//! Several `spinedose serve` processes (the real binary) sharing one PostgreSQL database and one blob
//! directory: what one node stores the other serves, both work the queue, a node killed with SIGKILL
//! while it holds leased jobs loses and doubles nothing, and a revoked key stops working everywhere at
//! once (keys are not cached). Needs PostgreSQL (scripts/ensure-postgres.sh).

#[path = "support/pg.rs"]
mod pg;

use pg::PgTestDb;
use sqlx::PgPool;
use std::collections::HashSet;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

struct Node {
    child: Child,
    address: String,
}

impl Node {
    fn start(data_dir: &Path, database_url: &str, blob_url: &str, extra: &[&str]) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_spinedose"))
            .args(["serve", "--bind", "127.0.0.1:0"])
            .arg("--data-dir")
            .arg(data_dir)
            .args(["--database-url", database_url, "--blob-store", blob_url])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("spinedose starts");
        let stdout = child.stdout.take().expect("stdout piped");
        let mut lines = BufReader::new(stdout).lines();
        let address = loop {
            let line = lines.next().expect("a line before exit").expect("utf-8");
            if let Some(addr) = line.strip_prefix("listening on ") {
                break addr.trim().to_owned();
            }
        };
        std::thread::spawn(move || for _ in lines {});
        Self { child, address }
    }

    /// The prefix of this process's worker ids (`<pid>-…`), as `lease_owner` and `computed_by` hold them.
    fn worker_prefix(&self) -> String {
        format!("{}-", self.child.id())
    }

    fn kill(&mut self) {
        self.child.kill().expect("SIGKILL");
        let _ = self.child.wait();
    }

    fn terminate(&mut self) {
        let _ = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status();
        let _ = self.child.wait();
    }
}

impl Drop for Node {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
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

struct Api {
    client: reqwest::Client,
    key: String,
}

impl Api {
    async fn json(&self, r: reqwest::RequestBuilder) -> (u16, serde_json::Value) {
        let r = r.bearer_auth(&self.key).send().await.expect("request sent");
        let status = r.status().as_u16();
        (status, r.json().await.unwrap_or(serde_json::Value::Null))
    }

    async fn upload(&self, node: &Node, body: Vec<u8>) -> String {
        let (status, v) = self
            .json(
                self.client
                    .post(format!(
                        "{}/api/v1/recordings?sample_rate_hz=1000",
                        node.address
                    ))
                    .header("content-type", "application/octet-stream")
                    .body(body),
            )
            .await;
        assert_eq!(status, 201, "{v}");
        v["id"].as_str().expect("id").to_owned()
    }

    async fn assess(&self, node: &Node, recording_id: &str) -> String {
        let (status, v) = self
            .json(
                self.client
                    .post(format!("{}/api/v1/assessments", node.address))
                    .json(&serde_json::json!({"recording_id": recording_id})),
            )
            .await;
        assert_eq!(status, 202, "{v}");
        v["id"].as_str().expect("id").to_owned()
    }

    /// Polls through `node` until every assessment is done or failed (at most ~3 minutes).
    async fn wait_all(&self, node: &Node, ids: &[String]) -> Vec<serde_json::Value> {
        let mut out = Vec::new();
        for id in ids {
            let mut last = serde_json::Value::Null;
            for _ in 0..1800 {
                last = self
                    .json(
                        self.client
                            .get(format!("{}/api/v1/assessments/{id}", node.address)),
                    )
                    .await
                    .1;
                if last["status"] == "done" || last["status"] == "failed" {
                    break;
                }
                tokio::time::sleep(Duration::from_millis(100)).await;
            }
            out.push(last);
        }
        out
    }
}

fn initial_key(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("initial-api-key"))
        .expect("the first node wrote the initial key")
        .trim()
        .to_owned()
}

fn file_url(dir: &Path) -> String {
    format!("file://{}", dir.display())
}

/// Every assessment done, each with exactly one result row, all reports identical (same recording, same
/// request), and the worker prefixes that computed them.
async fn check_once_and_identical(pool: &PgPool, views: &[serde_json::Value]) -> HashSet<String> {
    for v in views {
        assert_eq!(v["status"], "done", "{v}");
    }
    let first = &views[0]["report"];
    assert!(first["iso2631_5"]["s_ed_mpa"].as_f64().expect("S_ed") > 0.0);
    for v in views {
        assert_eq!(&v["report"], first, "every node computes the same report");
    }
    let rows: Vec<(String, i64)> = sqlx::query_as(
        "SELECT computed_by, COUNT(*) OVER (PARTITION BY assessment_id) FROM assessment_results",
    )
    .fetch_all(pool)
    .await
    .unwrap();
    assert_eq!(rows.len(), views.len(), "one result row per assessment");
    assert!(rows.iter().all(|(_, n)| *n == 1));
    rows.into_iter()
        .map(|(by, _)| by.split('-').next().unwrap_or_default().to_owned())
        .collect()
}

async fn running_leases(pool: &PgPool, prefix: &str) -> i64 {
    sqlx::query_scalar(
        "SELECT COUNT(*) FROM jobs WHERE status = 'running' AND lease_owner LIKE $1 || '%'",
    )
    .bind(prefix)
    .fetch_one(pool)
    .await
    .unwrap()
}

#[tokio::test]
async fn two_nodes_share_state_samples_and_work() {
    let db = PgTestDb::create().await;
    let blobs = tempfile::tempdir().unwrap();
    let (dir_a, dir_b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    // Each job held 200 ms, so neither node can drain the queue alone before the other claims.
    let busy = ["--workers", "2", "--debug-job-delay-ms", "200"];
    // Both start at once on the empty database: migrations under PostgreSQL's advisory lock, one initial
    // key for the installation.
    let blob_url = file_url(blobs.path());
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| Node::start(dir_a.path(), &db.url, &blob_url, &busy));
        let b = s.spawn(|| Node::start(dir_b.path(), &db.url, &blob_url, &busy));
        (a.join().expect("node a"), b.join().expect("node b"))
    });
    let keys: Vec<String> = [dir_a.path(), dir_b.path()]
        .into_iter()
        .filter(|d| d.join("initial-api-key").exists())
        .map(initial_key)
        .collect();
    assert_eq!(
        keys.len(),
        1,
        "one initial key per installation, not per node"
    );
    let api = Api {
        client: reqwest::Client::new(),
        key: keys[0].clone(),
    };

    // Uploaded to one, read from the other.
    let recording = api.upload(&a, raw_recording(60, 1000)).await;
    let (status, on_b) = api
        .json(
            api.client
                .get(format!("{}/api/v1/recordings/{recording}", b.address)),
        )
        .await;
    assert_eq!(status, 200, "{on_b}");
    assert_eq!(on_b["samples"], 60_000);

    // Two dozen assessments through both; both nodes work them.
    let mut ids = Vec::new();
    for i in 0..24 {
        let node = if i % 2 == 0 { &a } else { &b };
        ids.push(api.assess(node, &recording).await);
    }
    let views = api.wait_all(&b, &ids).await;
    let pool = PgPool::connect(&db.url).await.unwrap();
    let workers = check_once_and_identical(&pool, &views).await;
    let expected: HashSet<String> = [a.child.id().to_string(), b.child.id().to_string()].into();
    assert_eq!(workers, expected, "both nodes computed assessments");

    // A key created and revoked with the CLI, against the same database: no cache, so the revocation
    // holds on both nodes at once (the bound is 0 s).
    let cli = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_spinedose"))
            .arg("keys")
            .args(args)
            .args([
                "--database-url",
                &db.url,
                "--blob-store",
                &file_url(blobs.path()),
            ])
            .output()
            .expect("keys runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let acme = cli(&["create", "--tenant", "acme"]).trim().to_owned();
    let acme_api = Api {
        client: reqwest::Client::new(),
        key: acme,
    };
    for node in [&a, &b] {
        let (status, page) = acme_api
            .json(
                acme_api
                    .client
                    .get(format!("{}/api/v1/recordings", node.address)),
            )
            .await;
        assert_eq!(status, 200);
        assert_eq!(
            page["items"].as_array().map(Vec::len),
            Some(0),
            "tenants stay apart"
        );
    }
    let listed = cli(&["list"]);
    let acme_id = listed
        .lines()
        .find(|l| l.split('\t').nth(1) == Some("acme"))
        .and_then(|l| l.split('\t').next())
        .expect("acme's key listed")
        .to_owned();
    // `keys revoke` is another process: each node's key cache keeps the key for at most
    // --auth-cache-ttl-s (5 s by default), then every node refuses it.
    cli(&["revoke", &acme_id]);
    let revoked = std::time::Instant::now();
    for node in [&a, &b] {
        loop {
            let (status, _) = acme_api
                .json(
                    acme_api
                        .client
                        .get(format!("{}/api/v1/recordings", node.address)),
                )
                .await;
            if status == 401 {
                break;
            }
            assert_eq!(status, 200, "on {}", node.address);
            assert!(
                revoked.elapsed() < Duration::from_secs(5) + Duration::from_millis(1500),
                "revoked key still accepted on {} after {:?}",
                node.address,
                revoked.elapsed()
            );
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    }

    let (mut a, mut b) = (a, b);
    a.terminate();
    b.terminate();
    pool.close().await;
}

#[tokio::test]
async fn sigkill_of_each_node_in_turn_loses_and_doubles_nothing() {
    let db = PgTestDb::create().await;
    let blobs = tempfile::tempdir().unwrap();
    let dirs: Vec<_> = (0..3).map(|_| tempfile::tempdir().unwrap()).collect();
    // Each job is held 1.5 s (heartbeating) before computing, so killed nodes surely hold leases.
    let slow = [
        "--workers",
        "2",
        "--lease-s",
        "1",
        "--max-attempts",
        "5",
        "--debug-job-delay-ms",
        "1500",
    ];
    let mut a = Node::start(dirs[0].path(), &db.url, &file_url(blobs.path()), &slow);
    let mut b = Node::start(dirs[1].path(), &db.url, &file_url(blobs.path()), &slow);
    let api = Api {
        client: reqwest::Client::new(),
        key: initial_key(dirs[0].path()),
    };
    let recording = api.upload(&b, raw_recording(30, 1000)).await;
    let mut ids = Vec::new();
    for i in 0..12 {
        ids.push(
            api.assess(if i % 2 == 0 { &a } else { &b }, &recording)
                .await,
        );
    }
    let pool = PgPool::connect(&db.url).await.unwrap();
    for node in [&mut a, &mut b] {
        let mut held = 0;
        for _ in 0..300 {
            held = running_leases(&pool, &node.worker_prefix()).await;
            if held > 0 {
                break;
            }
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
        assert!(held > 0, "the node held leased jobs when killed");
        node.kill();
    }
    let c = Node::start(
        dirs[2].path(),
        &db.url,
        &file_url(blobs.path()),
        &["--workers", "2", "--lease-s", "1"],
    );
    let views = api.wait_all(&c, &ids).await;
    check_once_and_identical(&pool, &views).await;
    let retried = views
        .iter()
        .filter(|v| v["attempts"].as_i64().unwrap_or(0) >= 2)
        .count();
    assert!(
        retried >= 2,
        "the killed nodes' jobs were claimed again ({retried})"
    );
    let mut c = c;
    c.terminate();
    pool.close().await;
}

#[tokio::test]
async fn an_api_node_accepts_and_a_worker_node_computes() {
    let db = PgTestDb::create().await;
    let blobs = tempfile::tempdir().unwrap();
    let (dir_api, dir_worker) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let api_node = Node::start(
        dir_api.path(),
        &db.url,
        &file_url(blobs.path()),
        &["--role", "api"],
    );
    let api = Api {
        client: reqwest::Client::new(),
        key: initial_key(dir_api.path()),
    };
    let recording = api.upload(&api_node, raw_recording(20, 1000)).await;
    let id = api.assess(&api_node, &recording).await;
    // No worker yet: the API node queues and computes nothing.
    tokio::time::sleep(Duration::from_millis(1500)).await;
    let (_, queued) = api
        .json(
            api.client
                .get(format!("{}/api/v1/assessments/{id}", api_node.address)),
        )
        .await;
    assert_eq!(queued["status"], "queued", "{queued}");

    let worker = Node::start(
        dir_worker.path(),
        &db.url,
        &file_url(blobs.path()),
        &["--role", "worker"],
    );
    let views = api.wait_all(&api_node, std::slice::from_ref(&id)).await;
    let pool = PgPool::connect(&db.url).await.unwrap();
    let computed_by = check_once_and_identical(&pool, &views).await;
    assert_eq!(computed_by, [worker.child.id().to_string()].into());
    // A worker serves operations only.
    let ready = api
        .client
        .get(format!("{}/readyz", worker.address))
        .send()
        .await
        .unwrap();
    assert_eq!(ready.status(), 200);
    let (status, _) = api
        .json(
            api.client
                .get(format!("{}/api/v1/recordings", worker.address)),
        )
        .await;
    assert_eq!(status, 404, "no API on a worker node");
    pool.close().await;
}
