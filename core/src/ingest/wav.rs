//! WAV: RIFF/WAVE with a `WAVE_FORMAT_PCM` (16/24/32-bit), `WAVE_FORMAT_IEEE_FLOAT` (32/64-bit) or
//! `WAVE_FORMAT_EXTENSIBLE` (either subformat) `fmt ` chunk. The rate comes from the header.
//!
//! Channels 1–3 are x, y, z (before the axis map) unless `wav_channels` names each channel (floor and head
//! channels included); channels neither named nor seat are ignored with a warning. Integer PCM carries no unit, so it needs `scale_ms2_per_unit` (one
//! value, or one per channel of the file); float samples are in `units` (m/s² when nothing says), or scaled
//! when a scale is given.
//!
//! The reader is ours rather than `hound`'s: hound 3.5 refuses IEEE float64 and reports no byte
//! offsets. It streams: only the x, y, z samples are kept.

use super::error::{IngestError, IngestErrorKind};
use super::wav_channels::{ChannelUse, WavChannels};
use super::{Columns, IngestOptions, Units};
use crate::Axis;
use std::io::{ErrorKind, Read};

const WAVE_FORMAT_PCM: u16 = 0x0001;
const WAVE_FORMAT_IEEE_FLOAT: u16 = 0x0003;
const WAVE_FORMAT_EXTENSIBLE: u16 = 0xFFFE;
/// Bytes 2..16 of every `KSDATAFORMAT_SUBTYPE_*` GUID (the first two hold the format tag).
const KSDATAFORMAT_TAIL: [u8; 14] = [
    0x00, 0x00, 0x00, 0x00, 0x10, 0x00, 0x80, 0x00, 0x00, 0xAA, 0x00, 0x38, 0x9B, 0x71,
];
/// A `fmt ` chunk longer than this is not a WAV header.
const MAX_FMT_BYTES: u32 = 1024;
/// A writer that streams sets the data length to this and leaves the real length to the end of file.
const STREAMING_LEN: u32 = u32::MAX;
/// The channel names: x, y, z, then `ch4`, `ch5`, ….
pub(super) fn channel_name(index: usize) -> String {
    match index {
        0 => "x".into(),
        1 => "y".into(),
        2 => "z".into(),
        i => format!("ch{}", i + 1),
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    /// Signed little-endian integers in a container of `bytes`, `shift` low padding bits.
    Int {
        bytes: usize,
        shift: u32,
    },
    F32,
    F64,
}

/// What the header says.
#[derive(Clone, Copy, Debug)]
struct Fmt {
    channels: usize,
    rate_hz: u32,
    block_align: usize,
    encoding: Encoding,
}

/// What [`read_wav`] decoded.
pub(super) struct WavData {
    pub columns: Columns,
    pub rate_hz: f64,
    pub units: Units,
    pub units_assumed: bool,
    /// Names of the channels not read as x, y, z (ignored).
    pub ignored: Vec<String>,
}

fn invalid(message: impl Into<String>, at: u64) -> IngestError {
    IngestError::new(IngestErrorKind::InvalidWav, message).at_byte(at)
}

fn scale_error(message: impl Into<String>) -> IngestError {
    IngestError::new(IngestErrorKind::InvalidScale, message).with_field("scale_ms2_per_unit")
}

/// Counts the bytes read so every error can say where it is.
struct Counted<R> {
    inner: R,
    pos: u64,
}

impl<R: Read> Counted<R> {
    /// Reads up to `buf.len()` bytes; fewer only at end of file.
    fn fill(&mut self, buf: &mut [u8]) -> Result<usize, IngestError> {
        let mut have = 0;
        while have < buf.len() {
            match self.inner.read(&mut buf[have..]) {
                Ok(0) => break,
                Ok(n) => have += n,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(IngestError::io(&e)),
            }
        }
        self.pos += have as u64;
        Ok(have)
    }

    fn exact(&mut self, buf: &mut [u8], what: &str) -> Result<(), IngestError> {
        let start = self.pos;
        let n = self.fill(buf)?;
        if n < buf.len() {
            return Err(invalid(
                format!(
                    "the file ends at byte {} inside the {what} (starting at byte {start}, {} bytes)",
                    self.pos,
                    buf.len()
                ),
                self.pos,
            ));
        }
        Ok(())
    }

    fn skip(&mut self, len: u64, what: &str) -> Result<(), IngestError> {
        let start = self.pos;
        let n = std::io::copy(&mut (&mut self.inner).take(len), &mut std::io::sink())
            .map_err(|e| IngestError::io(&e))?;
        self.pos += n;
        if n < len {
            return Err(invalid(
                format!(
                    "the file ends at byte {} inside the {what} chunk (starting at byte {start}, \
                     {len} bytes)",
                    self.pos
                ),
                self.pos,
            ));
        }
        Ok(())
    }
}

fn u16_at(b: &[u8], i: usize) -> u16 {
    u16::from_le_bytes([b[i], b[i + 1]])
}

fn u32_at(b: &[u8], i: usize) -> u32 {
    u32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]])
}

