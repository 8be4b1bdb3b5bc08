//! `GET /api/v1/assessments/{id}/report.pdf`: the PDF of a real recording's assessment, read back with
//! poppler and compared with the JSON report of the same assessment.

use crate::helpers::{problem, spawn_app, spawn_app_with};
use crate::pdf;
use spinedose::config::Role;

const FIXTURE: &str = include_str!("../fixtures/seatpad_generic_1000Hz_ms2.csv");

#[tokio::test]
async fn the_assessment_pdf_holds_every_headline_figure_and_renders_every_page() {
    let app = spawn_app().await;
    let rec = app
        .upload_ok(
            FIXTURE,
            "text/csv",
            "?operator_id=op-17&vehicle_id=loader-3&measured_at=2026-12-01T08:00:00Z",
        )
        .await;
    let r = app
        .assess(serde_json::json!({"recording_id": rec, "exposure": {"daily_exposure_h": 6}}))
        .await;
    let id = r.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let done = app.wait_finished(&id).await;
    assert_eq!(done["status"], "done", "{done}");

    let dir = tempfile::tempdir().unwrap();
    for (query, size) in [
        ("", "595.276 x 841.89 pts (A4)"),
        ("?paper=a4", "595.276 x 841.89 pts (A4)"),
        ("?paper=letter", "612 x 792 pts (letter)"),
    ] {
        let r = app
            .get(&format!("/api/v1/assessments/{id}/report.pdf{query}"))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200, "{query}");
        assert_eq!(r.headers()["content-type"], "application/pdf");
        let bytes = r.bytes().await.unwrap();
        assert!(bytes.starts_with(b"%PDF-"), "{query}: not a PDF");
        let path = dir.path().join(format!("report{}.pdf", query.len()));
        std::fs::write(&path, &bytes).unwrap();
        assert_eq!(pdf::info(&path, "Page size"), size, "{query}");
        let text = pdf::assert_reads_right(&path, &done["report"]);
        for label in ["op-17", "loader-3", "2026-12-01T08:00:00Z", rec.as_str()] {
            assert!(text.contains(label), "{label} not in the PDF");
        }
        if query.is_empty() {
            let pages = dir.path().join("pages");
            std::fs::create_dir(&pages).unwrap();
            pdf::assert_pages_not_blank(&path, &pages);
        }
    }

    let r = app
        .get(&format!("/api/v1/assessments/{id}/report.pdf?paper=a5"))
        .send()
        .await
        .unwrap();
    let p = problem(r, 400).await;
    assert_eq!(p["code"], "invalid_query");
    assert_eq!(p["field"], "paper");

    let unknown = uuid::Uuid::now_v7();
    let r = app
        .get(&format!("/api/v1/assessments/{unknown}/report.pdf"))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(r, 404).await["code"], "unknown_assessment");

    // Each PDF handed out is in the audit trail (three papers above); the refused ones are not.
    let audit = app.get_json("/api/v1/audit").await;
    let exports: Vec<&serde_json::Value> = audit["items"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["action"] == "report_exported")
        .collect();
    assert_eq!(exports.len(), 3, "{audit}");
    assert!(
        exports.iter().all(|e| e["target_id"] == id.as_str()),
        "{audit}"
    );
    app.stop().await;
}

#[tokio::test]
async fn an_assessment_not_done_has_no_pdf_yet() {
    // An API-only node runs no assessments: the job stays queued.
    let app = spawn_app_with(|c| c.role = Role::Api, None).await;
    let rec = app.upload_ok(FIXTURE, "text/csv", "").await;
    let r = app.assess(serde_json::json!({"recording_id": rec})).await;
    let id = r.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let r = app
        .get(&format!("/api/v1/assessments/{id}/report.pdf"))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(r, 409).await["code"], "assessment_not_done");
    app.stop().await;
}
