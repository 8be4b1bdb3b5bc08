//! Seed 000's validation plan: the 4-body model's predicted head/neck acceleration against a measured head
//! z acceleration recorded with the seat (report section `validation.head_z`).
//!
//! [`predicted_head_z_ms2`] runs the model ([`crate::spine::simulate_into`]) on the seat z signal and keeps
//! the head/neck absolute acceleration (dynamic part). [`validate_head`] compares the two series:
//! - r.m.s. of each with its mean removed, and of the difference (both means removed, so a constant offset
//!   between the sensors is not counted as model error);
//! - Pearson's correlation r = Σ(m − m̄)(p − p̄) / √(Σ(m − m̄)² Σ(p − p̄)²);
//! - peaks max |·| of the mean-removed series, and the time of the measured one (`largest_shock_s`, the
//!   centre of the dashboard's overlay window);
//! - the measured seat-to-head transmissibility |H1| ([`crate::spectral::h1_estimate`], 0.5–20 Hz, thinned
//!   as in [`crate::seat_isolation`]) beside the model's |T_3| ([`crate::spine::frequency_response`]) at the
//!   same frequencies, with the estimate's coherence (the points below ~0.8 say little).

use crate::exposure::BodyMass;
use crate::recording::SampleRate;
use crate::seat_isolation::{MIN_SAMPLES, band_points, first_non_finite};
use crate::spectral;
use crate::spine::{ModelParams, SpineError, SpineOptions, frequency_response, simulate_into};
use serde::{Deserialize, Serialize};

/// One frequency of the measured and modelled seat-to-head transmissibility.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct HeadTransmissibilityPoint {
    pub f_hz: f64,
    /// |H1| seat → measured head.
    pub measured: f64,
    /// The model's |T_3| (seat to head/neck).
    pub model: f64,
    /// Coherence γ² of the measured estimate, 0–1.
    pub coherence: f64,
}

/// The report's `validation.head_z` section.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct HeadValidationReport {
    /// r.m.s. of the measured head z acceleration, mean removed, m/s².
    pub rms_measured_ms2: f64,
    /// r.m.s. of the model's head/neck acceleration, mean removed, m/s².
    pub rms_predicted_ms2: f64,
    /// r.m.s. of measured − predicted, mean removed, m/s².
    pub rms_error_ms2: f64,
    /// Pearson correlation of measured and predicted, −1 to 1.
    pub correlation: f64,
    /// max |measured − mean|, m/s².
    pub peak_measured_ms2: f64,
    /// max |predicted − mean|, m/s².
    pub peak_predicted_ms2: f64,
    /// Seat-to-head |H1| measured beside the model's |T_3|, 0.5–20 Hz.
    pub transmissibility: Vec<HeadTransmissibilityPoint>,
    /// Time of the largest |measured| sample from the record's start, s.
    pub largest_shock_s: f64,
}

/// Why the head validation cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HeadValidationError {
    #[error(
        "seat_z has {seat} samples, head_z {measured} and the prediction {predicted}: the channels must be \
         simultaneous"
    )]
    LengthMismatch {
        seat: usize,
        measured: usize,
        predicted: usize,
    },
    #[error("{channel} sample {index} is not a finite number")]
    NonFinite { channel: &'static str, index: usize },
    #[error(
        "the record of {samples} samples is too short for a transmissibility estimate: at least {needed} \
         samples are needed"
    )]
    TooShort { samples: usize, needed: usize },
    #[error("{channel} is constant: no correlation or transmissibility can be formed")]
    Constant { channel: &'static str },
}

/// The model's head/neck z acceleration (m/s², dynamic part) for `seat_z_ms2`, one value per sample.
pub fn predicted_head_z_ms2(
    seat_z_ms2: &[f32],
    fs: SampleRate,
    body_mass: BodyMass,
    options: &SpineOptions,
) -> Result<Vec<f32>, SpineError> {
    let mut head = Vec::with_capacity(seat_z_ms2.len());
    // SeriesRow order: seat_z, pelvis_z, lower_torso_z, upper_torso_z, head_neck_z, seat_force, l5s1_force.
    simulate_into(seat_z_ms2, fs, body_mass, options, |row| head.push(row[4]))?;
    Ok(head)
}

