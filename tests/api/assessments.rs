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
