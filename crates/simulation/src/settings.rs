//! How a scenario is run (docs/model.md §5–6): the integrator, the horizon, the output and metric grids, the
//! divergence and convergence criteria, what the trajectory records, the memory limit. The defaults live here and
//! nowhere else; a check of the settings against the schedule they will run reports a [`SettingError`] that names
//! the [`Setting`] and carries the numbers, so that every interface can say it in its own words (a command-line flag,
//! a key at a line and column of a scenario file).

use std::fmt;

use resilient_anomaly::AnomalySchedule;
use resilient_text::duration;
use resilient_text::number::{exact, short};

/// Which integrator runs the simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegratorChoice {
    /// Classical fixed-step RK4 (the default, dt = [`IntegratorChoice::DEFAULT_DT`]).
    Rk4 {
        /// The step size in seconds.
        dt: f64,
    },
    /// Adaptive Dormand–Prince 5(4) with error control and its own dense output as history.
    Dp5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

impl IntegratorChoice {
    /// The default RK4 step: 1e-3 s.
    pub const DEFAULT_DT: f64 = 1e-3;
    /// The default DP5 relative tolerance: 1e-8.
    pub const DEFAULT_RTOL: f64 = 1e-8;
    /// The default DP5 absolute tolerance: 1e-10.
    pub const DEFAULT_ATOL: f64 = 1e-10;

    /// RK4 at the default step.
    pub const fn rk4() -> Self {
        IntegratorChoice::Rk4 { dt: Self::DEFAULT_DT }
    }

    /// DP5 at the default tolerances.
    pub const fn dp5() -> Self {
        IntegratorChoice::Dp5 { rtol: Self::DEFAULT_RTOL, atol: Self::DEFAULT_ATOL }
    }

    /// `rk4` or `dp5`.
    pub fn keyword(&self) -> &'static str {
        match self {
            IntegratorChoice::Rk4 { .. } => "rk4",
            IntegratorChoice::Dp5 { .. } => "dp5",
        }
    }
}

/// How to run a scenario (docs/model.md §5–6). A plain set of values: [`crate::ScenarioParameters::check`] checks
/// them against the scenario they will run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSettings {
    /// The integrator.
    pub integrator: IntegratorChoice,
    /// The horizon `T` in seconds (15 s for the paper's case).
    pub horizon: f64,
    /// Interval of the trajectory samples (default 0.01 s), independent of the step.
    pub sample_interval: f64,
    /// Interval of the metric grid δ (MSE, convergence; default 1e-3 s, docs/model.md §6).
    pub metric_interval: f64,
    /// A run diverges when any |x| exceeds this (default 1e6, docs/model.md §5).
    pub divergence_threshold: f64,
    /// Convergence: `max_i max_{t ∈ [T − window, T]} Σ_k |z_ik| <` this (default 0.05, docs/model.md §6).
    pub convergence_tolerance: f64,
    /// Convergence window at the end of the horizon (default 1 s, docs/model.md §6).
    pub convergence_window: f64,
    /// Write every weight θ̂_ik to the trajectory, not only ‖θ̂_i‖.
    pub record_weights: bool,
    /// The subsystems (0-based) whose signals the trajectory holds; `None` = all. Metrics always cover all.
    pub recorded_subsystems: Option<Vec<usize>>,
    /// Compute MSE_i (docs/model.md §6; default `true`). A run asked only whether it converges (the runs of a
    /// threshold search) sets it to `false`: the metric grid then skips its points before the convergence window,
    /// and [`Metrics::mse`](crate::Metrics::mse) is empty.
    pub mean_square_error: bool,
    /// A run whose trajectory table (samples × columns × 8 bytes, see [`crate::Scenario::trajectory_shape`]) or
    /// whose replay history (RK4: the steps within τ_max, each holding every replayed component) would be larger
    /// than this is refused before it starts (default [`DEFAULT_MAX_MEMORY_BYTES`]).
    pub max_memory_bytes: u64,
}

/// The default limit on the trajectory table, and on the replay history, of one run: 4 GiB.
pub const DEFAULT_MAX_MEMORY_BYTES: u64 = 4 << 30;

/// Largest number of trajectory samples a run may hold (a guard against `--sample 1e-9`).
pub const MAX_SAMPLES: usize = 20_000_000;

/// The most RK4 steps a run may take.
pub const MAX_STEPS: f64 = 1e10;

