//! `--channels` / `channels=`: what each channel of a WAV or raw file holds, in the file's order. Without
//! it a WAV file's channels 1–3 are x, y, z and any others are ignored with a warning (a fourth channel is
//! as often a tachometer as a floor sensor), and a raw file is x, y, z; with it a logger whose channels are
//! z, x, y, whose first channel is a tachometer, or which also records the floor and the head
//! (`x,y,z,floor_z,head_z`) is read without re-recording.

use crate::{Axis, Channel, Site};
use std::fmt;
use std::str::FromStr;

/// What one channel of the file holds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ChannelUse {
    /// A seat axis (before the axis map), `x`, `y`, `z` or `seat_x`, `seat_y`, `seat_z`.
    Seat(Axis),
    /// A floor or head channel (`floor_z`, …), read into the recording's extra channels.
    Extra(Channel),
    /// `-`: a channel that holds nothing of ours.
    Unused,
}

/// One [`ChannelUse`] per channel of the file, holding each seat axis exactly once and no extra twice.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WavChannels(Vec<ChannelUse>);

/// Why a channel list is refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum WavChannelsError {
    #[error(
        "channel {position} is {name:?}: expected x, y, z (or seat_x, seat_y, seat_z), floor_x, \
         floor_y, floor_z, head_x, head_y, head_z, or - for an unused channel"
    )]
    UnknownName { position: usize, name: String },
    #[error("{name} is named twice (channels {first} and {second})")]
    Twice {
        name: String,
        first: usize,
        second: usize,
    },
    #[error("no channel is named {0}: x, y and z are each needed once")]
    Missing(Axis),
}

impl WavChannels {
    /// Channels in the file's order.
    pub fn uses(&self) -> &[ChannelUse] {
        &self.0
    }

    /// The floor and head channels named, with the file channel (0-based) holding each.
    pub fn extras(&self) -> Vec<(Channel, usize)> {
        self.0
            .iter()
            .enumerate()
            .filter_map(|(i, u)| match u {
                ChannelUse::Extra(c) => Some((*c, i)),
                _ => None,
            })
            .collect()
    }

    /// The file channel (0-based) that holds seat `axis`.
    pub fn index_of(&self, axis: Axis) -> usize {
        self.0
            .iter()
            .position(|u| *u == ChannelUse::Seat(axis))
            // A constructed list holds every axis; 0 is never reached.
            .unwrap_or(0)
    }
}

fn use_of(name: &str) -> Option<ChannelUse> {
    if name == "-" {
        return Some(ChannelUse::Unused);
    }
    let channel = Channel::parse(name)?;
    Some(match channel.site {
        Site::Seat => ChannelUse::Seat(channel.axis),
        _ => ChannelUse::Extra(channel),
    })
}

impl FromStr for WavChannels {
    type Err = WavChannelsError;

    /// `z,x,y` or `seat_x, seat_y, seat_z, -, floor_z` (case-insensitive, spaces ignored).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let mut uses = Vec::new();
        for (i, raw) in s.split(',').enumerate() {
            let name = raw.trim().to_ascii_lowercase();
            let u = use_of(&name).ok_or_else(|| WavChannelsError::UnknownName {
                position: i + 1,
                name: raw.trim().to_owned(),
            })?;
            if u != ChannelUse::Unused
                && let Some(first) = uses.iter().position(|v| *v == u)
            {
                return Err(WavChannelsError::Twice {
                    name: name_of(&u),
                    first: first + 1,
                    second: i + 1,
                });
            }
            uses.push(u);
        }
        for axis in Axis::ALL {
            if !uses.contains(&ChannelUse::Seat(axis)) {
                return Err(WavChannelsError::Missing(axis));
            }
        }
        Ok(Self(uses))
    }
}

fn name_of(u: &ChannelUse) -> String {
    match u {
        ChannelUse::Seat(a) => a.to_string(),
        ChannelUse::Extra(c) => c.name(),
        ChannelUse::Unused => "-".to_owned(),
    }
}

impl fmt::Display for WavChannels {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<String> = self.0.iter().map(name_of).collect();
        f.write_str(&names.join(","))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_names_each_axis_once_in_the_files_order() {
        let c: WavChannels = "Z, seat_x ,-,y,floor_z".parse().unwrap();
        assert_eq!(c.index_of(Axis::X), 1);
        assert_eq!(c.index_of(Axis::Y), 3);
        assert_eq!(c.index_of(Axis::Z), 0);
        assert_eq!(c.uses()[2], ChannelUse::Unused);
        assert_eq!(
            c.uses()[4],
            ChannelUse::Extra(Channel::new(Site::Floor, Axis::Z))
        );
        assert_eq!(c.to_string(), "z,x,-,y,floor_z");
    }

    #[test]
    fn bad_lists_say_what_is_wrong() {
        assert_eq!(
            "x,y".parse::<WavChannels>(),
            Err(WavChannelsError::Missing(Axis::Z))
        );
        assert_eq!(
            "x,y,z,seat_y".parse::<WavChannels>(),
            Err(WavChannelsError::Twice {
                name: "y".into(),
                first: 2,
                second: 4
            })
        );
        assert!(matches!(
            "x,y,z,tacho".parse::<WavChannels>(),
            Err(WavChannelsError::UnknownName { position: 4, .. })
        ));
        assert!("x,-,-,y,z".parse::<WavChannels>().is_ok());
    }
}
