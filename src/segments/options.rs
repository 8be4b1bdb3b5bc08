//! The decoding options of an open request, kept with the recording (JSON) so that every segment, the
//! close and an idle close on any node decode with the options the client opened it with.

use serde::{Deserialize, Serialize};
use spinedose_core::SampleRate;
use spinedose_core::ingest::{AxisMap, Format, IngestOptions, Units, WavChannels};

/// [`IngestOptions`] as stored: the format is fixed at the open (segments cannot change it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoredOptions {
    pub format: Format,
    pub file_name: Option<String>,
    pub units: Option<Units>,
    /// `units` wins over the file's own (stored since the units conflict rule; absent before).
    #[serde(default)]
    pub units_override: bool,
    pub sample_rate_hz: Option<SampleRate>,
    pub axis_map: AxisMap,
    pub resample_irregular: bool,
    pub scale_ms2_per_unit: Vec<f64>,
    /// The WAV channel list as the client wrote it (`z,x,y`).
    pub wav_channels: Option<String>,
}

impl StoredOptions {
    /// The options of an open request whose format is known.
    pub fn new(format: Format, options: &IngestOptions) -> Self {
        Self {
            format,
            file_name: options.file_name.clone(),
            units: options.units,
            units_override: options.units_override,
            sample_rate_hz: options.sample_rate,
            axis_map: options.axis_map,
            resample_irregular: options.resample_irregular,
            scale_ms2_per_unit: options.scale_ms2_per_unit.clone(),
            wav_channels: options.wav_channels.as_ref().map(ToString::to_string),
        }
    }

    /// The decoder's options (no size hint: a segment is small, a close streams).
    pub fn ingest_options(&self) -> Result<IngestOptions, String> {
        let wav_channels = self
            .wav_channels
            .as_deref()
            .map(str::parse::<WavChannels>)
            .transpose()
            .map_err(|e| format!("stored channel list: {e}"))?;
        Ok(IngestOptions {
            format: Some(self.format),
            file_name: self.file_name.clone(),
            units: self.units,
            units_override: self.units_override,
            sample_rate: self.sample_rate_hz,
            axis_map: self.axis_map,
            resample_irregular: self.resample_irregular,
            size_hint_bytes: None,
            scale_ms2_per_unit: self.scale_ms2_per_unit.clone(),
            wav_channels,
        })
    }

    pub fn to_json(&self) -> Result<String, String> {
        serde_json::to_string(self).map_err(|e| format!("options not serialisable: {e}"))
    }

    pub fn from_json(json: &str) -> Result<Self, String> {
        serde_json::from_str(json).map_err(|e| format!("stored options: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_survive_the_round_trip_through_json() {
        let options = IngestOptions {
            format: Some(Format::Wav),
            units: Some(Units::G),
            units_override: true,
            sample_rate: SampleRate::new(512.0).ok(),
            axis_map: "x=-y,y=x,z=z".parse().unwrap(),
            resample_irregular: true,
            scale_ms2_per_unit: vec![0.001, 0.002, 0.003],
            wav_channels: Some("-,z,x,y".parse().unwrap()),
            ..IngestOptions::default()
        };
        let stored = StoredOptions::new(Format::Wav, &options);
        let back = StoredOptions::from_json(&stored.to_json().unwrap()).unwrap();
        assert_eq!(back.ingest_options().unwrap(), options);
    }
}
