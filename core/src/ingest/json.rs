//! Telematics JSON `{ "sample_rate_hz": f, "units": "m/s2"|"g"|"mg", "x": [..], "y": [..], "z": [..] }`,
//! optionally with `"floor": {"x": [..], "y": [..], "z": [..]}` and `"head": {..}` (any subset of axes).
//!
//! Deserialised straight into f32 vectors (no `serde_json::Value` tree); a shared cell records which
//! array element is being read, so an error names its path (`z[123]`) as well as serde_json's line and
//! column.

use super::error::{IngestError, IngestErrorKind};
use super::units::{FileUnits, Units, UnitsChoice, choose};
use super::{Columns, IngestOptions};
use crate::Channel;
use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::cell::RefCell;
use std::fmt;
use std::io::Read;

/// Path of the value being read: the array name and element index.
type Path = RefCell<Option<(&'static str, usize)>>;

struct AxisSeed<'a> {
    path: &'a Path,
    name: &'static str,
}

impl<'de> DeserializeSeed<'de> for AxisSeed<'_> {
    type Value = Vec<f32>;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for AxisSeed<'_> {
    type Value = Vec<f32>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an array of numbers for axis {}", self.name)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1 << 24));
        loop {
            *self.path.borrow_mut() = Some((self.name, out.len()));
            match seq.next_element::<f64>()? {
                Some(v) => {
                    let s = v as f32;
                    if !s.is_finite() {
                        return Err(de::Error::custom(format!("not a finite f32 number: {v}")));
                    }
                    out.push(s);
                }
                None => break,
            }
        }
        *self.path.borrow_mut() = None;
        Ok(out)
    }
}

#[derive(Default)]
struct Body {
    rate: Option<f64>,
    units: Option<String>,
    axes: [Option<Vec<f32>>; 3],
    /// By position in [`Channel::EXTRA`].
    extras: [Option<Vec<f32>>; 6],
}

/// A `floor` or `head` object: any of `x`, `y`, `z`.
struct SiteSeed<'a> {
    path: &'a Path,
    /// Array names for the error paths, `floor.x` …, in x, y, z order.
    names: [&'static str; 3],
}

impl<'de> DeserializeSeed<'de> for SiteSeed<'_> {
    type Value = [Option<Vec<f32>>; 3];
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for SiteSeed<'_> {
    type Value = [Option<Vec<f32>>; 3];
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an object with any of x, y, z arrays")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut out: [Option<Vec<f32>>; 3] = Default::default();
        while let Some(key) = map.next_key::<String>()? {
            let i = match key.as_str() {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                _ => {
                    map.next_value::<IgnoredAny>()?;
                    continue;
                }
            };
            let seed = AxisSeed {
                path: self.path,
                name: self.names[i],
            };
            out[i] = Some(map.next_value_seed(seed)?);
        }
        Ok(out)
    }
}

struct BodySeed<'a> {
    path: &'a Path,
}

