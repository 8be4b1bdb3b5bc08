//! `Accept: text/csv` on the assessment list: one row per assessment whose figures are the JSON's.

use crate::helpers::spawn_app;

const FIXTURE: &str = include_str!("../fixtures/seatpad_generic_1000Hz_ms2.csv");

/// Where each CSV column's value is in the JSON view of an assessment.
const COLUMNS: [(&str, &str); 29] = [
    ("id", "/id"),
    ("recording_id", "/recording_id"),
    ("status", "/status"),
    ("created_at", "/created_at"),
    ("finished_at", "/finished_at"),
    ("a8_ms2", "/report/iso2631_1/a8_ms2"),
    ("a8_axis", "/report/iso2631_1/a8_axis"),
    ("a8_x_ms2", "/report/iso2631_1/axes/x/a8_ms2"),
    ("a8_y_ms2", "/report/iso2631_1/axes/y/a8_ms2"),
    ("a8_z_ms2", "/report/iso2631_1/axes/z/a8_ms2"),
    ("vdv_ms175", "/report/iso2631_1/vdv_daily_ms175"),
    ("vdv_axis", "/report/iso2631_1/vdv_axis"),
    ("eu_a8", "/report/iso2631_1/eu_2002_44/a8"),
    ("eu_vdv", "/report/iso2631_1/eu_2002_44/vdv"),
    ("s_ed_mpa", "/report/iso2631_5/s_ed_mpa"),
    ("s_ed_risk", "/report/iso2631_5/s_ed_risk"),
    ("r", "/report/iso2631_5/r"),
    ("r_risk", "/report/iso2631_5/r_risk"),
    ("s_d_2018_mpa", "/report/iso2631_5_2018/s_d_mpa"),
    ("r_2018", "/report/iso2631_5_2018/r"),
    ("p_injury_2018", "/report/iso2631_5_2018/p_injury"),
    ("l5s1_force_max_n", "/report/spine/l5s1_force_n/max"),
    ("irf_max_percent", "/report/irf/model/max_percent"),
    ("kind", "/kind"),
    ("baseline_assessment_id", "/baseline_assessment_id"),
    ("operator_id", "/operator_id"),
    ("vehicle_id", "/vehicle_id"),
    ("measured_at", "/measured_at"),
    ("activity", "/activity"),
];

async fn csv(app: &crate::helpers::TestApp, query: &str) -> (Vec<Vec<String>>, Option<String>) {
    let r = app
        .get(&format!("/api/v1/assessments{query}"))
        .header("accept", "text/csv")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    assert!(
        r.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("text/csv")
    );
    let link = r
        .headers()
        .get("link")
        .map(|v| v.to_str().unwrap().to_owned());
    let body = r.text().await.unwrap();
    let rows = body
        .lines()
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (rows, link)
}

#[tokio::test]
async fn the_csv_list_has_the_json_figures_row_by_row() {
    let app = spawn_app().await;
    let rec = app.upload_ok(FIXTURE, "text/csv", "").await;
    let mut ids = Vec::new();
    for hours in [8, 2] {
        let r = app
            .assess(
                serde_json::json!({"recording_id": rec, "exposure": {"daily_exposure_h": hours}}),
            )
            .await;
        let id = r.json::<serde_json::Value>().await.unwrap()["id"]
            .as_str()
            .unwrap()
            .to_owned();
        assert_eq!(app.wait_finished(&id).await["status"], "done");
        ids.push(id);
    }
    let json = app.get_json("/api/v1/assessments?include=report").await;
    let (rows, link) = csv(&app, "").await;
    assert!(link.is_none(), "one page: {link:?}");
    let header: Vec<&str> = COLUMNS.iter().map(|(c, _)| *c).collect();
    assert_eq!(rows[0], header);
    assert_eq!(rows.len(), 3, "{rows:?}");
    let items = json["items"].as_array().unwrap();
    for (row, item) in rows[1..].iter().zip(items) {
        for ((column, pointer), value) in COLUMNS.iter().zip(row) {
            let want = item.pointer(pointer).unwrap_or_else(|| panic!("{pointer}"));
            match want {
                serde_json::Value::Number(n) => {
                    let got: f64 = value
                        .parse()
                        .unwrap_or_else(|_| panic!("{column}: {value}"));
                    // The same f64: the CSV prints the JSON's shortest round-trip digits.
                    assert_eq!(got, n.as_f64().unwrap(), "{column}");
                }
                serde_json::Value::String(s) => assert_eq!(value, s, "{column}"),
                // A label the recording lacks is an empty cell.
                serde_json::Value::Null => assert_eq!(value, "", "{column}"),
                other => panic!("{column}: {other}"),
            }
        }
    }
    // Different exposures give different A(8), so the rows are not one row twice.
    assert_ne!(rows[1][5], rows[2][5]);

    // Paged: the Link header carries the next page's cursor.
    let (first, link) = csv(&app, "?limit=1").await;
    assert_eq!(first.len(), 2);
    let link = link.expect("a Link to the next page");
    let next = link
        .strip_prefix('<')
        .and_then(|l| l.split_once('>'))
        .map(|(url, rel)| {
            assert_eq!(rel, "; rel=\"next\"");
            url.to_owned()
        })
        .unwrap();
    let next = next.strip_prefix("/api/v1/assessments").unwrap();
    let (second, last) = csv(&app, next).await;
    assert_eq!(second.len(), 2);
    assert!(last.is_none());
    assert_ne!(first[1][0], second[1][0]);
    assert!(ids.contains(&first[1][0]) && ids.contains(&second[1][0]));
    app.stop().await;
}
