//! The label of what an assessed recording stands for in the operator's day (`exposure.activity`:
//! "loader", "haul truck"). It names the activity in the day's table; it changes no figure.

use crate::exposure::ExposureError;
use serde::{Deserialize, Serialize};

/// 1 to [`ActivityLabel::MAX_CHARS`] characters, no control characters, no surrounding whitespace; valid once
/// constructed.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct ActivityLabel(String);

impl ActivityLabel {
    /// Long enough for "Komatsu HD785 haul truck, quarry B, night shift"; short enough for a table cell.
    pub const MAX_CHARS: usize = 100;

    pub fn new(label: &str) -> Result<Self, ExposureError> {
        let fail = |message: String| ExposureError {
            field: "activity",
            message,
        };
        let trimmed = label.trim();
        if trimmed.is_empty() {
            return Err(fail("must not be empty".into()));
        }
        let chars = trimmed.chars().count();
        if chars > Self::MAX_CHARS {
            return Err(fail(format!(
                "must be at most {} characters, got {chars}",
                Self::MAX_CHARS
            )));
        }
        if let Some((i, c)) = trimmed.chars().enumerate().find(|(_, c)| c.is_control()) {
            return Err(fail(format!(
                "must not contain control characters (U+{:04X} at character {})",
                u32::from(c),
                i + 1
            )));
        }
        Ok(Self(trimmed.to_owned()))
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl TryFrom<String> for ActivityLabel {
    type Error = ExposureError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        Self::new(&s)
    }
}

impl From<ActivityLabel> for String {
    fn from(a: ActivityLabel) -> Self {
        a.0
    }
}

impl std::fmt::Display for ActivityLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trims_and_keeps_a_label() {
        assert_eq!(
            ActivityLabel::new("  haul truck ").unwrap().as_str(),
            "haul truck"
        );
    }

    #[test]
    fn refuses_empty_long_and_control_characters() {
        assert_eq!(ActivityLabel::new("   ").unwrap_err().field, "activity");
        let long = "é".repeat(ActivityLabel::MAX_CHARS + 1);
        assert!(
            ActivityLabel::new(&long)
                .unwrap_err()
                .message
                .contains("at most 100")
        );
        assert!(ActivityLabel::new(&"é".repeat(ActivityLabel::MAX_CHARS)).is_ok());
        let e = ActivityLabel::new("a\u{1b}[31m").unwrap_err();
        assert!(e.message.contains("U+001B at character 2"), "{}", e.message);
    }
}