impl Default for SimulationSettings {
    /// The defaults of docs/model.md §5–6: RK4 at dt = 1e-3 s, T = 15 s, samples every 0.01 s, δ = 1e-3 s,
    /// divergence at |x| > 1e6, convergence below 0.05 over the last 1 s, every subsystem recorded, MSE computed,
    /// 4 GiB.
    fn default() -> Self {
        Self {
            integrator: IntegratorChoice::rk4(),
            horizon: 15.0,
            sample_interval: 0.01,
            metric_interval: 1e-3,
            divergence_threshold: 1e6,
            convergence_tolerance: 0.05,
            convergence_window: 1.0,
            record_weights: false,
            recorded_subsystems: None,
            mean_square_error: true,
            max_memory_bytes: DEFAULT_MAX_MEMORY_BYTES,
        }
    }
}

/// One simulation setting, as the checks name it; each interface spells it its own way (`--dt` on the command
/// line, `[simulation] dt` in a scenario file). [`Setting::key`] is the settings' own name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Setting {
    /// [`SimulationSettings::horizon`].
    Horizon,
    /// [`SimulationSettings::sample_interval`].
    Sample,
    /// [`SimulationSettings::metric_interval`].
    MetricInterval,
    /// [`SimulationSettings::divergence_threshold`].
    DivergenceThreshold,
    /// [`SimulationSettings::convergence_tolerance`].
    ConvergenceTolerance,
    /// [`SimulationSettings::convergence_window`].
    ConvergenceWindow,
    /// The RK4 step.
    Dt,
    /// The DP5 relative tolerance.
    Rtol,
    /// The DP5 absolute tolerance.
    Atol,
    /// [`SimulationSettings::recorded_subsystems`].
    Record,
    /// [`SimulationSettings::max_memory_bytes`].
    MaxMemory,
    /// The replay delays of the schedule (they size the replay history).
    Delay,
}

impl Setting {
    /// The setting's own name, as scenario files write it: `horizon`, `sample`, `dt`, …
    pub fn key(self) -> &'static str {
        match self {
            Setting::Horizon => "horizon",
            Setting::Sample => "sample",
            Setting::MetricInterval => "metric_interval",
            Setting::DivergenceThreshold => "divergence_threshold",
            Setting::ConvergenceTolerance => "convergence_tolerance",
            Setting::ConvergenceWindow => "convergence_window",
            Setting::Dt => "dt",
            Setting::Rtol => "rtol",
            Setting::Atol => "atol",
            Setting::Record => "record",
            Setting::MaxMemory => "max_memory",
            Setting::Delay => "delay",
        }
    }
}

/// A setting out of range, with the numbers that show it.
#[derive(Debug, Clone, PartialEq)]
pub enum SettingError {
    /// A setting that must be a finite number > 0 is not.
    NotPositive {
        /// Which.
        setting: Setting,
        /// Its value.
        value: f64,
    },
    /// The RK4 step is longer than the horizon.
    StepLongerThanHorizon {
        /// dt in seconds.
        dt: f64,
        /// T in seconds.
        horizon: f64,
    },
    /// The RK4 step is longer than the smallest replay delay (RK4 reads the past from completed steps only).
    StepLongerThanDelay {
        /// dt in seconds.
        dt: f64,
        /// The smallest τ in seconds.
        delay: f64,
    },
    /// The RK4 step gives more than [`MAX_STEPS`] steps.
    TooManySteps {
        /// dt in seconds.
        dt: f64,
        /// T / dt.
        steps: f64,
        /// T in seconds.
        horizon: f64,
    },
    /// The DP5 relative tolerance is below what `f64` arithmetic can deliver.
    ToleranceTooTight {
        /// rtol.
        rtol: f64,
    },
    /// A recorded subsystem does not exist.
    NoSuchSubsystem {
        /// 1-based.
        subsystem: usize,
        /// Subsystems in the network.
        count: usize,
    },
    /// A recorded subsystem is listed twice.
    RecordedTwice {
        /// 1-based.
        subsystem: usize,
    },
    /// A sample grid has more than [`MAX_SAMPLES`] points.
    TooManySamples {
        /// [`Setting::Sample`] or [`Setting::MetricInterval`].
        setting: Setting,
        /// Its interval in seconds.
        interval: f64,
        /// T / interval.
        samples: f64,
        /// T in seconds.
        horizon: f64,
    },
    /// The trajectory table would be larger than the memory limit.
    TrajectoryTooLarge {
        /// The sample interval in seconds.
        interval: f64,
        /// Rows.
        samples: u64,
        /// Columns.
        columns: u64,
        /// samples × columns × 8.
        bytes: f64,
        /// The limit in bytes.
        limit: u64,
    },
    /// The RK4 replay history would be larger than the memory limit.
    HistoryTooLarge {
        /// The largest τ in seconds.
        delay: f64,
        /// dt in seconds.
        dt: f64,
        /// Steps held.
        steps: f64,
        /// Replayed components per step.
        components: usize,
        /// Bytes.
        bytes: f64,
        /// The limit in bytes.
        limit: u64,
    },
}

