use crate::helpers::{json_recording, location, problem, spawn_app};

#[tokio::test]
async fn upload_assess_poll_gives_a_report_series_plots_and_metrics() {
    let app = spawn_app().await;
    let id = app
        .upload_ok(
            json_recording(4000, 400.0),
            "application/json",
            "?operator_id=op1",
        )
        .await;
    let r = app
        .assess(serde_json::json!({"recording_id": id, "exposure": {"daily_exposure_h": 4}}))
        .await;
    assert_eq!(r.status(), 202);
    let location = location(&r);
    let queued: serde_json::Value = r.json().await.unwrap();
    assert_eq!(
        location,
        format!("/api/v1/assessments/{}", queued["id"].as_str().unwrap())
    );
    assert!(["queued", "running"].contains(&queued["status"].as_str().unwrap()));
    let aid = queued["id"].as_str().unwrap().to_owned();
    let done = app.wait_finished(&aid).await;
    assert_eq!(done["status"], "done", "{done}");
    assert_eq!(done["progress"], 1.0);
    assert!(done["report"].is_object());
    assert_eq!(
        app.store.result_count(&aid.parse().unwrap()).await.unwrap(),
        1
    );

    let s: serde_json::Value = app
        .get(&format!(
            "/api/v1/assessments/{aid}/series/seat_z?max_points=100"
        ))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let n = s["values"].as_array().unwrap().len();
    assert!((50..=100).contains(&n), "{n} points");
    assert_eq!(s["t_s"].as_array().unwrap().len(), n);
    problem(
        app.get(&format!("/api/v1/assessments/{aid}/series/nonsense"))
            .send()
            .await
            .unwrap(),
        404,
    )
    .await;

    let svg = app
        .get(&format!(
            "/api/v1/assessments/{aid}/plots/seat_acceleration.svg"
        ))
        .send()
        .await
        .unwrap();
    assert_eq!(svg.status(), 200);
    assert_eq!(svg.headers().get("content-type").unwrap(), "image/svg+xml");
    assert!(svg.text().await.unwrap().starts_with("<svg"));

    let list: serde_json::Value = app
        .get_json("/api/v1/assessments?status=done&operator_id=op1")
        .await;
    assert_eq!(list["items"][0]["id"], aid.as_str());
    let none: serde_json::Value = app
        .get_json("/api/v1/assessments?status=done&operator_id=someone-else")
        .await;
    assert_eq!(none["items"].as_array().unwrap().len(), 0);

    let metrics = app
        .client
        .get(app.url("/metrics"))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert!(
        metrics.contains("spinedose_jobs{state=\"done\"} 1"),
        "{metrics}"
    );
    assert!(
        metrics.contains("http_request_duration_seconds_bucket"),
        "{metrics}"
    );
    assert!(
        metrics.contains("route=\"/api/v1/assessments/{id}\""),
        "{metrics}"
    );
    app.stop().await;
}

/// A byte of the stored samples flipped on disk: the assessment fails with `corrupt_samples` naming the
/// chunk (it is not retried, and no figures are computed from wrong samples); the server keeps serving.
#[tokio::test]
async fn a_corrupt_stored_chunk_fails_the_job_naming_the_chunk() {
    let app = spawn_app().await;
    // 100 000 samples at 400 Hz: chunks of 65 536, so byte 900 000 lies in chunk 1 (65 536 × 12 = 786 432).
    let id = app
        .upload_ok(json_recording(100_000, 400.0), "application/json", "")
        .await;
    let blob = app
        .data_dir
        .path()
        .join("blobs")
        .join("recordings")
        .join(&id);
    let mut bytes = std::fs::read(&blob).expect("the recording's object in the blob directory");
    assert_eq!(bytes.len(), 100_000 * 12, "f32 x, y, z per sample");
    bytes[900_000] ^= 0x40;
    std::fs::write(&blob, &bytes).unwrap();

    let r = app.assess(serde_json::json!({"recording_id": id})).await;
    assert_eq!(r.status(), 202);
    let aid = r.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let failed = app.wait_finished(&aid).await;
    assert_eq!(failed["status"], "failed", "{failed}");
    assert_eq!(failed["attempts"], 1, "a checksum failure is not retried");
    assert_eq!(failed["error"]["code"], "corrupt_samples", "{failed}");
    let detail = failed["error"]["detail"].as_str().unwrap();
    assert!(detail.contains("chunk 1"), "{detail}");
    assert!(failed["report"].is_null());
    assert_eq!(
        app.store.result_count(&aid.parse().unwrap()).await.unwrap(),
        0
    );
    let health = app.get("/api/v1/recordings").send().await.unwrap();
    assert_eq!(health.status(), 200);
    app.stop().await;
}

