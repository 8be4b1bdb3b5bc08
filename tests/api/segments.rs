//! Appendable recordings: a recording sent in numbered segments (some repeating the header, some gzip,
//! some sent twice) holds, once closed, exactly the samples of the same bytes sent in one piece, and its
//! report is the one-piece upload's figure for figure. Repeats, conflicts, gaps, seams that do not
//! continue and headers that change are refused as the contract says.

use crate::helpers::{TestApp, problem, spawn_app, spawn_app_with};
use sha2::{Digest, Sha256};
use std::io::Write;
use std::time::Duration;

/// `rows` rows of `t,x,y,z` at 1 kHz: vibration on every axis and a shock every 2.5 s on z.
fn csv_day(rows: usize) -> String {
    let mut out = String::from("# seat pad, 1 kHz\nt,x,y,z\n");
    for k in 0..rows {
        let t = k as f64 / 1000.0;
        let tau = 2.0 * std::f64::consts::PI * t;
        let shock = if k % 2500 < 40 {
            12.0 * (std::f64::consts::PI * (k % 2500) as f64 / 40.0).sin()
        } else {
            0.0
        };
        let x = 0.4 * (tau * 1.3).sin();
        let y = 0.3 * (tau * 2.1).cos();
        let z = 9.80665 + 0.9 * (tau * 4.0).sin() + shock;
        out.push_str(&format!("{t:.3},{x:.6},{y:.6},{z:.6}\n"));
    }
    out
}

