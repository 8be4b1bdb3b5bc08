//! WAV input through the public API. Fixtures are written here: by `hound` (which writes
//! WAVE_FORMAT_EXTENSIBLE for three or more channels) and by a minimal hand writer (plain PCM / IEEE
//! float `fmt ` chunks, and float64, which hound cannot write). Every WAV is compared with the CSV of
//! the same samples.

use proptest::prelude::*;
use spinedose_core::SampleRate;
use spinedose_core::ingest::{
    AxisMap, Decoded, Format, IngestError, IngestErrorKind, IngestOptions, Units, decode,
};
use std::io::Cursor;

const RATE: u32 = 1200;
const N: usize = 240;

/// Known physical samples (m/s²), f32-representable so float WAV and CSV agree exactly.
fn signal() -> Vec<[f32; 3]> {
    (0..N)
        .map(|i| {
            let t = i as f64 / f64::from(RATE);
            [
                (0.5 * (2.0 * std::f64::consts::PI * 2.0 * t).sin()) as f32,
                (0.2 * (2.0 * std::f64::consts::PI * 7.0 * t).sin() - 0.05) as f32,
                (9.80665 + 1.0 * (2.0 * std::f64::consts::PI * 4.0 * t).sin()) as f32,
            ]
        })
        .collect()
}

fn csv_of(rows: &[[f32; 3]]) -> Decoded {
    let mut text = String::from("x,y,z\n");
    for r in rows {
        text.push_str(&format!("{},{},{}\n", r[0], r[1], r[2]));
    }
    decode(
        text.as_bytes(),
        &IngestOptions {
            format: Some(Format::Csv),
            units: Some(Units::Ms2),
            sample_rate: Some(SampleRate::new(f64::from(RATE)).unwrap()),
            ..IngestOptions::default()
        },
    )
    .unwrap()
}

fn wav_options(scale: &[f64]) -> IngestOptions {
    IngestOptions {
        file_name: Some("rec.wav".into()),
        scale_ms2_per_unit: scale.to_vec(),
        ..IngestOptions::default()
    }
}

/// hound's writer: 3+ channels → WAVE_FORMAT_EXTENSIBLE.
fn hound_wav<S: hound::Sample + Copy>(
    bits: u16,
    format: hound::SampleFormat,
    frames: &[Vec<S>],
) -> Vec<u8> {
    let spec = hound::WavSpec {
        channels: frames[0].len() as u16,
        sample_rate: RATE,
        bits_per_sample: bits,
        sample_format: format,
    };
    let mut out = Cursor::new(Vec::new());
    let mut w = hound::WavWriter::new(&mut out, spec).unwrap();
    for f in frames {
        for &s in f {
            w.write_sample(s).unwrap();
        }
    }
    w.finalize().unwrap();
    out.into_inner()
}

/// A minimal writer: `tag` 1 (PCM) or 3 (IEEE float) plain, or `extensible` with that subformat.
fn hand_wav(tag: u16, bits: u16, channels: u16, extensible: bool, data: &[u8]) -> Vec<u8> {
    hand_wav_with(tag, bits, channels, extensible, data, true)
}

/// `odd_chunk`: an odd-length `LIST` chunk before the data (its pad byte must be skipped; hound 3.5
/// does not skip it, so the cross-check leaves it out).
fn hand_wav_with(
    tag: u16,
    bits: u16,
    channels: u16,
    extensible: bool,
    data: &[u8],
    odd_chunk: bool,
) -> Vec<u8> {
    let block = channels * bits / 8;
    let mut fmt = Vec::new();
    fmt.extend(if extensible { 0xFFFEu16 } else { tag }.to_le_bytes());
    fmt.extend(channels.to_le_bytes());
    fmt.extend(RATE.to_le_bytes());
    fmt.extend((RATE * u32::from(block)).to_le_bytes());
    fmt.extend(block.to_le_bytes());
    fmt.extend(bits.to_le_bytes());
    if extensible {
        fmt.extend(22u16.to_le_bytes());
        fmt.extend(bits.to_le_bytes());
        fmt.extend(0u32.to_le_bytes());
        fmt.extend(tag.to_le_bytes());
        fmt.extend([
            0x00, 0x00, 0x00, 0x00, 0x10, 0x00, 0x80, 0x00, 0x00, 0xAA, 0x00, 0x38, 0x9B, 0x71,
        ]);
    }
    let mut body = b"WAVE".to_vec();
    body.extend(b"fmt ");
    body.extend((fmt.len() as u32).to_le_bytes());
    body.extend(&fmt);
    if odd_chunk {
        body.extend(b"LIST");
        body.extend(3u32.to_le_bytes());
        body.extend(b"abc\0");
    }
    body.extend(b"data");
    body.extend((data.len() as u32).to_le_bytes());
    body.extend(data);
    let mut out = b"RIFF".to_vec();
    out.extend((body.len() as u32).to_le_bytes());
    out.extend(body);
    out
}

