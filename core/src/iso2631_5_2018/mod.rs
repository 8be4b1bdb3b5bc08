//! ISO 2631-5:2018 (second edition): the vertical multiple-shock method — clause 5's seat-to-spine
//! response, the dose D_z and D_zd, and Annex C's stress S_d, R and Weibull injury probability.
//!
//! Every number is data ([`Constants2018`], with its provenance) and nothing here reads a constant of the
//! 2004 edition.

pub mod constants;
pub mod dose;
mod error;
pub mod filter;
pub mod regime;
pub mod risk;
pub mod transfer;

pub use constants::{
    Constants2018, Constants2018Values, ConstantsError, DEFAULT_SOURCE, QuadraticTerm,
    RiskClassConstants, SubjectConstants, TransferFunctionConstants,
};
pub use dose::{ExposureCondition, combine_daily_doses, daily_dose_ms2, dose_ms2};
pub use error::Iso2631_5_2018Error;
pub use filter::SpinalFilter;
pub use regime::{LESS_SEVERE_NOTE, REGIME_RULE, Regime};
pub use risk::{
    LifetimeRisk, R_RISK_RULE, Risk2018, YearDose, YearR2018, daily_stress_mpa, dose_term_mpa,
    injury_probability, lifetime_risk, lifetime_risk_from_years, r_at_probability,
    static_stress_mpa, ultimate_strength_mpa,
};
pub use transfer::closed_form_response;
