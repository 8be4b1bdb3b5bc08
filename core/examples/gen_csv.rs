//! Writes the benchmark recording: 8 h at 1 kHz, `t,x,y,z`, relative seconds and m/s² with 6 decimals
//! (~28.8 M rows, ~1.1 GB). Usage: `cargo run --release -p spinedose-core --example gen_csv -- OUT.csv
//! [hours] [rate_hz]`.

use std::io::Write;

/// Appends v (in millionths) as `[-]int.frac6`.
fn push_micro(out: &mut Vec<u8>, micro: i64) {
    if micro < 0 {
        out.push(b'-');
    }
    let m = micro.unsigned_abs();
    let _ = write!(out, "{}.{:06}", m / 1_000_000, m % 1_000_000);
}

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        eprintln!("usage: gen_csv OUT.csv [hours=8] [rate_hz=1000]");
        std::process::exit(2);
    };
    let hours: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(8.0);
    let rate: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000.0);
    let rows = (hours * 3600.0 * rate).round() as u64;
    let file = std::fs::File::create(&path)?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
    w.write_all(b"t,x,y,z\n")?;
    let tau = 2.0 * std::f64::consts::PI;
    // A cheap deterministic noise (xorshift) on top of seat-like tones, z with gravity.
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut line = Vec::with_capacity(64);
    for i in 0..rows {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let noise = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        let t = i as f64 / rate;
        let x = 0.5 * (tau * 2.0 * t).sin() + 0.1 * noise;
        let y = 0.2 * (tau * 7.0 * t).sin() - 0.1 * noise;
        let z = 9.80665 + (tau * 4.0 * t).sin() + 0.3 * noise;
        line.clear();
        push_micro(&mut line, (i as f64 * 1e6 / rate).round() as i64);
        for v in [x, y, z] {
            line.push(b',');
            push_micro(&mut line, (v * 1e6).round() as i64);
        }
        line.push(b'\n');
        w.write_all(&line)?;
    }
    w.flush()?;
    eprintln!("wrote {rows} rows to {path}");
    Ok(())
}
