//! Clipping: a saturated sensor or logger holds its full-scale value for several samples in a row.

use crate::{Recording, Warning};

/// Consecutive samples at the extreme that count as a clipped run.
const MIN_RUN: usize = 5;
/// An extreme smaller than this (m/s²) is a quiet signal, not a saturated sensor.
const MIN_EXTREME_MS2: f32 = 0.1;

/// Runs of ≥ 5 consecutive samples equal to an axis's maximum or minimum (with that extreme at least
/// 0.1 m/s² in magnitude): one `clipping_suspected` warning per axis naming the extreme, the number of
/// runs and the time of the first. A constant axis gets `constant_axis` instead.
pub fn detect_clipping(recording: &Recording) -> Vec<Warning> {
    let mut warnings = Vec::new();
    let period_s = recording.rate().period_s();
    for (axis, samples) in recording.axes().iter() {
        let (min, max) = samples
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        if min == max {
            if samples.len() >= MIN_RUN {
                warnings.push(Warning::new(
                    "constant_axis",
                    format!(
                        "axis {axis} is constant at {max} m/s² (a disconnected or stuck sensor?)"
                    ),
                ));
            }
            continue;
        }
        let mut parts = Vec::new();
        let mut first_s = f64::INFINITY;
        for (extreme, name) in [(max, "maximum"), (min, "minimum")] {
            if extreme.abs() < MIN_EXTREME_MS2 {
                continue;
            }
            let mut runs = 0usize;
            let mut run = 0usize;
            for (i, &v) in samples.iter().enumerate() {
                if v == extreme {
                    run += 1;
                    if run == MIN_RUN {
                        runs += 1;
                        first_s = first_s.min((i + 1 - MIN_RUN) as f64 * period_s);
                    }
                } else {
                    run = 0;
                }
            }
            if runs > 0 {
                parts.push(format!("{runs} run(s) at the {name} {extreme} m/s²"));
            }
        }
        if !parts.is_empty() {
            warnings.push(Warning::new(
                "clipping_suspected",
                format!(
                    "axis {axis}: {} of ≥ {MIN_RUN} consecutive samples, the first at t = {first_s:.3} s: \
                     the sensor may have saturated",
                    parts.join(" and ")
                ),
            ));
        }
    }
    warnings
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SampleRate;

    fn sine(n: usize, amp: f32) -> Vec<f32> {
        (0..n)
            .map(|i| amp * (2.0 * std::f32::consts::PI * 3.0 * i as f32 / 1000.0).sin())
            .collect()
    }

    #[test]
    fn flags_a_clipped_sine_and_not_a_clean_one() {
        let clean = sine(2000, 5.0);
        let clipped: Vec<f32> = clean.iter().map(|v| v.clamp(-4.0, 4.0)).collect();
        let r = Recording::new(
            SampleRate::new(1000.0).unwrap(),
            clean.clone(),
            clipped,
            clean,
        )
        .unwrap();
        let w = detect_clipping(&r);
        assert_eq!(w.len(), 1, "{w:?}");
        assert_eq!(w[0].code, "clipping_suspected");
        assert!(w[0].message.starts_with("axis y"));
        // 3 Hz over 2 s: 6 positive and 6 negative half-cycles clipped.
        assert!(
            w[0].message.contains("6 run(s) at the maximum 4"),
            "{}",
            w[0].message
        );
        assert!(
            w[0].message.contains("6 run(s) at the minimum -4"),
            "{}",
            w[0].message
        );
        // First clipped sample: 5 sin(2π·3t) = 4 at t = asin(0.8)/(6π) = 0.0492 s.
        assert!(w[0].message.contains("t = 0.050 s"), "{}", w[0].message);
    }

    #[test]
    fn quiet_or_constant_axes() {
        let tiny: Vec<f32> = sine(1000, 0.05)
            .iter()
            .map(|v| v.clamp(-0.04, 0.04))
            .collect();
        let r = Recording::new(
            SampleRate::new(1000.0).unwrap(),
            tiny.clone(),
            tiny,
            vec![9.8; 1000],
        )
        .unwrap();
        let w = detect_clipping(&r);
        assert_eq!(w.len(), 1, "{w:?}");
        assert_eq!(w[0].code, "constant_axis");
    }
}
