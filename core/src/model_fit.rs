//! Fitting the 4-body model to a person: a stiffness scale s_k and a damping scale s_c (every k_i × s_k,
//! every c_i × s_c, masses fixed) chosen so the model's seat-to-head |T_3| matches the measured |H1|.
//!
//! Objective: the coherence-weighted r.m.s. modulus error
//!   residual(s_k, s_c) = √( Σ γ²_i (|H1_i| − |T_3(f_i; s_k, s_c)|)² / Σ γ²_i )
//! over the bins of [`crate::spectral::h1_estimate`] (seat → head) within 0.5–20 Hz whose coherence is at
//! least [`MIN_COHERENCE`] (all such bins, not the thinned report curve).
//!
//! Method: θ = (ln s_k, ln s_c) bounded to ln [`SCALE_RANGE`]; a coarse 13 × 13 grid in θ (factor 2^⅓
//! between nodes) picks the basin, so a poor start cannot trap the refinement in a side minimum; then
//! Levenberg–Marquardt on θ with a central-difference Jacobian (δ = 10⁻⁵), steps projected onto the bounds,
//! until the step is below 10⁻¹⁰ or the cost stops falling. `converged` is false when the iteration limit
//! is reached or a scale ends on a bound (the data ask for a value outside the range).
//!
//! What the fit can and cannot tell. Two factors from one transmissibility modulus: the stiffness scale
//! moves the resonance (every undamped frequency ∝ √s_k), the damping scale sets its height and width (the
//! damping ratios ∝ s_c/√s_k), so both are identifiable from a modulus with a clear resonance and good
//! coherence around it. It cannot tell the individual springs or dampers apart (all are scaled together),
//! nor the masses: scaling masses and stiffnesses alike leaves T_3 unchanged, only k/m (and c/m) is seen,
//! so the fitted set keeps the masses it was given and its forces are only as good as those masses. And it
//! says nothing outside the band where the coherence is good.

use crate::recording::SampleRate;
use crate::seat_isolation::{MIN_SAMPLES, first_non_finite};
use crate::spectral;
use crate::spine::{ModelParams, ModelParamsInput, SpineError, frequency_response};
use serde::{Deserialize, Serialize};

/// Bounds of both scale factors.
pub const SCALE_RANGE: (f64, f64) = (0.25, 4.0);
/// Least coherence γ² of a bin the fit uses.
pub const MIN_COHERENCE: f64 = 0.5;
/// Fewest usable bins for a fit.
pub const MIN_POINTS: usize = 10;
const GRID_NODES: usize = 13;
const MAX_ITERATIONS: usize = 100;
const JACOBIAN_STEP: f64 = 1e-5;

/// The report of a fit (the fitted set itself is returned beside it).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ModelFitReport {
    /// s_k: every k_i of the given set multiplied by this.
    pub stiffness_scale: f64,
    /// s_c: every c_i of the given set multiplied by this.
    pub damping_scale: f64,
    /// Weighted r.m.s. of |T_measured| − |T_model| with the given set.
    pub residual_before: f64,
    /// The same with the fitted set.
    pub residual_after: f64,
    /// Bins used (0.5–20 Hz, γ² ≥ 0.5).
    pub points: usize,
    pub converged: bool,
}

/// Why a fit cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelFitError {
    #[error("seat_z has {seat} samples but head_z has {head}: the channels must be simultaneous")]
    LengthMismatch { seat: usize, head: usize },
    #[error("{channel} sample {index} is not a finite number")]
    NonFinite { channel: &'static str, index: usize },
    #[error(
        "the record of {samples} samples is too short for a transmissibility estimate: at least {needed} \
         samples are needed"
    )]
    TooShort { samples: usize, needed: usize },
    #[error(
        "only {points} bins in 0.5–20 Hz have a seat-to-head coherence of at least {MIN_COHERENCE}: at least \
         {MIN_POINTS} are needed to fit the model"
    )]
    TooFewCoherentPoints { points: usize },
    #[error(transparent)]
    Params(#[from] SpineError),
}

