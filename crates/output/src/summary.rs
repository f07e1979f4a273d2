//! The JSON summary of one run.

use serde::{Deserialize, Serialize};

use resilient_simulation::{IntegratorChoice, Scenario, SimulationResult};

/// The integrator and its settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IntegratorSummary {
    /// `rk4` or `dp5`.
    pub kind: String,
    /// Fixed step (RK4).
    pub dt: Option<f64>,
    /// Relative tolerance (DP5).
    pub rtol: Option<f64>,
    /// Absolute tolerance (DP5).
    pub atol: Option<f64>,
}

/// Where a run diverged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DivergenceSummary {
    /// Time in seconds.
    pub time: f64,
    /// The offending signal (`x3_1`, …).
    pub state: String,
    /// Its value when finite (above the threshold).
    pub value: Option<f64>,
    /// The largest plant state just before a value became non-finite.
    pub largest_state: Option<String>,
    /// Its value.
    pub largest_value: Option<f64>,
}

/// One anomaly window as run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WindowSummary {
    /// `t_h` in seconds.
    pub start: f64,
    /// `t_d,h` in seconds.
    pub duration: f64,
    /// `t_h + t_d,h`.
    pub end: f64,
    /// The kind (`replay`, …).
    pub kind: String,
    /// The kind's parameters (`delay` for replay).
    pub parameters: std::collections::BTreeMap<String, f64>,
    /// Attacked channels, 1-based.
    pub channels: Vec<usize>,
}

/// Everything a run reports, and every setting needed to repeat it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Version of `resilient` that ran it.
    pub version: String,
    /// The command line that repeats the run.
    pub command: String,
    /// Scenario name.
    pub scenario: String,
    /// Scenario description.
    pub description: String,
    /// Horizon `T` in seconds.
    pub horizon: f64,
    /// The RK4 step (null for adaptive integrators).
    pub dt: Option<f64>,
    /// The integrator.
    pub integrator: IntegratorSummary,
    /// Output sample interval in seconds.
    pub sample: f64,
    /// MSE of x_i1 per subsystem on the metric grid (docs/model.md §6), up to the divergence time if any.
    pub mse: Vec<f64>,
    /// Converged (docs/model.md §6).
    pub converged: bool,
    /// Divergence, or null.
    pub diverged: Option<DivergenceSummary>,
    /// Σ_k |z_ik| at the end of the run.
    pub final_error: Vec<f64>,
    /// max over [T − window, T] of Σ_k |z_ik| (null when the run did not get there).
    pub tail_error: Option<Vec<f64>>,
    /// Largest |x_ik| seen.
    pub max_abs_state: f64,
    /// Time the run ended.
    pub end_time: f64,
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Segments between breakpoints.
    pub segments: usize,
    /// Peak number of history segments.
    pub history_segments: usize,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// Replay mode.
    pub replay: String,
    /// Ω per subsystem.
    pub omega: Vec<String>,
    /// The robust law per subsystem (eq. 13, 17): `literal`, `sign`, `smooth:ε` (empty in summaries that predate it).
    #[serde(default)]
    pub robust: Vec<String>,
    /// Basis per subsystem.
    pub basis: Vec<String>,
    /// γ per subsystem.
    pub gains: Vec<f64>,
    /// Divergence threshold on |x|.
    pub divergence_threshold: f64,
    /// Convergence tolerance on Σ|z|.
    pub convergence_tolerance: f64,
    /// Convergence window before T.
    pub convergence_window: f64,
    /// Metric grid interval δ.
    pub metric_interval: f64,
    /// The anomaly windows.
    pub schedule: Vec<WindowSummary>,
    /// Resting times between consecutive windows.
    pub resting_times: Vec<f64>,
}

impl RunSummary {
    /// The summary of `result`, a run of `scenario` started by `command`.
    pub fn new(scenario: &Scenario, result: &SimulationResult, command: String) -> Self {
        let metrics = &result.metrics;
        let controllers = scenario.system().controllers();
        let (integrator, dt) = match scenario.settings().integrator {
            IntegratorChoice::Rk4 { dt } => {
                (IntegratorSummary { kind: "rk4".into(), dt: Some(dt), rtol: None, atol: None }, Some(dt))
            }
            IntegratorChoice::Dp5 { rtol, atol } => {
                (IntegratorSummary { kind: "dp5".into(), dt: None, rtol: Some(rtol), atol: Some(atol) }, None)
            }
        };
        let schedule = scenario
            .schedule()
            .windows()
            .iter()
            .map(|w| WindowSummary {
                start: w.start,
                duration: w.duration,
                end: w.end(),
                kind: w.kind.name().to_string(),
                parameters: w.kind.parameters().into_iter().collect(),
                channels: w.channels.iter().map(|c| c + 1).collect(),
            })
            .collect();
        Self {
            version: env!("CARGO_PKG_VERSION").to_string(),
            command,
            scenario: scenario.name().to_string(),
            description: scenario.description().to_string(),
            horizon: scenario.settings().horizon,
            dt,
            integrator,
            sample: scenario.settings().sample_interval,
            mse: metrics.mse.clone(),
            converged: metrics.converged,
            diverged: metrics.divergence.as_ref().map(|d| DivergenceSummary {
                time: d.time,
                state: d.state.clone(),
                value: d.value,
                largest_state: d.largest.as_ref().map(|l| l.0.clone()),
                largest_value: d.largest.as_ref().map(|l| l.1),
            }),
            final_error: metrics.final_error.clone(),
            tail_error: metrics.tail_error.clone(),
            max_abs_state: metrics.max_abs_state,
            end_time: result.end_time,
            steps: result.statistics.steps,
            rejected_steps: result.statistics.rejected_steps,
            rhs_evaluations: result.statistics.rhs_evaluations,
            segments: result.segments,
            history_segments: result.history_segments,
            wall_seconds: result.wall_seconds,
            replay: scenario.schedule().replay_mode().keyword().to_string(),
            omega: controllers.iter().map(|c| c.bounding_function().describe()).collect(),
            robust: controllers.iter().map(|c| c.robust_law().describe()).collect(),
            basis: controllers.iter().map(|c| c.basis().describe()).collect(),
            gains: controllers.iter().map(|c| c.design().gain()).collect(),
            divergence_threshold: scenario.settings().divergence_threshold,
            convergence_tolerance: scenario.settings().convergence_tolerance,
            convergence_window: scenario.settings().convergence_window,
            metric_interval: scenario.settings().metric_interval,
            schedule,
            resting_times: scenario.schedule().resting_times(),
        }
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary serializes") + "\n"
    }
}
