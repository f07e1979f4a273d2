//! What a simulation runs: the closed-loop system, the anomaly schedule and the settings.

use std::sync::Arc;

use resilient_anomaly::{AnomalySchedule, ReplayMode};
use resilient_controller::{
    AdaptiveController, BasisChoice, BoundingChoice, ControllerCache, ControllerError, ControllerSettings,
    GaussianRbfSettings,
};
use resilient_model::Network;

/// Why a scenario or its settings are invalid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// A controller's settings are invalid.
    #[error("subsystem {subsystem} (`{name}`): {source}")]
    Controller {
        /// 1-based subsystem number.
        subsystem: usize,
        /// Its name.
        name: String,
        /// What is wrong.
        source: ControllerError,
    },
    /// The number of controllers differs from the number of subsystems.
    #[error("{controllers} controllers for {subsystems} subsystems")]
    ControllerCount {
        /// Controllers given.
        controllers: usize,
        /// Subsystems in the network.
        subsystems: usize,
    },
    /// The initial state has the wrong length or a non-finite entry.
    #[error("initial state: {0}")]
    InitialState(String),
    /// A simulation setting is out of range.
    #[error("simulation setting `{field}` {message}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// An override cannot be applied.
    #[error("{0}")]
    Override(String),
    /// The schedule does not fit the network (e.g. a bias with the wrong number of offsets).
    #[error(transparent)]
    Schedule(#[from] resilient_anomaly::ScheduleError),
}

/// The interconnected plant with one adaptive controller per subsystem and the initial plant state.
#[derive(Debug, Clone)]
pub struct ClosedLoopSystem {
    network: Network,
    controller_settings: Vec<Arc<ControllerSettings>>,
    controllers: Vec<Arc<AdaptiveController>>,
    initial_state: Vec<f64>,
}

impl ClosedLoopSystem {
    /// Validates controllers (one per subsystem, in network order) and the flat initial plant state.
    pub fn new(
        network: Network,
        controller_settings: Vec<ControllerSettings>,
        initial_state: Vec<f64>,
    ) -> Result<Self, ScenarioError> {
        if controller_settings.len() != network.len() {
            return Err(ScenarioError::ControllerCount {
                controllers: controller_settings.len(),
                subsystems: network.len(),
            });
        }
        if initial_state.len() != network.state_dimension() {
            return Err(ScenarioError::InitialState(format!(
                "{} values for a plant of dimension {}",
                initial_state.len(),
                network.state_dimension()
            )));
        }
        if let Some(index) = initial_state.iter().position(|v| !v.is_finite()) {
            let (i, k) = network.locate(index);
            return Err(ScenarioError::InitialState(format!("{} is not finite", network.state_label(i, k))));
        }
        let controller_settings = share_settings(controller_settings);
        let controllers = build_controllers(&network, &controller_settings)?;
        Ok(Self { network, controller_settings, controllers, initial_state })
    }

    /// The network.
    pub fn network(&self) -> &Network {
        &self.network
    }

    /// The validated controllers, one per subsystem (identical ones are shared).
    pub fn controllers(&self) -> &[Arc<AdaptiveController>] {
        &self.controllers
    }

    /// The controllers' settings, one per subsystem (identical ones are shared).
    pub fn controller_settings(&self) -> &[Arc<ControllerSettings>] {
        &self.controller_settings
    }

    /// The flat initial plant state `x(0)`.
    pub fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    /// Changes every controller's settings with `change` and re-validates them.
    pub fn modify_controllers(&mut self, mut change: impl FnMut(&mut ControllerSettings)) -> Result<(), ScenarioError> {
        let settings: Vec<ControllerSettings> = self
            .controller_settings
            .iter()
            .map(|s| {
                let mut s = ControllerSettings::clone(s);
                change(&mut s);
                s
            })
            .collect();
        let settings = share_settings(settings);
        self.controllers = build_controllers(&self.network, &settings)?;
        self.controller_settings = settings;
        Ok(())
    }

    /// Replaces every controller's bounding function Ω_i.
    pub fn set_bounding(&mut self, bounding: BoundingChoice) -> Result<(), ScenarioError> {
        self.modify_controllers(|s| s.bounding = bounding.clone())
    }

    /// Sets the width σ of every Gaussian basis; an error when a controller has a custom basis.
    pub fn set_basis_width(&mut self, width: f64) -> Result<(), ScenarioError> {
        if self.controller_settings.iter().any(|s| !matches!(s.basis, BasisChoice::Gaussian(_))) {
            return Err(ScenarioError::Override(
                "--sigma applies to Gaussian bases only; this scenario has a custom basis".into(),
            ));
        }
        self.modify_controllers(|s| {
            if let BasisChoice::Gaussian(g) = &mut s.basis {
                *g = GaussianRbfSettings { width, ..*g };
            }
        })
    }

