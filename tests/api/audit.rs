//! The audit trail (deletions, erasures, exports; ids, never labels; per tenant, cursor pages) and erasure:
//! after `?erase=true` nothing of the recording or operator remains in any column of any table, in the
//! SQLite files' bytes, or in the blob directory.

use crate::helpers::{TestApp, json_recording, on_postgres, problem, spawn_app};
use serde_json::{Value, json};
use sqlx::Row;

/// Distinctive labels and ids that a scan could not find by accident.
const LABEL: &str = "erase-op-7f3a9c";
const VEHICLE: &str = "veh-erase-91c2d4";
const KEPT: &str = "keep-op-55e1b0";

async fn assessed(app: &TestApp, query: &str) -> (String, String) {
    let rec = app
        .upload_ok(json_recording(4000, 400.0), "application/json", query)
        .await;
    let r = app.assess(json!({"recording_id": rec})).await;
    assert_eq!(r.status(), 202);
    let queued: Value = r.json().await.unwrap();
    let id = queued["id"].as_str().unwrap().to_owned();
    assert_eq!(app.wait_finished(&id).await["status"], "done");
    (rec, id)
}

/// Rows of any table holding `needle` in any column (as text), by `table.column`, skipping `except`.
async fn occurrences(app: &TestApp, needle: &str, except: &[&str]) -> Vec<String> {
    let url = app.database_url();
    let mut found = Vec::new();
    let pattern = format!("%{needle}%");
    if on_postgres() {
        let pool = sqlx::PgPool::connect(&url).await.unwrap();
        let cols = sqlx::query(
            "SELECT table_name::text, column_name::text FROM information_schema.columns \
             WHERE table_schema = current_schema()",
        )
        .fetch_all(&pool)
        .await
        .unwrap();
        for c in cols {
            let (t, col): (String, String) = (c.get(0), c.get(1));
            if except.contains(&t.as_str()) {
                continue;
            }
            let sql = format!("SELECT COUNT(*) FROM \"{t}\" WHERE CAST(\"{col}\" AS TEXT) LIKE $1");
            let n: i64 = sqlx::query_scalar(sqlx::AssertSqlSafe(sql))
                .bind(&pattern)
                .fetch_one(&pool)
                .await
                .unwrap();
            if n > 0 {
                found.push(format!("{t}.{col}"));
            }
        }
        pool.close().await;
    } else {
        let pool = sqlx::SqlitePool::connect(&url).await.unwrap();
        let tables: Vec<String> =
            sqlx::query_scalar("SELECT name FROM sqlite_master WHERE type = 'table'")
                .fetch_all(&pool)
                .await
                .unwrap();
        for t in tables {
            if except.contains(&t.as_str()) {
                continue;
            }
            let cols = sqlx::query(sqlx::AssertSqlSafe(format!("PRAGMA table_info(\"{t}\")")))
                .fetch_all(&pool)
                .await
                .unwrap();
            for c in cols {
                let col: String = c.get("name");
                let sql =
                    format!("SELECT COUNT(*) FROM \"{t}\" WHERE CAST(\"{col}\" AS TEXT) LIKE $1");
                let n: i64 = sqlx::query_scalar(sqlx::AssertSqlSafe(sql))
                    .bind(&pattern)
                    .fetch_one(&pool)
                    .await
                    .unwrap();
                if n > 0 {
                    found.push(format!("{t}.{col}"));
                }
            }
        }
        pool.close().await;
    }
    found
}

/// Whether the SQLite files (database and WAL) hold `needle`'s bytes anywhere.
fn in_sqlite_files(app: &TestApp, needle: &str) -> bool {
    ["spinedose.sqlite3", "spinedose.sqlite3-wal"]
        .iter()
        .any(|f| {
            std::fs::read(app.data_dir.path().join(f))
                .is_ok_and(|bytes| bytes.windows(needle.len()).any(|w| w == needle.as_bytes()))
        })
}

/// Every file path under the blob directory.
fn blob_files(app: &TestApp) -> Vec<String> {
    fn walk(dir: &std::path::Path, out: &mut Vec<String>) {
        for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            if e.path().is_dir() {
                walk(&e.path(), out);
            } else {
                out.push(e.path().display().to_string());
            }
        }
    }
    let mut out = Vec::new();
    walk(&app.data_dir.path().join("blobs"), &mut out);
    out
}

async fn audit(app: &TestApp, key: &str, query: &str) -> Value {
    app.client
        .get(app.url(&format!("/api/v1/audit{query}")))
        .bearer_auth(key)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap()
}

fn delete(app: &TestApp, path: &str) -> reqwest::RequestBuilder {
    app.client.delete(app.url(path)).bearer_auth(&app.api_key)
}

