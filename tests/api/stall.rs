//! Hostile clients that open connections and stall (issue 18): hundreds of them must not slow an honest
//! upload or an assessment, a stalled head is dropped after the header timeout, a stalled body is answered
//! 408, and uploads past a tenant's share are refused at once with 429 and Retry-After.

use crate::helpers::{json_recording, spawn_app_with};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

/// Connections that send half a request head and then nothing.
const HALF_HEADS: usize = 200;
/// Authenticated uploads that send their head and a few body bytes, then nothing: per attacker tenant.
const STALLED_BODIES_PER_TENANT: usize = 50;
const ATTACKER_TENANTS: usize = 3;
/// The server's header and body idle timeouts in this test: long enough for the measurement to happen
/// while every stalled connection is open.
const TIMEOUT_S: f64 = 8.0;
const PER_TENANT: u32 = 4;

fn socket_addr(address: &str) -> String {
    address.trim_start_matches("http://").to_owned()
}

/// Everything the server sends until it closes the connection (or `within` passes), and when it closed.
async fn read_until_closed(mut s: TcpStream, within: Duration) -> (String, Option<Instant>) {
    let mut out = Vec::new();
    let mut buf = [0u8; 4096];
    let deadline = tokio::time::Instant::now() + within;
    loop {
        match tokio::time::timeout_at(deadline, s.read(&mut buf)).await {
            Ok(Ok(0)) | Ok(Err(_)) => {
                return (String::from_utf8_lossy(&out).into(), Some(Instant::now()));
            }
            Ok(Ok(n)) => out.extend_from_slice(&buf[..n]),
            Err(_) => return (String::from_utf8_lossy(&out).into(), None),
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn hundreds_of_stalled_connections_do_not_stall_uploads_or_assessments() {
    let threads = Arc::new(Mutex::new(Vec::<String>::new()));
    let seen = threads.clone();
    let compute: spinedose::jobs::worker::Compute =
        Arc::new(move |recording, warnings, options, progress| {
            let name = std::thread::current().name().unwrap_or("").to_owned();
            seen.lock().unwrap().push(name);
            spinedose::pipeline::assess_for_storage(recording, warnings, options, progress)
        });
    let app = spawn_app_with(
        |c| {
            c.header_timeout_s = TIMEOUT_S;
            c.body_idle_timeout_s = TIMEOUT_S;
            c.max_uploads_per_tenant = PER_TENANT;
            c.max_uploads = 32;
        },
        Some(compute),
    )
    .await;
    let addr = socket_addr(&app.address);
    let mut attacker_keys = Vec::new();
    for t in 0..ATTACKER_TENANTS {
        attacker_keys.push(
            app.store
                .create_key(&format!("attacker-{t}"))
                .await
                .unwrap()
                .1,
        );
    }

    let opened = Instant::now();
    let mut half_heads = Vec::new();
    for _ in 0..HALF_HEADS {
        let mut s = TcpStream::connect(&addr).await.unwrap();
        s.write_all(b"POST /api/v1/recordings HTTP/1.1\r\nHost: x\r\nAuthoriz")
            .await
            .unwrap();
        half_heads.push(s);
    }
    let mut stalled_bodies = Vec::new();
    for key in &attacker_keys {
        for _ in 0..STALLED_BODIES_PER_TENANT {
            let mut s = TcpStream::connect(&addr).await.unwrap();
            let head = format!(
                "POST /api/v1/recordings HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer {key}\r\n\
                 Content-Type: text/csv\r\nContent-Length: 1000000\r\n\r\nt,x,y,z\n0,0.1,"
            );
            s.write_all(head.as_bytes()).await.unwrap();
            stalled_bodies.push(s);
        }
    }
    let opening_s = opened.elapsed().as_secs_f64();
    // Let the server take in every stalled request before the honest one.
    tokio::time::sleep(Duration::from_millis(300)).await;

    let honest = Instant::now();
    let id = app
        .upload_ok(json_recording(4000, 400.0), "application/json", "")
        .await;
    let upload_s = honest.elapsed().as_secs_f64();
    let r = app.assess(serde_json::json!({"recording_id": id})).await;
    assert_eq!(r.status(), 202);
    let asm: serde_json::Value = r.json().await.unwrap();
    let done = app.wait_finished(asm["id"].as_str().unwrap()).await;
    let total_s = honest.elapsed().as_secs_f64();
    assert_eq!(done["status"], "done", "{done}");
    eprintln!(
        "stall: {HALF_HEADS} half heads + {} stalled bodies opened in {opening_s:.2} s; with them open, \
         a 4000-sample upload took {upload_s:.3} s and upload + assessment {total_s:.3} s",
        stalled_bodies.len()
    );
    assert!(
        honest.duration_since(opened).as_secs_f64() + total_s < TIMEOUT_S,
        "the measurement must end while every stalled connection is still open"
    );
    assert!(total_s < 5.0, "upload + assessment took {total_s:.2} s");
    // The computation ran on a worker's own thread, not on tokio's blocking pool.
    let names = threads.lock().unwrap().clone();
    assert_eq!(names.len(), 1);
    assert!(names[0].starts_with("spinedose-w"), "{names:?}");

    // Each attacker tenant got PER_TENANT uploads in; the rest were refused at once with 429.
    let within = Duration::from_secs_f64(TIMEOUT_S + 10.0);
    let bodies = futures_util::future::join_all(
        stalled_bodies
            .into_iter()
            .map(|s| read_until_closed(s, within)),
    );
    let heads = futures_util::future::join_all(
        half_heads.into_iter().map(|s| read_until_closed(s, within)),
    );
    let (bodies, heads) = tokio::join!(bodies, heads);
    let status = |text: &str| text.get(9..12).unwrap_or("").to_owned();
    let timed_out: Vec<_> = bodies.iter().filter(|(t, _)| status(t) == "408").collect();
    let refused: Vec<_> = bodies.iter().filter(|(t, _)| status(t) == "429").collect();
    assert_eq!(timed_out.len(), ATTACKER_TENANTS * PER_TENANT as usize);
    assert_eq!(refused.len(), bodies.len() - timed_out.len());
    for (text, _) in &refused {
        let lower = text.to_ascii_lowercase();
        assert!(lower.contains("retry-after: 5"), "{text}");
        assert!(
            lower.contains("content-type: application/problem+json"),
            "{text}"
        );
        assert!(text.contains(r#""code":"too_many_uploads""#), "{text}");
    }
    for (text, closed) in &timed_out {
        assert!(text.contains(r#""code":"request_timeout""#), "{text}");
        let after = closed.expect("closed after the 408").duration_since(opened);
        assert!(
            after.as_secs_f64() >= TIMEOUT_S - 0.5,
            "408 after {after:?}"
        );
    }
    // Every half head was dropped, without an answer, once the header timeout passed (not before).
    let mut latest = 0.0f64;
    for (text, closed) in &heads {
        assert_eq!(text, "", "a half head gets no answer");
        let after = closed
            .expect("the half head's connection is closed")
            .duration_since(opened)
            .as_secs_f64();
        assert!(after >= TIMEOUT_S - 0.5, "closed after {after:.2} s");
        latest = latest.max(after);
    }
    eprintln!(
        "stall: the half heads were closed {latest:.2} s after opening at the latest (header timeout \
         {TIMEOUT_S} s); {} stalled bodies got 408, {} got 429",
        timed_out.len(),
        refused.len()
    );
    app.stop().await;
}

#[tokio::test]
async fn an_upload_that_trickles_past_the_upload_timeout_is_408() {
    let app = spawn_app_with(
        |c| {
            c.upload_timeout_s = 1.0;
            c.body_idle_timeout_s = 5.0;
        },
        None,
    )
    .await;
    let addr = socket_addr(&app.address);
    let mut s = TcpStream::connect(&addr).await.unwrap();
    let head = format!(
        "POST /api/v1/recordings HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer {}\r\n\
         Content-Type: text/csv\r\nContent-Length: 100000\r\n\r\nt,x,y,z\n",
        app.api_key
    );
    s.write_all(head.as_bytes()).await.unwrap();
    let started = Instant::now();
    // A byte every 200 ms: never idle for the body timeout, yet never done.
    let (mut rd, mut wr) = s.into_split();
    let trickle = tokio::spawn(async move {
        for _ in 0..50 {
            if wr.write_all(b"0").await.is_err() {
                break;
            }
            tokio::time::sleep(Duration::from_millis(200)).await;
        }
    });
    let mut out = Vec::new();
    let _ = tokio::time::timeout(Duration::from_secs(8), rd.read_to_end(&mut out)).await;
    let text = String::from_utf8_lossy(&out);
    assert!(text.starts_with("HTTP/1.1 408"), "{text}");
    assert!(text.contains(r#""code":"request_timeout""#), "{text}");
    let after = started.elapsed().as_secs_f64();
    assert!((0.9..4.0).contains(&after), "408 after {after:.2} s");
    trickle.abort();
    // The slot was given back: the next upload goes through.
    app.upload_ok(json_recording(100, 100.0), "application/json", "")
        .await;
    app.stop().await;
}
