//! The state trajectories of a run, one panel per subsystem sharing the time axis (Figs. 5, 7, 9, 11): `x_i1` solid,
//! `x_i2` dashed, windows shaded on the panels of the channels they attack; a run that diverged ends at a red line,
//! the rest grey, its y ranges taken before `0.8 · t_div` so the final escape does not flatten the rest.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use resilient_output::DivergenceSummary;
use resilient_plot::clip::{Clipped, clip_to_band};
use resilient_plot::layout::{
    LEGEND_ROW, NOTE_LINE, RIGHT_MARGIN, SHADE, SUBTITLE_FONT, TEXT_FONT, TEXT_WIDTH, TICK_FONT, WIDTH, X_AXIS,
    Y_LABELS, draw_header, draw_notes, header_height,
};
use resilient_plot::legend::{LegendItem, draw_legend, legend_rows};
use resilient_plot::text::wrap;
use resilient_plot::{FONT, Figure, PlotError, axis_label, draw_error, subscript};
use resilient_text::number;

use super::run_plot::{RunPlot, state_column};
use super::{DIVERGENCE, STOPPED, kind_colour, kinds_present};

/// Line colours and dash patterns of x_i1 … x_i4 (dash, gap in px; `None` solid).
const LINES: [(RGBColor, Option<(u32, u32)>); 4] = [
    (RGBColor(0, 0, 0), None),
    (RGBColor(0, 90, 170), Some((14, 8))),
    (RGBColor(150, 40, 110), Some((4, 6))),
    (RGBColor(100, 100, 100), Some((24, 8))),
];

/// At most this many states of a subsystem are drawn.
pub const MAX_STATES_DRAWN: usize = LINES.len();

/// The height of one panel's plot in px.
const PANEL_HEIGHT: u32 = 220;
/// The height of the caption above each panel in px.
const PANEL_CAPTION: u32 = 34;

/// `x₁₂` for (1, 2); `x₁₀,₁` when either index has two digits.
pub fn state_symbol(i: usize, k: usize) -> String {
    if i < 10 && k < 10 {
        format!("x{}{}", subscript(i), subscript(k))
    } else {
        format!("x{},{}", subscript(i), subscript(k))
    }
}

/// The state trajectories of up to four subsystems, one panel each, sharing the time axis (Figs. 5, 7, 9, 11).
#[derive(Debug, Clone)]
pub struct StatesFigure<'a> {
    /// The run.
    pub run: &'a RunPlot,
    /// Which of the run's recorded subsystems to draw (indices into [`RunPlot::subsystems`]), one panel each.
    pub panels: Vec<usize>,
    /// The title (`Fig. 7 (ours): bounded duration`).
    pub title: String,
    /// Lines under the title.
    pub subtitle: Vec<String>,
    /// The unit of x_ik at index k − 1 (empty: none known).
    pub units: Vec<String>,
}

/// The y range of a panel and whether it clips the curves.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PanelRange {
    low: f64,
    high: f64,
    clipped: bool,
}

impl<'a> StatesFigure<'a> {
    fn legend_items(&self) -> Vec<LegendItem> {
        let mut items = Vec::new();
        let order = self.run.max_order().min(MAX_STATES_DRAWN);
        for k in 0..order {
            let (colour, dash) = LINES[k];
            let unit = self.units.get(k).filter(|u| !u.is_empty()).map(|u| format!(" ({u})")).unwrap_or_default();
            let what = match (self.units.get(k).map(String::as_str), k) {
                (Some("rad"), _) => "angle ",
                (Some("rad/s"), _) => "velocity ",
                _ => "",
            };
            items.push(LegendItem::Line(colour, dash, format!("{what}xᵢ{}{unit}", subscript(k + 1))));
        }
        for kind in kinds_present(&self.run.windows) {
            items.push(LegendItem::Swatch(kind_colour(&kind), format!("{kind} window")));
        }
        if let Some(d) = &self.run.divergence {
            items.push(LegendItem::Mark(
                DIVERGENCE,
                format!("diverged at t = {} s: the run stops, its curves end", number::short(d.time)),
            ));
        }
        items
    }

