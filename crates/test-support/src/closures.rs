//! Subsystems defined by closures, and a scalar closed loop built from one.

use std::sync::Arc;

use resilient_anomaly::{AnomalySchedule, AnomalyWindow, ReplayMode};
use resilient_model::{NeighbourStates, NetworkBuilder, SubsystemDynamics};
use resilient_simulation::{ClosedLoopSystem, Scenario, ScenarioParameters, SimulationSettings};

use crate::controllers::plain_controller;

/// α(x) as a closure.
pub type Function = Box<dyn Fn(&[f64]) -> f64 + Send + Sync>;
/// η(x, t) as a closure.
pub type TimeFunction = Box<dyn Fn(&[f64], f64) -> f64 + Send + Sync>;
/// β(x̄) as a closure.
pub type Coupling = Box<dyn Fn(&NeighbourStates<'_>) -> f64 + Send + Sync>;

/// A subsystem whose α, η and β are closures.
pub struct ClosureSubsystem {
    /// n_i.
    pub order: usize,
    /// α_i.
    pub nominal: Function,
    /// η_i.
    pub uncertainty: TimeFunction,
    /// β_i.
    pub coupling: Coupling,
}

impl std::fmt::Debug for ClosureSubsystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ClosureSubsystem(order {})", self.order)
    }
}

impl SubsystemDynamics for ClosureSubsystem {
    fn order(&self) -> usize {
        self.order
    }
    fn nominal_dynamics(&self, x: &[f64]) -> f64 {
        (self.nominal)(x)
    }
    fn model_uncertainty(&self, x: &[f64], t: f64) -> f64 {
        (self.uncertainty)(x, t)
    }
    fn interconnection(&self, neighbours: &NeighbourStates<'_>) -> f64 {
        (self.coupling)(neighbours)
    }
}

/// α = 0.
pub fn zero() -> Function {
    Box::new(|_| 0.0)
}

/// η = 0.
pub fn no_uncertainty() -> TimeFunction {
    Box::new(|_, _| 0.0)
}

/// β = 0.
pub fn no_coupling() -> Coupling {
    Box::new(|_| 0.0)
}

/// One first-order subsystem x' = u + η(x) with the plain controller of gain γ = 1, i.e. x' = −r + η(x).
pub fn scalar_scenario(
    uncertainty: TimeFunction,
    x0: f64,
    windows: Vec<AnomalyWindow>,
    settings: SimulationSettings,
) -> Scenario {
    scalar_parameters(uncertainty, x0, windows, settings).check().expect("a valid scenario")
}

/// The values of [`scalar_scenario`], unchecked.
pub fn scalar_parameters(
    uncertainty: TimeFunction,
    x0: f64,
    windows: Vec<AnomalyWindow>,
    settings: SimulationSettings,
) -> ScenarioParameters {
    let mut builder = NetworkBuilder::new();
    builder.add_subsystem(
        "s",
        Arc::new(ClosureSubsystem { order: 1, nominal: zero(), uncertainty, coupling: no_coupling() }),
        vec![],
    );
    let network = builder.build().unwrap();
    let system = ClosedLoopSystem::new(network, vec![plain_controller(1.0)], vec![x0]).unwrap();
    let schedule = AnomalySchedule::new(windows, ReplayMode::Measurements, 1).unwrap();
    ScenarioParameters { name: "scalar".into(), description: String::new(), system, schedule, settings }
}
