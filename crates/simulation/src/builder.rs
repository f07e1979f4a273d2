//! Building a scenario in Rust, subsystem by subsystem and window by window, with names instead of indices.
//!
//! ```
//! use resilient_anomaly::Replay;
//! use resilient_model::{NeighbourStates, SubsystemDynamics};
//! use resilient_simulation::{ScenarioBuilder, Subsystem, Window, simulate};
//!
//! #[derive(Debug)]
//! struct Drift(f64);
//! impl SubsystemDynamics for Drift {
//!     fn order(&self) -> usize { 1 }
//!     fn nominal_dynamics(&self, x: &[f64]) -> f64 { self.0 * x[0] }
//!     fn model_uncertainty(&self, _x: &[f64], _t: f64) -> f64 { 0.0 }
//!     fn interconnection(&self, n: &NeighbourStates<'_>) -> f64 { 0.1 * n.state(0)[0] }
//! }
//!
//! let scenario = ScenarioBuilder::new("two drifts")
//!     .subsystem(Subsystem::new("a", Drift(0.5), [1.0]).reading(["b"]))
//!     .subsystem(Subsystem::new("b", Drift(0.2), [-1.0]).reading(["a"]))
//!     .window(Window::of(Replay { delay: 0.2 }).at(1.0).lasting(0.5).on(["a"]))
//!     .horizon(5.0)
//!     .build()
//!     .unwrap();
//! assert!(simulate(&scenario).unwrap().metrics.divergence.is_none());
//! ```

use std::sync::Arc;

use resilient_anomaly::{AnomalyKind, AnomalySchedule, AnomalyWindow, ReplayMode, ScheduleError};
use resilient_controller::ControllerSettings;
use resilient_model::{NetworkBuilder, NetworkError, SubsystemDynamics};

use crate::scenario::{ClosedLoopSystem, Scenario, ScenarioError, ScenarioParameters};
use crate::settings::{IntegratorChoice, SimulationSettings};

/// One subsystem of a [`ScenarioBuilder`]: its dynamics (eq. 1), its initial state, the neighbours it reads
/// (N_i, eq. 2) and its controller (eq. 13, 17).
pub struct Subsystem {
    name: String,
    dynamics: Arc<dyn SubsystemDynamics>,
    initial_state: Vec<f64>,
    neighbours: Vec<String>,
    controller: ControllerSettings,
}

impl Subsystem {
    /// The gain γ of a subsystem whose controller is not given: 2 (the theorems need γ > 1).
    pub const DEFAULT_GAIN: f64 = 2.0;

    /// A subsystem named `name` with `dynamics`, starting at `initial_state` (n_i values), reading no neighbour,
    /// controlled with the paper's approximator defaults ([`ControllerSettings::paper`]) and γ =
    /// [`DEFAULT_GAIN`](Self::DEFAULT_GAIN).
    pub fn new(
        name: impl Into<String>,
        dynamics: impl SubsystemDynamics + 'static,
        initial_state: impl Into<Vec<f64>>,
    ) -> Self {
        Self {
            name: name.into(),
            dynamics: Arc::new(dynamics),
            initial_state: initial_state.into(),
            neighbours: Vec::new(),
            controller: ControllerSettings::paper(Self::DEFAULT_GAIN),
        }
    }

    /// The neighbours whose channels it reads, by name, in the order its interconnection expects them.
    pub fn reading<S: Into<String>>(mut self, neighbours: impl IntoIterator<Item = S>) -> Self {
        self.neighbours = neighbours.into_iter().map(Into::into).collect();
        self
    }

    /// The backstepping gain γ_i.
    pub fn gain(mut self, gain: f64) -> Self {
        self.controller.gain = gain;
        self
    }

    /// The whole controller.
    pub fn controller(mut self, controller: ControllerSettings) -> Self {
        self.controller = controller;
        self
    }
}

/// One anomaly window of a [`ScenarioBuilder`], of any kind, built the same way for every kind:
/// `Window::of(kind).at(start).lasting(duration).on(channels)`.
pub struct Window {
    kind: Arc<dyn AnomalyKind>,
    start: f64,
    duration: f64,
    channels: Vec<String>,
}

impl Window {
    /// A window of `kind` (`Replay { delay }`, `Bias { … }`, …), at 0 lasting 0 on no channel until said.
    pub fn of(kind: impl AnomalyKind + 'static) -> Self {
        Self { kind: Arc::new(kind), start: 0.0, duration: 0.0, channels: Vec::new() }
    }

    /// Its start t_h in seconds.
    pub fn at(mut self, start: f64) -> Self {
        self.start = start;
        self
    }

    /// Its duration t_d,h in seconds.
    pub fn lasting(mut self, duration: f64) -> Self {
        self.duration = duration;
        self
    }

    /// The channels it attacks (B_h), by subsystem name.
    pub fn on<S: Into<String>>(mut self, channels: impl IntoIterator<Item = S>) -> Self {
        self.channels = channels.into_iter().map(Into::into).collect();
        self
    }
}

