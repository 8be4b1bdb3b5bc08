//! A hygienist's week, end to end over HTTP: the contract of issue 28 (current and scenario assessments,
//! the subject from the operator, measured_at from the file, units that contradict the file) as one story.
//!
//! The week: three operators, created with their profiles — Ana (female, 64 kg, born 1980, exposed since
//! 2000, retiring at 63, 220 days a year), Bo (male, 92 kg, born 1970, exposed since 1990, retiring at 67)
//! and Cy (no body mass, no sex, no birth year) — drive a loader (`loader-3`) and a dozer (`dozer-9`) on
//! five working days ending yesterday (UTC), two or three activities a day, each recording 30–60 s of seat
//! acceleration at 400 Hz with its own amplitude and two shocks, assessed with its own
//! `exposure.daily_exposure_h` and `exposure.activity`.
//!
//! Each step and the item of the issue it checks:
//! 1. A webhook takes `operator.day_above_action` / `operator.day_above_limit` before any upload
//!    ("Assessments": day webhooks use only current assessments, never a scenario).
//! 2. Every activity's report takes the subject from its operator: `subject.source.*` and the values
//!    in `report.exposure` ("The subject comes from the operator"); every view has `kind`, no
//!    `baseline_assessment_id`, `superseded_by: null` ("Assessments").
//! 3. A CSV with an ISO 8601 `timestamp` column and no `measured_at`: `measured_at_source: "file"`, the
//!    first sample's time, and its day ("measured_at from the file").
//! 4. A JSON without any time: listed in `undated_recordings` with the `undated_recordings` warning, in
//!    no day; `PATCH /api/v1/recordings/{id}` dates it and it joins its day ("undated recordings").
//! 5. A CSV whose header says g uploaded as m/s²: 422 `units_conflict` naming the line; overridden: 201
//!    and `units_overridden` in the summary and the report ("Units that contradict the file").
//! 6. A what-if is a `scenario` with its `baseline_assessment_id`; the days, working lives, fleet list and
//!    operator PDF's text (its generation time aside) are what they were ("Scenarios never count").
//! 7. A re-assessment with `subject.body_mass_kg` supersedes the old one and the day takes its figures;
//!    its sources say `request` for the body mass, `operator` for the rest ("Assessments", "subject").
//! 8. Deleting that new assessment (204) makes the old one current again and the day its old self
//!    (`DELETE /api/v1/assessments/{id}`).
//! 9. Every day of every operator against the formulas computed here from the individual reports
//!    (Directive 2002/44/EC Annex A.1, ISO 2631-5:2004 D_kd and eq. (3)); the working lives year by year
//!    (S̄ = (mean S_ed⁶)^(1/6), eq. (4)); the fleet's risk order; the operator PDFs; the day webhooks
//!    against the days' EU classes, none naming the scenario.

use crate::helpers::{TestApp, problem, spawn_app_with};
use crate::pdf;
use crate::webhook_receiver::{Receiver, now_s, verify};
use chrono::{DateTime, Datelike, NaiveDate, Utc};
use serde_json::{Value, json};
use spinedose::pdf::format::num;
use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::time::Duration;

const RATE_HZ: f64 = 400.0;
const G_MS2: f64 = 9.80665;
const AXES: [&str; 3] = ["x", "y", "z"];
/// ISO 2631-5:2004 eq. (3) m_k, MPa per m/s² (x, y, z).
const M_K: [f64; 3] = [0.015, 0.035, 0.032];
/// Directive 2002/44/EC Art. 3(2): whole-body A(8) action and limit values, m/s².
const A8_ACTION_LIMIT: (f64, f64) = (0.5, 1.15);
/// The same for VDV, m/s^1.75.
const VDV_ACTION_LIMIT: (f64, f64) = (9.1, 21.0);
const CLASSES: [&str; 3] = ["below_action", "above_action", "above_limit"];
/// The event announcing a day at each class (none below the action value).
const EVENTS: [&str; 3] = ["", "operator.day_above_action", "operator.day_above_limit"];

/// An operator's profile as created (absent fields are left out of the POST).
struct Person {
    external_id: &'static str,
    display_name: &'static str,
    sex: Option<&'static str>,
    body_mass_kg: Option<f64>,
    birth_year: Option<i32>,
    exposure_start_year: Option<i32>,
    retirement_age: Option<i32>,
    days_per_year: Option<i32>,
}

const ANA: usize = 0;
const BO: usize = 1;
const CY: usize = 2;
const PEOPLE: [Person; 3] = [
    Person {
        external_id: "hyg-ana",
        display_name: "Ana Haul",
        sex: Some("female"),
        body_mass_kg: Some(64.0),
        birth_year: Some(1980),
        exposure_start_year: Some(2000),
        retirement_age: Some(63),
        days_per_year: Some(220),
    },
    Person {
        external_id: "hyg-bo",
        display_name: "Bo Dozer",
        sex: Some("male"),
        body_mass_kg: Some(92.0),
        birth_year: Some(1970),
        exposure_start_year: Some(1990),
        retirement_age: Some(67),
        days_per_year: None,
    },
    Person {
        external_id: "hyg-cy",
        display_name: "Cy Newhire",
        sex: None,
        body_mass_kg: None,
        birth_year: None,
        exposure_start_year: None,
        retirement_age: None,
        days_per_year: None,
    },
];

/// One planned activity: operator, day of the week (0 = five days ago … 4 = yesterday), start time (UTC),
/// t_d, label, machine, and the recording's 4 Hz amplitude (m/s²), shock peak (m/s²) and length (s).
struct Planned {
    op: usize,
    day: usize,
    at: &'static str,
    hours: f64,
    activity: &'static str,
    vehicle: &'static str,
    amp: f64,
    shock: f64,
    seconds: f64,
}

const fn plan(
    op: usize,
    day: usize,
    at: &'static str,
    hours: f64,
    activity: &'static str,
    vehicle: &'static str,
    (amp, shock, seconds): (f64, f64, f64),
) -> Planned {
    Planned {
        op,
        day,
        at,
        hours,
        activity,
        vehicle,
        amp,
        shock,
        seconds,
    }
}

