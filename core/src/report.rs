//! The report: the one JSON object that `spinedose analyze` prints and the API returns (DESIGN.md contract).
//!
//! Sections that cannot be computed for a recording are `null`, and `input.warnings` says why.

use crate::activity::ActivityLabel;
use crate::axes::{Axis, Warning, Xyz};
use crate::condition::GravityRemoval;
use crate::exposure::{Exposure, Subject};
use crate::irf::IrfReport;
use crate::iso2631_1::Iso2631_1Report;
use crate::iso2631_5::Iso2631_5Report;
use crate::iso2631_5_2018::Iso2631_5_2018Report;
use crate::measured_channels::{ModelFitSection, ValidationSection};
use crate::profile::SubjectSources;
use crate::seat_isolation::SeatIsolationReport;
use crate::sex::Sex;
use crate::spine::SpineReport;
use crate::what_if::Comparison;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Report {
    /// The software that computed this report, `spinedose <version>`.
    pub software: String,
    pub input: InputSection,
    pub exposure: ExposureSection,
    /// Where each subject and exposure figure came from (absent in reports stored before it was kept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub subject: Option<SubjectSection>,
    pub iso2631_1: Option<Iso2631_1Report>,
    /// ISO 2631-5:2004 (edition "2004"): never mixed with the 2018 section.
    pub iso2631_5: Option<Iso2631_5Report>,
    /// ISO 2631-5:2018 (edition "2018"): vertical axis, sex-specific risk and injury probability.
    pub iso2631_5_2018: Option<Iso2631_5_2018Report>,
    pub spine: Option<SpineReport>,
    pub irf: Option<IrfReport>,
    /// ISO 10326-1 seat isolation: present when the recording has a `floor_z` channel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seat_isolation: Option<SeatIsolationReport>,
    /// The model against the measured person: present when the recording has a `head_z` channel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<ValidationSection>,
    /// The model fitted to the person (`options.fit_model` with a `head_z` channel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model_fit: Option<ModelFitSection>,
    /// A what-if assessment's figures beside its baseline's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub comparison: Option<Comparison>,
}

/// What was analysed: the recording as read, and what conditioning did to it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct InputSection {
    /// f_s of the recording as read (before any resampling for ISO 2631-5).
    pub sample_rate_hz: f64,
    /// N per axis.
    pub samples: u64,
    /// t_m = N / f_s.
    pub duration_s: f64,
    /// The per-axis mean that was subtracted (≈ +9.81 on z for a DC-coupled sensor); zeros with `none`.
    pub offsets_removed_ms2: Xyz<f64>,
    pub gravity_removal: GravityRemoval,
    /// The axis whose mean is about ±1 g, if any (a DC-coupled sensor), whatever `gravity_removal` is.
    pub gravity_detected: Option<Axis>,
    pub warnings: Vec<Warning>,
}

/// Where the figures of `exposure` came from: the request, the recording's operator or the default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SubjectSection {
    pub source: SubjectSources,
}

/// The exposure and subject the figures assume (every default filled in).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ExposureSection {
    pub daily_exposure_h: f64,
    pub days_per_year: f64,
    pub age_start_years: f64,
    pub exposure_years: u32,
    pub age_years: f64,
    pub body_mass_kg: f64,
    pub sex: Sex,
    /// `exposure.activity` as given (absent when none was).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub activity: Option<String>,
}

impl ExposureSection {
    pub fn new(exposure: &Exposure, subject: &Subject) -> Self {
        Self {
            daily_exposure_h: exposure.daily_exposure_h(),
            days_per_year: exposure.days_per_year(),
            age_start_years: exposure.age_start_years(),
            exposure_years: exposure.exposure_years(),
            age_years: subject.age_years(),
            body_mass_kg: subject.body_mass().kg(),
            sex: subject.sex(),
            activity: None,
        }
    }

    pub fn with_activity(self, activity: Option<&ActivityLabel>) -> Self {
        Self {
            activity: activity.map(|a| a.as_str().to_owned()),
            ..self
        }
    }
}
