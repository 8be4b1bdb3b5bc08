//! The operator's profile as an assessment sees it: which subject and exposure fields it gives, where each
//! figure of a report came from (`subject.source.{field}`), and which stored figures the profile no longer
//! gives.
//!
//! A request names what it knows; the recording's operator fills what it leaves out; the documented
//! defaults fill the rest. With birth year y_b, exposure start year y_s, retirement age a_r and the
//! measurement's year y_m:
//! - age_years = y_m − y_b (needs y_b and y_m);
//! - age_start_years = y_s − y_b (needs y_b and y_s);
//! - exposure_years n = a_r − (y_s − y_b) (needs y_b and y_s).

use crate::options::AssessmentInput;
use crate::report::ExposureSection;
use crate::sex::Sex;
use serde::{Deserialize, Serialize};

/// Where one figure of the subject or exposure came from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// The assessment request (or the CLI flag) named it.
    Request,
    /// The recording's operator's profile gave it.
    Operator,
    /// Nothing named it: the documented default.
    #[default]
    Default,
}

/// Where each subject and exposure figure of an assessment came from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SubjectSources {
    pub sex: Source,
    pub body_mass_kg: Source,
    pub age_years: Source,
    pub age_start_years: Source,
    pub exposure_years: Source,
    pub days_per_year: Source,
}

impl SubjectSources {
    /// `request` for every field the input names, `default` for the others.
    pub fn of_request(input: &AssessmentInput) -> Self {
        let given = |present: bool| {
            if present {
                Source::Request
            } else {
                Source::Default
            }
        };
        let (e, s) = (&input.exposure, &input.subject);
        Self {
            sex: given(s.sex.is_some()),
            body_mass_kg: given(s.body_mass_kg.is_some()),
            age_years: given(s.age_years.is_some()),
            age_start_years: given(e.age_start_years.is_some()),
            exposure_years: given(e.exposure_years.is_some()),
            days_per_year: given(e.days_per_year.is_some()),
        }
    }

    /// Whether the field of this name (`body_mass_kg`, `age_years`, …) came from the operator's profile.
    pub fn names_operator(&self, field: &str) -> bool {
        Field::ALL
            .into_iter()
            .any(|f| f.name() == field && f.source(self) == Source::Operator)
    }

    /// The fields whose figure the request did not name.
    fn not_requested(&self) -> impl Iterator<Item = Field> + '_ {
        Field::ALL
            .into_iter()
            .filter(|f| f.source(self) != Source::Request)
    }
}

/// What an operator's profile says of the person (every field optional but the two with defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile {
    pub sex: Option<Sex>,
    pub body_mass_kg: Option<f64>,
    pub birth_year: Option<i32>,
    pub exposure_start_year: Option<i32>,
    pub retirement_age: u32,
    pub days_per_year: u32,
}

/// The figures a profile gives for a measurement in `measured_year` (None: undated).
#[derive(Clone, Copy, Debug, PartialEq)]
struct ProfileFigures {
    sex: Option<Sex>,
    body_mass_kg: Option<f64>,
    age_years: Option<f64>,
    age_start_years: Option<f64>,
    exposure_years: Option<f64>,
    days_per_year: f64,
}

impl Profile {
    fn figures(&self, measured_year: Option<i32>) -> ProfileFigures {
        let age_start = self
            .birth_year
            .zip(self.exposure_start_year)
            .map(|(born, start)| f64::from(start - born));
        ProfileFigures {
            sex: self.sex,
            body_mass_kg: self.body_mass_kg,
            age_years: self
                .birth_year
                .zip(measured_year)
                .map(|(born, year)| f64::from(year - born)),
            age_start_years: age_start,
            exposure_years: age_start.map(|b| f64::from(self.retirement_age) - b),
            days_per_year: f64::from(self.days_per_year),
        }
    }

    /// `input` with every field it leaves out that the profile gives filled in, and the sources recorded.
    /// The result may not parse (an age before the exposure began, a retirement before it): the parser
    /// names the field, as for a request.
    pub fn fill(&self, input: &AssessmentInput, measured_year: Option<i32>) -> AssessmentInput {
        let p = self.figures(measured_year);
        let mut sources = SubjectSources::of_request(input);
        let mut out = input.clone();
        fn take<T: Copy>(slot: &mut Option<T>, from: Option<T>, source: &mut Source) {
            if slot.is_none()
                && let Some(v) = from
            {
                *slot = Some(v);
                *source = Source::Operator;
            }
        }
        let (e, s) = (&mut out.exposure, &mut out.subject);
        take(&mut s.sex, p.sex, &mut sources.sex);
        take(
            &mut s.body_mass_kg,
            p.body_mass_kg,
            &mut sources.body_mass_kg,
        );
        take(&mut s.age_years, p.age_years, &mut sources.age_years);
        take(
            &mut e.age_start_years,
            p.age_start_years,
            &mut sources.age_start_years,
        );
        take(
            &mut e.exposure_years,
            p.exposure_years,
            &mut sources.exposure_years,
        );
        take(
            &mut e.days_per_year,
            Some(p.days_per_year),
            &mut sources.days_per_year,
        );
        out.source = Some(sources);
        out
    }

