//! Mapping of a sensor's axes onto ISO 2631-1 basicentric seat axes (x fore-aft, y lateral, z up).

use crate::Axis;
use serde::{Deserialize, Serialize};

/// For each ISO axis, the source axis it is read from and whether its sign is flipped.
///
/// Written `x=-y,y=x,z=z`: ISO x is minus the sensor's y, and so on. Every source axis is used exactly
/// once, so the map is a signed permutation; the default is the identity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct AxisMap {
    /// `source[iso.index()] = (source axis, negate)`.
    source: [(Axis, bool); 3],
}

impl Default for AxisMap {
    fn default() -> Self {
        Self {
            source: [(Axis::X, false), (Axis::Y, false), (Axis::Z, false)],
        }
    }
}

impl AxisMap {
    /// The source axis and sign that ISO axis `iso` is taken from.
    pub fn source(&self, iso: Axis) -> (Axis, bool) {
        self.source[iso.index()]
    }

    pub fn is_identity(&self) -> bool {
        *self == Self::default()
    }
}

/// Why an axis map string is not a signed permutation of x, y, z.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("invalid axis map {text:?}: {reason} (expected e.g. \"x=-y,y=x,z=z\")")]
pub struct AxisMapError {
    pub text: String,
    pub reason: &'static str,
}

fn axis_of(s: &str) -> Option<Axis> {
    match s.trim() {
        "x" | "X" => Some(Axis::X),
        "y" | "Y" => Some(Axis::Y),
        "z" | "Z" => Some(Axis::Z),
        _ => None,
    }
}

impl std::str::FromStr for AxisMap {
    type Err = AxisMapError;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let err = |reason| AxisMapError {
            text: text.to_string(),
            reason,
        };
        let mut source: [Option<(Axis, bool)>; 3] = [None; 3];
        for part in text.split(',').filter(|p| !p.trim().is_empty()) {
            let (iso, src) = part
                .split_once('=')
                .ok_or_else(|| err("each part is ISO=±source"))?;
            let iso = axis_of(iso).ok_or_else(|| err("ISO axis must be x, y or z"))?;
            let src = src.trim();
            let (negate, src) = match src.strip_prefix('-') {
                Some(rest) => (true, rest),
                None => (false, src.strip_prefix('+').unwrap_or(src)),
            };
            let src = axis_of(src).ok_or_else(|| err("source axis must be x, y or z"))?;
            if source[iso.index()].replace((src, negate)).is_some() {
                return Err(err("an ISO axis is given twice"));
            }
        }
        // Axes not mentioned map to themselves.
        let mut resolved = [(Axis::X, false); 3];
        for iso in Axis::ALL {
            resolved[iso.index()] = source[iso.index()].unwrap_or((iso, false));
        }
        let mut used = [false; 3];
        for (src, _) in resolved {
            if std::mem::replace(&mut used[src.index()], true) {
                return Err(err("a source axis is used twice"));
            }
        }
        Ok(Self { source: resolved })
    }
}

impl std::fmt::Display for AxisMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, iso) in Axis::ALL.into_iter().enumerate() {
            let (src, negate) = self.source(iso);
            if i > 0 {
                f.write_str(",")?;
            }
            write!(f, "{iso}={}{src}", if negate { "-" } else { "" })?;
        }
        Ok(())
    }
}

impl TryFrom<String> for AxisMap {
    type Error = AxisMapError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<AxisMap> for String {
    fn from(m: AxisMap) -> String {
        m.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_signed_permutations() {
        let m: AxisMap = "x=-y,y=x,z=z".parse().unwrap();
        assert_eq!(m.source(Axis::X), (Axis::Y, true));
        assert_eq!(m.source(Axis::Y), (Axis::X, false));
        assert_eq!(m.source(Axis::Z), (Axis::Z, false));
        assert_eq!(m.to_string(), "x=-y,y=x,z=z");
        assert!("".parse::<AxisMap>().unwrap().is_identity());
        assert_eq!(
            "z=-z".parse::<AxisMap>().unwrap().source(Axis::Z),
            (Axis::Z, true)
        );
        assert!("x=y".parse::<AxisMap>().is_err(), "y used twice");
        assert!("x=q".parse::<AxisMap>().is_err());
        assert!("x=y,x=z".parse::<AxisMap>().is_err());
    }
}
