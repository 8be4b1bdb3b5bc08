//! The whole pipeline (ingest → condition → every section) against invariances that a wrong conditioning
//! or unit handling would break: a gravity offset or a change of units must not change any figure.

use spinedose_core::assessment::{AssessmentOptions, StageScheduling, assess};
use spinedose_core::condition::{GravityRemoval, condition};
use spinedose_core::decimate::{SeriesPoints, decimate};
use spinedose_core::ingest::{IngestOptions, decode};
use spinedose_core::irf::ModelRoute;
use spinedose_core::report::Report;
use spinedose_core::spine::rk4::{Rk4Route, simulate_route};
use spinedose_core::spine::{DecimatingSink, SeriesRow, SeriesSink, simulate};
use spinedose_core::{Axis, Exposure, G_MS2, Recording, SampleRate, Subject};

/// 60 s at 1 kHz: broadband-ish vibration plus a few upward and downward shocks, deterministic.
fn seat_signal(fs: f64) -> [Vec<f32>; 3] {
    let n = (60.0 * fs) as usize;
    let mut axes = [
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    ];
    for i in 0..n {
        let t = i as f64 / fs;
        let shock = |t0: f64, amp: f64| {
            let u = (t - t0) / 0.08;
            if (0.0..1.0).contains(&u) {
                amp * (std::f64::consts::PI * u).sin()
            } else {
                0.0
            }
        };
        let x = 0.4 * (2.0 * std::f64::consts::PI * 1.7 * t).sin()
            + 0.2 * (2.0 * std::f64::consts::PI * 5.3 * t).sin();
        let y = 0.3 * (2.0 * std::f64::consts::PI * 0.9 * t).sin()
            + 0.1 * (2.0 * std::f64::consts::PI * 7.1 * t).cos();
        let z = 0.8 * (2.0 * std::f64::consts::PI * 4.2 * t).sin()
            + 0.3 * (2.0 * std::f64::consts::PI * 11.0 * t).sin()
            + shock(10.0, 12.0)
            + shock(25.5, -8.0)
            + shock(41.0, 15.0);
        axes[0].push(x as f32);
        axes[1].push(y as f32);
        axes[2].push(z as f32);
    }
    axes
}

fn recording(fs: f64, z_offset_ms2: f32) -> Recording {
    let [x, y, mut z] = seat_signal(fs);
    z.iter_mut().for_each(|v| *v += z_offset_ms2);
    Recording::new(SampleRate::new(fs).unwrap(), x, y, z).unwrap()
}

fn options(removal: GravityRemoval) -> AssessmentOptions {
    let exposure = Exposure::default();
    let subject = Subject::new(None, None, &exposure).unwrap();
    let mut o = AssessmentOptions::new(exposure, subject);
    o.gravity_removal = removal;
    o
}

fn report(rec: Recording, removal: GravityRemoval) -> Report {
    assess(rec, vec![], &options(removal), None, &mut |_| {})
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-12)
}

#[test]
fn a_gravity_offset_changes_no_figure() {
    let clean = report(recording(1000.0, 0.0), GravityRemoval::Mean);
    let dc = report(recording(1000.0, G_MS2 as f32), GravityRemoval::Mean);
    assert!(
        (dc.input.offsets_removed_ms2.z - clean.input.offsets_removed_ms2.z - G_MS2).abs() < 1e-3
    );
    assert_eq!(dc.input.gravity_detected, Some(spinedose_core::Axis::Z));
    assert_eq!(clean.input.gravity_detected, None);
    let (c5, d5) = (
        clean.iso2631_5.as_ref().unwrap(),
        dc.iso2631_5.as_ref().unwrap(),
    );
    // f32 storage of 9.81 + signal loses ~1e-6 m/s²: far below what would show a missing removal.
    assert!(
        rel(d5.s_ed_mpa, c5.s_ed_mpa) < 1e-4,
        "S_ed {} vs {}",
        d5.s_ed_mpa,
        c5.s_ed_mpa
    );
    assert!(rel(d5.r, c5.r) < 1e-4);
    let (c1, d1) = (
        clean.iso2631_1.as_ref().unwrap(),
        dc.iso2631_1.as_ref().unwrap(),
    );
    assert!(rel(d1.a8_ms2, c1.a8_ms2) < 1e-4);
    assert!(rel(d1.vdv_daily_ms175, c1.vdv_daily_ms175) < 1e-4);
    assert!(
        rel(
            d1.axes.z.crest_factor.unwrap(),
            c1.axes.z.crest_factor.unwrap()
        ) < 1e-3
    );
    let (cs, ds) = (clean.spine.as_ref().unwrap(), dc.spine.as_ref().unwrap());
    assert!(rel(ds.l5s1_force_n.max, cs.l5s1_force_n.max) < 1e-4);
}

