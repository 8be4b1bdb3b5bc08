//! A PCM 16-bit, 3-channel RIFF/WAVE writer for the CLI and API tests (shared by `#[path]`).

/// The bytes of a plain (not EXTENSIBLE) PCM 16-bit WAVE file with three channels.
pub fn pcm16_wav(rate: u32, frames: &[[i16; 3]]) -> Vec<u8> {
    let data: Vec<u8> = frames
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let mut out = b"RIFF".to_vec();
    out.extend((36 + data.len() as u32).to_le_bytes());
    out.extend(b"WAVEfmt ");
    out.extend(16u32.to_le_bytes());
    out.extend(1u16.to_le_bytes()); // PCM
    out.extend(3u16.to_le_bytes());
    out.extend(rate.to_le_bytes());
    out.extend((rate * 6).to_le_bytes());
    out.extend(6u16.to_le_bytes());
    out.extend(16u16.to_le_bytes());
    out.extend(b"data");
    out.extend((data.len() as u32).to_le_bytes());
    out.extend(data);
    out
}
