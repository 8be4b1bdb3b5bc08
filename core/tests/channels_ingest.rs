//! Floor and head channels through every format: CSV columns, JSON `floor`/`head` objects, raw and WAV
//! with a channel list. Independent values: the samples the test writes, and line/column numbers counted
//! in the texts.

use spinedose_core::ingest::{AxisMap, IngestErrorKind, IngestOptions, Units, decode};
use spinedose_core::{Axis, Channel, SampleRate, Site};

const FLOOR_Z: Channel = Channel::new(Site::Floor, Axis::Z);
const FLOOR_X: Channel = Channel::new(Site::Floor, Axis::X);
const HEAD_Z: Channel = Channel::new(Site::Head, Axis::Z);

fn named(name: &str) -> IngestOptions {
    IngestOptions {
        file_name: Some(name.to_string()),
        ..IngestOptions::default()
    }
}

/// Row i: seat (i, 2i, 3i), floor_z 10i, head_z −i, floor_x 0.5i, at 100 Hz.
fn csv_text(rows: usize) -> String {
    let mut text = String::from("t,x,y,z,floor_z,head_z,Chassis_X\n");
    for i in 0..rows {
        let v = i as f64;
        text.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            v / 100.0,
            v,
            2.0 * v,
            3.0 * v,
            10.0 * v,
            -v,
            0.5 * v
        ));
    }
    text
}

#[test]
fn csv_floor_and_head_columns_become_extra_channels_in_order() {
    let d = decode(csv_text(50).as_bytes(), &named("rec.csv")).unwrap();
    let r = &d.recording;
    assert_eq!(r.extra_channels(), vec![FLOOR_X, FLOOR_Z, HEAD_Z]);
    assert_eq!(d.source.extra_channels, ["floor_x", "floor_z", "head_z"]);
    assert_eq!(r.axis(Axis::Z)[7], 21.0);
    assert_eq!(r.extra(FLOOR_Z).unwrap()[7], 70.0);
    assert_eq!(r.extra(HEAD_Z).unwrap()[7], -7.0);
    assert_eq!(r.extra(FLOOR_X).unwrap()[8], 4.0);
    assert_eq!(r.rate().hz(), 100.0);
}

#[test]
fn extra_channels_take_the_units_and_the_axis_map_of_the_seat() {
    let options = IngestOptions {
        units: Some(Units::G),
        axis_map: "x=-z,y=y,z=x".parse::<AxisMap>().unwrap(),
        ..named("rec.csv")
    };
    let d = decode(csv_text(20).as_bytes(), &options).unwrap();
    let g = spinedose_core::G_MS2;
    let close = |got: f32, want: f64| {
        assert!(
            (f64::from(got) - want).abs() < 1e-5 * want.abs(),
            "{got} vs {want}"
        )
    };
    // ISO z = source x; ISO x = −source z: the floor's source z becomes floor x, negated.
    close(d.recording.axis(Axis::Z)[5], 5.0 * g);
    let floor_x = Channel::new(Site::Floor, Axis::X);
    let floor_z = Channel::new(Site::Floor, Axis::Z);
    close(d.recording.extra(floor_x).unwrap()[5], -50.0 * g);
    // The source Chassis_X (0.5 i) is ISO z now.
    close(d.recording.extra(floor_z).unwrap()[6], 3.0 * g);
    let head_x = Channel::new(Site::Head, Axis::X);
    close(d.recording.extra(head_x).unwrap()[4], 4.0 * g);
}

#[test]
fn a_bad_floor_cell_is_located_by_line_column_and_name() {
    let mut text = csv_text(10);
    // Line 5 is row index 3: replace its floor_z cell (column 5).
    let lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut cells: Vec<&str> = lines[4].split(',').collect();
    cells[4] = "oops";
    let bad = cells.join(",");
    text = lines
        .iter()
        .enumerate()
        .map(|(i, l)| if i == 4 { bad.clone() } else { l.clone() })
        .collect::<Vec<_>>()
        .join("\n");
    let e = decode(text.as_bytes(), &named("rec.csv")).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::NotANumber);
    assert_eq!((e.line, e.column), (Some(5), Some(5)));
    assert_eq!(e.field.as_deref(), Some("floor_z"));
}

#[test]
fn json_floor_and_head_objects_are_read_and_checked() {
    let body = r#"{"sample_rate_hz": 200, "units": "g", "x": [0, 1, 2], "y": [0, 0, 0], "z": [1, 1, 1],
                   "floor": {"z": [0.5, 0.25, 0]}, "head": {"z": [2, 3, 4], "x": [0, 0, 1]}}"#;
    let d = decode(body.as_bytes(), &named("rec.json")).unwrap();
    let g = spinedose_core::G_MS2 as f32;
    assert_eq!(
        d.recording.extra_channels(),
        vec![FLOOR_Z, Channel::new(Site::Head, Axis::X), HEAD_Z]
    );
    assert_eq!(
        d.recording.extra(FLOOR_Z).unwrap(),
        &[0.5 * g, 0.25 * g, 0.0]
    );
    assert_eq!(d.recording.extra(HEAD_Z).unwrap()[2], 4.0 * g);

    let short =
        r#"{"sample_rate_hz": 200, "x": [0, 1], "y": [0, 0], "z": [1, 1], "floor": {"z": [0.5]}}"#;
    let e = decode(short.as_bytes(), &named("rec.json")).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::TruncatedRow);
    assert_eq!(e.field.as_deref(), Some("floor.z"));

    let bad = r#"{"sample_rate_hz": 200, "x": [0, 1], "y": [0, 0], "z": [1, 1], "head": {"z": [0.5, "a"]}}"#;
    let e = decode(bad.as_bytes(), &named("rec.json")).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("head.z[1]"));
    assert_eq!(e.line, Some(1));
}

#[test]
fn raw_frames_follow_the_channel_list() {
    // x, y, z, floor_z, head_z per sample: 20 bytes.
    let mut bytes = Vec::new();
    for i in 0..6 {
        for v in [i as f32, 0.0, 1.0, 10.0 * i as f32, -(i as f32)] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    let options = IngestOptions {
        file_name: Some("rec.bin".into()),
        sample_rate: Some(SampleRate::new(100.0).unwrap()),
        wav_channels: Some("x,y,z,floor_z,head_z".parse().unwrap()),
        ..IngestOptions::default()
    };
    let d = decode(bytes.as_slice(), &options).unwrap();
    assert_eq!(d.recording.len(), 6);
    assert_eq!(d.recording.axis(Axis::X)[4], 4.0);
    assert_eq!(d.recording.extra(FLOOR_Z).unwrap()[4], 40.0);
    assert_eq!(d.recording.extra(HEAD_Z).unwrap()[4], -4.0);
    // A partial frame is refused at its byte offset.
    bytes.extend_from_slice(&[0u8; 12]);
    let e = decode(bytes.as_slice(), &options).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::PartialSample);
    assert_eq!(e.byte_offset, Some(120));
}
