use crate::helpers::{json_recording, location, problem, spawn_app};
use crate::wav::pcm16_wav;

#[tokio::test]
async fn upload_stores_every_sample_and_returns_a_summary() {
    let app = spawn_app().await;
    // 150 000 samples: three chunk rows (64 Ki each), the last partial.
    let n = 150_000;
    let body = json_recording(n, 500.0);
    let r = app
        .upload(
            body.clone(),
            "application/json",
            "?operator_id=op7&vehicle_id=dozer-3",
        )
        .await;
    assert_eq!(r.status(), 201);
    let location = location(&r);
    let s: serde_json::Value = r.json().await.unwrap();
    assert_eq!(
        location,
        format!("/api/v1/recordings/{}", s["id"].as_str().unwrap())
    );
    assert_eq!(s["samples"], n);
    assert_eq!(s["sample_rate_hz"], 500.0);
    assert_eq!(s["duration_s"], 300.0);
    assert_eq!(s["operator_id"], "op7");
    // The mean of z is gravity plus the mean of 600 whole periods of a sine (0).
    assert!((s["detected_gravity_ms2"]["z"].as_f64().unwrap() - 9.80665).abs() < 1e-4);

    // Reassembled from chunks, the samples are the uploaded ones, bit for bit (as f32).
    let (recording, _) = app
        .store
        .load_recording(&s["id"].as_str().unwrap().parse().unwrap())
        .await
        .unwrap();
    let sent: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(recording.len(), n);
    for (axis, name) in [
        (spinedose_core::Axis::X, "x"),
        (spinedose_core::Axis::Y, "y"),
        (spinedose_core::Axis::Z, "z"),
    ] {
        let expected: Vec<f32> = sent[name]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap() as f32)
            .collect();
        assert_eq!(recording.axis(axis), expected.as_slice(), "axis {name}");
    }
    let got: serde_json::Value = app.get_json(&location).await;
    assert_eq!(got, s);
    app.stop().await;
}

#[tokio::test]
async fn idempotent_retry_returns_the_first_result_and_key_reuse_is_422() {
    let app = spawn_app().await;
    let body = json_recording(300, 100.0);
    let send = |body: String| {
        app.post("/api/v1/recordings")
            .header("content-type", "application/json")
            .header("idempotency-key", "upload-42")
            .body(body)
            .send()
    };
    let first = send(body.clone()).await.unwrap();
    assert_eq!(first.status(), 201);
    let first: serde_json::Value = first.json().await.unwrap();
    let again = send(body.clone()).await.unwrap();
    assert_eq!(again.status(), 200);
    let again: serde_json::Value = again.json().await.unwrap();
    assert_eq!(again, first);
    let list: serde_json::Value = app.get_json("/api/v1/recordings").await;
    assert_eq!(
        list["items"].as_array().unwrap().len(),
        1,
        "a retry stores nothing new"
    );
    let p = problem(send(json_recording(301, 100.0)).await.unwrap(), 422).await;
    assert_eq!(p["type"], "/problems/idempotency-key-reused");
    app.stop().await;
}

#[tokio::test]
async fn multipart_with_metadata_and_filtered_cursor_pages() {
    let app = spawn_app().await;
    for i in 0..5 {
        let form = reqwest::multipart::Form::new()
            .part(
                "metadata",
                reqwest::multipart::Part::text(
                    serde_json::json!({"operator_id": if i % 2 == 0 { "even" } else { "odd" }, "vehicle_id": format!("v{i}")})
                        .to_string(),
                ),
            )
            .part(
                "file",
                reqwest::multipart::Part::bytes(json_recording(100 + i, 100.0).into_bytes()).file_name("rec.json"),
            );
        let r = app
            .post("/api/v1/recordings")
            .multipart(form)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 201);
    }
    // Three "even" recordings, two per page: a page of 2 with a cursor, then a page of 1 without.
    let p1: serde_json::Value = app
        .get_json("/api/v1/recordings?operator_id=even&limit=2")
        .await;
    let items = p1["items"].as_array().unwrap();
    assert_eq!(items.len(), 2);
    assert!(items.iter().all(|r| r["operator_id"] == "even"));
    assert_eq!(items[0]["samples"], 104, "newest first");
    let cursor = p1["next_cursor"].as_str().unwrap();
    let p2: serde_json::Value = app
        .get(&format!(
            "/api/v1/recordings?operator_id=even&limit=2&cursor={cursor}"
        ))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(p2["items"].as_array().unwrap().len(), 1);
    assert_eq!(p2["items"][0]["samples"], 100);
    assert!(p2.get("next_cursor").is_none());
    app.stop().await;
}