/// The JSON recordings of the week, uploaded with `measured_at`. Ana's day 3 and Bo's day 4 are quiet;
/// the loud ones are above the action value (the test checks which, by hand).
#[rustfmt::skip]
const WEEK: [Planned; 16] = [
    plan(ANA, 0, "06:30", 3.5, "loader, haul road", "loader-3", (1.6, 14.0, 45.0)),
    plan(ANA, 0, "11:00", 3.0, "loader, stockpile", "loader-3", (1.3, 10.0, 40.0)),
    plan(ANA, 1, "07:00", 2.5, "dozer, ripping", "dozer-9", (1.1, 18.0, 50.0)),
    plan(ANA, 1, "13:30", 1.0, "loader, yard run", "loader-3", (0.45, 4.0, 30.0)),
    plan(ANA, 3, "07:15", 1.0, "loader, wash bay", "loader-3", (0.3, 3.0, 35.0)),
    plan(ANA, 3, "10:00", 1.5, "loader, yard tidy", "loader-3", (0.25, 2.5, 30.0)),
    plan(BO, 0, "06:00", 4.0, "dozer, clearing", "dozer-9", (2.0, 22.0, 55.0)),
    plan(BO, 0, "11:30", 3.0, "dozer, finishing", "dozer-9", (1.7, 16.0, 40.0)),
    plan(BO, 2, "06:45", 3.0, "loader, loading", "loader-3", (1.2, 12.0, 45.0)),
    plan(BO, 2, "10:30", 2.0, "loader, trimming", "loader-3", (0.8, 9.0, 35.0)),
    plan(BO, 4, "07:00", 2.0, "dozer, spreading", "dozer-9", (0.9, 10.0, 40.0)),
    plan(BO, 4, "12:00", 1.0, "dozer, travel", "dozer-9", (0.35, 3.0, 30.0)),
    plan(CY, 1, "08:00", 2.0, "loader, loading", "loader-3", (0.7, 7.0, 35.0)),
    plan(CY, 1, "12:15", 1.5, "loader, travel", "loader-3", (0.5, 5.0, 30.0)),
    plan(CY, 3, "06:30", 3.0, "dozer, grading", "dozer-9", (1.0, 12.0, 45.0)),
    plan(CY, 3, "11:00", 1.0, "dozer, tidy", "dozer-9", (0.3, 3.0, 30.0)),
];
/// The activity the what-if varies (3 h → 2 h).
const WHAT_IF_BASE: usize = 1;
/// The activity re-assessed with another body mass (and 2.5 h instead of 1 h, so the day visibly changes).
const REASSESSED: usize = 4;
const REASSESSED_HOURS: f64 = 2.5;
const REASSESSED_MASS_KG: f64 = 70.0;

