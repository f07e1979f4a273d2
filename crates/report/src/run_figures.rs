//! The figures of any run: what `resilient plot RUN_DIR` draws from a `resilient simulate --out` directory
//! (`trajectory.csv` and `summary.json`), and what `resilient paper` draws from its runs in memory.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend};
use resilient_output::{ANOMALY_FLAG_FIGURE, RunSummary, STATES_FIGURE};
use resilient_plot::{Figure, PlotError};
use resilient_simulation::Trajectory;

use crate::ReportError;
use crate::figures::{AnomalyFlagFigure, RunPlot, StatesFigure, schedule_text, units_for_scenario};
use resilient_text::number;

/// Subsystems per state figure (one panel each).
pub const PANELS_PER_FIGURE: usize = 4;
/// At most this many state figures are drawn for one run (the first `PANELS_PER_FIGURE × MAX_STATE_FIGURES`
/// recorded subsystems).
pub const MAX_STATE_FIGURES: usize = 25;

/// One of a run's figures.
#[derive(Debug, Clone)]
pub enum RunFigure<'a> {
    /// The anomaly flag J(t).
    Flag(AnomalyFlagFigure<'a>),
    /// State trajectories.
    States(StatesFigure<'a>),
}

impl Figure for RunFigure<'_> {
    fn size(&self) -> (u32, u32) {
        match self {
            RunFigure::Flag(f) => f.size(),
            RunFigure::States(f) => f.size(),
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        match self {
            RunFigure::Flag(f) => f.draw(root),
            RunFigure::States(f) => f.draw(root),
        }
    }
}

/// `RK4 dt = 0.001 s · T = 15 s · Ω = norm · replay: measurements`.
pub fn settings_text(summary: &RunSummary) -> String {
    let integrator = match (summary.integrator.kind.as_str(), summary.integrator.dt) {
        ("rk4", Some(dt)) => format!("RK4 dt = {} s", number::short(dt)),
        ("dp5", _) => format!(
            "DP5 rtol = {}, atol = {}",
            summary.integrator.rtol.map_or("?".into(), number::short),
            summary.integrator.atol.map_or("?".into(), number::short)
        ),
        (kind, _) => kind.to_string(),
    };
    let mut omega: Vec<String> = summary.omega.clone();
    omega.dedup();
    let omega = if omega.len() == 1 { omega[0].clone() } else { "per subsystem".to_string() };
    let mut parts = vec![integrator, format!("T = {} s", number::short(summary.horizon)), format!("Ω = {omega}")];
    if !summary.schedule.is_empty() {
        parts.push(format!("replay: {}", summary.replay));
    }
    parts.join(" · ")
}

/// `converged; MSE x_11…x_41 = …`, `diverged at t = 2.921 s`, `bounded, not converged`.
pub fn outcome_text(summary: &RunSummary) -> String {
    match &summary.diverged {
        Some(d) => format!("diverged at t = {} s", number::short(d.time)),
        None => {
            let shown: Vec<String> = summary.mse.iter().take(6).map(|v| number::short(*v)).collect();
            let more = if summary.mse.len() > 6 { ", …" } else { "" };
            let state = if summary.converged { "converged" } else { "bounded, not converged" };
            format!("{state}; MSE of x_i1: {}{more}", shown.join(", "))
        }
    }
}

/// The figures of one run with generic titles: the anomaly flag (when the run has windows) as `anomaly-flag`,
/// the states as `states` (or `states-1`, `states-2`, … by groups of four subsystems), with the stem of each.
pub fn run_figures<'a>(plot: &'a RunPlot, summary: &RunSummary) -> Vec<(String, RunFigure<'a>)> {
    let mut figures = Vec::new();
    let name = &resilient_text::title::scenario(&plot.scenario);
    let schedule = schedule_text(&plot.windows);
    if !plot.windows.is_empty() {
        figures.push((
            ANOMALY_FLAG_FIGURE.to_string(),
            RunFigure::Flag(AnomalyFlagFigure {
                windows: &plot.windows,
                horizon: plot.horizon,
                title: format!("Anomaly flag J(t): {name}"),
                subtitle: vec![schedule.clone()],
            }),
        ));
    }
    let groups: Vec<Vec<usize>> = (0..plot.subsystems.len())
        .collect::<Vec<_>>()
        .chunks(PANELS_PER_FIGURE)
        .take(MAX_STATE_FIGURES)
        .map(|c| c.to_vec())
        .collect();
    let several = groups.len() > 1;
    for (g, panels) in groups.into_iter().enumerate() {
        let stem = if several { format!("{STATES_FIGURE}-{}", g + 1) } else { STATES_FIGURE.to_string() };
        let first = plot.subsystems[panels[0]].subsystem;
        let last = plot.subsystems[*panels.last().expect("a group is not empty")].subsystem;
        let which = if several { format!(" (subsystems {first}–{last})") } else { String::new() };
        figures.push((
            stem,
            RunFigure::States(StatesFigure {
                run: plot,
                panels,
                title: format!("States: {name}{which}"),
                subtitle: vec![schedule.clone(), format!("{} · {}", settings_text(summary), outcome_text(summary))],
                units: units_for_scenario(name),
            }),
        ));
    }
    figures
}

