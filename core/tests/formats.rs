//! The five example layouts (same 2 s signal) and every bad-input case, through the public API.
//!
//! Independent values: the generator's closed form x = 0.5 sin(2π·2t), y = 0.2 sin(2π·7t),
//! z = 1.0 sin(2π·4t) m/s² (r.m.s. over whole periods A/√2: 0.3536, 0.1414, 0.7071), the stated rates and
//! offsets of each file, and line numbers counted by hand in the edited texts.

use spinedose_core::condition::{GravityRemoval, condition, resample};
use spinedose_core::ingest::{
    AxisMap, Decoded, Format, IngestErrorKind, IngestOptions, TimeKind, Units, decode,
};
use spinedose_core::{Axis, G_MS2, Recording, SampleRate};

const SEATPAD: &str = include_str!("fixtures/seatpad_generic_1000Hz_ms2.csv");
const MEMS: &str = include_str!("fixtures/mems_logger_400Hz_g_iso8601.csv");
const SHIMMER: &str = include_str!("fixtures/shimmer_style_900Hz_unixms.csv");
const EU: &str = include_str!("fixtures/eu_locale_512Hz_semicolon_decimal_comma.csv");
const RAW: &[u8] = include_bytes!("fixtures/hvm200_style_raw_7161Hz_f32le_xyz.bin");
const RAW_HZ: f64 = 7161.45833;

fn named(name: &str) -> IngestOptions {
    IngestOptions {
        file_name: Some(name.to_string()),
        ..IngestOptions::default()
    }
}

fn csv(text: &str) -> Result<Decoded, spinedose_core::ingest::IngestError> {
    decode(text.as_bytes(), &named("upload.csv"))
}

fn raw_options() -> IngestOptions {
    IngestOptions {
        file_name: Some("rec.bin".into()),
        sample_rate: Some(SampleRate::new(RAW_HZ).unwrap()),
        ..IngestOptions::default()
    }
}

fn all_examples() -> Vec<(&'static str, Decoded)> {
    vec![
        ("seatpad", csv(SEATPAD).unwrap()),
        ("mems", csv(MEMS).unwrap()),
        ("shimmer", csv(SHIMMER).unwrap()),
        ("eu", csv(EU).unwrap()),
        ("raw", decode(RAW, &raw_options()).unwrap()),
    ]
}

