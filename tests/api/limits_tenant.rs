//! Tenant limits (issue 13 item 5): the request rate (429 `rate_limited` with Retry-After and the RateLimit
//! fields), queued assessments, stored bytes (413/507), a change made with `spinedose tenants set-limits`
//! holding on the running server within 5 s, and one tenant's burst not refusing or slowing another's.

use crate::helpers::{TestApp, json_recording, problem, spawn_app, spawn_app_with};
use spinedose::config::Role;
use spinedose::store::tenant_limits::{Change, LimitChanges};
use std::time::{Duration, Instant};

/// The `RateLimit-Policy` quota `q` and window `w`, and the `RateLimit` `r` and `t` of a response.
#[derive(Debug, PartialEq, Eq)]
struct Fields {
    q: u64,
    w: u64,
    r: u64,
    t: u64,
}

/// Reads `"default";q=Q;w=W` and `"default";r=R;t=T` (draft-ietf-httpapi-ratelimit-headers-11).
fn fields(r: &reqwest::Response) -> Fields {
    let header = |name: &str| {
        r.headers()
            .get(name)
            .unwrap_or_else(|| panic!("no {name} on a {}", r.status()))
            .to_str()
            .unwrap()
            .to_owned()
    };
    let params = |value: &str| -> Vec<(String, u64)> {
        let rest = value
            .strip_prefix("\"default\";")
            .unwrap_or_else(|| panic!("not the default policy: {value}"));
        rest.split(';')
            .map(|p| {
                let (k, v) = p.split_once('=').expect("key=value");
                (k.to_owned(), v.parse().expect("an integer"))
            })
            .collect()
    };
    let policy = params(&header("ratelimit-policy"));
    let limit = params(&header("ratelimit"));
    let get = |ps: &[(String, u64)], k: &str| {
        ps.iter()
            .find(|(n, _)| n == k)
            .unwrap_or_else(|| panic!("no {k}"))
            .1
    };
    Fields {
        q: get(&policy, "q"),
        w: get(&policy, "w"),
        r: get(&limit, "r"),
        t: get(&limit, "t"),
    }
}

fn retry_after(r: &reqwest::Response) -> u64 {
    r.headers()
        .get("retry-after")
        .expect("Retry-After")
        .to_str()
        .unwrap()
        .parse()
        .expect("whole seconds")
}

async fn list(app: &TestApp, key: &str) -> reqwest::Response {
    app.client
        .get(app.url("/api/v1/recordings"))
        .bearer_auth(key)
        .send()
        .await
        .unwrap()
}

#[tokio::test]
async fn a_burst_past_the_rate_is_429_with_retry_after_and_ratelimit_fields() {
    // 20 a minute: a token every 3 s.
    let app = spawn_app_with(|c| c.tenant_defaults.tenant_requests_per_minute = 20, None).await;
    let started = Instant::now();
    let mut passed = 0u64;
    let refused = loop {
        let r = list(&app, &app.api_key).await;
        let f = fields(&r);
        assert_eq!((f.q, f.w), (20, 60));
        if r.status() == 429 {
            break r;
        }
        assert_eq!(r.status(), 200);
        passed += 1;
        // The bucket held 20 and refills one every 3 s: what is left is 20 − passed plus the refill.
        let refilled = (started.elapsed().as_secs_f64() / 3.0).floor() as u64;
        assert!(
            f.r + passed >= 20 && f.r + passed <= 20 + refilled,
            "after {passed} requests r = {}",
            f.r
        );
        assert!(passed <= 20 + refilled, "no refusal after {passed}");
    };
    let refilled = (started.elapsed().as_secs_f64() / 3.0).floor() as u64;
    assert!((20..=20 + refilled).contains(&passed), "{passed} passed");
    let f = fields(&refused);
    let wait = retry_after(&refused);
    assert_eq!(f.r, 0);
    assert!((1..=3).contains(&wait), "Retry-After {wait}");
    assert_eq!(f.t, wait, "the effective window is the wait");
    let p = problem(refused, 429).await;
    assert_eq!(p["code"], "rate_limited");
    assert_eq!(p["type"], "/problems/too-many-requests");

    // Operations routes take no tenant's key and are not limited; a request without a key is still 401.
    let r = app.client.get(app.url("/healthz")).send().await.unwrap();
    assert_eq!(r.status(), 200);
    assert!(r.headers().get("ratelimit").is_none());
    let r = app
        .client
        .get(app.url("/api/v1/recordings"))
        .send()
        .await
        .unwrap();
    problem(r, 401).await;
    // Another tenant has its own bucket.
    let (_, other) = app.store.create_key("other").await.unwrap();
    let r = list(&app, &other).await;
    assert_eq!(r.status(), 200);
    assert_eq!(fields(&r).r, 19);

    // After Retry-After, a token is back.
    tokio::time::sleep(Duration::from_secs(wait)).await;
    let r = list(&app, &app.api_key).await;
    assert_eq!(r.status(), 200, "{}", r.text().await.unwrap());
    app.stop().await;
}

