use crate::helpers::{json_recording, problem, spawn_app, spawn_app_with};
use std::sync::Arc;

#[tokio::test]
async fn too_large_upload_is_413_problem() {
    let app = spawn_app_with(|c| c.max_upload_mb = 1, None).await;
    let body = json_recording(120_000, 1000.0); // ≈ 5 MB
    assert!(body.len() > 1024 * 1024);
    let p = problem(app.upload(body.clone(), "application/json", "").await, 413).await;
    assert_eq!(p["type"], "/problems/payload-too-large");
    // Without Content-Length (chunked), the streaming limit applies.
    let stream = futures_util::stream::iter(
        body.into_bytes()
            .chunks(64 * 1024)
            .map(|c| Ok::<_, std::io::Error>(c.to_vec()))
            .collect::<Vec<_>>(),
    );
    let r = app
        .upload(reqwest::Body::wrap_stream(stream), "application/json", "")
        .await;
    problem(r, 413).await;
    // The multipart route is limited as well.
    let form = reqwest::multipart::Form::new().part(
        "file",
        reqwest::multipart::Part::bytes(json_recording(120_000, 1000.0).into_bytes())
            .file_name("big.json"),
    );
    let r = app
        .post("/api/v1/recordings")
        .multipart(form)
        .send()
        .await
        .unwrap();
    problem(r, 413).await;
    // And the server still serves.
    app.upload_ok(json_recording(100, 100.0), "application/json", "")
        .await;
    app.stop().await;
}

#[tokio::test]
async fn unsupported_content_type_is_415() {
    let app = spawn_app().await;
    problem(app.upload("<xml/>", "application/xml", "").await, 415).await;
    app.stop().await;
}

#[tokio::test]
async fn unknown_route_and_bad_json_are_problems() {
    let app = spawn_app().await;
    problem(app.get("/api/v1/nothing-here").send().await.unwrap(), 404).await;
    let r = app
        .post("/api/v1/assessments")
        .header("content-type", "application/json")
        .body("{not json")
        .send()
        .await
        .unwrap();
    problem(r, 400).await;
    let r = app
        .assess(serde_json::json!({"recording_id": "x", "unknown_field": 1}))
        .await;
    problem(r, 422).await;
    app.stop().await;
}

#[tokio::test]
async fn out_of_range_exposure_is_422_naming_the_field() {
    let app = spawn_app().await;
    let id = app
        .upload_ok(json_recording(200, 100.0), "application/json", "")
        .await;
    let r = app
        .assess(serde_json::json!({"recording_id": id, "exposure": {"daily_exposure_h": 30}}))
        .await;
    let p = problem(r, 422).await;
    assert_eq!(p["field"], "exposure.daily_exposure_h");
    assert_eq!(p["code"], "invalid_input");
    let r = app
        .assess(serde_json::json!({"recording_id": id, "subject": {"body_mass_kg": 5}}))
        .await;
    let p = problem(r, 422).await;
    assert_eq!(p["field"], "subject.body_mass_kg");
    // A value of the wrong kind is refused by the schema, naming its path.
    let r = app
        .assess(serde_json::json!({"recording_id": id, "options": {"integrator": "euler"}}))
        .await;
    let p = problem(r, 422).await;
    assert_eq!(p["field"], "options.integrator");
    assert_eq!(p["code"], "invalid_body");
    app.stop().await;
}

#[tokio::test]
async fn full_queue_is_503_with_retry_after() {
    // No workers claim (the queue limit is 1 and the first job sits queued while workers are parked
    // by a computation that never gets to run: max_queued = 0 refuses at once).
    let app = spawn_app_with(|c| c.max_queued = 0, None).await;
    let id = app
        .upload_ok(json_recording(200, 100.0), "application/json", "")
        .await;
    let r = app.assess(serde_json::json!({"recording_id": id})).await;
    assert_eq!(r.headers().get("retry-after").unwrap(), "5");
    problem(r, 503).await;
    app.stop().await;
}

#[tokio::test]
async fn a_panicking_computation_fails_the_job_and_the_server_keeps_serving() {
    let compute: spinedose::jobs::worker::Compute =
        Arc::new(|_, _, _, _| panic!("boom in the worker"));
    let app = spawn_app_with(|_| {}, Some(compute)).await;
    let id = app
        .upload_ok(json_recording(200, 100.0), "application/json", "")
        .await;
    let r = app.assess(serde_json::json!({"recording_id": id})).await;
    let aid = r.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let v = app.wait_finished(&aid).await;
    assert_eq!(v["status"], "failed");
    assert_eq!(v["error"]["status"], 500);
    assert!(
        v["error"]["detail"]
            .as_str()
            .unwrap()
            .contains("boom in the worker")
    );
    assert_eq!(
        app.store.result_count(&aid.parse().unwrap()).await.unwrap(),
        0
    );
    assert_eq!(app.get("/healthz").send().await.unwrap().status(), 200);
    app.stop().await;
}

#[tokio::test]
async fn an_oversized_json_body_is_413_naming_the_limit() {
    let app = spawn_app().await;
    let big = format!(r#"{{"recording_id": "{}"}}"#, "x".repeat(3 * 1024 * 1024));
    let r = app
        .post("/api/v1/assessments")
        .header("content-type", "application/json")
        .body(big)
        .send()
        .await
        .unwrap();
    let p = problem(r, 413).await;
    assert_eq!(p["code"], "payload_too_large");
    assert!(p["detail"].as_str().unwrap().contains("64 KiB"), "{p}");
    app.stop().await;
}
