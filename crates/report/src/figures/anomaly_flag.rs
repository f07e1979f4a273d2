//! The anomaly flag `J(t)` of a schedule over the horizon (Figs. 4, 6, 8, 10): windows shaded by kind, the step of
//! `J`, each active interval's duration above it and the resting times between them where they fit.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use resilient_output::WindowSummary;
use resilient_plot::layout::{
    LEGEND_ROW, RIGHT_MARGIN, SHADE, TEXT_FONT, TEXT_WIDTH, TICK_FONT, WIDTH, X_AXIS, Y_LABELS, draw_header,
    header_height,
};
use resilient_plot::legend::{LegendItem, draw_legend, legend_rows};
use resilient_plot::text::text_width;
use resilient_plot::{FONT, Figure, PlotError, axis_label, draw_error};
use resilient_text::number;

use super::schedule::active_intervals;
use super::{kind_colour, kinds_present};

/// The anomaly flag `J(t)` of a schedule over the horizon, with the windows shaded by kind and their durations
/// and resting times written on (Figs. 4, 6, 8, 10).
#[derive(Debug, Clone)]
pub struct AnomalyFlagFigure<'a> {
    /// The windows.
    pub windows: &'a [WindowSummary],
    /// The horizon `T` in seconds.
    pub horizon: f64,
    /// The title.
    pub title: String,
    /// Lines under the title.
    pub subtitle: Vec<String>,
}

const FLAG_PLOT: u32 = 300;

/// The resting-time label in form 0 (`tᵣ = 5.8 s`), 1 (`5.8 s`) or 2 (`5.8`).
fn resting_text(seconds: f64, form: usize) -> String {
    match form {
        0 => format!("tᵣ = {} s", number::short(seconds)),
        1 => format!("{} s", number::short(seconds)),
        _ => number::short(seconds),
    }
}

impl AnomalyFlagFigure<'_> {
    /// The most explicit form of the resting-time labels that fits every gap between the active intervals, and
    /// the gaps; `None` when even the shortest form does not fit them all (the subtitle then lists them).
    fn resting_labels(&self, pixels_per_second: f64) -> Option<(usize, Vec<f64>)> {
        let intervals = active_intervals(self.windows, self.horizon);
        let gaps: Vec<f64> = intervals.windows(2).map(|p| p[1].0 - p[0].1).collect();
        if gaps.is_empty() {
            return None;
        }
        (0..3)
            .find(|&form| {
                gaps.iter()
                    .all(|g| (text_width(&resting_text(*g, form), TICK_FONT) as f64) < g * pixels_per_second - 12.0)
            })
            .map(|form| (form, gaps))
    }

    /// Pixels per second of the plot (its width less the axis areas and margins).
    fn pixels_per_second(&self) -> f64 {
        (WIDTH - Y_LABELS - RIGHT_MARGIN) as f64 / self.horizon
    }

    /// The subtitle, with the resting times appended when they do not fit on the plot.
    fn subtitle_lines(&self) -> Vec<String> {
        let mut lines = self.subtitle.clone();
        let intervals = active_intervals(self.windows, self.horizon);
        if intervals.len() > 1 && self.resting_labels(self.pixels_per_second()).is_none() {
            let gaps: Vec<String> = intervals.windows(2).map(|p| number::short(p[1].0 - p[0].1)).collect();
            lines.push(format!("resting times tᵣ: {} s", gaps.join(", ")));
        }
        lines
    }

    fn legend_items(&self) -> Vec<LegendItem> {
        let mut items = vec![LegendItem::Line(BLACK, None, "J(t): 1 anomalous, 0 normal".into())];
        for kind in kinds_present(self.windows) {
            items.push(LegendItem::Swatch(kind_colour(&kind), format!("{kind} window")));
        }
        items
    }
}

