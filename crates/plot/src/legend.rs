//! A legend above a figure's plots: items (a line sample, a shaded swatch, a vertical mark) laid out in rows that
//! fit the text width, never over the data.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::layout::{LEGEND_ROW, MARGIN, SHADE, TEXT_FONT};
use crate::text::text_width;
use crate::{FONT, PlotError, draw_error};

/// One entry of a legend.
#[derive(Debug, Clone, PartialEq)]
pub enum LegendItem {
    /// A line sample: colour, dash pattern (dash, gap in px; `None` solid), label.
    Line(RGBColor, Option<(u32, u32)>, String),
    /// A shaded swatch (shaded by [`SHADE`], outlined in the colour), label.
    Swatch(RGBColor, String),
    /// A vertical line (a divergence), label.
    Mark(RGBColor, String),
}

impl LegendItem {
    /// The item's text.
    pub fn label(&self) -> &str {
        match self {
            LegendItem::Line(_, _, l) | LegendItem::Swatch(_, l) | LegendItem::Mark(_, l) => l,
        }
    }

    /// Width in px: the sample, a gap, the text and the space before the next item.
    pub fn width(&self) -> u32 {
        let sample = match self {
            LegendItem::Line(..) => 56,
            LegendItem::Swatch(..) => 30,
            LegendItem::Mark(..) => 18,
        };
        sample + 10 + text_width(self.label(), TEXT_FONT) + 30
    }
}

/// Lays the items out in rows that fit `width`, in order; returns each row's items.
pub fn legend_rows(items: &[LegendItem], width: u32) -> Vec<Vec<LegendItem>> {
    let mut rows: Vec<Vec<LegendItem>> = Vec::new();
    let mut used = 0;
    for item in items {
        let w = item.width();
        match rows.last_mut() {
            Some(row) if used + w <= width => {
                row.push(item.clone());
                used += w;
            }
            _ => {
                rows.push(vec![item.clone()]);
                used = w;
            }
        }
    }
    rows
}

/// Draws the rows (from [`legend_rows`]) from `top` down, [`LEGEND_ROW`] apart.
pub fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    rows: &[Vec<LegendItem>],
    top: i32,
) -> Result<(), PlotError> {
    let text = TextStyle::from((FONT, TEXT_FONT).into_font()).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    for (r, row) in rows.iter().enumerate() {
        let y = top + (r as u32 * LEGEND_ROW) as i32 + (LEGEND_ROW / 2) as i32;
        let mut left = MARGIN;
        for item in row {
            let x = left;
            let text_x = match item {
                LegendItem::Line(colour, dash, _) => {
                    let points = vec![(x, y), (x + 56, y)];
                    let style = ShapeStyle { color: colour.to_rgba(), filled: false, stroke_width: 3 };
                    match dash {
                        None => root.draw(&PathElement::new(points, style)).map_err(draw_error)?,
                        Some((size, gap)) => {
                            root.draw(&DashedPathElement::new(points, *size, *gap, style)).map_err(draw_error)?
                        }
                    }
                    x + 66
                }
                LegendItem::Swatch(colour, _) => {
                    let corners = [(x, y - 11), (x + 30, y + 11)];
                    root.draw(&Rectangle::new(corners, colour.mix(SHADE).filled())).map_err(draw_error)?;
                    root.draw(&Rectangle::new(corners, colour.stroke_width(2))).map_err(draw_error)?;
                    x + 40
                }
                LegendItem::Mark(colour, _) => {
                    root.draw(&PathElement::new(vec![(x + 6, y - 14), (x + 6, y + 14)], colour.stroke_width(4)))
                        .map_err(draw_error)?;
                    x + 28
                }
            };
            root.draw_text(item.label(), &text, (text_x, y)).map_err(draw_error)?;
            left += item.width() as i32;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_keep_the_order_and_fit_the_width() {
        let items: Vec<LegendItem> = (0..8)
            .map(|k| LegendItem::Swatch(RGBColor(0, 0, 0), format!("window kind {k}")))
            .chain([LegendItem::Mark(RGBColor(180, 20, 20), "diverged".into())])
            .collect();
        let width = 600;
        let rows = legend_rows(&items, width);
        assert!(rows.len() > 1);
        assert_eq!(rows.concat(), items, "every item once, in order");
        for row in &rows {
            assert!(row.len() == 1 || row.iter().map(LegendItem::width).sum::<u32>() <= width, "{row:?}");
        }
        assert_eq!(legend_rows(&items, u32::MAX).len(), 1);
        assert!(legend_rows(&[], width).is_empty());
    }
}
