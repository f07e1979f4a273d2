//! Test subsystems defined by closures.
#![allow(dead_code)]

use std::sync::Arc;

use resilient_anomaly::{AnomalySchedule, AnomalyWindow, ReplayMode};
use resilient_controller::{BasisChoice, BoundingChoice, ControllerSettings, GaussianRbfSettings, StandardBound};
use resilient_model::{NeighbourStates, NetworkBuilder, SubsystemDynamics};
use resilient_simulation::{ClosedLoopSystem, Scenario, ScenarioParameters, SimulationSettings};

pub type Function = Box<dyn Fn(&[f64]) -> f64 + Send + Sync>;
pub type TimeFunction = Box<dyn Fn(&[f64], f64) -> f64 + Send + Sync>;
pub type Coupling = Box<dyn Fn(&NeighbourStates<'_>) -> f64 + Send + Sync>;

/// A subsystem whose α, η and β are closures.
pub struct ClosureSubsystem {
    pub order: usize,
    pub nominal: Function,
    pub uncertainty: TimeFunction,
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

pub fn zero() -> Function {
    Box::new(|_| 0.0)
}

pub fn no_uncertainty() -> TimeFunction {
    Box::new(|_, _| 0.0)
}

pub fn no_coupling() -> Coupling {
    Box::new(|_| 0.0)
}

/// A controller without approximator or bounding term: u = −γ z_n − z_{n−1} − α − β + d·x.
pub fn plain_controller(gain: f64) -> ControllerSettings {
    ControllerSettings {
        gain,
        basis: BasisChoice::Gaussian(GaussianRbfSettings { count: 0, ..Default::default() }),
        bounding: BoundingChoice::Standard(StandardBound::One),
        initial_weights: vec![0.0],
        initial_bounding_parameter: 0.0,
        weight_adaptation_gain: vec![0.0],
        bounding_adaptation_gain: 0.0,
        projection: None,
    }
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

/// x(t) for x'(t) = −x(t − τ), x = x0 on t ≤ 0: x0 Σ_{k=0}^{⌊t/τ⌋+1} (−1)^k (t − (k − 1)τ)^k / k!.
pub fn delay_solution_from_constant(x0: f64, tau: f64, t: f64) -> f64 {
    let terms = (t / tau).floor() as i32 + 1;
    let mut sum = 0.0;
    let mut factorial = 1.0;
    for k in 0..=terms {
        if k > 0 {
            factorial *= k as f64;
        }
        let base = t - (k - 1) as f64 * tau;
        if base > 0.0 || k == 0 {
            sum += (-1f64).powi(k) * base.powi(k) / factorial;
        }
    }
    x0 * sum
}
