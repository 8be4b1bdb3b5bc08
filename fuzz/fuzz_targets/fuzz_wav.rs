//! WAV decoder on arbitrary bytes: must return Ok or a located error, never panic.
//! Run: `cargo +nightly fuzz run fuzz_wav` (from the repository root).
#![no_main]

use libfuzzer_sys::fuzz_target;
use spinedose_core::SampleRate;
use spinedose_core::ingest::{Format, IngestOptions, decode};

fuzz_target!(|data: &[u8]| {
    // The first byte picks the options: a scale (PCM decodes), per-channel scales, a declared rate.
    let (flags, body) = data.split_first().map_or((0, data), |(f, rest)| (*f, rest));
    let scale_ms2_per_unit = match flags & 3 {
        0 => Vec::new(),
        1 => vec![0.001],
        2 => vec![0.001, 0.002, 0.003],
        _ => vec![1e30, 1.0, -1.0, 2.0],
    };
    let options = IngestOptions {
        format: Some(Format::Wav),
        sample_rate: (flags & 4 == 4).then(|| SampleRate::new(48_000.0).ok()).flatten(),
        scale_ms2_per_unit,
        ..IngestOptions::default()
    };
    if let Err(e) = decode(body, &options) {
        let _ = e.to_string();
    }
});