#[test]
fn leaving_gravity_in_is_visible() {
    let kept = report(recording(1000.0, G_MS2 as f32), GravityRemoval::None);
    let removed = report(recording(1000.0, G_MS2 as f32), GravityRemoval::Mean);
    assert_eq!(kept.input.offsets_removed_ms2.z, 0.0);
    let (k, r) = (
        kept.iso2631_5.unwrap().s_ed_mpa,
        removed.iso2631_5.unwrap().s_ed_mpa,
    );
    // The z response never crosses zero without removal, so S_ed grows markedly (reference: roughly doubles).
    assert!(k > 1.3 * r, "S_ed with gravity left in {k} vs removed {r}");
}

#[test]
fn g_units_equal_ms2_units() {
    let [x, y, z] = seat_signal(1000.0);
    let mut ms2 = String::from("time_s,ax_m_s2,ay_m_s2,az_m_s2\n");
    let mut g = String::from("time_s,x_g,y_g,z_g\n");
    for i in 0..x.len() {
        let t = i as f64 / 1000.0;
        ms2.push_str(&format!("{t:.3},{:.7},{:.7},{:.7}\n", x[i], y[i], z[i]));
        let gz = f64::from(z[i]) / G_MS2 + 1.0; // a DC-coupled logger in g
        g.push_str(&format!(
            "{t:.3},{:.9},{:.9},{:.9}\n",
            f64::from(x[i]) / G_MS2,
            f64::from(y[i]) / G_MS2,
            gz
        ));
    }
    let opts = IngestOptions::default();
    let a = decode(ms2.as_bytes(), &opts).unwrap();
    let b = decode(g.as_bytes(), &opts).unwrap();
    let ra = report(a.recording, GravityRemoval::Mean);
    let rb = report(b.recording, GravityRemoval::Mean);
    assert!((rb.input.offsets_removed_ms2.z - ra.input.offsets_removed_ms2.z - G_MS2).abs() < 1e-3);
    assert!(
        rel(
            rb.iso2631_5.as_ref().unwrap().s_ed_mpa,
            ra.iso2631_5.as_ref().unwrap().s_ed_mpa
        ) < 1e-4
    );
    assert!(
        rel(
            rb.iso2631_1.as_ref().unwrap().a8_ms2,
            ra.iso2631_1.as_ref().unwrap().a8_ms2
        ) < 1e-4
    );
}

#[test]
fn below_160_hz_omits_iso2631_5_with_a_warning_and_keeps_the_rest() {
    let r = report(recording(100.0, 0.0), GravityRemoval::Mean);
    assert!(r.iso2631_5.is_none());
    assert!(
        r.input
            .warnings
            .iter()
            .any(|w| w.code == "iso2631_5_omitted"),
        "{:?}",
        r.input.warnings
    );
    assert!(r.iso2631_1.is_some() && r.spine.is_some() && r.irf.is_some());
}