    /// Dimension of the full closed-loop state `(x, θ̂, λ̂)`.
    pub fn closed_loop_dimension(&self) -> usize {
        self.network.state_dimension()
            + self.controllers.iter().map(|c| c.weight_count()).sum::<usize>()
            + self.controllers.len()
    }
}

/// Shares identical settings (compared with the most recent distinct ones), so a network of 10⁵ subsystems
/// with a handful of controller kinds holds a handful of settings.
fn share_settings(settings: Vec<ControllerSettings>) -> Vec<Arc<ControllerSettings>> {
    let mut recent: Vec<Arc<ControllerSettings>> = Vec::new();
    let mut shared = Vec::with_capacity(settings.len());
    // Not `into_iter().map().collect()`: that reuses the input's allocation, sized for the settings themselves.
    shared.extend(settings.into_iter().map(|s| {
        if let Some(found) = recent.iter().find(|r| r.same_as(&s)) {
            return found.clone();
        }
        let shared = Arc::new(s);
        if recent.len() == 8 {
            recent.remove(0);
        }
        recent.push(shared.clone());
        shared
    }));
    shared
}

fn build_controllers(
    network: &Network,
    settings: &[Arc<ControllerSettings>],
) -> Result<Vec<Arc<AdaptiveController>>, ScenarioError> {
    let mut cache = ControllerCache::default();
    let mut built: Vec<Arc<AdaptiveController>> = Vec::with_capacity(settings.len());
    let mut recent: Vec<(usize, Arc<AdaptiveController>)> = Vec::new();
    for (i, s) in settings.iter().enumerate() {
        let order = network.order(i);
        // The same settings (shared Arc) and order give the same controller.
        if let Some((_, controller)) =
            recent.iter().find(|(k, c)| Arc::ptr_eq(&settings[*k], s) && c.design().order() == order)
        {
            built.push(controller.clone());
            continue;
        }
        let controller = Arc::new(s.build_cached(order, &mut cache).map_err(|source| ScenarioError::Controller {
            subsystem: i + 1,
            name: network.name(i).to_string(),
            source,
        })?);
        if recent.len() == 8 {
            recent.remove(0);
        }
        recent.push((i, controller.clone()));
        built.push(controller);
    }
    Ok(built)
}

/// Which integrator runs the simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegratorChoice {
    /// Classical fixed-step RK4 (the default, dt = 1e-3 s).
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
    /// `rk4` or `dp5`.
    pub fn keyword(&self) -> &'static str {
        match self {
            IntegratorChoice::Rk4 { .. } => "rk4",
            IntegratorChoice::Dp5 { .. } => "dp5",
        }
    }
}

/// How to run a scenario (docs/model.md §5–6).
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
    /// A run whose trajectory table (samples × columns × 8 bytes, see [`Scenario::trajectory_shape`]) or whose
    /// replay history (RK4: the steps within τ_max, each holding every replayed component) would be larger than
    /// this is refused before it starts (default [`DEFAULT_MAX_MEMORY_BYTES`]).
    pub max_memory_bytes: u64,
}

/// The default limit on the trajectory table, and on the replay history, of one run: 4 GiB.
pub const DEFAULT_MAX_MEMORY_BYTES: u64 = 4 << 30;

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            integrator: IntegratorChoice::Rk4 { dt: 1e-3 },
            horizon: 15.0,
            sample_interval: 0.01,
            metric_interval: 1e-3,
            divergence_threshold: 1e6,
            convergence_tolerance: 0.05,
            convergence_window: 1.0,
            record_weights: false,
            recorded_subsystems: None,
            max_memory_bytes: DEFAULT_MAX_MEMORY_BYTES,
        }
    }
}

/// Largest number of trajectory samples a run may hold (a guard against `--sample 1e-9`).
pub const MAX_SAMPLES: usize = 20_000_000;