fn rms(samples: &[f32]) -> f64 {
    (samples.iter().map(|&v| f64::from(v).powi(2)).sum::<f64>() / samples.len() as f64).sqrt()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn every_layout_decodes_to_the_stated_rate_and_rms() {
    let rates = [1000.0, 400.0, 900.0, 512.0, RAW_HZ];
    let want_rms = [0.5 / 2f64.sqrt(), 0.2 / 2f64.sqrt(), 1.0 / 2f64.sqrt()];
    for ((name, d), rate) in all_examples().into_iter().zip(rates) {
        let got = d.recording.rate().hz();
        assert!(rel(got, rate) < 1e-3, "{name}: rate {got} vs {rate}");
        let c = condition(d.recording, GravityRemoval::Mean);
        for axis in Axis::ALL {
            let r = rms(c.recording.axis(axis));
            let want = want_rms[axis.index()];
            assert!(rel(r, want) < 0.005, "{name} {axis}: rms {r} vs {want}");
        }
    }
}

#[test]
fn each_layout_reports_its_source() {
    let ex = all_examples();
    let src = |i: usize| &ex[i].1.source;
    assert_eq!(src(0).time_column, Some(TimeKind::RelativeSeconds));
    assert_eq!(src(0).units, Units::Ms2);
    assert_eq!(src(0).rows, 2000);
    assert_eq!(src(0).columns, ["ax_m_s2", "ay_m_s2", "az_m_s2"]);
    assert!(src(0).sample_rate_inferred);
    assert!(src(0).warnings.is_empty(), "{:?}", src(0).warnings);

    assert_eq!(src(1).time_column, Some(TimeKind::Iso8601));
    assert_eq!(src(1).units, Units::G);
    assert_eq!(src(1).rows, 800);
    assert_eq!(
        src(1).start_time.as_deref(),
        Some("2026-03-02T07:15:00.000Z")
    );
    // (N − 1)/(t_last − t_first) = 799/1.997 s from the ms stamps.
    assert!((ex[1].1.recording.rate().hz() - 799.0 / 1.997).abs() < 1e-9);

    assert_eq!(src(2).time_column, Some(TimeKind::EpochMillis));
    assert_eq!(src(2).columns[2], "S_SeatBot_Accel_WR_Z_CAL");
    // 1732780800000 ms = 2024-11-28T08:00:00Z.
    assert_eq!(
        src(2).start_time.as_deref(),
        Some("2024-11-28T08:00:00.000Z")
    );
    assert_eq!(
        src(2).warnings[0].code,
        "units_assumed",
        "Shimmer names carry no unit"
    );

    assert_eq!(src(3).units, Units::Ms2);
    assert_eq!(src(3).columns, ["X [m/s²]", "Y [m/s²]", "Z [m/s²]"]);
    assert_eq!(src(3).rows, 1024);

    assert_eq!(src(4).format, Format::RawF32Le);
    assert_eq!(src(4).rows, 14322);
    assert!(!src(4).sample_rate_inferred);
    let json = serde_json::to_value(src(1)).unwrap();
    assert_eq!(json["time_column"], "iso8601");
    assert_eq!(json["units"], "g");
}

#[test]
fn offsets_are_the_stated_ones() {
    let want = [
        [0.0, 0.0, 0.0],
        [0.0, 0.0, G_MS2],
        [0.0, 0.0, G_MS2],
        [0.0, 0.0, 0.0],
        [0.03, -0.02, 0.05],
    ];
    for ((name, d), want) in all_examples().into_iter().zip(want) {
        let c = condition(d.recording, GravityRemoval::Mean);
        for axis in Axis::ALL {
            let got = *c.offsets_removed_ms2.get(axis);
            assert!(
                (got - want[axis.index()]).abs() < 1e-3,
                "{name} {axis}: offset {got} vs {}",
                want[axis.index()]
            );
        }
        let dc_coupled = want[2] > 9.0;
        assert_eq!(c.gravity_detected, dc_coupled.then_some(Axis::Z), "{name}");
        assert_eq!(
            c.warnings
                .iter()
                .any(|w| w.code == "gravity_offset_detected"),
            dc_coupled,
            "{name}"
        );
    }
}

/// Closed form of the common signal at time t (s).
fn truth(axis: Axis, t: f64) -> f64 {
    let tau = 2.0 * std::f64::consts::PI;
    match axis {
        Axis::X => 0.5 * (tau * 2.0 * t).sin(),
        Axis::Y => 0.2 * (tau * 7.0 * t).sin(),
        Axis::Z => (tau * 4.0 * t).sin(),
    }
}

#[test]
fn all_layouts_agree_sample_by_sample_at_160_hz() {
    let target = SampleRate::new(160.0).unwrap();
    let resampled: Vec<(&str, Recording)> = all_examples()
        .into_iter()
        .map(|(n, d)| {
            (
                n,
                resample(
                    &condition(d.recording, GravityRemoval::Mean).recording,
                    target,
                ),
            )
        })
        .collect();
    for (name, r) in &resampled {
        assert_eq!(r.rate().hz(), 160.0);
        assert!(
            (318..=320).contains(&r.len()),
            "{name}: {} samples",
            r.len()
        );
        // The MEMS stamps are whole ms, so its inferred rate is 400.1 Hz (799/1.997 s) and its samples
        // drift by up to 0.5 ms over the 2 s: 2π·4 Hz·0.5 ms ≈ 0.013 m/s² on z. The others are exact to
        // their printed precision.
        let tol = if *name == "mems" { 0.015 } else { 2e-3 };
        // Edges are excluded: beyond the ends the resampler holds the edge value (filter half-width).
        for k in 12..r.len() - 12 {
            let t = k as f64 / 160.0;
            for axis in Axis::ALL {
                let got = f64::from(r.axis(axis)[k]);
                let want = truth(axis, t);
                assert!(
                    (got - want).abs() < tol,
                    "{name} {axis} k={k}: {got} vs {want}"
                );
            }
        }
    }
    // Pairwise: the layouts other than MEMS agree with each other to 2e-3 m/s² at every interior sample.
    let others: Vec<&Recording> = resampled
        .iter()
        .filter(|(n, _)| *n != "mems")
        .map(|(_, r)| r)
        .collect();
    for pair in others.windows(2) {
        for axis in Axis::ALL {
            for k in 12..318 {
                let d = (pair[0].axis(axis)[k] - pair[1].axis(axis)[k]).abs();
                assert!(d < 2e-3, "{axis} k={k}: {d}");
            }
        }
    }
}

/// `SEATPAD` with physical line `line` (1-based) replaced by `text`.
fn edit_line(line: usize, text: &str) -> String {
    let mut lines: Vec<&str> = SEATPAD.lines().collect();
    lines[line - 1] = text;
    lines.join("\n")
}

fn remove_line(line: usize) -> String {
    let mut lines: Vec<&str> = SEATPAD.lines().collect();
    lines.remove(line - 1);
    lines.join("\n")
}

#[test]
fn truncated_row_names_line_and_missing_column() {
    // Line 101 holds t = 0.099.
    let e = csv(&edit_line(101, "0.099,0.1,0.2")).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::TruncatedRow);
    assert_eq!((e.line, e.column), (Some(101), Some(4)));
    assert_eq!(e.field.as_deref(), Some("az_m_s2"));
}

