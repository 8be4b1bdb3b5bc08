//! Why an ISO 2631-5:2018 result cannot be computed.

/// Refusals of [`evaluate`](super::evaluate) and the Annex C functions; the assessment turns one into a
/// `null` section with a warning.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Iso2631_5_2018Error {
    #[error(
        "ISO 2631-5:2018 needs the seat z signal at {min_rate_hz} Hz or more (its range reaches 80 Hz and the \
         spinal filter is bounded against the closed form from there up); the recording is at {rate_hz} Hz"
    )]
    RateTooLow { rate_hz: f64, min_rate_hz: f64 },
    #[error("the seat z signal is empty: no samples")]
    Empty,
    #[error("seat z sample {index} is not a finite number")]
    NonFinite { index: usize },
    #[error(
        "year {year} of exposure (age {age_years} years): the ultimate strength S_u = {s_u_mpa:.3} MPa is not \
         above the static stress S_stat = {s_stat_mpa:.4} MPa, so ISO 2631-5:2018's R is undefined"
    )]
    StrengthExhausted {
        year: u32,
        age_years: f64,
        s_u_mpa: f64,
        s_stat_mpa: f64,
    },
    #[error("{field} must be {rule}, got {value}")]
    InvalidInput {
        field: &'static str,
        value: f64,
        rule: &'static str,
    },
    #[error("year {year}: {field} must be {rule}, got {value}")]
    InvalidYear {
        year: u32,
        field: &'static str,
        value: f64,
        rule: &'static str,
    },
}
