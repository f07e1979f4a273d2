//! The paper's figures drawn from one run: the anomaly flag `J(t)` of its schedule (Figs. 4, 6, 8, 10) and the
//! state trajectories `x_i1, x_i2` of its subsystems (Figs. 5, 7, 9, 11), as [`Figure`]s for SVG and PNG.
//!
//! Both are drawn from what a run writes — its [`RunSummary`] (the schedule, the divergence) and its
//! [`Trajectory`] — so `resilient paper` (from runs in memory) and `resilient plot` (from a run directory) draw the
//! same figures. They are laid out for the paper's column width with the toolkit of [`resilient_plot::layout`].
//!
//! * Anomaly windows are shaded by kind ([`kind_colour`]: the colour of the kind's descriptor), with a legend above
//!   the plots, never over the data.
//! * A run that diverged ends at the divergence time: a red line marks it, the rest of the horizon is grey and
//!   says so, and each panel's y range is the range of its curves before `0.8 · t_div` (plus a quarter on each
//!   side), so the final escape does not flatten everything else; a triangle marks where a curve leaves the plot.
//!
//! * [`RunPlot`] — what the figures show, read from a run's summary and trajectory;
//! * [`StatesFigure`] — the state trajectories, one panel per subsystem;
//! * [`AnomalyFlagFigure`] — the anomaly flag `J(t)` with durations and resting times written on;
//! * [`schedule_text`] — a schedule in a line, for subtitles and captions;
//! * [`verdict_matrix`] — the verdict at a glance: the claims under each main reading.

mod anomaly_flag;
mod run_plot;
mod schedule;
mod states;
mod verdicts;

pub use anomaly_flag::AnomalyFlagFigure;
pub use run_plot::{FigureError, RunPlot, SubsystemStates};
pub use schedule::{active_intervals, channels_text, schedule_text};
pub use states::{MAX_STATES_DRAWN, StatesFigure, state_symbol};
pub use verdicts::verdict_matrix;

use resilient_output::WindowSummary;
use resilient_plot::RGBColor;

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

/// The colour of the divergence line.
pub const DIVERGENCE: RGBColor = RGBColor(180, 20, 20);
/// The background after a divergence: no data.
pub const STOPPED: RGBColor = RGBColor(228, 228, 228);

/// The units of the paper's pendulum states: angle x_i1 in rad, angular velocity x_i2 in rad/s.
pub fn pendulum_units() -> Vec<String> {
    vec!["rad".into(), "rad/s".into()]
}

/// The units of a scenario's states: the paper's pendulums (`paper:…`, `network:…`) have rad and rad/s; other
/// scenarios have none known.
pub fn units_for_scenario(name: &str) -> Vec<String> {
    if name.starts_with("paper:") || name.starts_with("network:") { pendulum_units() } else { vec![] }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_its_own_colour_and_the_legend_order() {
        for kind in anomaly_kinds() {
            let others = anomaly_kinds().into_iter().filter(|k| *k != kind).map(kind_colour);
            assert!(others.into_iter().all(|c| c != kind_colour(kind)), "{kind} has a distinct colour");
        }
        let window = |kind: &str| WindowSummary {
            start: 0.0,
            duration: 1.0,
            end: 1.0,
            kind: kind.into(),
            parameters: Default::default(),
            channels: vec![1],
        };
        let windows = [window("noise"), window("custom"), window("replay"), window("noise")];
        assert_eq!(kinds_present(&windows), ["replay", "noise", "custom"]);
    }
}
