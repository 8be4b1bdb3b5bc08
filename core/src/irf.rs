//! Injury Risk Factor of Ayari, Thomas, Doré & Serrus (seed 001): IRF(%) = 100 (σ_stat + σ_dyn) / σ_u
//! (Eq. 1), the total compressive stress in the L5 cancellous bone over its ultimate stress.
//!
//! Two routes. `seat` (the paper's own): A = the peak seat z acceleration, σ_tot = 0.16 A + 0.27 MPa (Eq. 2,
//! FE maximum stress at resonance). `model` (joins the two seeds): σ(t) = F_L5/S1(t) cos θ / S from the
//! 4-body model. Both against σ_u(age) = 3 MPa (ρ(age)/0.23)², ρ = 0.30/0.23/0.18 g/cm³ at 25/45/65 years;
//! this exponent is the one that reproduces Eq. 8 and the text's "12 % to 30 %" at 2 m/s².

use crate::exposure::Subject;
use crate::recording::SampleRate;
use serde::{Deserialize, Serialize};

/// Eq. 2: σ_tot = 0.16 A + 0.27 MPa (maximum stress, FE model at resonance).
pub const EQ2_SLOPE_MPA_PER_MS2: f64 = 0.16;
pub const EQ2_INTERCEPT_MPA: f64 = 0.27;
/// Largest seat amplitude of the FE runs behind Eq. 2 (Fig. 7: 0.63–4 m/s²).
pub const EQ2_FITTED_MAX_MS2: f64 = 4.0;
/// Eq. 3: σ_tot = 0.13 A + 0.22 MPa (mean stress).
pub const EQ3_SLOPE_MPA_PER_MS2: f64 = 0.13;
pub const EQ3_INTERCEPT_MPA: f64 = 0.22;
/// σ_u of healthy cancellous bone at ρ = 0.23 g/cm³ (the 45-year density), MPa.
pub const SIGMA_U_REF_MPA: f64 = 3.0;
pub const DENSITY_REF_G_CM3: f64 = 0.23;
/// The paper's ages and apparent densities (Fig. 10).
pub const DENSITY_AGES_YEARS: [f64; 3] = [25.0, 45.0, 65.0];
pub const DENSITIES_G_CM3: [f64; 3] = [0.30, 0.23, 0.18];
/// Lowest apparent density the paper's sources report; the extrapolation never goes below it.
pub const MIN_DENSITY_G_CM3: f64 = 0.05;
/// Intervals of the report's IRF curve.
const CURVE_STEPS: usize = 40;
/// The paper's endurance limit, IRF %.
pub const ENDURANCE_LIMIT_PERCENT: f64 = 30.0;

/// A parameter outside its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("irf {field}: {message}")]
pub struct IrfError {
    pub field: &'static str,
    pub message: String,
}

/// Anatomy and posture for the model route (the paper's average body type by default).
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(try_from = "IrfParamsInput", into = "IrfParamsInput")]
pub struct IrfParams {
    disc_area_mm2: f64,
    posture_deg: f64,
}

/// Unvalidated [`IrfParams`].
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default, deny_unknown_fields)]
pub struct IrfParamsInput {
    /// S: average disc cross-section, mm² (the paper: 1500 mm² at L3–L4).
    pub disc_area_mm2: f64,
    /// θ: lumbar posture angle, degrees (the paper: 15°, intermediate posture).
    pub posture_deg: f64,
}

impl Default for IrfParamsInput {
    fn default() -> Self {
        IrfParams::default().into()
    }
}

impl TryFrom<IrfParamsInput> for IrfParams {
    type Error = IrfError;
    fn try_from(i: IrfParamsInput) -> Result<Self, IrfError> {
        IrfParams::new(i.disc_area_mm2, i.posture_deg)
    }
}

impl From<IrfParams> for IrfParamsInput {
    fn from(p: IrfParams) -> Self {
        Self {
            disc_area_mm2: p.disc_area_mm2,
            posture_deg: p.posture_deg,
        }
    }
}

impl Default for IrfParams {
    fn default() -> Self {
        Self {
            disc_area_mm2: 1500.0,
            posture_deg: 15.0,
        }
    }
}