/// `params` with every k_i × `stiffness_scale` and every c_i × `damping_scale` (masses, name and nominal
/// body mass kept), validated again.
pub fn scaled_elements(
    params: &ModelParams,
    stiffness_scale: f64,
    damping_scale: f64,
) -> Result<ModelParams, SpineError> {
    let mut input = ModelParamsInput::from(params.clone());
    for b in &mut input.bodies {
        b.k_below_n_m *= stiffness_scale;
        b.c_below_ns_m *= damping_scale;
    }
    ModelParams::try_from(input)
}

/// Measured moduli, their weights γ² and frequencies.
struct Target {
    f_hz: Vec<f64>,
    modulus: Vec<f64>,
    weight: Vec<f64>,
    weight_sum: f64,
}

impl Target {
    /// Weighted residual vector √(w_i/W)(|H1_i| − |T_3,i|) at θ = (ln s_k, ln s_c).
    fn residuals(&self, params: &ModelParams, theta: [f64; 2]) -> Result<Vec<f64>, SpineError> {
        let p = scaled_elements(params, theta[0].exp(), theta[1].exp())?;
        Ok(self
            .f_hz
            .iter()
            .zip(self.modulus.iter().zip(&self.weight))
            .map(|(&f, (&m, &w))| {
                let model = frequency_response(&p, f).transmissibility_head.norm();
                (w / self.weight_sum).sqrt() * (m - model)
            })
            .collect())
    }

    fn cost(&self, params: &ModelParams, theta: [f64; 2]) -> Result<f64, SpineError> {
        Ok(self
            .residuals(params, theta)?
            .iter()
            .map(|r| r * r)
            .sum::<f64>())
    }
}

fn clamp_theta(theta: [f64; 2]) -> [f64; 2] {
    let (lo, hi) = (SCALE_RANGE.0.ln(), SCALE_RANGE.1.ln());
    theta.map(|t| t.clamp(lo, hi))
}

