//! A heat map over a grid of cells: categorical colours (e.g. diverged) and a continuous colour scale (e.g. MSE),
//! with a colour bar, legend swatches, dashed marker lines (e.g. a theorem's bound) and notes under the plot.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::{ColourScale, FONT, Figure, PlotError, draw_error, superscript_power, tick_label};

/// The height kept above the cells for the labels of vertical markers, in pixels.
const MARKER_LABEL_ROOM: u32 = 26;

/// A dashed line across the plot at an axis value, with a label.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// The axis value.
    pub value: f64,
    /// The label drawn beside the line.
    pub label: String,
}

/// The continuous scale of the heat map and what it shows.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourBar {
    /// What the colours mean (`max_i MSE_i`).
    pub label: String,
    /// The scale.
    pub scale: ColourScale,
    /// The value at the bottom of the bar (a `log10` when `log10`).
    pub low: f64,
    /// The value at the top of the bar.
    pub high: f64,
    /// The bar is logarithmic: `low` and `high` are `log10` of the shown quantity.
    pub log10: bool,
}

/// A heat map of `x.len() × y.len()` cells.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// The title.
    pub title: String,
    /// Lines of text under the plot.
    pub notes: Vec<String>,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// Cell centres along x, increasing.
    pub x: Vec<f64>,
    /// Cell centres along y, increasing.
    pub y: Vec<f64>,
    /// Cell colours, row after row: cell `(i, j)` (x index `i`, y index `j`) is `cells[j * x.len() + i]`.
    pub cells: Vec<RGBColor>,
    /// Categorical swatches, `(label, colour)`.
    pub legend: Vec<(String, RGBColor)>,
    /// The continuous scale, if any cell uses it.
    pub colour_bar: Option<ColourBar>,
    /// Vertical lines at x values.
    pub vertical_markers: Vec<Marker>,
    /// Horizontal lines at y values.
    pub horizontal_markers: Vec<Marker>,
}

/// Cell edges from centres: midpoints, the end cells as wide as their neighbours (one cell: ±5 %, at least ±0.5).
fn edges(centres: &[f64]) -> Vec<f64> {
    match centres.len() {
        0 => vec![0.0, 1.0],
        1 => {
            let half = (centres[0].abs() * 0.05).max(0.5);
            vec![centres[0] - half, centres[0] + half]
        }
        n => {
            let mut edges = Vec::with_capacity(n + 1);
            edges.push(centres[0] - 0.5 * (centres[1] - centres[0]));
            for k in 0..n - 1 {
                edges.push(0.5 * (centres[k] + centres[k + 1]));
            }
            edges.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
            edges
        }
    }
}

const RIGHT_PANEL: u32 = 230;
const TITLE_HEIGHT: u32 = 44;
const NOTE_LINE: u32 = 22;

impl Figure for HeatMap {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (width, height) = self.size;
        root.fill(&WHITE).map_err(draw_error)?;
        let title_style = TextStyle::from((FONT, 22).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
        root.draw_text(&self.title, &title_style, ((width / 2) as i32, (TITLE_HEIGHT / 2) as i32))
            .map_err(draw_error)?;
        let notes_height = if self.notes.is_empty() { 0 } else { NOTE_LINE * self.notes.len() as u32 + 12 };
        let note_style = TextStyle::from((FONT, 15).into_font()).color(&BLACK);
        for (k, note) in self.notes.iter().enumerate() {
            let y = height - notes_height + 6 + NOTE_LINE * k as u32;
            root.draw_text(note, &note_style, (16, y as i32)).map_err(draw_error)?;
        }
        let body = root.margin(TITLE_HEIGHT, notes_height, 0, 0);
        let (plot_area, panel) = body.split_horizontally(width.saturating_sub(RIGHT_PANEL));
        let x_edges = edges(&self.x);
        let y_edges = edges(&self.y);
        let (x0, x1) = (x_edges[0], *x_edges.last().expect("edges"));
        let (y0, y1) = (y_edges[0], *y_edges.last().expect("edges"));
        let label_font = (FONT, 15);
        // Room above the cells for the labels of vertical markers, which would otherwise cover the top row.
        let marker_room = if self.vertical_markers.is_empty() { 0 } else { MARKER_LABEL_ROOM };
        let mut chart = ChartBuilder::on(&plot_area)
            .margin(12)
            .margin_top(12 + marker_room)
            .x_label_area_size(52)
            .y_label_area_size(72)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_error)?;
        let formatter = |v: &f64| tick_label(*v);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .axis_desc_style((FONT, 17))
            .label_style(label_font)
            .x_label_formatter(&formatter)
            .y_label_formatter(&formatter)
            .x_labels(8)
            .y_labels(8)
            .draw()
            .map_err(draw_error)?;
        let nx = self.x.len();
        chart
            .draw_series(self.cells.iter().enumerate().map(|(k, colour)| {
                let (i, j) = (k % nx.max(1), k / nx.max(1));
                Rectangle::new([(x_edges[i], y_edges[j]), (x_edges[i + 1], y_edges[j + 1])], colour.filled())
            }))
            .map_err(draw_error)?;
        // Marker lines: a white halo under a black dashed line, readable on dark and light cells alike.
        let halo = ShapeStyle { color: WHITE.mix(0.9), filled: false, stroke_width: 5 };
        let dash = ShapeStyle { color: BLACK.to_rgba(), filled: false, stroke_width: 2 };
        let marker_font = TextStyle::from((FONT, 15).into_font()).color(&BLACK);
        // Labels go on a light box, in pixels, so they stay readable over any cell colour.
        // (label, anchor in pixels, drawn leftwards of it, above it)
        let mut labels: Vec<(String, (i32, i32), bool, bool)> = Vec::new();
        for marker in &self.vertical_markers {
            let line = [(marker.value, y0), (marker.value, y1)];
            chart.draw_series(LineSeries::new(line, halo)).map_err(draw_error)?;
            chart.draw_series(DashedLineSeries::new(line, 8, 6, dash)).map_err(draw_error)?;
            let right_half = marker.value > 0.5 * (x0 + x1);
            labels.push((marker.label.clone(), chart.backend_coord(&(marker.value, y1)), right_half, true));
        }
        for marker in &self.horizontal_markers {
            let line = [(x0, marker.value), (x1, marker.value)];
            chart.draw_series(LineSeries::new(line, halo)).map_err(draw_error)?;
            chart.draw_series(DashedLineSeries::new(line, 8, 6, dash)).map_err(draw_error)?;
            let (px, py) = chart.backend_coord(&(x0, marker.value));
            labels.push((marker.label.clone(), (px, py - 24), false, false));
        }
        for (label, (px, py), leftwards, above) in labels {
            let (w, h) = root.estimate_text_size(&label, &marker_font).map_err(draw_error)?;
            let (w, h) = (w as i32 + 8, h as i32 + 6);
            let left = if leftwards { px - 6 - w } else { px + 6 };
            let top = if above { py - 2 - h } else { py + 4 };
            root.draw(&Rectangle::new([(left, top), (left + w, top + h)], WHITE.mix(0.88).filled()))
                .map_err(draw_error)?;
            root.draw(&Rectangle::new([(left, top), (left + w, top + h)], BLACK.stroke_width(1)))
                .map_err(draw_error)?;
            root.draw_text(&label, &marker_font, (left + 4, top + 3)).map_err(draw_error)?;
        }
        self.draw_panel(&panel)
    }
}

