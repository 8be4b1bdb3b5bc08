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

/// The MEMS example: g in its header (`x_g`, line 2, column 2) and its first comment (`units=g`).
const MEMS_G: &str = include_str!("../fixtures/mems_logger_400Hz_g_iso8601.csv");

#[tokio::test]
async fn units_that_contradict_the_file_are_a_located_422_unless_overridden() {
    let app = spawn_app().await;
    let p = problem(app.upload(MEMS_G, "text/csv", "?units=m/s2").await, 422).await;
    assert_eq!(p["code"], "units_conflict");
    assert_eq!(
        (p["line"].as_u64(), p["column"].as_u64()),
        (Some(2), Some(2))
    );
    assert_eq!(p["field"], "x_g");
    let detail = p["detail"].as_str().unwrap();
    assert!(
        detail.contains("m/s^2") && detail.contains("says g"),
        "{detail}"
    );
    // Nothing was stored by the refusal.
    let list = app.get_json("/api/v1/recordings").await;
    assert_eq!(list["items"].as_array().unwrap().len(), 0);
    // The file's own units, and the override with its warning.
    let r = app.upload(MEMS_G, "text/csv", "").await;
    assert_eq!(r.status(), 201);
    let as_file: serde_json::Value = r.json().await.unwrap();
    let r = app
        .upload(MEMS_G, "text/csv", "?units=m/s2&units_override=true")
        .await;
    assert_eq!(r.status(), 201);
    let forced: serde_json::Value = r.json().await.unwrap();
    assert!(
        forced["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w["code"] == "units_overridden"),
        "{forced}"
    );
    // The detected gravity (z mean) of the file read in g is 9.80665 times the one read as m/s².
    let z = |s: &serde_json::Value| s["detected_gravity_ms2"]["z"].as_f64().unwrap();
    let ratio = z(&as_file) / z(&forced);
    assert!((ratio - 9.80665).abs() < 1e-4, "{ratio}");
    app.stop().await;
}

#[tokio::test]
async fn unknown_query_parameters_and_two_scenarios_are_named() {
    let app = spawn_app().await;
    // `from` is a filter of the days, not of the assessment list.
    let p = problem(
        app.get("/api/v1/assessments?from=2026-01-01")
            .send()
            .await
            .unwrap(),
        400,
    )
    .await;
    assert_eq!(p["code"], "unknown_parameter");
    assert_eq!(p["field"], "from");
    assert!(p["detail"].as_str().unwrap().contains("cursor"), "{p}");
    // A route that takes none says so; a documented one still works.
    let p = problem(
        app.get("/api/v1/recordings/x?verbose=1")
            .send()
            .await
            .unwrap(),
        400,
    )
    .await;
    assert_eq!(p["field"], "verbose");
    let r = app
        .get("/api/v1/assessments?limit=5&kind=scenario")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    // A what-if naming two scenarios is refused by its rule, not as malformed JSON.
    let rec = app
        .upload_ok(json_recording(4000, 400.0), "application/json", "")
        .await;
    let a: serde_json::Value = app
        .assess(serde_json::json!({"recording_id": rec}))
        .await
        .json()
        .await
        .unwrap();
    let id = a["id"].as_str().unwrap().to_owned();
    app.wait_finished(&id).await;
    let r = app
        .post(&format!("/api/v1/assessments/{id}/what-if"))
        .json(&serde_json::json!({"daily_exposure_h": 2, "body_mass_kg": 90}))
        .send()
        .await
        .unwrap();
    let p = problem(r, 422).await;
    assert_eq!(p["code"], "invalid_body");
    let detail = p["detail"].as_str().unwrap();
    assert!(
        detail.contains("exactly one of") && detail.contains("daily_exposure_h and body_mass_kg"),
        "{detail}"
    );
    app.stop().await;
}

#[tokio::test]
async fn one_idempotency_key_rule_and_no_silent_part_or_label() {
    let app = spawn_app().await;
    let body = json_recording(400, 200.0);
    // The assessments' rule on uploads too: 1–255 visible ASCII, else 400 (nothing stored).
    for key in ["", &"k".repeat(256), "clé"] {
        let r = app
            .post("/api/v1/recordings")
            .header("content-type", "application/json")
            .header("idempotency-key", key.as_bytes())
            .body(body.clone())
            .send()
            .await
            .unwrap();
        let p = problem(r, 400).await;
        assert!(p["detail"].as_str().unwrap().contains("1 to 255"), "{p}");
    }
    assert_eq!(
        app.get_json("/api/v1/recordings").await["items"]
            .as_array()
            .unwrap()
            .len(),
        0
    );
    // Bytes that are not UTF-8 once percent-decoded are refused naming the parameter, not stored as U+FFFD.
    let p = problem(
        app.upload(body.clone(), "application/json", "?vehicle_id=a%FFb")
            .await,
        400,
    )
    .await;
    assert_eq!(p["field"], "vehicle_id");
    // A second `file` part, a second `metadata` part, a label given twice differently: each refused.
    let part = |text: &str| reqwest::multipart::Part::text(text.to_owned());
    let file = || reqwest::multipart::Part::bytes(body.clone().into_bytes()).file_name("r.json");
    let cases = [
        (
            reqwest::multipart::Form::new()
                .part("file", file())
                .part("file", file()),
            "",
            "file",
        ),
        (
            reqwest::multipart::Form::new()
                .part("metadata", part(r#"{"vehicle_id": "a"}"#))
                .part("metadata", part(r#"{"vehicle_id": "b"}"#))
                .part("file", file()),
            "",
            "metadata",
        ),
        (
            reqwest::multipart::Form::new()
                .part("metadata", part(r#"{"operator_id": "op-a"}"#))
                .part("file", file()),
            "?operator_id=op-b",
            "operator_id",
        ),
    ];
    for (form, query, field) in cases {
        let r = app
            .post(&format!("/api/v1/recordings{query}"))
            .multipart(form)
            .send()
            .await
            .unwrap();
        let p = problem(r, 422).await;
        assert_eq!(p["field"], field, "{p}");
    }
    assert_eq!(
        app.get_json("/api/v1/recordings").await["items"]
            .as_array()
            .unwrap()
            .len(),
        0
    );
    app.stop().await;
}