/// `POST /api/v1/assessments` with an `Idempotency-Key`.
async fn submit_with_key(
    app: &crate::helpers::TestApp,
    key: &str,
    body: &serde_json::Value,
) -> reqwest::Response {
    app.post("/api/v1/assessments")
        .header("idempotency-key", key)
        .json(body)
        .send()
        .await
        .expect("request sent")
}

#[tokio::test]
async fn a_retried_submission_with_an_idempotency_key_returns_the_first_assessment() {
    let app = spawn_app().await;
    let rec = app
        .upload_ok(json_recording(4000, 400.0), "application/json", "")
        .await;
    let body = serde_json::json!({"recording_id": rec, "exposure": {"daily_exposure_h": 6}});
    let first = submit_with_key(&app, "gw-17/batch-0042", &body).await;
    assert_eq!(first.status(), 202);
    assert!(first.headers().get("idempotent-replayed").is_none());
    let first_location = location(&first);
    let first: serde_json::Value = first.json().await.unwrap();

    // Eight concurrent retries (a gateway retrying blindly) all get the first assessment.
    let retries = futures_util::future::join_all(
        (0..8).map(|_| submit_with_key(&app, "gw-17/batch-0042", &body)),
    )
    .await;
    for r in retries {
        assert_eq!(r.status(), 202);
        assert_eq!(r.headers()["idempotent-replayed"], "true");
        assert_eq!(location(&r), first_location);
    }
    // The defaults spelled out are the same request.
    let spelled = serde_json::json!({"recording_id": rec,
        "exposure": {"daily_exposure_h": 6.0, "days_per_year": 240, "age_start_years": 20, "exposure_years": 45},
        "options": {"integrator": "rk4"}});
    let same: serde_json::Value = submit_with_key(&app, "gw-17/batch-0042", &spelled)
        .await
        .json()
        .await
        .unwrap();
    assert_eq!(same["id"], first["id"]);
    let listed = app
        .get_json(&format!("/api/v1/assessments?recording_id={rec}"))
        .await;
    assert_eq!(listed["items"].as_array().unwrap().len(), 1, "{listed}");

    // The same key with another request is refused; the first assessment is untouched.
    let other = serde_json::json!({"recording_id": rec, "exposure": {"daily_exposure_h": 7}});
    let refused = submit_with_key(&app, "gw-17/batch-0042", &other).await;
    assert_eq!(
        problem(refused, 422).await["code"],
        "idempotency_key_reused"
    );
    let done = app.wait_finished(first["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "done");
    assert_eq!(done["report"]["exposure"]["daily_exposure_h"], 6.0);

    // A new key is a new assessment; keys belong to a tenant.
    let fresh: serde_json::Value = submit_with_key(&app, "gw-17/batch-0043", &body)
        .await
        .json()
        .await
        .unwrap();
    assert_ne!(fresh["id"], first["id"]);
    let (_, other_key) = app.store.create_key("other").await.unwrap();
    let theirs = app
        .client
        .post(app.url("/api/v1/assessments"))
        .bearer_auth(&other_key)
        .header("idempotency-key", "gw-17/batch-0042")
        .json(&body)
        .send()
        .await
        .unwrap();
    // Their tenant has no such recording: the key does not leak ours.
    assert_eq!(problem(theirs, 404).await["code"], "unknown_recording");

    // A malformed key is a 400 naming the header.
    for bad in ["", &"k".repeat(256), "clé"] {
        let r = app
            .post("/api/v1/assessments")
            .header("idempotency-key", bad.as_bytes())
            .json(&body)
            .send()
            .await
            .unwrap();
        let p = problem(r, 400).await;
        assert!(
            p["detail"].as_str().unwrap().contains("Idempotency-Key"),
            "{p}"
        );
    }
    app.stop().await;
}
