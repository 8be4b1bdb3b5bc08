//! Clipping: a saturated sensor or logger holds its full-scale value for several samples in a row.

use crate::{Axis, Recording, Warning};

/// Consecutive samples at the extreme that count as a clipped run.
const MIN_RUN: usize = 5;
/// An extreme smaller than this (m/s²) is a quiet signal, not a saturated sensor.
const MIN_EXTREME_MS2: f32 = 0.1;

/// Runs of ≥ 5 consecutive samples equal to an axis's maximum or minimum (with that extreme at least
/// 0.1 m/s² in magnitude): one `clipping_suspected` warning per axis naming the extreme, the number of
/// runs and the time of the first. A constant axis gets `constant_axis` instead.
pub fn detect_clipping(recording: &Recording) -> Vec<Warning> {
    let period_s = recording.rate().period_s();
    let found = crate::fork::per_axis(|axis| axis_clipping(axis, recording.axis(axis), period_s));
    [found.x, found.y, found.z].into_iter().flatten().collect()
}

/// One axis: its extremes in one pass, then the runs at both in a second.
fn axis_clipping(axis: Axis, samples: &[f32], period_s: f64) -> Option<Warning> {
    let (min, max) = samples
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if min == max {
        return (samples.len() >= MIN_RUN).then(|| {
            Warning::new(
                "constant_axis",
                format!("axis {axis} is constant at {max} m/s^2 (a disconnected or stuck sensor?)"),
            )
        });
    }
    // [maximum, minimum]; an extreme below MIN_EXTREME_MS2 is never matched (NaN equals nothing).
    let targets = [max, min].map(|e| {
        if e.abs() < MIN_EXTREME_MS2 {
            f32::NAN
        } else {
            e
        }
    });
    let (mut runs, mut run) = ([0usize; 2], [0usize; 2]);
    let mut first_s = f64::INFINITY;
    for (i, &v) in samples.iter().enumerate() {
        for k in 0..2 {
            if v == targets[k] {
                run[k] += 1;
                if run[k] == MIN_RUN {
                    runs[k] += 1;
                    first_s = first_s.min((i + 1 - MIN_RUN) as f64 * period_s);
                }
            } else {
                run[k] = 0;
            }
        }
    }
    let parts: Vec<String> = [(max, "maximum"), (min, "minimum")]
        .into_iter()
        .zip(runs)
        .filter(|&(_, n)| n > 0)
        .map(|((extreme, name), n)| format!("{n} run(s) at the {name} {extreme} m/s^2"))
        .collect();
    (!parts.is_empty()).then(|| {
        Warning::new(
            "clipping_suspected",
            format!(
                "axis {axis}: {} of ≥ {MIN_RUN} consecutive samples, the first at t = {first_s:.3} s: \
                 the sensor may have saturated",
                parts.join(" and ")
            ),
        )
    })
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
