//! Property tests: no input makes the decoders panic, every refusal says where, and an injected fault is
//! reported on the line where it was put.

use proptest::prelude::*;
use spinedose_core::SampleRate;
use spinedose_core::ingest::{Format, IngestError, IngestErrorKind, IngestOptions, decode};

/// Errors that concern the file as a whole carry no position; all others must.
fn is_located(e: &IngestError) -> bool {
    let whole_file = matches!(
        e.kind,
        IngestErrorKind::Empty
            | IngestErrorKind::SampleRateRequired
            | IngestErrorKind::SampleRateMismatch
            | IngestErrorKind::InvalidSampleRate
            | IngestErrorKind::UnknownUnits
            | IngestErrorKind::TruncatedRow
            | IngestErrorKind::MissingColumns
    );
    whole_file || e.line.is_some() || e.byte_offset.is_some() || e.field.is_some()
}

fn options(format: Option<Format>, rate: bool) -> IngestOptions {
    IngestOptions {
        format,
        sample_rate: rate.then(|| SampleRate::new(100.0).unwrap()),
        ..IngestOptions::default()
    }
}

fn check(bytes: &[u8], opts: &IngestOptions) -> Result<(), TestCaseError> {
    match decode(bytes, opts) {
        Ok(d) => {
            prop_assert!(d.recording.len() as u64 <= d.source.rows.max(1) * 2 + 1);
        }
        Err(e) => {
            let shown = e.to_string();
            prop_assert!(!shown.is_empty());
            prop_assert!(is_located(&e), "unlocated {:?}: {}", e.kind, shown);
            if e.kind != IngestErrorKind::Empty {
                prop_assert!(e.line.is_none_or(|l| l >= 1));
                // serde_json may place an end-of-input error at column 0.
                let json = e.kind == IngestErrorKind::InvalidJson;
                prop_assert!(e.column.is_none_or(|c| c >= 1 || json));
            }
        }
    }
    Ok(())
}

/// A cell that is almost a number, or not at all.
fn cell() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (-1000.0f64..1000.0).prop_map(|v| format!("{v:.6}")),
        1 => Just(String::new()),
        1 => Just("NaN".to_string()),
        1 => Just("1e999".to_string()),
        1 => "[-+.,eE0-9 ]{0,12}",
        1 => "\\PC{0,8}",
        1 => Just("\"1.5\"".to_string()),
        1 => Just("2026-03-02T07:15:00.002Z".to_string()),
    ]
}

fn near_csv() -> impl Strategy<Value = String> {
    let header = prop_oneof![
        Just("t,x,y,z".to_string()),
        Just("time_s;ax_m_s2;ay_m_s2;az_m_s2".to_string()),
        Just("timestamp\tx_g\ty_g\tz_g".to_string()),
        Just(String::new()),
        Just("# comment".to_string()),
        "\\PC{0,20}",
    ];
    let sep = prop_oneof![Just(","), Just(";"), Just("\t")];
    (
        header,
        sep,
        prop::collection::vec(prop::collection::vec(cell(), 0..6), 0..12),
    )
        .prop_map(|(h, sep, rows)| {
            let mut out = h;
            out.push('\n');
            for r in rows {
                out.push_str(&r.join(sep));
                out.push('\n');
            }
            out
        })
}

