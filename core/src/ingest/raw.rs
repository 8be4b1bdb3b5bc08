//! Raw binary: f32 little-endian, x,y,z interleaved, 12 bytes per sample (the Larson Davis HVM200 RAW
//! layout), or the frame a `channels` list names (`x,y,z,floor_z,head_z`: 20 bytes per sample). The file
//! carries no rate, so one must be declared.

use super::error::{IngestError, IngestErrorKind};
use super::wav_channels::ChannelUse;
use super::{Columns, IngestOptions};
use crate::Channel;
use std::io::{ErrorKind, Read};

/// What each f32 of a frame feeds: a seat axis (0–2), an extra channel (by its position in the output's
/// list) or nothing.
#[derive(Clone, Copy)]
enum Slot {
    Seat(usize),
    Extra(usize),
    Unused,
}

/// The frame layout: `x,y,z` without a channel list, else the list's order.
fn frame_layout(options: &IngestOptions) -> (Vec<Slot>, Vec<Channel>) {
    let Some(list) = &options.wav_channels else {
        return (
            vec![Slot::Seat(0), Slot::Seat(1), Slot::Seat(2)],
            Vec::new(),
        );
    };
    let mut extras = Vec::new();
    let slots = list
        .uses()
        .iter()
        .map(|u| match u {
            ChannelUse::Seat(a) => Slot::Seat(a.index()),
            ChannelUse::Extra(c) => {
                extras.push(*c);
                Slot::Extra(extras.len() - 1)
            }
            ChannelUse::Unused => Slot::Unused,
        })
        .collect();
    (slots, extras)
}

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
    let (slots, extra_channels) = frame_layout(options);
    let frame_bytes = 4 * slots.len();
    let scale = options.units.map_or(1.0, |u| u.to_ms2());
    let reserve = options
        .size_hint_bytes
        .and_then(|b| usize::try_from(b / frame_bytes as u64).ok())
        .unwrap_or(0)
        .min(1 << 31);
    let mut samples: [Vec<f32>; 3] = [
        Vec::with_capacity(reserve),
        Vec::with_capacity(reserve),
        Vec::with_capacity(reserve),
    ];
    let mut extras: Vec<Vec<f32>> = extra_channels
        .iter()
        .map(|_| Vec::with_capacity(reserve))
        .collect();
    let mut buf = vec![0u8; (1 << 16) / frame_bytes * frame_bytes + frame_bytes];
    let mut have = 0usize;
    let mut offset = 0u64;
    let mut frames = 0usize;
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
        let whole = have - have % frame_bytes;
        for chunk in buf[..whole].chunks_exact(frame_bytes) {
            for (i, (slot, b)) in slots.iter().zip(chunk.chunks_exact(4)).enumerate() {
                let out = match *slot {
                    Slot::Seat(a) => samples.get_mut(a),
                    Slot::Extra(k) => extras.get_mut(k),
                    Slot::Unused => None,
                };
                let Some(out) = out else { continue };
                let v = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
                let s = if scale == 1.0 {
                    v
                } else {
                    (f64::from(v) * scale) as f32
                };
                if !s.is_finite() {
                    let name = match *slot {
                        Slot::Seat(a) => ["x", "y", "z"].get(a).copied().unwrap_or("?").to_owned(),
                        Slot::Extra(k) => extra_channels
                            .get(k)
                            .map_or_else(|| "?".to_owned(), |c| c.name()),
                        Slot::Unused => "-".to_owned(),
                    };
                    return Err(IngestError::new(
                        IngestErrorKind::NonFinite,
                        format!("sample {frames} of {name} is not a finite number: {v}"),
                    )
                    .with_field(format!("{name}[{frames}]"))
                    .at_byte(offset + (i * 4) as u64));
                }
                out.push(s);
            }
            offset += frame_bytes as u64;
            frames += 1;
        }
        buf.copy_within(whole..have, 0);
        have -= whole;
    }
    if have > 0 {
        let names = options
            .wav_channels
            .as_ref()
            .map_or_else(|| "x,y,z".to_owned(), ToString::to_string);
        return Err(IngestError::new(
            IngestErrorKind::PartialSample,
            format!(
                "trailing partial sample: {have} byte(s) after the last whole {frame_bytes}-byte \
                 {names} sample"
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
        extras: extra_channels.into_iter().zip(extras).collect(),
    })
}