impl<'de> DeserializeSeed<'de> for BodySeed<'_> {
    type Value = Body;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for BodySeed<'_> {
    type Value = Body;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an object with sample_rate_hz, units, x, y, z")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut body = Body::default();
        while let Some(key) = map.next_key::<String>()? {
            let axis = match key.as_str() {
                "x" => Some((0, "x")),
                "y" => Some((1, "y")),
                "z" => Some((2, "z")),
                _ => None,
            };
            if let Some((i, name)) = axis {
                let seed = AxisSeed {
                    path: self.path,
                    name,
                };
                let v = map.next_value_seed(seed)?;
                if let Some(slot) = body.axes.get_mut(i) {
                    *slot = Some(v);
                }
                continue;
            }
            let site = match key.as_str() {
                "floor" => Some((0, ["floor.x", "floor.y", "floor.z"])),
                "head" => Some((3, ["head.x", "head.y", "head.z"])),
                _ => None,
            };
            if let Some((first, names)) = site {
                let got = map.next_value_seed(SiteSeed {
                    path: self.path,
                    names,
                })?;
                for (k, v) in got.into_iter().enumerate() {
                    if let Some(slot) = body.extras.get_mut(first + k) {
                        *slot = v;
                    }
                }
                continue;
            }
            match key.as_str() {
                "sample_rate_hz" | "sample_rate" | "fs_hz" => {
                    *self.path.borrow_mut() = Some(("sample_rate_hz", usize::MAX));
                    body.rate = map.next_value::<Option<f64>>()?;
                    *self.path.borrow_mut() = None;
                }
                "units" | "unit" => {
                    *self.path.borrow_mut() = Some(("units", usize::MAX));
                    body.units = map.next_value::<Option<String>>()?;
                    *self.path.borrow_mut() = None;
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        Ok(body)
    }
}

fn json_error(e: &serde_json::Error, path: &Path) -> IngestError {
    if e.is_io() {
        return IngestError::new(IngestErrorKind::Io, e.to_string());
    }
    if e.is_eof() && e.line() <= 1 && e.column() == 0 {
        return IngestError::empty();
    }
    // serde_json appends " at line L column C"; the location goes into its own fields instead.
    let text = e.to_string();
    let message = match text.rfind(" at line ") {
        Some(p) => text[..p].to_string(),
        None => text,
    };
    let kind = if message.starts_with("not a finite") {
        IngestErrorKind::NonFinite
    } else {
        IngestErrorKind::InvalidJson
    };
    let mut err = IngestError::new(kind, message);
    if e.line() > 0 {
        err = err.at_line(e.line() as u64).at_column(e.column() as u64);
    }
    match *path.borrow() {
        Some((name, usize::MAX)) => err.with_field(name),
        Some((name, i)) => err.with_field(format!("{name}[{i}]")),
        None => err,
    }
}

/// Converts samples to m/s² (`scale` per unit); beyond the f32 range is an error naming `name[j]`.
fn scale_in_place(v: &mut [f32], scale: f64, name: &str) -> Result<(), IngestError> {
    if scale == 1.0 {
        return Ok(());
    }
    for (j, s) in v.iter_mut().enumerate() {
        let scaled = (f64::from(*s) * scale) as f32;
        if !scaled.is_finite() {
            return Err(IngestError::new(
                IngestErrorKind::NonFinite,
                "beyond the f32 range once converted to m/s^2",
            )
            .with_field(format!("{name}[{j}]")));
        }
        *s = scaled;
    }
    Ok(())
}

/// Decodes the telematics JSON body. Returns the samples (m/s², source axes), units, whether they were
/// assumed, and the body's sample rate.
pub(super) fn read_json<R: Read>(
    reader: R,
    options: &IngestOptions,
) -> Result<(Columns, UnitsChoice, Option<f64>), IngestError> {
    let path: Path = RefCell::new(None);
    let reader = std::io::BufReader::with_capacity(1 << 16, reader);
    let mut de = serde_json::Deserializer::from_reader(reader);
    let body = BodySeed { path: &path }
        .deserialize(&mut de)
        .and_then(|b| de.end().map(|()| b))
        .map_err(|e| json_error(&e, &path))?;

    let file_units = match body.units.as_deref() {
        Some(text) => Some(Units::parse_loose(text).ok_or_else(|| {
            IngestError::new(
                IngestErrorKind::UnknownUnits,
                format!("unknown units {text:?}: expected \"m/s2\", \"g\" or \"mg\""),
            )
            .with_field("units")
        })?),
        None => None,
    };
    let file_units = file_units.map(|units| FileUnits {
        units,
        place: "the JSON body's \"units\"",
        line: None,
        column: None,
        field: Some("units".into()),
    });
    let units = choose(options.units, file_units, options.units_override)?;
    let [x, y, z] = body.axes;
    let mut axes = Vec::with_capacity(3);
    for (v, name) in [(x, "x"), (y, "y"), (z, "z")] {
        match v {
            Some(v) => axes.push(v),
            None => {
                return Err(IngestError::new(
                    IngestErrorKind::MissingColumns,
                    format!("no \"{name}\" array in the JSON body"),
                )
                .with_field(name));
            }
        }
    }
    let lens: Vec<usize> = axes.iter().map(Vec::len).collect();
    if lens.iter().all(|&n| n == 0) {
        return Err(IngestError::empty());
    }
    if lens.windows(2).any(|w| w[0] != w[1]) {
        return Err(IngestError::new(
            IngestErrorKind::TruncatedRow,
            format!(
                "the axes differ in length: x {}, y {}, z {} samples",
                lens[0], lens[1], lens[2]
            ),
        ));
    }
    let scale = units.units.to_ms2();
    let mut extras = Vec::new();
    for (channel, v) in Channel::EXTRA.into_iter().zip(body.extras) {
        let Some(mut v) = v else { continue };
        let name = format!("{}.{}", channel.site.name(), channel.axis);
        if v.len() != lens[0] {
            return Err(IngestError::new(
                IngestErrorKind::TruncatedRow,
                format!(
                    "{name} has {} samples where the seat axes have {}",
                    v.len(),
                    lens[0]
                ),
            )
            .with_field(name));
        }
        scale_in_place(&mut v, scale, &name)?;
        extras.push((channel, v));
    }
    let mut samples: [Vec<f32>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    for ((slot, mut v), name) in samples.iter_mut().zip(axes).zip(["x", "y", "z"]) {
        scale_in_place(&mut v, scale, name)?;
        *slot = v;
    }
    Ok((
        Columns {
            samples,
            names: ["x", "y", "z"].map(String::from),
            extras,
        },
        units,
        body.rate,
    ))
}
