//! The flags that change a scenario's settings, shared by the commands that run scenarios: a clap layer over
//! [`resilient_simulation::Overrides`], which applies them (the same values a sweep file's `[settings]` and the
//! Python keywords give).

use clap::{Args, ValueEnum};

use resilient_anomaly::ReplayMode;
use resilient_controller::{StandardBound, StandardRobustLaw};
use resilient_simulation::{
    IntegratorKind, Override, OverrideError, Overrides, Scenario, ScenarioError, Setting, SettingError,
};

use crate::failure::{Failure, input};

/// `--omega`: the standard bounding functions Ω.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OmegaFlag {
    /// Ω = 1.
    One,
    /// Ω = ‖x‖₂.
    Norm,
    /// Ω = ‖x‖₁.
    Norm1,
}

impl From<OmegaFlag> for StandardBound {
    fn from(flag: OmegaFlag) -> Self {
        match flag {
            OmegaFlag::One => StandardBound::One,
            OmegaFlag::Norm => StandardBound::EuclideanNorm,
            OmegaFlag::Norm1 => StandardBound::ManhattanNorm,
        }
    }
}

/// `--integrator`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorFlag {
    /// Fixed-step classical RK4.
    Rk4,
    /// Adaptive Dormand–Prince 5(4).
    Dp5,
}

impl From<IntegratorFlag> for IntegratorKind {
    fn from(flag: IntegratorFlag) -> Self {
        match flag {
            IntegratorFlag::Rk4 => IntegratorKind::Rk4,
            IntegratorFlag::Dp5 => IntegratorKind::Dp5,
        }
    }
}

/// `--replay`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReplayFlag {
    /// The readers get the replayed states; the controllers' own estimates stay current.
    Measurements,
    /// Eq. 25 literally: an attacked controller runs on its estimates of τ ago.
    Controller,
}

impl From<ReplayFlag> for ReplayMode {
    fn from(flag: ReplayFlag) -> Self {
        match flag {
            ReplayFlag::Measurements => ReplayMode::Measurements,
            ReplayFlag::Controller => ReplayMode::Controller,
        }
    }
}

/// Overrides of a scenario's settings.
#[derive(Debug, Clone, Default, Args)]
pub struct RunFlags {
    /// Bounding function Ω of every controller: one (Ω = 1), norm (‖x‖₂), norm1 (‖x‖₁).
    #[arg(long, value_enum, value_name = "one|norm|norm1")]
    pub omega: Option<OmegaFlag>,
    /// Width σ of every Gaussian basis.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub sigma: Option<f64>,
    /// Integrator: rk4 (fixed step, default) or dp5 (adaptive Dormand–Prince 5(4)).
    #[arg(long, value_enum, value_name = "rk4|dp5")]
    pub integrator: Option<IntegratorFlag>,
    /// DP5 relative tolerance (default 1e-8).
    #[arg(long, value_name = "RTOL", allow_negative_numbers = true)]
    pub rtol: Option<f64>,
    /// DP5 absolute tolerance (default 1e-10).
    #[arg(long, value_name = "ATOL", allow_negative_numbers = true)]
    pub atol: Option<f64>,
    /// The horizon and the RK4 step.
    #[command(flatten)]
    pub run: crate::cli::HorizonAndStep,
    /// Trajectory sample interval in seconds (default 0.01).
    #[arg(long, value_name = "DT_OUT", allow_negative_numbers = true)]
    pub sample: Option<f64>,
    /// Replay mode: measurements (replayed states, current estimates) or controller (eq. 25 literally).
    #[arg(long, value_enum, value_name = "measurements|controller")]
    pub replay: Option<ReplayFlag>,
    /// Robust law of every controller (eq. 13, 17): literal (as printed, default), sign (sgn z_in) or
    /// smooth[:ε] (tanh(z_in Ω / ε), ε = 0.05 by default).
    #[arg(long, value_name = "literal|sign|smooth[:EPS]", value_parser = StandardRobustLaw::from_keyword)]
    pub robust: Option<StandardRobustLaw>,
    /// Largest trajectory table one run may hold in memory (samples × columns × 8 bytes), e.g. 512M, 16G
    /// (default 4GiB); a run above it is refused before it starts.
    #[arg(long, value_name = "SIZE")]
    pub max_memory: Option<String>,
}

