//! Parameter sets of the 4-body model, kept as data; the default is Boileau & Rakheja (1998).
//!
//! Bodies are numbered bottom-up (0 = pelvis, the body on the seat); the paper numbers them top-down.

use super::SpineError;
use crate::exposure::BodyMass;
use serde::{Deserialize, Serialize};

/// One lumped body and the spring/damper element below it (the seat for body 0, the body beneath otherwise).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Body {
    pub name: String,
    /// m_i, kg.
    pub mass_kg: f64,
    /// k_i of the element between body i−1 (or the seat) and body i, N/m.
    pub k_below_n_m: f64,
    /// c_i of the same element, N·s/m.
    pub c_below_ns_m: f64,
}

impl Body {
    fn new(name: &str, mass_kg: f64, k_below_n_m: f64, c_below_ns_m: f64) -> Self {
        Self {
            name: name.to_owned(),
            mass_kg,
            k_below_n_m,
            c_below_ns_m,
        }
    }
}

/// How the model follows a body mass other than the set's nominal one.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "kebab-case")]
pub enum MassScaling {
    /// m, k and c all ∝ body_mass / nominal: natural frequencies, damping ratios and transmissibility are
    /// unchanged, forces scale with the mass ratio.
    #[default]
    Proportional,
    /// Only m ∝ body_mass / nominal: natural frequencies change by √(nominal / body_mass).
    #[serde(alias = "masses_only")]
    MassesOnly,
}

/// A validated parameter set: four bodies bottom-up with positive masses, non-negative finite k and c,
/// and an asymptotically stable state matrix (every pole strictly in the left half-plane).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(try_from = "ModelParamsInput", into = "ModelParamsInput")]
pub struct ModelParams {
    name: String,
    nominal_body_mass_kg: f64,
    bodies: [Body; 4],
}

/// The unvalidated, serialised form of [`ModelParams`].
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ModelParamsInput {
    pub name: String,
    /// The body mass the set describes (the reference of [`MassScaling`]); 75 kg when absent.
    #[serde(default = "default_nominal")]
    pub nominal_body_mass_kg: f64,
    /// Bottom-up: pelvis, lower torso, upper torso, head/neck.
    pub bodies: [Body; 4],
}

fn default_nominal() -> f64 {
    BodyMass::DEFAULT_KG
}

impl TryFrom<ModelParamsInput> for ModelParams {
    type Error = SpineError;
    fn try_from(input: ModelParamsInput) -> Result<Self, SpineError> {
        let nominal = input.nominal_body_mass_kg;
        if BodyMass::new(nominal).is_err() {
            return Err(SpineError::InvalidParams(format!(
                "nominal_body_mass_kg must be between 20 and 300 kg, got {nominal}"
            )));
        }
        let mut p = ModelParams::new(input.bodies)?;
        p.name = input.name;
        p.nominal_body_mass_kg = nominal;
        Ok(p)
    }
}

impl From<ModelParams> for ModelParamsInput {
    fn from(p: ModelParams) -> Self {
        Self {
            name: p.name,
            nominal_body_mass_kg: p.nominal_body_mass_kg,
            bodies: p.bodies,
        }
    }
}

impl Default for ModelParams {
    fn default() -> Self {
        Self::boileau_rakheja_1998()
    }
}

impl ModelParams {
    /// Identifier of the default set in reports.
    pub const BOILEAU_RAKHEJA_1998: &'static str = "boileau-rakheja-1998";

    /// Boileau & Rakheja (1998), Int. J. Ind. Ergonomics 22: 449–472, 4-DOF seated driver without backrest,
    /// as reproduced by Liang & Chiang (2006); bottom-up. Seated mass 55.2 kg, 42.42 kg above L5/S1.
    pub fn boileau_rakheja_1998() -> Self {
        Self {
            name: Self::BOILEAU_RAKHEJA_1998.to_owned(),
            nominal_body_mass_kg: BodyMass::DEFAULT_KG,
            bodies: [
                Body::new("pelvis", 12.78, 90_000.0, 2_064.0),
                Body::new("lower_torso", 8.62, 162_800.0, 4_585.0),
                Body::new("upper_torso", 28.49, 183_000.0, 4_750.0),
                Body::new("head_neck", 5.31, 310_000.0, 400.0),
            ],
        }
    }

