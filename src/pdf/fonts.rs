//! The embedded fonts: DejaVu Sans and DejaVu Sans Bold from Debian's fonts-dejavu-core
//! (`assets/fonts/`, licence in `assets/fonts/LICENSE-DejaVu.txt`), compiled into the binary so a report
//! looks the same on every machine and nothing is looked up or fetched at run time.

use std::sync::{Arc, LazyLock};

pub(crate) static REGULAR: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
pub(crate) static BOLD: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-Bold.ttf");

/// The fonts for drawing (krilla), for measuring (rustybuzz, which krilla shapes with), and for the
/// plots' SVG text (usvg's font database, where every generic family is DejaVu Sans).
pub(crate) struct Fonts {
    pub regular: Option<krilla::text::Font>,
    pub bold: Option<krilla::text::Font>,
    /// `None` only if the compiled-in bytes were damaged, which drawing then reports.
    pub regular_face: Option<rustybuzz::Face<'static>>,
    pub bold_face: Option<rustybuzz::Face<'static>>,
    pub svg_fonts: Arc<usvg::fontdb::Database>,
}

pub(crate) static FONTS: LazyLock<Fonts> = LazyLock::new(|| {
    let mut db = usvg::fontdb::Database::new();
    db.load_font_data(REGULAR.to_vec());
    db.load_font_data(BOLD.to_vec());
    db.set_sans_serif_family("DejaVu Sans");
    db.set_serif_family("DejaVu Sans");
    db.set_monospace_family("DejaVu Sans");
    db.set_cursive_family("DejaVu Sans");
    db.set_fantasy_family("DejaVu Sans");
    Fonts {
        regular: krilla::text::Font::new(REGULAR.into(), 0),
        bold: krilla::text::Font::new(BOLD.into(), 0),
        regular_face: rustybuzz::Face::from_slice(REGULAR, 0),
        bold_face: rustybuzz::Face::from_slice(BOLD, 0),
        svg_fonts: Arc::new(db),
    }
});