    /// The fields of a stored assessment (its report's `exposure` and `subject.source`) that were not
    /// requested and whose figure this profile would now give otherwise: re-assessing would change them.
    pub fn mismatches(
        &self,
        exposure: &ExposureSection,
        sources: &SubjectSources,
        measured_year: Option<i32>,
    ) -> Vec<&'static str> {
        let now = self.fill(&AssessmentInput::default(), measured_year);
        let Ok(options) = now.parse() else {
            // The profile no longer gives a valid subject: every derived figure is in question.
            return sources.not_requested().map(Field::name).collect();
        };
        let now = ExposureSection::new(&options.exposure, &options.subject);
        sources
            .not_requested()
            .filter(|f| !f.same(exposure, &now))
            .map(Field::name)
            .collect()
    }
}

/// One of the six fields a profile can give.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Field {
    Sex,
    BodyMass,
    Age,
    AgeStart,
    ExposureYears,
    DaysPerYear,
}

impl Field {
    const ALL: [Self; 6] = [
        Self::Sex,
        Self::BodyMass,
        Self::Age,
        Self::AgeStart,
        Self::ExposureYears,
        Self::DaysPerYear,
    ];

    fn name(self) -> &'static str {
        match self {
            Self::Sex => "sex",
            Self::BodyMass => "body_mass_kg",
            Self::Age => "age_years",
            Self::AgeStart => "age_start_years",
            Self::ExposureYears => "exposure_years",
            Self::DaysPerYear => "days_per_year",
        }
    }

    fn source(self, s: &SubjectSources) -> Source {
        match self {
            Self::Sex => s.sex,
            Self::BodyMass => s.body_mass_kg,
            Self::Age => s.age_years,
            Self::AgeStart => s.age_start_years,
            Self::ExposureYears => s.exposure_years,
            Self::DaysPerYear => s.days_per_year,
        }
    }

    fn same(self, a: &ExposureSection, b: &ExposureSection) -> bool {
        match self {
            Self::Sex => a.sex == b.sex,
            Self::BodyMass => a.body_mass_kg == b.body_mass_kg,
            Self::Age => a.age_years == b.age_years,
            Self::AgeStart => a.age_start_years == b.age_start_years,
            Self::ExposureYears => a.exposure_years == b.exposure_years,
            Self::DaysPerYear => a.days_per_year == b.days_per_year,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exposure::SubjectInput;

    fn her() -> Profile {
        Profile {
            sex: Some(Sex::Female),
            body_mass_kg: Some(64.0),
            birth_year: Some(1980),
            exposure_start_year: Some(2000),
            retirement_age: 65,
            days_per_year: 220,
        }
    }

    #[test]
    fn the_profile_fills_what_the_request_leaves_out() {
        let filled = her().fill(&AssessmentInput::default(), Some(2026));
        let o = filled.parse().unwrap();
        // 2026 − 1980, 2000 − 1980, 65 − 20: the operator.
        assert_eq!(o.subject.age_years(), 46.0);
        assert_eq!(o.exposure.age_start_years(), 20.0);
        assert_eq!(o.exposure.exposure_years(), 45);
        assert_eq!(o.exposure.days_per_year(), 220.0);
        assert_eq!(o.subject.body_mass().kg(), 64.0);
        assert_eq!(o.subject.sex(), Sex::Female);
        let s = filled.source.unwrap();
        assert!(
            [
                s.sex,
                s.body_mass_kg,
                s.age_years,
                s.age_start_years,
                s.exposure_years,
                s.days_per_year
            ]
            .iter()
            .all(|&x| x == Source::Operator)
        );
    }

    #[test]
    fn the_request_wins_and_missing_profile_fields_default() {
        let input = AssessmentInput {
            subject: SubjectInput {
                body_mass_kg: Some(90.0),
                ..SubjectInput::default()
            },
            ..AssessmentInput::default()
        };
        let p = Profile {
            birth_year: None,
            ..her()
        };
        let filled = p.fill(&input, Some(2026));
        let s = filled.source.unwrap();
        assert_eq!(s.body_mass_kg, Source::Request);
        assert_eq!(s.sex, Source::Operator);
        // No birth year: no age, no age at start, no working life from the profile.
        assert_eq!(
            (s.age_years, s.age_start_years, s.exposure_years),
            (Source::Default, Source::Default, Source::Default)
        );
        let o = filled.parse().unwrap();
        assert_eq!(o.subject.body_mass().kg(), 90.0);
        assert_eq!(o.subject.age_years(), 65.0);
    }

    #[test]
    fn an_undated_measurement_takes_no_age_from_the_profile() {
        let filled = her().fill(&AssessmentInput::default(), None);
        assert_eq!(filled.source.unwrap().age_years, Source::Default);
        // age_start 20 + n 45 = 65, the default age.
        assert_eq!(filled.parse().unwrap().subject.age_years(), 65.0);
    }

    #[test]
    fn a_changed_profile_names_the_fields_it_would_change() {
        let filled = her().fill(&AssessmentInput::default(), Some(2026));
        let o = filled.parse().unwrap();
        let stored = ExposureSection::new(&o.exposure, &o.subject);
        let sources = filled.source.unwrap();
        assert!(her().mismatches(&stored, &sources, Some(2026)).is_empty());
        let heavier = Profile {
            body_mass_kg: Some(70.0),
            birth_year: Some(1979),
            ..her()
        };
        // A birth year moves the age, the age at start and the exposure years with it.
        assert_eq!(
            heavier.mismatches(&stored, &sources, Some(2026)),
            vec![
                "body_mass_kg",
                "age_years",
                "age_start_years",
                "exposure_years"
            ]
        );
        // A field the request named is the request's, whatever the profile says now.
        let requested = SubjectSources {
            body_mass_kg: Source::Request,
            ..sources
        };
        assert!(
            !heavier
                .mismatches(&stored, &requested, Some(2026))
                .contains(&"body_mass_kg")
        );
    }
}