#[tokio::test]
async fn a_tenant_with_max_queued_jobs_waiting_gets_429_but_its_repeats_their_first_answer() {
    // No workers: what is queued stays queued.
    let app = spawn_app_with(
        |c| {
            c.role = Role::Api;
            c.tenant_defaults.tenant_max_queued = 1;
        },
        None,
    )
    .await;
    let id = app
        .upload_ok(json_recording(200, 100.0), "application/json", "")
        .await;
    let body = serde_json::json!({"recording_id": id});
    let first = app
        .post("/api/v1/assessments")
        .header("idempotency-key", "k1")
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(first.status(), 202);
    let first: serde_json::Value = first.json().await.unwrap();

    let r = app.assess(body.clone()).await;
    assert_eq!(r.status(), 429);
    assert_eq!(retry_after(&r), 5);
    let p = problem(r, 429).await;
    assert_eq!(p["code"], "too_many_queued_jobs");
    assert!(p["detail"].as_str().unwrap().contains("1 assessment(s)"));

    // The same key and request: the first assessment, not a 429; the key with another request: its 422.
    let again = app
        .post("/api/v1/assessments")
        .header("idempotency-key", "k1")
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(again.status(), 202);
    assert_eq!(again.headers().get("idempotent-replayed").unwrap(), "true");
    let again: serde_json::Value = again.json().await.unwrap();
    assert_eq!(again["id"], first["id"]);
    let reused = app
        .post("/api/v1/assessments")
        .header("idempotency-key", "k1")
        .json(&serde_json::json!({"recording_id": id, "exposure": {"daily_exposure_h": 2.0}}))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(reused, 422).await["code"], "idempotency_key_reused");
    assert_eq!(app.store.tenant_queued_jobs("default").await.unwrap(), 1);

    // Another tenant's queue is its own.
    let (_, other) = app.store.create_key("other").await.unwrap();
    let r = app
        .client
        .post(app.url("/api/v1/recordings"))
        .bearer_auth(&other)
        .header("content-type", "application/json")
        .body(json_recording(200, 100.0))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    let other_id = r.json::<serde_json::Value>().await.unwrap()["id"].clone();
    let r = app
        .client
        .post(app.url("/api/v1/assessments"))
        .bearer_auth(&other)
        .json(&serde_json::json!({"recording_id": other_id}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 202);

    // `tenants show` counts the same jobs from the database.
    let out = cli(&app, &["show", "default", "--tenant-max-queued", "1"]).await;
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = String::from_utf8(out.stdout).unwrap();
    let row: Vec<&str> = line.lines().nth(1).expect("a row").split('\t').collect();
    assert_eq!(row[0], "default");
    assert_eq!(row[2], "1 (default)");
    assert_eq!(row[4], "1", "queued_jobs: {line}");
    app.stop().await;
}