impl Figure for AnomalyFlagFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let legend = legend_rows(&self.legend_items(), TEXT_WIDTH).len() as u32;
        (WIDTH, header_height(&self.subtitle_lines()) + legend * LEGEND_ROW + 8 + FLAG_PLOT + X_AXIS + 10)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(draw_error)?;
        let legend = legend_rows(&self.legend_items(), TEXT_WIDTH);
        let top = draw_header(root, &self.title, &self.subtitle_lines())?;
        draw_legend(root, &legend, top)?;
        let y = top + (legend.len() as u32 * LEGEND_ROW) as i32 + 8;
        let area = root.clone().shrink((0, y), (WIDTH, FLAG_PLOT + X_AXIS));
        let horizon = self.horizon;
        let (low, high) = (-0.12, 1.42);
        let mut chart = ChartBuilder::on(&area)
            .margin_right(RIGHT_MARGIN)
            .margin_top(6)
            .margin_left(10)
            .x_label_area_size(X_AXIS)
            .y_label_area_size(Y_LABELS - 10)
            .build_cartesian_2d(0.0..horizon, low..high)
            .map_err(draw_error)?;
        let x_formatter = |v: &f64| axis_label(*v, horizon);
        chart
            .configure_mesh()
            .disable_mesh()
            .label_style((FONT, TICK_FONT))
            .axis_desc_style((FONT, TEXT_FONT))
            .x_labels(9)
            .y_labels(0)
            .x_label_formatter(&x_formatter)
            .x_desc("time t (s)")
            .y_desc("J(t)")
            .draw()
            .map_err(draw_error)?;
        // J takes the values 0 and 1 only: those are the ticks, drawn here rather than left to plotters' choice.
        let tick_style =
            TextStyle::from((FONT, TICK_FONT).into_font()).color(&BLACK).pos(Pos::new(HPos::Right, VPos::Center));
        for (level, text) in [(0.0, "0"), (1.0, "1")] {
            chart
                .draw_series(LineSeries::new([(0.0, level), (horizon, level)], RGBColor(225, 225, 225).stroke_width(1)))
                .map_err(draw_error)?;
            let (px, py) = chart.backend_coord(&(0.0, level));
            root.draw(&PathElement::new(vec![(px - 6, py), (px, py)], BLACK.stroke_width(1))).map_err(draw_error)?;
            root.draw_text(text, &tick_style, (px - 10, py)).map_err(draw_error)?;
        }
        for w in self.windows {
            let end = w.end.min(horizon);
            if end > w.start {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(w.start, low), (end, high)],
                        kind_colour(&w.kind).mix(SHADE).filled(),
                    )))
                    .map_err(draw_error)?;
            }
        }
        let intervals = active_intervals(self.windows, horizon);
        let mut step = vec![(0.0, 0.0)];
        for &(a, b) in &intervals {
            step.extend([(a, 0.0), (a, 1.0), (b, 1.0), (b, 0.0)]);
        }
        step.push((horizon, 0.0));
        chart.draw_series(LineSeries::new(step, BLACK.stroke_width(3))).map_err(draw_error)?;
        // Durations above the windows, resting times in the gaps, where the text fits.
        let label =
            TextStyle::from((FONT, TICK_FONT).into_font()).color(&BLACK).pos(Pos::new(HPos::Center, VPos::Bottom));
        let pixels_per_second = self.pixels_per_second();
        let mut previous_right = i32::MIN;
        for &(a, b) in &intervals {
            let text = format!("{} s", number::short(b - a));
            let (px, py) = chart.backend_coord(&(0.5 * (a + b), 1.0));
            let half = text_width(&text, TICK_FONT) as i32 / 2;
            if px - half > previous_right + 6 {
                root.draw_text(&text, &label, (px, py - 8)).map_err(draw_error)?;
                previous_right = px + half;
            }
        }
        let rest_style = TextStyle::from((FONT, TICK_FONT).into_font())
            .color(&RGBColor(40, 40, 40))
            .pos(Pos::new(HPos::Center, VPos::Bottom));
        if let Some((form, _)) = self.resting_labels(pixels_per_second) {
            for pair in intervals.windows(2) {
                let (a, b) = (pair[0].1, pair[1].0);
                let text = resting_text(b - a, form);
                let (xa, ya) = chart.backend_coord(&(a, 0.42));
                let (xb, _) = chart.backend_coord(&(b, 0.42));
                let arrow = RGBColor(40, 40, 40).stroke_width(2);
                root.draw(&PathElement::new(vec![(xa + 3, ya), (xb - 3, ya)], arrow)).map_err(draw_error)?;
                for (x, dir) in [(xa + 3, 1), (xb - 3, -1)] {
                    root.draw(&PathElement::new(vec![(x + 9 * dir, ya - 6), (x, ya), (x + 9 * dir, ya + 6)], arrow))
                        .map_err(draw_error)?;
                }
                root.draw_text(&text, &rest_style, ((xa + xb) / 2, ya - 8)).map_err(draw_error)?;
            }
        }
        Ok(())
    }
}