/// A recording of an operator's day as the test knows it, with its current assessment.
struct Rec {
    op: usize,
    date: NaiveDate,
    activity: &'static str,
    hours: f64,
    recording: String,
    assessment: String,
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_hygienists_week() {
    // 1. The webhook first: every day check of the week is made.
    let receiver = Receiver::start(&[], 200).await;
    let app = spawn_app_with(|c| c.webhook_allow_private = true, None).await;
    let secret = subscribe(&app, &receiver.url).await;

    let mut operator_ids = Vec::new();
    for person in &PEOPLE {
        operator_ids.push(create_operator(&app, person.body()).await);
    }
    let today = Utc::now().date_naive();
    let dates: Vec<NaiveDate> = (0..5)
        .map(|i| today - chrono::Duration::days(5 - i))
        .collect();

    // 2. The week's JSON recordings, each assessed with its own t_d and label; the subject from the
    // operator.
    let mut recs: Vec<Rec> = Vec::new();
    // The order in which activities joined each operator's day (for the webhook checks).
    let mut arrivals: BTreeMap<(usize, NaiveDate), Vec<usize>> = BTreeMap::new();
    for p in &WEEK {
        let date = dates[p.day];
        let query = format!(
            "?operator_id={}&vehicle_id={}&measured_at={date}T{}:00Z",
            PEOPLE[p.op].external_id, p.vehicle, p.at
        );
        let summary = upload(
            &app,
            telematics_json(p.seconds, p.amp, p.shock),
            "application/json",
            &query,
        )
        .await;
        assert_eq!(summary["measured_at_source"], "request", "{summary}");
        let recording = id_of(&summary);
        let done = assess(
            &app,
            json!({"recording_id": recording,
                   "exposure": {"daily_exposure_h": p.hours, "activity": p.activity}}),
        )
        .await;
        assert_subject(&done, &PEOPLE[p.op].subject(Some(date.year())), p.activity);
        arrivals.entry((p.op, date)).or_default().push(recs.len());
        recs.push(Rec {
            op: p.op,
            date,
            activity: p.activity,
            hours: p.hours,
            recording,
            assessment: id_of(&done),
        });
    }

    // 3. Ana's third activity of day 1: a CSV whose first ISO 8601 timestamp dates it.
    let start = dates[1]
        .and_hms_opt(9, 0, 0)
        .expect("a time of day")
        .and_utc();
    let summary = upload(
        &app,
        timestamped_csv(start, 30.0, 0.9, 8.0),
        "text/csv",
        "?operator_id=hyg-ana&vehicle_id=dozer-9",
    )
    .await;
    assert_eq!(summary["measured_at_source"], "file", "{summary}");
    let measured_at = summary["measured_at"]
        .as_str()
        .unwrap_or_else(|| panic!("the file dates the recording: {summary}"));
    let from_file = DateTime::parse_from_rfc3339(measured_at)
        .unwrap_or_else(|e| panic!("measured_at {measured_at:?} is not RFC 3339: {e}"));
    assert_eq!(
        from_file.with_timezone(&Utc),
        start,
        "the first sample's time"
    );
    let recording = id_of(&summary);
    let done = assess(
        &app,
        json!({"recording_id": recording,
               "exposure": {"daily_exposure_h": 2.0, "activity": "dozer, push"}}),
    )
    .await;
    // The file's year gives the age.
    assert_subject(
        &done,
        &PEOPLE[ANA].subject(Some(dates[1].year())),
        "the file-dated CSV",
    );
    arrivals
        .entry((ANA, dates[1]))
        .or_default()
        .push(recs.len());
    recs.push(Rec {
        op: ANA,
        date: dates[1],
        activity: "dozer, push",
        hours: 2.0,
        recording,
        assessment: id_of(&done),
    });

    // 4. Bo's third activity of day 2 comes without any time: undated until PATCHed.
    let summary = upload(
        &app,
        telematics_json(30.0, 0.6, 6.0),
        "application/json",
        "?operator_id=hyg-bo&vehicle_id=loader-3&file_name=cleanup.json",
    )
    .await;
    assert!(summary["measured_at"].is_null(), "{summary}");
    assert!(summary["measured_at_source"].is_null(), "{summary}");
    let undated = id_of(&summary);
    let undated_done = assess(
        &app,
        json!({"recording_id": undated,
               "exposure": {"daily_exposure_h": 1.5, "activity": "loader, cleanup"}}),
    )
    .await;
    let bo = app
        .get_json(&format!("/api/v1/operators/{}", operator_ids[BO]))
        .await;
    let listed = bo["undated_recordings"]
        .as_array()
        .unwrap_or_else(|| panic!("undated_recordings: {bo}"));
    assert_eq!(listed.len(), 1, "{bo}");
    assert_eq!(listed[0]["recording_id"], undated.as_str());
    assert_eq!(listed[0]["file_name"], "cleanup.json");
    assert!(listed[0]["measured_at"].is_null(), "{bo}");
    assert!(listed[0]["created_at"].is_string(), "{bo}");
    let warning = bo["warnings"]
        .as_array()
        .and_then(|w| w.iter().find(|w| w["code"] == "undated_recordings"))
        .unwrap_or_else(|| panic!("no undated_recordings warning: {bo}"));
    assert!(
        warning["message"]
            .as_str()
            .is_some_and(|m| m.contains("PATCH /api/v1/recordings/")),
        "{warning}"
    );
    for (op, id) in operator_ids.iter().enumerate().filter(|(op, _)| *op != BO) {
        let o = app.get_json(&format!("/api/v1/operators/{id}")).await;
        assert!(no_undated(&o), "{}: {o}", PEOPLE[op].external_id);
    }
    let bo_days = app
        .get_json(&format!("/api/v1/operators/{}/days", operator_ids[BO]))
        .await;
    assert!(
        !bo_days.to_string().contains(undated.as_str()),
        "an undated recording is in no day: {bo_days}"
    );
    let path = format!("/api/v1/recordings/{undated}");
    let refused = patch(&app, &path, json!({"measured_at": "yesterday morning"})).await;
    assert_eq!(problem(refused, 422).await["field"], "measured_at");
    let dated_at = format!("{}T14:00:00Z", dates[2]);
    let r = patch(&app, &path, json!({"measured_at": dated_at})).await;
    assert_eq!(r.status(), 200);
    let summary: Value = r.json().await.expect("the summary");
    assert_eq!(summary["measured_at"], dated_at.as_str());
    assert_eq!(summary["measured_at_source"], "request");
    let bo = app
        .get_json(&format!("/api/v1/operators/{}", operator_ids[BO]))
        .await;
    assert!(no_undated(&bo), "{bo}");
    arrivals.entry((BO, dates[2])).or_default().push(recs.len());
    recs.push(Rec {
        op: BO,
        date: dates[2],
        activity: "loader, cleanup",
        hours: 1.5,
        recording: undated,
        assessment: id_of(&undated_done),
    });

    // 5. A header in g uploaded as m/s²: refused where the file says it, accepted when overridden.
    let csv = g_csv(30.0);
    let p = problem(
        app.upload(csv.clone(), "text/csv", "?units=m/s2&sample_rate_hz=400")
            .await,
        422,
    )
    .await;
    assert_eq!(p["code"], "units_conflict", "{p}");
    assert_eq!(p["line"], 1, "the header is line 1: {p}");
    let column = p["column"]
        .as_u64()
        .unwrap_or_else(|| panic!("a header conflict names its column: {p}"));
    assert!((1..=3).contains(&column), "{p}");
    assert_eq!(
        p["field"],
        ["x_g", "y_g", "z_g"][column as usize - 1],
        "{p}"
    );
    let detail = p["detail"].as_str().expect("a detail");
    assert!(
        ["m/s2", "m/s^2", "m/s²"].iter().any(|u| detail.contains(u)),
        "the detail names the requested units: {detail}"
    );
    assert!(
        detail
            .split(|c: char| !c.is_alphanumeric())
            .any(|w| w == "g"),
        "the detail names the file's units: {detail}"
    );
    let summary = upload(
        &app,
        csv,
        "text/csv",
        "?units=m/s2&sample_rate_hz=400&units_override=true",
    )
    .await;
    assert!(
        has_warning(&summary["warnings"], "units_overridden"),
        "{summary}"
    );
    let overridden = assess(&app, json!({"recording_id": id_of(&summary)})).await;
    assert!(
        has_warning(
            &overridden["report"]["input"]["warnings"],
            "units_overridden"
        ),
        "{overridden}"
    );

    // 6. A what-if on one of Ana's activities changes nothing that counts.
    let pdf_dir = tempfile::tempdir().expect("a temp dir");
    let before = snapshot(&app, &operator_ids).await;
    let ana_pdf = operator_pdf(&app, &operator_ids[ANA], pdf_dir.path(), "ana-before").await;
    let base = recs[WHAT_IF_BASE].assessment.clone();
    let queued = post_202(
        &app,
        &format!("/api/v1/assessments/{base}/what-if"),
        json!({"daily_exposure_h": 2}),
    )
    .await;
    assert_eq!(queued["kind"], "scenario", "{queued}");
    assert_eq!(queued["baseline_assessment_id"], base.as_str());
    let scenario_id = id_of(&queued);
    let scenario = wait_done(&app, &scenario_id).await;
    assert_eq!(scenario["kind"], "scenario");
    assert_eq!(scenario["baseline_assessment_id"], base.as_str());
    assert!(scenario["superseded_by"].is_null(), "{scenario}");
    assert_eq!(f(&scenario["report"]["exposure"]["daily_exposure_h"]), 2.0);
    let baseline = app.get_json(&format!("/api/v1/assessments/{base}")).await;
    assert_current_measured(&baseline);
    assert_ne!(
        num(f(&scenario["report"]["iso2631_1"]["a8_ms2"])),
        num(f(&baseline["report"]["iso2631_1"]["a8_ms2"])),
        "the scenario's figures differ from its baseline's, so a leak would show"
    );
    let scenarios = app.get_json("/api/v1/assessments?kind=scenario").await;
    assert_eq!(
        ids(&scenarios),
        std::slice::from_ref(&scenario_id),
        "{scenarios}"
    );
    let measured = app.get_json("/api/v1/assessments?kind=measured").await;
    let measured_ids = ids(&measured);
    assert!(measured_ids.contains(&base), "{measured}");
    assert!(!measured_ids.contains(&scenario_id), "{measured}");
    assert_eq!(
        snapshot(&app, &operator_ids).await,
        before,
        "days, working lives and the fleet list are the same with the scenario"
    );
    let ana_pdf_with_scenario =
        operator_pdf(&app, &operator_ids[ANA], pdf_dir.path(), "ana-scenario").await;
    assert_eq!(
        without_generation_time(&ana_pdf_with_scenario),
        without_generation_time(&ana_pdf),
        "the operator PDF is the same with the scenario"
    );

    // 7. Re-assessing Ana's wash-bay recording with another body mass (and 2.5 h).
    let ana_days_path = format!("/api/v1/operators/{}/days", operator_ids[ANA]);
    let ana_days_before = app.get_json(&ana_days_path).await;
    let old_id = recs[REASSESSED].assessment.clone();
    let reassessed_date = recs[REASSESSED].date;
    let reports = current_reports(&app, &recs).await;
    let class_before = hand_days(&recs, &reports, ANA)[&reassessed_date].class();
    let new = assess(
        &app,
        json!({"recording_id": recs[REASSESSED].recording,
               "exposure": {"daily_exposure_h": REASSESSED_HOURS, "activity": recs[REASSESSED].activity},
               "subject": {"body_mass_kg": REASSESSED_MASS_KG}}),
    )
    .await;
    let new_id = id_of(&new);
    let old = app.get_json(&format!("/api/v1/assessments/{old_id}")).await;
    assert_eq!(old["superseded_by"], new_id.as_str(), "{old}");
    assert_eq!(old["kind"], "measured");
    let mut subject = PEOPLE[ANA].subject(Some(reassessed_date.year()));
    subject[1] = ("body_mass_kg", json!(REASSESSED_MASS_KG), "request");
    assert_subject(&new, &subject, "the re-assessment");
    recs[REASSESSED].assessment = new_id.clone();
    recs[REASSESSED].hours = REASSESSED_HOURS;
    let reports = current_reports(&app, &recs).await;
    let hand = hand_days(&recs, &reports, ANA);
    check_days(&app, &operator_ids[ANA], &hand, "Ana, re-assessed").await;
    let reassessed_state = hand[&reassessed_date].clone();
    assert_ne!(
        app.get_json(&ana_days_path).await,
        ana_days_before,
        "the day takes the new figures"
    );
    // Its day check runs while it is current: wait for what it announces before deleting it.
    if reassessed_state.class() > class_before {
        wait_for_day_event(
            &receiver,
            &operator_ids[ANA],
            reassessed_date,
            EVENTS[reassessed_state.class()],
        )
        .await;
    } else {
        tokio::time::sleep(Duration::from_millis(500)).await;
    }

    // 8. Deleting it: the old one is current again, the day its old self.
    let path = format!("/api/v1/assessments/{new_id}");
    let r = app
        .client
        .delete(app.url(&path))
        .bearer_auth(&app.api_key)
        .send()
        .await
        .expect("request sent");
    assert_eq!(r.status(), 204);
    problem(app.get(&path).send().await.expect("request sent"), 404).await;
    let old = app.get_json(&format!("/api/v1/assessments/{old_id}")).await;
    assert_current_measured(&old);
    recs[REASSESSED].assessment = old_id;
    recs[REASSESSED].hours = WEEK[REASSESSED].hours;
    assert_eq!(
        app.get_json(&ana_days_path).await,
        ana_days_before,
        "the day is back to the old assessment's figures"
    );

    // 9. The checks. Days by hand from each current assessment's report.
    let reports = current_reports(&app, &recs).await;
    let today = Utc::now().date_naive();
    let mut fleet_want = Vec::new();
    let mut classes = BTreeSet::new();
    let mut all_days = Vec::new();
    for (op, person) in PEOPLE.iter().enumerate() {
        let who = person.external_id;
        let hand = hand_days(&recs, &reports, op);
        check_days(&app, &operator_ids[op], &hand, who).await;
        classes.extend(hand.values().map(HandDay::class));

        // The working life: each year's S̄ and R by hand from the days' S_ed.
        let s_ed: BTreeMap<NaiveDate, f64> = hand.iter().map(|(d, h)| (*d, h.s_ed)).collect();
        let wl = app
            .get(&format!(
                "/api/v1/operators/{}/working-life",
                operator_ids[op]
            ))
            .send()
            .await
            .expect("request sent");
        let r = match hand_working_life(person, &s_ed, today) {
            Some(life) => {
                assert_eq!(wl.status(), 200, "{who}");
                let api: Value = wl.json().await.expect("json");
                assert_working_life(&api, &life, who);
                Some(life.r_at_retirement)
            }
            None => {
                assert_eq!(problem(wl, 422).await["field"], "birth_year", "{who}");
                None
            }
        };
        let window: Vec<&HandDay> = hand
            .iter()
            .filter(|(d, _)| (today - chrono::Duration::days(29)..=today).contains(*d))
            .map(|(_, h)| h)
            .collect();
        fleet_want.push(FleetWant {
            external_id: who,
            r,
            days: window.len(),
            max_a8: window.iter().map(|h| h.a8).reduce(f64::max),
            max_vdv: window.iter().map(|h| h.vdv).reduce(f64::max),
            s_ed: sixth_power_mean(window.iter().map(|h| h.s_ed)),
            max_s_ed: window.iter().map(|h| h.s_ed).reduce(f64::max),
        });
        all_days.push(hand);
    }
    assert!(
        classes.contains(&0) && classes.iter().any(|&c| c > 0),
        "the week has a day below the action value and one above it: {classes:?}"
    );

    // The fleet, in the risk order src/fleet.rs defines, from the figures by hand.
    let fleet = app.get_json("/api/v1/operators?sort=risk").await;
    let items = fleet["items"].as_array().expect("items");
    let mut order: Vec<&FleetWant> = fleet_want.iter().collect();
    order.sort_by(|a, b| risk_order(a, b));
    let listed: Vec<&str> = items
        .iter()
        .map(|o| o["external_id"].as_str().expect("external_id"))
        .collect();
    let wanted: Vec<&str> = order.iter().map(|w| w.external_id).collect();
    assert_eq!(listed, wanted, "{fleet}");
    for (item, want) in items.iter().zip(&order) {
        assert_fleet_item(item, want);
    }

    // The operator PDFs name every day with its A(8) as the PDF prints it, and never the scenario.
    for (op, hand) in all_days.iter().enumerate() {
        let text = operator_pdf(
            &app,
            &operator_ids[op],
            pdf_dir.path(),
            PEOPLE[op].external_id,
        )
        .await;
        for (date, day) in hand {
            let date = date.to_string();
            let a8 = format!("{} ({})", num(day.a8), day.a8_axis);
            assert!(text.contains(&date), "{date} not in the PDF: {text}");
            assert!(
                text.contains(&a8),
                "{date}'s A(8) {a8:?} not in the PDF: {text}"
            );
        }
        assert!(
            !text.contains(&scenario_id),
            "the scenario in the PDF: {text}"
        );
        if op == ANA {
            // Re-assessed and deleted: exactly the document of before the scenario.
            assert_eq!(
                without_generation_time(&text),
                without_generation_time(&ana_pdf)
            );
        }
    }

    // The day webhooks. A day check sees the day as it is when it runs: some prefix of the activities in
    // the order they joined the day (or, for the re-assessed day, its re-assessed state). A day is
    // announced once per class it reaches; its highest announcement is its highest class.
    let mut states: BTreeMap<(usize, NaiveDate), Vec<HandDay>> = BTreeMap::new();
    let mut want_level: BTreeMap<(usize, NaiveDate), usize> = BTreeMap::new();
    for (&(op, date), order) in &arrivals {
        let parts: Vec<(&str, &Value)> = order
            .iter()
            .map(|&i| (recs[i].assessment.as_str(), &reports[&recs[i].assessment]))
            .collect();
        let mut prefixes: Vec<HandDay> = (1..=parts.len()).map(|n| combine(&parts[..n])).collect();
        let mut level = prefixes.last().expect("a day has an activity").class();
        if (op, date) == (ANA, reassessed_date) {
            level = level.max(reassessed_state.class());
            prefixes.push(reassessed_state.clone());
        }
        states.insert((op, date), prefixes);
        want_level.insert((op, date), level);
    }
    for (&(op, date), &level) in &want_level {
        if level > 0 {
            wait_for_day_event(&receiver, &operator_ids[op], date, EVENTS[level]).await;
        }
    }
    tokio::time::sleep(Duration::from_millis(1500)).await;
    let mut announced: BTreeSet<(usize, NaiveDate, usize)> = BTreeSet::new();
    let mut messages = BTreeSet::new();
    for r in receiver.received() {
        // A retried delivery carries the same webhook-id: one message.
        if !messages.insert(r.header("webhook-id").to_owned()) {
            continue;
        }
        let received_s = now_s() - r.at.elapsed().as_secs() as i64;
        verify(&secret, &r.headers, &r.body, received_s).unwrap_or_else(|e| panic!("{e}: {r:?}"));
        let event = r.json();
        let level = EVENTS
            .iter()
            .position(|t| event["type"] == *t)
            .filter(|&l| l > 0)
            .unwrap_or_else(|| panic!("not a day event: {event}"));
        let data = &event["data"];
        let assessment = data["assessment_id"].as_str().expect("assessment_id");
        assert_ne!(assessment, scenario_id, "a scenario's day check: {event}");
        let op = operator_ids
            .iter()
            .position(|id| data["operator_id"] == id.as_str())
            .unwrap_or_else(|| panic!("unknown operator: {event}"));
        let date: NaiveDate = data["date"]
            .as_str()
            .and_then(|d| d.parse().ok())
            .unwrap_or_else(|| panic!("a date: {event}"));
        let candidates = states
            .get(&(op, date))
            .unwrap_or_else(|| panic!("an event for a day nobody worked: {event}"));
        let state = candidates
            .iter()
            .find(|s| near(f(&data["a8_ms2"]), s.a8) && near(f(&data["vdv_ms175"]), s.vdv))
            .unwrap_or_else(|| panic!("the event's figures are no state of the day: {event}"));
        assert_eq!(state.class(), level, "{event}");
        assert_eq!(
            data["eu_2002_44"]["a8"],
            CLASSES[state.a8_class()],
            "{event}"
        );
        assert_eq!(
            data["eu_2002_44"]["vdv"],
            CLASSES[state.vdv_class()],
            "{event}"
        );
        let of_day = |r: &Rec| r.op == op && r.date == date;
        assert!(
            recs.iter().any(|r| of_day(r) && r.assessment == assessment)
                || (assessment == new_id && (op, date) == (ANA, reassessed_date)),
            "the event names an assessment of another day: {event}"
        );
        assert!(
            recs.iter()
                .any(|r| of_day(r) && data["recording_id"] == r.recording.as_str()),
            "{event}"
        );
        assert!(
            announced.insert((op, date, level)),
            "announced twice at one class: {event}"
        );
    }
    for (&(op, date), &level) in &want_level {
        let highest = announced
            .iter()
            .filter(|(o, d, _)| (*o, *d) == (op, date))
            .map(|(_, _, l)| *l)
            .max()
            .unwrap_or(0);
        assert_eq!(
            highest, level,
            "{} {date}: announced up to class {highest}, the day reached {level}",
            PEOPLE[op].external_id
        );
    }
    app.stop().await;
}

// ---------------------------------------------------------------------------------------------------------
// The subject and the views

impl Person {
    fn body(&self) -> Value {
        let mut body = json!({"external_id": self.external_id, "display_name": self.display_name});
        if let Some(v) = self.sex {
            body["sex"] = json!(v);
        }
        if let Some(v) = self.body_mass_kg {
            body["body_mass_kg"] = json!(v);
        }
        for (field, v) in [
            ("birth_year", self.birth_year),
            ("exposure_start_year", self.exposure_start_year),
            ("retirement_age", self.retirement_age),
            ("days_per_year", self.days_per_year),
        ] {
            if let Some(v) = v {
                body[field] = json!(v);
            }
        }
        body
    }

