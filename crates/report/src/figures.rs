//! The paper's figures drawn from one run: the anomaly flag `J(t)` of its schedule (Figs. 4, 6, 8, 10) and the
//! state trajectories `x_i1, x_i2` of its subsystems (Figs. 5, 7, 9, 11), as [`Figure`]s for SVG and PNG.
//!
//! Both are drawn from what a run writes — its [`RunSummary`] (the schedule, the divergence) and its
//! [`Trajectory`] — so `resilient paper` (from runs in memory) and `resilient plot` (from a run directory) draw the
//! same figures. They are laid out for the paper's column width: 1000 px wide, meant to be shown 3.3 in wide, with
//! text of 6–8 pt at that size.
//!
//! * Anomaly windows are shaded by kind ([`kind_colour`]: the colour of the kind's descriptor), with a legend above
//!   the plots, never over the data.
//! * A run that diverged ends at the divergence time: a red line marks it, the rest of the horizon is grey and
//!   says so, and each panel's y range is the range of its curves before `0.8 · t_div` (plus a quarter on each
//!   side), so the final escape does not flatten everything else; a triangle marks where a curve leaves the plot.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use resilient_output::{DivergenceSummary, RunSummary, WindowSummary};
use resilient_plot::{FONT, Figure, PlotError, draw_error, tick_label};
use resilient_simulation::Trajectory;
use resilient_text::number;

/// The anomaly kinds, in the order of the legend: the registry's.
pub fn anomaly_kinds() -> Vec<&'static str> {
    resilient_anomaly::registry::names()
}

/// The shading colour of an anomaly kind, from its descriptor (the built-in kinds take the Okabe–Ito palette,
/// distinguishable by most colour-blind readers); grey for a kind not in the registry.
pub fn kind_colour(kind: &str) -> RGBColor {
    match resilient_anomaly::registry::find(kind) {
        Some(descriptor) => RGBColor(descriptor.colour.red, descriptor.colour.green, descriptor.colour.blue),
        None => RGBColor(150, 150, 150),
    }
}

/// How strongly a window's colour shades the plot (the rest is white).
const SHADE: f64 = 0.32;
/// The colour of the divergence line.
pub const DIVERGENCE: RGBColor = RGBColor(180, 20, 20);
/// The background after a divergence: no data.
pub const STOPPED: RGBColor = RGBColor(228, 228, 228);

/// Why a run's figures cannot be drawn.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The trajectory lacks a column the figures need.
    #[error("the trajectory has no column `{0}`")]
    MissingColumn(String),
    /// The trajectory holds no state column `x{{i}}_{{k}}`.
    #[error("the trajectory has no state column (x1_1, x1_2, …)")]
    NoStates,
    /// The trajectory holds no row.
    #[error("the trajectory has no sample")]
    Empty,
    /// A value the figures need is not a finite number.
    #[error("{0}")]
    NotFinite(String),
    /// Drawing or writing failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// The recorded states `x_i1 … x_in` of one subsystem.
#[derive(Debug, Clone, PartialEq)]
pub struct SubsystemStates {
    /// The subsystem number `i` (1-based).
    pub subsystem: usize,
    /// `states[k - 1]` is `x_ik` at every sample.
    pub states: Vec<Vec<f64>>,
}

/// Everything the figures of one run show, read from its summary and trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct RunPlot {
    /// The scenario's name.
    pub scenario: String,
    /// Its one-line description.
    pub description: String,
    /// The horizon `T` in seconds: the time axis runs from 0 to `T`, also when the run stopped earlier.
    pub horizon: f64,
    /// The anomaly windows.
    pub windows: Vec<WindowSummary>,
    /// Where the run diverged, if it did.
    pub divergence: Option<DivergenceSummary>,
    /// The sample times.
    pub time: Vec<f64>,
    /// The recorded subsystems, in order.
    pub subsystems: Vec<SubsystemStates>,
}

/// `x{i}_{k}` → `(i, k)`.
fn state_column(name: &str) -> Option<(usize, usize)> {
    let (i, k) = name.strip_prefix('x')?.split_once('_')?;
    Some((i.parse().ok()?, k.parse().ok()?))
}

