//! Flags that change a scenario's settings, shared by the commands that run scenarios.

use clap::Args;

use resilient_anomaly::ReplayMode;
use resilient_controller::{BoundingChoice, StandardBound};
use resilient_simulation::{IntegratorChoice, Scenario};

use crate::failure::{Failure, input};

/// The RK4 step when `--integrator rk4` switches a scenario from dp5.
pub const DEFAULT_DT: f64 = 1e-3;
/// The DP5 relative tolerance when `--integrator dp5` switches a scenario from rk4.
pub const DEFAULT_RTOL: f64 = resilient_scenario::DEFAULT_RTOL;
/// The DP5 absolute tolerance when `--integrator dp5` switches a scenario from rk4.
pub const DEFAULT_ATOL: f64 = resilient_scenario::DEFAULT_ATOL;

/// Overrides of a scenario's settings.
#[derive(Debug, Clone, Default, Args)]
pub struct Overrides {
    /// Bounding function Ω of every controller: one (Ω = 1), norm (‖x‖₂), norm1 (‖x‖₁).
    #[arg(long, value_name = "one|norm|norm1")]
    pub omega: Option<String>,
    /// Width σ of every Gaussian basis.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub sigma: Option<f64>,
    /// Integrator: rk4 (fixed step, default) or dp5 (adaptive Dormand–Prince 5(4)).
    #[arg(long, value_name = "rk4|dp5")]
    pub integrator: Option<String>,
    /// RK4 step in seconds (default 1e-3).
    #[arg(long, value_name = "DT", allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// DP5 relative tolerance (default 1e-8).
    #[arg(long, value_name = "RTOL", allow_negative_numbers = true)]
    pub rtol: Option<f64>,
    /// DP5 absolute tolerance (default 1e-10).
    #[arg(long, value_name = "ATOL", allow_negative_numbers = true)]
    pub atol: Option<f64>,
    /// Horizon T in seconds.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub horizon: Option<f64>,
    /// Trajectory sample interval in seconds (default 0.01).
    #[arg(long, value_name = "DT_OUT", allow_negative_numbers = true)]
    pub sample: Option<f64>,
    /// Replay mode: measurements (replayed states, current estimates) or controller (eq. 25 literally).
    #[arg(long, value_name = "measurements|controller")]
    pub replay: Option<String>,
    /// Largest trajectory table one run may hold in memory (samples × columns × 8 bytes), e.g. 512M, 16G
    /// (default 4GiB); a run above it is refused before it starts.
    #[arg(long, value_name = "SIZE")]
    pub max_memory: Option<String>,
}

fn positive(flag: &str, value: f64) -> Result<f64, Failure> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(input(format!("{flag} must be a finite number > 0, got {value}")))
    }
}

