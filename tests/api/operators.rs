//! Operators: CRUD, tenant isolation, creation by upload, days combined by hand-computed formulas, the CSV,
//! the 24 h refusal and the working life.

use crate::helpers::{TestApp, json_recording, location, problem, spawn_app};
use serde_json::{Value, json};

const AXES: [&str; 3] = ["x", "y", "z"];
/// ISO 2631-5:2004 m_k, MPa per m/s².
const M_K: [f64; 3] = [0.015, 0.035, 0.032];

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-9 * b.abs().max(1e-12),
        "{what}: {a} != {b}"
    );
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Uploads a recording of `operator` measured at `measured_at`, assesses it for `hours` and returns the done
/// assessment.
async fn recorded_activity(app: &TestApp, operator: &str, measured_at: &str, hours: f64) -> Value {
    labelled_activity(app, operator, measured_at, hours, None, "").await
}

/// [`recorded_activity`] with an `exposure.activity` label and more upload query (`&vehicle_id=…`).
pub(crate) async fn labelled_activity(
    app: &TestApp,
    operator: &str,
    measured_at: &str,
    hours: f64,
    activity: Option<&str>,
    query: &str,
) -> Value {
    let id = app
        .upload_ok(
            json_recording(4000, 400.0),
            "application/json",
            &format!("?operator_id={operator}&measured_at={measured_at}{query}"),
        )
        .await;
    let mut exposure = json!({"daily_exposure_h": hours});
    if let Some(label) = activity {
        exposure["activity"] = json!(label);
    }
    let r = app
        .assess(json!({"recording_id": id, "exposure": exposure}))
        .await;
    assert_eq!(r.status(), 202);
    let queued: Value = r.json().await.unwrap();
    let done = app.wait_finished(queued["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "done", "{done}");
    done
}

pub(crate) async fn operator_by_external_id(app: &TestApp, external_id: &str) -> Value {
    let list = app.get_json("/api/v1/operators?limit=500").await;
    list["items"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["external_id"] == external_id)
        .cloned()
        .unwrap_or_else(|| panic!("no operator {external_id} in {list}"))
}

#[tokio::test]
async fn operator_crud_validation_and_tenant_isolation() {
    let app = spawn_app().await;
    let r = app
        .post("/api/v1/operators")
        .json(
            &json!({"external_id": "op-1", "display_name": "A. Driver", "sex": "female",
                      "birth_year": 1980, "body_mass_kg": 70.5}),
        )
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    let path = location(&r);
    let created: Value = r.json().await.unwrap();
    let id = created["id"].as_str().unwrap().to_owned();
    assert_eq!(path, format!("/api/v1/operators/{id}"));
    assert_eq!(created["retirement_age"], 65);
    assert_eq!(created["days_per_year"], 240);
    assert_eq!(created["sex"], "female");
    assert_eq!(app.get_json(&path).await, created);

    // The same external_id again: 409.
    let dup = app
        .post("/api/v1/operators")
        .json(&json!({"external_id": "op-1"}))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(dup, 409).await["code"], "operator_exists");

    // Each out-of-range field is a 422 naming it.
    for (body, field) in [
        (json!({"external_id": ""}), "external_id"),
        (json!({"external_id": "a\u{7}b"}), "external_id"),
        (json!({"external_id": "x".repeat(201)}), "external_id"),
        (
            json!({"external_id": "v", "birth_year": 1899}),
            "birth_year",
        ),
        (
            json!({"external_id": "v", "birth_year": 3000}),
            "birth_year",
        ),
        (
            json!({"external_id": "v", "retirement_age": 99}),
            "retirement_age",
        ),
        (
            json!({"external_id": "v", "days_per_year": 0}),
            "days_per_year",
        ),
        (
            json!({"external_id": "v", "days_per_year": 367}),
            "days_per_year",
        ),
        (
            json!({"external_id": "v", "body_mass_kg": 29.9}),
            "body_mass_kg",
        ),
        (json!({"external_id": "v", "sex": "other"}), "sex"),
    ] {
        let r = app
            .post("/api/v1/operators")
            .json(&body)
            .send()
            .await
            .unwrap();
        let p = problem(r, 422).await;
        assert_eq!(p["field"], field, "{body}: {p}");
    }

    // PATCH: absent unchanged, null cleared, values parsed.
    let patched: Value = app
        .client
        .patch(app.url(&path))
        .bearer_auth(&app.api_key)
        .json(&json!({"display_name": null, "retirement_age": 60}))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(patched["display_name"], Value::Null);
    assert_eq!(patched["retirement_age"], 60);
    assert_eq!(patched["birth_year"], 1980);
    let bad = app
        .client
        .patch(app.url(&path))
        .bearer_auth(&app.api_key)
        .json(&json!({"days_per_year": 400}))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(bad, 422).await["field"], "days_per_year");

    // A cursor page of two.
    for n in 0..3 {
        let r = app
            .post("/api/v1/operators")
            .json(&json!({"external_id": format!("page-{n}")}))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 201);
    }
    let first = app.get_json("/api/v1/operators?limit=2").await;
    assert_eq!(first["items"][0]["external_id"], "page-2");
    let cursor = first["next_cursor"].as_str().unwrap();
    let second = app
        .get_json(&format!("/api/v1/operators?limit=2&cursor={cursor}"))
        .await;
    assert_eq!(second["items"][0]["external_id"], "page-0");
    assert_eq!(second["items"][1]["external_id"], "op-1");
    assert!(second.get("next_cursor").is_none());

    // Another tenant sees none of it: 404 on every route.
    let (_, other) = app.store.create_key("other").await.unwrap();
    for (method, suffix) in [
        (reqwest::Method::GET, ""),
        (reqwest::Method::PATCH, ""),
        (reqwest::Method::DELETE, ""),
        (reqwest::Method::GET, "/days"),
        (reqwest::Method::GET, "/working-life"),
        (reqwest::Method::GET, "/plots/days.svg"),
        (reqwest::Method::GET, "/plots/working-life.svg"),
    ] {
        let r = app
            .client
            .request(method.clone(), app.url(&format!("{path}{suffix}")))
            .bearer_auth(&other)
            .json(&json!({}))
            .send()
            .await
            .unwrap();
        assert_eq!(
            problem(r, 404).await["code"],
            "unknown_operator",
            "{method} {suffix}"
        );
    }
    for list in ["/api/v1/operators", "/api/v1/operators?sort=risk"] {
        let theirs: Value = app
            .client
            .get(app.url(list))
            .bearer_auth(&other)
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        assert_eq!(theirs["items"].as_array().unwrap().len(), 0, "{list}");
    }

    let gone = app
        .client
        .delete(app.url(&path))
        .bearer_auth(&app.api_key)
        .send()
        .await
        .unwrap();
    assert_eq!(gone.status(), 204);
    problem(app.get(&path).send().await.unwrap(), 404).await;
    app.stop().await;
}