impl IrfParams {
    /// S in (100, 10 000) mm², θ in [0, 60]°.
    pub fn new(disc_area_mm2: f64, posture_deg: f64) -> Result<Self, IrfError> {
        if !(disc_area_mm2.is_finite() && (100.0..=10_000.0).contains(&disc_area_mm2)) {
            return Err(IrfError {
                field: "disc_area_mm2",
                message: format!("must be between 100 and 10000 mm², got {disc_area_mm2}"),
            });
        }
        if !(posture_deg.is_finite() && (0.0..=60.0).contains(&posture_deg)) {
            return Err(IrfError {
                field: "posture_deg",
                message: format!("must be between 0 and 60 degrees, got {posture_deg}"),
            });
        }
        Ok(Self {
            disc_area_mm2,
            posture_deg,
        })
    }

    pub fn disc_area_mm2(&self) -> f64 {
        self.disc_area_mm2
    }

    pub fn posture_deg(&self) -> f64 {
        self.posture_deg
    }

    /// σ = F cos θ / S: MPa per N of axial force.
    pub fn stress_per_force_mpa_n(&self) -> f64 {
        self.posture_deg.to_radians().cos() / self.disc_area_mm2
    }
}

/// Apparent density of vertebral cancellous bone ρ(age), g/cm³: linear through (25, 0.30), (45, 0.23),
/// (65, 0.18), extended linearly with the end segments' slopes beyond them, never below 0.05.
pub fn density_g_cm3(age_years: f64) -> f64 {
    let [a0, a1, a2] = DENSITY_AGES_YEARS;
    let [r0, r1, r2] = DENSITIES_G_CM3;
    let rho = if age_years <= a1 {
        r0 + (r1 - r0) * (age_years - a0) / (a1 - a0)
    } else {
        r1 + (r2 - r1) * (age_years - a1) / (a2 - a1)
    };
    rho.max(MIN_DENSITY_G_CM3)
}

/// σ_u(age) = 3 MPa · (ρ(age) / 0.23)²: ultimate stress of cancellous bone ∝ ρ², anchored at the paper's
/// healthy-bone 3 MPa for the 45-year density.
pub fn sigma_u_mpa(age_years: f64) -> f64 {
    let r = density_g_cm3(age_years) / DENSITY_REF_G_CM3;
    SIGMA_U_REF_MPA * r * r
}

/// Eq. 1: IRF(%) = 100 (σ_stat + σ_dyn) / σ_u (any consistent unit: MPa or N).
pub fn irf_percent(sigma_stat: f64, sigma_dyn: f64, sigma_u: f64) -> f64 {
    100.0 * (sigma_stat + sigma_dyn) / sigma_u
}

/// Eq. 2: σ_tot = 0.16 A + 0.27 MPa for a seat acceleration amplitude A (m/s²) at the spine's resonance.
pub fn seat_total_stress_mpa(acceleration_ms2: f64) -> f64 {
    EQ2_SLOPE_MPA_PER_MS2 * acceleration_ms2 + EQ2_INTERCEPT_MPA
}

/// Eq. 5 (SDOF at resonance): σ_dyn = T(ξ) A M cos θ / S with T(ξ) = √(1 + (2ξ)²) / (2ξ), the absolute
/// transmissibility at r = 1 (the printed √(1 + 2ξ²) is taken as a misprint; both round to Eq. 6).
pub fn sdof_dynamic_stress_mpa(
    acceleration_ms2: f64,
    mass_kg: f64,
    damping_ratio: f64,
    params: &IrfParams,
) -> f64 {
    let two_xi = 2.0 * damping_ratio;
    let t = (1.0 + two_xi * two_xi).sqrt() / two_xi;
    t * acceleration_ms2 * mass_kg * params.stress_per_force_mpa_n()
}

/// IRF of the seat route: 100 (0.16 A + 0.27) / σ_u(age), A the peak seat acceleration magnitude.
/// At 45 years (σ_u = 3 MPa) this is Eq. 7, IRF = 5.3 A + 9.
pub fn irf_seat_percent(peak_acceleration_ms2: f64, age_years: f64) -> f64 {
    100.0 * seat_total_stress_mpa(peak_acceleration_ms2.abs()) / sigma_u_mpa(age_years)
}