    fn retirement_age(&self) -> i32 {
        self.retirement_age.unwrap_or(65)
    }

    fn days_per_year(&self) -> i32 {
        self.days_per_year.unwrap_or(240)
    }

    /// (field, value, source) of each subject figure an assessment request without a subject gets for a
    /// measurement in `year`, by the contract's rules: the profile where it says, else the old defaults
    /// (male, 75 kg, age_start 20, 45 years, age = age_start + exposure_years).
    fn subject(&self, year: Option<i32>) -> Vec<(&'static str, Value, &'static str)> {
        let given = |known: bool| if known { "operator" } else { "default" };
        let (age_start, exposure_years, known) = match (self.birth_year, self.exposure_start_year) {
            (Some(born), Some(start)) => {
                (start - born, self.retirement_age() - (start - born), true)
            }
            _ => (20, 45, false),
        };
        let (age, age_known) = match (self.birth_year, year) {
            (Some(born), Some(year)) => (year - born, true),
            _ => (age_start + exposure_years, false),
        };
        vec![
            (
                "sex",
                json!(self.sex.unwrap_or("male")),
                given(self.sex.is_some()),
            ),
            (
                "body_mass_kg",
                json!(self.body_mass_kg.unwrap_or(75.0)),
                given(self.body_mass_kg.is_some()),
            ),
            ("age_years", json!(age), given(age_known)),
            ("age_start_years", json!(age_start), given(known)),
            ("exposure_years", json!(exposure_years), given(known)),
            ("days_per_year", json!(self.days_per_year()), "operator"),
        ]
    }
}

/// The report's `subject.source` and `exposure` are `want`; the view's `request.source` is the same; the
/// view is a current measured one.
fn assert_subject(view: &Value, want: &[(&str, Value, &str)], what: &str) {
    assert_current_measured(view);
    let report = &view["report"];
    let sources = &report["subject"]["source"];
    for (field, value, source) in want {
        assert_eq!(
            sources[*field], *source,
            "{what}: source of {field}: {sources}"
        );
        let got = &report["exposure"][*field];
        if value.is_string() {
            assert_eq!(got, value, "{what}: {field}");
        } else {
            assert_eq!(got.as_f64(), value.as_f64(), "{what}: {field} = {got}");
        }
    }
    assert_eq!(
        view["request"]["source"], *sources,
        "{what}: request.source"
    );
}

/// A measured assessment that nothing supersedes (a done one is its recording's current one).
fn assert_current_measured(view: &Value) {
    assert_eq!(view["kind"], "measured", "{view}");
    assert!(view.get("baseline_assessment_id").is_none(), "{view}");
    assert!(
        view.get("superseded_by").is_some_and(Value::is_null),
        "superseded_by is null: {view}"
    );
}

/// An operator without undated recordings: an empty `undated_recordings` (or none) and no such warning.
fn no_undated(operator: &Value) -> bool {
    operator["undated_recordings"]
        .as_array()
        .is_none_or(Vec::is_empty)
        && !operator["warnings"]
            .as_array()
            .is_some_and(|w| w.iter().any(|w| w["code"] == "undated_recordings"))
}

fn has_warning(warnings: &Value, code: &str) -> bool {
    warnings.as_array().is_some_and(|w| {
        w.iter()
            .any(|w| w["code"] == code && w["message"].as_str().is_some_and(|m| !m.is_empty()))
    })
}

// ---------------------------------------------------------------------------------------------------------
// Days by hand

/// An operator's day computed here from its activities' reports.
#[derive(Clone, Debug)]
struct HandDay {
    /// Assessment id → (label, t_d h).
    activities: BTreeMap<String, (String, f64)>,
    duration_h: f64,
    a8_axes: [f64; 3],
    a8: f64,
    a8_axis: &'static str,
    vdv_axes: [f64; 3],
    vdv: f64,
    vdv_axis: &'static str,
    dose_axes: [f64; 3],
    s_ed: f64,
}

impl HandDay {
    fn a8_class(&self) -> usize {
        class(self.a8, A8_ACTION_LIMIT)
    }

