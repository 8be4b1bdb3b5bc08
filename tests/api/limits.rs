//! Every input bounded (issue 18): labels, the multipart metadata part, JSON bodies, query values, and the
//! errors raised before the application (400, 414, 431), each a problem+json with a `code`.

use crate::helpers::{json_recording, problem, spawn_app};
use std::time::Duration;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

/// Sends `request` as raw bytes and returns the whole answer (the server closes the connection).
async fn raw(address: &str, request: &[u8]) -> String {
    let mut s = TcpStream::connect(address.trim_start_matches("http://"))
        .await
        .unwrap();
    s.write_all(request).await.unwrap();
    let mut out = Vec::new();
    let _ = tokio::time::timeout(Duration::from_secs(10), s.read_to_end(&mut out)).await;
    String::from_utf8_lossy(&out).into_owned()
}

/// The status and problem document of a raw answer, checking it is problem+json.
fn raw_problem(answer: &str) -> (u16, serde_json::Value) {
    let (head, body) = answer.split_once("\r\n\r\n").expect("a head and a body");
    let status: u16 = head[9..12].parse().unwrap();
    assert!(
        head.to_ascii_lowercase()
            .contains("content-type: application/problem+json"),
        "{head}"
    );
    let p: serde_json::Value = serde_json::from_str(body).expect("a JSON body");
    assert_eq!(p["status"], status);
    (status, p)
}

#[tokio::test]
async fn errors_raised_before_the_router_are_problems() {
    let app = spawn_app().await;
    // A control character in Content-Type: hyper refuses the head.
    let answer = raw(
        &app.address,
        b"GET /api/v1/recordings HTTP/1.1\r\nHost: x\r\nContent-Type: text/\x01csv\r\n\r\n",
    )
    .await;
    let (status, p) = raw_problem(&answer);
    assert_eq!(
        (status, p["code"].as_str()),
        (400, Some("malformed_request"))
    );
    // More than 100 headers: hyper's 431.
    let mut many = String::from("GET /healthz HTTP/1.1\r\nHost: x\r\n");
    for i in 0..120 {
        many.push_str(&format!("x-h{i}: v\r\n"));
    }
    many.push_str("\r\n");
    let (status, p) = raw_problem(&raw(&app.address, many.as_bytes()).await);
    assert_eq!(
        (status, p["code"].as_str()),
        (431, Some("headers_too_large"))
    );
    // A 70 KiB target: hyper's 414.
    let long = format!("GET /{} HTTP/1.1\r\nHost: x\r\n\r\n", "a".repeat(70 * 1024));
    let (status, p) = raw_problem(&raw(&app.address, long.as_bytes()).await);
    assert_eq!((status, p["code"].as_str()), (414, Some("uri_too_long")));
    // A 10 KiB query string and 40 KiB in a few headers: the router's own 414 and 431.
    let r = app
        .get(&format!(
            "/api/v1/recordings?vehicle_id={}",
            "v".repeat(10 * 1024)
        ))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(r, 414).await["code"], "uri_too_long");
    let r = app
        .get("/api/v1/recordings")
        .header("x-big", "b".repeat(40 * 1024))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(r, 431).await["code"], "headers_too_large");
    // Unknown route and wrong method.
    let r = app.get("/api/v1/nowhere").send().await.unwrap();
    assert_eq!(problem(r, 404).await["code"], "not_found");
    let r = app
        .client
        .put(app.url("/api/v1/recordings"))
        .bearer_auth(&app.api_key)
        .send()
        .await
        .unwrap();
    assert!(r.headers().contains_key("allow"));
    assert_eq!(problem(r, 405).await["code"], "method_not_allowed");
    // The server still serves.
    app.upload_ok(json_recording(100, 100.0), "application/json", "")
        .await;
    app.stop().await;
}

#[tokio::test]
async fn labels_are_bounded_and_named() {
    let app = spawn_app().await;
    let body = json_recording(100, 100.0);
    let long = "o".repeat(201);
    let p = problem(
        app.upload(
            body.clone(),
            "application/json",
            &format!("?operator_id={long}"),
        )
        .await,
        422,
    )
    .await;
    assert_eq!(
        (p["code"].as_str(), p["field"].as_str()),
        (Some("invalid_label"), Some("operator_id"))
    );
    assert!(p["detail"].as_str().unwrap().contains("200"), "{p}");
    let p = problem(
        app.upload(body.clone(), "application/json", "?vehicle_id=loader%013")
            .await,
        422,
    )
    .await;
    assert_eq!(p["field"], "vehicle_id");
    // 200 characters is the limit, not beyond it.
    let at_limit = "v".repeat(200);
    app.upload_ok(
        body.clone(),
        "application/json",
        &format!("?vehicle_id={at_limit}"),
    )
    .await;
    // In the metadata part too.
    let form = reqwest::multipart::Form::new()
        .part(
            "metadata",
            reqwest::multipart::Part::text(
                serde_json::json!({"measured_at": "2026-01-01\u{7}"}).to_string(),
            ),
        )
        .part(
            "file",
            reqwest::multipart::Part::bytes(body.clone().into_bytes()).file_name("r.json"),
        );
    let r = app
        .post("/api/v1/recordings")
        .multipart(form)
        .send()
        .await
        .unwrap();
    assert_eq!(problem(r, 422).await["field"], "measured_at");
    // And in the list filters.
    let r = app
        .get(&format!("/api/v1/assessments?operator_id={long}"))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(r, 422).await["field"], "operator_id");
    app.stop().await;
}

