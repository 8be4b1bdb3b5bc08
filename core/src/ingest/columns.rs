//! Which header columns hold time and the x, y, z accelerations.

use super::units::{Units, hint_from_column_name};
use crate::{Axis, Channel, Site};

/// What a column name says about its content.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnRole {
    Time,
    /// An acceleration axis; `score` prefers `accel_x` over a bare `x` when both exist.
    Accel {
        axis: Axis,
        score: u8,
    },
    /// A floor or head channel (`floor_z`, `chassis_z`, `head_x`).
    Extra(Channel),
    Other,
}

/// Lower-case alphanumeric tokens of a name with bracketed unit text removed: `X [m/s²]` → `["x"]`.
fn tokens(name: &str) -> Vec<String> {
    let mut cleaned = String::with_capacity(name.len());
    let mut depth = 0u32;
    for c in name.chars() {
        match c {
            '[' | '(' | '{' => depth += 1,
            ']' | ')' | '}' => depth = depth.saturating_sub(1),
            _ if depth == 0 => cleaned.push(c),
            _ => {}
        }
    }
    // Split camel case too: "AccX" → "acc", "x".
    let mut out = Vec::new();
    for raw in cleaned.split(|c: char| !c.is_alphanumeric()) {
        let mut cur = String::new();
        let mut prev_lower = false;
        for c in raw.chars() {
            if c.is_uppercase() && prev_lower && !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            prev_lower = c.is_lowercase() || c.is_ascii_digit();
            cur.extend(c.to_lowercase());
        }
        if !cur.is_empty() {
            out.push(cur);
        }
    }
    out
}

const TIME_WORDS: &[&str] = &[
    "t",
    "time",
    "timestamp",
    "zeit",
    "temps",
    "tiempo",
    "datetime",
    "date",
    "unix",
    "epoch",
    "ts",
    "seconds",
    "sec",
    "secs",
    "elapsed",
];
const NOT_ACCEL: &[&str] = &[
    "gyro",
    "gyr",
    "gyroscope",
    "mag",
    "magnetometer",
    "angular",
    "rot",
    "rotation",
    "deg",
    "temp",
    "temperature",
    "pressure",
    "battery",
    "quat",
    "euler",
    "roll",
    "pitch",
    "yaw",
    "orientation",
    "speed",
    "velocity",
    "vel",
    "lat",
    "lon",
    "gps",
    "heading",
];
const ACCEL_WORDS: &[&str] = &["acc", "accel", "acceleration", "accelerometer", "a", "lin"];
const UNIT_WORDS: &[&str] = &[
    "g", "mg", "m", "s2", "ms2", "mps2", "cal", "raw", "uncal", "s²",
];

fn axis_letter(t: &str) -> Option<Axis> {
    match t {
        "x" => Some(Axis::X),
        "y" => Some(Axis::Y),
        "z" => Some(Axis::Z),
        _ => None,
    }
}

/// An axis glued to an accel prefix: `ax`, `accx`, `accelz`, `xaccel`.
fn glued_axis(t: &str) -> Option<Axis> {
    for prefix in ["acceleration", "accel", "acc", "a"] {
        if let Some(rest) = t.strip_prefix(prefix)
            && let Some(axis) = axis_letter(rest)
        {
            return Some(axis);
        }
        if let Some(rest) = t.strip_suffix(prefix)
            && prefix != "a"
            && let Some(axis) = axis_letter(rest)
        {
            return Some(axis);
        }
    }
    None
}

/// Classifies one header name.
pub fn classify(name: &str) -> ColumnRole {
    let toks = tokens(name);
    if toks.iter().any(|t| NOT_ACCEL.contains(&t.as_str())) {
        return ColumnRole::Other;
    }
    if toks
        .iter()
        .any(|t| TIME_WORDS.contains(&t.as_str()) || t.contains("time"))
    {
        return ColumnRole::Time;
    }
    let has_accel_word = toks.iter().any(|t| ACCEL_WORDS.contains(&t.as_str()));
    let site = toks.iter().find_map(|t| match t.as_str() {
        "floor" | "chassis" => Some(Site::Floor),
        "head" => Some(Site::Head),
        _ => None,
    });
    // The axis is the last token that names one, ignoring trailing unit tokens ("x_g", "Accel_WR_X_CAL").
    for t in toks.iter().rev() {
        if let Some(axis) = glued_axis(t).or_else(|| axis_letter(t))
            && let Some(site) = site
        {
            return ColumnRole::Extra(Channel::new(site, axis));
        }
        if let Some(axis) = glued_axis(t) {
            return ColumnRole::Accel { axis, score: 2 };
        }
        if let Some(axis) = axis_letter(t) {
            let score = if has_accel_word { 2 } else { 1 };
            return ColumnRole::Accel { axis, score };
        }
        if !UNIT_WORDS.contains(&t.as_str()) {
            break;
        }
    }
    ColumnRole::Other
}

/// The columns chosen from a header, with what their names say about units.
#[derive(Clone, Debug, PartialEq)]
pub struct HeaderLayout {
    pub time: Option<usize>,
    /// Column index of source x, y, z.
    pub accel: [usize; 3],
    /// Column index of each extra channel present, by position in [`Channel::EXTRA`] (source axes).
    pub extras: [Option<usize>; 6],
    /// The unit all three acceleration columns agree on, if any announces one.
    pub units_hint: Option<Units>,
    /// The first acceleration column whose name announces it (where a conflict points).
    pub units_hint_column: Option<usize>,
    /// Whether the time column's name says milliseconds (`_ms`, `[ms]`, `millis`). Unix stamps are told
    /// apart by magnitude instead (ms ≥ 1e11, s ≥ 1e8), as `unix` names carry either.
    pub time_name_says_ms: bool,
}

