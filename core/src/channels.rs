//! Channels measured besides the seat pad: the floor (chassis) under the seat and the operator's head.
//!
//! A field measurement often records the floor as well as the seat (for the seat's isolation, ISO 10326-1)
//! and sometimes the head (to check the model against the person). They share the seat's units, sign
//! mapping and rate, so a recording holds them as extra columns of the same length.

use crate::Axis;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Where an accelerometer sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "lowercase")]
pub enum Site {
    /// The seat pad (the signal every assessment reads).
    Seat,
    /// The floor or chassis under the seat: the seat's input.
    Floor,
    /// The operator's head (a bite bar or a helmet-mounted sensor).
    Head,
}

impl Site {
    pub fn name(self) -> &'static str {
        match self {
            Site::Seat => "seat",
            Site::Floor => "floor",
            Site::Head => "head",
        }
    }
}

/// One measured axis at one site; the CSV column, JSON object and WAV/raw channel-list name is
/// `floor_z`, `head_x`, … (`x`, `y`, `z` alone are the seat's).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Channel {
    pub site: Site,
    pub axis: Axis,
}

impl Channel {
    /// The six extra channels in the documented order (floor x, y, z, then head x, y, z): the order
    /// of WAV and raw channels when no list is given, and of stored samples.
    pub const EXTRA: [Channel; 6] = [
        Channel::new(Site::Floor, Axis::X),
        Channel::new(Site::Floor, Axis::Y),
        Channel::new(Site::Floor, Axis::Z),
        Channel::new(Site::Head, Axis::X),
        Channel::new(Site::Head, Axis::Y),
        Channel::new(Site::Head, Axis::Z),
    ];

    pub const fn new(site: Site, axis: Axis) -> Self {
        Self { site, axis }
    }

    /// `floor_z`, `head_x`; a seat channel is its bare axis letter.
    pub fn name(self) -> String {
        match self.site {
            Site::Seat => self.axis.name().to_owned(),
            site => format!("{}_{}", site.name(), self.axis.name()),
        }
    }

    /// Position among [`Channel::EXTRA`] (`None` for a seat channel).
    pub fn extra_index(self) -> Option<usize> {
        Self::EXTRA.iter().position(|c| *c == self)
    }

    /// `floor_z`, `head_x` (case-insensitive); also `seat_x` and a bare `x` for the seat.
    pub fn parse(name: &str) -> Option<Self> {
        let name = name.trim().to_ascii_lowercase();
        let axis = |s: &str| match s {
            "x" => Some(Axis::X),
            "y" => Some(Axis::Y),
            "z" => Some(Axis::Z),
            _ => None,
        };
        if let Some(a) = axis(&name) {
            return Some(Self::new(Site::Seat, a));
        }
        let (site, rest) = name.split_once('_')?;
        let site = match site {
            "seat" => Site::Seat,
            "floor" => Site::Floor,
            "head" => Site::Head,
            _ => return None,
        };
        Some(Self::new(site, axis(rest)?))
    }
}

impl fmt::Display for Channel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// A list of extra channels, in [`Channel::EXTRA`] order, as a store or a summary names them:
/// `"floor_z,head_z"` (empty for none).
pub fn names(channels: &[Channel]) -> String {
    channels
        .iter()
        .map(|c| c.name())
        .collect::<Vec<_>>()
        .join(",")
}

/// Parses [`names`]' output; `None` on any name that is not an extra channel or on a repeat.
pub fn parse_names(text: &str) -> Option<Vec<Channel>> {
    if text.trim().is_empty() {
        return Some(Vec::new());
    }
    let mut out: Vec<Channel> = Vec::new();
    for part in text.split(',') {
        let c = Channel::parse(part)?;
        if c.site == Site::Seat || out.contains(&c) {
            return None;
        }
        out.push(c);
    }
    out.sort_by_key(|c| c.extra_index());
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_in_the_documented_order() {
        for c in Channel::EXTRA {
            assert_eq!(Channel::parse(&c.name()), Some(c));
        }
        assert_eq!(
            Channel::parse("Seat_Z"),
            Some(Channel::new(Site::Seat, Axis::Z))
        );
        assert_eq!(Channel::parse("floor"), None);
        assert_eq!(Channel::parse("hand_z"), None);
        let list = parse_names("head_z, floor_z").unwrap();
        assert_eq!(names(&list), "floor_z,head_z");
        assert_eq!(parse_names(""), Some(vec![]));
        assert_eq!(parse_names("floor_z,floor_z"), None);
        assert_eq!(parse_names("x"), None);
    }
}