/// `n` samples as raw little-endian f32 x, y, z (12 bytes a sample, as stored).
fn raw_f32(n: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(n * 12);
    for k in 0..n {
        let z = 9.81 + (k as f32 * 0.01).sin();
        for v in [0.1 * (k as f32 * 0.003).sin(), 0.0, z] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out
}

const RAW: &str = "?format=raw-f32le&sample_rate_hz=1000";
const MIB: u64 = 1024 * 1024;

#[tokio::test]
async fn uploads_past_the_stored_bytes_quota_are_refused_and_leave_the_stored_data_alone() {
    let app = spawn_app_with(|c| c.tenant_defaults.tenant_max_stored_mb = Some(1), None).await;
    // 0.5 MiB of samples passes (with an Idempotency-Key, repeated below).
    let half = (MIB / 2 / 12) as usize;
    let r = app
        .post(&format!("/api/v1/recordings{RAW}"))
        .header("content-type", "application/octet-stream")
        .header("idempotency-key", "half")
        .body(raw_f32(half))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    let first: serde_json::Value = r.json().await.unwrap();
    let id = first["id"].as_str().unwrap().to_owned();
    let used = half as u64 * 12;
    assert_eq!(
        app.store.tenant_stored_bytes("default").await.unwrap(),
        used
    );

    // 0.6 MiB more would pass the quota: 507 naming quota, usage and the upload.
    let more = (MIB * 6 / 10 / 12) as usize;
    let r = app
        .upload(raw_f32(more), "application/octet-stream", RAW)
        .await;
    let p = problem(r, 507).await;
    assert_eq!(p["code"], "tenant_storage_full");
    assert_eq!(p["type"], "/problems/insufficient-storage");
    assert_eq!(p["quota_bytes"], MIB);
    assert_eq!(p["used_bytes"], used);
    assert_eq!(p["upload_bytes"], more as u64 * 12);

    // 2 MiB alone is larger than the whole quota: 413.
    let big = (2 * MIB / 12) as usize;
    let r = app
        .upload(raw_f32(big), "application/octet-stream", RAW)
        .await;
    let p = problem(r, 413).await;
    assert_eq!(p["code"], "tenant_quota_exceeded");
    assert_eq!(p["quota_bytes"], MIB);
    assert_eq!(p["upload_bytes"], big as u64 * 12);

    // Nothing of either was stored; the first recording is whole and assessable.
    assert_eq!(
        app.store.tenant_stored_bytes("default").await.unwrap(),
        used
    );
    let listed = app.get_json("/api/v1/recordings").await;
    assert_eq!(listed["items"].as_array().unwrap().len(), 1);
    let (recording, meta) = app
        .store
        .load_recording(&id.parse().unwrap())
        .await
        .unwrap();
    assert_eq!((recording.len(), meta.samples), (half, half as u64));
    let r = app.assess(serde_json::json!({"recording_id": id})).await;
    assert_eq!(r.status(), 202);
    let aid = r.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    assert_eq!(app.wait_finished(&aid).await["status"], "done");

    // A quota at the usage (set while the server runs): an upload is refused before its body is read
    // (a body that does not even decode is a 507, not a 422), but a repeat of the first upload's
    // Idempotency-Key stores nothing and gets its first answer.
    app.store
        .set_tenant_limits(
            "default",
            LimitChanges {
                max_stored_bytes: Change::Set(used),
                ..Default::default()
            },
        )
        .await
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(5);
    let p = loop {
        let r = app.upload("not,a\nrecording", "text/csv", "").await;
        if r.status() == 507 {
            break problem(r, 507).await;
        }
        assert_eq!(r.status(), 422);
        assert!(
            Instant::now() < deadline,
            "the new quota did not hold within 5 s"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    };
    assert_eq!(
        (
            &p["code"],
            &p["quota_bytes"],
            &p["used_bytes"],
            &p["upload_bytes"]
        ),
        (
            &serde_json::json!("tenant_storage_full"),
            &serde_json::json!(used),
            &serde_json::json!(used),
            &serde_json::json!(0)
        )
    );
    let r = app
        .post(&format!("/api/v1/recordings{RAW}"))
        .header("content-type", "application/octet-stream")
        .header("idempotency-key", "half")
        .body(raw_f32(half))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    assert_eq!(r.json::<serde_json::Value>().await.unwrap()["id"], id);
    app.stop().await;
}

/// Runs `spinedose tenants ARGS` on the test's database.
/// `spinedose tenants ARGS` against the app's database. The child runs on the blocking pool: the app's
/// server shares this test's one runtime thread, and a transaction it holds across an await must be able
/// to finish while the command waits for the write lock (blocking the thread here stalled it until the
/// command's 10 s busy timeout gave up, "database is locked").
async fn cli(app: &TestApp, args: &[&str]) -> std::process::Output {
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_spinedose"));
    command
        .arg("tenants")
        .args(args)
        .arg("--data-dir")
        .arg(app.data_dir.path())
        .arg("--database-url")
        .arg(app.database_url());
    tokio::task::spawn_blocking(move || command.output())
        .await
        .expect("the command's thread")
        .expect("spinedose runs")
}

/// Polls until the default tenant's `RateLimit-Policy` says `q`; the time it took.
async fn until_quota(app: &TestApp, q: u64) -> Duration {
    let set = Instant::now();
    loop {
        let r = list(app, &app.api_key).await;
        if r.status() == 200 && fields(&r).q == q {
            return set.elapsed();
        }
        assert!(
            set.elapsed() < Duration::from_secs(5),
            "q={q} did not hold within 5 s"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

#[tokio::test]
async fn set_limits_from_the_command_line_holds_on_the_running_server_within_5_s() {
    let app = spawn_app().await;
    assert_eq!(fields(&list(&app, &app.api_key).await).q, 6000);
    let n = 200;
    app.upload_ok(json_recording(n, 100.0), "application/json", "")
        .await;

    let out = cli(
        &app,
        &["set-limits", "default", "--requests-per-minute", "5"],
    )
    .await;
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    until_quota(&app, 5).await;
    // It bites: of 6 more requests at once, at most the 5 of the bucket pass.
    let mut refused = 0;
    for _ in 0..6 {
        if list(&app, &app.api_key).await.status() == 429 {
            refused += 1;
        }
    }
    assert!(refused >= 1, "no 429 under a 5-a-minute limit");

    // `show` reports the tenant's own rate, the defaults, and its stored bytes (12 a sample).
    let out = cli(&app, &["show"]).await;
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let row: Vec<&str> = text
        .lines()
        .find(|l| l.starts_with("default\t"))
        .expect("the default tenant")
        .split('\t')
        .collect();
    let stored_mib = (n * 12) as f64 / MIB as f64;
    assert_eq!(
        row,
        [
            "default",
            "5",
            "1000 (default)",
            "unlimited (default)",
            "0",
            &format!("{stored_mib:.3}")
        ]
    );

    // Back to the default.
    let out = cli(
        &app,
        &["set-limits", "default", "--requests-per-minute", "default"],
    )
    .await;
    assert!(out.status.success());
    until_quota(&app, 6000).await;
    app.stop().await;
}

fn p50(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// B's requests, one after another: every one must pass; their latencies.
async fn requests_of_b(app: &TestApp, key: &str, n: usize) -> Vec<Duration> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let t = Instant::now();
        let r = list(app, key).await;
        out.push(t.elapsed());
        assert_eq!(r.status(), 200, "B's request {i} during A's burst");
    }
    out
}

#[tokio::test]
async fn one_tenants_burst_does_not_refuse_or_slow_another_tenants_requests() {
    let app = spawn_app().await;
    let (_, a) = app.store.create_key("a").await.unwrap();
    let (_, b) = app.store.create_key("b").await.unwrap();
    app.store
        .set_tenant_limits(
            "a",
            LimitChanges {
                requests_per_minute: Change::Set(60),
                ..Default::default()
            },
        )
        .await
        .unwrap();
    let set = Instant::now();
    while fields(&list(&app, &a).await).q != 60 {
        assert!(set.elapsed() < Duration::from_secs(5));
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    // Warm up, then B alone.
    requests_of_b(&app, &b, 10).await;
    let alone = p50(requests_of_b(&app, &b, 40).await);

    // A bursts 200 requests at once, again and again, while B sends its 40.
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let burst = {
        let (app_client, url, a, stop) = (
            app.client.clone(),
            app.url("/api/v1/recordings"),
            a.clone(),
            stop.clone(),
        );
        tokio::spawn(async move {
            let (mut passed, mut refused) = (0u32, 0u32);
            for _round in 0..20 {
                let answers = futures_util::future::join_all(
                    (0..200).map(|_| app_client.get(&url).bearer_auth(&a).send()),
                )
                .await;
                for r in answers {
                    match r.expect("A's request answered").status().as_u16() {
                        200 => passed += 1,
                        429 => refused += 1,
                        s => panic!("A got {s}"),
                    }
                }
                if stop.load(std::sync::atomic::Ordering::Relaxed) {
                    break;
                }
            }
            (passed, refused)
        })
    };
    // B starts once A's first wave is in flight.
    tokio::time::sleep(Duration::from_millis(20)).await;
    let during = p50(requests_of_b(&app, &b, 40).await);
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let (passed, refused) = burst.await.unwrap();
    // A's bucket held 60 and refills one a second.
    let bound = 60 + set.elapsed().as_secs() as u32 + 1;
    assert!(passed <= bound, "A passed {passed} (bound {bound})");
    assert!(refused >= 200 - 60, "A refused {refused}");
    eprintln!("A: {passed} passed, {refused} refused; B's p50 {during:?} during, {alone:?} alone");
    // B was never refused, and not held back by A's bucket. During a wave B's request waits in the same
    // 2-core queue as up to 200 of A's (a debug build, with the rest of the suite running beside it: a p50
    // of 28 ms was seen once in CI); a limiter that made B wait on A's bucket would take seconds (it refills
    // one a second), so 100 ms of slack still tells the two apart.
    assert!(
        during <= alone * 5 + Duration::from_millis(100),
        "B's p50 {during:?} during A's burst against {alone:?} alone"
    );
    app.stop().await;
}
