//! Uploads with `Content-Encoding: gzip` and `zstd`: the same recording and the same report as the plain
//! upload; a body that inflates past the limit is a 413, a corrupt one a 400, another coding a 415, and
//! none of those stores anything.

use crate::helpers::{TestApp, problem, spawn_app, spawn_app_with};
use std::io::Write;

const FIXTURE: &str = include_str!("../fixtures/seatpad_generic_1000Hz_ms2.csv");

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

fn zstd(bytes: &[u8]) -> Vec<u8> {
    zstd::encode_all(bytes, 3).unwrap()
}

async fn upload_encoded(
    app: &TestApp,
    body: Vec<u8>,
    content_type: &str,
    encoding: &str,
) -> reqwest::Response {
    app.post("/api/v1/recordings")
        .header("content-type", content_type)
        .header("content-encoding", encoding)
        .body(body)
        .send()
        .await
        .unwrap()
}

/// The recordings the tenant holds (the API's list).
async fn stored(app: &TestApp) -> usize {
    app.get_json("/api/v1/recordings").await["items"]
        .as_array()
        .unwrap()
        .len()
}

/// Files under the blob directory (a recording's samples are stored there before its row commits).
fn blob_files(app: &TestApp) -> usize {
    fn count(dir: &std::path::Path) -> usize {
        std::fs::read_dir(dir).map_or(0, |entries| {
            entries
                .flatten()
                .map(|e| {
                    let p = e.path();
                    if p.is_dir() { count(&p) } else { 1 }
                })
                .sum()
        })
    }
    count(&app.data_dir.path().join("blobs"))
}

/// The summary without what differs between two uploads of the same document.
fn figures(mut summary: serde_json::Value) -> serde_json::Value {
    let o = summary.as_object_mut().unwrap();
    o.remove("id");
    o.remove("created_at");
    summary
}

async fn assess(app: &TestApp, recording_id: &str) -> serde_json::Value {
    let r = app
        .assess(serde_json::json!({
            "recording_id": recording_id,
            "exposure": {"daily_exposure_h": 6, "days_per_year": 220, "age_start_years": 25, "exposure_years": 30},
            "subject": {"body_mass_kg": 82},
        }))
        .await;
    assert_eq!(r.status(), 202);
    let id = r.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let done = app.wait_finished(&id).await;
    assert_eq!(done["status"], "done", "{done}");
    done["report"].clone()
}

/// Every number in a JSON document, with its path (the report's figures, wherever they sit).
fn numbers(v: &serde_json::Value, path: String, out: &mut Vec<(String, f64)>) {
    match v {
        serde_json::Value::Number(n) => out.push((path, n.as_f64().unwrap())),
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                numbers(x, format!("{path}[{i}]"), out);
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                numbers(x, format!("{path}.{k}"), out);
            }
        }
        _ => {}
    }
}

