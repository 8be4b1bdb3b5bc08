//! Peaks A_ik of the lumbar response, one per half cycle (the project's contract, see the report's conventions).
//!
//! A half cycle is a maximal run of samples of one strict sign; an exact 0 ends a run and is never a peak.
//! x, y: every run counts and its peak is max |A_l|; z: positive runs only (compression), peak max A_lz.
//! The first and last runs count even when the record cuts them.

/// The peak rule, stated in the report's `conventions.peak_rule`.
pub const PEAK_RULE: &str = "one peak per half cycle: a maximal run of samples of one strict sign (an exact 0 ends \
a run and is never a peak); x, y: every run, peak = max |A_l|; z: positive runs only, peak = max A_lz; \
the first and last runs count even when cut by the record";

/// Which half cycles make peaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Polarity {
    /// x, y: positive and negative runs, peak magnitude |A_l|.
    BothSigns,
    /// z: positive (compressive) runs only.
    PositiveOnly,
}

/// Streaming half-cycle peak detector: push samples, collect each peak as its run ends, then `finish`.
#[derive(Clone, Debug)]
pub struct PeakDetector {
    polarity: Polarity,
    /// Sign of the current run: +1, −1, or 0 when no run is open.
    sign: i8,
    /// Largest magnitude in the current run.
    peak: f64,
}

impl PeakDetector {
    pub fn new(polarity: Polarity) -> Self {
        Self {
            polarity,
            sign: 0,
            peak: 0.0,
        }
    }

    /// Adds one response sample; returns the peak (≥ 0, m/s²) of the run this sample closed, if any.
    #[inline]
    pub fn push(&mut self, a: f64) -> Option<f64> {
        // NaN compares false both ways and so ends a run like 0 does.
        let sign: i8 = if a > 0.0 {
            1
        } else if a < 0.0 && self.polarity == Polarity::BothSigns {
            -1
        } else {
            0
        };
        if sign == self.sign {
            if sign != 0 {
                self.peak = self.peak.max(a.abs());
            }
            return None;
        }
        let closed = self.finish();
        if sign != 0 {
            self.sign = sign;
            self.peak = a.abs();
        }
        closed
    }

    /// Closes the open run (the record's last, possibly cut, half cycle) and returns its peak.
    #[inline]
    pub fn finish(&mut self) -> Option<f64> {
        let closed = (self.sign != 0).then_some(self.peak);
        self.sign = 0;
        self.peak = 0.0;
        closed
    }
}

fn peaks(response: &[f64], polarity: Polarity) -> Vec<f64> {
    let mut detector = PeakDetector::new(polarity);
    let mut out: Vec<f64> = response.iter().filter_map(|&a| detector.push(a)).collect();
    out.extend(detector.finish());
    out
}

/// Peaks A_ix or A_iy (m/s², magnitudes) of an x/y lumbar response.
pub fn peaks_xy(response: &[f64]) -> Vec<f64> {
    peaks(response, Polarity::BothSigns)
}

/// Peaks A_iz (m/s²) of a z lumbar response: positive half cycles only.
pub fn peaks_z(response: &[f64]) -> Vec<f64> {
    peaks(response, Polarity::PositiveOnly)
}
