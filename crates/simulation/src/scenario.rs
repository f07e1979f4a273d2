//! What a simulation runs: the closed-loop system, the anomaly schedule and the settings.

use std::sync::Arc;

use resilient_anomaly::AnomalySchedule;
use resilient_controller::{
    AdaptiveController, BasisChoice, BoundingChoice, ControllerCache, ControllerError, ControllerSettings,
    GaussianRbfSettings, RobustChoice,
};
use resilient_model::Network;

use crate::layout::TrajectoryLayout;
use crate::settings::{SettingError, SimulationSettings};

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
    #[error(transparent)]
    Setting(#[from] SettingError),
    /// The width σ of the Gaussian bases was set on a system with another basis.
    #[error("the width σ applies to Gaussian bases only; this scenario has a custom basis")]
    CustomBasis,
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

    /// Sets the robust law of every controller (eq. 13, 17; docs/model.md §3).
    pub fn set_robust(&mut self, robust: RobustChoice) -> Result<(), ScenarioError> {
        self.modify_controllers(|s| s.robust = robust.clone())
    }

    /// Sets the width σ of every Gaussian basis; an error when a controller has a custom basis.
    pub fn set_basis_width(&mut self, width: f64) -> Result<(), ScenarioError> {
        if self.controller_settings.iter().any(|s| !matches!(s.basis, BasisChoice::Gaussian(_))) {
            return Err(ScenarioError::CustomBasis);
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

/// Everything a run needs, as plain values: a named closed-loop system, an anomaly schedule and the settings.
/// [`check`](Self::check) validates them once into a [`Scenario`], which every run and analysis takes.
#[derive(Debug, Clone)]
pub struct ScenarioParameters {
    /// Name (`paper:bounded-duration`, a file name, …).
    pub name: String,
    /// One line saying what the scenario shows.
    pub description: String,
    /// The closed loop (validated when it was built).
    pub system: ClosedLoopSystem,
    /// The anomaly windows (validated when they were scheduled).
    pub schedule: AnomalySchedule,
    /// How to run it.
    pub settings: SimulationSettings,
}

impl ScenarioParameters {
    /// Checks the settings against the schedule and the network (docs/model.md §5), the schedule's kinds against
    /// the orders of the channels they attack, and the trajectory's size against the memory limit.
    pub fn check(self) -> Result<Scenario, ScenarioError> {
        let network = self.system.network();
        self.settings.check(&self.schedule, network.len())?;
        let orders: Vec<usize> = (0..network.len()).map(|i| network.order(i)).collect();
        self.schedule.check_orders(&orders)?;
        let scenario = Scenario {
            name: self.name,
            description: self.description,
            system: self.system,
            schedule: self.schedule,
            settings: self.settings,
        };
        scenario.check_memory()?;
        Ok(scenario)
    }
}

/// A checked scenario: a named closed-loop system, anomaly schedule and settings that fit each other. Built by
/// [`ScenarioParameters::check`]; changed by [`Scenario::modified`], which checks again.
#[derive(Debug, Clone)]
pub struct Scenario {
    name: String,
    description: String,
    system: ClosedLoopSystem,
    schedule: AnomalySchedule,
    settings: SimulationSettings,
}

impl Scenario {
    /// Name (`paper:bounded-duration`, a file name, …).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// One line saying what the scenario shows.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// The closed loop.
    pub fn system(&self) -> &ClosedLoopSystem {
        &self.system
    }

    /// The anomaly windows.
    pub fn schedule(&self) -> &AnomalySchedule {
        &self.schedule
    }

    /// How it runs.
    pub fn settings(&self) -> &SimulationSettings {
        &self.settings
    }

    /// The scenario as plain values again, to change and [`check`](ScenarioParameters::check).
    pub fn into_parameters(self) -> ScenarioParameters {
        ScenarioParameters {
            name: self.name,
            description: self.description,
            system: self.system,
            schedule: self.schedule,
            settings: self.settings,
        }
    }

    /// Checks that `schedule` fits this scenario's settings and network, as [`with_schedule`](Self::with_schedule)
    /// does, without building the scenario.
    pub fn check_schedule(&self, schedule: &AnomalySchedule) -> Result<(), ScenarioError> {
        let network = self.system.network();
        self.settings.check(schedule, network.len())?;
        let orders: Vec<usize> = (0..network.len()).map(|i| network.order(i)).collect();
        schedule.check_orders(&orders)?;
        Ok(())
    }

    /// This scenario under another anomaly schedule (the trajectory's size does not depend on it).
    pub fn with_schedule(&self, schedule: AnomalySchedule) -> Result<Scenario, ScenarioError> {
        self.check_schedule(&schedule)?;
        Ok(Scenario { schedule, ..self.clone() })
    }

    /// A copy changed by `change` and checked again.
    pub fn modified(&self, change: impl FnOnce(&mut ScenarioParameters)) -> Result<Scenario, ScenarioError> {
        let mut parameters = self.clone().into_parameters();
        change(&mut parameters);
        parameters.check()
    }
    /// The columns of this scenario's trajectory.
    pub fn trajectory_layout(&self) -> TrajectoryLayout {
        let network = self.system.network();
        let m = network.len();
        let recorded = self.settings.recorded_subsystems.clone().unwrap_or_else(|| (0..m).collect());
        let orders: Vec<usize> = (0..m).map(|i| network.order(i)).collect();
        let weights: Vec<usize> = self.system.controllers().iter().map(|c| c.weight_count()).collect();
        TrajectoryLayout::new(recorded, &orders, &weights, self.settings.record_weights)
    }

    /// The trajectory table a run writes: (samples, columns). Samples are `k · sample_interval` up to the horizon;
    /// the columns are those of [`trajectory_layout`](Self::trajectory_layout).
    pub fn trajectory_shape(&self) -> (u64, u64) {
        let settings = &self.settings;
        let samples = (settings.horizon / settings.sample_interval + 1e-9).floor();
        let samples =
            if samples.is_finite() && samples >= 0.0 { samples.min(u64::MAX as f64) as u64 + 1 } else { u64::MAX };
        (samples, self.trajectory_layout().width() as u64)
    }

    /// Bytes of the trajectory table of a run (samples × columns × 8).
    pub fn trajectory_bytes(&self) -> f64 {
        let (samples, columns) = self.trajectory_shape();
        samples as f64 * columns as f64 * 8.0
    }

    /// Refuses a run whose trajectory table would exceed `settings.max_memory_bytes`.
    fn check_memory(&self) -> Result<(), SettingError> {
        let (samples, columns) = self.trajectory_shape();
        let bytes = self.trajectory_bytes();
        let limit = self.settings.max_memory_bytes;
        if bytes > limit as f64 {
            return Err(SettingError::TrajectoryTooLarge {
                interval: self.settings.sample_interval,
                samples,
                columns,
                bytes,
                limit,
            });
        }
        Ok(())
    }
}