impl Overrides {
    /// Applies the overrides to `scenario`.
    pub fn apply(&self, scenario: &mut Scenario) -> Result<(), Failure> {
        if let Some(omega) = &self.omega {
            let bound = StandardBound::from_keyword(omega)
                .ok_or_else(|| input(format!("--omega must be one, norm or norm1, got `{omega}`")))?;
            scenario
                .system
                .set_bounding(BoundingChoice::Standard(bound))
                .map_err(|e| input(format!("--omega: {e}")))?;
        }
        if let Some(sigma) = self.sigma {
            let sigma = positive("--sigma", sigma)?;
            scenario.system.set_basis_width(sigma).map_err(|e| input(format!("--sigma: {e}")))?;
        }
        if let Some(kind) = &self.integrator {
            scenario.settings.integrator = match (kind.as_str(), scenario.settings.integrator) {
                ("rk4", IntegratorChoice::Rk4 { dt }) => IntegratorChoice::Rk4 { dt },
                ("rk4", _) => IntegratorChoice::Rk4 { dt: DEFAULT_DT },
                ("dp5", IntegratorChoice::Dp5 { rtol, atol }) => IntegratorChoice::Dp5 { rtol, atol },
                ("dp5", _) => IntegratorChoice::Dp5 { rtol: DEFAULT_RTOL, atol: DEFAULT_ATOL },
                _ => return Err(input(format!("--integrator must be rk4 or dp5, got `{kind}`"))),
            };
        }
        if let Some(dt) = self.dt {
            let dt = positive("--dt", dt)?;
            scenario.settings.integrator = match scenario.settings.integrator {
                IntegratorChoice::Rk4 { .. } => IntegratorChoice::Rk4 { dt },
                IntegratorChoice::Dp5 { .. } => {
                    return Err(input("--dt applies to the rk4 integrator; dp5 takes --rtol and --atol"));
                }
            };
        }
        for (flag, value) in [("--rtol", self.rtol), ("--atol", self.atol)] {
            if let Some(value) = value {
                let value = positive(flag, value)?;
                scenario.settings.integrator = match scenario.settings.integrator {
                    IntegratorChoice::Dp5 { rtol, atol } => {
                        if flag == "--rtol" {
                            IntegratorChoice::Dp5 { rtol: value, atol }
                        } else {
                            IntegratorChoice::Dp5 { rtol, atol: value }
                        }
                    }
                    IntegratorChoice::Rk4 { .. } => {
                        return Err(input(format!("{flag} applies to the dp5 integrator (add --integrator dp5)")));
                    }
                };
            }
        }
        if let Some(horizon) = self.horizon {
            scenario.settings.horizon = positive("--horizon", horizon)?;
            if let Some(warning) = horizon_warning(scenario) {
                eprintln!("warning: {warning}");
            }
        }
        if let Some(sample) = self.sample {
            scenario.settings.sample_interval = positive("--sample", sample)?;
        }
        if let Some(replay) = &self.replay {
            let mode = ReplayMode::from_keyword(replay)
                .ok_or_else(|| input(format!("--replay must be measurements or controller, got `{replay}`")))?;
            scenario.set_replay_mode(mode);
        }
        if let Some(size) = &self.max_memory {
            scenario.settings.max_memory_bytes =
                resilient_cli::values::parse_bytes("--max-memory", size).map_err(input)?;
        }
        Ok(())
    }
}

/// What a `--horizon` shorter than the schedule does to it, in one line: windows that start at or after the horizon
/// do not act in the run, a window that ends after it is cut there. (A scenario file whose own horizon does that is
/// refused or warned about when it is read; the flag is the quick way to look at the start of a run, so it warns.)
pub fn horizon_warning(scenario: &Scenario) -> Option<String> {
    let horizon = scenario.settings.horizon;
    let windows = scenario.schedule.windows();
    let ignored: Vec<usize> = (0..windows.len()).filter(|&k| windows[k].start >= horizon).collect();
    let cut: Vec<usize> =
        (0..windows.len()).filter(|&k| windows[k].start < horizon && windows[k].end() > horizon).collect();
    let mut parts = Vec::new();
    if !ignored.is_empty() {
        let verb = if ignored.len() == 1 { "starts at or after it and does" } else { "start at or after it and do" };
        parts.push(format!("{} {verb} not act", window_list(&ignored)));
    }
    if !cut.is_empty() {
        let verb = if cut.len() == 1 { "ends" } else { "end" };
        parts.push(format!(
            "{} {verb} after it and {} cut there",
            window_list(&cut),
            if cut.len() == 1 { "is" } else { "are" }
        ));
    }
    if parts.is_empty() {
        return None;
    }
    Some(format!("--horizon {horizon} s: anomaly {} (the summary lists the schedule as given)", parts.join("; ")))
}

/// `window 3`, `windows 2, 5`, `windows 2–6` (1-based) for 0-based indices in increasing order.
fn window_list(indices: &[usize]) -> String {
    let numbers: Vec<usize> = indices.iter().map(|k| k + 1).collect();
    resilient_text::list::items(&numbers, "window", "windows")
}