#[test]
fn non_numeric_cell_names_line_column_and_field() {
    let e = csv(&edit_line(12, "0.010,0.062667,0.085156,abc")).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::NotANumber);
    assert_eq!(
        e.to_string(),
        "line 12, column 4 (az_m_s2): not a number: \"abc\""
    );
    let e = csv(&edit_line(12, "0.010,0.06x,0.085156,0.1")).unwrap_err();
    assert_eq!(
        (e.kind, e.line, e.column),
        (IngestErrorKind::NotANumber, Some(12), Some(2))
    );
    let e = csv(&edit_line(12, "0.010,,0.085156,0.1")).unwrap_err();
    assert_eq!(
        (e.kind, e.line, e.column),
        (IngestErrorKind::NotANumber, Some(12), Some(2))
    );
    let e = csv(&edit_line(12, "zero,0.1,0.085156,0.1")).unwrap_err();
    assert_eq!(
        (e.kind, e.line, e.column),
        (IngestErrorKind::NotANumber, Some(12), Some(1))
    );
}

#[test]
fn nan_and_infinite_cells_are_refused_where_they_are() {
    for bad in ["NaN", "inf", "-Infinity", "1e400"] {
        let e = csv(&edit_line(7, &format!("0.005,{bad},0.043629,0.125333"))).unwrap_err();
        assert_eq!(e.kind, IngestErrorKind::NonFinite, "{bad}");
        assert_eq!((e.line, e.column), (Some(7), Some(2)), "{bad}");
    }
}

#[test]
fn duplicate_backward_and_missing_timestamps() {
    // Line 30 (t = 0.028) gets line 29's time.
    let e = csv(&edit_line(30, "0.027,0.172321,0.188598,0.647056")).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::DuplicateTimestamp);
    assert_eq!((e.line, e.column), (Some(30), Some(1)));
    assert_eq!(e.field.as_deref(), Some("time_s"));

    let e = csv(&edit_line(41, "0.037,0,0,0")).unwrap_err();
    assert_eq!(
        (e.kind, e.line),
        (IngestErrorKind::NonMonotonicTime, Some(41))
    );

    // Without line 500 (t = 0.498) the step from line 499 to the new line 500 is 2 ms.
    let e = csv(&remove_line(500)).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::TimestampGap);
    assert_eq!(e.line, Some(500));

    // Asked to, the gap is interpolated onto the 1 kHz grid instead.
    let options = IngestOptions {
        resample_irregular: true,
        ..named("a.csv")
    };
    let d = decode(remove_line(500).as_bytes(), &options).unwrap();
    assert_eq!(d.source.rows, 1999);
    assert_eq!(d.recording.len(), 2000);
    assert!((d.recording.rate().hz() - 1000.0).abs() < 1e-6);
    assert_eq!(d.source.warnings[0].code, "irregular_timestamps_resampled");
    // The filled sample at t = 0.498 s lies on the line between its neighbours.
    let x = d.recording.axis(Axis::X);
    let mid = 0.5 * (f64::from(x[497]) + f64::from(x[499]));
    assert!((f64::from(x[498]) - mid).abs() < 1e-6);
}

#[test]
fn jitter_is_judged_against_one_percent() {
    // Every other stamp 20 µs late at 1 kHz (2 %), written with 6 decimals.
    let mut text = String::from("t,x,y,z\n");
    for i in 0..200 {
        let t = i as f64 * 1e-3 + if i % 2 == 1 { 20e-6 } else { 0.0 };
        text.push_str(&format!("{t:.6},0,0,0\n"));
    }
    let e = csv(&text).unwrap_err();
    assert_eq!(
        (e.kind, e.line),
        (IngestErrorKind::TimestampJitter, Some(3))
    );
    // 5 µs (0.5 %) is accepted.
    let text = text.replace("0.000020", "X");
    let mut ok = String::from("t,x,y,z\n");
    for i in 0..200 {
        let t = i as f64 * 1e-3 + if i % 2 == 1 { 5e-6 } else { 0.0 };
        ok.push_str(&format!("{t:.6},0,0,0\n"));
    }
    drop(text);
    assert!(csv(&ok).is_ok());
}