    fn notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        let ranges: Vec<PanelRange> = self.panels.iter().map(|&p| self.range(p)).collect();
        let partial = self
            .run
            .windows
            .iter()
            .any(|w| self.panels.iter().any(|&p| !w.channels.contains(&self.run.subsystems[p].subsystem)));
        if partial {
            let text = "Each window is shaded on the panels of the channels it attacks; what a replayed or corrupted \
                        channel carries also reaches every controller that reads it.";
            notes.extend(wrap(text, TEXT_WIDTH, SUBTITLE_FONT));
        }
        if let Some(d) = &self.run.divergence {
            let clipped = ranges.iter().any(|r| r.clipped);
            let mut text = format!(
                "The run diverged at t = {} s ({}), {} into the horizon of {} s: its curves end there, and the \
                 time axis stops at {} s (grey: no data).",
                number::short(d.time),
                divergence_cause(d),
                number::percent(d.time / self.run.horizon),
                number::short(self.run.horizon),
                number::short(self.time_end()),
            );
            if clipped {
                text.push_str(
                    " Each y axis shows its curves before 0.8·t_div widened by a quarter each side; ▲/▼ marks \
                     where a curve first leaves the plot.",
                );
            }
            notes.extend(wrap(&text, TEXT_WIDTH, SUBTITLE_FONT));
        }
        notes
    }

    /// The end of the time axis: the horizon, or shortly after the divergence (a quarter of its time, at least
    /// 0.5 s), so the dynamics before it stay readable.
    fn time_end(&self) -> f64 {
        match &self.run.divergence {
            Some(d) => self.run.horizon.min(d.time + (0.25 * d.time).max(0.5)),
            None => self.run.horizon,
        }
    }

    fn range(&self, panel: usize) -> PanelRange {
        let subsystem = &self.run.subsystems[panel];
        let cut = self.run.divergence.as_ref().map(|d| 0.8 * d.time);
        let mut low: f64 = 0.0;
        let mut high: f64 = 0.0;
        let mut full_low: f64 = 0.0;
        let mut full_high: f64 = 0.0;
        for states in subsystem.states.iter().take(MAX_STATES_DRAWN) {
            for (t, v) in self.run.time.iter().zip(states) {
                full_low = full_low.min(*v);
                full_high = full_high.max(*v);
                if cut.is_none_or(|c| *t <= c) {
                    low = low.min(*v);
                    high = high.max(*v);
                }
            }
        }
        let pad = |low: f64, high: f64, fraction: f64| {
            let span = (high - low).max(1e-9);
            (low - fraction * span, high + fraction * span)
        };
        let (mut low_out, mut high_out) = if cut.is_some() { pad(low, high, 0.25) } else { pad(low, high, 0.06) };
        let clipped = full_low < low_out || full_high > high_out;
        if !clipped {
            (low_out, high_out) = pad(full_low, full_high, 0.06);
        }
        if high_out - low_out < 1e-6 {
            (low_out, high_out) = (low_out - 1.0, high_out + 1.0);
        }
        PanelRange { low: low_out, high: high_out, clipped }
    }
}

/// `x₃₂ escaped` / `x₂₂ became non-finite` / `x₃₁ = 1.2e6` / `the adaptive step collapsed`.
fn divergence_cause(d: &DivergenceSummary) -> String {
    let signal = state_column(&d.state).map_or(d.state.clone(), |(i, k)| state_symbol(i, k));
    match d.value {
        _ if d.state == "step size" => "the adaptive step size collapsed".into(),
        Some(v) => format!("{signal} = {}", number::short(v)),
        None if d.largest_state.as_deref() == Some(d.state.as_str()) => format!("{signal} escaped"),
        None => format!("{signal} became non-finite"),
    }
}