    fn vdv_class(&self) -> usize {
        class(self.vdv, VDV_ACTION_LIMIT)
    }

    /// The day's class: the higher of its A(8)'s and its VDV's.
    fn class(&self) -> usize {
        self.a8_class().max(self.vdv_class())
    }
}

/// 0 below the action value, 1 above it (strictly), 2 above the limit value.
fn class(value: f64, (action, limit): (f64, f64)) -> usize {
    if value > limit {
        2
    } else if value > action {
        1
    } else {
        0
    }
}

/// The highest axis (z first on a tie, then x, then y) and its value.
fn highest(values: [f64; 3]) -> (&'static str, f64) {
    let mut best = ("z", values[2]);
    for k in [0usize, 1] {
        if values[k] > best.1 {
            best = (AXES[k], values[k]);
        }
    }
    best
}

/// A day of `parts` (assessment id, report): per axis A_j(8) = √(Σ A_j,i(8)²), VDV_j = (Σ VDV_j,i⁴)^¼
/// (Directive 2002/44/EC Annex A.1), D_kd = [Σ D_k,i⁶ t_d,i / t_m,i]^(1/6) and S_ed = [Σ_k (m_k D_kd)⁶]^(1/6)
/// (ISO 2631-5:2004), the day's A(8) and VDV the highest axis.
fn combine(parts: &[(&str, &Value)]) -> HandDay {
    let (mut a8_2, mut vdv_4, mut dose_6) = ([0.0f64; 3], [0.0f64; 3], [0.0f64; 3]);
    let mut activities = BTreeMap::new();
    let mut duration_h = 0.0f64;
    for (id, report) in parts {
        let t_d_s = f(&report["exposure"]["daily_exposure_h"]) * 3600.0;
        let t_m_s = f(&report["iso2631_5"]["measured_s"]);
        for (k, axis) in AXES.iter().enumerate() {
            let whole_body = &report["iso2631_1"]["axes"][axis];
            a8_2[k] += f(&whole_body["a8_ms2"]).powi(2);
            vdv_4[k] += f(&whole_body["vdv_daily_ms175"]).powi(4);
            dose_6[k] += f(&report["iso2631_5"]["axes"][axis]["dose_ms2"]).powi(6) * t_d_s / t_m_s;
        }
        duration_h += t_d_s / 3600.0;
        let label = report["exposure"]["activity"]
            .as_str()
            .unwrap_or("")
            .to_owned();
        activities.insert((*id).to_owned(), (label, t_d_s / 3600.0));
    }
    let a8_axes = a8_2.map(f64::sqrt);
    let vdv_axes = vdv_4.map(|v| v.powf(0.25));
    let dose_axes = dose_6.map(|d| d.powf(1.0 / 6.0));
    let s_ed = (0..3)
        .map(|k| (M_K[k] * dose_axes[k]).powi(6))
        .sum::<f64>()
        .powf(1.0 / 6.0);
    let (a8_axis, a8) = highest(a8_axes);
    let (vdv_axis, vdv) = highest(vdv_axes);
    HandDay {
        activities,
        duration_h,
        a8_axes,
        a8,
        a8_axis,
        vdv_axes,
        vdv,
        vdv_axis,
        dose_axes,
        s_ed,
    }
}

/// Operator `op`'s days from the current assessments of `recs`, by date.
fn hand_days(
    recs: &[Rec],
    reports: &HashMap<String, Value>,
    op: usize,
) -> BTreeMap<NaiveDate, HandDay> {
    let mut by_day: BTreeMap<NaiveDate, Vec<(&str, &Value)>> = BTreeMap::new();
    for r in recs.iter().filter(|r| r.op == op) {
        let report = &reports[&r.assessment];
        assert_eq!(
            report["exposure"]["activity"], r.activity,
            "{}",
            r.assessment
        );
        assert_eq!(
            f(&report["exposure"]["daily_exposure_h"]),
            r.hours,
            "{}",
            r.assessment
        );
        by_day
            .entry(r.date)
            .or_default()
            .push((r.assessment.as_str(), report));
    }
    by_day
        .into_iter()
        .map(|(date, parts)| (date, combine(&parts)))
        .collect()
}

/// The report of each recording's current assessment (asserting it is the current measured one).
async fn current_reports(app: &TestApp, recs: &[Rec]) -> HashMap<String, Value> {
    let mut reports = HashMap::new();
    for r in recs {
        let view = app
            .get_json(&format!("/api/v1/assessments/{}", r.assessment))
            .await;
        assert_eq!(view["status"], "done", "{view}");
        assert_current_measured(&view);
        reports.insert(r.assessment.clone(), view["report"].clone());
    }
    reports
}

/// `GET /api/v1/operators/{id}/days` is exactly `hand`, day by day, oldest first.
async fn check_days(
    app: &TestApp,
    operator_id: &str,
    hand: &BTreeMap<NaiveDate, HandDay>,
    who: &str,
) {
    let days = app
        .get_json(&format!("/api/v1/operators/{operator_id}/days"))
        .await;
    let days = days
        .as_array()
        .unwrap_or_else(|| panic!("{who}: days are a list: {days}"));
    let dates: Vec<&str> = days
        .iter()
        .map(|d| d["date"].as_str().expect("a date"))
        .collect();
    let want: Vec<String> = hand.keys().map(NaiveDate::to_string).collect();
    assert_eq!(dates, want, "{who}: the days");
    for (day, (date, h)) in days.iter().zip(hand) {
        assert_day(day, h, &format!("{who} {date}"));
    }
}

fn assert_day(api: &Value, hand: &HandDay, what: &str) {
    let listed = api["activities"].as_array().expect("activities");
    let activities: BTreeMap<String, (String, f64)> = listed
        .iter()
        .map(|a| {
            let id = a["assessment_id"]
                .as_str()
                .expect("assessment_id")
                .to_owned();
            let label = a["activity"].as_str().unwrap_or("").to_owned();
            (id, (label, f(&a["duration_h"])))
        })
        .collect();
    assert_eq!(listed.len(), hand.activities.len(), "{what}: {api}");
    assert_eq!(
        activities.keys().collect::<Vec<_>>(),
        hand.activities.keys().collect::<Vec<_>>(),
        "{what}: the day's activities are its recordings' current measured assessments"
    );
    for (id, (label, hours)) in &hand.activities {
        assert_eq!(&activities[id].0, label, "{what}: {id}'s label");
        close(activities[id].1, *hours, &format!("{what}: {id}'s t_d"));
    }
    close(
        f(&api["duration_h"]),
        hand.duration_h,
        &format!("{what}: Σ t_d"),
    );
    for (k, axis) in AXES.iter().enumerate() {
        close(
            f(&api["a8_axes_ms2"][axis]),
            hand.a8_axes[k],
            &format!("{what}: A_{axis}(8)"),
        );
        close(
            f(&api["vdv_axes_ms175"][axis]),
            hand.vdv_axes[k],
            &format!("{what}: VDV_{axis}"),
        );
        close(
            f(&api["daily_dose_ms2"][axis]),
            hand.dose_axes[k],
            &format!("{what}: D_{axis}d"),
        );
    }
    close(f(&api["a8_ms2"]), hand.a8, &format!("{what}: A(8)"));
    assert_eq!(api["a8_axis"], hand.a8_axis, "{what}");
    close(f(&api["vdv_ms175"]), hand.vdv, &format!("{what}: VDV"));
    assert_eq!(api["vdv_axis"], hand.vdv_axis, "{what}");
    close(f(&api["s_ed_mpa"]), hand.s_ed, &format!("{what}: S_ed"));
    assert_eq!(api["eu_2002_44"]["a8"], CLASSES[hand.a8_class()], "{what}");
    assert_eq!(
        api["eu_2002_44"]["vdv"],
        CLASSES[hand.vdv_class()],
        "{what}"
    );
}

// ---------------------------------------------------------------------------------------------------------
// Working lives and the fleet by hand

struct HandYear {
    year: i32,
    basis: &'static str,
    recorded_days: usize,
    s_bar: f64,
    r_cumulative: f64,
}

struct HandLife {
    days_per_year: i32,
    years: Vec<HandYear>,
    r_at_retirement: f64,
}

/// (mean of v⁶)^(1/6); None for no values.
fn sixth_power_mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let v: Vec<f64> = values.collect();
    (!v.is_empty())
        .then(|| (v.iter().map(|s| s.powi(6)).sum::<f64>() / v.len() as f64).powf(1.0 / 6.0))
}