#[test]
fn empty_inputs() {
    for text in [
        "",
        "\n\n",
        "# only a comment\n",
        "time_s,ax_m_s2,ay_m_s2,az_m_s2\n",
        "\u{feff}",
    ] {
        let e = csv(text).unwrap_err();
        assert_eq!(e.kind, IngestErrorKind::Empty, "{text:?}");
        assert_eq!(e.to_string(), "empty: the file holds no samples");
    }
    let e = decode(&b""[..], &raw_options()).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::Empty);
    let e = decode(&b""[..], &named("a.json")).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::Empty);
}

#[test]
fn comment_lines_count_in_line_numbers() {
    let mut lines: Vec<String> = SEATPAD.lines().map(String::from).collect();
    lines.insert(2, "# operator changed seat".into());
    lines[9] = "0.007,0.043926,oops,0.175023".into();
    let e = csv(&lines.join("\n")).unwrap_err();
    assert_eq!((e.line, e.column), (Some(10), Some(3)));
}

#[test]
fn rate_needs_a_source_and_must_agree() {
    let e = csv("x,y,z\n1,2,3\n").unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::SampleRateRequired);
    let with_rate = IngestOptions {
        sample_rate: Some(SampleRate::new(50.0).unwrap()),
        ..named("a.csv")
    };
    let d = decode(&b"x,y,z\n1,2,3\n4,5,6\n"[..], &with_rate).unwrap();
    assert_eq!(d.recording.axis(Axis::Z), [3.0, 6.0]);
    assert_eq!(d.recording.rate().hz(), 50.0);

    let e = decode(SEATPAD.as_bytes(), &with_rate).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::SampleRateMismatch);
    let close = IngestOptions {
        sample_rate: Some(SampleRate::new(1005.0).unwrap()),
        ..named("a.csv")
    };
    assert_eq!(
        decode(SEATPAD.as_bytes(), &close)
            .unwrap()
            .recording
            .rate()
            .hz(),
        1005.0
    );
}

#[test]
fn headerless_tab_decimal_comma_bom_units_and_axis_map() {
    let d = csv("0.0,1,2,3\n0.01,4,5,6\n0.02,7,8,9\n").unwrap();
    assert!((d.recording.rate().hz() - 100.0).abs() < 1e-9);
    assert_eq!(d.recording.axis(Axis::X), [1.0, 4.0, 7.0]);

    let tab = "\u{feff}zeit\tx (g)\ty (g)\tz (g)\n0\t0,5\t1\t-1\n0,5\t1\t0\t0,25\n";
    let d = csv(tab).unwrap();
    assert_eq!(d.source.units, Units::G);
    assert!((d.recording.rate().hz() - 2.0).abs() < 1e-12);
    assert!((f64::from(d.recording.axis(Axis::X)[0]) - 0.5 * G_MS2).abs() < 1e-5);
    assert!((f64::from(d.recording.axis(Axis::Z)[1]) - 0.25 * G_MS2).abs() < 1e-5);

    let options = IngestOptions {
        units: Some(Units::Mg),
        axis_map: "x=-y,y=x".parse::<AxisMap>().unwrap(),
        ..named("a.csv")
    };
    let d = decode(&b"t,x,y,z\n0,1000,2000,3000\n1,0,0,0\n"[..], &options).unwrap();
    assert!((f64::from(d.recording.axis(Axis::X)[0]) + 2.0 * G_MS2).abs() < 1e-5);
    assert!((f64::from(d.recording.axis(Axis::Y)[0]) - G_MS2).abs() < 1e-5);
    assert_eq!(d.source.columns, ["y", "x", "z"]);

    let quoted =
        "\"t\",\"acc x\",\"acc y\",\"acc z\"\n\"0\",\"1\",\"2\",\"3\"\n\"1\",\"1\",\"2\",\"3\"\n";
    assert_eq!(csv(quoted).unwrap().recording.axis(Axis::Y), [2.0, 2.0]);
}