/// The command line's spelling of an override: `--dt`, `--max-memory`.
pub fn flag(field: Override) -> String {
    format!("--{}", field.key().replace('_', "-"))
}

/// The command line's spelling of a simulation setting: its flag, or the scenario-file key of the settings that
/// have none (`metric_interval`).
pub fn setting_flag(setting: Setting) -> String {
    match setting {
        Setting::Horizon => "--horizon".into(),
        Setting::Sample => "--sample".into(),
        Setting::Dt => "--dt".into(),
        Setting::Rtol => "--rtol".into(),
        Setting::Atol => "--atol".into(),
        Setting::Record => "--record".into(),
        Setting::MaxMemory => "--max-memory".into(),
        Setting::Delay => "the replay delay".into(),
        other => format!("`{}`", other.key()),
    }
}

/// A setting out of range, in the command line's words: `--dt: 0.5 s is longer than … (use a smaller --dt)`.
pub fn setting_message(error: &SettingError) -> String {
    format!("{}: {}", setting_flag(error.setting()), error.describe(&setting_flag))
}

/// A scenario that does not check, in the command line's words.
pub fn scenario_failure(error: ScenarioError) -> Failure {
    match &error {
        ScenarioError::Setting(setting) => input(setting_message(setting)),
        _ => input(error),
    }
}

/// A run that cannot be carried out, in the command line's words: a refused setting (the replay history above the
/// memory limit) is bad input, like the scenario's own.
pub fn simulation_failure(error: resilient_simulation::SimulationError) -> Failure {
    match error {
        resilient_simulation::SimulationError::Scenario(error) => scenario_failure(error),
        other => input(other),
    }
}

/// An override that cannot be applied, in the command line's words (bad input).
pub fn override_failure(error: OverrideError) -> Failure {
    match error {
        OverrideError::Scenario(error) => scenario_failure(error),
        other => input(other.describe(&flag)),
    }
}

impl RunFlags {
    /// The flags as the library's overrides.
    pub fn overrides(&self) -> Result<Overrides, Failure> {
        let max_memory = match &self.max_memory {
            Some(size) => Some(resilient_cli::values::parse_bytes("--max-memory", size).map_err(input)?),
            None => None,
        };
        Ok(Overrides {
            omega: self.omega.map(StandardBound::from),
            sigma: self.sigma,
            integrator: self.integrator.map(IntegratorKind::from),
            dt: self.run.dt,
            rtol: self.rtol,
            atol: self.atol,
            horizon: self.run.horizon,
            sample: self.sample,
            replay: self.replay.map(ReplayMode::from),
            max_memory,
            robust: self.robust,
        })
    }

    /// `scenario` with the flags applied and checked; warns when `--horizon` cuts the schedule.
    pub fn apply(&self, scenario: &Scenario) -> Result<Scenario, Failure> {
        let changed = self.overrides()?.apply(scenario).map_err(override_failure)?;
        if self.run.horizon.is_some()
            && let Some(warning) = horizon_warning(&changed)
        {
            eprintln!("warning: {warning}");
        }
        Ok(changed)
    }
}

/// What a `--horizon` shorter than the schedule does to it, in one line (see [`Scenario::horizon_cut`]). (A scenario
/// file whose own horizon does that is refused or warned about when it is read; the flag is the quick way to look at
/// the start of a run, so it warns.)
pub fn horizon_warning(scenario: &Scenario) -> Option<String> {
    scenario.horizon_cut().map(|cut| format!("--horizon {} s: {cut}", scenario.settings().horizon))
}
