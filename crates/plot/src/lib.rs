//! Plotting helpers shared by the commands that draw figures (resilience maps, the paper report, a run's figures).
//!
//! * [`register_font`] — the embedded DejaVu Sans (`assets/fonts`), registered with plotters' `ab_glyph` text
//!   support as the `sans-serif` family: figures never depend on the system's fonts;
//! * [`ColourScale`] — a perceptually ordered sequential scale (viridis), and [`superscript_power`] for log axes;
//! * [`Figure`] — anything drawable on a plotters area; [`render_svg`], [`render_png`] and [`write_figure`] (both
//!   files rendered first, then written atomically, so a failure leaves no half-written figure);
//! * [`LogLogChart`] — point series on log–log axes (a work–precision diagram);
//! * [`HeatMap`] — a cell grid with categorical colours, a colour bar, legend swatches, marker lines and notes;
//! * [`CategoryMatrix`] — categorical cells, rows × questions (claims × readings), with row labels or categorical
//!   strips and a key; [`YesNoMatrix`] its two-category case (readings × claims);
//! * the toolkit for figures laid out for a paper's column: [`layout`] (sizes, the header of title and subtitle,
//!   notes), [`legend`] (items laid out in rows above the plots), [`text`] (text widths in the embedded font,
//!   wrapping), [`clip`] (a curve clipped to a plot's y range), [`tick_label`], [`axis_label`], [`subscript`] and
//!   [`superscript_power`] for labels.

pub mod clip;
mod heatmap;
pub mod layout;
pub mod legend;
mod loglog;
mod matrix;
pub mod text;

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

pub use heatmap::{ColourBar, HeatMap, Marker};
pub use loglog::{LegendCorner, LogLogChart, Series};
pub use matrix::{CategoryMatrix, NO, Strip, YES, YesNoMatrix};
pub use plotters::style::RGBColor;

/// The embedded font (DejaVu Sans; see `assets/fonts/LICENSE-DejaVu.txt`).
pub const FONT_BYTES: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// The font family name figures use.
pub const FONT: &str = "sans-serif";

/// Why a figure cannot be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Drawing failed.
    #[error("drawing the figure: {0}")]
    Draw(String),
    /// Encoding the PNG failed.
    #[error("encoding the PNG: {0}")]
    Encode(String),
    /// Writing a file failed.
    #[error(transparent)]
    Output(#[from] resilient_output::OutputError),
}

/// Maps a plotters error into a [`PlotError`].
pub fn draw_error(error: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(error.to_string())
}

static REGISTER: Once = Once::new();

/// Registers the embedded font as the `sans-serif` family (once per process; later calls do nothing).
pub fn register_font() {
    REGISTER.call_once(|| {
        // The font is a valid TrueType file shipped with the source; a failure here is a build defect.
        if plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_err() {
            panic!("the embedded DejaVu Sans font does not parse");
        }
    });
}

/// A figure: a size and a drawing on any plotters backend.
pub trait Figure {
    /// Width and height in pixels (SVG user units).
    fn size(&self) -> (u32, u32);

    /// Draws the figure on `root`, which covers the whole figure.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// The figure as SVG text.
pub fn render_svg(figure: &impl Figure) -> Result<String, PlotError> {
    register_font();
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, figure.size()).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(draw_error)?;
    }
    Ok(text)
}

/// The figure as PNG bytes (8-bit RGB).
pub fn render_png(figure: &impl Figure) -> Result<Vec<u8>, PlotError> {
    register_font();
    let (width, height) = figure.size();
    let mut pixels = vec![0u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(draw_error)?;
    }
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // zlib's default level with adaptive filtering: a third of the size of the crate's fast default, ~20 ms.
        encoder.set_compression(png::Compression::Default);
        encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut writer = encoder.write_header().map_err(|e| PlotError::Encode(e.to_string()))?;
        writer.write_image_data(&pixels).map_err(|e| PlotError::Encode(e.to_string()))?;
    }
    Ok(out)
}