#[tokio::test]
async fn a_day_combines_its_activities_by_the_formulas() {
    let app = spawn_app().await;
    let a = labelled_activity(
        &app,
        "new-op",
        "2026-03-02T08:00:00Z",
        3.0,
        Some("wheel loader, pit 2"),
        "",
    )
    .await;
    // An upload naming an unknown operator created it.
    let operator = operator_by_external_id(&app, "new-op").await;
    let path = format!("/api/v1/operators/{}", operator["id"].as_str().unwrap());
    let b = recorded_activity(&app, "new-op", "2026-03-02T13:30:00%2B02:00", 4.0).await;
    // Another day, outside the range asked for.
    recorded_activity(&app, "new-op", "2026-03-05T08:00:00Z", 2.0).await;

    let days = app
        .get_json(&format!("{path}/days?from=2026-03-02&to=2026-03-02"))
        .await;
    let days = days.as_array().unwrap();
    assert_eq!(days.len(), 1, "{days:?}");
    let day = &days[0];
    assert_eq!(day["date"], "2026-03-02");
    close(f(&day["duration_h"]), 7.0, "duration");
    assert_eq!(day["activities"].as_array().unwrap().len(), 2);

    let (ra, rb) = (&a["report"], &b["report"]);
    let mut a8_max: f64 = 0.0;
    let mut vdv_max: f64 = 0.0;
    let mut s_ed6 = 0.0;
    for (k, axis) in AXES.iter().enumerate() {
        // Directive 2002/44/EC Annex A.1: A_j(8) = √(Σ_i A_j,i(8)²).
        let a1 = f(&ra["iso2631_1"]["axes"][axis]["a8_ms2"]);
        let a2 = f(&rb["iso2631_1"]["axes"][axis]["a8_ms2"]);
        let a8 = (a1 * a1 + a2 * a2).sqrt();
        close(f(&day["a8_axes_ms2"][axis]), a8, &format!("A_{axis}(8)"));
        a8_max = a8_max.max(a8);
        // VDV_j = (Σ_i VDV_j,i⁴)^¼.
        let v1 = f(&ra["iso2631_1"]["axes"][axis]["vdv_daily_ms175"]);
        let v2 = f(&rb["iso2631_1"]["axes"][axis]["vdv_daily_ms175"]);
        let vdv = (v1.powi(4) + v2.powi(4)).powf(0.25);
        close(f(&day["vdv_axes_ms175"][axis]), vdv, &format!("VDV_{axis}"));
        vdv_max = vdv_max.max(vdv);
        // ISO 2631-5:2004: D_kd = [Σ_i D_k,i⁶ t_d,i / t_m,i]^(1/6).
        let d1 = f(&ra["iso2631_5"]["axes"][axis]["dose_ms2"]);
        let d2 = f(&rb["iso2631_5"]["axes"][axis]["dose_ms2"]);
        let tm1 = f(&ra["iso2631_5"]["measured_s"]);
        let tm2 = f(&rb["iso2631_5"]["measured_s"]);
        let dkd =
            (d1.powi(6) * 3.0 * 3600.0 / tm1 + d2.powi(6) * 4.0 * 3600.0 / tm2).powf(1.0 / 6.0);
        close(f(&day["daily_dose_ms2"][axis]), dkd, &format!("D_{axis}d"));
        // Eq. (3): S_ed = [Σ_k (m_k D_kd)⁶]^(1/6).
        s_ed6 += (M_K[k] * dkd).powi(6);
    }
    close(f(&day["a8_ms2"]), a8_max, "A(8)");
    close(f(&day["vdv_ms175"]), vdv_max, "VDV");
    close(f(&day["s_ed_mpa"]), s_ed6.powf(1.0 / 6.0), "S_ed");
    assert!(day["eu_2002_44"]["a8"].is_string());
    let act = &day["activities"][0];
    assert!(act["assessment_id"].is_string() && act["recording_id"].is_string());
    // The label travels from the request through the report to the day; the unlabelled one has none.
    assert_eq!(a["report"]["exposure"]["activity"], "wheel loader, pit 2");
    let labels: Vec<&Value> = day["activities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| &x["activity"])
        .collect();
    assert!(
        labels.contains(&&json!("wheel loader, pit 2")),
        "{labels:?}"
    );
    assert!(labels.contains(&&Value::Null), "{labels:?}");
    // A label with a control character is refused, naming the field.
    let refused = app
        .assess(json!({"recording_id": a["recording_id"], "exposure": {"activity": "a\u{7}b"}}))
        .await;
    assert_eq!(problem(refused, 422).await["field"], "exposure.activity");

    // The CSV: one row per day, the same numbers.
    let csv = app
        .get(&format!("{path}/days"))
        .header("accept", "text/csv")
        .send()
        .await
        .unwrap();
    assert_eq!(csv.status(), 200);
    assert!(
        csv.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("text/csv")
    );
    let text = csv.text().await.unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    assert!(lines[0].starts_with("date,activities,"));
    let cells: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(cells[0], "2026-03-02");
    assert_eq!(cells[1], "2");
    close(cells[3].parse().unwrap(), a8_max, "CSV A(8)");
    assert!(lines[2].starts_with("2026-03-05,1,"));

    // A third activity that day changes it (days are computed, never stale).
    let third = recorded_activity(&app, "new-op", "2026-03-02T18:00:00Z", 1.0).await;
    let again = app
        .get_json(&format!("{path}/days?from=2026-03-02&to=2026-03-02"))
        .await;
    assert_eq!(again[0]["activities"].as_array().unwrap().len(), 3);
    close(f(&again[0]["duration_h"]), 8.0, "duration with three");
    assert!(f(&again[0]["a8_ms2"]) > a8_max);

    // Deleting that recording gives the day back its two activities and their figures. A plain delete is
    // refused while its assessment exists; the cascade takes the assessment along.
    let rec_path = format!(
        "/api/v1/recordings/{}",
        third["recording_id"].as_str().unwrap()
    );
    let plain = app
        .client
        .delete(app.url(&rec_path))
        .bearer_auth(&app.api_key)
        .send()
        .await
        .unwrap();
    assert_eq!(problem(plain, 409).await["code"], "recording_in_use");
    let cascaded = app
        .client
        .delete(app.url(&format!("{rec_path}?cascade=true")))
        .bearer_auth(&app.api_key)
        .send()
        .await
        .unwrap();
    assert_eq!(cascaded.status(), 204);
    let after = app
        .get_json(&format!("{path}/days?from=2026-03-02&to=2026-03-02"))
        .await;
    assert_eq!(after[0]["activities"].as_array().unwrap().len(), 2);
    close(f(&after[0]["duration_h"]), 7.0, "duration after the delete");
    close(f(&after[0]["a8_ms2"]), a8_max, "A(8) after the delete");
    problem(
        app.get(&format!(
            "/api/v1/assessments/{}",
            third["id"].as_str().unwrap()
        ))
        .send()
        .await
        .unwrap(),
        404,
    )
    .await;

    // A bad date is a 400 naming it.
    let bad = app
        .get(&format!("{path}/days?from=2026-13-01"))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(bad, 400).await["field"], "from");

    // Working life: needs the birth year.
    let wl = app
        .get(&format!("{path}/working-life"))
        .send()
        .await
        .unwrap();
    assert_eq!(problem(wl, 422).await["field"], "birth_year");
    app.stop().await;
}

