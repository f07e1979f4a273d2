//! The changes to a scenario that every interface offers: the command line's flags, a sweep file's `[settings]`,
//! the Python keywords. One set of typed values, applied in one order and checked once; each interface spells the
//! fields its own way through [`Override`] (`--dt`, `[settings] dt`, `dt=`).

use resilient_anomaly::ReplayMode;
use resilient_controller::{BoundingChoice, RobustChoice, StandardBound, StandardRobustLaw};

use crate::scenario::{Scenario, ScenarioError, ScenarioParameters};
use crate::settings::IntegratorChoice;

/// The integrator, without its step or tolerances.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum IntegratorKind {
    /// Fixed-step classical RK4.
    Rk4,
    /// Adaptive Dormand–Prince 5(4).
    Dp5,
}

impl IntegratorKind {
    /// `rk4` or `dp5`.
    pub fn keyword(self) -> &'static str {
        match self {
            IntegratorKind::Rk4 => "rk4",
            IntegratorKind::Dp5 => "dp5",
        }
    }

    /// Parses `rk4` or `dp5`.
    pub fn from_keyword(keyword: &str) -> Option<Self> {
        [IntegratorKind::Rk4, IntegratorKind::Dp5].into_iter().find(|k| k.keyword() == keyword)
    }
}

/// One field of [`Overrides`], as the errors name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Override {
    /// [`Overrides::omega`].
    Omega,
    /// [`Overrides::sigma`].
    Sigma,
    /// [`Overrides::integrator`].
    Integrator,
    /// [`Overrides::dt`].
    Dt,
    /// [`Overrides::rtol`].
    Rtol,
    /// [`Overrides::atol`].
    Atol,
    /// [`Overrides::horizon`].
    Horizon,
    /// [`Overrides::sample`].
    Sample,
    /// [`Overrides::replay`].
    Replay,
    /// [`Overrides::max_memory`].
    MaxMemory,
    /// [`Overrides::robust`].
    Robust,
}

impl Override {
    /// The field's own name: `omega`, `sigma`, `integrator`, `dt`, …, `max_memory`.
    pub fn key(self) -> &'static str {
        match self {
            Override::Omega => "omega",
            Override::Sigma => "sigma",
            Override::Integrator => "integrator",
            Override::Dt => "dt",
            Override::Rtol => "rtol",
            Override::Atol => "atol",
            Override::Horizon => "horizon",
            Override::Sample => "sample",
            Override::Replay => "replay",
            Override::MaxMemory => "max_memory",
            Override::Robust => "robust",
        }
    }
}

/// Changes to a scenario's settings and controllers. `None` leaves a field as the scenario has it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// Bounding function Ω_i of every controller (docs/model.md §3).
    pub omega: Option<StandardBound>,
    /// Width σ of every Gaussian basis.
    pub sigma: Option<f64>,
    /// The integrator; switching keeps no step or tolerance of the other one (the defaults apply).
    pub integrator: Option<IntegratorKind>,
    /// The RK4 step in seconds (RK4 only).
    pub dt: Option<f64>,
    /// The DP5 relative tolerance (DP5 only).
    pub rtol: Option<f64>,
    /// The DP5 absolute tolerance (DP5 only).
    pub atol: Option<f64>,
    /// The horizon T in seconds.
    pub horizon: Option<f64>,
    /// The trajectory sample interval in seconds.
    pub sample: Option<f64>,
    /// The replay mode (docs/model.md §4).
    pub replay: Option<ReplayMode>,
    /// The memory limit of one run, in bytes.
    pub max_memory: Option<u64>,
    /// The robust law of every controller (eq. 13, 17; docs/model.md §3).
    pub robust: Option<StandardRobustLaw>,
}

impl Overrides {
    /// The smallest memory limit a run may have: 1 kB.
    pub const SMALLEST_MEMORY_LIMIT: u64 = 1000;
}

/// Why overrides cannot be applied.
#[derive(Debug, Clone, PartialEq)]
pub enum OverrideError {
    /// A value that must be a finite number > 0 is not.
    NotPositive {
        /// Which.
        field: Override,
        /// Its value.
        value: f64,
    },
    /// An RK4 step for a scenario run by DP5.
    StepWithDp5,
    /// A DP5 tolerance for a scenario run by RK4.
    ToleranceWithRk4 {
        /// [`Override::Rtol`] or [`Override::Atol`].
        field: Override,
    },
    /// The controllers refuse the change.
    Controllers {
        /// Which field.
        field: Override,
        /// What they say.
        source: ScenarioError,
    },
    /// The changed scenario does not check.
    Scenario(ScenarioError),
}

impl OverrideError {
    /// The field at fault, when one is.
    pub fn field(&self) -> Option<Override> {
        match self {
            OverrideError::NotPositive { field, .. }
            | OverrideError::ToleranceWithRk4 { field }
            | OverrideError::Controllers { field, .. } => Some(*field),
            OverrideError::StepWithDp5 => Some(Override::Dt),
            OverrideError::Scenario(_) => None,
        }
    }

    /// The error in an interface's words: `spell` names the fields (`--dt`, `dt=`).
    pub fn describe(&self, spell: &dyn Fn(Override) -> String) -> String {
        match self {
            OverrideError::NotPositive { field, value } => {
                format!("{} must be a finite number > 0, got {}", spell(*field), resilient_text::number::exact(*value))
            }
            OverrideError::StepWithDp5 => format!(
                "{} applies to the rk4 integrator; dp5 takes {} and {}",
                spell(Override::Dt),
                spell(Override::Rtol),
                spell(Override::Atol)
            ),
            OverrideError::ToleranceWithRk4 { field } => {
                format!("{} applies to the dp5 integrator (add {} dp5)", spell(*field), spell(Override::Integrator))
            }
            OverrideError::Controllers { field, source } => format!("{}: {source}", spell(*field)),
            OverrideError::Scenario(error) => error.to_string(),
        }
    }
}