impl RunPlot {
    /// Reads the figures' data from a run's summary and trajectory (columns `t` and `x{i}_{k}`).
    pub fn new(summary: &RunSummary, trajectory: &Trajectory) -> Result<Self, FigureError> {
        let t_index = trajectory.column_index("t").ok_or_else(|| FigureError::MissingColumn("t".into()))?;
        if trajectory.is_empty() {
            return Err(FigureError::Empty);
        }
        let mut columns: Vec<((usize, usize), usize)> = trajectory
            .columns()
            .iter()
            .enumerate()
            .filter_map(|(index, name)| state_column(name).map(|ik| (ik, index)))
            .collect();
        if columns.is_empty() {
            return Err(FigureError::NoStates);
        }
        columns.sort();
        let time: Vec<f64> = trajectory.rows().map(|row| row[t_index]).collect();
        let mut subsystems: Vec<SubsystemStates> = Vec::new();
        for ((i, _), index) in columns {
            let values: Vec<f64> = trajectory.rows().map(|row| row[index]).collect();
            if let Some(bad) = values.iter().position(|v| !v.is_finite()) {
                return Err(FigureError::NotFinite(format!(
                    "{} at t = {} is not a finite number",
                    trajectory.columns()[index],
                    time[bad]
                )));
            }
            match subsystems.last_mut() {
                Some(last) if last.subsystem == i => last.states.push(values),
                _ => subsystems.push(SubsystemStates { subsystem: i, states: vec![values] }),
            }
        }
        if let Some(bad) = time.iter().find(|v| !v.is_finite()) {
            return Err(FigureError::NotFinite(format!("a sample time is {bad}")));
        }
        if !(summary.horizon.is_finite() && summary.horizon > 0.0) {
            return Err(FigureError::NotFinite(format!("the horizon is {}", summary.horizon)));
        }
        Ok(Self {
            scenario: summary.scenario.clone(),
            description: summary.description.clone(),
            horizon: summary.horizon,
            windows: summary.schedule.clone(),
            divergence: summary.diverged.clone(),
            time,
            subsystems,
        })
    }

    /// The largest order among the recorded subsystems.
    pub fn max_order(&self) -> usize {
        self.subsystems.iter().map(|s| s.states.len()).max().unwrap_or(0)
    }
}

/// A tick label; a tick within a millionth of the axis span of zero is `0` (plotters' ticks carry rounding
/// residues such as `-1.1e-16`).
pub fn axis_label(value: f64, span: f64) -> String {
    if value.abs() <= 1e-6 * span.abs() { "0".into() } else { tick_label(value) }
}

/// The units of the paper's pendulum states: angle x_i1 in rad, angular velocity x_i2 in rad/s.
pub fn pendulum_units() -> Vec<String> {
    vec!["rad".into(), "rad/s".into()]
}

/// The units of a scenario's states: the paper's pendulums (`paper:…`, `network:…`) have rad and rad/s; other
/// scenarios have none known.
pub fn units_for_scenario(name: &str) -> Vec<String> {
    if name.starts_with("paper:") || name.starts_with("network:") { pendulum_units() } else { vec![] }
}

const SUBSCRIPTS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];

fn subscript(n: usize) -> String {
    n.to_string().chars().map(|c| SUBSCRIPTS[c.to_digit(10).expect("a digit") as usize]).collect()
}

/// `x₁₂` for (1, 2); `x₁₀,₁` when either index has two digits.
pub fn state_symbol(i: usize, k: usize) -> String {
    if i < 10 && k < 10 {
        format!("x{}{}", subscript(i), subscript(k))
    } else {
        format!("x{},{}", subscript(i), subscript(k))
    }
}

/// `1–3` for consecutive channels, `1, 3, 4` otherwise (1-based in, as written).
pub fn channels_text(channels: &[usize]) -> String {
    resilient_text::list::list(channels)
}