    /// A user-supplied set (bottom-up), named "custom" and nominal at 75 kg.
    pub fn new(bodies: [Body; 4]) -> Result<Self, SpineError> {
        for (i, b) in bodies.iter().enumerate() {
            let at = |what: &str, v: f64, rule: &str| {
                SpineError::InvalidParams(format!(
                    "bodies[{i}] ({}): {what} must be {rule}, got {v}",
                    b.name
                ))
            };
            if !(b.mass_kg.is_finite() && b.mass_kg > 0.0) {
                return Err(at("mass_kg", b.mass_kg, "a finite number above 0"));
            }
            if !(b.k_below_n_m.is_finite() && b.k_below_n_m >= 0.0) {
                return Err(at("k_below_n_m", b.k_below_n_m, "finite and non-negative"));
            }
            if !(b.c_below_ns_m.is_finite() && b.c_below_ns_m >= 0.0) {
                return Err(at(
                    "c_below_ns_m",
                    b.c_below_ns_m,
                    "finite and non-negative",
                ));
            }
        }
        let p = Self {
            name: "custom".to_owned(),
            nominal_body_mass_kg: BodyMass::DEFAULT_KG,
            bodies,
        };
        let poles = super::modal::poles(&p).ok_or_else(|| {
            SpineError::InvalidParams("the pole computation did not converge".to_owned())
        })?;
        if let Some(s) = poles.iter().find(|s| s.re >= -1e-9 * (1.0 + s.norm())) {
            return Err(SpineError::InvalidParams(format!(
                "the model is not asymptotically stable: pole {:.6} {:+.6}i s⁻¹ is not in the left half-plane \
                 (a zero spring leaves a free body, zero damping everywhere never settles)",
                s.re, s.im
            )));
        }
        Ok(p)
    }

    /// Renames the set (the report's `model`).
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn nominal_body_mass_kg(&self) -> f64 {
        self.nominal_body_mass_kg
    }

    /// Bottom-up: pelvis, lower torso, upper torso, head/neck.
    pub fn bodies(&self) -> &[Body; 4] {
        &self.bodies
    }

    pub fn masses_kg(&self) -> [f64; 4] {
        self.bodies.each_ref().map(|b| b.mass_kg)
    }

    pub fn k_n_m(&self) -> [f64; 4] {
        self.bodies.each_ref().map(|b| b.k_below_n_m)
    }

    pub fn c_ns_m(&self) -> [f64; 4] {
        self.bodies.each_ref().map(|b| b.c_below_ns_m)
    }

    /// Σ m_i: the mass on the seat.
    pub fn seated_mass_kg(&self) -> f64 {
        self.masses_kg().iter().sum()
    }

    /// Σ_{i≥1} m_i: the mass the L5/S1 element carries.
    pub fn mass_above_l5s1_kg(&self) -> f64 {
        self.masses_kg().iter().skip(1).sum()
    }

    /// The set for `body_mass` with ratio r = body_mass / nominal: [`MassScaling::Proportional`] multiplies
    /// m, k and c by r (poles unchanged); [`MassScaling::MassesOnly`] multiplies m alone, so the undamped
    /// frequencies scale by √(nominal/body_mass) while the over-damped poles (≈ c/m) move by up to 1/r
    /// (the RK4 step follows them, see `rk4::stable_step_s`). Both keep the set valid for r > 0.
    pub fn scaled(&self, body_mass: BodyMass, rule: MassScaling) -> Self {
        let r = body_mass.kg() / self.nominal_body_mass_kg;
        let mut out = self.clone();
        out.nominal_body_mass_kg = body_mass.kg();
        for b in &mut out.bodies {
            b.mass_kg *= r;
            if rule == MassScaling::Proportional {
                b.k_below_n_m *= r;
                b.c_below_ns_m *= r;
            }
        }
        out
    }
}