#[test]
fn resampling_to_160_hz_barely_moves_s_ed() {
    // The same signal sampled at 1 kHz and at 800 Hz goes through different resampling ratios to 160 Hz;
    // the reference says good resamplers agree on S_ed within 1 %.
    let a = report(recording(1000.0, 0.0), GravityRemoval::Mean)
        .iso2631_5
        .unwrap()
        .s_ed_mpa;
    let b = report(recording(800.0, 0.0), GravityRemoval::Mean)
        .iso2631_5
        .unwrap()
        .s_ed_mpa;
    assert!(rel(a, b) < 0.01, "S_ed at 1 kHz {a} vs 800 Hz {b}");
}

#[test]
fn progress_reaches_one_and_never_goes_back() {
    let mut seen = Vec::new();
    assess(
        recording(1000.0, 0.0),
        vec![],
        &options(GravityRemoval::Mean),
        None,
        &mut |p| seen.push(p),
    );
    assert_eq!(seen.last(), Some(&1.0));
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{seen:?}");
}

#[test]
fn iso2631_1_between_160_hz_and_1_khz_matches_the_1_khz_record() {
    // The bilinear weightings lose up to 3.4 % (400 Hz) and 55 % (256 Hz) near 80 Hz; the pipeline upsamples
    // such records to 1 kHz first, so the same signal recorded at 256, 400 and 1000 Hz gives the same a_w.
    let reference = report(recording(1000.0, 0.0), GravityRemoval::Mean)
        .iso2631_1
        .unwrap();
    for fs in [256.0, 400.0] {
        let low = report(recording(fs, 0.0), GravityRemoval::Mean)
            .iso2631_1
            .unwrap();
        for axis in spinedose_core::Axis::ALL {
            let (a, b) = (low.axes.get(axis).a_w_ms2, reference.axes.get(axis).a_w_ms2);
            assert!(
                rel(a, b) < 0.01,
                "{fs} Hz axis {axis}: a_w {a} vs {b} at 1 kHz"
            );
        }
    }
}

#[test]
fn a_stage_that_cannot_run_is_null_with_a_warning_not_an_error() {
    // 0.5 Hz is below every stage's floor (ISO 2631-1 20 Hz, spine model 1 Hz, ISO 2631-5 160 Hz).
    let r = report(recording(0.5, 0.0), GravityRemoval::Mean);
    assert!(r.iso2631_1.is_none() && r.iso2631_5.is_none() && r.spine.is_none());
    for code in ["iso2631_1_omitted", "iso2631_5_omitted", "spine_omitted"] {
        assert!(
            r.input.warnings.iter().any(|w| w.code == code),
            "{code} missing: {:?}",
            r.input.warnings
        );
    }
    let irf = r.irf.unwrap();
    assert!(irf.model.is_none(), "no model route without a model run");
}

/// Collects every row a run streams.
#[derive(Default)]
struct Rows(Vec<SeriesRow>);

impl SeriesSink for Rows {
    fn push(&mut self, row: &SeriesRow) {
        self.0.push(*row);
    }
}

#[test]
fn a_series_sink_sees_the_model_series_and_does_not_change_the_report() {
    let o = options(GravityRemoval::Mean);
    let mut rows = Rows::default();
    let with = assess(
        recording(1000.0, 0.0),
        vec![],
        &o,
        Some(&mut rows),
        &mut |_| {},
    );
    let without = assess(recording(1000.0, 0.0), vec![], &o, None, &mut |_| {});
    assert_eq!(with, without);

    // Second method: the whole series from `simulate` on the same conditioned seat z.
    let conditioned = condition(recording(1000.0, 0.0), GravityRemoval::Mean).recording;
    let whole = simulate(
        conditioned.axis(Axis::Z),
        conditioned.rate(),
        o.subject.body_mass(),
        &o.spine,
    )
    .unwrap()
    .series;
    assert_eq!(rows.0.len(), whole.len());
    for (k, row) in rows.0.iter().enumerate() {
        let expected = whole.row(k).unwrap();
        for (c, &v) in row.iter().enumerate() {
            assert_eq!(f64::from(v), expected[c + 1], "row {k} column {c}");
        }
    }

    // The decimating sink keeps what decimating the whole stored series keeps.
    let mut sink = DecimatingSink::new(whole.len(), whole.rate_hz, 500);
    assess(
        recording(1000.0, 0.0),
        vec![],
        &o,
        Some(&mut sink),
        &mut |_| {},
    );
    let decimated = sink.finish();
    let (name, l5s1) = &decimated[6];
    assert_eq!(*name, "l5s1_force");
    let full = SeriesPoints {
        t_s: (0..whole.len()).map(|k| k as f64 / whole.rate_hz).collect(),
        values: whole.l5s1_force_n.clone(),
    };
    assert_eq!(*l5s1, decimate(&full, 500));
    let max = whole.l5s1_force_n.iter().fold(f32::MIN, |m, &v| m.max(v));
    assert!(l5s1.values.contains(&max), "the peak survives decimation");
}