fn max_abs_diff(a: &Decoded, b: &Decoded) -> f64 {
    let (ra, rb) = (a.recording.axes(), b.recording.axes());
    [(&ra.x, &rb.x), (&ra.y, &rb.y), (&ra.z, &rb.z)]
        .iter()
        .flat_map(|(p, q)| {
            assert_eq!(p.len(), q.len());
            p.iter()
                .zip(q.iter())
                .map(|(u, v)| (f64::from(*u) - f64::from(*v)).abs())
        })
        .fold(0.0, f64::max)
}

fn quantise(rows: &[[f32; 3]], scale: f64) -> Vec<[i32; 3]> {
    rows.iter()
        .map(|r| r.map(|v| (f64::from(v) / scale).round() as i32))
        .collect()
}

#[test]
fn float32_extensible_equals_the_csv_exactly_with_the_header_rate() {
    let rows = signal();
    let frames: Vec<Vec<f32>> = rows.iter().map(|r| r.to_vec()).collect();
    let bytes = hound_wav(32, hound::SampleFormat::Float, &frames);
    assert_eq!(u16::from_le_bytes([bytes[20], bytes[21]]), 0xFFFE);
    let d = decode(bytes.as_slice(), &wav_options(&[])).unwrap();
    assert_eq!(d.recording, csv_of(&rows).recording);
    assert_eq!(d.recording.rate().hz(), f64::from(RATE));
    assert_eq!(d.source.format, Format::Wav);
    assert_eq!(d.source.units, Units::Ms2);
    assert!(!d.source.sample_rate_inferred);
    assert!(d.source.warnings.iter().any(|w| w.code == "units_assumed"));
    // Sniffed without a name or format.
    let sniffed = decode(bytes.as_slice(), &IngestOptions::default()).unwrap();
    assert_eq!(sniffed.source.format, Format::Wav);
    assert_eq!(sniffed.recording, d.recording);
}

#[test]
fn plain_float32_and_float64_plain_and_extensible_equal_the_csv_exactly() {
    let rows = signal();
    let csv = csv_of(&rows).recording;
    let f32_data: Vec<u8> = rows
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let f64_data: Vec<u8> = rows
        .iter()
        .flatten()
        .flat_map(|v| f64::from(*v).to_le_bytes())
        .collect();
    for (name, bytes) in [
        ("float32", hand_wav(3, 32, 3, false, &f32_data)),
        ("float64", hand_wav(3, 64, 3, false, &f64_data)),
        ("float64 extensible", hand_wav(3, 64, 3, true, &f64_data)),
    ] {
        let d = decode(bytes.as_slice(), &wav_options(&[])).unwrap();
        assert_eq!(d.recording, csv, "{name}");
        assert_eq!(d.recording.rate().hz(), f64::from(RATE), "{name}");
    }
    // Float in g when told so.
    let g = decode(
        hand_wav(3, 64, 3, false, &f64_data).as_slice(),
        &IngestOptions {
            units: Some(Units::G),
            ..wav_options(&[])
        },
    )
    .unwrap();
    assert_eq!(g.source.units, Units::G);
    let z = &g.recording.axes().z;
    assert!((f64::from(z[0]) - f64::from(rows[0][2]) * 9.80665).abs() < 1e-5);
}