/// Parses a trajectory CSV as `resilient simulate` writes it: a header of column names, then rows of numbers.
pub fn parse_trajectory_csv(text: &str) -> Result<Trajectory, String> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or("the file is empty")?;
    let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (number, line) in lines {
        let row: Vec<f64> = line
            .split(',')
            .enumerate()
            .map(|(k, cell)| {
                cell.trim().parse::<f64>().map_err(|_| {
                    format!(
                        "line {}, column `{}`: `{}` is not a number",
                        number + 1,
                        columns.get(k).map_or("?", String::as_str),
                        cell
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        if row.len() != columns.len() {
            return Err(format!("line {}: {} values for {} columns", number + 1, row.len(), columns.len()));
        }
        rows.push(row);
    }
    let mut trajectory = Trajectory::with_capacity(columns, rows.len());
    for row in &rows {
        trajectory.push_row(row);
    }
    Ok(trajectory)
}

/// Reads a run directory's `summary.json` and `trajectory.csv`.
pub fn read_run_directory(dir: &Path) -> Result<(RunSummary, Trajectory), ReportError> {
    if !dir.is_dir() {
        let message = if dir.exists() { "is not a directory" } else { "no such directory" };
        return Err(ReportError::Input(format!(
            "{}: {message} (give a directory written by `resilient simulate SCENARIO --out DIR`)",
            dir.display()
        )));
    }
    let read = |name: &str| {
        let path = dir.join(name);
        std::fs::read_to_string(&path).map_err(|e| {
            ReportError::Input(format!(
                "{}: {e}{}",
                path.display(),
                if e.kind() == std::io::ErrorKind::NotFound {
                    " (give a directory written by `resilient simulate SCENARIO --out DIR`)"
                } else {
                    ""
                }
            ))
        })
    };
    let summary_text = read("summary.json")?;
    let summary: RunSummary = serde_json::from_str(&summary_text)
        .map_err(|e| ReportError::Input(format!("{}: {e}", dir.join("summary.json").display())))?;
    let trajectory = parse_trajectory_csv(&read("trajectory.csv")?)
        .map_err(|e| ReportError::Input(format!("{}: {e}", dir.join("trajectory.csv").display())))?;
    Ok((summary, trajectory))
}

/// Draws the figures of the run in `dir` into `out` (default: `dir`) as SVG and PNG; returns the files written.
/// Figures of an earlier plot are replaced; any other directory `out` must be new or empty unless `force`.
pub fn plot_run_directory(dir: &Path, out: Option<&Path>, force: bool) -> Result<Vec<PathBuf>, ReportError> {
    let (summary, trajectory) = read_run_directory(dir)?;
    let plot =
        RunPlot::new(&summary, &trajectory).map_err(|e| ReportError::Input(format!("{}: {e}", dir.display())))?;
    // The figures of an earlier plot go first (a run with fewer subsystems or no window draws fewer of them): in the
    // run's own directory, and in another one that holds nothing but run figures. A directory taken with --force
    // that holds other files keeps its files; the new figures only overwrite theirs.
    let earlier_plot = match out.filter(|out| *out != dir) {
        Some(out) => resilient_output::prepare_directory_for(out, force, resilient_output::is_run_figure)?,
        None => true,
    };
    let out = out.unwrap_or(dir);
    if earlier_plot {
        resilient_output::remove_run_figures(out)?;
    }
    let mut written = Vec::new();
    for (stem, figure) in run_figures(&plot, &summary) {
        let (svg, png) = (out.join(format!("{stem}.svg")), out.join(format!("{stem}.png")));
        resilient_plot::write_figure(&figure, &svg, &png)?;
        written.extend([svg, png]);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip_and_errors() {
        let t = parse_trajectory_csv("t,x1_1,x1_2\n0,3,2\n0.01,2.5,1e-3\n").unwrap();
        assert_eq!(t.columns(), ["t", "x1_1", "x1_2"]);
        assert_eq!(t.len(), 2);
        assert_eq!(t.row(1), [0.01, 2.5, 1e-3]);
        assert!(parse_trajectory_csv("t,x1_1\n0,abc\n").unwrap_err().contains("`abc` is not a number"));
        assert!(parse_trajectory_csv("t,x1_1\n0,1,2\n").unwrap_err().contains("3 values for 2 columns"));
        assert!(parse_trajectory_csv("").is_err());
    }
}
