//! The read caches (src/store/read_cache.rs): a key revoked and an assessment deleted or erased through
//! this node's store hold at once; through another store on the same database (another node, or the
//! `spinedose keys revoke` process) within `--auth-cache-ttl-s`, and not before the entry read ends its
//! TTL. Unknown keys are never remembered; a remembered body is the body read from the database.

use crate::helpers::{TestApp, json_recording, problem, spawn_app, spawn_app_with};
use spinedose::store::blobs::BlobStore;
use spinedose::store::{DatabaseUrl, Store};
use std::time::{Duration, Instant};

/// A second store on the app's database and blobs: what another node sees.
async fn other_node(app: &TestApp) -> Store {
    let url: DatabaseUrl = app.database_url().parse().expect("database URL");
    Store::open(&url, &BlobStore::default_url(app.data_dir.path()))
        .await
        .expect("second store opens")
}

async fn status_with(app: &TestApp, key: &str, path: &str) -> u16 {
    app.client
        .get(app.url(path))
        .bearer_auth(key)
        .send()
        .await
        .expect("request sent")
        .status()
        .as_u16()
}

/// A done assessment of a small recording; returns (recording id, assessment id).
async fn done_assessment(app: &TestApp) -> (String, String) {
    let rec = app
        .upload_ok(json_recording(200, 100.0), "application/json", "")
        .await;
    let r = app.assess(serde_json::json!({"recording_id": rec})).await;
    assert_eq!(r.status(), 202);
    let id = r.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let done = app.wait_finished(&id).await;
    assert_eq!(done["status"], "done", "{done}");
    (rec, id)
}

#[tokio::test]
async fn a_key_revoked_through_this_nodes_store_is_refused_at_once() {
    let app = spawn_app().await;
    let (info, key) = app.store.create_key("acme").await.unwrap();
    for _ in 0..3 {
        assert_eq!(status_with(&app, &key, "/api/v1/recordings").await, 200);
    }
    assert!(
        app.store.read_cache_counts().keys >= 1,
        "the key is remembered"
    );
    assert!(app.store.revoke_key(&info.id).await.unwrap());
    let r = app
        .client
        .get(app.url("/api/v1/recordings"))
        .bearer_auth(&key)
        .send()
        .await
        .unwrap();
    problem(r, 401).await;
    // The initial key still works (the revocation forgot the cache, not the other keys' rows).
    assert_eq!(
        status_with(&app, &app.api_key, "/api/v1/recordings").await,
        200
    );
    app.stop().await;
}