#[test]
fn pcm_16_24_32_equal_the_csv_within_half_a_count() {
    let rows = signal();
    let csv = csv_of(&rows);
    for (bits, scale) in [
        (16u16, 12.0 / 32768.0),
        (24, 12.0 / 8_388_608.0),
        (32, 1e-6),
    ] {
        let q = quantise(&rows, scale);
        let mut files = Vec::new();
        match bits {
            16 => {
                let frames: Vec<Vec<i16>> = q
                    .iter()
                    .map(|r| r.iter().map(|&v| v as i16).collect())
                    .collect();
                files.push(("hound", hound_wav(16, hound::SampleFormat::Int, &frames)));
                let data: Vec<u8> = frames
                    .iter()
                    .flatten()
                    .flat_map(|v| v.to_le_bytes())
                    .collect();
                files.push(("plain", hand_wav(1, 16, 3, false, &data)));
            }
            24 => {
                let frames: Vec<Vec<i32>> = q.iter().map(|r| r.to_vec()).collect();
                files.push(("hound", hound_wav(24, hound::SampleFormat::Int, &frames)));
                let data: Vec<u8> = q
                    .iter()
                    .flatten()
                    .flat_map(|v| v.to_le_bytes()[..3].to_vec())
                    .collect();
                files.push(("plain", hand_wav(1, 24, 3, false, &data)));
            }
            _ => {
                let frames: Vec<Vec<i32>> = q.iter().map(|r| r.to_vec()).collect();
                files.push(("hound", hound_wav(32, hound::SampleFormat::Int, &frames)));
            }
        }
        for (writer, bytes) in files {
            let d = decode(bytes.as_slice(), &wav_options(&[scale])).unwrap();
            let err = max_abs_diff(&d, &csv);
            // Half a count, plus f32 rounding of values up to ~11 m/s².
            let bound = scale / 2.0 + 11.0 * f64::from(f32::EPSILON);
            assert!(err <= bound, "{bits}-bit {writer}: {err} > {bound}");
            assert!(
                err > 0.0 || bits == 32,
                "{bits}-bit {writer}: quantised exactly?"
            );
            assert_eq!(d.recording.rate().hz(), f64::from(RATE));
            assert_eq!(d.source.units, Units::Ms2);
            assert!(d.source.warnings.is_empty(), "{:?}", d.source.warnings);
        }
    }
}

#[test]
fn pcm_without_a_scale_is_refused_and_the_scale_may_be_per_channel() {
    let frames: Vec<Vec<i16>> = (0..10).map(|i| vec![i, 2 * i, -3 * i]).collect();
    let bytes = hound_wav(16, hound::SampleFormat::Int, &frames);
    let e = decode(bytes.as_slice(), &wav_options(&[])).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::InvalidScale);
    assert!(e.message.contains("scale_ms2_per_unit"), "{e}");

    let d = decode(bytes.as_slice(), &wav_options(&[0.5, 0.25, 2.0])).unwrap();
    let a = d.recording.axes();
    assert_eq!(a.x[4], 2.0);
    assert_eq!(a.y[4], 2.0);
    assert_eq!(a.z[4], -24.0);

    let e = decode(bytes.as_slice(), &wav_options(&[1.0, 2.0])).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::InvalidScale);
    let e = decode(bytes.as_slice(), &wav_options(&[f64::NAN])).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::InvalidScale);
}

#[test]
fn extra_channels_are_ignored_with_a_warning_and_the_axis_map_applies() {
    let frames: Vec<Vec<f32>> = (0..10)
        .map(|i| (0..5).map(|c| (10 * c + i) as f32).collect())
        .collect();
    let bytes = hound_wav(32, hound::SampleFormat::Float, &frames);
    let d = decode(bytes.as_slice(), &wav_options(&[])).unwrap();
    let w = d
        .source
        .warnings
        .iter()
        .find(|w| w.code == "wav_channels_ignored")
        .expect("a warning");
    assert!(w.message.contains("ch4, ch5"), "{}", w.message);
    assert_eq!(d.recording.axes().z[3], 23.0);
    assert_eq!(d.source.columns, ["x", "y", "z"]);

    // One scale per channel of the file (5), only the first three used.
    let scaled = decode(bytes.as_slice(), &wav_options(&[1.0, 1.0, 2.0, 9.0, 9.0])).unwrap();
    assert_eq!(scaled.recording.axes().z[3], 46.0);

    let mapped = decode(
        bytes.as_slice(),
        &IngestOptions {
            axis_map: "x=-y,y=x,z=z".parse::<AxisMap>().unwrap(),
            ..wav_options(&[])
        },
    )
    .unwrap();
    assert_eq!(mapped.recording.axes().x[3], -13.0);
    assert_eq!(mapped.recording.axes().y[3], 3.0);
}

/// `wav_channels` for a list that parses.
fn channels(list: &str, scale: &[f64]) -> IngestOptions {
    IngestOptions {
        wav_channels: Some(list.parse().unwrap()),
        ..wav_options(scale)
    }
}

