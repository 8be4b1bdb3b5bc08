//! A small flow layout: text, tables and figures placed top to bottom on pages of a given size, breaking
//! to a new page when the next block does not fit, recorded as a display list per page so the footer can
//! say "Page n of N" once N is known. Widths come from shaping with the embedded font itself.

use super::fonts::FONTS;
use std::sync::Arc;

/// An sRGB colour.
pub(crate) type Rgb = (u8, u8, u8);

pub(crate) const BLACK: Rgb = (0, 0, 0);
pub(crate) const GREY: Rgb = (90, 90, 90);
const RULE: Rgb = (170, 170, 170);
const HEADER_FILL: Rgb = (232, 236, 240);

/// One drawing operation; y grows downwards from the page's top edge, text y is its baseline.
pub(crate) enum Op {
    Text {
        x: f32,
        y: f32,
        size: f32,
        bold: bool,
        color: Rgb,
        text: String,
    },
    Rect {
        x: f32,
        y: f32,
        w: f32,
        h: f32,
        color: Rgb,
    },
    Line {
        x1: f32,
        y1: f32,
        x2: f32,
        y2: f32,
        color: Rgb,
    },
    Svg {
        x: f32,
        y: f32,
        w: f32,
        h: f32,
        tree: Arc<usvg::Tree>,
    },
}

/// How a run of text looks.
#[derive(Clone, Copy)]
pub(crate) struct Style {
    pub size: f32,
    pub bold: bool,
    pub color: Rgb,
}

impl Style {
    pub const BODY: Style = Style {
        size: 9.5,
        bold: false,
        color: BLACK,
    };
    pub const SMALL: Style = Style {
        size: 8.0,
        bold: false,
        color: GREY,
    };
    pub const LABEL: Style = Style {
        size: 9.5,
        bold: true,
        color: BLACK,
    };

    fn line_height(self) -> f32 {
        self.size * 1.35
    }
}

/// Horizontal alignment of a table column.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Align {
    Left,
    Right,
}

/// A table column: its title, share of the content width and alignment.
pub(crate) struct Column<'a> {
    pub title: &'a str,
    pub share: f32,
    pub align: Align,
}

/// A table cell: its text and colour.
pub(crate) struct Cell {
    pub text: String,
    pub color: Rgb,
    pub bold: bool,
}

impl From<String> for Cell {
    fn from(text: String) -> Self {
        Self {
            text,
            color: BLACK,
            bold: false,
        }
    }
}

impl From<&str> for Cell {
    fn from(text: &str) -> Self {
        Self::from(text.to_owned())
    }
}

/// The width of `text` in points, shaped as the PDF will draw it.
pub(crate) fn text_width(text: &str, size: f32, bold: bool) -> f32 {
    let face = if bold {
        &FONTS.bold_face
    } else {
        &FONTS.regular_face
    };
    let Some(face) = face else {
        return 0.0;
    };
    let mut buffer = rustybuzz::UnicodeBuffer::new();
    buffer.push_str(text);
    buffer.guess_segment_properties();
    let shaped = rustybuzz::shape(face, &[], buffer);
    let advance: i64 = shaped
        .glyph_positions()
        .iter()
        .map(|p| i64::from(p.x_advance))
        .sum();
    advance as f32 * size / face.units_per_em() as f32
}

/// `text` broken into lines no wider than `width` (at spaces; inside a word only when it alone is wider).
pub(crate) fn wrap(text: &str, width: f32, style: Style) -> Vec<String> {
    let fits = |s: &str| text_width(s, style.size, style.bold) <= width;
    let mut lines = Vec::new();
    for paragraph in text.split('\n') {
        let mut line = String::new();
        for word in paragraph.split(' ').filter(|w| !w.is_empty()) {
            let candidate = if line.is_empty() {
                word.to_owned()
            } else {
                format!("{line} {word}")
            };
            if fits(&candidate) {
                line = candidate;
                continue;
            }
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
            }
            // A word wider than the line (a hash, a long file name) is cut where it must be.
            let mut piece = String::new();
            for c in word.chars() {
                piece.push(c);
                if !fits(&piece) && piece.chars().count() > 1 {
                    piece.pop();
                    lines.push(std::mem::take(&mut piece));
                    piece.push(c);
                }
            }
            line = piece;
        }
        lines.push(line);
    }
    lines
}

/// Pages being filled, top to bottom.
pub(crate) struct Flow {
    pub width: f32,
    pub height: f32,
    margin_x: f32,
    top: f32,
    bottom: f32,
    pages: Vec<Vec<Op>>,
    /// The next free y on the current page.
    y: f32,
}