/// The working life (DESIGN.md, core/src/working_life.rs docs) from the days' S_ed: each calendar year
/// from the exposure start to birth + retirement age; a recorded year's S̄ = (mean S_ed⁶)^(1/6), a year
/// before the first recorded one the earliest's, a later past year the latest earlier one's, a future year
/// the 365 days ending today's; R = [Σ (S̄ N^(1/6) / (6.75 − 0.066·age − 0.25))⁶]^(1/6). None without a
/// birth year.
fn hand_working_life(
    person: &Person,
    days: &BTreeMap<NaiveDate, f64>,
    today: NaiveDate,
) -> Option<HandLife> {
    let born = person.birth_year?;
    let start = person
        .exposure_start_year
        .unwrap_or_else(|| days.keys().next().expect("a day").year());
    let last = born + person.retirement_age();
    let n = f64::from(person.days_per_year());
    let mut by_year: BTreeMap<i32, Vec<f64>> = BTreeMap::new();
    for (date, s) in days {
        by_year.entry(date.year()).or_default().push(*s);
    }
    let recorded: BTreeMap<i32, (f64, usize)> = by_year
        .iter()
        .map(|(y, v)| {
            (
                *y,
                (sixth_power_mean(v.iter().copied()).expect("days"), v.len()),
            )
        })
        .collect();
    let (&earliest_year, &(earliest_s, _)) = recorded.iter().next()?;
    let window = days
        .iter()
        .filter(|(d, _)| (0..365).contains(&(today - **d).num_days()))
        .map(|(_, s)| *s);
    let projected = sixth_power_mean(window)
        .unwrap_or_else(|| recorded.values().next_back().expect("a year").0);
    let mut sum6 = 0.0f64;
    let mut years = Vec::new();
    for year in start..=last {
        let (basis, recorded_days, s_bar) = match recorded.get(&year) {
            Some(&(s, count)) => ("recorded", count, s),
            None if year > today.year() => ("projected", 0, projected),
            None if year < earliest_year => ("assumed", 0, earliest_s),
            None => (
                "assumed",
                0,
                recorded
                    .range(..year)
                    .next_back()
                    .expect("an earlier year")
                    .1
                    .0,
            ),
        };
        let age = f64::from(year - born);
        sum6 += (s_bar * n.powf(1.0 / 6.0) / (6.75 - 0.066 * age - 0.25)).powi(6);
        years.push(HandYear {
            year,
            basis,
            recorded_days,
            s_bar,
            r_cumulative: sum6.powf(1.0 / 6.0),
        });
    }
    Some(HandLife {
        days_per_year: person.days_per_year(),
        years,
        r_at_retirement: sum6.powf(1.0 / 6.0),
    })
}

