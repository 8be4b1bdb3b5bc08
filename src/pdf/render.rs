//! The display list of [`super::layout`] drawn with krilla: text in the embedded fonts (subset, extractable),
//! rules and fills as paths, plots as the vectors of their SVG (krilla-svg).

use super::PdfError;
use super::fonts::FONTS;
use super::layout::{Op, Rgb};
use krilla::Document;
use krilla::color::rgb;
use krilla::geom::{PathBuilder, Point, Rect, Size, Transform};
use krilla::metadata::Metadata;
use krilla::page::PageSettings;
use krilla::paint::{Fill, Stroke};
use krilla::surface::Surface;
use krilla::text::TextDirection;
use krilla_svg::{SurfaceExt, SvgSettings};

fn paint(color: Rgb) -> krilla::paint::Paint {
    rgb::Color::new(color.0, color.1, color.2).into()
}

fn fill(color: Rgb) -> Fill {
    Fill {
        paint: paint(color),
        ..Fill::default()
    }
}

/// Draws `pages` (each a list of operations) on pages of `width` × `height` points.
pub(crate) fn render(
    width: f32,
    height: f32,
    pages: Vec<Vec<Op>>,
    title: &str,
    creator: &str,
) -> Result<Vec<u8>, PdfError> {
    let (Some(regular), Some(bold)) = (FONTS.regular.clone(), FONTS.bold.clone()) else {
        return Err(PdfError::Font);
    };
    let settings = PageSettings::from_wh(width, height).ok_or(PdfError::PageSize)?;
    let mut document = Document::new();
    document.set_metadata(
        Metadata::new()
            .title(title.to_owned())
            .creator(creator.to_owned())
            .producer(creator.to_owned()),
    );
    for ops in pages {
        let mut page = document.start_page_with(settings.clone());
        let mut surface = page.surface();
        for op in ops {
            draw(&mut surface, op, &regular, &bold)?;
        }
        surface.finish();
        page.finish();
    }
    document
        .finish()
        .map_err(|e| PdfError::Write(format!("{e:?}")))
}

fn draw(
    surface: &mut Surface,
    op: Op,
    regular: &krilla::text::Font,
    bold: &krilla::text::Font,
) -> Result<(), PdfError> {
    match op {
        Op::Text {
            x,
            y,
            size,
            bold: is_bold,
            color,
            text,
        } => {
            surface.set_stroke(None);
            surface.set_fill(Some(fill(color)));
            let font = if is_bold { bold } else { regular };
            surface.draw_text(
                Point::from_xy(x, y),
                font.clone(),
                size,
                &text,
                false,
                TextDirection::Auto,
            );
        }
        Op::Rect { x, y, w, h, color } => {
            let mut pb = PathBuilder::new();
            if let Some(rect) = Rect::from_xywh(x, y, w, h) {
                pb.push_rect(rect);
            }
            if let Some(path) = pb.finish() {
                surface.set_stroke(None);
                surface.set_fill(Some(fill(color)));
                surface.draw_path(&path);
            }
        }
        Op::Line {
            x1,
            y1,
            x2,
            y2,
            color,
        } => {
            let mut pb = PathBuilder::new();
            pb.move_to(x1, y1);
            pb.line_to(x2, y2);
            if let Some(path) = pb.finish() {
                surface.set_fill(None);
                surface.set_stroke(Some(Stroke {
                    paint: paint(color),
                    width: 0.6,
                    ..Stroke::default()
                }));
                surface.draw_path(&path);
            }
        }
        Op::Svg { x, y, w, h, tree } => {
            let size = Size::from_wh(w, h).ok_or(PdfError::PageSize)?;
            surface.push_transform(&Transform::from_translate(x, y));
            let drawn = surface.draw_svg(&tree, size, SvgSettings::default());
            surface.pop();
            drawn.ok_or_else(|| PdfError::Svg("the plot could not be drawn".into()))?;
        }
    }
    Ok(())
}
