use crate::helpers::spawn_app;

/// `openapi.yaml` at the repository root is the output of `spinedose openapi`.
#[test]
fn openapi_yaml_matches_the_code() {
    let generated = spinedose::http::openapi::openapi_yaml().expect("document renders");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("openapi.yaml");
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "openapi.yaml is out of date with the code: regenerate it with `cargo run -- openapi > openapi.yaml`"
    );
}

#[tokio::test]
async fn document_and_docs_are_served() {
    let app = spawn_app().await;
    let doc: serde_json::Value = app
        .client
        .get(app.url("/api/openapi.json"))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert!(doc["paths"]["/api/v1/assessments/{id}"]["get"].is_object());
    assert!(doc["components"]["securitySchemes"]["bearer"].is_object());
    let docs = app.client.get(app.url("/docs/")).send().await.unwrap();
    assert_eq!(docs.status(), 200);
    assert!(docs.text().await.unwrap().contains("swagger"));
    let index = app.client.get(app.url("/")).send().await.unwrap();
    assert_eq!(index.status(), 200);
    assert!(
        index.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("text/html")
    );
    let health = app.client.get(app.url("/healthz")).send().await.unwrap();
    assert_eq!(health.status(), 200);
    let ready = app.client.get(app.url("/readyz")).send().await.unwrap();
    assert_eq!(ready.status(), 200);
    let ready: serde_json::Value = ready.json().await.unwrap();
    let backend = if crate::helpers::on_postgres() {
        "postgres"
    } else {
        "sqlite"
    };
    assert_eq!(ready["database"]["backend"], backend, "{ready}");
    assert_eq!(ready["blob_store"]["ready"], true, "{ready}");
    assert!(
        ready["blob_store"]["backend"]
            .as_str()
            .is_some_and(|b| b.starts_with("file://")),
        "{ready}"
    );
    app.stop().await;
}

/// Every response carries the security headers; `/metrics` wants the token when one is set.
#[tokio::test]
async fn security_headers_and_the_metrics_token() {
    let app =
        crate::helpers::spawn_app_with(|c| c.metrics_token = Some("scrape-secret".into()), None)
            .await;
    for path in ["/", "/api/v1/recordings", "/healthz", "/no-such-page"] {
        let r = app.get(path).send().await.unwrap();
        let h = r.headers();
        let csp = h["content-security-policy"].to_str().unwrap();
        assert!(csp.contains("default-src 'self'"), "{path}: {csp}");
        assert!(csp.contains("frame-ancestors 'none'"), "{path}: {csp}");
        assert_eq!(h["x-content-type-options"], "nosniff", "{path}");
        assert_eq!(h["referrer-policy"], "no-referrer", "{path}");
    }
    // Swagger UI's inline bootstrap: framing and sniffing rules, no script policy.
    for path in ["/docs/", "/docs/no-such-file"] {
        let r = app.get(path).send().await.unwrap();
        let h = r.headers();
        assert_eq!(
            h["content-security-policy"], "frame-ancestors 'none'",
            "{path}"
        );
        assert_eq!(h["x-frame-options"], "DENY", "{path}");
        assert_eq!(h["x-content-type-options"], "nosniff", "{path}");
    }
    let plain = app.client.get(app.url("/metrics")).send().await.unwrap();
    assert_eq!(plain.status(), 401);
    let wrong = app
        .client
        .get(app.url("/metrics"))
        .bearer_auth("scrape-secre")
        .send()
        .await
        .unwrap();
    assert_eq!(wrong.status(), 401);
    let ok = app
        .client
        .get(app.url("/metrics"))
        .bearer_auth("scrape-secret")
        .send()
        .await
        .unwrap();
    assert_eq!(ok.status(), 200);
    assert!(ok.text().await.unwrap().contains("spinedose_jobs"));
    app.stop().await;
}

/// `/readyz` names the component that does not answer, with 503 so a load balancer takes the node out.
#[tokio::test]
async fn readyz_is_503_naming_a_missing_blob_store() {
    let app = crate::helpers::spawn_app().await;
    std::fs::remove_dir_all(app.data_dir.path().join("blobs")).unwrap();
    let r = app.client.get(app.url("/readyz")).send().await.unwrap();
    assert_eq!(r.status(), 503);
    let ready: serde_json::Value = r.json().await.unwrap();
    assert_eq!(ready["ready"], false, "{ready}");
    assert_eq!(ready["database"]["ready"], true, "{ready}");
    assert_eq!(ready["blob_store"]["ready"], false, "{ready}");
    assert!(ready["blob_store"]["error"].is_string(), "{ready}");
    app.stop().await;
}
