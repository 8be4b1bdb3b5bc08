//! Acceleration units of a source file and the hints in column names that reveal them.

use super::error::{IngestError, IngestErrorKind};
use crate::G_MS2;
use crate::Warning;
use serde::{Deserialize, Serialize};

/// Units of the acceleration values in a file; everything downstream is m/s².
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub enum Units {
    /// m/s², written `m/s^2` in machine-readable text (also accepted as `m/s2`, `m/s²`, `ms2`).
    #[serde(rename = "m/s^2", alias = "m/s2", alias = "m/s²", alias = "ms2")]
    Ms2,
    /// Standard gravity, g = 9.80665 m/s².
    #[serde(rename = "g")]
    G,
    /// Milli-g, 9.80665e-3 m/s².
    #[serde(rename = "mg")]
    Mg,
}

impl Units {
    /// Factor that turns a value in these units into m/s² (g = 9.80665 m/s², ISO 80000-3).
    pub fn to_ms2(self) -> f64 {
        match self {
            Self::Ms2 => 1.0,
            Self::G => G_MS2,
            Self::Mg => G_MS2 * 1e-3,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Self::Ms2 => "m/s^2",
            Self::G => "g",
            Self::Mg => "mg",
        }
    }

    /// Reads a unit written in a header, a bracket or a JSON field; `None` when it is no acceleration unit.
    pub fn parse_loose(text: &str) -> Option<Self> {
        let t: String = text
            .trim()
            .chars()
            .filter(|c| !c.is_whitespace() && *c != '·' && *c != '*')
            .flat_map(char::to_lowercase)
            .collect();
        match t.as_str() {
            "m/s2" | "m/s²" | "ms2" | "m/s^2" | "ms-2" | "ms^-2" | "m/sec2" | "m/sec^2"
            | "mps2" | "m_s2" | "m/ss" | "ms⁻²" => Some(Self::Ms2),
            "g" | "gn" | "g0" => Some(Self::G),
            "mg" | "milli-g" | "millig" => Some(Self::Mg),
            _ => None,
        }
    }
}

impl std::fmt::Display for Units {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Error of [`Units::from_str`](std::str::FromStr).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown units {0:?}: expected \"m/s^2\" (or \"m/s2\"), \"g\" or \"mg\"")]
pub struct UnknownUnits(pub String);

impl std::str::FromStr for Units {
    type Err = UnknownUnits;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse_loose(s).ok_or_else(|| UnknownUnits(s.to_string()))
    }
}

/// The unit a column name announces: `X [m/s²]`, `z (g)`, `ax_m_s2`, `x_g`, `accel_z_mg`, `az_ms2`.
pub fn hint_from_column_name(name: &str) -> Option<Units> {
    // Bracketed text wins: "X [m/s²]", "Z (g)".
    for (open, close) in [('[', ']'), ('(', ')'), ('{', '}')] {
        if let Some(start) = name.find(open)
            && let Some(len) = name[start + open.len_utf8()..].find(close)
        {
            let inner = &name[start + open.len_utf8()..start + open.len_utf8() + len];
            if let Some(u) = Units::parse_loose(inner) {
                return Some(u);
            }
        }
    }
    let lower = name.to_lowercase();
    let tokens: Vec<&str> = lower
        .split(|c: char| !(c.is_alphanumeric() || c == '²'))
        .filter(|t| !t.is_empty())
        .collect();
    match tokens.as_slice() {
        [.., "m", "s2" | "s²"] | [.., "m", "s", "2"] => Some(Units::Ms2),
        [_, .., last] => match *last {
            "ms2" | "mps2" | "ms²" => Some(Units::Ms2),
            "g" => Some(Units::G),
            "mg" => Some(Units::Mg),
            _ => None,
        },
        _ => None,
    }
}

/// Where a file names its units (the place a conflict's problem points at).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FileUnits {
    pub units: Units,
    /// How the message names the place: "the header", "a # comment", "the JSON body's \"units\"".
    pub place: &'static str,
    pub line: Option<u64>,
    pub column: Option<u64>,
    pub field: Option<String>,
}