#[tokio::test]
async fn a_working_life_of_equal_days_is_the_single_day_r() {
    let app = spawn_app().await;
    recorded_activity(&app, "wl-op", "2026-03-02T08:00:00Z", 8.0).await;
    let operator = operator_by_external_id(&app, "wl-op").await;
    let path = format!("/api/v1/operators/{}", operator["id"].as_str().unwrap());
    let patched = app
        .client
        .patch(app.url(&path))
        .bearer_auth(&app.api_key)
        .json(&json!({"birth_year": 1980, "exposure_start_year": 2020}))
        .send()
        .await
        .unwrap();
    assert_eq!(patched.status(), 200);
    let s_ed = f(&app.get_json(&format!("{path}/days")).await[0]["s_ed_mpa"]);
    let wl = app.get_json(&format!("{path}/working-life")).await;
    // Every year stands on the one recorded day: S̄ = S_ed. ISO 2631-5:2004 eq. (4):
    // R = [Σ_i (S_ed N^(1/6) / (6.75 − 0.066 (b + i) − 0.25))⁶]^(1/6), ages = year − 1980, 2020..=2045.
    let n: f64 = 240.0;
    let r6: f64 = (2020..=2045)
        .map(|year| {
            let s_u = 6.75 - 0.066 * f64::from(year - 1980);
            (s_ed * n.powf(1.0 / 6.0) / (s_u - 0.25)).powi(6)
        })
        .sum();
    close(
        f(&wl["r_at_retirement"]),
        r6.powf(1.0 / 6.0),
        "R at retirement",
    );
    let years = wl["years"].as_array().unwrap();
    assert_eq!(years.len(), 26);
    assert_eq!(years[0]["basis"], "assumed");
    let y2026 = years.iter().find(|y| y["year"] == 2026).unwrap();
    assert_eq!(y2026["basis"], "recorded");
    assert_eq!(y2026["recorded_days"], 1);
    assert_eq!(years[25]["basis"], "projected");
    assert!(!wl["assumptions"].as_array().unwrap().is_empty());
    app.stop().await;
}