/// A_30(age): the seat acceleration giving IRF 30 % by Eq. 2, (0.30 σ_u − 0.27) / 0.16 m/s²
/// (a straight-line fit through the paper's three ages reproduces Eq. 8, −0.15 age + 11.48, to −0.153, 11.42);
/// 0 when the static stress alone reaches 30 %.
pub fn a30_ms2(age_years: f64) -> f64 {
    let sigma = ENDURANCE_LIMIT_PERCENT / 100.0 * sigma_u_mpa(age_years);
    ((sigma - EQ2_INTERCEPT_MPA) / EQ2_SLOPE_MPA_PER_MS2).max(0.0)
}

/// (A, IRF %) pairs of the seat route for one age (the paper's Fig. 10).
pub fn irf_curve(age_years: f64, accelerations_ms2: &[f64]) -> Vec<(f64, f64)> {
    accelerations_ms2
        .iter()
        .map(|&a| (a, irf_seat_percent(a, age_years)))
        .collect()
}

/// One point of the IRF-vs-acceleration curve.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CurvePoint {
    pub acceleration_ms2: f64,
    pub percent: f64,
}

/// The seat route (the paper's).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SeatRoute {
    pub peak_acceleration_ms2: f64,
    /// Eq. 2 at the peak, MPa.
    pub total_stress_mpa: f64,
    pub percent: f64,
    pub a30_ms2: f64,
    /// 41 points from 0 to max(10 m/s², peak) (0.25 m/s² steps up to 10 m/s²).
    pub curve: Vec<CurvePoint>,
}

/// The model route: the 4-body model's total L5/S1 force as stress.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ModelRouteReport {
    pub max_stress_mpa: f64,
    pub max_percent: f64,
    /// Excursions above IRF 30 %: each run of consecutive samples above the limit counts once, so ripple
    /// on one shock is one peak.
    pub peaks_above_30: u64,
    pub time_above_30_s: f64,
    /// σ of the static force alone (the silent-record value), MPa.
    pub static_stress_mpa: f64,
}

/// The report's `irf` section.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct IrfReport {
    pub sigma_u_mpa: f64,
    pub density_g_cm3: f64,
    pub age_years: f64,
    pub disc_area_mm2: f64,
    pub posture_deg: f64,
    pub seat: SeatRoute,
    /// None when no L5/S1 force series was given.
    pub model: Option<ModelRouteReport>,
    pub assumptions: Vec<String>,
}

/// Running IRF statistics of a force series, one sample at a time (usable with
/// [`crate::spine::simulate_summary`]).
#[derive(Clone, Debug)]
pub struct ModelRoute {
    mpa_per_n: f64,
    sigma_u_mpa: f64,
    limit_mpa: f64,
    dt_s: f64,
    max_mpa: f64,
    samples: u64,
    peaks: u64,
    above: u64,
    was_above: bool,
}

impl ModelRoute {
    pub fn new(age_years: f64, fs: SampleRate, params: &IrfParams) -> Self {
        let sigma_u = sigma_u_mpa(age_years);
        Self {
            mpa_per_n: params.stress_per_force_mpa_n(),
            sigma_u_mpa: sigma_u,
            limit_mpa: ENDURANCE_LIMIT_PERCENT / 100.0 * sigma_u,
            dt_s: fs.period_s(),
            max_mpa: f64::NEG_INFINITY,
            samples: 0,
            peaks: 0,
            above: 0,
            was_above: false,
        }
    }

    /// One total (static + dynamic) L5/S1 compression force sample, N.
    #[inline]
    pub fn push(&mut self, force_n: f64) {
        let sigma = force_n * self.mpa_per_n;
        self.samples += 1;
        if sigma > self.max_mpa {
            self.max_mpa = sigma;
        }
        let is_above = sigma > self.limit_mpa;
        if is_above {
            self.above += 1;
            if !self.was_above {
                self.peaks += 1;
            }
        }
        self.was_above = is_above;
    }