/// A kind's parameters in words: `τ = 0.18 s` for replay, `offset1 = 0.5, offset2 = 0` otherwise.
fn parameters_text(window: &WindowSummary) -> String {
    window
        .parameters
        .iter()
        .map(|(name, value)| match name.as_str() {
            "delay" => format!("τ = {} s", number::short(*value)),
            _ => format!("{name} = {}", number::short(*value)),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The schedule in a line: `6 replay windows (τ = 0.18 s) of 0.63 s on channels 1–3`.
pub fn schedule_text(windows: &[WindowSummary]) -> String {
    if windows.is_empty() {
        return "no anomaly".into();
    }
    let mut groups: Vec<(String, Vec<f64>, usize)> = Vec::new();
    for w in windows {
        let parameters = parameters_text(w);
        let parameters = if parameters.is_empty() { String::new() } else { format!(" ({parameters})") };
        let key =
            format!("{}{parameters} on channel{} {}", w.kind, plural(w.channels.len()), channels_text(&w.channels));
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(group) => {
                group.1.push(w.duration);
                group.2 += 1;
            }
            None => groups.push((key, vec![w.duration], 1)),
        }
    }
    let parts: Vec<String> = groups
        .iter()
        .map(|(key, durations, count)| {
            let same = durations.iter().all(|d| (d - durations[0]).abs() < 1e-12);
            let (kind, rest) = key.split_once(' ').unwrap_or((key, ""));
            let length = if same {
                format!("of {} s", number::short(durations[0]))
            } else {
                format!("of {} s", durations.iter().map(|d| number::short(*d)).collect::<Vec<_>>().join(", "))
            };
            let windows = if *count == 1 { "window" } else { "windows" };
            format!("{count} {kind} {windows} {length} {rest}")
        })
        .collect();
    parts.join("; ")
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// Line colours and dash patterns of x_i1 … x_i4 (dash, gap in px; `None` solid).
const LINES: [(RGBColor, Option<(u32, u32)>); 4] = [
    (RGBColor(0, 0, 0), None),
    (RGBColor(0, 90, 170), Some((14, 8))),
    (RGBColor(150, 40, 110), Some((4, 6))),
    (RGBColor(100, 100, 100), Some((24, 8))),
];

/// At most this many states of a subsystem are drawn.
pub const MAX_STATES_DRAWN: usize = LINES.len();

const WIDTH: u32 = 1000;
const TITLE_FONT: u32 = 32;
const SUBTITLE_FONT: u32 = 23;
const TEXT_FONT: u32 = 24;
const TICK_FONT: u32 = 23;
const LEGEND_ROW: u32 = 36;
const PANEL_HEIGHT: u32 = 220;
const PANEL_CAPTION: u32 = 34;
const X_AXIS: u32 = 66;
const NOTE_LINE: u32 = 30;
const Y_LABELS: u32 = 92;
const RIGHT_MARGIN: u32 = 26;

/// One entry of a legend.
#[derive(Debug, Clone, PartialEq)]
enum LegendItem {
    /// A line sample: colour, dash pattern, label.
    Line(RGBColor, Option<(u32, u32)>, String),
    /// A shaded swatch.
    Swatch(RGBColor, String),
    /// A vertical line (the divergence).
    Mark(RGBColor, String),
}

impl LegendItem {
    fn label(&self) -> &str {
        match self {
            LegendItem::Line(_, _, l) | LegendItem::Swatch(_, l) | LegendItem::Mark(_, l) => l,
        }
    }

    /// Width in px: the sample, a gap, the text and the space before the next item.
    fn width(&self) -> u32 {
        let sample = match self {
            LegendItem::Line(..) => 56,
            LegendItem::Swatch(..) => 30,
            LegendItem::Mark(..) => 18,
        };
        sample + 10 + text_width(self.label(), TEXT_FONT) + 30
    }
}

/// The width of `text` in the embedded font at `font` px (measured by the font's own metrics; an estimate of
/// 0.62 em per character if the font cannot measure it).
fn text_width(text: &str, font: u32) -> u32 {
    resilient_plot::register_font();
    match (FONT, font).into_font().box_size(text) {
        Ok((width, _)) => width,
        Err(_) => (text.chars().count() as f64 * 0.62 * font as f64).ceil() as u32,
    }
}

/// Lays the items out in rows that fit `width`; returns each row's items.
fn legend_rows(items: &[LegendItem], width: u32) -> Vec<Vec<LegendItem>> {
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

fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    rows: &[Vec<LegendItem>],
    top: i32,
) -> Result<(), PlotError> {
    let text = TextStyle::from((FONT, TEXT_FONT).into_font()).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    for (r, row) in rows.iter().enumerate() {
        let y = top + (r as u32 * LEGEND_ROW) as i32 + (LEGEND_ROW / 2) as i32;
        let mut left = 24;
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

/// The subtitle lines wrapped to the figure's width.
fn wrapped(subtitle: &[String]) -> Vec<String> {
    subtitle.iter().flat_map(|line| wrap(line, WIDTH - 48, SUBTITLE_FONT)).collect()
}

fn draw_header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &[String],
) -> Result<i32, PlotError> {
    let subtitle = wrapped(subtitle);
    let title_style =
        TextStyle::from((FONT, TITLE_FONT).into_font()).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Top));
    root.draw_text(title, &title_style, (24, 12)).map_err(draw_error)?;
    let mut y = 12 + TITLE_FONT as i32 + 10;
    let sub_style = TextStyle::from((FONT, SUBTITLE_FONT).into_font())
        .color(&RGBColor(60, 60, 60))
        .pos(Pos::new(HPos::Left, VPos::Top));
    for line in &subtitle {
        root.draw_text(line, &sub_style, (24, y)).map_err(draw_error)?;
        y += SUBTITLE_FONT as i32 + 8;
    }
    Ok(y + 4)
}

fn header_height(subtitle: &[String]) -> u32 {
    12 + TITLE_FONT + 10 + wrapped(subtitle).len() as u32 * (SUBTITLE_FONT + 8) + 4
}

fn draw_notes<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, notes: &[String], top: i32) -> Result<(), PlotError> {
    let style = TextStyle::from((FONT, SUBTITLE_FONT).into_font()).color(&RGBColor(60, 60, 60));
    for (k, note) in notes.iter().enumerate() {
        root.draw_text(note, &style, (24, top + 6 + (k as u32 * NOTE_LINE) as i32)).map_err(draw_error)?;
    }
    Ok(())
}

/// Splits a note into lines that fit the figure's width.
fn wrap(text: &str, width: u32, font: u32) -> Vec<String> {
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
            notes.extend(wrap(text, WIDTH - 48, SUBTITLE_FONT));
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
            notes.extend(wrap(&text, WIDTH - 48, SUBTITLE_FONT));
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

/// The kinds of the windows, in the order of [`anomaly_kinds`] (unknown kinds last).
fn kinds_present(windows: &[WindowSummary]) -> Vec<String> {
    let mut kinds: Vec<String> = Vec::new();
    for kind in anomaly_kinds() {
        if windows.iter().any(|w| w.kind == kind) {
            kinds.push(kind.to_string());
        }
    }
    for w in windows {
        if !kinds.contains(&w.kind) {
            kinds.push(w.kind.clone());
        }
    }
    kinds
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

/// Splits the polyline `(t, v)` into the pieces inside `[low, high]`, with the crossing points interpolated;
/// also returns the points where it leaves the band (`true`: through the top).
#[allow(clippy::type_complexity)]
fn clip(time: &[f64], values: &[f64], low: f64, high: f64) -> (Vec<Vec<(f64, f64)>>, Vec<(f64, bool)>) {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut exits = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let inside = |v: f64| (low..=high).contains(&v);
    let crossing = |t0: f64, v0: f64, t1: f64, v1: f64, level: f64| {
        let s = if v1 == v0 { 0.0 } else { (level - v0) / (v1 - v0) };
        t0 + s * (t1 - t0)
    };
    for k in 0..time.len() {
        let (t, v) = (time[k], values[k]);
        if k == 0 {
            if inside(v) {
                current.push((t, v));
            }
            continue;
        }
        let (tp, vp) = (time[k - 1], values[k - 1]);
        match (inside(vp), inside(v)) {
            (true, true) => current.push((t, v)),
            (true, false) => {
                let level = if v > high { high } else { low };
                let tc = crossing(tp, vp, t, v, level);
                current.push((tc, level));
                pieces.push(std::mem::take(&mut current));
                exits.push((tc, v > high));
            }
            (false, true) => {
                let level = if vp > high { high } else { low };
                current.push((crossing(tp, vp, t, v, level), level));
                current.push((t, v));
            }
            (false, false) => {
                // Straight through the band from one side to the other.
                if (vp > high && v < low) || (vp < low && v > high) {
                    let (enter, leave) = if vp > high { (high, low) } else { (low, high) };
                    let te = crossing(tp, vp, t, v, enter);
                    let tl = crossing(tp, vp, t, v, leave);
                    pieces.push(vec![(te, enter), (tl, leave)]);
                    exits.push((tl, leave == high));
                }
            }
        }
    }
    if current.len() > 1 {
        pieces.push(current);
    }
    (pieces, exits)
}

impl Figure for StatesFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let legend = legend_rows(&self.legend_items(), WIDTH - 48).len() as u32;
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
        let legend = legend_rows(&self.legend_items(), WIDTH - 48);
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
                let (pieces, exits) = clip(&self.run.time, values, range.low, range.high);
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

/// The maximal intervals where at least one window is active, clipped to `[0, horizon]`.
pub fn active_intervals(windows: &[WindowSummary], horizon: f64) -> Vec<(f64, f64)> {
    let mut intervals: Vec<(f64, f64)> =
        windows.iter().map(|w| (w.start.max(0.0), w.end.min(horizon))).filter(|(a, b)| b > a).collect();
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (a, b) in intervals {
        match merged.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => merged.push((a, b)),
        }
    }
    merged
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
        let legend = legend_rows(&self.legend_items(), WIDTH - 48).len() as u32;
        (WIDTH, header_height(&self.subtitle_lines()) + legend * LEGEND_ROW + 8 + FLAG_PLOT + X_AXIS + 10)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(draw_error)?;
        let legend = legend_rows(&self.legend_items(), WIDTH - 48);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_splits_at_the_band_edges() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let v = [0.0, 2.0, 0.0, -4.0, 0.0];
        let (pieces, exits) = clip(&t, &v, -1.0, 1.0);
        assert_eq!(pieces.len(), 3, "{pieces:?}");
        assert_eq!(pieces[0], vec![(0.0, 0.0), (0.5, 1.0)]);
        assert_eq!(pieces[1], vec![(1.5, 1.0), (2.0, 0.0), (2.25, -1.0)]);
        assert_eq!(pieces[2], vec![(3.75, -1.0), (4.0, 0.0)]);
        assert_eq!(exits, vec![(0.5, true), (2.25, false)]);
        // Through the band in one step.
        let (pieces, exits) = clip(&[0.0, 1.0], &[2.0, -2.0], -1.0, 1.0);
        assert_eq!(pieces, vec![vec![(0.25, 1.0), (0.75, -1.0)]]);
        assert_eq!(exits, vec![(0.75, false)]);
    }

    #[test]
    fn symbols_and_texts() {
        assert_eq!(axis_label(-1.11e-16, 1.0), "0");
        assert_eq!(axis_label(0.2, 1.0), "0.2");
        assert_eq!(axis_label(-2.0, 100.0), "-2");
        assert_eq!(state_symbol(1, 2), "x₁₂");
        assert_eq!(state_symbol(10, 1), "x₁₀,₁");
        assert_eq!(channels_text(&[1, 2, 3]), "1–3");
        assert_eq!(channels_text(&[1, 3]), "1, 3");
        assert_eq!(channels_text(&[2]), "2");
        let window = |start: f64, duration: f64, channels: Vec<usize>| WindowSummary {
            start,
            duration,
            end: start + duration,
            kind: resilient_anomaly::kinds::replay::DESCRIPTOR.name.into(),
            parameters: [("delay".to_string(), 0.18)].into_iter().collect(),
            channels,
        };
        let windows = vec![window(0.72, 0.63, vec![1, 2, 3]), window(2.55, 0.63, vec![1, 2, 3])];
        assert_eq!(schedule_text(&windows), "2 replay windows of 0.63 s (τ = 0.18 s) on channels 1–3");
        assert_eq!(active_intervals(&windows, 15.0), vec![(0.72, 0.72 + 0.63), (2.55, 2.55 + 0.63)]);
        let overlapping = vec![window(1.0, 2.0, vec![1]), window(2.0, 2.0, vec![2]), window(14.0, 3.0, vec![1])];
        assert_eq!(active_intervals(&overlapping, 15.0), vec![(1.0, 4.0), (14.0, 15.0)]);
        for kind in anomaly_kinds() {
            let others = anomaly_kinds().into_iter().filter(|k| *k != kind).map(kind_colour);
            assert!(others.into_iter().all(|c| c != kind_colour(kind)), "{kind} has a distinct colour");
        }
    }
}
