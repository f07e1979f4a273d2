//! Text in a figure: how wide a text is in the embedded font, and a text wrapped into lines of a width.

use plotters::style::IntoFont;

use crate::{FONT, register_font};

/// The width of `text` in the embedded font at `font` px (measured by the font's own metrics; an estimate of
/// 0.62 em per character if the font cannot measure it).
pub fn text_width(text: &str, font: u32) -> u32 {
    register_font();
    match (FONT, font).into_font().box_size(text) {
        Ok((width, _)) => width,
        Err(_) => (text.chars().count() as f64 * 0.62 * font as f64).ceil() as u32,
    }
}

/// Splits `text` at spaces into lines no wider than `width` px at `font` px (a single word wider than that stays
/// on a line of its own).
pub fn wrap(text: &str, width: u32, font: u32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let candidate = if line.is_empty() { word.to_string() } else { format!("{line} {word}") };
        if text_width(&candidate, font) > width && !line.is_empty() {
            lines.push(std::mem::take(&mut line));
            line = word.to_string();
        } else {
            line = candidate;
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widths_grow_with_the_text_and_wrapped_lines_fit() {
        let one = text_width("m", 24);
        assert!(one > 0);
        assert!(text_width("mm", 24) > one && text_width("m", 48) > one);
        let text = "the run diverged at t = 2.88 s and its curves end there, the time axis stops shortly after";
        let width = 300;
        let lines = wrap(text, width, 23);
        assert!(lines.len() > 1, "{lines:?}");
        assert!(lines.iter().all(|l| text_width(l, 23) <= width), "{lines:?}");
        assert_eq!(lines.join(" "), text, "no word lost or added");
        assert_eq!(wrap("unbreakable", 5, 23), ["unbreakable"]);
    }
}
