//! `GET /api/v1/assessments/{id}/report.pdf`: the PDF of a real recording's assessment, read back with
//! poppler and compared with the JSON report of the same assessment.

use crate::helpers::{problem, spawn_app, spawn_app_with};
use crate::operators::{labelled_activity, operator_by_external_id};
use crate::pdf;
use serde_json::{Value, json};
use sha2::{Digest, Sha256};
use spinedose::config::Role;
use spinedose::pdf::format::num;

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
        // The content hash is the uploaded file's, as the recording summary states it (a 64-digit
        // hash may wrap: compared without the spaces a line break leaves).
        let sha = hex::encode(Sha256::digest(FIXTURE.as_bytes()));
        assert!(
            text.replace(' ', "").contains(&sha),
            "the file's SHA-256 {sha} not in the PDF: {text}"
        );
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

#[tokio::test]
async fn the_operator_pdf_holds_the_days_activities_and_working_life_of_the_api() {
    let app = spawn_app().await;
    let day1 = "2026-03-02";
    let day2 = "2026-03-05";
    for (at, hours, activity) in [
        (format!("{day1}T07:00:00Z"), 3.0, "hauling"),
        (format!("{day1}T13:00:00Z"), 4.5, "grading"),
        (format!("{day2}T08:00:00Z"), 6.0, "loading"),
    ] {
        labelled_activity(&app, "pdf-op", &at, hours, Some(activity), "").await;
    }
    let operator = operator_by_external_id(&app, "pdf-op").await;
    let path = format!("/api/v1/operators/{}", operator["id"].as_str().unwrap());
    let dir = tempfile::tempdir().unwrap();
    let fetch = |query: String| {
        let app = &app;
        let path = &path;
        let dir = dir.path().to_owned();
        async move {
            let r = app
                .get(&format!("{path}/report.pdf{query}"))
                .send()
                .await
                .unwrap();
            assert_eq!(r.status(), 200, "{query}");
            assert_eq!(r.headers()["content-type"], "application/pdf");
            let file = dir.join(format!("operator-{}.pdf", query.len()));
            std::fs::write(&file, r.bytes().await.unwrap()).unwrap();
            file
        }
    };

    // No birth year yet: the days are there, the working life says why it is not.
    let file = fetch(String::new()).await;
    let text = pdf::text(&file);
    assert!(text.contains("No working life: birth_year"), "{text}");

    let patched = app
        .client
        .patch(app.url(&path))
        .bearer_auth(&app.api_key)
        .json(&json!({"display_name": "Ana Operator", "birth_year": 1980, "exposure_start_year": 2020}))
        .send()
        .await
        .unwrap();
    assert_eq!(patched.status(), 200);

    let file = fetch(String::new()).await;
    let text = pdf::text(&file);
    let days = app.get_json(&format!("{path}/days")).await;
    let life = app.get_json(&format!("{path}/working-life")).await;
    let f = |v: &Value| v.as_f64().unwrap_or_else(|| panic!("a number: {v}"));
    let mut want: Vec<String> = vec![
        "pdf-op".into(),
        "Ana Operator".into(),
        "1980".into(),
        num(f(&life["r_at_retirement"])),
        num(f(&life["r_to_date"])),
    ];
    for day in days.as_array().unwrap() {
        want.push(day["date"].as_str().unwrap().to_owned());
        for key in ["a8_ms2", "vdv_ms175", "s_ed_mpa"] {
            want.push(num(f(&day[key])));
        }
        for a in day["activities"].as_array().unwrap() {
            want.push(a["activity"].as_str().unwrap().to_owned());
            want.push(a["assessment_id"].as_str().unwrap().to_owned());
            want.push(num(f(&a["a8_ms2"])));
            want.push(num(f(&a["vdv_ms175"])));
            want.push(num(f(&a["s_ed_mpa"])));
        }
    }
    for year in life["years"].as_array().unwrap() {
        want.push(num(f(&year["r_cumulative"])));
    }
    for s in &want {
        assert!(
            text.contains(s.as_str()),
            "{s:?} not in the operator PDF: {text}"
        );
    }
    for heading in [
        "Operator",
        "Summary",
        "Days",
        "Activities",
        "Working life",
        "Conventions and methods",
    ] {
        assert!(text.contains(heading), "no {heading:?} section");
    }
    let pages: usize = pdf::info(&file, "Pages").parse().unwrap();
    assert!(
        text.contains(&format!("Page {pages} of {pages}")),
        "pages not numbered"
    );
    let images = dir.path().join("pages");
    std::fs::create_dir(&images).unwrap();
    pdf::assert_pages_not_blank(&file, &images);

    // The period: day 2 only, on Letter; day 1 and its activities are not in it.
    let file = fetch(format!("?from={day2}&to={day2}&paper=letter")).await;
    assert_eq!(pdf::info(&file, "Page size"), "612 x 792 pts (letter)");
    let text = pdf::text(&file);
    assert!(text.contains(day2) && text.contains("loading"), "{text}");
    assert!(!text.contains(day1) && !text.contains("hauling"), "{text}");

    // Bad queries and unknown operators are problems, and every download is in the audit trail.
    let r = app
        .get(&format!("{path}/report.pdf?from=March"))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(r, 400).await["field"], "from");
    let r = app
        .get(&format!("{path}/report.pdf?paper=a5"))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(r, 400).await["field"], "paper");
    let r = app
        .get("/api/v1/operators/00000000-0000-7000-8000-000000000000/report.pdf")
        .send()
        .await
        .unwrap();
    problem(r, 404).await;
    let audit = app.get_json("/api/v1/audit?limit=100").await;
    let exported = audit["items"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["action"] == "operator_report_exported")
        .count();
    assert_eq!(exported, 3, "{audit}");
    app.stop().await;
}