fn assert_working_life(api: &Value, hand: &HandLife, who: &str) {
    assert_eq!(
        f(&api["days_per_year"]),
        f64::from(hand.days_per_year),
        "{who}"
    );
    let years = api["years"].as_array().expect("years");
    assert_eq!(years.len(), hand.years.len(), "{who}: years");
    for (y, h) in years.iter().zip(&hand.years) {
        let what = format!("{who} {}", h.year);
        assert_eq!(y["year"], h.year, "{what}");
        assert_eq!(y["basis"], h.basis, "{what}");
        assert_eq!(y["recorded_days"], h.recorded_days, "{what}: recorded days");
        close(f(&y["s_ed_mpa"]), h.s_bar, &format!("{what}: S̄"));
        close(
            f(&y["r_cumulative"]),
            h.r_cumulative,
            &format!("{what}: R so far"),
        );
    }
    close(
        f(&api["r_at_retirement"]),
        hand.r_at_retirement,
        &format!("{who}: R at retirement"),
    );
}

/// What the fleet list should say of an operator.
struct FleetWant {
    external_id: &'static str,
    r: Option<f64>,
    days: usize,
    max_a8: Option<f64>,
    max_vdv: Option<f64>,
    s_ed: Option<f64>,
    max_s_ed: Option<f64>,
}

/// The risk order of src/fleet.rs, restated: R at retirement, highest first; then (those without R after
/// those with it) the last 30 days' highest A(8), then VDV; unknown figures last.
fn risk_order(a: &FleetWant, b: &FleetWant) -> Ordering {
    fn desc(a: Option<f64>, b: Option<f64>) -> Ordering {
        match (a, b) {
            (Some(a), Some(b)) => b.total_cmp(&a),
            (Some(_), None) => Ordering::Less,
            (None, Some(_)) => Ordering::Greater,
            (None, None) => Ordering::Equal,
        }
    }
    desc(a.r, b.r)
        .then_with(|| desc(a.max_a8, b.max_a8))
        .then_with(|| desc(a.max_vdv, b.max_vdv))
}

fn assert_fleet_item(item: &Value, want: &FleetWant) {
    let who = want.external_id;
    let opt = |got: &Value, want: Option<f64>, what: &str| match want {
        Some(w) => close(f(got), w, &format!("{who}: {what}")),
        None => assert!(got.is_null(), "{who}: {what} is null: {got}"),
    };
    opt(&item["r_at_retirement"], want.r, "R at retirement");
    let last30 = &item["last_30_days"];
    assert_eq!(last30["days"], want.days, "{who}: {last30}");
    opt(&last30["max_a8_ms2"], want.max_a8, "highest A(8)");
    opt(&last30["max_vdv_ms175"], want.max_vdv, "highest VDV");
    opt(&last30["s_ed_mpa"], want.s_ed, "S̄ of 30 days");
    opt(&last30["max_s_ed_mpa"], want.max_s_ed, "highest S_ed");
}

// ---------------------------------------------------------------------------------------------------------
// Webhooks and snapshots

async fn subscribe(app: &TestApp, url: &str) -> String {
    let r = app
        .post("/api/v1/webhooks")
        .json(&json!({"url": url, "events": [EVENTS[1], EVENTS[2]]}))
        .send()
        .await
        .expect("request sent");
    assert_eq!(r.status(), 201);
    let created: Value = r.json().await.expect("json");
    created["secret"]
        .as_str()
        .expect("the secret, shown once")
        .to_owned()
}