impl Figure for StatesFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let legend = legend_rows(&self.legend_items(), TEXT_WIDTH).len() as u32;
        let notes = self.notes().len() as u32;
        let panels = self.panels.len().max(1) as u32;
        (
            WIDTH,
            header_height(&self.subtitle)
                + legend * LEGEND_ROW
                + 8
                + panels * (PANEL_HEIGHT + PANEL_CAPTION)
                + X_AXIS
                + notes * NOTE_LINE
                + 14,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(draw_error)?;
        let legend = legend_rows(&self.legend_items(), TEXT_WIDTH);
        let top = draw_header(root, &self.title, &self.subtitle)?;
        draw_legend(root, &legend, top)?;
        let mut y = top + (legend.len() as u32 * LEGEND_ROW) as i32 + 8;
        let horizon = self.time_end();
        let caption_style =
            TextStyle::from((FONT, TEXT_FONT).into_font()).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Bottom));
        for (p, &panel) in self.panels.iter().enumerate() {
            let last = p + 1 == self.panels.len();
            let subsystem = &self.run.subsystems[panel];
            let order = subsystem.states.len().min(MAX_STATES_DRAWN);
            let symbols: Vec<String> = (0..order)
                .map(|k| {
                    let unit =
                        self.units.get(k).filter(|u| !u.is_empty()).map(|u| format!(" ({u})")).unwrap_or_default();
                    format!("{}{unit}", state_symbol(subsystem.subsystem, k + 1))
                })
                .collect();
            let mut caption = format!("subsystem {}: {}", subsystem.subsystem, symbols.join(", "));
            if subsystem.states.len() > MAX_STATES_DRAWN {
                caption.push_str(&format!(" (first {MAX_STATES_DRAWN} of {} states)", subsystem.states.len()));
            }
            root.draw_text(&caption, &caption_style, (Y_LABELS as i32 + 4, y + PANEL_CAPTION as i32 - 4))
                .map_err(draw_error)?;
            y += PANEL_CAPTION as i32;
            let height = PANEL_HEIGHT + if last { X_AXIS } else { 0 };
            let area = root.clone().shrink((0, y), (WIDTH, height));
            y += PANEL_HEIGHT as i32;
            let range = self.range(panel);
            let mut chart = ChartBuilder::on(&area)
                .margin_right(RIGHT_MARGIN)
                .margin_top(6)
                .x_label_area_size(if last { X_AXIS } else { 0 })
                .y_label_area_size(Y_LABELS)
                .build_cartesian_2d(0.0..horizon, range.low..range.high)
                .map_err(draw_error)?;
            let span = range.high - range.low;
            let y_formatter = |v: &f64| axis_label(*v, span);
            let x_formatter = |v: &f64| axis_label(*v, horizon);
            let mut mesh = chart.configure_mesh();
            mesh.disable_x_mesh()
                .bold_line_style(RGBColor(225, 225, 225).stroke_width(1))
                .light_line_style(TRANSPARENT)
                .label_style((FONT, TICK_FONT))
                .axis_desc_style((FONT, TEXT_FONT))
                .x_labels(9)
                .y_labels(8)
                .x_label_formatter(&x_formatter)
                .y_label_formatter(&y_formatter);
            if last {
                mesh.x_desc("time t (s)");
            }
            mesh.draw().map_err(draw_error)?;
            // Windows, then the stopped part, then the zero line and the curves on top.
            // A window is shaded on the panels of the channels it attacks (the note under the figure says so).
            for w in self.run.windows.iter().filter(|w| w.channels.contains(&subsystem.subsystem)) {
                let end = w.end.min(horizon);
                if end > w.start {
                    let colour = kind_colour(&w.kind).mix(SHADE);
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(w.start, range.low), (end, range.high)],
                            colour.filled(),
                        )))
                        .map_err(draw_error)?;
                }
            }
            if let Some(d) = &self.run.divergence {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(d.time, range.low), (horizon, range.high)],
                        STOPPED.filled(),
                    )))
                    .map_err(draw_error)?;
            }
            if range.low < 0.0 && range.high > 0.0 {
                chart
                    .draw_series(LineSeries::new([(0.0, 0.0), (horizon, 0.0)], RGBColor(150, 150, 150).stroke_width(1)))
                    .map_err(draw_error)?;
            }
            for (k, values) in subsystem.states.iter().take(MAX_STATES_DRAWN).enumerate().rev() {
                let (colour, dash) = LINES[k];
                let style = ShapeStyle { color: colour.to_rgba(), filled: false, stroke_width: 3 };
                let Clipped { pieces, exits } = clip_to_band(&self.run.time, values, range.low, range.high);
                for piece in pieces {
                    match dash {
                        None => chart.draw_series(LineSeries::new(piece, style)).map_err(draw_error)?,
                        Some((size, gap)) => {
                            chart.draw_series(DashedLineSeries::new(piece, size, gap, style)).map_err(draw_error)?
                        }
                    };
                }
                // The first exit only: where the curve leaves the plot (later ones would clutter an oscillation).
                for (t, up) in exits.into_iter().take(1) {
                    let (px, py) = chart.backend_coord(&(t, if up { range.high } else { range.low }));
                    let (tip, base) = if up { (py - 2, py + 14) } else { (py + 2, py - 14) };
                    let triangle = vec![(px, tip), (px - 8, base), (px + 8, base)];
                    root.draw(&Polygon::new(triangle, colour.filled())).map_err(draw_error)?;
                }
            }
            if let Some(d) = &self.run.divergence {
                chart
                    .draw_series(LineSeries::new(
                        [(d.time, range.low), (d.time, range.high)],
                        DIVERGENCE.stroke_width(4),
                    ))
                    .map_err(draw_error)?;
            }
        }
        let notes = self.notes();
        draw_notes(root, &notes, y + X_AXIS as i32)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_symbols() {
        assert_eq!(state_symbol(1, 2), "x₁₂");
        assert_eq!(state_symbol(10, 1), "x₁₀,₁");
    }
}