#[tokio::test]
async fn gzip_and_zstd_uploads_decode_and_assess_as_the_plain_one() {
    let app = spawn_app().await;
    let plain = app.upload(FIXTURE, "text/csv", "?operator_id=op-17").await;
    assert_eq!(plain.status(), 201);
    let plain: serde_json::Value = plain.json().await.unwrap();
    // The fixture: 1 kHz, 69 030 bytes of `t,x,y,z` rows.
    assert_eq!(plain["sample_rate_hz"], 1000.0);
    let samples = FIXTURE.lines().count() as u64 - 1;
    assert_eq!(plain["samples"], samples);

    let gz = gzip(FIXTURE.as_bytes());
    let zs = zstd(FIXTURE.as_bytes());
    assert!(gz.len() < FIXTURE.len() / 2 && zs.len() < FIXTURE.len() / 2);
    let mut encoded = Vec::new();
    for (encoding, body) in [
        ("gzip", gz.clone()),
        ("x-gzip", gz.clone()),
        ("zstd", zs.clone()),
        ("identity", FIXTURE.as_bytes().to_vec()),
    ] {
        // Sent in 1000-byte pieces, so the decoders see members and frames split anywhere.
        let pieces: Vec<Result<Vec<u8>, std::io::Error>> =
            body.chunks(1000).map(|c| Ok(c.to_vec())).collect();
        let r = app
            .post("/api/v1/recordings?operator_id=op-17")
            .header("content-type", "text/csv")
            .header("content-encoding", encoding)
            .body(reqwest::Body::wrap_stream(futures_util::stream::iter(
                pieces,
            )))
            .send()
            .await
            .unwrap();
        let status = r.status();
        let summary: serde_json::Value = r.json().await.unwrap();
        assert_eq!(status, 201, "{encoding}: {summary}");
        assert_eq!(
            figures(summary.clone()),
            figures(plain.clone()),
            "{encoding}"
        );
        encoded.push((encoding, summary["id"].as_str().unwrap().to_owned()));
    }

    // The same report, figure by figure, for the plain, the gzip and the zstd upload.
    let reference = assess(&app, plain["id"].as_str().unwrap()).await;
    let mut expected = Vec::new();
    numbers(&reference, String::new(), &mut expected);
    assert!(expected.len() > 50, "a report holds many figures");
    assert!(reference["iso2631_5"]["s_ed_mpa"].as_f64().unwrap() > 0.0);
    for (encoding, id) in encoded.iter().filter(|(e, _)| ["gzip", "zstd"].contains(e)) {
        let report = assess(&app, id).await;
        let mut got = Vec::new();
        numbers(&report, String::new(), &mut got);
        assert_eq!(got.len(), expected.len(), "{encoding}");
        for ((path, a), (p, b)) in expected.iter().zip(&got) {
            assert_eq!(path, p, "{encoding}");
            assert_eq!(a.to_bits(), b.to_bits(), "{encoding}: {path}: {a} vs {b}");
        }
    }

    // A gzip file may hold several members (`cat a.gz b.gz`): the rows of both halves, in order.
    let cut = FIXTURE[..FIXTURE.len() / 2].rfind('\n').unwrap() + 1;
    let mut two_members = gzip(&FIXTURE.as_bytes()[..cut]);
    two_members.extend(gzip(&FIXTURE.as_bytes()[cut..]));
    let r = upload_encoded(&app, two_members, "text/csv", "gzip").await;
    assert_eq!(r.status(), 201);
    let summary: serde_json::Value = r.json().await.unwrap();
    assert_eq!(summary["samples"], samples);
    app.stop().await;
}

#[tokio::test]
async fn a_compressed_multipart_upload_is_decompressed_whole() {
    let app = spawn_app().await;
    let boundary = "spinedose-test-boundary";
    let body = format!(
        "--{boundary}\r\nContent-Disposition: form-data; name=\"metadata\"\r\nContent-Type: application/json\r\n\r\n\
         {{\"operator_id\": \"op-9\"}}\r\n\
         --{boundary}\r\nContent-Disposition: form-data; name=\"file\"; filename=\"day.csv\"\r\nContent-Type: text/csv\r\n\r\n\
         {FIXTURE}\r\n--{boundary}--\r\n"
    );
    let r = upload_encoded(
        &app,
        gzip(body.as_bytes()),
        &format!("multipart/form-data; boundary={boundary}"),
        "gzip",
    )
    .await;
    let status = r.status();
    let summary: serde_json::Value = r.json().await.unwrap();
    assert_eq!(status, 201, "{summary}");
    assert_eq!(summary["operator_id"], "op-9");
    assert_eq!(summary["file_name"], "day.csv");
    assert_eq!(summary["samples"], FIXTURE.lines().count() as u64 - 1);
    app.stop().await;
}

