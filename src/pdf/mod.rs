//! PDF reports: an assessment (`GET /api/v1/assessments/{id}/report.pdf`, `spinedose analyze --pdf`) and an
//! operator's days (`GET /api/v1/operators/{id}/report.pdf`), built from the typed report and recording
//! metadata, never from JSON.
//!
//! The layout ([`layout`]) is a small top-to-bottom flow recorded per page, drawn by krilla ([`render`]) in
//! the embedded DejaVu Sans ([`fonts`]); the plots are the API's own SVGs (`crate::plots`) drawn as vectors.

/// The assessment report's content.
pub mod assessment;
/// Embedded fonts.
mod fonts;
/// Figures as the dashboard prints them.
pub mod format;
/// Text, tables and figures flowed onto pages.
mod layout;
/// The operator report's content.
pub mod operator;
/// The display list drawn with krilla.
mod render;

pub use assessment::{AssessmentDocument, Figure, RecordingInfo, figures, render_assessment};
pub use operator::{OperatorDocument, render_operator};

use std::str::FromStr;

/// The paper a report is laid out on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Paper {
    /// ISO 216 A4, 210 × 297 mm.
    #[default]
    A4,
    /// US Letter, 8.5 × 11 in.
    Letter,
}

impl Paper {
    /// The names `--paper` and `?paper=` accept.
    pub const NAMES: &'static [&'static str] = &["a4", "letter"];

    /// Width and height in PDF points (1/72 in).
    pub fn size_pt(self) -> (f32, f32) {
        match self {
            // 210 × 297 mm at 72 / 25.4 points per mm.
            Paper::A4 => (595.276, 841.89),
            Paper::Letter => (612.0, 792.0),
        }
    }
}

/// `--paper` / `?paper=`: neither `a4` nor `letter`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown paper {0:?}: expected \"a4\" or \"letter\"")]
pub struct UnknownPaper(String);

impl FromStr for Paper {
    type Err = UnknownPaper;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "a4" => Ok(Paper::A4),
            "letter" => Ok(Paper::Letter),
            other => Err(UnknownPaper(other.to_owned())),
        }
    }
}

/// Why a PDF could not be made (none of these is the client's mistake).
#[derive(Debug, thiserror::Error)]
pub enum PdfError {
    #[error("the embedded fonts do not load")]
    Font,
    #[error("invalid page or figure size")]
    PageSize,
    #[error("plot: {0}")]
    Svg(String),
    #[error("writing the PDF: {0}")]
    Write(String),
}