/// The file cut at line boundaries into segments of 300 to 4 300 rows (a fixed pseudo-random sequence);
/// every segment but the first holds only data rows.
fn cut(file: &str) -> Vec<String> {
    let lines: Vec<&str> = file.lines().collect();
    let mut segments = Vec::new();
    let (mut start, mut state) = (0usize, 12345u64);
    while start < lines.len() {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let len = 300 + (state >> 33) as usize % 4000;
        let end = (start + len).min(lines.len());
        let mut s = lines[start..end].join("\n");
        s.push('\n');
        segments.push(s);
        start = end;
    }
    segments
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

async fn put_segment(
    app: &TestApp,
    id: &str,
    seq: usize,
    body: Vec<u8>,
    encoding: Option<&str>,
) -> reqwest::Response {
    let mut r = app
        .client
        .put(app.url(&format!("/api/v1/recordings/{id}/segments/{seq}")))
        .bearer_auth(&app.api_key)
        .header("content-type", "text/csv");
    if let Some(e) = encoding {
        r = r.header("content-encoding", e);
    }
    r.body(body).send().await.unwrap()
}

async fn open(app: &TestApp, body: Vec<u8>, query: &str) -> serde_json::Value {
    let r = app
        .post(&format!("/api/v1/recordings?open=true{query}"))
        .header("content-type", "text/csv")
        .body(body)
        .send()
        .await
        .unwrap();
    let status = r.status();
    let json: serde_json::Value = r.json().await.unwrap();
    assert_eq!(status, 201, "{json}");
    json
}

async fn close(app: &TestApp, id: &str) -> reqwest::Response {
    app.post(&format!("/api/v1/recordings/{id}/close"))
        .send()
        .await
        .unwrap()
}

async fn report(app: &TestApp, recording_id: &str) -> serde_json::Value {
    let r = app
        .assess(serde_json::json!({
            "recording_id": recording_id,
            "exposure": {"daily_exposure_h": 8, "days_per_year": 220, "age_start_years": 25, "exposure_years": 30},
            "subject": {"body_mass_kg": 80},
        }))
        .await;
    assert_eq!(r.status(), 202);
    let id = r.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let done = app.wait_finished(&id).await;
    assert_eq!(done["status"], "done", "{done}");
    assert!(done["report"]["iso2631_1"].is_object(), "{done}");
    done["report"].clone()
}

async fn samples(app: &TestApp, id: &str) -> spinedose_core::Recording {
    app.store
        .load_recording(&id.parse().unwrap())
        .await
        .unwrap()
        .0
}

#[tokio::test]
async fn a_recording_sent_in_segments_is_the_file_sent_in_one_piece() {
    let app = spawn_app().await;
    let file = csv_day(40_000);
    let segments = cut(&file);
    assert!(segments.len() > 10, "{} segments", segments.len());
    let whole = app
        .upload_ok(file.clone(), "text/csv", "?operator_id=op-9")
        .await;

    let opened = open(&app, segments[0].clone().into_bytes(), "&operator_id=op-9").await;
    assert_eq!(opened["status"], "open");
    assert_eq!(opened["segments"], 1);
    let id = opened["id"].as_str().unwrap().to_owned();
    // While open: listed as open, not assessable.
    let listed = app.get_json("/api/v1/recordings").await;
    let mine = listed["items"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == id.as_str())
        .unwrap()
        .clone();
    assert_eq!(mine["status"], "open");
    let refused = app.assess(serde_json::json!({"recording_id": id})).await;
    assert_eq!(problem(refused, 409).await["code"], "recording_open");

    let header = "t,x,y,z\n";
    for (seq, segment) in segments.iter().enumerate().skip(1) {
        // Every third segment repeats the header, every fourth is gzip, every fifth is sent twice.
        let body = if seq % 3 == 0 {
            format!("{header}{segment}")
        } else {
            segment.clone()
        }
        .into_bytes();
        let (sent, encoding) = if seq % 4 == 0 {
            (gzip(&body), Some("gzip"))
        } else {
            (body.clone(), None)
        };
        let r = put_segment(&app, &id, seq, sent.clone(), encoding).await;
        let status = r.status();
        let json: serde_json::Value = r.json().await.unwrap();
        assert_eq!(status, 201, "segment {seq}: {json}");
        assert_eq!(json["segments"], seq + 1);
        if seq % 5 == 0 {
            // The retry of a stored segment (compressed or not, the bytes are the same) is a 200.
            let again = put_segment(&app, &id, seq, body, None).await;
            assert_eq!(again.status(), 200);
        }
    }
    let closed = close(&app, &id).await;
    assert_eq!(closed.status(), 200);
    let closed: serde_json::Value = closed.json().await.unwrap();
    assert_eq!(closed["status"], "complete");
    let one = app.get_json(&format!("/api/v1/recordings/{whole}")).await;
    for field in [
        "samples",
        "sample_rate_hz",
        "duration_s",
        "detected_gravity_ms2",
        "source",
        "warnings",
        "format",
        "units",
    ] {
        assert_eq!(closed[field], one[field], "{field}");
    }
    // The joined document is the file: its hash is the file's.
    assert_eq!(
        closed["content_sha256"],
        hex::encode(Sha256::digest(file.as_bytes()))
    );
    assert_eq!(closed["content_sha256"], one["content_sha256"]);
    let (a, b) = (samples(&app, &id).await, samples(&app, &whole).await);
    assert_eq!(a.len(), 40_000);
    for axis in spinedose_core::Axis::ALL {
        assert_eq!(a.axis(axis), b.axis(axis), "{axis:?}");
    }
    assert_eq!(report(&app, &id).await, report(&app, &whole).await);

    // Closed: a stored segment's retry is still recognised, a new one is refused, a close is a repeat.
    let retry = put_segment(&app, &id, 1, segments[1].clone().into_bytes(), None).await;
    assert_eq!(retry.status(), 200);
    let late = put_segment(
        &app,
        &id,
        segments.len(),
        b"40.000,0,0,9.8\n".to_vec(),
        None,
    )
    .await;
    assert_eq!(problem(late, 409).await["code"], "recording_not_open");
    assert_eq!(close(&app, &id).await.status(), 200);
    // The segments' bytes are gone from the blob store once the samples are stored.
    let left = app.data_dir.path().join("blobs/segments").join(&id);
    assert_eq!(std::fs::read_dir(&left).map_or(0, |d| d.count()), 0);
    app.stop().await;
}

#[tokio::test]
async fn segments_are_idempotent_in_order_and_continue_in_time() {
    let app = spawn_app().await;
    let file = csv_day(3000);
    let lines: Vec<&str> = file.lines().collect();
    // Lines 0-1 are the comment and header; rows 0..999 go in segment 0.
    let seg0 = format!("{}\n", lines[..1002].join("\n"));
    let id = open(&app, seg0.into_bytes(), "").await["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let seg1 = format!("{}\n", lines[1002..2002].join("\n"));
    assert_eq!(
        put_segment(&app, &id, 1, seg1.clone().into_bytes(), None)
            .await
            .status(),
        201
    );

    // Other bytes under a stored number.
    let other = format!("{}\n", lines[1003..2003].join("\n"));
    let p = problem(
        put_segment(&app, &id, 1, other.into_bytes(), None).await,
        409,
    )
    .await;
    assert_eq!(p["code"], "segment_conflict");
    assert_eq!(p["segment"], 1);
    // A gap in the numbers names the next one.
    let p = problem(
        put_segment(&app, &id, 5, b"2.000,0,0,9.8\n".to_vec(), None).await,
        409,
    )
    .await;
    assert_eq!(p["code"], "segment_out_of_order");
    assert_eq!(p["expected_seq"], 2);

    // A segment whose first stamp comes 5 ms (four missing samples) after the previous segment's last
    // (1.999 s): a gap at the segment's own line 2, after its repeated header.
    let mut skipped = String::from("t,x,y,z\n");
    for k in 0..1000 {
        skipped.push_str(&format!("{:.3},0,0,9.8\n", 2.004 + k as f64 / 1000.0));
    }
    let p = problem(
        put_segment(&app, &id, 2, skipped.into_bytes(), None).await,
        422,
    )
    .await;
    assert_eq!(p["code"], "timestamp_gap", "{p}");
    assert_eq!(p["segment"], 2);
    assert_eq!(p["line"], 2, "{p}");
    // A bad cell is located on the segment's own line and column.
    let bad = "2.000,0,0,9.8\n2.001,0,x,9.8\n";
    let p = problem(
        put_segment(&app, &id, 2, bad.as_bytes().to_vec(), None).await,
        422,
    )
    .await;
    assert_eq!(p["code"], "non_numeric_cell");
    assert_eq!(
        (p["line"].clone(), p["column"].clone()),
        (2.into(), 3.into()),
        "{p}"
    );
    // A header that is not the recording's.
    let renamed = "time,x,y,z\n2.000,0,0,9.8\n";
    let p = problem(
        put_segment(&app, &id, 2, renamed.as_bytes().to_vec(), None).await,
        422,
    )
    .await;
    assert_eq!(p["code"], "missing_columns", "{p}");
    // None of the refusals stored anything: segment 2 is still the next, and takes the right rows.
    let seg2 = format!("{}\n", lines[2002..].join("\n"));
    let r = put_segment(&app, &id, 2, seg2.into_bytes(), None).await;
    assert_eq!(r.status(), 201);
    let closed: serde_json::Value = close(&app, &id).await.json().await.unwrap();
    assert_eq!(closed["samples"], 3000);
    assert_eq!(closed["segments"], 3);
    assert_eq!(closed["sample_rate_hz"], 1000.0);
    app.stop().await;
}

/// A JSON document of `n` samples from sample `from` at `rate_hz`.
fn json_part(from: usize, n: usize, rate_hz: f64) -> (String, Vec<f64>) {
    let z: Vec<f64> = (from..from + n)
        .map(|k| 9.8 + (k as f64 * 0.07).sin())
        .collect();
    let zeros = vec![0.0; n];
    let doc = serde_json::json!({"sample_rate_hz": rate_hz, "x": zeros, "y": zeros, "z": z});
    (doc.to_string(), z)
}

#[tokio::test]
async fn json_segments_append_their_samples_at_one_rate() {
    let app = spawn_app().await;
    let r = app
        .post("/api/v1/recordings?open=true&format=json")
        .body(Vec::new())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    let id = r.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let mut expected = Vec::new();
    for seq in 1..=3 {
        let (doc, z) = json_part((seq - 1) * 700, 700, 200.0);
        expected.extend(z.iter().map(|&v| v as f32));
        assert_eq!(
            put_segment(&app, &id, seq, doc.into_bytes(), None)
                .await
                .status(),
            201
        );
    }
    let (other, _) = json_part(2100, 10, 100.0);
    let p = problem(
        put_segment(&app, &id, 4, other.into_bytes(), None).await,
        422,
    )
    .await;
    assert_eq!(p["code"], "sample_rate_mismatch");
    let closed: serde_json::Value = close(&app, &id).await.json().await.unwrap();
    assert_eq!(closed["samples"], 2100);
    assert_eq!(closed["duration_s"], 10.5);
    assert!(closed["content_sha256"].is_null());
    let rec = samples(&app, &id).await;
    assert_eq!(rec.axis(spinedose_core::Axis::Z), expected.as_slice());
    app.stop().await;
}

#[tokio::test]
async fn an_idle_recording_is_closed_by_the_server() {
    let app = spawn_app_with(|c| c.segment_idle_close_s = 0.5, None).await;
    let file = csv_day(2000);
    let id = open(&app, file.into_bytes(), "").await["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let mut status = serde_json::Value::Null;
    for _ in 0..100 {
        status = app.get_json(&format!("/api/v1/recordings/{id}")).await["status"].clone();
        if status == "complete" {
            break;
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    assert_eq!(status, "complete");
    assert_eq!(samples(&app, &id).await.len(), 2000);
    app.stop().await;
}

#[tokio::test]
async fn an_open_request_needs_a_format_and_a_segment_limit_holds() {
    let app = spawn_app_with(|c| c.max_segment_mb = 1, None).await;
    let r = app
        .post("/api/v1/recordings?open=true")
        .body(Vec::new())
        .send()
        .await
        .unwrap();
    assert_eq!(problem(r, 400).await["field"], "format");
    let id = open(&app, Vec::new(), "").await["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let big = csv_day(60_000).into_bytes();
    assert!(big.len() > 1024 * 1024);
    let p = problem(put_segment(&app, &id, 1, big, None).await, 413).await;
    assert_eq!(p["code"], "payload_too_large");
    let unknown = put_segment(
        &app,
        "00000000-0000-0000-0000-000000000000",
        0,
        Vec::new(),
        None,
    )
    .await;
    assert_eq!(problem(unknown, 404).await["code"], "unknown_recording");
    app.stop().await;
}

#[tokio::test]
async fn a_raw_recording_cannot_be_opened_without_its_rate() {
    let app = crate::helpers::spawn_app().await;
    let r = app
        .upload(
            Vec::<u8>::new(),
            "application/octet-stream",
            "?open=true&format=raw-f32le",
        )
        .await;
    let p = crate::helpers::problem(r, 422).await;
    assert_eq!(p["code"], "sample_rate_required");
    assert_eq!(p["field"], "sample_rate_hz");
    // Nothing was opened; with the rate it opens.
    assert_eq!(
        app.get_json("/api/v1/recordings").await["items"]
            .as_array()
            .unwrap()
            .len(),
        0
    );
    let r = app
        .upload(
            Vec::<u8>::new(),
            "application/octet-stream",
            "?open=true&format=raw-f32le&sample_rate_hz=400",
        )
        .await;
    assert_eq!(r.status(), 201);
    app.stop().await;
}