#[test]
fn a_channel_list_reads_x_y_z_from_any_channels_of_the_file() {
    // The known signal written as a 5-channel logger would: tachometer, z, x, (floor z), y.
    let rows = signal();
    let frames: Vec<Vec<f32>> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| vec![1000.0 + i as f32, r[2], r[0], -r[2], r[1]])
        .collect();
    let bytes = hound_wav(32, hound::SampleFormat::Float, &frames);
    let d = decode(bytes.as_slice(), &channels("-,z,x,floor_z,y", &[])).unwrap();
    // Exactly the CSV of the same samples: nothing of the other channels leaks in.
    assert_eq!(max_abs_diff(&d, &csv_of(&rows)), 0.0);
    assert_eq!(d.source.columns, ["ch3", "ch5", "ch2"]);
    let w = d
        .source
        .warnings
        .iter()
        .find(|w| w.code == "wav_channels_ignored")
        .expect("a warning");
    assert!(w.message.contains("ch1 ignored"), "{}", w.message);
    // The floor channel is read into the recording, on the seat's axes and scale.
    let floor = d
        .recording
        .extra(spinedose_core::Channel::new(
            spinedose_core::Site::Floor,
            spinedose_core::Axis::Z,
        ))
        .expect("floor_z");
    let neg_z: Vec<f32> = d.recording.axes().z.iter().map(|v| -v).collect();
    assert_eq!(floor, neg_z.as_slice());
    assert_eq!(d.source.extra_channels, ["floor_z"]);

    // Per-channel scales follow the file's channels, not x, y, z.
    let pcm: Vec<Vec<i16>> = (0..10).map(|i| vec![i, 2 * i, -3 * i]).collect();
    let bytes = hound_wav(16, hound::SampleFormat::Int, &pcm);
    let d = decode(bytes.as_slice(), &channels("z,x,y", &[0.5, 0.25, 2.0])).unwrap();
    let a = d.recording.axes();
    assert_eq!(a.z[4], 2.0); // channel 1: 4 × 0.5
    assert_eq!(a.x[4], 2.0); // channel 2: 8 × 0.25
    assert_eq!(a.y[4], -24.0); // channel 3: −12 × 2

    // A list that does not fit the file names the field and what the file has.
    let e = decode(bytes.as_slice(), &channels("x,y,z,-", &[0.5])).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::InvalidChannels);
    assert_eq!(e.field.as_deref(), Some("channels"));
    assert!(e.message.contains("the WAV file has 3"), "{e}");
}

#[test]
fn fewer_than_three_channels_is_refused() {
    let frames: Vec<Vec<f32>> = (0..10).map(|i| vec![i as f32, 0.0]).collect();
    let e = decode(
        hound_wav(32, hound::SampleFormat::Float, &frames).as_slice(),
        &wav_options(&[]),
    )
    .unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::MissingColumns);
    assert!(e.message.contains("2 channel"), "{e}");
}

#[test]
fn a_truncated_data_chunk_is_located() {
    let rows = signal();
    let data: Vec<u8> = rows
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let full = hand_wav(3, 32, 3, false, &data);
    let cut = &full[..full.len() - 17];
    let e = decode(cut, &wav_options(&[])).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::InvalidWav);
    assert_eq!(e.byte_offset, Some(cut.len() as u64));
    assert!(e.message.contains("truncated"), "{e}");
    // Cut inside the header.
    let e = decode(&full[..30], &wav_options(&[])).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::InvalidWav);
    assert_eq!(e.byte_offset, Some(30));
}

#[test]
fn a_data_length_that_is_not_whole_frames_is_located() {
    let data = vec![0u8; 12 * 4 + 5];
    let e = decode(
        hand_wav(3, 32, 3, false, &data).as_slice(),
        &wav_options(&[]),
    )
    .unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::PartialSample);
    assert!(e.byte_offset.is_some());
}

