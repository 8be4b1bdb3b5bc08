use crate::helpers::{json_recording, problem, spawn_app};

#[tokio::test]
async fn missing_or_wrong_key_is_401_problem() {
    let app = spawn_app().await;
    let r = app
        .client
        .get(app.url("/api/v1/recordings"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.headers().get("www-authenticate").unwrap(), "Bearer");
    problem(r, 401).await;
    let r = app
        .client
        .get(app.url("/api/v1/recordings"))
        .bearer_auth("sd_not-a-key")
        .send()
        .await
        .unwrap();
    let p = problem(r, 401).await;
    assert_eq!(p["instance"], "/api/v1/recordings");
    app.stop().await;
}

#[tokio::test]
async fn initial_key_file_is_private_and_holds_the_key() {
    let app = spawn_app().await;
    let path = app.data_dir.path().join("initial-api-key");
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.trim(), app.api_key);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        assert_eq!(
            std::fs::metadata(&path).unwrap().permissions().mode() & 0o777,
            0o600
        );
    }
    app.stop().await;
}

#[tokio::test]
async fn revoked_key_is_refused() {
    let app = spawn_app().await;
    let (info, key) = app.store.create_key("acme").await.unwrap();
    let ok = app
        .client
        .get(app.url("/api/v1/recordings"))
        .bearer_auth(&key)
        .send()
        .await
        .unwrap();
    assert_eq!(ok.status(), 200);
    assert!(app.store.revoke_key(&info.id).await.unwrap());
    let r = app
        .client
        .get(app.url("/api/v1/recordings"))
        .bearer_auth(&key)
        .send()
        .await
        .unwrap();
    problem(r, 401).await;
    app.stop().await;
}

#[tokio::test]
async fn another_tenant_sees_404_for_recordings_and_assessments() {
    let app = spawn_app().await;
    let id = app
        .upload_ok(json_recording(200, 100.0), "application/json", "")
        .await;
    let r = app.assess(serde_json::json!({"recording_id": id})).await;
    assert_eq!(r.status(), 202);
    let assessment: serde_json::Value = r.json().await.unwrap();
    let aid = assessment["id"].as_str().unwrap().to_owned();

    let (_, other) = app.store.create_key("other").await.unwrap();
    for path in [
        format!("/api/v1/recordings/{id}"),
        format!("/api/v1/assessments/{aid}"),
        format!("/api/v1/assessments/{aid}/series/seat_z"),
        format!("/api/v1/assessments/{aid}/plots/seat_acceleration.svg"),
    ] {
        let r = app
            .client
            .get(app.url(&path))
            .bearer_auth(&other)
            .send()
            .await
            .unwrap();
        problem(r, 404).await;
    }
    let r = app
        .client
        .delete(app.url(&format!("/api/v1/recordings/{id}")))
        .bearer_auth(&other)
        .send()
        .await
        .unwrap();
    problem(r, 404).await;
    // Nor can it assess the first tenant's recording.
    let r = app
        .client
        .post(app.url("/api/v1/assessments"))
        .bearer_auth(&other)
        .json(&serde_json::json!({"recording_id": id}))
        .send()
        .await
        .unwrap();
    problem(r, 404).await;
    // Its lists are empty.
    let list: serde_json::Value = app
        .client
        .get(app.url("/api/v1/recordings"))
        .bearer_auth(&other)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(list["items"].as_array().unwrap().len(), 0);
    app.stop().await;
}