const FIXTURES: [(&str, &[u8]); 5] = [
    (
        "seatpad_generic_1000Hz_ms2.csv",
        include_bytes!("fixtures/seatpad_generic_1000Hz_ms2.csv"),
    ),
    (
        "mems_logger_400Hz_g_iso8601.csv",
        include_bytes!("fixtures/mems_logger_400Hz_g_iso8601.csv"),
    ),
    (
        "shimmer_style_900Hz_unixms.csv",
        include_bytes!("fixtures/shimmer_style_900Hz_unixms.csv"),
    ),
    (
        "eu_locale_512Hz_semicolon_decimal_comma.csv",
        include_bytes!("fixtures/eu_locale_512Hz_semicolon_decimal_comma.csv"),
    ),
    (
        "hvm200_style_raw_7161Hz_f32le_xyz.bin",
        include_bytes!("fixtures/hvm200_style_raw_7161Hz_f32le_xyz.bin"),
    ),
];

/// The example recordings of tests/fixtures, decoded as the formats test decodes them.
fn fixture_recordings() -> Vec<(&'static str, Recording)> {
    FIXTURES
        .iter()
        .map(|&(name, bytes)| {
            let options = IngestOptions {
                file_name: Some(name.to_owned()),
                sample_rate: name
                    .ends_with(".bin")
                    .then(|| SampleRate::new(7161.45833).unwrap()),
                ..IngestOptions::default()
            };
            (name, decode(bytes, &options).unwrap().recording)
        })
        .collect()
}

/// Each float's bits, in order: equal only if the two reports are the same bit for bit (NaN included).
fn report_bits(r: &Report) -> (String, Vec<u64>) {
    fn walk(v: &serde_json::Value, out: &mut Vec<u64>) {
        match v {
            serde_json::Value::Number(n) => out.push(n.as_f64().unwrap_or(f64::NAN).to_bits()),
            serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            serde_json::Value::Object(o) => o.values().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let text = serde_json::to_string(r).unwrap();
    let mut bits = Vec::new();
    walk(&serde_json::to_value(r).unwrap(), &mut bits);
    (text, bits)
}

/// Scheduling is all the concurrent stages change: the report and every streamed series row are the
/// serial run's bit for bit, on the synthetic day and on every example recording.
#[test]
fn concurrent_stages_equal_the_serial_run_bit_for_bit() {
    let mut cases = vec![("synthetic 1 kHz", recording(1000.0, 9.81))];
    cases.extend(fixture_recordings());
    for (name, rec) in cases {
        let mut serial = options(GravityRemoval::Mean);
        serial.stages = StageScheduling::Serial;
        let concurrent = options(GravityRemoval::Mean);
        assert_eq!(
            concurrent.stages,
            StageScheduling::Concurrent,
            "the default"
        );
        let (mut rows_s, mut rows_c) = (Rows::default(), Rows::default());
        let (mut prog_s, mut prog_c) = (Vec::new(), Vec::new());
        let s = assess(rec.clone(), vec![], &serial, Some(&mut rows_s), &mut |p| {
            prog_s.push(p)
        });
        let c = assess(rec, vec![], &concurrent, Some(&mut rows_c), &mut |p| {
            prog_c.push(p)
        });
        assert!(s.spine.is_some() && s.iso2631_1.is_some(), "{name}");
        assert_eq!(report_bits(&c), report_bits(&s), "{name}");
        assert_eq!(c, s, "{name}");
        assert_eq!(prog_c, prog_s, "{name}");
        let bits = |rows: &Rows| {
            rows.0
                .iter()
                .flat_map(|r| r.map(f32::to_bits))
                .collect::<Vec<u32>>()
        };
        assert_eq!(bits(&rows_c), bits(&rows_s), "{name}");
    }
}

/// Numbers of two JSON documents of the same shape: the largest relative difference, max(|a|, |b|) the
/// scale. Any other difference (a key, a string, a flag) fails.
fn max_rel_numbers(path: &str, a: &serde_json::Value, b: &serde_json::Value) -> f64 {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let scale = x.abs().max(y.abs());
            if scale == 0.0 {
                0.0
            } else {
                (x - y).abs() / scale
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            x.iter()
                .zip(y)
                .enumerate()
                .map(|(i, (u, v))| max_rel_numbers(&format!("{path}[{i}]"), u, v))
                .fold(0.0, f64::max)
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{path}"
            );
            x.iter()
                .map(|(k, u)| max_rel_numbers(&format!("{path}.{k}"), u, &y[k]))
                .fold(0.0, f64::max)
        }
        _ => {
            assert_eq!(a, b, "{path}");
            0.0
        }
    }
}

