//! Threshold profiles for daily exposure: data, not code.
//!
//! - `eu`: Directive 2002/44/EC Art. 3(2): daily exposure action value A(8) = 0.5 m/s² (or VDV 9.1 m/s^1.75),
//!   limit value A(8) = 1.15 m/s² (or VDV 21 m/s^1.75), the same on every axis (UK SI 2005/1093 reg. 4).
//! - `de`: LärmVibrationsArbSchV § 9(2): action value 0.5 m/s²; limit 1.15 m/s² in x and y, 0.8 m/s² in z.
//!   The ordinance assesses A(8) only; the VDV classes keep the Directive's values.
//!
//! "Exceeds" is strict (>): an exposure exactly at a value is below it (Directive Art. 3: "shall not exceed").
//! The ISO 2631-1:1997 Annex B health guidance caution zone is informative guidance, kept apart from the
//! legal values in [`HealthGuidanceZone`].

use crate::axes::{Axis, Xyz};
use serde::{Deserialize, Serialize};

/// Where an exposure stands against a profile's action and limit values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub enum Class {
    BelowAction,
    AboveAction,
    AboveLimit,
}

/// Named exposure action and limit values per axis (A(8) in m/s², VDV in m/s^1.75).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct LimitProfile {
    /// The profile's name as accepted by [`std::str::FromStr`] (`eu`, `de`).
    pub name: String,
    /// Where the values come from.
    pub source: String,
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub a8_action_ms2: Xyz<f64>,
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub a8_limit_ms2: Xyz<f64>,
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub vdv_action_ms175: Xyz<f64>,
    #[cfg_attr(feature = "openapi", schema(value_type = Object))]
    pub vdv_limit_ms175: Xyz<f64>,
}

fn same(v: f64) -> Xyz<f64> {
    Xyz::new(v, v, v)
}

impl LimitProfile {
    /// Directive 2002/44/EC Art. 3(2) (the default).
    pub fn eu() -> Self {
        Self {
            name: "eu".into(),
            source: "Directive 2002/44/EC Art. 3(2)".into(),
            a8_action_ms2: same(0.5),
            a8_limit_ms2: same(1.15),
            vdv_action_ms175: same(9.1),
            vdv_limit_ms175: same(21.0),
        }
    }

    /// Germany, LärmVibrationsArbSchV § 9(2): z-axis A(8) limit 0.8 m/s².
    pub fn de() -> Self {
        Self {
            name: "de".into(),
            source: "LärmVibrationsArbSchV § 9(2) (A(8)); Directive 2002/44/EC Art. 3(2) (VDV)"
                .into(),
            a8_limit_ms2: Xyz::new(1.15, 1.15, 0.8),
            ..Self::eu()
        }
    }

    /// The names [`std::str::FromStr`] accepts.
    pub const NAMES: [&'static str; 2] = ["eu", "de"];

    /// Class of per-axis values against per-axis thresholds: the worst axis decides; strict >.
    fn classify(values: &Xyz<f64>, action: &Xyz<f64>, limit: &Xyz<f64>) -> Class {
        Axis::ALL
            .iter()
            .map(|&axis| classify_one(*values.get(axis), *action.get(axis), *limit.get(axis)))
            .max()
            .unwrap_or(Class::BelowAction)
    }

    /// Class of the per-axis A_j(8) (k included).
    pub fn classify_a8(&self, a8_ms2: &Xyz<f64>) -> Class {
        Self::classify(a8_ms2, &self.a8_action_ms2, &self.a8_limit_ms2)
    }

    /// Class of the per-axis daily VDV_j (k included).
    pub fn classify_vdv(&self, vdv_ms175: &Xyz<f64>) -> Class {
        Self::classify(vdv_ms175, &self.vdv_action_ms175, &self.vdv_limit_ms175)
    }
}

impl Default for LimitProfile {
    fn default() -> Self {
        Self::eu()
    }
}

/// "Exceeds" is strict: exactly at the value is below it.
pub fn classify_one(value: f64, action: f64, limit: f64) -> Class {
    if value > limit {
        Class::AboveLimit
    } else if value > action {
        Class::AboveAction
    } else {
        Class::BelowAction
    }
}

/// A profile name that is not known.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown limit profile {0:?}: expected one of eu, de")]
pub struct UnknownProfile(pub String);

impl std::str::FromStr for LimitProfile {
    type Err = UnknownProfile;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "eu" => Ok(Self::eu()),
            "de" => Ok(Self::de()),
            _ => Err(UnknownProfile(s.to_string())),
        }
    }
}

