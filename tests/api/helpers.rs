//! A real application per test: its own temp data directory and blob directory, bound to 127.0.0.1:0,
//! driven over real HTTP with reqwest. The database is the embedded SQLite file, or, with
//! `SPINEDOSE_TEST_BACKEND=postgres`, a PostgreSQL database of the test's own (`scripts/test` runs the
//! suite both ways): one suite, two backends.

use crate::pg::PgTestDb;
use spinedose::config::ServeConfig;
use spinedose::jobs::worker::Compute;
use spinedose::startup::Application;
use spinedose::store::{DatabaseUrl, Store};
use std::time::Duration;
use tempfile::TempDir;
use tokio::sync::oneshot;

pub struct TestApp {
    /// `http://127.0.0.1:PORT`
    pub address: String,
    /// The `default` tenant's initial key.
    pub api_key: String,
    pub client: reqwest::Client,
    pub store: Store,
    pub data_dir: TempDir,
    stop: Option<oneshot::Sender<()>>,
    server: Option<tokio::task::JoinHandle<()>>,
    /// Dropped last: the server's connections go with the database.
    _pg: Option<PgTestDb>,
}

/// Whether this run of the suite is the PostgreSQL one.
pub fn on_postgres() -> bool {
    std::env::var("SPINEDOSE_TEST_BACKEND").is_ok_and(|b| b == "postgres")
}

pub async fn spawn_app() -> TestApp {
    spawn_app_with(|_| {}, None).await
}

pub async fn spawn_app_with(
    configure: impl FnOnce(&mut ServeConfig),
    compute: Option<Compute>,
) -> TestApp {
    if std::env::var_os("SPINEDOSE_TEST_LOG").is_some() {
        spinedose::telemetry::init_logs();
    }
    let data_dir = tempfile::tempdir().expect("temp dir");
    let mut config = ServeConfig::for_data_dir(
        data_dir.path().to_path_buf(),
        "127.0.0.1:0".parse().unwrap(),
    );
    let pg = if on_postgres() {
        let db = PgTestDb::create().await;
        config.store.database_url = Some(db.url.parse::<DatabaseUrl>().expect("database URL"));
        Some(db)
    } else {
        None
    };
    configure(&mut config);
    let app = match compute {
        Some(c) => Application::build_with(config, c).await,
        None => Application::build(config).await,
    }
    .expect("application builds");
    let address = format!("http://{}", app.addr());
    let api_key = app
        .initial_key()
        .expect("a fresh database gets an initial key")
        .to_owned();
    let store = app.store().clone();
    let (tx, rx) = oneshot::channel::<()>();
    let server = tokio::spawn(async move {
        app.run_until_stopped(async {
            let _ = rx.await;
        })
        .await
        .expect("server runs");
    });
    TestApp {
        address,
        api_key,
        client: reqwest::Client::new(),
        store,
        data_dir,
        stop: Some(tx),
        server: Some(server),
        _pg: pg,
    }
}

impl TestApp {
    pub fn url(&self, path: &str) -> String {
        format!("{}{}", self.address, path)
    }

    pub fn get(&self, path: &str) -> reqwest::RequestBuilder {
        self.client.get(self.url(path)).bearer_auth(&self.api_key)
    }

    /// GET with this app's key, asserting nothing but a JSON body.
    pub async fn get_json(&self, path: &str) -> serde_json::Value {
        self.get(path)
            .send()
            .await
            .expect("request sent")
            .json()
            .await
            .expect("json body")
    }

    pub fn post(&self, path: &str) -> reqwest::RequestBuilder {
        self.client.post(self.url(path)).bearer_auth(&self.api_key)
    }

    /// Uploads `body` as `content_type` with an optional query string; returns the response.
    pub async fn upload(
        &self,
        body: impl Into<reqwest::Body>,
        content_type: &str,
        query: &str,
    ) -> reqwest::Response {
        self.post(&format!("/api/v1/recordings{query}"))
            .header("content-type", content_type)
            .body(body)
            .send()
            .await
            .expect("request sent")
    }

    /// Uploads and returns the new recording id (asserting 201).
    pub async fn upload_ok(
        &self,
        body: impl Into<reqwest::Body>,
        content_type: &str,
        query: &str,
    ) -> String {
        let r = self.upload(body, content_type, query).await;
        let status = r.status();
        let json: serde_json::Value = r.json().await.expect("json");
        assert_eq!(status, 201, "{json}");
        json["id"].as_str().expect("id").to_owned()
    }

    pub async fn assess(&self, body: serde_json::Value) -> reqwest::Response {
        self.post("/api/v1/assessments")
            .json(&body)
            .send()
            .await
            .expect("request sent")
    }

    /// Polls an assessment until it is done or failed (gives up after ~120 s so a bug cannot hang CI).
    pub async fn wait_finished(&self, id: &str) -> serde_json::Value {
        for _ in 0..2400 {
            let v: serde_json::Value = self
                .get(&format!("/api/v1/assessments/{id}"))
                .send()
                .await
                .expect("poll")
                .json()
                .await
                .expect("json");
            if v["status"] == "done" || v["status"] == "failed" {
                return v;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        panic!("assessment {id} did not finish");
    }

    /// The test's database (its own PostgreSQL database, or the SQLite file in the data directory).
    pub fn database_url(&self) -> String {
        match &self._pg {
            Some(pg) => pg.url.clone(),
            None => format!(
                "sqlite://{}",
                self.data_dir.path().join("spinedose.sqlite3").display()
            ),
        }
    }

    pub async fn stop(mut self) {
        if let Some(tx) = self.stop.take() {
            let _ = tx.send(());
        }
        if let Some(server) = self.server.take() {
            let _ = server.await;
        }
    }
}

/// A JSON recording (the telematics layout) of `n` samples at `rate_hz`: a 2 Hz sine on z plus gravity.
pub fn json_recording(n: usize, rate_hz: f64) -> String {
    let z: Vec<f64> = (0..n)
        .map(|k| 9.80665 + (2.0 * std::f64::consts::PI * 2.0 * k as f64 / rate_hz).sin())
        .collect();
    let x: Vec<f64> = (0..n).map(|k| 0.1 * (k as f64 / 7.0).sin()).collect();
    let y: Vec<f64> = (0..n).map(|k| 0.1 * (k as f64 / 5.0).cos()).collect();
    serde_json::json!({"sample_rate_hz": rate_hz, "units": "m/s2", "x": x, "y": y, "z": z})
        .to_string()
}

/// The `Location` header of a response, as a string.
pub fn location(r: &reqwest::Response) -> String {
    r.headers()
        .get("location")
        .and_then(|v| v.to_str().ok())
        .expect("a Location header")
        .to_owned()
}

/// Asserts a problem+json response with `status`, returning the document.
pub async fn problem(r: reqwest::Response, status: u16) -> serde_json::Value {
    assert_eq!(r.status().as_u16(), status);
    let ct = r
        .headers()
        .get("content-type")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_owned();
    assert_eq!(ct, "application/problem+json");
    let p: serde_json::Value = r.json().await.expect("problem json");
    assert_eq!(p["status"], status);
    for k in ["type", "title", "detail", "instance"] {
        assert!(p[k].is_string(), "problem lacks {k}: {p}");
    }
    p
}
