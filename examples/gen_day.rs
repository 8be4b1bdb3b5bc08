//! Writes a synthetic seat recording for benchmarks: `gen_day OUT [--hours 8] [--rate 1000] [--format csv|raw]`.
//!
//! Vertical vibration with a 1 g offset (a DC-coupled sensor), lateral and fore-aft sines, and a shock every
//! 7 s, deterministic. CSV is `time_s,ax_m_s2,ay_m_s2,az_m_s2` (the layout telematics systems send); raw is
//! f32 little-endian x,y,z (upload with `sample_rate_hz`).

use std::io::{BufWriter, Write};

fn arg(args: &[String], name: &str, default: &str) -> String {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .cloned()
        .unwrap_or_else(|| default.to_owned())
}

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let Some(out) = args.get(1).filter(|a| !a.starts_with("--")) else {
        eprintln!("usage: gen_day OUT [--hours 8] [--rate 1000] [--format csv|raw]");
        std::process::exit(2);
    };
    let hours: f64 = arg(&args, "--hours", "8").parse().unwrap_or(8.0);
    let rate: f64 = arg(&args, "--rate", "1000").parse().unwrap_or(1000.0);
    let raw = arg(&args, "--format", "csv") == "raw";
    let n = (hours * 3600.0 * rate) as u64;
    let mut w = BufWriter::with_capacity(1 << 22, std::fs::File::create(out)?);
    if !raw {
        writeln!(w, "time_s,ax_m_s2,ay_m_s2,az_m_s2")?;
    }
    let tau = std::f64::consts::TAU;
    for k in 0..n {
        let t = k as f64 / rate;
        let phase = t % 7.0;
        let shock = if phase < 0.08 {
            6.0 * (std::f64::consts::PI * phase / 0.08).sin()
        } else {
            0.0
        };
        let x = 0.5 * (tau * 2.0 * t).sin();
        let y = 0.2 * (tau * 7.0 * t).sin();
        let z = 9.80665 + (tau * 4.0 * t).sin() + 0.3 * (tau * 11.0 * t).sin() + shock;
        if raw {
            for v in [x as f32, y as f32, z as f32] {
                w.write_all(&v.to_le_bytes())?;
            }
        } else {
            writeln!(w, "{t:.3},{x:.5},{y:.5},{z:.5}")?;
        }
    }
    w.flush()
}