/// Parses a `fmt ` chunk body that starts at byte `at`.
fn parse_fmt(b: &[u8], at: u64) -> Result<Fmt, IngestError> {
    if b.len() < 16 {
        return Err(invalid(
            format!(
                "the fmt chunk holds {} bytes, at least 16 are needed",
                b.len()
            ),
            at,
        ));
    }
    let mut tag = u16_at(b, 0);
    let channels = usize::from(u16_at(b, 2));
    let rate_hz = u32_at(b, 4);
    let block_align = usize::from(u16_at(b, 12));
    let bits = u32::from(u16_at(b, 14));
    let mut valid_bits = bits;
    if tag == WAVE_FORMAT_EXTENSIBLE {
        if b.len() < 40 {
            return Err(invalid(
                format!(
                    "WAVE_FORMAT_EXTENSIBLE needs a 40-byte fmt chunk, this one holds {}",
                    b.len()
                ),
                at,
            ));
        }
        if b[26..40] != KSDATAFORMAT_TAIL {
            return Err(invalid(
                "WAVE_FORMAT_EXTENSIBLE with an unknown subformat GUID (only PCM and IEEE float are read)",
                at + 24,
            ));
        }
        let v = u32::from(u16_at(b, 18));
        // Some writers leave wValidBitsPerSample at 0 or larger than the container: use the container.
        if v > 0 && v <= bits {
            valid_bits = v;
        }
        tag = u16_at(b, 24);
    }
    if channels == 0 {
        return Err(invalid("the header declares 0 channels", at + 2));
    }
    let encoding = match (tag, bits) {
        (WAVE_FORMAT_PCM, 16 | 24 | 32) => Encoding::Int {
            bytes: (bits / 8) as usize,
            shift: bits - valid_bits,
        },
        (WAVE_FORMAT_IEEE_FLOAT, 32) => Encoding::F32,
        (WAVE_FORMAT_IEEE_FLOAT, 64) => Encoding::F64,
        (WAVE_FORMAT_PCM, _) => {
            return Err(invalid(
                format!("{bits}-bit PCM is not read (16, 24 and 32-bit are)"),
                at + 14,
            ));
        }
        (WAVE_FORMAT_IEEE_FLOAT, _) => {
            return Err(invalid(
                format!("{bits}-bit IEEE float is not read (32 and 64-bit are)"),
                at + 14,
            ));
        }
        (other, _) => {
            return Err(invalid(
                format!(
                    "WAV format tag 0x{other:04X} is not read (PCM 0x0001, IEEE float 0x0003 and \
                     WAVE_FORMAT_EXTENSIBLE are)"
                ),
                at,
            ));
        }
    };
    let width = match encoding {
        Encoding::Int { bytes, .. } => bytes,
        Encoding::F32 => 4,
        Encoding::F64 => 8,
    };
    if block_align != channels * width {
        return Err(invalid(
            format!(
                "block align {block_align} does not match {channels} channel(s) of {width} byte(s)"
            ),
            at + 12,
        ));
    }
    Ok(Fmt {
        channels,
        rate_hz,
        block_align,
        encoding,
    })
}