fn mean(s: &[f32]) -> f64 {
    s.iter().map(|&v| f64::from(v)).sum::<f64>() / s.len().max(1) as f64
}

/// Compares a measured head z acceleration with the model's prediction; `params` is the (scaled) set the
/// prediction ran with, for |T_3|.
pub fn validate_head(
    fs: SampleRate,
    seat_z_ms2: &[f32],
    measured_head_z_ms2: &[f32],
    predicted_head_z_ms2: &[f32],
    params: &ModelParams,
) -> Result<HeadValidationReport, HeadValidationError> {
    let n = seat_z_ms2.len();
    if measured_head_z_ms2.len() != n || predicted_head_z_ms2.len() != n {
        return Err(HeadValidationError::LengthMismatch {
            seat: n,
            measured: measured_head_z_ms2.len(),
            predicted: predicted_head_z_ms2.len(),
        });
    }
    let channels = [
        ("seat_z", seat_z_ms2),
        ("head_z", measured_head_z_ms2),
        ("predicted head_z", predicted_head_z_ms2),
    ];
    for (channel, s) in channels {
        if let Some(index) = first_non_finite(s) {
            return Err(HeadValidationError::NonFinite { channel, index });
        }
    }
    let estimate = spectral::h1_estimate(seat_z_ms2, measured_head_z_ms2, fs).ok_or(
        HeadValidationError::TooShort {
            samples: n,
            needed: MIN_SAMPLES,
        },
    )?;
    let (mm, mp) = (mean(measured_head_z_ms2), mean(predicted_head_z_ms2));
    let (mut smm, mut spp, mut smp, mut sdd) = (0.0, 0.0, 0.0, 0.0);
    let (mut peak_m, mut peak_p, mut peak_at) = (0.0f64, 0.0f64, 0usize);
    for (i, (&m, &p)) in measured_head_z_ms2
        .iter()
        .zip(predicted_head_z_ms2)
        .enumerate()
    {
        let (dm, dp) = (f64::from(m) - mm, f64::from(p) - mp);
        smm += dm * dm;
        spp += dp * dp;
        smp += dm * dp;
        sdd += (dm - dp) * (dm - dp);
        if dm.abs() > peak_m {
            (peak_m, peak_at) = (dm.abs(), i);
        }
        peak_p = peak_p.max(dp.abs());
    }
    for (channel, s) in [("head_z", smm), ("predicted head_z", spp)] {
        if s <= 0.0 {
            return Err(HeadValidationError::Constant { channel });
        }
    }
    let nf = n as f64;
    let transmissibility = band_points(&estimate)
        .into_iter()
        .map(|p| HeadTransmissibilityPoint {
            f_hz: p.f_hz,
            measured: p.modulus,
            model: frequency_response(params, p.f_hz)
                .transmissibility_head
                .norm(),
            coherence: p.coherence,
        })
        .collect();
    Ok(HeadValidationReport {
        rms_measured_ms2: (smm / nf).sqrt(),
        rms_predicted_ms2: (spp / nf).sqrt(),
        rms_error_ms2: (sdd / nf).sqrt(),
        correlation: (smp / (smm * spp).sqrt()).clamp(-1.0, 1.0),
        peak_measured_ms2: peak_m,
        peak_predicted_ms2: peak_p,
        transmissibility,
        largest_shock_s: peak_at as f64 / fs.hz(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spine::simulate;
    use crate::test_signals::{Rng, white};

    fn setup() -> (SampleRate, Vec<f32>, Vec<f32>, ModelParams) {
        let fs = SampleRate::new(500.0).unwrap();
        let seat = white(&mut Rng::new(21), 150_000, 1.0);
        let options = SpineOptions::default();
        let head = predicted_head_z_ms2(&seat, fs, BodyMass::default(), &options).unwrap();
        (fs, seat, head, options.params)
    }

    #[test]
    fn the_models_own_head_validates_perfectly_and_matches_its_frf() {
        let (fs, seat, predicted, params) = setup();
        // The "measured" head from the full series of an independent simulate() call: the prediction must be
        // its head/neck column (not another body's).
        let sim = simulate(&seat, fs, BodyMass::default(), &SpineOptions::default()).unwrap();
        let measured = sim.series.head_neck_z_ms2;
        assert_ne!(sim.series.upper_torso_z_ms2, measured);
        let r = validate_head(fs, &seat, &measured, &predicted, &params).unwrap();
        assert!(r.correlation > 0.999, "{}", r.correlation);
        assert!(r.rms_error_ms2 / r.rms_measured_ms2 < 1e-6, "{r:?}");
        assert_eq!(r.peak_measured_ms2, r.peak_predicted_ms2);
        let measured_mean = mean(&measured);
        let peak_index = measured
            .iter()
            .map(|&v| (f64::from(v) - measured_mean).abs())
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap()
            .0;
        assert_eq!(r.largest_shock_s, peak_index as f64 / 500.0);
        // Measured |H1| against the model's |T_3| where the estimate is coherent.
        let mut worst: f64 = 0.0;
        let mut checked = 0;
        for p in &r.transmissibility {
            assert!(p.f_hz >= 0.5 && p.f_hz <= 20.0);
            if p.coherence > 0.95 {
                let rel = (p.measured / p.model - 1.0).abs();
                worst = worst.max(rel);
                checked += 1;
                assert!(rel < 0.03, "{p:?}");
            }
        }
        eprintln!("head |H1| vs |T_3|: worst {worst:.4} over {checked} points");
        assert!(checked > 150, "{checked}");
    }

    #[test]
    fn added_noise_of_known_rms_sets_the_error_and_the_correlation() {
        let (fs, seat, predicted, params) = setup();
        let p_var = {
            let m = mean(&predicted);
            predicted
                .iter()
                .map(|&v| (f64::from(v) - m).powi(2))
                .sum::<f64>()
                / predicted.len() as f64
        };
        for factor in [0.3, 1.0] {
            let sigma = factor * p_var.sqrt();
            let noise = white(&mut Rng::new(99), predicted.len(), sigma);
            let measured: Vec<f32> = predicted.iter().zip(&noise).map(|(a, b)| a + b).collect();
            let r = validate_head(fs, &seat, &measured, &predicted, &params).unwrap();
            let want_corr = (p_var / (p_var + sigma * sigma)).sqrt();
            eprintln!(
                "σ {sigma:.4}: rms_error {:.4}, correlation {:.4} (closed form {want_corr:.4})",
                r.rms_error_ms2, r.correlation
            );
            assert!((r.rms_error_ms2 / sigma - 1.0).abs() < 0.05, "{r:?}");
            assert!((r.correlation - want_corr).abs() < 0.01, "{r:?}");
            assert!((r.rms_predicted_ms2 - p_var.sqrt()).abs() < 1e-9 * p_var.sqrt());
        }
    }

    #[test]
    fn refuses_mismatched_non_finite_short_and_constant_channels() {
        let fs = SampleRate::new(500.0).unwrap();
        let p = ModelParams::default();
        let a = white(&mut Rng::new(4), 1000, 1.0);
        assert!(matches!(
            validate_head(fs, &a, &a[..999], &a, &p),
            Err(HeadValidationError::LengthMismatch { measured: 999, .. })
        ));
        let mut bad = a.clone();
        bad[3] = f32::INFINITY;
        assert_eq!(
            validate_head(fs, &a, &bad, &a, &p),
            Err(HeadValidationError::NonFinite {
                channel: "head_z",
                index: 3
            })
        );
        assert_eq!(
            validate_head(fs, &a[..50], &a[..50], &a[..50], &p),
            Err(HeadValidationError::TooShort {
                samples: 50,
                needed: 128
            })
        );
        assert_eq!(
            validate_head(fs, &a, &a, &vec![0.5; 1000], &p),
            Err(HeadValidationError::Constant {
                channel: "predicted head_z"
            })
        );
    }
}
