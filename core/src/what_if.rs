//! What-if scenarios (seed 000's purpose: compare interventions before buying them): a suspension seat
//! driven by the measured floor, a different daily duration, a different body mass; and the comparison
//! of a scenario's report with its baseline's.

use crate::assessment::AssessmentOptions;
use crate::exposure::{Exposure, ExposureError, Subject};
use crate::recording::{Recording, RecordingError};
use crate::report::Report;
use crate::suspension::Suspension;
use crate::{Axis, Channel, Site};
use serde::{Deserialize, Serialize};

/// The seat a scenario puts between the floor and the operator: a vertical suspension, and optionally
/// fore-aft (x) and lateral (y) ones; an axis without one passes the floor unchanged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SeatScenario {
    /// The vertical (z) suspension, driven by `floor_z`.
    pub suspension: Suspension,
    /// A fore-aft (x) suspension driven by `floor_x`; without it the seat's x is the floor's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fore_aft: Option<Suspension>,
    /// A lateral (y) suspension driven by `floor_y`; without it the seat's y is the floor's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral: Option<Suspension>,
}

/// One what-if scenario, as a client writes it: exactly one of the three. Read through [`ScenarioBody`], so
/// a body naming two is refused by that rule, not as malformed JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(
    rename_all = "snake_case",
    deny_unknown_fields,
    try_from = "ScenarioBody"
)]
pub enum Scenario {
    /// `{"seat": {"suspension": {"natural_frequency_hz": 1.5, "damping_ratio": 0.3}}}`: the seat
    /// signal the measured floor would give through this seat (needs `floor_z`).
    Seat(SeatScenario),
    /// `{"daily_exposure_h": 4}`: the same signal over a shorter (or longer) day.
    DailyExposureH(f64),
    /// `{"body_mass_kg": 95}`: the same signal for another operator.
    BodyMassKg(f64),
}

/// A scenario body as written: the three keys, each optional, so "exactly one" is a rule with a message.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioBody {
    seat: Option<SeatScenario>,
    daily_exposure_h: Option<f64>,
    body_mass_kg: Option<f64>,
}

impl TryFrom<ScenarioBody> for Scenario {
    type Error = String;
    fn try_from(b: ScenarioBody) -> Result<Self, String> {
        let named: Vec<&str> = [
            b.seat.is_some().then_some("seat"),
            b.daily_exposure_h.is_some().then_some("daily_exposure_h"),
            b.body_mass_kg.is_some().then_some("body_mass_kg"),
        ]
        .into_iter()
        .flatten()
        .collect();
        match (b.seat, b.daily_exposure_h, b.body_mass_kg, named.len()) {
            (Some(seat), None, None, 1) => Ok(Self::Seat(seat)),
            (None, Some(h), None, 1) => Ok(Self::DailyExposureH(h)),
            (None, None, Some(kg), 1) => Ok(Self::BodyMassKg(kg)),
            _ => Err(format!(
                "a scenario is exactly one of seat, daily_exposure_h or body_mass_kg; this one names {}",
                if named.is_empty() {
                    "none".to_owned()
                } else {
                    named.join(" and ")
                }
            )),
        }
    }
}