impl Flow {
    pub fn new(width: f32, height: f32) -> Self {
        let top = 48.0;
        Self {
            width,
            height,
            margin_x: 50.0,
            top,
            bottom: height - 56.0,
            pages: vec![Vec::new()],
            y: top,
        }
    }

    pub fn content_width(&self) -> f32 {
        self.width - 2.0 * self.margin_x
    }

    fn push(&mut self, op: Op) {
        if let Some(page) = self.pages.last_mut() {
            page.push(op);
        }
    }

    pub fn new_page(&mut self) {
        self.pages.push(Vec::new());
        self.y = self.top;
    }

    /// Breaks the page unless `h` points still fit (a block taller than a page goes on a fresh one).
    pub fn ensure(&mut self, h: f32) {
        if self.y + h > self.bottom && self.y > self.top {
            self.new_page();
        }
    }

    pub fn space(&mut self, h: f32) {
        self.y += h;
    }

    fn text_at(&mut self, x: f32, baseline: f32, text: &str, style: Style) {
        if text.is_empty() {
            return;
        }
        self.push(Op::Text {
            x,
            y: baseline,
            size: style.size,
            bold: style.bold,
            color: style.color,
            text: text.to_owned(),
        });
    }

    /// The document's title.
    pub fn title(&mut self, text: &str, subtitle: &str) {
        let title = Style {
            size: 17.0,
            bold: true,
            color: BLACK,
        };
        for line in wrap(text, self.content_width(), title) {
            self.y += title.line_height();
            self.text_at(self.margin_x, self.y - 4.0, &line, title);
        }
        self.paragraph(subtitle, Style::SMALL);
        self.space(4.0);
    }

    /// A section heading, kept on the page of what follows it.
    pub fn heading(&mut self, text: &str) {
        let style = Style {
            size: 12.5,
            bold: true,
            color: (20, 50, 90),
        };
        self.space(10.0);
        self.ensure(style.line_height() + 60.0);
        self.y += style.line_height();
        self.text_at(self.margin_x, self.y - 3.0, text, style);
        let (x1, x2, y) = (self.margin_x, self.margin_x + self.content_width(), self.y);
        self.push(Op::Line {
            x1,
            y1: y,
            x2,
            y2: y,
            color: RULE,
        });
        self.space(5.0);
    }

    /// Wrapped text across the content width.
    pub fn paragraph(&mut self, text: &str, style: Style) {
        self.paragraph_at(self.margin_x, self.content_width(), text, style);
    }

    fn paragraph_at(&mut self, x: f32, width: f32, text: &str, style: Style) {
        for line in wrap(text, width, style) {
            self.ensure(style.line_height());
            self.y += style.line_height();
            self.text_at(x, self.y - style.size * 0.3, &line, style);
        }
    }

    /// A bulleted item.
    pub fn bullet(&mut self, text: &str, style: Style) {
        let indent = 12.0;
        let lines = wrap(text, self.content_width() - indent, style);
        for (i, line) in lines.iter().enumerate() {
            self.ensure(style.line_height());
            self.y += style.line_height();
            let baseline = self.y - style.size * 0.3;
            if i == 0 {
                self.text_at(self.margin_x + 2.0, baseline, "•", style);
            }
            self.text_at(self.margin_x + indent, baseline, line, style);
        }
    }

    /// Label–value pairs in two columns.
    pub fn facts(&mut self, rows: &[(&str, String)]) {
        let label_w = 150.0_f32.min(self.content_width() * 0.32);
        let value_w = self.content_width() - label_w;
        for (label, value) in rows {
            let labels = wrap(label, label_w - 8.0, Style::LABEL);
            let values = wrap(value, value_w, Style::BODY);
            let n = labels.len().max(values.len());
            let h = n as f32 * Style::BODY.line_height() + 2.0;
            self.ensure(h);
            let top = self.y;
            for (i, line) in labels.iter().enumerate() {
                let baseline = top + (i + 1) as f32 * Style::BODY.line_height() - 3.0;
                self.text_at(self.margin_x, baseline, line, Style::LABEL);
            }
            for (i, line) in values.iter().enumerate() {
                let baseline = top + (i + 1) as f32 * Style::BODY.line_height() - 3.0;
                self.text_at(self.margin_x + label_w, baseline, line, Style::BODY);
            }
            self.y = top + h;
        }
    }

