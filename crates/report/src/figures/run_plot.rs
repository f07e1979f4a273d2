//! What a run's figures show, read from its summary (the horizon, the schedule, the divergence) and its trajectory
//! (the sample times and the states `x{i}_{k}` of the recorded subsystems).

use resilient_output::{DivergenceSummary, RunSummary, WindowSummary};
use resilient_plot::PlotError;
use resilient_simulation::{Column, Trajectory};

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

/// The 1-based `(i, k)` of a state column `x{i}_{k}` ([`Column::parse`]); `None` for any other column.
pub(crate) fn state_column(name: &str) -> Option<(usize, usize)> {
    match Column::parse(name)? {
        Column::State { subsystem, component } => Some((subsystem + 1, component + 1)),
        _ => None,
    }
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