/// Why a [`ScenarioBuilder`] cannot build its scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// A subsystem reads a neighbour, or a window attacks a channel, that no subsystem is named.
    #[error("{context}: no subsystem is named `{name}`")]
    UnknownName {
        /// Where the name was used.
        context: String,
        /// The name.
        name: String,
    },
    /// A subsystem's initial state does not have one value per state.
    #[error("subsystem `{subsystem}`: the initial state has {given} values for a subsystem of order {order}")]
    InitialState {
        /// The subsystem.
        subsystem: String,
        /// Values given.
        given: usize,
        /// n_i.
        order: usize,
    },
    /// Two subsystems have one name.
    #[error("two subsystems are named `{0}`")]
    DuplicateName(String),
    /// The neighbour graph is invalid.
    #[error(transparent)]
    Network(#[from] NetworkError),
    /// The schedule is invalid.
    #[error(transparent)]
    Schedule(#[from] ScheduleError),
    /// The controllers, the initial state or the settings are invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

/// Builds a [`Scenario`] from named subsystems and windows.
pub struct ScenarioBuilder {
    name: String,
    description: String,
    subsystems: Vec<Subsystem>,
    windows: Vec<Window>,
    replay_mode: ReplayMode,
    settings: SimulationSettings,
}

impl ScenarioBuilder {
    /// An empty scenario named `name`, with the default settings ([`SimulationSettings::default`]).
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            description: String::new(),
            subsystems: Vec::new(),
            windows: Vec::new(),
            replay_mode: ReplayMode::Measurements,
            settings: SimulationSettings::default(),
        }
    }

    /// One line saying what the scenario shows.
    pub fn describe(mut self, description: impl Into<String>) -> Self {
        self.description = description.into();
        self
    }

    /// Adds a subsystem (its channel is its number, in the order added).
    pub fn subsystem(mut self, subsystem: Subsystem) -> Self {
        self.subsystems.push(subsystem);
        self
    }

    /// Adds an anomaly window.
    pub fn window(mut self, window: Window) -> Self {
        self.windows.push(window);
        self
    }

    /// The replay mode (docs/model.md §4).
    pub fn replay_mode(mut self, mode: ReplayMode) -> Self {
        self.replay_mode = mode;
        self
    }

    /// The horizon T in seconds.
    pub fn horizon(mut self, horizon: f64) -> Self {
        self.settings.horizon = horizon;
        self
    }

    /// The integrator.
    pub fn integrator(mut self, integrator: IntegratorChoice) -> Self {
        self.settings.integrator = integrator;
        self
    }

    /// Any other setting.
    pub fn settings(mut self, change: impl FnOnce(&mut SimulationSettings)) -> Self {
        change(&mut self.settings);
        self
    }

    /// The checked scenario.
    pub fn build(self) -> Result<Scenario, BuildError> {
        let names: Vec<&str> = self.subsystems.iter().map(|s| s.name.as_str()).collect();
        if let Some(repeated) = names.iter().enumerate().find(|(i, n)| names[..*i].contains(n)).map(|(_, n)| *n) {
            return Err(BuildError::DuplicateName(repeated.to_string()));
        }
        let index = |context: &str, name: &str| {
            names
                .iter()
                .position(|n| *n == name)
                .ok_or_else(|| BuildError::UnknownName { context: context.to_string(), name: name.to_string() })
        };
        let mut network = NetworkBuilder::new();
        let mut controllers = Vec::with_capacity(self.subsystems.len());
        let mut initial_state = Vec::new();
        for subsystem in &self.subsystems {
            let context = format!("subsystem `{}`", subsystem.name);
            let order = subsystem.dynamics.order();
            if subsystem.initial_state.len() != order {
                let given = subsystem.initial_state.len();
                return Err(BuildError::InitialState { subsystem: subsystem.name.clone(), given, order });
            }
            let neighbours = subsystem.neighbours.iter().map(|n| index(&context, n)).collect::<Result<_, _>>()?;
            network.add_subsystem(subsystem.name.clone(), subsystem.dynamics.clone(), neighbours);
            controllers.push(subsystem.controller.clone());
            initial_state.extend_from_slice(&subsystem.initial_state);
        }
        let network = network.build()?;
        let system = ClosedLoopSystem::new(network, controllers, initial_state)?;
        let mut windows = Vec::with_capacity(self.windows.len());
        for (h, window) in self.windows.into_iter().enumerate() {
            let context = format!("window {}", h + 1);
            let channels = window.channels.iter().map(|c| index(&context, c)).collect::<Result<_, _>>()?;
            windows.push(AnomalyWindow { start: window.start, duration: window.duration, channels, kind: window.kind });
        }
        let schedule = AnomalySchedule::new(windows, self.replay_mode, names.len())?;
        let parameters = ScenarioParameters {
            name: self.name,
            description: self.description,
            system,
            schedule,
            settings: self.settings,
        };
        Ok(parameters.check()?)
    }
}
