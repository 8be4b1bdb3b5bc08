//! The one pipeline both routes run: the CLI (`analyze`, on a file) and the service (decode at upload,
//! assess in a worker) call these functions with the same typed options, so the same recording and the same
//! options give the same report, whichever route a user takes.
//!
//! Both functions are blocking computations; the service runs them off the async runtime.

use spinedose_core::assessment::AssessmentOptions;
use spinedose_core::decimate::SeriesPoints;
use spinedose_core::report::Report;
use spinedose_core::spine::DecimatingSink;
use spinedose_core::{Recording, Warning};

/// Points kept per stored model signal (the series endpoint decimates further on request).
pub const STORED_SERIES_POINTS: usize = 10_000;

/// Decodes a recording (reads `reader` to its end or to the first located error).
pub use spinedose_core::ingest::decode;

/// Assesses a decoded recording; `series` receives every model output row while the model runs.
pub use spinedose_core::assessment::assess;

/// An assessment as the service keeps it: the report and each model signal min/max decimated to
/// [`STORED_SERIES_POINTS`] while the model ran (no full-rate copy is ever held).
#[derive(Debug)]
pub struct Computed {
    pub report: Report,
    pub series: Vec<(&'static str, SeriesPoints)>,
}

/// [`assess`] with the service's decimating sink.
pub fn assess_for_storage(
    recording: Recording,
    source_warnings: Vec<Warning>,
    options: &AssessmentOptions,
    progress: &mut dyn FnMut(f64),
) -> Computed {
    let mut sink =
        DecimatingSink::new(recording.len(), recording.rate().hz(), STORED_SERIES_POINTS);
    let report = assess(
        recording,
        source_warnings,
        options,
        Some(&mut sink),
        progress,
    );
    Computed {
        report,
        series: sink.finish(),
    }
}