/// RK4 on linear contact now runs as one fused per-sample map: on every example recording the report's
/// spine section and the IRF's model route (fed by the L5/S1 force) are the stage-by-stage RK4's
/// within 1e-9 relative, figure by figure (before/after, the production path being the fused map).
#[test]
fn example_recordings_spine_figures_equal_the_stage_by_stage_rk4() {
    let o = options(GravityRemoval::Mean);
    let mut worst = 0.0f64;
    for (name, rec) in fixture_recordings() {
        let report = assess(rec.clone(), vec![], &o, None, &mut |_| {});
        let z = condition(rec, o.gravity_removal).recording;
        let run = |route: Rk4Route| {
            let mut model = ModelRoute::new(o.subject.age_years(), z.rate(), &o.irf);
            let spine = simulate_route(
                z.axis(Axis::Z),
                z.rate(),
                o.subject.body_mass(),
                &o.spine,
                route,
                // the route reads the force as the series stores it (f32), as the assessment feeds it
                |_, s| model.push(f64::from(s.l5s1_force_n as f32)),
            )
            .unwrap();
            let irf_model = model.finish(spine.l5s1_force_n.static_n);
            (spine, irf_model)
        };
        let (after, after_irf) = run(Rk4Route::FusedMap);
        let (before, before_irf) = run(Rk4Route::StageByStage);
        // the fused route is the one the assessment runs
        assert_eq!(report.spine.as_ref(), Some(&after), "{name}");
        let irf = report.irf.as_ref().unwrap();
        assert_eq!(irf.model, after_irf, "{name}");
        let json = |v: serde_json::Result<serde_json::Value>| v.unwrap();
        let d_spine = max_rel_numbers(
            name,
            &json(serde_json::to_value(&after)),
            &json(serde_json::to_value(&before)),
        );
        let d_irf = max_rel_numbers(
            name,
            &json(serde_json::to_value(&after_irf)),
            &json(serde_json::to_value(&before_irf)),
        );
        assert!(
            d_spine <= 1e-9,
            "{name}: spine section differs by {d_spine:e}"
        );
        assert!(
            d_irf <= 1e-9,
            "{name}: IRF model route differs by {d_irf:e}"
        );
        worst = worst.max(d_spine).max(d_irf);
    }
    println!(
        "example recordings: spine and IRF model figures, fused vs stage-by-stage, max relative {worst:.3e}"
    );
}
