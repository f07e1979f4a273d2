//! The layout of a figure drawn for a paper's column: 1000 px wide, meant to be shown 3.3 in wide, with text of
//! 6–8 pt at that size. A figure stacks a header (title and wrapped subtitle lines, [`draw_header`]), a legend
//! ([`crate::legend`]), its plots, and notes under them ([`draw_notes`]); the sizes here are shared by every such
//! figure so that they read alike.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::text::wrap;
use crate::{FONT, PlotError, draw_error};

/// The figure's width in px.
pub const WIDTH: u32 = 1000;
/// The left edge of the header, legend and notes in px.
pub const MARGIN: i32 = 24;
/// The width text may take: the figure less a margin on each side.
pub const TEXT_WIDTH: u32 = WIDTH - 2 * MARGIN as u32;
/// The title's font size in px.
pub const TITLE_FONT: u32 = 32;
/// The subtitle's and the notes' font size in px.
pub const SUBTITLE_FONT: u32 = 23;
/// The font size of legends, axis descriptions and panel captions in px.
pub const TEXT_FONT: u32 = 24;
/// The font size of tick labels and labels on the plot in px.
pub const TICK_FONT: u32 = 23;
/// The height of one legend row in px.
pub const LEGEND_ROW: u32 = 36;
/// The height of the x axis (ticks and description) under the last plot in px.
pub const X_AXIS: u32 = 66;
/// The height of one line of notes in px.
pub const NOTE_LINE: u32 = 30;
/// The width of the y labels' area left of a plot in px.
pub const Y_LABELS: u32 = 92;
/// The margin right of a plot in px.
pub const RIGHT_MARGIN: u32 = 26;
/// How strongly a shaded region's colour covers the plot (the rest is white); legend swatches use the same.
pub const SHADE: f64 = 0.32;
/// The colour of subtitles and notes.
pub const SECONDARY_TEXT: RGBColor = RGBColor(60, 60, 60);

/// The lines wrapped to the text width at the subtitle's font size.
pub fn wrapped(lines: &[String]) -> Vec<String> {
    lines.iter().flat_map(|line| wrap(line, TEXT_WIDTH, SUBTITLE_FONT)).collect()
}

/// Draws the title and the subtitle lines (wrapped) at the top of `root`; returns the y where the next part starts.
pub fn draw_header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &[String],
) -> Result<i32, PlotError> {
    let subtitle = wrapped(subtitle);
    let title_style =
        TextStyle::from((FONT, TITLE_FONT).into_font()).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Top));
    root.draw_text(title, &title_style, (MARGIN, 12)).map_err(draw_error)?;
    let mut y = 12 + TITLE_FONT as i32 + 10;
    let sub_style =
        TextStyle::from((FONT, SUBTITLE_FONT).into_font()).color(&SECONDARY_TEXT).pos(Pos::new(HPos::Left, VPos::Top));
    for line in &subtitle {
        root.draw_text(line, &sub_style, (MARGIN, y)).map_err(draw_error)?;
        y += SUBTITLE_FONT as i32 + 8;
    }
    Ok(y + 4)
}

/// The height [`draw_header`] takes for these subtitle lines.
pub fn header_height(subtitle: &[String]) -> u32 {
    12 + TITLE_FONT + 10 + wrapped(subtitle).len() as u32 * (SUBTITLE_FONT + 8) + 4
}

/// Draws notes (lines already wrapped, e.g. by [`wrap`]) from `top` down, [`NOTE_LINE`] apart.
pub fn draw_notes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    notes: &[String],
    top: i32,
) -> Result<(), PlotError> {
    let style = TextStyle::from((FONT, SUBTITLE_FONT).into_font()).color(&SECONDARY_TEXT);
    for (k, note) in notes.iter().enumerate() {
        root.draw_text(note, &style, (MARGIN, top + 6 + (k as u32 * NOTE_LINE) as i32)).map_err(draw_error)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_header_grows_by_one_subtitle_line_per_wrapped_line() {
        let short = vec!["one line".to_string()];
        let long = vec!["a subtitle long enough to need a second line ".repeat(4)];
        assert_eq!(wrapped(&short).len(), 1);
        let lines = wrapped(&long).len() as u32;
        assert!(lines >= 2);
        assert_eq!(header_height(&long) - header_height(&short), (lines - 1) * (SUBTITLE_FONT + 8));
        assert_eq!(header_height(&[]), 12 + TITLE_FONT + 10 + 4);
    }
}