#[tokio::test]
async fn a_body_that_inflates_past_the_limit_is_413_and_stores_nothing() {
    let app = spawn_app_with(|c| c.max_upload_mb = 1, None).await;
    // 20 MB of zeros: about 20 KB of gzip, 2 KB of zstd, all of it far under the 1 MiB limit as sent.
    let zeros = vec![0u8; 20_000_000];
    let bombs = [("gzip", gzip(&zeros)), ("zstd", zstd(&zeros))];
    for (encoding, bomb) in &bombs {
        assert!(bomb.len() < 64 * 1024, "{encoding}: {}", bomb.len());
        let p = problem(
            upload_encoded(&app, bomb.clone(), "text/csv", encoding).await,
            413,
        )
        .await;
        assert_eq!(p["code"], "payload_too_large", "{encoding}");
        assert_eq!(p["detail"], "the upload exceeds the limit of 1 MiB");
    }
    // The same through multipart: the decompressed form is bounded as well.
    let boundary = "b0undary";
    let mut form = format!(
        "--{boundary}\r\nContent-Disposition: form-data; name=\"file\"; filename=\"z.csv\"\r\n\r\n"
    )
    .into_bytes();
    form.extend(&zeros);
    form.extend(format!("\r\n--{boundary}--\r\n").as_bytes());
    let p = problem(
        upload_encoded(
            &app,
            gzip(&form),
            &format!("multipart/form-data; boundary={boundary}"),
            "gzip",
        )
        .await,
        413,
    )
    .await;
    assert_eq!(p["code"], "payload_too_large");

    // A valid CSV just over the limit once decompressed is refused; one just under it is stored.
    let rows = |n: usize| {
        let mut csv = String::from("time_s,ax_m_s2,ay_m_s2,az_m_s2\n");
        for k in 0..n {
            csv.push_str(&format!(
                "{:.3},0.010000,0.020000,9.810000\n",
                k as f64 / 1000.0
            ));
        }
        csv
    };
    let over = rows(40_000);
    assert!(over.len() > 1024 * 1024, "{}", over.len());
    let p = problem(
        upload_encoded(&app, gzip(over.as_bytes()), "text/csv", "gzip").await,
        413,
    )
    .await;
    assert_eq!(p["code"], "payload_too_large");
    assert_eq!(stored(&app).await, 0);
    assert_eq!(blob_files(&app), 0);
    let under = rows(30_000);
    assert!(under.len() < 1024 * 1024, "{}", under.len());
    let r = upload_encoded(&app, gzip(under.as_bytes()), "text/csv", "gzip").await;
    assert_eq!(r.status(), 201);
    assert_eq!(stored(&app).await, 1);
    app.stop().await;
}

#[tokio::test]
async fn corrupt_compressed_data_is_400_invalid_encoding_and_stores_nothing() {
    let app = spawn_app().await;
    let gz = gzip(FIXTURE.as_bytes());
    let mut flipped = gz.clone();
    let mid = flipped.len() / 2;
    for b in &mut flipped[mid..mid + 16] {
        *b ^= 0x5a;
    }
    let mut bad_crc = gz.clone();
    let crc_at = bad_crc.len() - 8; // RFC 1952: CRC32, then ISIZE, end each member
    bad_crc[crc_at] ^= 1;
    let cases = [
        ("gzip", "flipped bytes", flipped),
        ("gzip", "a wrong CRC", bad_crc),
        ("gzip", "cut short", gz[..gz.len() / 2].to_vec()),
        ("gzip", "not gzip at all", FIXTURE.as_bytes().to_vec()),
        (
            "gzip",
            "trailing garbage",
            [gz.as_slice(), b"garbage"].concat(),
        ),
        ("zstd", "not zstd at all", gz.clone()),
        ("zstd", "cut short", {
            let zs = zstd(FIXTURE.as_bytes());
            zs[..zs.len() - 10].to_vec()
        }),
    ];
    for (encoding, what, body) in cases {
        let p = problem(upload_encoded(&app, body, "text/csv", encoding).await, 400).await;
        assert_eq!(p["code"], "invalid_encoding", "{encoding}, {what}: {p}");
        assert_eq!(p["type"], "/problems/bad-request");
        let detail = p["detail"].as_str().unwrap();
        assert!(
            detail.starts_with(&format!("the body is not valid {encoding} data (")),
            "{what}: {detail}"
        );
        assert!(detail.ends_with("nothing was stored"), "{what}: {detail}");
    }
    assert_eq!(stored(&app).await, 0);
    assert_eq!(blob_files(&app), 0);
    app.stop().await;
}

#[tokio::test]
async fn another_coding_is_415_naming_it() {
    let app = spawn_app().await;
    for (header, named) in [
        ("br", "\"br\""),
        ("deflate", "\"deflate\""),
        ("gzip, zstd", "\"gzip, zstd\""),
    ] {
        let r = upload_encoded(&app, FIXTURE.as_bytes().to_vec(), "text/csv", header).await;
        assert_eq!(
            r.headers()["accept-encoding"],
            "gzip, zstd, identity",
            "{header}"
        );
        let p = problem(r, 415).await;
        assert_eq!(p["code"], "unsupported_encoding", "{header}");
        assert_eq!(p["type"], "/problems/unsupported-media-type");
        assert!(p["detail"].as_str().unwrap().contains(named), "{p}");
    }
    assert_eq!(stored(&app).await, 0);
    app.stop().await;
}
