//! ISO 2631-1:1997 whole-body vibration and Directive 2002/44/EC daily exposure.
//!
//! [`evaluate`] weights the conditioned (mean-removed) seat signal at its own rate, seated health axes
//! (x, y Wd with k = 1.4; z Wk with k = 1.0), and reports per axis a_w, crest factor, MTVV, VDV, A(8), daily
//! VDV, the additional-method flags and the time to reach the action and limit values; then the daily A(8)
//! and VDV (highest axis), the vector sum (informative), HSE points and the class under a [`LimitProfile`].
//! One streaming pass over the record: each sample is weighted and folded into f64 sums at once.

/// Second-order sections and the filters that run them (scalar, fixed-length, two-lane).
pub mod biquad;
/// Daily exposure: A_j(8), daily VDV, several activities, HSE points and times to reach a value.
pub mod daily;
/// [`evaluate`]: the recording's checks, the one weighting pass and the report's values.
mod evaluate;
/// Threshold profiles (Directive 2002/44/EC, the German ordinance), classes, the Annex B caution zone.
pub mod limits;
/// Clause 6 metrics of a weighted signal: a_w, peak, crest factor, MTVV, VDV.
pub mod metrics;
/// The serialisable `iso2631_1` report section.
mod report;
/// The frequency weightings Wk, Wd, Wc (Annex A): analog definition and digital realisation.
pub mod weighting;

pub use biquad::{Biquad, Filter, FixedSosFilter, PairFilter, PairedSosFilter, Sos, SosFilter};
pub use daily::{Activity, DailyExposure, SEATED_HEALTH_K, combine_activities};
pub use evaluate::{
    HEALTH_BAND_RATE_HZ, Iso2631_1Error, MIN_SAMPLE_RATE_HZ, OFFSET_WARNING_MS2,
    SEATED_HEALTH_WEIGHTING, SHORT_RECORD_S, evaluate,
};
pub use limits::{Class, HealthGuidanceZone, LimitProfile, UnknownProfile, ZonePosition};
pub use metrics::{MetricsAccumulator, WeightedMetrics, weighted_metrics};
pub use report::{AxisExposure, Eu2002_44, HealthGuidance, Iso2631_1Report};
pub use weighting::{Weighting, analog_response, design};