impl SettingError {
    /// The setting at fault (where a file puts the position of the error).
    pub fn setting(&self) -> Setting {
        match self {
            SettingError::NotPositive { setting, .. } | SettingError::TooManySamples { setting, .. } => *setting,
            SettingError::StepLongerThanHorizon { .. } | SettingError::StepLongerThanDelay { .. } => Setting::Dt,
            // T / dt steps: the horizon is at fault when it alone is too long, even at the default step;
            // otherwise the step is too short for it.
            SettingError::TooManySteps { horizon, .. } => {
                if horizon / IntegratorChoice::DEFAULT_DT > MAX_STEPS {
                    Setting::Horizon
                } else {
                    Setting::Dt
                }
            }
            SettingError::ToleranceTooTight { .. } => Setting::Rtol,
            SettingError::NoSuchSubsystem { .. } | SettingError::RecordedTwice { .. } => Setting::Record,
            SettingError::TrajectoryTooLarge { .. } => Setting::Sample,
            SettingError::HistoryTooLarge { .. } => Setting::Delay,
        }
    }

    /// What is wrong, with the remedies spelled by `spell` (a flag, a file key), without naming the setting at
    /// fault itself (the interface puts it in front).
    pub fn describe(&self, spell: &dyn Fn(Setting) -> String) -> String {
        match *self {
            SettingError::NotPositive { value, .. } => format!("must be a finite number > 0, got {}", exact(value)),
            SettingError::StepLongerThanHorizon { dt, horizon } => {
                format!("{} s is longer than the horizon {} s", exact(dt), exact(horizon))
            }
            SettingError::StepLongerThanDelay { dt, delay } => format!(
                "{dt} s is longer than the smallest replay delay τ = {delay} s; RK4 reads x(t − τ) from completed steps \
                 only, so it needs dt ≤ τ (use a smaller {})",
                spell(Setting::Dt)
            ),
            SettingError::TooManySteps { dt, steps, horizon } => {
                let (steps, limit) = (short(steps), short(MAX_STEPS));
                let remedy = format!("use a shorter {} or a larger {}", spell(Setting::Horizon), spell(Setting::Dt));
                if self.setting() == Setting::Horizon {
                    format!(
                        "{} s at {} = {} s gives {steps} steps; the limit is {limit} ({remedy})",
                        exact(horizon),
                        spell(Setting::Dt),
                        exact(dt)
                    )
                } else {
                    format!(
                        "{} s gives {steps} steps over {} = {} s; the limit is {limit} ({remedy})",
                        exact(dt),
                        spell(Setting::Horizon),
                        exact(horizon)
                    )
                }
            }
            SettingError::ToleranceTooTight { rtol } => {
                format!("{rtol} is below what f64 arithmetic can deliver (1e-14)")
            }
            SettingError::NoSuchSubsystem { subsystem, count } => {
                format!("subsystem {subsystem} does not exist (the network has {count})")
            }
            SettingError::RecordedTwice { subsystem } => format!("subsystem {subsystem} is listed twice"),
            SettingError::TooManySamples { interval, samples, horizon, .. } => {
                format!("{interval} s gives {samples:.3e} samples over {horizon} s; the limit is {MAX_SAMPLES}")
            }
            SettingError::TrajectoryTooLarge { interval, samples, columns, bytes, limit } => format!(
                "{interval} s gives a trajectory of {samples} samples × {columns} columns = {} in memory, above the \
                 limit of {}; sample less often ({}), record fewer subsystems ({}), or raise the limit ({})",
                duration::bytes(bytes),
                duration::bytes(limit as f64),
                spell(Setting::Sample),
                spell(Setting::Record),
                spell(Setting::MaxMemory)
            ),
            SettingError::HistoryTooLarge { delay, dt, steps, components, bytes, limit } => format!(
                "τ = {delay} s at dt = {dt} s keeps {steps:.0} steps of {components} replayed components in the replay \
                 history, {} in memory, above the limit of {}; use a larger {}, a shorter delay, or raise the limit \
                 ({})",
                duration::bytes(bytes),
                duration::bytes(limit as f64),
                spell(Setting::Dt),
                spell(Setting::MaxMemory)
            ),
        }
    }
}