/// Picks time and x, y, z columns from header names; `Err` lists what is missing.
pub fn layout_from_header(names: &[String]) -> Result<HeaderLayout, String> {
    let mut time = None;
    let mut best: [Option<(usize, u8)>; 3] = [None; 3];
    let mut extras: [Option<usize>; 6] = [None; 6];
    for (i, name) in names.iter().enumerate() {
        match classify(name) {
            ColumnRole::Extra(channel) => {
                if let Some(slot) = channel.extra_index().and_then(|k| extras.get_mut(k))
                    && slot.is_none()
                {
                    *slot = Some(i);
                }
            }
            ColumnRole::Time => {
                if time.is_none() {
                    time = Some(i);
                }
            }
            ColumnRole::Accel { axis, score } => {
                let slot = &mut best[axis.index()];
                if slot.is_none_or(|(_, s)| score > s) {
                    *slot = Some((i, score));
                }
            }
            ColumnRole::Other => {}
        }
    }
    let mut accel = [0usize; 3];
    let mut missing = Vec::new();
    for axis in Axis::ALL {
        match best[axis.index()] {
            Some((i, _)) => accel[axis.index()] = i,
            None => missing.push(axis.name()),
        }
    }
    if !missing.is_empty() {
        return Err(format!(
            "no column for axis {} among {:?} (expected names like x, ax, accel_x, X [m/s²])",
            missing.join(", "),
            names
        ));
    }
    let hints: Vec<Option<Units>> = accel
        .iter()
        .map(|&i| hint_from_column_name(&names[i]))
        .collect();
    let units_hint = match hints.as_slice() {
        [Some(a), Some(b), Some(c)] if a == b && b == c => Some(*a),
        [Some(a), None, None] | [None, Some(a), None] | [None, None, Some(a)] => Some(*a),
        _ => None,
    };
    let units_hint_column = units_hint.and_then(|_| {
        accel
            .iter()
            .zip(&hints)
            .filter(|(_, h)| h.is_some())
            .map(|(&i, _)| i)
            .min()
    });
    let time_name_says_ms = time.is_some_and(|i| {
        let toks = tokens(&names[i]);
        let lower = names[i].to_lowercase();
        toks.iter()
            .any(|t| t == "ms" || t == "millis" || t == "msec")
            || lower.contains("[ms]")
            || lower.contains("(ms)")
    });
    Ok(HeaderLayout {
        time,
        accel,
        extras,
        units_hint,
        units_hint_column,
        time_name_says_ms,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn finds_columns_in_the_example_layouts() {
        let l = layout_from_header(&names(&["time_s", "ax_m_s2", "ay_m_s2", "az_m_s2"])).unwrap();
        assert_eq!(
            (l.time, l.accel, l.units_hint),
            (Some(0), [1, 2, 3], Some(Units::Ms2))
        );
        let l = layout_from_header(&names(&["timestamp", "x_g", "y_g", "z_g"])).unwrap();
        assert_eq!(
            (l.time, l.accel, l.units_hint),
            (Some(0), [1, 2, 3], Some(Units::G))
        );
        let l = layout_from_header(&names(&[
            "S_SeatBot_Timestamp_Unix_CAL",
            "S_SeatBot_Accel_WR_X_CAL",
            "S_SeatBot_Accel_WR_Y_CAL",
            "S_SeatBot_Accel_WR_Z_CAL",
            "S_SeatBot_Gyro_X_CAL",
            "S_SeatBot_Gyro_Y_CAL",
            "S_SeatBot_Gyro_Z_CAL",
        ]))
        .unwrap();
        assert_eq!((l.time, l.accel, l.units_hint), (Some(0), [1, 2, 3], None));
        assert!(
            !l.time_name_says_ms,
            "unix: magnitude decides between s and ms"
        );
        let l =
            layout_from_header(&names(&["Zeit [s]", "X [m/s²]", "Y [m/s²]", "Z [m/s²]"])).unwrap();
        assert_eq!(
            (l.time, l.accel, l.units_hint),
            (Some(0), [1, 2, 3], Some(Units::Ms2))
        );
    }

    #[test]
    fn prefers_accel_columns_and_ignores_gyro() {
        let l =
            layout_from_header(&names(&["gyro_x", "x", "AccX", "AccY", "AccZ", "t_ms"])).unwrap();
        assert_eq!(l.accel, [2, 3, 4]);
        assert_eq!(l.time, Some(5));
        assert!(l.time_name_says_ms);
        assert!(layout_from_header(&names(&["a", "b", "c"])).is_err());
    }

    #[test]
    fn floor_and_head_columns_are_extra_channels_not_seat_axes() {
        let l = layout_from_header(&names(&[
            "t",
            "floor_z",
            "x",
            "y",
            "z",
            "head_z",
            "Chassis_X [g]",
            "head_x",
        ]))
        .unwrap();
        assert_eq!(l.accel, [2, 3, 4]);
        assert_eq!(l.extras, [Some(6), None, Some(1), Some(7), None, Some(5)]);
        // A floor channel alone is no seat.
        assert!(layout_from_header(&names(&["t", "floor_x", "floor_y", "floor_z"])).is_err());
    }
}