#[tokio::test]
async fn delete_is_refused_while_assessments_exist() {
    let app = spawn_app().await;
    let keep = app
        .upload_ok(json_recording(200, 100.0), "application/json", "")
        .await;
    let drop = app
        .upload_ok(json_recording(201, 100.0), "application/json", "")
        .await;
    assert_eq!(
        app.assess(serde_json::json!({"recording_id": keep}))
            .await
            .status(),
        202
    );
    let r = app
        .client
        .delete(app.url(&format!("/api/v1/recordings/{keep}")))
        .bearer_auth(&app.api_key)
        .send()
        .await
        .unwrap();
    problem(r, 409).await;
    let r = app
        .client
        .delete(app.url(&format!("/api/v1/recordings/{drop}")))
        .bearer_auth(&app.api_key)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 204);
    problem(
        app.get(&format!("/api/v1/recordings/{drop}"))
            .send()
            .await
            .unwrap(),
        404,
    )
    .await;
    app.stop().await;
}

#[tokio::test]
async fn a_wav_upload_takes_its_rate_from_the_header_and_its_scale_from_the_query() {
    let app = spawn_app().await;
    let frames: Vec<[i16; 3]> = (0..1000i16).map(|i| [i, -i, 2 * i]).collect();
    let wav = pcm16_wav(250, &frames);

    let p = problem(app.upload(wav.clone(), "audio/wav", "").await, 422).await;
    assert_eq!(p["type"], "/problems/invalid-recording", "{p}");
    assert!(
        p["detail"].as_str().unwrap().contains("scale_ms2_per_unit"),
        "{p}"
    );

    let r = app
        .upload(
            wav.clone(),
            "audio/wav",
            "?scale_ms2_per_unit=0.001,0.002,0.004",
        )
        .await;
    assert_eq!(r.status(), 201);
    let s: serde_json::Value = r.json().await.unwrap();
    assert_eq!(s["format"], "wav");
    // Whoever holds the file can check that the recording is it.
    use sha2::{Digest, Sha256};
    assert_eq!(s["content_sha256"], hex::encode(Sha256::digest(&wav)));
    assert_eq!(s["sample_rate_hz"], 250.0);
    assert_eq!(s["samples"], 1000);
    let (recording, _) = app
        .store
        .load_recording(&s["id"].as_str().unwrap().parse().unwrap())
        .await
        .unwrap();
    for (k, f) in frames.iter().enumerate() {
        let expected = [
            f64::from(f[0]) * 0.001,
            f64::from(f[1]) * 0.002,
            f64::from(f[2]) * 0.004,
        ];
        for (axis, e) in spinedose_core::Axis::ALL.iter().zip(expected) {
            let got = f64::from(recording.axis(*axis)[k]);
            assert!(
                (got - e).abs() <= 1e-6 * e.abs().max(1.0),
                "sample {k} {axis}: {got} vs {e}"
            );
        }
    }

    // The same samples stored as z, x, y and named so by `channels`: the same recording.
    let turned: Vec<[i16; 3]> = frames.iter().map(|f| [f[2], f[0], f[1]]).collect();
    let r = app
        .upload(
            pcm16_wav(250, &turned),
            "audio/wav",
            "?scale_ms2_per_unit=0.004,0.001,0.002&channels=z,x,y",
        )
        .await;
    assert_eq!(r.status(), 201);
    let t: serde_json::Value = r.json().await.unwrap();
    assert_eq!(
        t["source"]["columns"],
        serde_json::json!(["ch2", "ch3", "ch1"])
    );
    let (same, _) = app
        .store
        .load_recording(&t["id"].as_str().unwrap().parse().unwrap())
        .await
        .unwrap();
    for axis in spinedose_core::Axis::ALL {
        assert_eq!(same.axis(axis), recording.axis(axis), "{axis}");
    }
    // A list that does not fit the file, or does not parse, names the `channels` field.
    let p = problem(
        app.upload(
            pcm16_wav(250, &turned),
            "audio/wav",
            "?scale_ms2_per_unit=0.001&channels=z,x,y,-",
        )
        .await,
        422,
    )
    .await;
    assert_eq!(p["code"], "invalid_channels", "{p}");
    assert_eq!(p["field"], "channels", "{p}");
    let p = problem(
        app.upload(pcm16_wav(250, &turned), "audio/wav", "?channels=z,z,y")
            .await,
        400,
    )
    .await;
    assert_eq!(p["field"], "channels", "{p}");
    app.stop().await;
}
