//! The crash soak: uploads and assessments from concurrent clients while the server is SIGKILLed at random
//! moments and restarted on the same data directory; then the proof that nothing was lost or doubled and
//! that every report equals a clean run's. `tests/crash_recovery.rs` runs a small one; `scripts/soak.sh`
//! runs ≥ 1 000 jobs (`SPINEDOSE_SOAK_JOBS`) in release mode.

use super::serve::{initial_key, spawn_serve};
use rand::{Rng, SeedableRng};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Child;
use std::sync::{Arc, RwLock};
use std::time::{Duration, Instant};

/// How big a soak.
pub struct SoakPlan {
    /// Uploads, each followed by one assessment.
    pub jobs: usize,
    /// Distinct recordings (upload `i` carries waveform `i % distinct`): the clean run computes each once.
    pub distinct: usize,
    /// Random pause between kills, in milliseconds.
    pub kill_every_ms: (u64, u64),
    /// Concurrent clients.
    pub clients: usize,
    pub seed: u64,
    /// `serve` flags of every life (workers, lease, …).
    pub serve_args: Vec<String>,
}

/// What a soak measured.
#[derive(Debug, Default)]
pub struct SoakOutcome {
    pub kills: usize,
    /// Per kill: restart (process spawned) → every job that was running at the kill is done, in seconds.
    pub recovery_s: Vec<f64>,
    /// Jobs running at the kills (summed over kills).
    pub interrupted: usize,
    pub elapsed_s: f64,
    pub attempts_max: i64,
    pub attempts_total: i64,
}

/// Upload `i`'s samples: raw f32 LE x,y,z at 400 Hz for 20 s, a waveform chosen by `i % distinct`.
pub fn waveform(variant: usize) -> Vec<u8> {
    let rate_hz = 400;
    let n = 20 * rate_hz;
    let amp = 1.0 + 0.25 * variant as f64;
    let f_hz = 3.0 + 0.5 * variant as f64;
    let mut out = Vec::with_capacity(n * 12);
    for k in 0..n {
        let t = k as f64 / rate_hz as f64;
        let shock = if k % (rate_hz * 2) < 8 {
            6.0 * amp
        } else {
            0.0
        };
        let z = 9.81 + amp * (2.0 * std::f64::consts::PI * f_hz * t).sin() + shock;
        let x = 0.3 * amp * (2.0 * std::f64::consts::PI * 2.0 * t).sin();
        for v in [x, 0.1 * amp, z] {
            out.extend_from_slice(&(v as f32).to_le_bytes());
        }
    }
    out
}

const RATE_QUERY: &str = "sample_rate_hz=400";

/// The server of the moment (its address changes with each life: port 0).
#[derive(Clone)]
struct Target(Arc<RwLock<String>>);

impl Target {
    fn get(&self) -> String {
        self.0.read().map(|a| a.clone()).unwrap_or_default()
    }
}

fn serve(data_dir: &Path, args: &[String]) -> (Child, String) {
    let mut all: Vec<&str> = vec!["--data-dir", data_dir.to_str().expect("UTF-8 path")];
    all.extend(args.iter().map(String::as_str));
    spawn_serve(&all, &[])
}