fn near_json() -> impl Strategy<Value = String> {
    let value = prop_oneof![
        4 => (-100.0f64..100.0).prop_map(|v| format!("{v}")),
        1 => Just("null".to_string()),
        1 => Just("\"abc\"".to_string()),
        1 => Just("[1]".to_string()),
        1 => Just("1e999".to_string()),
        1 => "[-+.0-9eE]{0,6}",
    ];
    let array = prop::collection::vec(value, 0..6).prop_map(|v| format!("[{}]", v.join(",")));
    (
        prop::option::of(-10.0f64..2000.0),
        prop::option::of(prop_oneof![
            Just("m/s2"),
            Just("g"),
            Just("mg"),
            Just("furlong")
        ]),
        array.clone(),
        array.clone(),
        array,
        any::<bool>(),
    )
        .prop_map(|(rate, units, x, y, z, cut)| {
            let mut parts = Vec::new();
            if let Some(r) = rate {
                parts.push(format!("\"sample_rate_hz\": {r}"));
            }
            if let Some(u) = units {
                parts.push(format!("\"units\": \"{u}\""));
            }
            parts.push(format!("\"x\": {x}"));
            parts.push(format!("\"y\": {y}"));
            parts.push(format!("\"z\": {z}"));
            let body = format!("{{{}}}", parts.join(",\n"));
            if cut {
                body[..body.len() / 2].to_string()
            } else {
                body
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600), rate in any::<bool>()) {
        for format in [None, Some(Format::Csv), Some(Format::Json), Some(Format::RawF32Le)] {
            check(&bytes, &options(format, rate))?;
        }
    }

    #[test]
    fn near_valid_csv_is_ok_or_located(text in near_csv(), rate in any::<bool>()) {
        check(text.as_bytes(), &options(Some(Format::Csv), rate))?;
        let resampling = IngestOptions { resample_irregular: true, ..options(Some(Format::Csv), rate) };
        check(text.as_bytes(), &resampling)?;
    }

    #[test]
    fn near_valid_json_is_ok_or_located(text in near_json()) {
        check(text.as_bytes(), &options(Some(Format::Json), false))?;
    }

    /// A valid 100 Hz table with one corrupted row k: the error names line k + 2 (header on line 1).
    #[test]
    fn an_injected_fault_is_reported_on_its_line(
        n in 3usize..60,
        k_frac in 0.0f64..1.0,
        fault in 0usize..4,
        values in prop::collection::vec(-50.0f64..50.0, 180),
    ) {
        let k = 1 + ((n - 1) as f64 * k_frac) as usize % (n - 1);
        let mut text = String::from("time_s,x,y,z\n");
        for i in 0..n {
            let v = |j: usize| values[(3 * i + j) % values.len()];
            let row = match (i == k, fault) {
                (true, 0) => format!("{:.3},{:.4},{:.4}", i as f64 / 100.0, v(0), v(1)),
                (true, 1) => format!("{:.3},{:.4},oops,{:.4}", i as f64 / 100.0, v(0), v(2)),
                (true, 2) => format!("{:.3},{:.4},{:.4},nan", i as f64 / 100.0, v(0), v(1)),
                (true, _) => format!("{:.3},{:.4},{:.4},{:.4}", (i - 1) as f64 / 100.0, v(0), v(1), v(2)),
                _ => format!("{:.3},{:.4},{:.4},{:.4}", i as f64 / 100.0, v(0), v(1), v(2)),
            };
            text.push_str(&row);
            text.push('\n');
        }
        let e = decode(text.as_bytes(), &options(Some(Format::Csv), false)).unwrap_err();
        let want_kind = [
            IngestErrorKind::TruncatedRow,
            IngestErrorKind::NotANumber,
            IngestErrorKind::NonFinite,
            IngestErrorKind::DuplicateTimestamp,
        ][fault];
        prop_assert_eq!(e.kind, want_kind);
        prop_assert_eq!(e.line, Some(k as u64 + 2));
    }

    /// Printed values come back as the f32 nearest to them, on the right axes.
    #[test]
    fn valid_tables_round_trip(rows in prop::collection::vec((-1e3f64..1e3, -1e3f64..1e3, -1e3f64..1e3), 2..50)) {
        let mut text = String::from("t,x,y,z\n");
        for (i, (x, y, z)) in rows.iter().enumerate() {
            text.push_str(&format!("{:.2},{x:.6},{y:.6},{z:.6}\n", i as f64 * 0.01));
        }
        let d = decode(text.as_bytes(), &options(Some(Format::Csv), false)).unwrap();
        prop_assert_eq!(d.recording.len(), rows.len());
        prop_assert!((d.recording.rate().hz() - 100.0).abs() < 1e-6);
        for (i, (x, y, z)) in rows.iter().enumerate() {
            for (axis, v) in [(spinedose_core::Axis::X, x), (spinedose_core::Axis::Y, y), (spinedose_core::Axis::Z, z)] {
                let printed: f64 = format!("{v:.6}").parse().unwrap();
                prop_assert_eq!(d.recording.axis(axis)[i], printed as f32);
            }
        }
    }
}
