//! The subject's sex, as ISO 2631-5:2018 Annex C needs it: the reference male (82 kg) and reference female
//! (64 kg) have their own stress factor m_z, strength slope S_age and Weibull injury model.
//!
//! Serialises as `"male"` / `"female"` (the service's `subject.sex`, the CLI's `--sex`).

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Reference subject of the ISO 2631-5:2018 Annex C risk model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "lowercase")]
pub enum Sex {
    /// Reference male, 82 kg (the default, as in the standard's worked example).
    #[default]
    Male,
    /// Reference female, 64 kg.
    Female,
}

impl Sex {
    /// Every value, in the order of [`Sex::NAMES`].
    pub const ALL: [Sex; 2] = [Sex::Male, Sex::Female];
    /// The accepted spellings, exactly as [`FromStr`] and serde take them.
    pub const NAMES: [&'static str; 2] = ["male", "female"];

    /// `"male"` or `"female"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Sex::Male => "male",
            Sex::Female => "female",
        }
    }
}

impl fmt::Display for Sex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Error of [`Sex::from_str`]: the value given is not one of [`Sex::NAMES`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown sex {0:?}: expected \"male\" or \"female\"")]
pub struct UnknownSex(pub String);

impl FromStr for Sex {
    type Err = UnknownSex;

    /// Exactly `male` or `female` (lowercase, no surrounding spaces), the same spellings serde accepts.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Sex::ALL
            .into_iter()
            .find(|sex| sex.as_str() == s)
            .ok_or_else(|| UnknownSex(s.to_owned()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_exactly_the_two_names() {
        assert_eq!("male".parse::<Sex>(), Ok(Sex::Male));
        assert_eq!("female".parse::<Sex>(), Ok(Sex::Female));
        for bad in ["Male", " male", "f", "", "woman"] {
            let err = bad.parse::<Sex>().unwrap_err();
            assert_eq!(err, UnknownSex(bad.to_owned()));
            let msg = err.to_string();
            assert!(msg.contains(&format!("{bad:?}")), "{msg}");
            assert!(
                msg.contains("\"male\"") && msg.contains("\"female\""),
                "{msg}"
            );
        }
    }

    #[test]
    fn names_display_and_serde_agree() {
        assert_eq!(Sex::default(), Sex::Male);
        for (sex, name) in Sex::ALL.into_iter().zip(Sex::NAMES) {
            assert_eq!(sex.as_str(), name);
            assert_eq!(sex.to_string(), name);
            assert_eq!(serde_json::to_string(&sex).unwrap(), format!("\"{name}\""));
            assert_eq!(
                serde_json::from_str::<Sex>(&format!("\"{name}\"")).unwrap(),
                sex
            );
        }
        assert!(serde_json::from_str::<Sex>("\"Female\"").is_err());
    }
}