/// Uploads `i` (retrying with one Idempotency-Key until stored) and returns its recording id.
async fn upload(
    client: &reqwest::Client,
    target: &Target,
    key: &str,
    i: usize,
    body: &[u8],
) -> String {
    loop {
        let sent = client
            .post(format!("{}/api/v1/recordings?{RATE_QUERY}", target.get()))
            .bearer_auth(key)
            .header("content-type", "application/octet-stream")
            .header("idempotency-key", format!("soak-{i}"))
            .body(body.to_vec())
            .timeout(Duration::from_secs(20))
            .send()
            .await;
        if let Ok(r) = sent {
            let status = r.status();
            if status.is_success() {
                if let Ok(v) = r.json::<serde_json::Value>().await
                    && let Some(id) = v["id"].as_str()
                {
                    return id.to_owned();
                }
            } else {
                // The server going down answers 5xx at worst; a concurrency limit 429.
                assert!(
                    status.is_server_error() || status.as_u16() == 429,
                    "upload {i}: {status}"
                );
            }
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// Queues the recording's assessment exactly once: when a submission's answer is lost to a kill, the
/// recording's assessments are listed before submitting again.
async fn assess(client: &reqwest::Client, target: &Target, key: &str, recording: &str) -> String {
    let mut uncertain = false;
    loop {
        let address = target.get();
        if uncertain {
            let listed = client
                .get(format!(
                    "{address}/api/v1/assessments?recording_id={recording}"
                ))
                .bearer_auth(key)
                .timeout(Duration::from_secs(10))
                .send()
                .await;
            let Ok(listed) = listed else {
                tokio::time::sleep(Duration::from_millis(50)).await;
                continue;
            };
            let Ok(page) = listed.json::<serde_json::Value>().await else {
                tokio::time::sleep(Duration::from_millis(50)).await;
                continue;
            };
            let items = page["items"].as_array().cloned().unwrap_or_default();
            assert!(
                items.len() <= 1,
                "recording {recording}: {} assessments",
                items.len()
            );
            if let Some(id) = items.first().and_then(|a| a["id"].as_str()) {
                return id.to_owned();
            }
            uncertain = false;
        }
        let sent = client
            .post(format!("{address}/api/v1/assessments"))
            .bearer_auth(key)
            .json(&serde_json::json!({"recording_id": recording}))
            .timeout(Duration::from_secs(10))
            .send()
            .await;
        match sent {
            Ok(r) if r.status() == reqwest::StatusCode::ACCEPTED => {
                match r.json::<serde_json::Value>().await {
                    Ok(v) => return v["id"].as_str().expect("an id").to_owned(),
                    Err(_) => uncertain = true,
                }
            }
            Ok(r) => assert!(
                r.status().is_server_error() || r.status().as_u16() == 429,
                "assess {recording}: {}",
                r.status()
            ),
            Err(_) => uncertain = true,
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

async fn get_json(client: &reqwest::Client, url: &str, key: &str) -> Option<serde_json::Value> {
    let r = client
        .get(url)
        .bearer_auth(key)
        .timeout(Duration::from_secs(10))
        .send()
        .await
        .ok()?;
    if !r.status().is_success() {
        return None;
    }
    r.json().await.ok()
}

/// The ids of the assessments running now (best effort: an error is an empty list).
async fn running(client: &reqwest::Client, address: &str, key: &str) -> Vec<String> {
    let url = format!("{address}/api/v1/assessments?status=running&limit=500");
    get_json(client, &url, key)
        .await
        .and_then(|p| p["items"].as_array().cloned())
        .unwrap_or_default()
        .iter()
        .filter_map(|a| a["id"].as_str().map(str::to_owned))
        .collect()
}

/// Polls until each of `ids` is done or failed; the seconds from `since`.
async fn until_finished(
    client: &reqwest::Client,
    target: &Target,
    key: &str,
    ids: &[String],
    since: Instant,
) -> f64 {
    for id in ids {
        loop {
            let url = format!("{}/api/v1/assessments/{id}", target.get());
            if let Some(v) = get_json(client, &url, key).await
                && (v["status"] == "done" || v["status"] == "failed")
            {
                break;
            }
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }
    since.elapsed().as_secs_f64()
}

/// The clean run: each distinct waveform uploaded and assessed once on a server never killed.
pub async fn clean_reports(plan: &SoakPlan) -> Vec<serde_json::Value> {
    let dir = tempfile::tempdir().expect("temp dir");
    let (mut child, address) = serve(dir.path(), &plan.serve_args);
    let target = Target(Arc::new(RwLock::new(address)));
    let key = initial_key(dir.path());
    let client = reqwest::Client::new();
    let mut reports = Vec::new();
    for v in 0..plan.distinct {
        let rec = upload(&client, &target, &key, v, &waveform(v)).await;
        let id = assess(&client, &target, &key, &rec).await;
        until_finished(
            &client,
            &target,
            &key,
            std::slice::from_ref(&id),
            Instant::now(),
        )
        .await;
        let url = format!("{}/api/v1/assessments/{id}", target.get());
        let view = get_json(&client, &url, &key)
            .await
            .expect("the clean assessment");
        assert_eq!(view["status"], "done", "{view}");
        reports.push(view["report"].clone());
    }
    let _ = child.kill();
    let _ = child.wait();
    reports
}

/// Runs the soak in `data_dir` and checks it against `clean` (from [`clean_reports`]).
pub async fn soak(plan: &SoakPlan, data_dir: PathBuf, clean: &[serde_json::Value]) -> SoakOutcome {
    let started = Instant::now();
    let (first, address) = serve(&data_dir, &plan.serve_args);
    let mut child = first;
    let target = Target(Arc::new(RwLock::new(address)));
    let key = initial_key(&data_dir);
    let client = reqwest::Client::new();
    let bodies: Arc<Vec<Vec<u8>>> = Arc::new((0..plan.distinct).map(waveform).collect());
    let next = Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let mut clients = Vec::new();
    for _ in 0..plan.clients {
        let (client, target, key, bodies, next) = (
            client.clone(),
            target.clone(),
            key.clone(),
            bodies.clone(),
            next.clone(),
        );
        let (jobs, distinct) = (plan.jobs, plan.distinct);
        clients.push(tokio::spawn(async move {
            let mut mine = Vec::new();
            loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                if i >= jobs {
                    break mine;
                }
                let rec = upload(&client, &target, &key, i, &bodies[i % distinct]).await;
                let id = assess(&client, &target, &key, &rec).await;
                mine.push((i, rec, id));
            }
        }));
    }

    let mut rng = rand::rngs::StdRng::seed_from_u64(plan.seed);
    let mut outcome = SoakOutcome::default();
    let mut recoveries = Vec::new();
    // Kill while clients submit and until the queue is drained.
    loop {
        let pause = rng.random_range(plan.kill_every_ms.0..=plan.kill_every_ms.1);
        tokio::time::sleep(Duration::from_millis(pause)).await;
        let submitting = clients.iter().any(|c| !c.is_finished());
        let running_now = running(&client, &target.get(), &key).await;
        let queued = get_json(
            &client,
            &format!("{}/api/v1/assessments?status=queued&limit=1", target.get()),
            &key,
        )
        .await
        .and_then(|p| p["items"].as_array().map(|a| !a.is_empty()))
        .unwrap_or(true);
        if !submitting && running_now.is_empty() && !queued {
            break;
        }
        child.kill().expect("SIGKILL");
        let _ = child.wait();
        outcome.kills += 1;
        outcome.interrupted += running_now.len();
        let restarted = Instant::now();
        let dir = data_dir.clone();
        let args = plan.serve_args.clone();
        let (next_child, address) = tokio::task::spawn_blocking(move || serve(&dir, &args))
            .await
            .expect("restart");
        child = next_child;
        if let Ok(mut a) = target.0.write() {
            *a = address;
        }
        let (client, target, key) = (client.clone(), target.clone(), key.clone());
        recoveries.push(tokio::spawn(async move {
            until_finished(&client, &target, &key, &running_now, restarted).await
        }));
    }
    for r in recoveries {
        outcome.recovery_s.push(r.await.expect("recovery poll"));
    }
    let mut submitted = Vec::new();
    for c in clients {
        submitted.extend(c.await.expect("client"));
    }
    assert_eq!(submitted.len(), plan.jobs);

    // Every submission's assessment is done, once, with the clean run's report.
    let mut by_recording = HashMap::new();
    for (i, rec, id) in &submitted {
        assert!(
            by_recording.insert(rec.clone(), *i).is_none(),
            "recording {rec} returned twice"
        );
        let url = format!("{}/api/v1/assessments/{id}", target.get());
        let view = get_json(&client, &url, &key).await.expect("the assessment");
        assert_eq!(view["status"], "done", "job {i}: {view}");
        assert_eq!(
            view["report"],
            clean[i % plan.distinct],
            "job {i}'s report differs from the clean run"
        );
        let attempts = view["attempts"].as_i64().unwrap_or(0);
        outcome.attempts_max = outcome.attempts_max.max(attempts);
        outcome.attempts_total += attempts;
    }
    let _ = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    let _ = child.wait();

    // The database holds exactly one recording, one assessment and one result per submission.
    let pool = sqlx::SqlitePool::connect(&format!(
        "sqlite://{}",
        data_dir.join("spinedose.sqlite3").display()
    ))
    .await
    .expect("the soak's database");
    let count = |sql: &'static str| {
        let pool = pool.clone();
        async move {
            sqlx::query_scalar::<_, i64>(sql)
                .fetch_one(&pool)
                .await
                .expect(sql)
        }
    };
    let jobs = plan.jobs as i64;
    assert_eq!(
        count("SELECT COUNT(*) FROM recordings").await,
        jobs,
        "recordings"
    );
    assert_eq!(
        count("SELECT COUNT(*) FROM assessments").await,
        jobs,
        "assessments"
    );
    assert_eq!(
        count("SELECT COUNT(*) FROM assessment_results").await,
        jobs,
        "results"
    );
    assert_eq!(
        count("SELECT COUNT(DISTINCT assessment_id) FROM assessment_results").await,
        jobs,
        "one result per assessment"
    );
    assert_eq!(
        count("SELECT COUNT(*) FROM jobs WHERE status = 'done'").await,
        jobs,
        "jobs done"
    );
    pool.close().await;
    outcome.elapsed_s = started.elapsed().as_secs_f64();
    outcome
}

/// `p`-quantile (0..1) of `xs`, nearest rank.
pub fn quantile(xs: &[f64], p: f64) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    let rank = ((p * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

/// A one-line summary for the README.
pub fn summary(plan: &SoakPlan, o: &SoakOutcome) -> String {
    format!(
        "soak: {} uploads + {} jobs, {} SIGKILLs ({} jobs running at a kill), {:.0} s; 0 lost, 0 duplicated, \
         every report equal to the clean run's; attempts max {} (mean {:.2}); recovery (restart → the \
         interrupted jobs done) median {:.2} s, p95 {:.2} s, max {:.2} s",
        plan.jobs,
        plan.jobs,
        o.kills,
        o.interrupted,
        o.elapsed_s,
        o.attempts_max,
        o.attempts_total as f64 / plan.jobs.max(1) as f64,
        quantile(&o.recovery_s, 0.5),
        quantile(&o.recovery_s, 0.95),
        quantile(&o.recovery_s, 1.0),
    )
}