#[tokio::test]
async fn the_metadata_part_and_json_bodies_are_bounded_with_the_real_limit() {
    let app = spawn_app().await;
    // A 200 KB operator_id in the metadata part: refused at 64 KiB, before it is parsed or stored.
    let huge = serde_json::json!({"operator_id": "o".repeat(200_000)}).to_string();
    let form = reqwest::multipart::Form::new()
        .part("metadata", reqwest::multipart::Part::text(huge))
        .part(
            "file",
            reqwest::multipart::Part::bytes(json_recording(100, 100.0).into_bytes())
                .file_name("r.json"),
        );
    let r = app
        .post("/api/v1/recordings")
        .multipart(form)
        .send()
        .await
        .unwrap();
    let p = problem(r, 413).await;
    assert_eq!(p["code"], "payload_too_large");
    assert_eq!(
        p["detail"],
        "the multipart metadata part exceeds the limit of 64 KiB"
    );
    let r = app
        .post("/api/v1/assessments")
        .header("content-type", "application/json")
        .body(format!(
            r#"{{"recording_id": "{}"}}"#,
            "x".repeat(70 * 1024)
        ))
        .send()
        .await
        .unwrap();
    let p = problem(r, 413).await;
    assert_eq!(p["detail"], "the JSON body exceeds the limit of 64 KiB");
    // A body is an object: serde would take a struct from an array of its fields.
    let r = app
        .post("/api/v1/operators")
        .header("content-type", "application/json")
        .body(r#"["op-1", null]"#)
        .send()
        .await
        .unwrap();
    assert_eq!(problem(r, 422).await["code"], "invalid_body");
    app.stop().await;
}

#[tokio::test]
async fn query_values_outside_the_declared_ranges_are_400() {
    let app = spawn_app().await;
    for bad in ["0", "501", "2147483648", "-1", "1e3", "ten"] {
        let r = app
            .get(&format!("/api/v1/recordings?limit={bad}"))
            .send()
            .await
            .unwrap();
        let p = problem(r, 400).await;
        assert_eq!(
            (p["code"].as_str(), p["field"].as_str()),
            (Some("invalid_query"), Some("limit")),
            "{bad}: {p}"
        );
    }
    for path in [
        "/api/v1/assessments?limit=0",
        "/api/v1/operators?limit=100000",
    ] {
        let r = app.get(path).send().await.unwrap();
        assert_eq!(problem(r, 400).await["field"], "limit", "{path}");
    }
    let ok = app
        .get("/api/v1/recordings?limit=500")
        .send()
        .await
        .unwrap();
    assert_eq!(ok.status(), 200);
    // max_points 2..=10000; the assessment need not exist for the query to be refused first.
    for bad in ["1", "10001", "18446744073709551616"] {
        let r = app
            .get(&format!(
                "/api/v1/assessments/0190a8c4-0000-7000-8000-000000000000/series/seat_z?max_points={bad}"
            ))
            .send()
            .await
            .unwrap();
        assert_eq!(problem(r, 400).await["field"], "max_points", "{bad}");
    }
    // An upload format outside the declared enum.
    let r = app
        .upload(json_recording(100, 100.0), "application/json", "?format=@")
        .await;
    assert_eq!(problem(r, 400).await["field"], "format");
    app.stop().await;
}

#[tokio::test]
async fn an_age_below_the_start_of_exposure_is_422() {
    let app = spawn_app().await;
    let id = app
        .upload_ok(json_recording(200, 100.0), "application/json", "")
        .await;
    let r = app
        .assess(serde_json::json!({"recording_id": id,
            "exposure": {"age_start_years": 25}, "subject": {"age_years": 22}}))
        .await;
    let p = problem(r, 422).await;
    assert_eq!(
        (p["code"].as_str(), p["field"].as_str()),
        (Some("invalid_input"), Some("subject.age_years"))
    );
    assert!(p["detail"].as_str().unwrap().contains("25"), "{p}");
    let r = app
        .assess(serde_json::json!({"recording_id": id,
            "exposure": {"age_start_years": 25}, "subject": {"age_years": 25}}))
        .await;
    assert_eq!(r.status(), 202);
    app.stop().await;
}