impl fmt::Display for SettingError {
    /// `simulation setting `dt` …`, with the remedies spelled by the settings' own names.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let own = |setting: Setting| format!("`{}`", setting.key());
        write!(f, "simulation setting `{}` {}", self.setting().key(), self.describe(&own))
    }
}

impl std::error::Error for SettingError {}

impl SimulationSettings {
    /// Checks every setting against the schedule it will run on a network of `subsystem_count` subsystems.
    pub(crate) fn check(&self, schedule: &AnomalySchedule, subsystem_count: usize) -> Result<(), SettingError> {
        let positive = |setting: Setting, value: f64| {
            if !value.is_finite() || value <= 0.0 { Err(SettingError::NotPositive { setting, value }) } else { Ok(()) }
        };
        positive(Setting::Horizon, self.horizon)?;
        positive(Setting::Sample, self.sample_interval)?;
        positive(Setting::MetricInterval, self.metric_interval)?;
        positive(Setting::DivergenceThreshold, self.divergence_threshold)?;
        positive(Setting::ConvergenceTolerance, self.convergence_tolerance)?;
        positive(Setting::ConvergenceWindow, self.convergence_window)?;
        match self.integrator {
            IntegratorChoice::Rk4 { dt } => {
                positive(Setting::Dt, dt)?;
                if dt > self.horizon {
                    return Err(SettingError::StepLongerThanHorizon { dt, horizon: self.horizon });
                }
                if let Some(delay) = schedule.min_delay()
                    && delay < dt * (1.0 - 1e-12)
                {
                    return Err(SettingError::StepLongerThanDelay { dt, delay });
                }
                let steps = self.horizon / dt;
                if steps > MAX_STEPS {
                    return Err(SettingError::TooManySteps { dt, steps, horizon: self.horizon });
                }
            }
            IntegratorChoice::Dp5 { rtol, atol } => {
                positive(Setting::Rtol, rtol)?;
                positive(Setting::Atol, atol)?;
                if rtol < 1e-14 {
                    return Err(SettingError::ToleranceTooTight { rtol });
                }
            }
        }
        if let Some(recorded) = &self.recorded_subsystems
            && let Some(bad) = recorded.iter().find(|&&i| i >= subsystem_count)
        {
            return Err(SettingError::NoSuchSubsystem { subsystem: bad + 1, count: subsystem_count });
        }
        if let Some(recorded) = &self.recorded_subsystems {
            let mut seen = vec![false; subsystem_count];
            if let Some(&twice) = recorded.iter().find(|&&i| std::mem::replace(&mut seen[i], true)) {
                return Err(SettingError::RecordedTwice { subsystem: twice + 1 });
            }
        }
        for (setting, interval) in
            [(Setting::Sample, self.sample_interval), (Setting::MetricInterval, self.metric_interval)]
        {
            let samples = self.horizon / interval;
            if samples > MAX_SAMPLES as f64 {
                return Err(SettingError::TooManySamples { setting, interval, samples, horizon: self.horizon });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn too_many_steps_blames_the_horizon_when_it_alone_is_too_long() {
        let key = |s: Setting| format!("`{}`", s.key());
        let long = SettingError::TooManySteps { dt: 1e-3, steps: 1e303, horizon: 1e300 };
        assert_eq!(long.setting(), Setting::Horizon);
        assert_eq!(
            long.describe(&key),
            "1e300 s at `dt` = 0.001 s gives 1e303 steps; the limit is 1e10 (use a shorter `horizon` or a larger `dt`)"
        );
        // A horizon of 100 s is fine at the default step: the step of 1e-9 s is at fault.
        let short_step = SettingError::TooManySteps { dt: 1e-9, steps: 1e11, horizon: 100.0 };
        assert_eq!(short_step.setting(), Setting::Dt);
        assert_eq!(
            short_step.describe(&key),
            "1e-9 s gives 1e11 steps over `horizon` = 100 s; the limit is 1e10 (use a shorter `horizon` or a larger `dt`)"
        );
        let negative = SettingError::NotPositive { setting: Setting::Horizon, value: -1e300 };
        assert_eq!(negative.describe(&key), "must be a finite number > 0, got -1e300");
    }
}
