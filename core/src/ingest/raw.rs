//! Raw binary: f32 little-endian, x,y,z interleaved, 12 bytes per sample (the Larson Davis HVM200 RAW
//! layout). The file carries no rate, so one must be declared.

use super::error::{IngestError, IngestErrorKind};
use super::{Columns, IngestOptions};
use std::io::{ErrorKind, Read};

const SAMPLE_BYTES: usize = 12;

pub(super) fn read_raw<R: Read>(
    mut reader: R,
    options: &IngestOptions,
) -> Result<Columns, IngestError> {
    if options.sample_rate.is_none() {
        return Err(IngestError::new(
            IngestErrorKind::SampleRateRequired,
            "raw f32 data carries no sample rate: declare it",
        ));
    }
    let scale = options.units.map_or(1.0, |u| u.to_ms2());
    let reserve = options
        .size_hint_bytes
        .and_then(|b| usize::try_from(b / SAMPLE_BYTES as u64).ok())
        .unwrap_or(0)
        .min(1 << 31);
    let mut samples: [Vec<f32>; 3] = [
        Vec::with_capacity(reserve),
        Vec::with_capacity(reserve),
        Vec::with_capacity(reserve),
    ];
    let mut buf = vec![0u8; 1 << 16];
    let mut have = 0usize;
    let mut offset = 0u64;
    loop {
        let n = match reader.read(&mut buf[have..]) {
            Ok(n) => n,
            Err(e) if e.kind() == ErrorKind::Interrupted => continue,
            Err(e) => return Err(IngestError::io(&e)),
        };
        if n == 0 {
            break;
        }
        have += n;
        let whole = have - have % SAMPLE_BYTES;
        for chunk in buf[..whole].chunks_exact(SAMPLE_BYTES) {
            for (axis, (slot, b)) in samples.iter_mut().zip(chunk.chunks_exact(4)).enumerate() {
                let v = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
                let s = if scale == 1.0 {
                    v
                } else {
                    (f64::from(v) * scale) as f32
                };
                if !s.is_finite() {
                    let index = slot.len();
                    let name = ["x", "y", "z"].get(axis).copied().unwrap_or("?");
                    return Err(IngestError::new(
                        IngestErrorKind::NonFinite,
                        format!("sample {index} of {name} is not a finite number: {v}"),
                    )
                    .with_field(format!("{name}[{index}]"))
                    .at_byte(offset + (axis * 4) as u64));
                }
                slot.push(s);
            }
            offset += SAMPLE_BYTES as u64;
        }
        buf.copy_within(whole..have, 0);
        have -= whole;
    }
    if have > 0 {
        return Err(IngestError::new(
            IngestErrorKind::PartialSample,
            format!(
                "trailing partial sample: {have} byte(s) after the last whole 12-byte x,y,z sample"
            ),
        )
        .at_byte(offset));
    }
    if samples[0].is_empty() {
        return Err(IngestError::empty());
    }
    Ok(Columns {
        samples,
        names: ["x", "y", "z"].map(String::from),
    })
}