impl SimulationSettings {
    /// Checks every setting against the schedule it will run.
    pub fn validate(&self, schedule: &AnomalySchedule, subsystem_count: usize) -> Result<(), ScenarioError> {
        let positive = |field: &'static str, value: f64| {
            if !value.is_finite() || value <= 0.0 {
                Err(ScenarioError::Setting { field, message: format!("must be a finite number > 0, got {value}") })
            } else {
                Ok(())
            }
        };
        positive("horizon", self.horizon)?;
        positive("sample", self.sample_interval)?;
        positive("metric_interval", self.metric_interval)?;
        positive("divergence_threshold", self.divergence_threshold)?;
        positive("convergence_tolerance", self.convergence_tolerance)?;
        positive("convergence_window", self.convergence_window)?;
        match self.integrator {
            IntegratorChoice::Rk4 { dt } => {
                positive("dt", dt)?;
                if dt > self.horizon {
                    return Err(ScenarioError::Setting {
                        field: "dt",
                        message: format!("{dt} s is longer than the horizon {} s", self.horizon),
                    });
                }
                if let Some(tau) = schedule.min_delay()
                    && tau < dt * (1.0 - 1e-12)
                {
                    return Err(ScenarioError::Setting {
                        field: "dt",
                        message: format!(
                            "{dt} s is longer than the smallest replay delay τ = {tau} s; RK4 reads x(t − τ) \
                                 from completed steps only, so it needs dt ≤ τ (use a smaller --dt)"
                        ),
                    });
                }
                let steps = self.horizon / dt;
                if steps > 1e10 {
                    return Err(ScenarioError::Setting {
                        field: "dt",
                        message: format!("{dt} s gives {steps:.2e} steps over {} s; the limit is 1e10", self.horizon),
                    });
                }
            }
            IntegratorChoice::Dp5 { rtol, atol } => {
                positive("rtol", rtol)?;
                positive("atol", atol)?;
                if rtol < 1e-14 {
                    return Err(ScenarioError::Setting {
                        field: "rtol",
                        message: format!("{rtol} is below what f64 arithmetic can deliver (1e-14)"),
                    });
                }
            }
        }
        if let Some(recorded) = &self.recorded_subsystems
            && let Some(bad) = recorded.iter().find(|&&i| i >= subsystem_count)
        {
            return Err(ScenarioError::Setting {
                field: "record",
                message: format!("subsystem {} does not exist (the network has {subsystem_count})", bad + 1),
            });
        }
        for (field, interval) in [("sample", self.sample_interval), ("metric_interval", self.metric_interval)] {
            let samples = self.horizon / interval;
            if samples > MAX_SAMPLES as f64 {
                return Err(ScenarioError::Setting {
                    field,
                    message: format!(
                        "{interval} s gives {samples:.3e} samples over {} s; the limit is {MAX_SAMPLES}",
                        self.horizon
                    ),
                });
            }
        }
        Ok(())
    }
}

/// A named closed-loop system, anomaly schedule and settings: everything a run needs.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name (`paper:bounded-duration`, a file name, …).
    pub name: String,
    /// One line saying what the scenario shows.
    pub description: String,
    /// The closed loop.
    pub system: ClosedLoopSystem,
    /// The anomaly windows.
    pub schedule: AnomalySchedule,
    /// How to run it.
    pub settings: SimulationSettings,
}

impl Scenario {
    /// The trajectory table a run writes: (samples, columns). Samples are `k · sample_interval` up to the horizon;
    /// the columns are `t`, then per recorded subsystem its states, received states, `u`, λ̂, ‖θ̂‖ (and every θ̂_ik
    /// with `record_weights`), and `J`.
    pub fn trajectory_shape(&self) -> (u64, u64) {
        let settings = &self.settings;
        let samples = (settings.horizon / settings.sample_interval + 1e-9).floor();
        let samples =
            if samples.is_finite() && samples >= 0.0 { samples.min(u64::MAX as f64) as u64 + 1 } else { u64::MAX };
        let network = self.system.network();
        let controllers = self.system.controllers();
        let column = |i: usize| -> u64 {
            let weights = if settings.record_weights { controllers[i].weight_count() as u64 } else { 0 };
            2 * network.order(i) as u64 + 3 + weights
        };
        let columns = 2 + match &settings.recorded_subsystems {
            Some(recorded) => recorded.iter().filter(|&&i| i < network.len()).map(|&i| column(i)).sum::<u64>(),
            None => (0..network.len()).map(column).sum::<u64>(),
        };
        (samples, columns)
    }

    /// Bytes of the trajectory table of a run (samples × columns × 8).
    pub fn trajectory_bytes(&self) -> f64 {
        let (samples, columns) = self.trajectory_shape();
        samples as f64 * columns as f64 * 8.0
    }

    /// Refuses a run whose trajectory table would exceed `settings.max_memory_bytes`.
    pub fn check_memory(&self) -> Result<(), ScenarioError> {
        let (samples, columns) = self.trajectory_shape();
        let bytes = self.trajectory_bytes();
        let limit = self.settings.max_memory_bytes;
        if bytes > limit as f64 {
            return Err(ScenarioError::Setting {
                field: "sample",
                message: format!(
                    "{} s gives a trajectory of {samples} samples × {columns} columns = {} in memory, above the \
                     limit of {}; sample less often (--sample), record fewer subsystems (--record), or raise the \
                     limit (--max-memory)",
                    self.settings.sample_interval,
                    resilient_text::duration::bytes(bytes),
                    resilient_text::duration::bytes(limit as f64)
                ),
            });
        }
        Ok(())
    }

    /// Sets the replay mode.
    pub fn set_replay_mode(&mut self, mode: ReplayMode) {
        self.schedule.set_replay_mode(mode);
    }
}