/// Which file channel holds source x, y, z and each extra channel, and the names of the others.
struct Layout {
    index: [usize; 3],
    names: [String; 3],
    extras: Vec<(crate::Channel, usize)>,
    ignored: Vec<String>,
}

fn layout(
    fmt: &Fmt,
    channels: Option<&WavChannels>,
    data_start: u64,
) -> Result<Layout, IngestError> {
    let Some(list) = channels else {
        if fmt.channels < 3 {
            return Err(IngestError::new(
                IngestErrorKind::MissingColumns,
                format!(
                    "the WAV file has {} channel(s): x, y and z (channels 1–3) are needed",
                    fmt.channels
                ),
            )
            .at_byte(data_start));
        }
        return Ok(Layout {
            index: [0, 1, 2],
            names: [0, 1, 2].map(channel_name),
            extras: Vec::new(),
            ignored: (3..fmt.channels).map(channel_name).collect(),
        });
    };
    if list.uses().len() != fmt.channels {
        return Err(IngestError::new(
            IngestErrorKind::InvalidChannels,
            format!(
                "channels names {} channel(s) ({list}); the WAV file has {}",
                list.uses().len(),
                fmt.channels
            ),
        )
        .with_field("channels")
        .at_byte(data_start));
    }
    let index = Axis::ALL.map(|a| list.index_of(a));
    let ignored = list
        .uses()
        .iter()
        .enumerate()
        .filter_map(|(i, u)| match u {
            ChannelUse::Seat(_) | ChannelUse::Extra(_) => None,
            ChannelUse::Unused => Some(format!("ch{}", i + 1)),
        })
        .collect();
    Ok(Layout {
        index,
        names: index.map(|i| format!("ch{}", i + 1)),
        extras: list.extras(),
        ignored,
    })
}

/// m/s² per unit of source x, y, z (file channels `index`), from the options and the encoding.
fn scales(
    fmt: &Fmt,
    options: &IngestOptions,
    index: [usize; 3],
) -> Result<([f64; 3], Units, bool), IngestError> {
    let list = &options.scale_ms2_per_unit;
    if list.is_empty() {
        return match fmt.encoding {
            Encoding::Int { .. } => Err(scale_error(
                "integer PCM samples carry no unit: give scale_ms2_per_unit (m/s^2 per count, one \
                 value or one per channel; --scale-ms2-per-unit in the CLI)",
            )),
            Encoding::F32 | Encoding::F64 => {
                let units = options.units.unwrap_or(Units::Ms2);
                Ok(([units.to_ms2(); 3], units, options.units.is_none()))
            }
        };
    }
    if options.units.is_some_and(|u| u != Units::Ms2) {
        return Err(scale_error(
            "scale_ms2_per_unit already converts to m/s^2: give it or units, not both",
        ));
    }
    if let Some(bad) = list.iter().find(|s| !s.is_finite() || **s == 0.0) {
        return Err(scale_error(format!(
            "scale_ms2_per_unit must be finite and non-zero, not {bad}"
        )));
    }
    let per = match list.len() {
        1 => [list[0]; 3],
        n if n == fmt.channels => index.map(|i| list.get(i).copied().unwrap_or(1.0)),
        n => {
            return Err(scale_error(format!(
                "{n} scale_ms2_per_unit values for {} channels: give one, or one per channel",
                fmt.channels
            )));
        }
    };
    Ok((per, Units::Ms2, false))
}

fn decode_sample(encoding: Encoding, b: &[u8]) -> f64 {
    match encoding {
        Encoding::Int { bytes, shift } => {
            let mut word = [0u8; 4];
            word[4 - bytes..].copy_from_slice(&b[..bytes]);
            // Left-aligned in an i32, then the sign-extending shift drops the container's low bytes
            // and any padding bits below the valid ones.
            let v = i32::from_le_bytes(word) >> (8 * (4 - bytes) as u32 + shift);
            f64::from(v)
        }
        Encoding::F32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        Encoding::F64 => f64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]),
    }
}