/// ISO 2631-1:1997 Annex B.3 health guidance caution zone for 8 h daily exposure (informative).
///
/// Guidance, not a limit: below the zone health effects have not been clearly documented, within it caution
/// is advised, above it health risks are likely. Bounds differ between readings of Figure B.1
/// (0.43–0.87 m/s² and 8.5–17 m/s^1.75 here), so they are configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct HealthGuidanceZone {
    pub label: String,
    pub a8_lower_ms2: f64,
    pub a8_upper_ms2: f64,
    pub vdv_lower_ms175: f64,
    pub vdv_upper_ms175: f64,
}

impl Default for HealthGuidanceZone {
    fn default() -> Self {
        Self {
            label: "ISO 2631-1:1997 Annex B health guidance caution zone (informative guidance, not a limit)"
                .into(),
            a8_lower_ms2: 0.43,
            a8_upper_ms2: 0.87,
            vdv_lower_ms175: 8.5,
            vdv_upper_ms175: 17.0,
        }
    }
}

/// Position of an exposure relative to the caution zone (bounds inclusive inside the zone).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub enum ZonePosition {
    Below,
    Within,
    Above,
}

impl HealthGuidanceZone {
    fn position(value: f64, lower: f64, upper: f64) -> ZonePosition {
        if value < lower {
            ZonePosition::Below
        } else if value > upper {
            ZonePosition::Above
        } else {
            ZonePosition::Within
        }
    }

    pub fn a8_position(&self, a8_ms2: f64) -> ZonePosition {
        Self::position(a8_ms2, self.a8_lower_ms2, self.a8_upper_ms2)
    }

    pub fn vdv_position(&self, vdv_ms175: f64) -> ZonePosition {
        Self::position(vdv_ms175, self.vdv_lower_ms175, self.vdv_upper_ms175)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exceeding_is_strict() {
        assert_eq!(classify_one(0.5, 0.5, 1.15), Class::BelowAction);
        assert_eq!(classify_one(0.5000001, 0.5, 1.15), Class::AboveAction);
        assert_eq!(classify_one(1.15, 0.5, 1.15), Class::AboveAction);
        assert_eq!(classify_one(1.1500001, 0.5, 1.15), Class::AboveLimit);
    }

    #[test]
    fn profiles_parse_by_name() {
        assert_eq!("EU".parse::<LimitProfile>().unwrap(), LimitProfile::eu());
        assert_eq!("de".parse::<LimitProfile>().unwrap().a8_limit_ms2.z, 0.8);
        assert!(
            "fr".parse::<LimitProfile>()
                .unwrap_err()
                .to_string()
                .contains("eu, de")
        );
        for name in LimitProfile::NAMES {
            assert_eq!(name.parse::<LimitProfile>().unwrap().name, name);
        }
    }

    #[test]
    fn caution_zone_is_inclusive() {
        let z = HealthGuidanceZone::default();
        assert_eq!(z.a8_position(0.42), ZonePosition::Below);
        assert_eq!(z.a8_position(0.43), ZonePosition::Within);
        assert_eq!(z.a8_position(0.88), ZonePosition::Above);
        assert_eq!(z.vdv_position(17.0), ZonePosition::Within);
    }
}