/// Why a scenario cannot run on this recording.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The seat scenario needs the floor under the seat.
    #[error(
        "a seat scenario needs the floor channel {0} (the suspension's input); the recording has none"
    )]
    NeedsFloor(Channel),
    #[error(transparent)]
    Exposure(#[from] ExposureError),
    #[error("the scenario's seat signal is not a recording: {0}")]
    Recording(#[from] RecordingError),
}

impl Scenario {
    /// The recording and options of the scenario, from the baseline's (`recording` as decoded: the
    /// conditioning of the assessment then applies to the scenario's seat as to the baseline's).
    pub fn apply(
        &self,
        recording: Recording,
        baseline: &AssessmentOptions,
    ) -> Result<(Recording, AssessmentOptions), ScenarioError> {
        let options = self.options(baseline)?;
        let recording = match self {
            Scenario::Seat(seat) => seat_recording(seat, recording)?,
            _ => recording,
        };
        Ok((recording, options))
    }

    /// The floor channels a seat scenario reads; a recording without one of them cannot run it.
    pub fn needs_channels(&self) -> Vec<Channel> {
        let floor = |axis| Channel::new(Site::Floor, axis);
        match self {
            Scenario::Seat(seat) => {
                let mut needs = vec![floor(Axis::Z)];
                if seat.fore_aft.is_some() {
                    needs.push(floor(Axis::X));
                }
                if seat.lateral.is_some() {
                    needs.push(floor(Axis::Y));
                }
                needs
            }
            _ => Vec::new(),
        }
    }

    /// The scenario's options from the baseline's (the seat scenario changes none).
    pub fn options(
        &self,
        baseline: &AssessmentOptions,
    ) -> Result<AssessmentOptions, ScenarioError> {
        let mut options = baseline.clone();
        match self {
            Scenario::Seat(_) => Ok(options),
            Scenario::DailyExposureH(hours) => {
                let e = &baseline.exposure;
                options.exposure = Exposure::new(
                    *hours,
                    e.days_per_year(),
                    e.age_start_years(),
                    f64::from(e.exposure_years()),
                )?;
                // The subject's age was checked against the baseline's exposure; it still holds.
                Ok(options)
            }
            Scenario::BodyMassKg(kg) => {
                let s = &baseline.subject;
                options.subject = Subject::new(Some(s.age_years()), Some(*kg), &options.exposure)?
                    .with_sex(s.sex());
                Ok(options)
            }
        }
    }

    /// A short description for reports and the dashboard.
    pub fn describe(&self) -> String {
        let susp =
            |s: &Suspension| format!("{} Hz, ζ {}", s.natural_frequency_hz(), s.damping_ratio());
        match self {
            Scenario::Seat(seat) => {
                let mut text = format!("suspension seat (vertical {})", susp(&seat.suspension));
                if let Some(s) = &seat.fore_aft {
                    text.push_str(&format!(", fore-aft {}", susp(s)));
                }
                if let Some(s) = &seat.lateral {
                    text.push_str(&format!(", lateral {}", susp(s)));
                }
                text
            }
            Scenario::DailyExposureH(h) => format!("daily exposure {h} h"),
            Scenario::BodyMassKg(m) => format!("body mass {m} kg"),
        }
    }
}

/// The seat the floor would give through `seat`: z through the vertical suspension; x and y through
/// theirs, else the floor's x and y unchanged, else (no floor channel on that axis) the measured seat's.
/// The floor channels stay; a head channel, measured on the real seat, no longer matches and is dropped.
fn seat_recording(
    seat: &SeatScenario,
    mut recording: Recording,
) -> Result<Recording, ScenarioError> {
    let rate = recording.rate();
    let floor = |axis| Channel::new(Site::Floor, axis);
    let floor_z = recording
        .extra(floor(Axis::Z))
        .ok_or(ScenarioError::NeedsFloor(floor(Axis::Z)))?;
    let z = suspended(&seat.suspension, rate, floor_z);
    let horizontal = |axis: Axis, s: Option<&Suspension>| -> Result<Vec<f32>, ScenarioError> {
        let input = recording.extra(floor(axis));
        Ok(match (s, input) {
            (Some(s), Some(input)) => suspended(s, rate, input),
            (Some(_), None) => return Err(ScenarioError::NeedsFloor(floor(axis))),
            (None, Some(input)) => input.to_vec(),
            (None, None) => recording.axis(axis).to_vec(),
        })
    };
    let x = horizontal(Axis::X, seat.fore_aft.as_ref())?;
    let y = horizontal(Axis::Y, seat.lateral.as_ref())?;
    let floors: Vec<(Channel, Vec<f32>)> = recording
        .take_extras()
        .into_iter()
        .filter(|(c, _)| c.site == Site::Floor)
        .collect();
    Ok(Recording::new(rate, x, y, z)?.with_extras(floors)?)
}

/// The floor through `s`, the suspended mass in static equilibrium at the start: the floor's mean (gravity
/// on a DC-coupled sensor) passes unchanged (DC gain 1), only the dynamic part excites the suspension, so
/// a recording that starts at 1 g does not start with a 1 g step.
fn suspended(s: &Suspension, rate: crate::SampleRate, floor: &[f32]) -> Vec<f32> {
    let mean = floor.iter().map(|&v| f64::from(v)).sum::<f64>() / floor.len().max(1) as f64;
    let dynamic: Vec<f32> = floor
        .iter()
        .map(|&v| (f64::from(v) - mean) as f32)
        .collect();
    s.seat_acceleration_ms2(rate, &dynamic)
        .into_iter()
        .map(|v| (f64::from(v) + mean) as f32)
        .collect()
}

/// One figure of a comparison.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Change {
    pub baseline: Option<f64>,
    pub scenario: Option<f64>,
    /// 100 · (scenario − baseline) / baseline; null when either is missing or the baseline is 0.
    pub change_percent: Option<f64>,
}