#[tokio::test]
async fn more_than_24_hours_in_a_day_is_refused_and_deletes_cascade() {
    let app = spawn_app().await;
    recorded_activity(&app, "long-op", "2026-03-03T06:00:00Z", 12.0).await;
    recorded_activity(&app, "long-op", "2026-03-03T19:00:00Z", 13.0).await;
    let operator = operator_by_external_id(&app, "long-op").await;
    let path = format!("/api/v1/operators/{}", operator["id"].as_str().unwrap());
    let r = app.get(&format!("{path}/days")).send().await.unwrap();
    let p = problem(r, 422).await;
    assert_eq!(p["code"], "day_exceeds_24h");
    assert!(p["detail"].as_str().unwrap().contains("2026-03-03"), "{p}");

    // Recordings carry the operator: a plain delete is refused, a cascade takes them along.
    let refused = app
        .client
        .delete(app.url(&path))
        .bearer_auth(&app.api_key)
        .send()
        .await
        .unwrap();
    assert_eq!(
        problem(refused, 409).await["code"],
        "operator_has_recordings"
    );
    let recordings = app.get_json("/api/v1/recordings?operator_id=long-op").await;
    assert_eq!(recordings["items"].as_array().unwrap().len(), 2);
    let done = app
        .client
        .delete(app.url(&format!("{path}?cascade=true")))
        .bearer_auth(&app.api_key)
        .send()
        .await
        .unwrap();
    assert_eq!(done.status(), 204);
    let recordings = app.get_json("/api/v1/recordings?operator_id=long-op").await;
    assert_eq!(recordings["items"].as_array().unwrap().len(), 0);
    let assessments = app
        .get_json("/api/v1/assessments?operator_id=long-op")
        .await;
    assert_eq!(assessments["items"].as_array().unwrap().len(), 0);
    problem(app.get(&path).send().await.unwrap(), 404).await;
    app.stop().await;
}