    /// A table with a shaded header row (repeated on each page it spans) and ruled rows.
    pub fn table(&mut self, columns: &[Column], rows: Vec<Vec<Cell>>) {
        let total: f32 = columns
            .iter()
            .map(|c| c.share)
            .sum::<f32>()
            .max(f32::EPSILON);
        let widths: Vec<f32> = columns
            .iter()
            .map(|c| c.share / total * self.content_width())
            .collect();
        let pad = 4.0;
        let header: Vec<Cell> = columns
            .iter()
            .map(|c| Cell {
                text: c.title.to_owned(),
                color: BLACK,
                bold: true,
            })
            .collect();
        self.ensure(Style::BODY.line_height() * 3.0 + 8.0);
        self.row(columns, &widths, &header, pad, true);
        for row in &rows {
            let h = self.row_height(&widths, row, pad);
            if self.y + h > self.bottom {
                self.new_page();
                self.row(columns, &widths, &header, pad, true);
            }
            self.row(columns, &widths, row, pad, false);
        }
    }

    fn cell_lines(width: f32, cell: &Cell, pad: f32) -> Vec<String> {
        let style = Style {
            bold: cell.bold,
            ..Style::BODY
        };
        wrap(&cell.text, width - 2.0 * pad, style)
    }

    fn row_height(&self, widths: &[f32], cells: &[Cell], pad: f32) -> f32 {
        let n = widths
            .iter()
            .zip(cells)
            .map(|(w, c)| Self::cell_lines(*w, c, pad).len())
            .max()
            .unwrap_or(1);
        n as f32 * Style::BODY.line_height() + 2.0 * pad - 2.0
    }

    fn row(&mut self, columns: &[Column], widths: &[f32], cells: &[Cell], pad: f32, header: bool) {
        let h = self.row_height(widths, cells, pad);
        let top = self.y;
        let full = self.content_width();
        if header {
            self.push(Op::Rect {
                x: self.margin_x,
                y: top,
                w: full,
                h,
                color: HEADER_FILL,
            });
        }
        let mut x = self.margin_x;
        for ((column, width), cell) in columns.iter().zip(widths).zip(cells) {
            let style = Style {
                size: Style::BODY.size,
                bold: cell.bold,
                color: cell.color,
            };
            for (i, line) in Self::cell_lines(*width, cell, pad).iter().enumerate() {
                let baseline = top + pad + (i + 1) as f32 * Style::BODY.line_height() - 3.5;
                let lx = match column.align {
                    Align::Left => x + pad,
                    Align::Right => x + width - pad - text_width(line, style.size, style.bold),
                };
                self.text_at(lx, baseline, line, style);
            }
            x += width;
        }
        let y = top + h;
        let (x1, x2) = (self.margin_x, self.margin_x + full);
        self.push(Op::Line {
            x1,
            y1: y,
            x2,
            y2: y,
            color: RULE,
        });
        self.y = y;
    }

    /// A figure across the content width, with its caption under it.
    pub fn figure(&mut self, tree: Arc<usvg::Tree>, caption: &str) {
        let w = self.content_width();
        let size = tree.size();
        let h = w * size.height() / size.width().max(1.0);
        let caption_h = wrap(caption, w, Style::SMALL).len() as f32 * Style::SMALL.line_height();
        self.ensure(h + caption_h + 6.0);
        let (x, y) = (self.margin_x, self.y);
        self.push(Op::Svg { x, y, w, h, tree });
        self.y += h + 2.0;
        self.paragraph(caption, Style::SMALL);
        self.space(8.0);
    }

    /// The pages, each with a footer: `left` and "Page n of N".
    pub fn finish(mut self, left: &str) -> Vec<Vec<Op>> {
        let n = self.pages.len();
        let baseline = self.height - 30.0;
        let right_edge = self.margin_x + self.content_width();
        let (x1, x2) = (self.margin_x, right_edge);
        for (i, page) in self.pages.iter_mut().enumerate() {
            let number = format!("Page {} of {n}", i + 1);
            let x_number = right_edge - text_width(&number, Style::SMALL.size, Style::SMALL.bold);
            page.push(Op::Line {
                x1,
                y1: baseline - 11.0,
                x2,
                y2: baseline - 11.0,
                color: RULE,
            });
            for (x, text) in [(x1, left.to_owned()), (x_number, number)] {
                page.push(Op::Text {
                    x,
                    y: baseline,
                    size: Style::SMALL.size,
                    bold: false,
                    color: GREY,
                    text,
                });
            }
        }
        std::mem::take(&mut self.pages)
    }
}