#[tokio::test]
async fn erasing_an_operator_leaves_nothing_of_it_and_is_audited_without_labels() {
    let app = spawn_app().await;
    let q = format!("?operator_id={LABEL}&vehicle_id={VEHICLE}&measured_at=2026-03-03T06:00:00Z");
    let (rec1, a1) = assessed(&app, &q).await;
    let (rec2, a2) = assessed(&app, &q).await;
    let (kept_rec, _) = assessed(&app, &format!("?operator_id={KEPT}")).await;
    let ops = app.get_json("/api/v1/operators?limit=500").await;
    let op = ops["items"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["external_id"] == LABEL)
        .unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    // An export: the days as CSV.
    let csv = app
        .get(&format!("/api/v1/operators/{op}/days"))
        .header("accept", "text/csv")
        .send()
        .await
        .unwrap();
    assert_eq!(csv.status(), 200);
    // The scan finds what is there (it could fail): before the erasure, labels and ids are found.
    for needle in [LABEL, VEHICLE, rec1.as_str(), a1.as_str(), op.as_str()] {
        assert!(
            !occurrences(&app, needle, &[]).await.is_empty(),
            "{needle} before"
        );
    }
    assert!(blob_files(&app).iter().any(|f| f.contains(&rec1)));

    let r = delete(&app, &format!("/api/v1/operators/{op}?erase=true"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 204);

    for needle in [LABEL, VEHICLE, &rec1, &rec2, &a1, &a2] {
        let left = occurrences(&app, needle, &[]).await;
        assert!(left.is_empty(), "{needle} remains in {left:?}");
    }
    // The operator's opaque id stays only in the audit trail (that it was erased, by whom, when).
    let left = occurrences(&app, &op, &["audit_events"]).await;
    assert!(left.is_empty(), "operator id remains in {left:?}");
    if !on_postgres() {
        for needle in [LABEL, VEHICLE, &rec1, &a1] {
            assert!(
                !in_sqlite_files(&app, needle),
                "{needle}'s bytes remain in the SQLite files"
            );
        }
        assert!(
            in_sqlite_files(&app, KEPT),
            "the scan of the files finds what is kept"
        );
    }
    let blobs = blob_files(&app);
    assert!(
        !blobs.iter().any(|f| f.contains(&rec1) || f.contains(&rec2)),
        "{blobs:?}"
    );
    assert!(
        blobs.iter().any(|f| f.contains(&kept_rec)),
        "the other operator's samples stay"
    );
    assert!(
        !occurrences(&app, KEPT, &[]).await.is_empty(),
        "the other operator stays"
    );
    problem(
        app.get(&format!("/api/v1/recordings/{rec1}"))
            .send()
            .await
            .unwrap(),
        404,
    )
    .await;

    let trail = audit(&app, &app.api_key, "").await;
    let text = trail.to_string();
    for label in [LABEL, VEHICLE, KEPT] {
        assert!(!text.contains(label), "a label in the audit trail: {text}");
    }
    let items = trail["items"].as_array().unwrap();
    let key_id = app.store.list_keys().await.unwrap()[0].id.to_string();
    assert_eq!(items[0]["action"], "operator_erased", "{trail}");
    assert_eq!(items[0]["target_id"], op.as_str());
    assert_eq!(items[0]["actor_key_id"], key_id.as_str());
    assert_eq!(items[1]["action"], "days_exported");
    assert_eq!(items[1]["target_id"], op.as_str());
    assert_eq!(items.len(), 2, "JSON days are not an export: {trail}");
    app.stop().await;
}

#[tokio::test]
async fn erasing_a_recording_takes_its_assessments_and_plain_deletes_are_audited_per_tenant() {
    let app = spawn_app().await;
    let (rec, a) = assessed(&app, "?vehicle_id=veh-r-3b8e").await;
    let refused = delete(&app, &format!("/api/v1/recordings/{rec}"))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(refused, 409).await["code"], "recording_in_use");
    let r = delete(&app, &format!("/api/v1/recordings/{rec}?erase=true"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 204);
    for needle in [rec.as_str(), a.as_str(), "veh-r-3b8e"] {
        let left = occurrences(&app, needle, &["audit_events"]).await;
        assert!(left.is_empty(), "{needle} remains in {left:?}");
    }
    assert!(!blob_files(&app).iter().any(|f| f.contains(&rec)));
    problem(
        app.get(&format!("/api/v1/assessments/{a}"))
            .send()
            .await
            .unwrap(),
        404,
    )
    .await;
    let again = delete(&app, &format!("/api/v1/recordings/{rec}?erase=true"))
        .send()
        .await
        .unwrap();
    problem(again, 404).await;

    // A plain delete of a recording without assessments.
    let plain = app
        .upload_ok(json_recording(4000, 400.0), "application/json", "")
        .await;
    let r = delete(&app, &format!("/api/v1/recordings/{plain}"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 204);

    let trail = audit(&app, &app.api_key, "?limit=1").await;
    let first = &trail["items"][0];
    assert_eq!(first["action"], "recording_deleted", "{trail}");
    assert_eq!(first["target_id"], plain.as_str());
    let cursor = trail["next_cursor"]
        .as_str()
        .expect("a second page")
        .to_owned();
    let next = audit(&app, &app.api_key, &format!("?limit=1&cursor={cursor}")).await;
    assert_eq!(next["items"][0]["action"], "recording_erased");
    assert_eq!(next["items"][0]["target_id"], rec.as_str());
    assert!(
        next["next_cursor"].is_null(),
        "the 404 was not audited: {next}"
    );

    // Another tenant sees none of it.
    let (_, other_key) = app.store.create_key("other-tenant").await.unwrap();
    let theirs = audit(&app, &other_key, "").await;
    assert_eq!(theirs["items"].as_array().unwrap().len(), 0, "{theirs}");
    let unauth = app
        .client
        .get(app.url("/api/v1/audit"))
        .send()
        .await
        .unwrap();
    problem(unauth, 401).await;
    app.stop().await;
}