/// `days` before today (UTC) at 08:00 as an RFC 3339 query value.
fn days_ago(days: i64) -> String {
    let date = chrono::Utc::now().date_naive() - chrono::Duration::days(days);
    format!("{date}T08:00:00Z")
}

#[tokio::test]
async fn the_fleet_ranks_operators_by_risk_with_their_last_30_days() {
    let app = spawn_app().await;
    // "heavy" drives 8 h today and 6 h 40 days ago (outside the window), on truck-7; "light" 1 h today;
    // "unknown" has no birth year, so no R.
    let heavy_today = labelled_activity(
        &app,
        "heavy",
        &days_ago(0),
        8.0,
        None,
        "&vehicle_id=truck-7",
    )
    .await;
    labelled_activity(
        &app,
        "heavy",
        &days_ago(40),
        6.0,
        None,
        "&vehicle_id=truck-7",
    )
    .await;
    let light_today = recorded_activity(&app, "light", &days_ago(1), 1.0).await;
    recorded_activity(&app, "unknown", &days_ago(2), 4.0).await;
    for name in ["heavy", "light"] {
        let o = operator_by_external_id(&app, name).await;
        let r = app
            .client
            .patch(app.url(&format!("/api/v1/operators/{}", o["id"].as_str().unwrap())))
            .bearer_auth(&app.api_key)
            .json(&json!({"birth_year": 1985, "exposure_start_year": 2010}))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200);
    }

    let ranked = app.get_json("/api/v1/operators?sort=risk").await;
    let names: Vec<&str> = ranked["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["external_id"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["heavy", "light", "unknown"], "{ranked}");
    assert!(ranked["next_cursor"].is_null());

    let heavy = &ranked["items"][0];
    let last30 = &heavy["last_30_days"];
    // One day in the window (the other is 40 days old): its figures are that day's own.
    assert_eq!(last30["days"], 1, "{heavy}");
    let report = &heavy_today["report"];
    close(
        f(&last30["max_a8_ms2"]),
        f(&report["iso2631_1"]["a8_ms2"]),
        "max A(8)",
    );
    close(
        f(&last30["max_vdv_ms175"]),
        f(&report["iso2631_1"]["vdv_daily_ms175"]),
        "max VDV",
    );
    // S̄ of one day is its S_ed.
    close(
        f(&last30["s_ed_mpa"]),
        f(&report["iso2631_5"]["s_ed_mpa"]),
        "S_ed",
    );
    // R at retirement is the working life's.
    let wl = app
        .get_json(&format!(
            "/api/v1/operators/{}/working-life",
            heavy["id"].as_str().unwrap()
        ))
        .await;
    close(
        f(&heavy["r_at_retirement"]),
        f(&wl["r_at_retirement"]),
        "R at retirement",
    );
    assert_eq!(heavy["r_risk"], wl["r_risk"]);
    let light = &ranked["items"][1];
    close(
        f(&light["last_30_days"]["max_a8_ms2"]),
        f(&light_today["report"]["iso2631_1"]["a8_ms2"]),
        "light A(8)",
    );
    assert!(f(&light["r_at_retirement"]) < f(&heavy["r_at_retirement"]));
    let unknown = &ranked["items"][2];
    assert!(unknown["r_at_retirement"].is_null());
    assert_eq!(unknown["last_30_days"]["days"], 1);

    // Paging through the ranking one at a time gives the same order.
    let mut paged = Vec::new();
    let mut next = Some(String::new());
    while let Some(cursor) = next {
        let q = if cursor.is_empty() {
            String::new()
        } else {
            format!("&cursor={cursor}")
        };
        let page = app
            .get_json(&format!("/api/v1/operators?sort=risk&limit=1{q}"))
            .await;
        paged.push(page["items"][0]["external_id"].as_str().unwrap().to_owned());
        next = page["next_cursor"].as_str().map(str::to_owned);
    }
    assert_eq!(paged, ["heavy", "light", "unknown"]);

    // The machine filter, in both orders.
    for sort in ["risk", "newest"] {
        let on_truck = app
            .get_json(&format!("/api/v1/operators?sort={sort}&vehicle_id=truck-7"))
            .await;
        let names: Vec<&str> = on_truck["items"]
            .as_array()
            .unwrap()
            .iter()
            .map(|o| o["external_id"].as_str().unwrap())
            .collect();
        assert_eq!(names, ["heavy"], "{sort}");
    }
    // A cursor of the other order is a 400 naming it.
    let bad = app.get("/api/v1/operators?cursor=3").send().await.unwrap();
    assert_eq!(problem(bad, 400).await["field"], "cursor");
    app.stop().await;
}