#[test]
fn json_bodies() {
    let body = r#"{"sample_rate_hz": 100, "units": "g", "x": [0, 1], "y": [0, 0.5], "z": [1, 1]}"#;
    let d = decode(body.as_bytes(), &named("a.json")).unwrap();
    assert_eq!(d.source.format, Format::Json);
    assert_eq!(d.recording.rate().hz(), 100.0);
    assert!((f64::from(d.recording.axis(Axis::X)[1]) - G_MS2).abs() < 1e-5);

    let bad = "{\"sample_rate_hz\": 100,\n \"x\": [0, 1],\n \"y\": [0, 1],\n \"z\": [0, \"abc\"]}";
    let e = decode(bad.as_bytes(), &IngestOptions::default()).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::InvalidJson);
    assert_eq!(e.field.as_deref(), Some("z[1]"));
    assert_eq!(e.line, Some(4));
    assert!(e.column.is_some_and(|c| c >= 11), "{e}");

    let e = decode(
        &br#"{"x": [1], "y": [1], "z": [1, 2]}"#[..],
        &named("a.json"),
    )
    .unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::TruncatedRow);
    let e = decode(&br#"{"x": [1], "y": [1]}"#[..], &named("a.json")).unwrap_err();
    assert_eq!(
        (e.kind, e.field.as_deref()),
        (IngestErrorKind::MissingColumns, Some("z"))
    );
    let e = decode(&br#"{"x": [1], "y": [1], "z": [1]}"#[..], &named("a.json")).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::SampleRateRequired);
    let e = decode(
        &br#"{"units": "furlong", "x": [1], "y": [1], "z": [1]}"#[..],
        &named("a.json"),
    )
    .unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::UnknownUnits);
    let e = decode(
        &br#"{"x": [1e39], "y": [1], "z": [1]}"#[..],
        &named("a.json"),
    )
    .unwrap_err();
    assert_eq!(
        (e.kind, e.field.as_deref()),
        (IngestErrorKind::NonFinite, Some("x[0]"))
    );
}

#[test]
fn raw_needs_a_rate_and_whole_samples() {
    let e = decode(RAW, &named("rec.bin")).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::SampleRateRequired);
    let mut cut = RAW.to_vec();
    cut.extend_from_slice(&[0, 0, 0x80]);
    let e = decode(cut.as_slice(), &raw_options()).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::PartialSample);
    assert_eq!(e.byte_offset, Some(14322 * 12));
    let mut nan = RAW.to_vec();
    nan[24 + 8..24 + 12].copy_from_slice(&f32::NAN.to_le_bytes());
    let e = decode(nan.as_slice(), &raw_options()).unwrap_err();
    assert_eq!(
        (e.kind, e.field.as_deref(), e.byte_offset),
        (IngestErrorKind::NonFinite, Some("z[2]"), Some(32))
    );
    // First sample is the DC bias alone: (0.03, −0.02, 0.05) m/s².
    let d = decode(RAW, &raw_options()).unwrap();
    assert_eq!(d.recording.axis(Axis::X)[0], 0.03);
}

#[test]
fn formats_are_sniffed_without_a_name() {
    let none = IngestOptions {
        sample_rate: Some(SampleRate::new(RAW_HZ).unwrap()),
        ..IngestOptions::default()
    };
    assert_eq!(decode(RAW, &none).unwrap().source.format, Format::RawF32Le);
    assert_eq!(
        decode(SEATPAD.as_bytes(), &IngestOptions::default())
            .unwrap()
            .source
            .format,
        Format::Csv
    );
    let body = r#"  {"sample_rate_hz": 10, "x": [1], "y": [2], "z": [3]}"#;
    assert_eq!(
        decode(body.as_bytes(), &IngestOptions::default())
            .unwrap()
            .source
            .format,
        Format::Json
    );
}

#[test]
fn epoch_seconds_and_relative_millis() {
    let d = csv("unix_time,x,y,z\n1732780800.00,0,0,0\n1732780800.01,0,0,0\n1732780800.02,0,0,0\n")
        .unwrap();
    assert_eq!(d.source.time_column, Some(TimeKind::EpochSeconds));
    assert!((d.recording.rate().hz() - 100.0).abs() < 1e-3);
    assert_eq!(
        d.source.start_time.as_deref(),
        Some("2024-11-28T08:00:00.000Z")
    );
    let d = csv("t_ms,x,y,z\n0,0,0,0\n5,0,0,0\n10,0,0,0\n").unwrap();
    assert_eq!(d.source.time_column, Some(TimeKind::RelativeMillis));
    assert!((d.recording.rate().hz() - 200.0).abs() < 1e-9);
}