impl Change {
    pub fn new(baseline: Option<f64>, scenario: Option<f64>) -> Self {
        let change_percent = match (baseline, scenario) {
            (Some(b), Some(s)) if b != 0.0 => Some(100.0 * (s - b) / b),
            _ => None,
        };
        Self {
            baseline,
            scenario,
            change_percent,
        }
    }
}

/// The report's `comparison` section: a scenario's headline figures beside its baseline's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Comparison {
    /// What the scenario changed, in words.
    pub scenario: String,
    /// Daily A(8), highest axis (ISO 2631-1 / 2002/44/EC), m/s².
    pub a8_ms2: Change,
    /// Daily VDV, highest axis, m/s^1.75.
    pub vdv_ms175: Change,
    /// ISO 2631-5:2004 S_ed, MPa.
    pub s_ed_mpa: Change,
    /// ISO 2631-5:2004 R at the end of the working life.
    pub r: Change,
    /// The spine model's maximum L5/S1 compression force, N.
    pub l5s1_force_max_n: Change,
    /// The model route's maximum Injury Risk Factor, %.
    pub irf_max_percent: Change,
}

/// The figures [`Comparison`] compares, read off one report.
fn figures(r: &Report) -> [Option<f64>; 6] {
    [
        r.iso2631_1.as_ref().map(|s| s.a8_ms2),
        r.iso2631_1.as_ref().map(|s| s.vdv_daily_ms175),
        r.iso2631_5.as_ref().map(|s| s.s_ed_mpa),
        r.iso2631_5.as_ref().map(|s| s.r),
        r.spine.as_ref().map(|s| s.l5s1_force_n.max),
        r.irf
            .as_ref()
            .and_then(|i| i.model.as_ref())
            .map(|m| m.max_percent),
    ]
}

/// The scenario's report against its baseline's.
pub fn compare(scenario: &Scenario, baseline: &Report, result: &Report) -> Comparison {
    let [a8, vdv, s_ed, r, l5s1, irf] = figures(baseline);
    let [a8s, vdvs, s_eds, rs, l5s1s, irfs] = figures(result);
    Comparison {
        scenario: scenario.describe(),
        a8_ms2: Change::new(a8, a8s),
        vdv_ms175: Change::new(vdv, vdvs),
        s_ed_mpa: Change::new(s_ed, s_eds),
        r: Change::new(r, rs),
        l5s1_force_max_n: Change::new(l5s1, l5s1s),
        irf_max_percent: Change::new(irf, irfs),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenarios_parse_from_the_documented_json() {
        let s: Scenario = serde_json::from_str(
            r#"{"seat": {"suspension": {"natural_frequency_hz": 1.5, "damping_ratio": 0.3}}}"#,
        )
        .unwrap();
        assert!(matches!(s, Scenario::Seat(_)));
        let s: Scenario = serde_json::from_str(r#"{"daily_exposure_h": 4}"#).unwrap();
        assert_eq!(s, Scenario::DailyExposureH(4.0));
        let s: Scenario = serde_json::from_str(r#"{"body_mass_kg": 95}"#).unwrap();
        assert_eq!(s, Scenario::BodyMassKg(95.0));
        assert!(serde_json::from_str::<Scenario>(r#"{"colour": 1}"#).is_err());
        assert!(
            serde_json::from_str::<Scenario>(
                r#"{"seat": {"suspension": {"natural_frequency_hz": -1, "damping_ratio": 0.3}}}"#
            )
            .is_err()
        );
    }

    #[test]
    fn change_is_relative_to_the_baseline() {
        let c = Change::new(Some(2.0), Some(1.5));
        assert_eq!(c.change_percent, Some(-25.0));
        assert_eq!(Change::new(Some(0.0), Some(1.0)).change_percent, None);
        assert_eq!(Change::new(None, Some(1.0)).change_percent, None);
    }
}
