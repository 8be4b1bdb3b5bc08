//! Removal of the DC offset (gravity on a DC-coupled sensor, bias on an AC-coupled one).

use super::Conditioned;
use crate::{Axis, G_MS2, Recording, Warning, Xyz};
use serde::{Deserialize, Serialize};

/// What to subtract before the assessments (`--gravity-removal mean|none`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "lowercase")]
pub enum GravityRemoval {
    /// Subtract the whole-record mean of each axis.
    #[default]
    Mean,
    /// Leave the signal as given.
    None,
}

/// Error of [`GravityRemoval::from_str`](std::str::FromStr).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown gravity removal {0:?}: expected \"mean\" or \"none\"")]
pub struct UnknownGravityRemoval(pub String);

impl std::str::FromStr for GravityRemoval {
    type Err = UnknownGravityRemoval;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "mean" => Ok(Self::Mean),
            "none" => Ok(Self::None),
            _ => Err(UnknownGravityRemoval(s.to_string())),
        }
    }
}

impl std::fmt::Display for GravityRemoval {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl GravityRemoval {
    /// The accepted spellings, as `--help`, the README and the API document them.
    pub const NAMES: &'static [&'static str] = &["mean", "none"];

    pub fn as_str(self) -> &'static str {
        match self {
            Self::Mean => "mean",
            Self::None => "none",
        }
    }
}

/// Relative band around 1 g in which an axis mean counts as gravity.
const GRAVITY_BAND: f64 = 0.15;

/// Whole-record mean per axis, x̄ = (1/N) Σ x_i, accumulated in f64.
/// Each axis is summed in order, on its own thread when on rayon's pool ([`crate::fork`]).
fn means(recording: &Recording) -> Xyz<f64> {
    crate::fork::per_axis(|axis| axis_mean(recording.axis(axis)))
}

fn axis_mean(s: &[f32]) -> f64 {
    s.iter().map(|&v| f64::from(v)).sum::<f64>() / s.len() as f64
}

/// Removes the DC offset per axis (or not) and reports a gravity component whatever the mode.
pub fn condition(recording: Recording, removal: GravityRemoval) -> Conditioned {
    let mean = means(&recording);
    let gravity_detected = Axis::ALL
        .into_iter()
        .filter(|&a| ((mean.get(a).abs() - G_MS2) / G_MS2).abs() <= GRAVITY_BAND)
        .max_by(|&a, &b| mean.get(a).abs().total_cmp(&mean.get(b).abs()));
    let mut warnings = Vec::new();
    if let Some(axis) = gravity_detected {
        let what = match removal {
            GravityRemoval::Mean => "removed with the mean",
            GravityRemoval::None => "left in (gravity removal: none)",
        };
        warnings.push(Warning::new(
            "gravity_offset_detected",
            format!(
                "axis {axis} has a mean of {:+.3} m/s^2, within 15 % of 1 g: a DC-coupled sensor; \
                 the offset was {what}",
                mean.get(axis)
            ),
        ));
    }
    match removal {
        GravityRemoval::None => Conditioned {
            recording,
            offsets_removed_ms2: Xyz::default(),
            gravity_detected,
            warnings,
        },
        GravityRemoval::Mean => {
            let offsets = mean;
            // Floor and head channels lose their own means too (a DC-coupled floor sensor reads 1 g).
            let extra_means: Vec<f64> = recording
                .extras()
                .iter()
                .map(|(_, v)| axis_mean(v))
                .collect();
            Conditioned {
                recording: recording.subtract(offsets, &extra_means),
                offsets_removed_ms2: offsets,
                gravity_detected,
                warnings,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SampleRate;

    fn rec(x: Vec<f32>, y: Vec<f32>, z: Vec<f32>) -> Recording {
        Recording::new(SampleRate::new(100.0).unwrap(), x, y, z).unwrap()
    }

    #[test]
    fn removes_means_and_flags_gravity() {
        let n = 1000;
        let sine: Vec<f32> = (0..n)
            .map(|i| (2.0 * std::f64::consts::PI * 5.0 * i as f64 / 100.0).sin() as f32)
            .collect();
        let z: Vec<f32> = sine.iter().map(|v| v + 9.80665).collect();
        let x: Vec<f32> = sine.iter().map(|v| v + 0.5).collect();
        let c = condition(rec(x, sine.clone(), z), GravityRemoval::Mean);
        assert!((c.offsets_removed_ms2.z - 9.80665).abs() < 1e-5);
        assert!((c.offsets_removed_ms2.x - 0.5).abs() < 1e-6);
        assert!(c.offsets_removed_ms2.y.abs() < 1e-6);
        assert_eq!(c.gravity_detected, Some(Axis::Z));
        assert_eq!(c.warnings[0].code, "gravity_offset_detected");
        for (a, b) in c.recording.axis(Axis::Z).iter().zip(&sine) {
            assert!((a - b).abs() < 2e-6);
        }
    }

    #[test]
    fn none_leaves_the_signal_and_still_reports_gravity() {
        let r = rec(vec![0.1; 10], vec![-9.0; 10], vec![0.0; 10]);
        let c = condition(r.clone(), GravityRemoval::None);
        assert_eq!(c.recording, r);
        assert_eq!(c.offsets_removed_ms2, Xyz::default());
        assert_eq!(
            c.gravity_detected,
            Some(Axis::Y),
            "−9.0 is within 15 % of −g"
        );
        assert!(c.warnings[0].message.contains("left in"));
        let c = condition(
            rec(vec![0.0; 10], vec![0.0; 10], vec![8.0; 10]),
            GravityRemoval::Mean,
        );
        assert_eq!(c.gravity_detected, None, "8.0 is 18 % below g");
        assert_eq!("none".parse::<GravityRemoval>(), Ok(GravityRemoval::None));
        assert_eq!(
            serde_json::to_string(&GravityRemoval::Mean).unwrap(),
            "\"mean\""
        );
    }
}