fn with_units(units: Units, override_file: bool) -> IngestOptions {
    IngestOptions {
        units: Some(units),
        units_override: override_file,
        ..named("upload.csv")
    }
}

#[test]
fn units_that_contradict_the_header_are_refused_where_the_header_says_them() {
    // MEMS: line 1 is `# …; units=g; …`, line 2 the header `timestamp,x_g,y_g,z_g`: the header's hint is
    // the one named (it wins over the comment), at its first hinted column.
    let e = decode(MEMS.as_bytes(), &with_units(Units::Ms2, false)).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::UnitsConflict);
    assert_eq!((e.line, e.column), (Some(2), Some(2)));
    assert_eq!(e.field.as_deref(), Some("x_g"));
    assert!(
        e.message.contains("m/s^2") && e.message.contains("says g"),
        "{e}"
    );
    // Units that agree with the file are no conflict.
    assert!(decode(MEMS.as_bytes(), &with_units(Units::G, false)).is_ok());
}

#[test]
fn an_override_reads_the_requested_units_and_says_so() {
    let as_file = csv(MEMS).unwrap();
    let forced = decode(MEMS.as_bytes(), &with_units(Units::Ms2, true)).unwrap();
    // The numbers of the file taken as m/s²: the file's own reading (g → m/s²) divided by g, sample for
    // sample (f32 rounding of a product and a quotient: a few ulps).
    for axis in Axis::ALL {
        let (a, b) = (as_file.recording.axis(axis), forced.recording.axis(axis));
        assert_eq!(a.len(), b.len());
        for (&x, &y) in a.iter().zip(b) {
            let want = f64::from(x) / G_MS2;
            assert!(
                (f64::from(y) - want).abs() <= 1e-6 * want.abs().max(1e-3),
                "{x} {y}"
            );
        }
    }
    let w = &forced.source.warnings;
    assert!(
        w.iter()
            .any(|w| w.code == "units_overridden" && w.message.contains("says g")),
        "{w:?}"
    );
    assert!(
        as_file
            .source
            .warnings
            .iter()
            .all(|w| w.code != "units_overridden")
    );
}

#[test]
fn a_comment_or_a_json_field_that_names_other_units_is_a_conflict_too() {
    let text = "# logger export\n# units = g\nx,y,z\n0,0,1\n0.1,0,1\n0,0.1,1\n";
    let options = IngestOptions {
        sample_rate: Some(SampleRate::new(100.0).unwrap()),
        ..with_units(Units::Mg, false)
    };
    let e = decode(text.as_bytes(), &options).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::UnitsConflict);
    assert_eq!((e.line, e.column), (Some(2), None));
    let json = r#"{"sample_rate_hz": 100, "units": "g", "x": [0, 0], "y": [0, 0], "z": [1, 1]}"#;
    let options = IngestOptions {
        units: Some(Units::Ms2),
        ..named("body.json")
    };
    let e = decode(json.as_bytes(), &options).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::UnitsConflict);
    assert_eq!(e.field.as_deref(), Some("units"));
    // Raw samples name no units: the request's are taken as they are.
    let mut raw = raw_options();
    raw.units = Some(Units::G);
    assert!(decode(RAW, &raw).is_ok());
}

#[test]
fn rates_and_spans_outside_physical_bounds_are_refused() {
    // Times 0, 1e300, 2e300: a "rate" of 1e-300 Hz.
    let e = csv("t,x,y,z\n0,0,0,1\n1e300,0,0,1\n2e300,0,0,1\n").unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::InvalidSampleRate);
    assert!(e.message.contains("outside the 1 Hz"), "{e}");
    assert!(e.message.len() < 200, "{e}");
    // Stamps a microsecond apart (1 MHz), and a declared rate at the upper bound.
    let e = csv("t,x,y,z\n0,0,0,1\n0.000001,0,0,1\n0.000002,0,0,1\n0.000003,0,0,1\n").unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::InvalidSampleRate, "{e}");
    let rated = |hz: f64| IngestOptions {
        sample_rate: Some(SampleRate::new(hz).unwrap()),
        ..named("upload.csv")
    };
    let rows = "x,y,z\n0,0,1\n0,0,1\n0,0,1\n";
    assert!(decode(rows.as_bytes(), &rated(100_000.0)).is_ok());
    // Four samples at 1 Hz span 4 s; at 1e-6 Hz the rate is refused before the span is judged.
    assert!(decode(rows.as_bytes(), &rated(1.0)).is_ok());
    assert!(decode(rows.as_bytes(), &rated(1e-6)).is_err());
}
