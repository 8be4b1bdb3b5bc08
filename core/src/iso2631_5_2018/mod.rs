//! ISO 2631-5:2018 (second edition): the vertical multiple-shock method — clause 5's seat-to-spine
//! response, the dose D_z and D_zd, and Annex C's stress S_d, R and Weibull injury probability.
//!
//! Every number is data ([`Constants2018`], with its provenance) and nothing here reads a constant of the
//! 2004 edition.

pub mod constants;
mod error;
pub mod filter;
pub mod transfer;

pub use constants::{
    Constants2018, Constants2018Values, ConstantsError, DEFAULT_SOURCE, QuadraticTerm,
    RiskClassConstants, SubjectConstants, TransferFunctionConstants,
};
pub use error::Iso2631_5_2018Error;
pub use filter::SpinalFilter;
pub use transfer::closed_form_response;
