//! The assessment request in the form clients write it (the API body's `exposure`, `subject` and
//! `options`; the CLI's flags), and its one parser into [`AssessmentOptions`].
//!
//! Every field is optional and defaults as documented; the CLI fills an [`AssessmentInput`] from its flags
//! and the service deserialises one from JSON, so both routes share the defaults, the validation and the
//! error naming the field.

use crate::activity::ActivityLabel;
use crate::assessment::AssessmentOptions;
use crate::condition::GravityRemoval;
use crate::exposure::{ExposureError, ExposureInput, SubjectInput};
use crate::iso2631_1::LimitProfile;
use crate::profile::SubjectSources;
use crate::spine::{Integrator, MassScaling, SeatContact, SpineOptions};
use crate::what_if::Scenario;
use serde::{Deserialize, Serialize};

/// The threshold profile of the daily exposure classes, by name.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "lowercase")]
pub enum Limits {
    /// Directive 2002/44/EC Art. 3(2).
    #[default]
    Eu,
    /// Germany: the EU values with a z-axis A(8) limit of 0.8 m/s².
    De,
}

impl Limits {
    /// The accepted spellings (those of [`LimitProfile::NAMES`]).
    pub const NAMES: &'static [&'static str] = &["eu", "de"];

    pub fn as_str(self) -> &'static str {
        match self {
            Self::Eu => "eu",
            Self::De => "de",
        }
    }

    pub fn profile(self) -> LimitProfile {
        match self {
            Self::Eu => LimitProfile::eu(),
            Self::De => LimitProfile::de(),
        }
    }
}

impl std::fmt::Display for Limits {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Limits {
    type Err = crate::spine::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "eu" => Ok(Self::Eu),
            "de" => Ok(Self::De),
            _ => Err(crate::spine::UnknownName {
                value: s.to_owned(),
                expected: Self::NAMES,
            }),
        }
    }
}

/// How to compute (the CLI's `--gravity-removal`, `--integrator`, `--seat-contact`, `--mass-scaling`,
/// `--limits`); each absent field takes the CLI's default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct OptionsInput {
    /// `mean` (default) removes each axis' whole-record mean before every evaluation; `none` leaves the
    /// signal as given.
    pub gravity_removal: Option<GravityRemoval>,
    /// The spine model's integrator: `rk4` (default) or `exact`.
    pub integrator: Option<Integrator>,
    /// The buttock–seat contact: `linear` (default) or `compression-only`.
    pub seat_contact: Option<SeatContact>,
    /// How the spine model follows the body mass: `proportional` (default) or `masses-only`.
    pub mass_scaling: Option<MassScaling>,
    /// Threshold profile of the daily exposure classes: `eu` (default) or `de`.
    pub limits: Option<Limits>,
    /// Fit the spine model's stiffness and damping to the measured head channel (`head_z`) and report the
    /// model's figures with the fitted model beside the default ones (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit_model: Option<bool>,
}

/// Everything an assessment needs beyond the recording, as a client writes it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct AssessmentInput {
    #[serde(default)]
    pub exposure: ExposureInput,
    #[serde(default)]
    pub subject: SubjectInput,
    #[serde(default)]
    pub options: OptionsInput,
    /// Set on a what-if assessment (`POST /api/v1/assessments/{id}/what-if`): the baseline it varies and
    /// the scenario; absent on every other assessment.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub what_if: Option<WhatIfInput>,
    /// Where each subject and exposure figure came from (request, the operator's profile or the default);
    /// absent: `request` for the fields given, `default` for the others.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<SubjectSources>,
}

/// What a what-if assessment varies: its baseline and the scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct WhatIfInput {
    /// The assessment whose recording and request the scenario starts from.
    pub baseline_assessment_id: String,
    pub scenario: Scenario,
}

impl AssessmentInput {
    /// The one parser: defaults filled in, every value checked; the error names the field.
    pub fn parse(&self) -> Result<AssessmentOptions, ExposureError> {
        let exposure = self.exposure.parse()?;
        let subject = self.subject.parse(&exposure)?;
        let o = &self.options;
        let mut options = AssessmentOptions::new(exposure, subject);
        options.gravity_removal = o.gravity_removal.unwrap_or_default();
        options.spine = SpineOptions {
            integrator: o.integrator.unwrap_or_default(),
            contact: o.seat_contact.unwrap_or_default(),
            scaling: o.mass_scaling.unwrap_or_default(),
            ..SpineOptions::default()
        };
        let limits = o.limits.unwrap_or_default();
        options.limits = limits.profile();
        options.limits_name = limits;
        options.fit_model = o.fit_model.unwrap_or(false);
        options.sources = self
            .source
            .unwrap_or_else(|| SubjectSources::of_request(self));
        options.activity = self
            .exposure
            .activity
            .as_deref()
            .map(ActivityLabel::new)
            .transpose()?;
        Ok(options)
    }

    /// The same request with every default written out (what a stored job and its view show).
    pub fn normalized(options: &AssessmentOptions) -> Self {
        let (e, s) = (&options.exposure, &options.subject);
        Self {
            exposure: ExposureInput {
                daily_exposure_h: Some(e.daily_exposure_h()),
                activity: options.activity.as_ref().map(|a| a.as_str().to_owned()),
                days_per_year: Some(e.days_per_year()),
                age_start_years: Some(e.age_start_years()),
                exposure_years: Some(f64::from(e.exposure_years())),
            },
            subject: SubjectInput {
                age_years: Some(s.age_years()),
                body_mass_kg: Some(s.body_mass().kg()),
                sex: Some(s.sex()),
            },
            options: OptionsInput {
                gravity_removal: Some(options.gravity_removal),
                integrator: Some(options.spine.integrator),
                seat_contact: Some(options.spine.contact),
                mass_scaling: Some(options.spine.scaling),
                limits: Some(options.limits_name),
                fit_model: options.fit_model.then_some(true),
            },
            what_if: None,
            source: Some(options.sources),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_option_reaches_the_parsed_options() {
        let input: AssessmentInput = serde_json::from_str(
            r#"{"exposure":{"daily_exposure_h":6},"subject":{"body_mass_kg":82,"sex":"female"},
                "options":{"gravity_removal":"none","integrator":"exact","seat_contact":"compression-only",
                           "mass_scaling":"masses-only","limits":"de"}}"#,
        )
        .unwrap();
        let o = input.parse().unwrap();
        assert_eq!(o.gravity_removal, GravityRemoval::None);
        assert_eq!(o.spine.integrator, Integrator::Exact);
        assert_eq!(o.spine.contact, SeatContact::CompressionOnly);
        assert_eq!(o.spine.scaling, MassScaling::MassesOnly);
        assert_eq!(o.limits.a8_limit_ms2.z, 0.8);
        assert_eq!(o.exposure.daily_exposure_h(), 6.0);
        assert_eq!(o.subject.body_mass().kg(), 82.0);
        assert_eq!(o.subject.sex(), crate::Sex::Female);
        // normalising and parsing again changes nothing
        let again = AssessmentInput::normalized(&o).parse().unwrap();
        assert_eq!(
            AssessmentInput::normalized(&again),
            AssessmentInput::normalized(&o)
        );
    }

    #[test]
    fn unknown_fields_and_values_are_refused() {
        assert!(serde_json::from_str::<AssessmentInput>(r#"{"options":{"foo":1}}"#).is_err());
        let e = serde_json::from_str::<AssessmentInput>(r#"{"options":{"integrator":"euler"}}"#)
            .unwrap_err();
        assert!(e.to_string().contains("rk4"), "{e}");
    }
}