impl HeatMap {
    fn draw_panel<DB: DrawingBackend>(&self, panel: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let text = TextStyle::from((FONT, 15).into_font()).color(&BLACK);
        let mut y = 24;
        for (label, colour) in &self.legend {
            panel.draw(&Rectangle::new([(10, y), (28, y + 18)], colour.filled())).map_err(draw_error)?;
            panel.draw(&Rectangle::new([(10, y), (28, y + 18)], BLACK.stroke_width(1))).map_err(draw_error)?;
            panel.draw_text(label, &text, (36, y + 1)).map_err(draw_error)?;
            y += 28;
        }
        let Some(bar) = &self.colour_bar else { return Ok(()) };
        y += 14;
        panel.draw_text(&bar.label, &text, (10, y)).map_err(draw_error)?;
        let top = y + 26;
        let (_, panel_height) = panel.dim_in_pixel();
        let bottom = (panel_height as i32 - 40).max(top + 60);
        let steps = 120;
        let span = (bottom - top) as f64;
        for k in 0..steps {
            let a = top + (span * k as f64 / steps as f64) as i32;
            let b = top + (span * (k + 1) as f64 / steps as f64).ceil() as i32;
            let colour = bar.scale.at(1.0 - (k as f64 + 0.5) / steps as f64);
            panel.draw(&Rectangle::new([(10, a), (36, b)], colour.filled())).map_err(draw_error)?;
        }
        panel.draw(&Rectangle::new([(10, top), (36, bottom)], BLACK.stroke_width(1))).map_err(draw_error)?;
        let position = |v: f64| {
            let t = if bar.high > bar.low { (v - bar.low) / (bar.high - bar.low) } else { 0.5 };
            bottom - (t * span) as i32
        };
        let mut ticks: Vec<(f64, String)> = Vec::new();
        let (first, last) = (bar.low.ceil() as i32, bar.high.floor() as i32);
        if bar.log10 && last > first {
            let stride = ((last - first) / 6 + 1).max(1);
            let mut e = first;
            while e <= last {
                ticks.push((e as f64, superscript_power(e)));
                e += stride;
            }
        } else {
            for v in [bar.low, 0.5 * (bar.low + bar.high), bar.high] {
                let shown = if bar.log10 { 10f64.powf(v) } else { v };
                ticks.push((v, significant(shown, 3)));
            }
        }
        let tick_style = text.pos(Pos::new(HPos::Left, VPos::Center));
        for (v, label) in ticks {
            let py = position(v);
            panel.draw(&PathElement::new([(36, py), (42, py)], BLACK.stroke_width(1))).map_err(draw_error)?;
            panel.draw_text(&label, &tick_style, (46, py)).map_err(draw_error)?;
        }
        Ok(())
    }
}

/// `value` with `digits` significant digits, trailing zeros dropped (`0.391`, `12.3`, `1.5e-7`).
fn significant(value: f64, digits: usize) -> String {
    let rounded: f64 = format!("{value:.*e}", digits.saturating_sub(1)).parse().unwrap_or(value);
    tick_label(rounded)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_bar_labels_are_short() {
        assert_eq!(significant(0.890668, 3), "0.891");
        assert_eq!(significant(0.39, 3), "0.39");
    }

    #[test]
    fn edges_surround_the_centres() {
        assert_eq!(edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
        assert_eq!(edges(&[10.0]), vec![9.5, 10.5]);
    }
}