impl std::fmt::Display for OverrideError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.describe(&|field| format!("`{}`", field.key())))
    }
}

impl std::error::Error for OverrideError {}

fn positive(field: Override, value: Option<f64>) -> Result<Option<f64>, OverrideError> {
    match value {
        Some(v) if !(v.is_finite() && v > 0.0) => Err(OverrideError::NotPositive { field, value: v }),
        other => Ok(other),
    }
}

impl Overrides {
    /// True when nothing is changed.
    pub fn is_empty(&self) -> bool {
        *self == Overrides::default()
    }

    /// Applies the changes to plain parameters, in a fixed order: Ω, σ, the robust law, the integrator, its step or tolerances,
    /// the horizon, the sample interval, the replay mode, the memory limit.
    pub fn apply_to(&self, parameters: &mut ScenarioParameters) -> Result<(), OverrideError> {
        if let Some(bound) = self.omega {
            parameters
                .system
                .set_bounding(BoundingChoice::Standard(bound))
                .map_err(|source| OverrideError::Controllers { field: Override::Omega, source })?;
        }
        if let Some(sigma) = positive(Override::Sigma, self.sigma)? {
            parameters
                .system
                .set_basis_width(sigma)
                .map_err(|source| OverrideError::Controllers { field: Override::Sigma, source })?;
        }
        if let Some(law) = self.robust {
            parameters
                .system
                .set_robust(RobustChoice::Standard(law))
                .map_err(|source| OverrideError::Controllers { field: Override::Robust, source })?;
        }
        let settings = &mut parameters.settings;
        if let Some(kind) = self.integrator {
            settings.integrator = match (kind, settings.integrator) {
                (IntegratorKind::Rk4, IntegratorChoice::Rk4 { dt }) => IntegratorChoice::Rk4 { dt },
                (IntegratorKind::Rk4, _) => IntegratorChoice::rk4(),
                (IntegratorKind::Dp5, IntegratorChoice::Dp5 { rtol, atol }) => IntegratorChoice::Dp5 { rtol, atol },
                (IntegratorKind::Dp5, _) => IntegratorChoice::dp5(),
            };
        }
        if let Some(dt) = positive(Override::Dt, self.dt)? {
            settings.integrator = match settings.integrator {
                IntegratorChoice::Rk4 { .. } => IntegratorChoice::Rk4 { dt },
                IntegratorChoice::Dp5 { .. } => return Err(OverrideError::StepWithDp5),
            };
        }
        for (field, value) in [(Override::Rtol, self.rtol), (Override::Atol, self.atol)] {
            if let Some(value) = positive(field, value)? {
                settings.integrator = match (settings.integrator, field) {
                    (IntegratorChoice::Dp5 { atol, .. }, Override::Rtol) => IntegratorChoice::Dp5 { rtol: value, atol },
                    (IntegratorChoice::Dp5 { rtol, .. }, _) => IntegratorChoice::Dp5 { rtol, atol: value },
                    (IntegratorChoice::Rk4 { .. }, _) => return Err(OverrideError::ToleranceWithRk4 { field }),
                };
            }
        }
        if let Some(horizon) = positive(Override::Horizon, self.horizon)? {
            settings.horizon = horizon;
        }
        if let Some(sample) = positive(Override::Sample, self.sample)? {
            settings.sample_interval = sample;
        }
        if let Some(limit) = self.max_memory {
            settings.max_memory_bytes = limit;
        }
        if let Some(mode) = self.replay {
            parameters.schedule.set_replay_mode(mode);
        }
        Ok(())
    }

    /// `scenario` with the changes, checked again.
    pub fn apply(&self, scenario: &Scenario) -> Result<Scenario, OverrideError> {
        if self.is_empty() {
            return Ok(scenario.clone());
        }
        let mut parameters = scenario.clone().into_parameters();
        self.apply_to(&mut parameters)?;
        parameters.check().map_err(OverrideError::Scenario)
    }
}

impl Scenario {
    /// What a horizon shorter than the schedule does to it, for a warning: windows that start at or after the horizon
    /// do not act in the run, a window that ends after it is cut there (`anomaly windows 5–6 start at or after it and
    /// do not act; window 4 ends after it and is cut there (the summary lists the schedule as given)`). `None` when
    /// the schedule fits. Each interface puts the horizon in front in its own words (`--horizon 3 s: …`).
    pub fn horizon_cut(&self) -> Option<String> {
        let horizon = self.settings().horizon;
        let windows = self.schedule().windows();
        let ignored: Vec<usize> = (0..windows.len()).filter(|&k| windows[k].start >= horizon).collect();
        let cut: Vec<usize> =
            (0..windows.len()).filter(|&k| windows[k].start < horizon && windows[k].end() > horizon).collect();
        let mut parts = Vec::new();
        if !ignored.is_empty() {
            let verb =
                if ignored.len() == 1 { "starts at or after it and does" } else { "start at or after it and do" };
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
        Some(format!("anomaly {} (the summary lists the schedule as given)", parts.join("; ")))
    }
}

/// `window 3`, `windows 2, 5`, `windows 2–6` (1-based) for 0-based indices in increasing order.
fn window_list(indices: &[usize]) -> String {
    let numbers: Vec<usize> = indices.iter().map(|k| k + 1).collect();
    resilient_text::list::items(&numbers, "window", "windows")
}
