//! Telematics JSON decoder on arbitrary bytes: must return Ok or a located error, never panic.
//! Run: `cargo +nightly fuzz run fuzz_json` (from the repository root).
#![no_main]

use libfuzzer_sys::fuzz_target;
use spinedose_core::SampleRate;
use spinedose_core::ingest::{Format, IngestOptions, decode};

fuzz_target!(|data: &[u8]| {
    let (flags, body) = data.split_first().map_or((0, data), |(f, rest)| (*f, rest));
    let options = IngestOptions {
        format: Some(Format::Json),
        sample_rate: (flags & 1 == 1).then(|| SampleRate::new(100.0).ok()).flatten(),
        ..IngestOptions::default()
    };
    if let Err(e) = decode(body, &options) {
        let _ = e.to_string();
    }
});
