//! ISO 2631-5:2018 clause 4: which of the standard's two regimes a record is in.

use super::constants::Constants2018;
use serde::{Deserialize, Serialize};

/// The note a less severe record's section carries (`regime_note`).
pub const LESS_SEVERE_NOTE: &str = "less severe regime (seat contact kept, no seat z peak above 1 g): ISO \
2631-5:2018 clause 4 refers this regime to its Annex A finite-element model, which ISO distributes as separate \
software and spinedose does not reproduce; clause 5 and Annex C were applied as an approximation";

/// The rule, stated in the report's `conventions.regime_rule`.
pub const REGIME_RULE: &str = "severe when the seat loses contact (the spine model's contact-lost flag) or \
any |a_z| sample of the conditioned seat z signal exceeds severe_seat_peak_ms2 (1 g = 9.80665 m/s^2); \
otherwise less severe";

/// ISO 2631-5:2018 clause 4 regime. Serialises as `"severe"` / `"less_severe"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// Loss of seat contact or seat peaks above 1 g: clause 5 and Annex C are the standard's method.
    Severe,
    /// Typical tractors and earth-moving machines: the standard refers to its Annex A model.
    LessSevere,
}

impl Regime {
    /// Clause 4: severe when `seat_contact_lost` or `max_abs_seat_z_ms2` (the largest |a_z| of the
    /// conditioned seat signal) is above `severe_seat_peak_ms2` (1 g); less severe otherwise.
    pub fn classify(
        seat_contact_lost: bool,
        max_abs_seat_z_ms2: f64,
        constants: &Constants2018,
    ) -> Self {
        if seat_contact_lost || max_abs_seat_z_ms2 > constants.values().severe_seat_peak_ms2 {
            Regime::Severe
        } else {
            Regime::LessSevere
        }
    }

    /// [`LESS_SEVERE_NOTE`] for the less severe regime, None for the severe one.
    pub fn note(self) -> Option<&'static str> {
        match self {
            Regime::Severe => None,
            Regime::LessSevere => Some(LESS_SEVERE_NOTE),
        }
    }

    /// `"severe"` or `"less_severe"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::Severe => "severe",
            Regime::LessSevere => "less_severe",
        }
    }
}
