//! spinedose: the service and command-line front of `spinedose-core`.

/// `spinedose analyze FILE`: the pipeline on one file, the report on stdout.
pub mod analyze;
/// `--series OUT.csv`: the model's full-rate time series as CSV.
pub mod series_csv;