/// Renders the figure as SVG and PNG, then writes both atomically.
pub fn write_figure(figure: &impl Figure, svg: &Path, png: &Path) -> Result<(), PlotError> {
    let svg_text = render_svg(figure)?;
    let png_bytes = render_png(figure)?;
    resilient_output::write_atomic(svg, svg_text.as_bytes())?;
    resilient_output::write_atomic(png, &png_bytes)?;
    Ok(())
}

/// A sequential colour scale through anchor colours, linear in RGB between them.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourScale {
    anchors: Vec<(u8, u8, u8)>,
}

impl ColourScale {
    /// Viridis (dark blue → green → yellow), 9 anchors: ordered in lightness, readable in grey and by most
    /// colour-blind readers.
    pub fn viridis() -> Self {
        Self {
            anchors: vec![
                (68, 1, 84),
                (71, 44, 122),
                (59, 81, 139),
                (44, 113, 142),
                (33, 144, 141),
                (39, 173, 129),
                (92, 200, 99),
                (170, 220, 50),
                (253, 231, 37),
            ],
        }
    }

    /// The colour at `t ∈ [0, 1]` (clamped).
    pub fn at(&self, t: f64) -> RGBColor {
        let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
        let segments = self.anchors.len() - 1;
        let position = t * segments as f64;
        let k = (position.floor() as usize).min(segments - 1);
        let local = position - k as f64;
        let (a, b) = (self.anchors[k], self.anchors[k + 1]);
        let mix = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * local).round() as u8;
        RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
    }
}

/// `10⁻³`, `10⁰`, `10¹²` for a power of ten.
pub fn superscript_power(exponent: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut out = String::from("10");
    if exponent < 0 {
        out.push('⁻');
    }
    for c in exponent.unsigned_abs().to_string().chars() {
        out.push(DIGITS[c.to_digit(10).expect("a digit") as usize]);
    }
    out
}

/// `₁₂` for 12: the digits of `n` as subscripts.
pub fn subscript(n: usize) -> String {
    const DIGITS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    n.to_string().chars().map(|c| DIGITS[c.to_digit(10).expect("a digit") as usize]).collect()
}

/// A tick label of an axis spanning `span`: [`tick_label`], and `0` for a tick within a millionth of the span of
/// zero (plotters' ticks carry rounding residues such as `-1.1e-16`).
pub fn axis_label(value: f64, span: f64) -> String {
    if value.abs() <= 1e-6 * span.abs() { "0".into() } else { tick_label(value) }
}

/// A tick label: the shortest decimal text of `value` rounded to 6 significant digits (`0.5`, `12`, `0.001`).
pub fn tick_label(value: f64) -> String {
    if value == 0.0 {
        return "0".into();
    }
    let rounded: f64 = format!("{value:.5e}").parse().unwrap_or(value);
    let text = format!("{rounded}");
    if text.len() > 8 { format!("{rounded:.2e}") } else { text }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_and_labels() {
        let scale = ColourScale::viridis();
        assert_eq!(scale.at(0.0), RGBColor(68, 1, 84));
        assert_eq!(scale.at(1.0), RGBColor(253, 231, 37));
        assert_eq!(scale.at(2.0), RGBColor(253, 231, 37));
        assert_eq!(scale.at(0.5), RGBColor(33, 144, 141));
        // Halfway between anchors 0 and 1.
        assert_eq!(scale.at(0.0625), RGBColor(70, 23, 103));
        assert_eq!(superscript_power(-3), "10⁻³");
        assert_eq!(superscript_power(12), "10¹²");
        assert_eq!(tick_label(0.30000000000000004), "0.3");
        assert_eq!(tick_label(12.0), "12");
        assert_eq!(tick_label(0.001), "0.001");
        assert_eq!(axis_label(-1.11e-16, 1.0), "0");
        assert_eq!(axis_label(0.2, 1.0), "0.2");
        assert_eq!(axis_label(-2.0, 100.0), "-2");
        assert_eq!(subscript(12), "₁₂");
        assert_eq!(subscript(0), "₀");
    }
}