/// The units the samples are read in, and what the report says of them.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct UnitsChoice {
    pub units: Units,
    /// Nothing in the file or the request named the units (m/s² assumed).
    pub assumed: bool,
    /// The request's units won over the file's (`units_override`).
    pub overridden: Option<Warning>,
}

/// The request's units, else the file's, else m/s² assumed. A request that contradicts the file is refused
/// where the file says otherwise, unless `override_file` (then the request's units are read, with a
/// `units_overridden` warning): a g file read as m/s² is a dose 9.8 times too small.
pub(crate) fn choose(
    requested: Option<Units>,
    file: Option<FileUnits>,
    override_file: bool,
) -> Result<UnitsChoice, IngestError> {
    let named = |units| UnitsChoice {
        units,
        assumed: false,
        overridden: None,
    };
    match (requested, file) {
        (Some(r), Some(f)) if r != f.units => {
            let said = format!("the request says {r} but {} says {}", f.place, f.units);
            if !override_file {
                let mut e = IngestError::new(
                    IngestErrorKind::UnitsConflict,
                    format!(
                        "units conflict: {said}; drop the request's units to read the file's, or send \
                         units_override=true (CLI --units-override) to read the samples in {r} anyway"
                    ),
                );
                e.line = f.line;
                e.column = f.column;
                e.field = f.field;
                return Err(e);
            }
            Ok(UnitsChoice {
                units: r,
                assumed: false,
                overridden: Some(Warning::new(
                    "units_overridden",
                    format!("{said}; the samples were read in {r}, as units_override asked"),
                )),
            })
        }
        (Some(r), _) => Ok(named(r)),
        (None, Some(f)) => Ok(named(f.units)),
        (None, None) => Ok(UnitsChoice {
            units: Units::Ms2,
            assumed: true,
            overridden: None,
        }),
    }
}

/// The unit a `#` comment announces: `units=g`, `units: m/s2`, `unit = mg`.
pub fn hint_from_comment(comment: &str) -> Option<Units> {
    let lower = comment.to_lowercase();
    let at = lower.find("unit")?;
    let rest = &lower[at..];
    let rest = rest.trim_start_matches(|c: char| c.is_alphabetic());
    let rest = rest.trim_start().strip_prefix(['=', ':'])?.trim_start();
    let value: String = rest
        .chars()
        .take_while(|c| !matches!(c, ';' | ',' | ' ' | '\t'))
        .collect();
    Units::parse_loose(&value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_header_hints() {
        assert_eq!(hint_from_column_name("X [m/s²]"), Some(Units::Ms2));
        assert_eq!(hint_from_column_name("ax_m_s2"), Some(Units::Ms2));
        assert_eq!(hint_from_column_name("x_g"), Some(Units::G));
        assert_eq!(hint_from_column_name("z (g)"), Some(Units::G));
        assert_eq!(hint_from_column_name("accel_z_mg"), Some(Units::Mg));
        assert_eq!(hint_from_column_name("az_ms2"), Some(Units::Ms2));
        assert_eq!(hint_from_column_name("S_SeatBot_Accel_WR_X_CAL"), None);
        assert_eq!(hint_from_column_name("x"), None);
        assert_eq!(hint_from_column_name("g"), None);
    }

    #[test]
    fn reads_comment_hints_and_names() {
        assert_eq!(
            hint_from_comment(" device=example; units=g; axes: x=fore-aft"),
            Some(Units::G)
        );
        assert_eq!("m/s²".parse::<Units>(), Ok(Units::Ms2));
        assert_eq!("ms2".parse::<Units>(), Ok(Units::Ms2));
        assert_eq!("mg".parse::<Units>(), Ok(Units::Mg));
        assert!("furlong".parse::<Units>().is_err());
        assert_eq!(serde_json::to_string(&Units::Ms2).unwrap(), "\"m/s^2\"");
        assert_eq!(
            serde_json::from_str::<Units>("\"m/s²\"").unwrap(),
            Units::Ms2
        );
        assert!((Units::Mg.to_ms2() - 0.00980665).abs() < 1e-15);
    }
}