/// Levenberg–Marquardt from `start`; returns θ and whether it met the step/cost tolerance.
fn levenberg_marquardt(
    target: &Target,
    params: &ModelParams,
    start: [f64; 2],
) -> Result<([f64; 2], bool), SpineError> {
    let mut theta = start;
    let mut r = target.residuals(params, theta)?;
    let mut cost: f64 = r.iter().map(|v| v * v).sum();
    let mut lambda = 1e-3;
    for _ in 0..MAX_ITERATIONS {
        // central-difference Jacobian of r in θ
        let mut jac = [vec![0.0; r.len()], vec![0.0; r.len()]];
        for (j, col) in jac.iter_mut().enumerate() {
            let (mut up, mut down) = (theta, theta);
            up[j] += JACOBIAN_STEP;
            down[j] -= JACOBIAN_STEP;
            let (ru, rd) = (
                target.residuals(params, up)?,
                target.residuals(params, down)?,
            );
            for ((c, u), d) in col.iter_mut().zip(&ru).zip(&rd) {
                *c = (u - d) / (2.0 * JACOBIAN_STEP);
            }
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let h = [
            [dot(&jac[0], &jac[0]), dot(&jac[0], &jac[1])],
            [dot(&jac[1], &jac[0]), dot(&jac[1], &jac[1])],
        ];
        let g = [dot(&jac[0], &r), dot(&jac[1], &r)];
        loop {
            let a = [
                [h[0][0] * (1.0 + lambda), h[0][1]],
                [h[1][0], h[1][1] * (1.0 + lambda)],
            ];
            let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
            if !(det.is_finite() && det > 0.0) {
                lambda *= 10.0;
                if lambda > 1e12 {
                    return Ok((theta, true));
                }
                continue;
            }
            let step = [
                -(a[1][1] * g[0] - a[0][1] * g[1]) / det,
                -(a[0][0] * g[1] - a[1][0] * g[0]) / det,
            ];
            let next = clamp_theta([theta[0] + step[0], theta[1] + step[1]]);
            let moved = ((next[0] - theta[0]).powi(2) + (next[1] - theta[1]).powi(2)).sqrt();
            if moved < 1e-10 {
                return Ok((theta, true));
            }
            let r_next = target.residuals(params, next)?;
            let c_next: f64 = r_next.iter().map(|v| v * v).sum();
            if c_next < cost {
                let small = cost - c_next <= 1e-15 * cost;
                (theta, r, cost) = (next, r_next, c_next);
                lambda = (lambda / 10.0).max(1e-12);
                if small {
                    return Ok((theta, true));
                }
                break;
            }
            lambda *= 10.0;
            if lambda > 1e12 {
                // no descent left at the precision of the Jacobian: a minimum
                return Ok((theta, true));
            }
        }
    }
    Ok((theta, false))
}

/// Fits s_k and s_c to the measured seat-to-head transmissibility (see the module documentation); returns
/// the report and `params` with the fitted scales applied (named "<name>-fitted").
pub fn fit_to_head(
    fs: SampleRate,
    seat_z_ms2: &[f32],
    head_z_ms2: &[f32],
    params: &ModelParams,
) -> Result<(ModelFitReport, ModelParams), ModelFitError> {
    if seat_z_ms2.len() != head_z_ms2.len() {
        return Err(ModelFitError::LengthMismatch {
            seat: seat_z_ms2.len(),
            head: head_z_ms2.len(),
        });
    }
    for (channel, s) in [("seat_z", seat_z_ms2), ("head_z", head_z_ms2)] {
        if let Some(index) = first_non_finite(s) {
            return Err(ModelFitError::NonFinite { channel, index });
        }
    }
    let e = spectral::h1_estimate(seat_z_ms2, head_z_ms2, fs).ok_or(ModelFitError::TooShort {
        samples: seat_z_ms2.len(),
        needed: MIN_SAMPLES,
    })?;
    let (lo, hi) = spectral::BAND_HZ;
    let bins: Vec<usize> = spectral::band_indices(&e.f_hz, lo, hi, usize::MAX)
        .into_iter()
        .filter(|&k| e.coherence[k] >= MIN_COHERENCE)
        .collect();
    if bins.len() < MIN_POINTS {
        return Err(ModelFitError::TooFewCoherentPoints { points: bins.len() });
    }
    let target = Target {
        f_hz: bins.iter().map(|&k| e.f_hz[k]).collect(),
        modulus: bins.iter().map(|&k| e.h1[k].norm()).collect(),
        weight: bins.iter().map(|&k| e.coherence[k]).collect(),
        weight_sum: bins.iter().map(|&k| e.coherence[k]).sum(),
    };
    let residual_before = target.cost(params, [0.0, 0.0])?.sqrt();
    let (lo_t, hi_t) = (SCALE_RANGE.0.ln(), SCALE_RANGE.1.ln());
    let node = |i: usize| lo_t + (hi_t - lo_t) * i as f64 / (GRID_NODES - 1) as f64;
    let mut best = ([0.0, 0.0], residual_before * residual_before);
    for i in 0..GRID_NODES {
        for j in 0..GRID_NODES {
            let theta = [node(i), node(j)];
            let c = target.cost(params, theta)?;
            if c < best.1 {
                best = (theta, c);
            }
        }
    }
    let (theta, met) = levenberg_marquardt(&target, params, best.0)?;
    let at_bound = theta
        .iter()
        .any(|&t| (t - lo_t).abs() < 1e-9 || (t - hi_t).abs() < 1e-9);
    let (s_k, s_c) = (theta[0].exp(), theta[1].exp());
    let fitted = scaled_elements(params, s_k, s_c)?.with_name(format!("{}-fitted", params.name()));
    let report = ModelFitReport {
        stiffness_scale: s_k,
        damping_scale: s_c,
        residual_before,
        residual_after: target.cost(params, theta)?.sqrt(),
        points: bins.len(),
        converged: met && !at_bound,
    };
    Ok((report, fitted))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exposure::BodyMass;
    use crate::head_validation::predicted_head_z_ms2;
    use crate::spine::SpineOptions;
    use crate::test_signals::{Rng, white};

    fn head_for(params: ModelParams, seat: &[f32], fs: SampleRate) -> Vec<f32> {
        let options = SpineOptions {
            params,
            ..SpineOptions::default()
        };
        predicted_head_z_ms2(seat, fs, BodyMass::default(), &options).unwrap()
    }

    #[test]
    fn recovers_known_stiffness_and_damping_scales() {
        let fs = SampleRate::new(500.0).unwrap();
        let seat = white(&mut Rng::new(8), 150_000, 1.0);
        let base = ModelParams::default();
        let truth = scaled_elements(&base, 1.3, 0.8).unwrap();
        let head = head_for(truth, &seat, fs);
        let (r, fitted) = fit_to_head(fs, &seat, &head, &base).unwrap();
        eprintln!("fit 1.3/0.8: {r:?}");
        assert!((r.stiffness_scale / 1.3 - 1.0).abs() < 0.01, "{r:?}");
        assert!((r.damping_scale / 0.8 - 1.0).abs() < 0.03, "{r:?}");
        assert!(r.residual_after < r.residual_before, "{r:?}");
        assert!(r.residual_after < 0.1 * r.residual_before, "{r:?}");
        assert!(r.converged && r.points > 150, "{r:?}");
        assert_eq!(fitted.name(), "boileau-rakheja-1998-fitted");
        assert_eq!(fitted.masses_kg(), base.masses_kg());
        let k_ratio = fitted.k_n_m()[2] / base.k_n_m()[2];
        assert!((k_ratio - r.stiffness_scale).abs() < 1e-12);
    }

    #[test]
    fn noise_on_the_measured_head_does_not_bias_the_fit() {
        // H1 is unbiased by output noise; the noise only lowers the coherence (the weights).
        let fs = SampleRate::new(500.0).unwrap();
        let seat = white(&mut Rng::new(8), 150_000, 1.0);
        let base = ModelParams::default();
        let clean = head_for(scaled_elements(&base, 0.7, 1.5).unwrap(), &seat, fs);
        let rms =
            (clean.iter().map(|&v| f64::from(v).powi(2)).sum::<f64>() / clean.len() as f64).sqrt();
        let noise = white(&mut Rng::new(77), clean.len(), 0.5 * rms);
        let head: Vec<f32> = clean.iter().zip(&noise).map(|(a, b)| a + b).collect();
        let (r, _) = fit_to_head(fs, &seat, &head, &base).unwrap();
        eprintln!("fit 0.7/1.5 with noise: {r:?}");
        assert!((r.stiffness_scale / 0.7 - 1.0).abs() < 0.01, "{r:?}");
        assert!((r.damping_scale / 1.5 - 1.0).abs() < 0.03, "{r:?}");
        assert!(r.converged && r.residual_after < r.residual_before, "{r:?}");
    }

    #[test]
    fn the_default_models_own_head_fits_to_unit_scales() {
        let fs = SampleRate::new(500.0).unwrap();
        let seat = white(&mut Rng::new(9), 150_000, 1.0);
        let base = ModelParams::default();
        let head = head_for(base.clone(), &seat, fs);
        let (r, _) = fit_to_head(fs, &seat, &head, &base).unwrap();
        eprintln!("fit default: {r:?}");
        assert!((r.stiffness_scale - 1.0).abs() < 0.01, "{r:?}");
        assert!((r.damping_scale - 1.0).abs() < 0.02, "{r:?}");
        assert!(r.residual_after <= r.residual_before, "{r:?}");
    }

    #[test]
    fn refuses_incoherent_short_and_mismatched_records() {
        let fs = SampleRate::new(500.0).unwrap();
        let base = ModelParams::default();
        let seat = white(&mut Rng::new(1), 20_000, 1.0);
        let unrelated = white(&mut Rng::new(2), 20_000, 1.0);
        assert!(matches!(
            fit_to_head(fs, &seat, &unrelated, &base),
            Err(ModelFitError::TooFewCoherentPoints { .. })
        ));
        assert_eq!(
            fit_to_head(fs, &seat[..100], &seat[..100], &base),
            Err(ModelFitError::TooShort {
                samples: 100,
                needed: 128
            })
        );
        assert_eq!(
            fit_to_head(fs, &seat, &seat[..10], &base),
            Err(ModelFitError::LengthMismatch {
                seat: 20_000,
                head: 10
            })
        );
    }
}