#[test]
fn wrong_or_garbage_headers_are_refused() {
    let data: Vec<u8> = vec![0u8; 24];
    let good = hand_wav(3, 32, 3, false, &data);
    let mut cases: Vec<(&str, Vec<u8>, u64)> = Vec::new();
    let mut not_wave = good.clone();
    not_wave[8..12].copy_from_slice(b"AVI ");
    cases.push(("not WAVE", not_wave, 0));
    cases.push((
        "garbage",
        b"hello, this is not a wav file at all".to_vec(),
        0,
    ));
    let mut tag = good.clone();
    tag[20..22].copy_from_slice(&0x0055u16.to_le_bytes()); // MP3
    cases.push(("mp3 tag", tag, 20));
    let mut bits = good.clone();
    bits[34..36].copy_from_slice(&12u16.to_le_bytes());
    cases.push(("12-bit float", bits, 34));
    let mut align = good.clone();
    align[32..34].copy_from_slice(&7u16.to_le_bytes());
    cases.push(("block align", align, 32));
    let mut zero = good.clone();
    zero[22..24].copy_from_slice(&0u16.to_le_bytes());
    cases.push(("0 channels", zero, 22));
    let mut huge_fmt = good.clone();
    huge_fmt[16..20].copy_from_slice(&u32::MAX.to_le_bytes());
    cases.push(("huge fmt", huge_fmt, 16));
    for (name, bytes, at) in cases {
        let e = decode(bytes.as_slice(), &wav_options(&[])).unwrap_err();
        assert_eq!(e.kind, IngestErrorKind::InvalidWav, "{name}: {e}");
        assert_eq!(e.byte_offset, Some(at), "{name}: {e}");
    }
    // A 0 Hz header rate.
    let mut rate = good.clone();
    rate[24..28].copy_from_slice(&0u32.to_le_bytes());
    let e = decode(rate.as_slice(), &wav_options(&[])).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::InvalidSampleRate);
    // A declared rate that disagrees with the header.
    let e = decode(
        good.as_slice(),
        &IngestOptions {
            sample_rate: Some(SampleRate::new(1000.0).unwrap()),
            ..wav_options(&[])
        },
    )
    .unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::SampleRateMismatch);
    // Non-finite float samples are located.
    let mut nan = good.clone();
    let at = nan.len() - 8;
    nan[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let e = decode(nan.as_slice(), &wav_options(&[])).unwrap_err();
    assert_eq!(e.kind, IngestErrorKind::NonFinite);
    assert_eq!(e.byte_offset, Some(at as u64));
    assert_eq!(e.field.as_deref(), Some("y[1]"));
}

#[test]
fn hound_reads_the_hand_written_files_the_same() {
    let data: Vec<u8> = (0..30i16)
        .flat_map(|v| (v * 100 - 1500).to_le_bytes())
        .collect();
    let bytes = hand_wav_with(1, 16, 3, false, &data, false);
    let ours = decode(bytes.as_slice(), &wav_options(&[1.0])).unwrap();
    let theirs: Vec<i16> = hound::WavReader::new(bytes.as_slice())
        .unwrap()
        .samples::<i16>()
        .map(Result::unwrap)
        .collect();
    let a = ours.recording.axes();
    for (i, s) in theirs.chunks(3).enumerate() {
        assert_eq!([a.x[i], a.y[i], a.z[i]], [s[0], s[1], s[2]].map(f32::from));
    }
}

fn located(e: &IngestError) -> bool {
    e.byte_offset.is_some()
        || matches!(
            e.kind,
            IngestErrorKind::Empty
                | IngestErrorKind::InvalidScale
                | IngestErrorKind::InvalidSampleRate
                | IngestErrorKind::MissingColumns
                | IngestErrorKind::SampleRateMismatch
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400), pcm in any::<bool>()) {
        let options = IngestOptions { format: Some(Format::Wav), ..wav_options(if pcm { &[0.01] } else { &[] }) };
        if let Err(e) = decode(bytes.as_slice(), &options) {
            prop_assert!(located(&e), "{e:?}");
        }
    }

    #[test]
    fn mutated_headers_never_panic(
        edits in prop::collection::vec((0usize..120, any::<u8>()), 1..6),
        cut in 0usize..200,
        float in any::<bool>(),
    ) {
        let data: Vec<u8> = (0..96u8).collect();
        let mut bytes = if float {
            hand_wav(3, 64, 3, true, &data)
        } else {
            hand_wav(1, 24, 4, false, &data)
        };
        for (i, b) in edits {
            if let Some(slot) = bytes.get_mut(i) {
                *slot = b;
            }
        }
        bytes.truncate(bytes.len().saturating_sub(cut % 40));
        if let Err(e) = decode(bytes.as_slice(), &wav_options(&[0.001])) {
            prop_assert!(located(&e), "{e:?}");
        }
    }
}