    /// None if no sample was pushed. `static_force_n` is g·Σ_{i≥1} m_i of the model used.
    pub fn finish(&self, static_force_n: f64) -> Option<ModelRouteReport> {
        (self.samples > 0).then(|| ModelRouteReport {
            max_stress_mpa: self.max_mpa,
            max_percent: 100.0 * self.max_mpa / self.sigma_u_mpa,
            peaks_above_30: self.peaks,
            time_above_30_s: self.above as f64 * self.dt_s,
            static_stress_mpa: static_force_n * self.mpa_per_n,
        })
    }
}

/// Both routes for one subject. `l5s1_force_n` is the model's total force series (may be empty: no model
/// route); its static part is taken as the series' first sample (the model starts in static equilibrium).
pub fn evaluate(
    peak_seat_z_ms2: f64,
    l5s1_force_n: &[f32],
    fs: SampleRate,
    subject: &Subject,
    params: &IrfParams,
) -> IrfReport {
    let mut route = ModelRoute::new(subject.age_years(), fs, params);
    for &f in l5s1_force_n {
        route.push(f64::from(f));
    }
    let static_n = l5s1_force_n.first().map_or(0.0, |&f| f64::from(f));
    report(peak_seat_z_ms2, route.finish(static_n), subject, params)
}

/// Assembles the report from a seat peak and an already accumulated model route.
pub fn report(
    peak_seat_z_ms2: f64,
    model: Option<ModelRouteReport>,
    subject: &Subject,
    params: &IrfParams,
) -> IrfReport {
    let age = subject.age_years();
    let a = peak_seat_z_ms2.abs();
    let top = if a.is_finite() { a.max(10.0) } else { 10.0 };
    let grid: Vec<f64> = (0..=CURVE_STEPS)
        .map(|i| top * i as f64 / CURVE_STEPS as f64)
        .collect();
    let curve = irf_curve(age, &grid)
        .into_iter()
        .map(|(acceleration_ms2, percent)| CurvePoint {
            acceleration_ms2,
            percent,
        })
        .collect();
    let mut assumptions = vec![
        "IRF = 100 (σ_stat + σ_dyn) / σ_u (Ayari et al. Eq. 1), L5 cancellous bone, excitation at the \
         spine's resonance (the paper's critical case for shocks and random vibration)"
            .to_owned(),
        format!(
            "σ_u(age) = 3 MPa (ρ/0.23)² with ρ = 0.30/0.23/0.18 g/cm³ at 25/45/65 years, interpolated \
             linearly between and extrapolated linearly beyond those ages (floor 0.05 g/cm³); \
             age {age} years gives ρ = {:.4} g/cm³",
            density_g_cm3(age)
        ),
        "seat route: A = peak |seat z acceleration| after gravity removal, σ_tot = 0.16 A + 0.27 MPa \
         (Eq. 2, maximum stress); A_30 from the same relation"
            .to_owned(),
    ];
    if a > EQ2_FITTED_MAX_MS2 {
        assumptions.push(format!(
            "the peak {a:.3} m/s^2 is beyond the 0.63–4 m/s^2 over which Eq. 2 was fitted: the seat route \
             extrapolates it linearly"
        ));
    }
    if model.is_some() {
        assumptions.push(format!(
            "model route: σ(t) = F_L5/S1(t) cos θ / S with the 4-body model's total (static + dynamic) \
             force, S = {} mm², θ = {}°; peaks above 30 % counted once per excursion",
            params.disc_area_mm2, params.posture_deg
        ));
    }
    IrfReport {
        sigma_u_mpa: sigma_u_mpa(age),
        density_g_cm3: density_g_cm3(age),
        age_years: age,
        disc_area_mm2: params.disc_area_mm2,
        posture_deg: params.posture_deg,
        seat: SeatRoute {
            peak_acceleration_ms2: a,
            total_stress_mpa: seat_total_stress_mpa(a),
            percent: irf_seat_percent(a, age),
            a30_ms2: a30_ms2(age),
            curve,
        },
        model,
        assumptions,
    }
}