#[tokio::test]
async fn a_key_revoked_elsewhere_holds_here_within_the_ttl() {
    const TTL_S: f64 = 2.0;
    let app = spawn_app_with(|c| c.auth_cache_ttl_s = TTL_S, None).await;
    let other = other_node(&app).await;
    let (info, key) = app.store.create_key("acme").await.unwrap();
    let read_from = Instant::now();
    assert_eq!(status_with(&app, &key, "/api/v1/recordings").await, 200);
    assert!(other.revoke_key(&info.id).await.unwrap());
    let revoked = Instant::now();
    // Until the entry read at (or after) `read_from` is TTL old, this node still takes the key.
    let refused_at = loop {
        let s = status_with(&app, &key, "/api/v1/recordings").await;
        let t = Instant::now();
        if s == 401 {
            break t;
        }
        assert_eq!(s, 200);
        assert!(
            t < revoked + Duration::from_secs_f64(TTL_S + 3.0),
            "the revoked key still works {:?} after the revocation",
            t - revoked
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert!(
        refused_at >= read_from + Duration::from_secs_f64(TTL_S),
        "refused {:?} after the read: the cache was not used",
        refused_at - read_from
    );
    other.close().await;
    app.stop().await;
}

#[tokio::test]
async fn unknown_keys_are_not_remembered() {
    let app = spawn_app().await;
    let before = app.store.read_cache_counts().keys;
    for i in 0..50 {
        let key = format!("sd_unknown_{i}");
        assert_eq!(status_with(&app, &key, "/api/v1/recordings").await, 401);
    }
    assert_eq!(app.store.read_cache_counts().keys, before);
    app.stop().await;
}

#[tokio::test]
async fn a_remembered_assessment_is_the_one_read_and_other_tenants_still_get_404() {
    let app = spawn_app().await;
    let (_, id) = done_assessment(&app).await;
    let path = format!("/api/v1/assessments/{id}");
    // wait_finished's last poll read it from the database and kept it; drop it to compare both ways.
    app.store.forget_done_views();
    let first = app.get(&path).send().await.unwrap();
    assert_eq!(first.status(), 200);
    assert_eq!(first.headers()["content-type"], "application/json");
    let first = first.bytes().await.unwrap();
    assert_eq!(app.store.read_cache_counts().views, 1);
    let second = app.get(&path).send().await.unwrap();
    assert_eq!(second.headers()["content-type"], "application/json");
    assert_eq!(second.bytes().await.unwrap(), first, "the same bytes");
    let json: serde_json::Value = serde_json::from_slice(&first).unwrap();
    assert_eq!(json["id"], id);
    assert!(json["report"].is_object());
    let (_, other) = app.store.create_key("other").await.unwrap();
    let r = app
        .client
        .get(app.url(&path))
        .bearer_auth(&other)
        .send()
        .await
        .unwrap();
    problem(r, 404).await;
    app.stop().await;
}

#[tokio::test]
async fn an_erased_or_deleted_assessment_is_404_at_once() {
    let app = spawn_app().await;
    for query in ["erase=true", "cascade=true"] {
        let (rec, id) = done_assessment(&app).await;
        let path = format!("/api/v1/assessments/{id}");
        assert_eq!(app.get(&path).send().await.unwrap().status(), 200);
        assert!(app.store.read_cache_counts().views >= 1, "{query}: kept");
        let r = app
            .client
            .delete(app.url(&format!("/api/v1/recordings/{rec}?{query}")))
            .bearer_auth(&app.api_key)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 204, "{query}");
        problem(app.get(&path).send().await.unwrap(), 404).await;
    }
    app.stop().await;
}

#[tokio::test]
async fn an_assessment_erased_elsewhere_is_404_here_within_the_ttl() {
    const TTL_S: f64 = 2.0;
    let app = spawn_app_with(|c| c.auth_cache_ttl_s = TTL_S, None).await;
    let other = other_node(&app).await;
    let (rec, id) = done_assessment(&app).await;
    let path = format!("/api/v1/assessments/{id}");
    app.store.forget_done_views();
    let read_from = Instant::now();
    assert_eq!(app.get(&path).send().await.unwrap().status(), 200);
    let erased = other
        .erase_recording("default", &rec.parse().unwrap())
        .await
        .unwrap();
    assert_eq!(erased, spinedose::store::erasure::Erased::Yes);
    let erased_at = Instant::now();
    let gone_at = loop {
        let s = app.get(&path).send().await.unwrap().status().as_u16();
        let t = Instant::now();
        if s == 404 {
            break t;
        }
        assert_eq!(s, 200);
        assert!(
            t < erased_at + Duration::from_secs_f64(TTL_S + 3.0),
            "the erased assessment is still answered {:?} after the erasure",
            t - erased_at
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert!(
        gone_at >= read_from + Duration::from_secs_f64(TTL_S),
        "404 {:?} after the read: the cache was not used",
        gone_at - read_from
    );
    other.close().await;
    app.stop().await;
}

#[tokio::test]
async fn a_zero_ttl_reads_the_database_every_time() {
    let app = spawn_app_with(|c| c.auth_cache_ttl_s = 0.0, None).await;
    let other = other_node(&app).await;
    let (info, key) = app.store.create_key("acme").await.unwrap();
    assert_eq!(status_with(&app, &key, "/api/v1/recordings").await, 200);
    assert!(other.revoke_key(&info.id).await.unwrap());
    assert_eq!(status_with(&app, &key, "/api/v1/recordings").await, 401);
    let (_, id) = done_assessment(&app).await;
    assert_eq!(
        app.get(&format!("/api/v1/assessments/{id}"))
            .send()
            .await
            .unwrap()
            .status(),
        200
    );
    assert_eq!(
        app.store.read_cache_counts(),
        spinedose::store::read_cache::CacheCounts {
            keys: 0,
            views: 0,
            view_bytes: 0
        }
    );
    other.close().await;
    app.stop().await;
}