pub(super) fn read_wav<R: Read>(
    reader: R,
    options: &IngestOptions,
) -> Result<WavData, IngestError> {
    let mut r = Counted {
        inner: reader,
        pos: 0,
    };
    let mut head = [0u8; 12];
    let n = r.fill(&mut head)?;
    if n == 0 {
        return Err(IngestError::empty());
    }
    if n < 12 || &head[0..4] != b"RIFF" || &head[8..12] != b"WAVE" {
        return Err(invalid(
            "not a WAV file: it does not start with RIFF….WAVE",
            0,
        ));
    }
    let mut fmt: Option<Fmt> = None;
    let (data_start, data_len) = loop {
        let chunk_at = r.pos;
        let mut ch = [0u8; 8];
        r.exact(&mut ch, "chunk header")?;
        let id = [ch[0], ch[1], ch[2], ch[3]];
        let len = u32_at(&ch, 4);
        match &id {
            b"fmt " => {
                if fmt.is_some() {
                    return Err(invalid("a second fmt chunk", chunk_at));
                }
                if len > MAX_FMT_BYTES {
                    return Err(invalid(
                        format!(
                            "the fmt chunk declares {len} bytes (at most {MAX_FMT_BYTES} read)"
                        ),
                        chunk_at + 4,
                    ));
                }
                let mut body = vec![0u8; len as usize + (len as usize & 1)];
                r.exact(&mut body, "fmt chunk")?;
                fmt = Some(parse_fmt(&body[..len as usize], chunk_at + 8)?);
            }
            b"data" => {
                if fmt.is_none() {
                    return Err(invalid(
                        "the data chunk comes before any fmt chunk",
                        chunk_at,
                    ));
                }
                break (r.pos, len);
            }
            _ => {
                let name = String::from_utf8_lossy(&id).into_owned();
                r.skip(u64::from(len) + u64::from(len & 1), &format!("{name:?}"))?;
            }
        }
    };
    let Some(fmt) = fmt else {
        return Err(invalid("no fmt chunk", data_start));
    };
    let layout = layout(&fmt, options.wav_channels.as_ref(), data_start)?;
    let (per, units, units_assumed) = scales(&fmt, options, layout.index)?;
    // An extra channel's scale follows the seat's rule: one value for all, else its own.
    let extra_per: Vec<f64> = layout
        .extras
        .iter()
        .map(|&(_, i)| match options.scale_ms2_per_unit.as_slice() {
            [] => per[0],
            [one] => *one,
            list => list.get(i).copied().unwrap_or(per[0]),
        })
        .collect();
    let mut extra_samples: Vec<Vec<f32>> = layout.extras.iter().map(|_| Vec::new()).collect();
    if let Some(d) = options.sample_rate {
        let header = f64::from(fmt.rate_hz);
        if (d.hz() - header).abs() > 0.01 * header {
            return Err(IngestError::new(
                IngestErrorKind::SampleRateMismatch,
                format!(
                    "the declared sample rate {} Hz disagrees with the WAV header ({} Hz) by more \
                     than 1 %",
                    d.hz(),
                    fmt.rate_hz
                ),
            )
            .with_field("sample_rate_hz"));
        }
    }
    let streaming = data_len == STREAMING_LEN;
    let block = fmt.block_align;
    let frames_hint = if streaming {
        options.size_hint_bytes.unwrap_or(0) / block as u64
    } else {
        u64::from(data_len) / block as u64
    };
    let reserve = usize::try_from(frames_hint).unwrap_or(0).min(1 << 24);
    let mut samples: [Vec<f32>; 3] = [
        Vec::with_capacity(reserve),
        Vec::with_capacity(reserve),
        Vec::with_capacity(reserve),
    ];
    let width = block / fmt.channels;
    let frames_per_buf = ((1 << 16) / block).max(1);
    let mut buf = vec![0u8; frames_per_buf * block];
    let mut left = if streaming {
        u64::MAX
    } else {
        u64::from(data_len)
    };
    while left > 0 {
        let want = usize::try_from(left.min(buf.len() as u64)).unwrap_or(buf.len());
        let at = r.pos;
        let n = r.fill(&mut buf[..want])?;
        if n < want && !streaming {
            return Err(invalid(
                format!(
                    "truncated: the data chunk (from byte {data_start}) declares {data_len} bytes, \
                     the file ends after {}",
                    r.pos - data_start
                ),
                r.pos,
            ));
        }
        let whole = n - n % block;
        for (f, frame) in buf[..whole].chunks_exact(block).enumerate() {
            for (c, slot) in samples.iter_mut().enumerate() {
                let channel = layout.index[c];
                let raw = decode_sample(fmt.encoding, &frame[channel * width..]);
                let s = if per[c] == 1.0 { raw } else { raw * per[c] } as f32;
                if !s.is_finite() {
                    let index = slot.len();
                    let name = &layout.names[c];
                    return Err(IngestError::new(
                        IngestErrorKind::NonFinite,
                        format!("sample {index} of {name} is not a finite number: {raw}"),
                    )
                    .with_field(format!("{name}[{index}]"))
                    .at_byte(at + (f * block + channel * width) as u64));
                }
                slot.push(s);
            }
            for (k, (&(channel, file_channel), slot)) in
                layout.extras.iter().zip(&mut extra_samples).enumerate()
            {
                let raw = decode_sample(fmt.encoding, &frame[file_channel * width..]);
                let scale = extra_per.get(k).copied().unwrap_or(1.0);
                let s = if scale == 1.0 { raw } else { raw * scale } as f32;
                if !s.is_finite() {
                    let index = slot.len();
                    return Err(IngestError::new(
                        IngestErrorKind::NonFinite,
                        format!("sample {index} of {channel} is not a finite number: {raw}"),
                    )
                    .with_field(format!("{channel}[{index}]"))
                    .at_byte(at + (f * block + file_channel * width) as u64));
                }
                slot.push(s);
            }
        }
        if whole < n {
            return Err(IngestError::new(
                IngestErrorKind::PartialSample,
                format!(
                    "trailing partial frame: {} byte(s) after the last whole {block}-byte frame",
                    n - whole
                ),
            )
            .at_byte(at + whole as u64));
        }
        if n < want {
            break;
        }
        left = left.saturating_sub(n as u64);
    }
    if samples[0].is_empty() {
        return Err(IngestError::empty());
    }
    Ok(WavData {
        columns: Columns {
            samples,
            names: layout.names,
            extras: layout
                .extras
                .iter()
                .map(|&(c, _)| c)
                .zip(extra_samples)
                .collect(),
        },
        rate_hz: f64::from(fmt.rate_hz),
        units,
        units_assumed,
        ignored: layout.ignored,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_sign_extend_and_drop_padding() {
        let i16 = Encoding::Int { bytes: 2, shift: 0 };
        assert_eq!(decode_sample(i16, &(-2i16).to_le_bytes()), -2.0);
        let i24 = Encoding::Int { bytes: 3, shift: 0 };
        assert_eq!(decode_sample(i24, &[0x00, 0x00, 0x80]), -8_388_608.0);
        assert_eq!(decode_sample(i24, &[0xFF, 0xFF, 0xFF]), -1.0);
        assert_eq!(decode_sample(i24, &[0x01, 0x00, 0x00]), 1.0);
        // 20 valid bits left-justified in a 24-bit container.
        let i20 = Encoding::Int { bytes: 3, shift: 4 };
        assert_eq!(decode_sample(i20, &[0x10, 0x00, 0x00]), 1.0);
        let i32 = Encoding::Int { bytes: 4, shift: 0 };
        assert_eq!(
            decode_sample(i32, &i32::MIN.to_le_bytes()),
            f64::from(i32::MIN)
        );
    }
}