/// Waits (at most 60 s) for an `event` of the operator's `date`.
async fn wait_for_day_event(receiver: &Receiver, operator_id: &str, date: NaiveDate, event: &str) {
    let date = date.to_string();
    for _ in 0..1200 {
        if receiver.received().iter().any(|r| {
            let body = r.json();
            body["type"] == event
                && body["data"]["operator_id"] == operator_id
                && body["data"]["date"] == date.as_str()
        }) {
            return;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    let got: Vec<Value> = receiver.received().iter().map(|r| r.json()).collect();
    panic!("no {event} for {operator_id} on {date}: {got:?}");
}

/// Everything a scenario must not change: each operator's days and working life, and the fleet list.
async fn snapshot(app: &TestApp, operator_ids: &[String]) -> Vec<Value> {
    let mut out = Vec::new();
    for id in operator_ids {
        out.push(app.get_json(&format!("/api/v1/operators/{id}/days")).await);
        let r = app
            .get(&format!("/api/v1/operators/{id}/working-life"))
            .send()
            .await
            .expect("request sent");
        let status = r.status().as_u16();
        let body: Value = r.json().await.expect("json");
        out.push(match status {
            200 => body,
            _ => json!({"status": status, "code": body["code"], "field": body["field"]}),
        });
    }
    out.push(app.get_json("/api/v1/operators?sort=risk").await);
    out
}

/// The operator PDF's text.
async fn operator_pdf(
    app: &TestApp,
    operator_id: &str,
    dir: &std::path::Path,
    name: &str,
) -> String {
    let r = app
        .get(&format!("/api/v1/operators/{operator_id}/report.pdf"))
        .send()
        .await
        .expect("request sent");
    assert_eq!(r.status(), 200);
    assert_eq!(r.headers()["content-type"], "application/pdf");
    let file = dir.join(format!("{name}.pdf"));
    std::fs::write(&file, r.bytes().await.expect("the PDF")).expect("written");
    pdf::text(&file)
}

/// The text with the subtitle's generation time (`generated 2026-…Z`) blanked.
fn without_generation_time(text: &str) -> String {
    match text.split_once(" generated ") {
        Some((head, tail)) => {
            let rest = tail.split_once(' ').map_or("", |(_, rest)| rest);
            format!("{head} generated … {rest}")
        }
        None => text.to_owned(),
    }
}

// ---------------------------------------------------------------------------------------------------------
// HTTP

async fn create_operator(app: &TestApp, body: Value) -> String {
    let r = app
        .post("/api/v1/operators")
        .json(&body)
        .send()
        .await
        .expect("request sent");
    let status = r.status();
    let created: Value = r.json().await.expect("json");
    assert_eq!(status, 201, "{created}");
    id_of(&created)
}

/// Uploads and returns the recording summary (asserting 201).
async fn upload(app: &TestApp, body: String, content_type: &str, query: &str) -> Value {
    let r = app.upload(body, content_type, query).await;
    let status = r.status();
    let summary: Value = r.json().await.expect("json");
    assert_eq!(status, 201, "{query}: {summary}");
    summary
}

async fn post_202(app: &TestApp, path: &str, body: Value) -> Value {
    let r = app
        .post(path)
        .json(&body)
        .send()
        .await
        .expect("request sent");
    let status = r.status();
    let queued: Value = r.json().await.expect("json");
    assert_eq!(status, 202, "{path}: {queued}");
    queued
}

async fn wait_done(app: &TestApp, id: &str) -> Value {
    let done = app.wait_finished(id).await;
    assert_eq!(done["status"], "done", "{done}");
    done
}

/// Queues a measured assessment and returns it done.
async fn assess(app: &TestApp, body: Value) -> Value {
    let queued = post_202(app, "/api/v1/assessments", body).await;
    assert_current_measured(&queued);
    wait_done(app, &id_of(&queued)).await
}

async fn patch(app: &TestApp, path: &str, body: Value) -> reqwest::Response {
    app.client
        .patch(app.url(path))
        .bearer_auth(&app.api_key)
        .json(&body)
        .send()
        .await
        .expect("request sent")
}

fn id_of(v: &Value) -> String {
    v["id"]
        .as_str()
        .unwrap_or_else(|| panic!("no id: {v}"))
        .to_owned()
}

fn ids(list: &Value) -> Vec<String> {
    list["items"]
        .as_array()
        .unwrap_or_else(|| panic!("items: {list}"))
        .iter()
        .map(id_of)
        .collect()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-12)
}

fn close(a: f64, b: f64, what: &str) {
    assert!(near(a, b), "{what}: {a} != {b} (hand)");
}

// ---------------------------------------------------------------------------------------------------------
// Recordings

/// Seat accelerations x, y, z of `seconds` at 400 Hz, m/s²: gravity on z, a 4 Hz sine of `amp` with a
/// 7.3 Hz third of it, quieter x and y, and two 50 ms half-sine shocks (peak `shock`, then 0.7 of it) so
/// ISO 2631-5 has peaks to dose.
fn seat_signals(seconds: f64, amp: f64, shock: f64) -> [Vec<f64>; 3] {
    let n = (seconds * RATE_HZ).round() as usize;
    let tau = std::f64::consts::TAU;
    let pulse = |t: f64, at: f64| {
        let width = 0.05;
        if (at..at + width).contains(&t) {
            (std::f64::consts::PI * (t - at) / width).sin()
        } else {
            0.0
        }
    };
    let round = |v: f64| (v * 1e4).round() / 1e4;
    let (mut x, mut y, mut z) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for k in 0..n {
        let t = k as f64 / RATE_HZ;
        let shocks = shock * pulse(t, 0.31 * seconds) + 0.7 * shock * pulse(t, 0.72 * seconds);
        let vertical = (tau * 4.0 * t).sin() + 0.35 * (tau * 7.3 * t + 0.4).sin();
        z.push(round(G_MS2 + amp * vertical + shocks));
        x.push(round(
            0.22 * amp * (tau * 1.9 * t + 0.3).sin() + 0.25 * shocks,
        ));
        y.push(round(
            0.18 * amp * (tau * 2.7 * t + 1.1).sin() - 0.1 * shocks,
        ));
    }
    [x, y, z]
}

/// The telematics JSON layout (as `helpers::json_recording`): no time, only the rate.
fn telematics_json(seconds: f64, amp: f64, shock: f64) -> String {
    let [x, y, z] = seat_signals(seconds, amp, shock);
    json!({"sample_rate_hz": RATE_HZ, "units": "m/s2", "x": x, "y": y, "z": z}).to_string()
}

/// A CSV with an ISO 8601 `timestamp` column (microseconds, 2.5 ms apart) starting at `start`.
fn timestamped_csv(start: DateTime<Utc>, seconds: f64, amp: f64, shock: f64) -> String {
    let [x, y, z] = seat_signals(seconds, amp, shock);
    let mut csv = String::from("timestamp,ax_m_s2,ay_m_s2,az_m_s2\n");
    for (k, ((x, y), z)) in x.iter().zip(&y).zip(&z).enumerate() {
        let t = start + chrono::Duration::microseconds(2500 * k as i64);
        csv.push_str(&format!(
            "{},{x},{y},{z}\n",
            t.format("%Y-%m-%dT%H:%M:%S%.6fZ")
        ));
    }
    csv
}

/// A CSV whose header says g (`x_g,y_g,z_g`), values in g, no time column.
fn g_csv(seconds: f64) -> String {
    let [x, y, z] = seat_signals(seconds, 0.5, 4.0);
    let mut csv = String::from("x_g,y_g,z_g\n");
    for ((x, y), z) in x.iter().zip(&y).zip(&z) {
        csv.push_str(&format!(
            "{:.6},{:.6},{:.6}\n",
            x / G_MS2,
            y / G_MS2,
            z / G_MS2
        ));
    }
    csv
}
