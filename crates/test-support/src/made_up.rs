//! A made-up system whose resilience thresholds are known in closed form.
//!
//! One first-order subsystem `x' = a x + u` (α(x) = a x known to the controller, no uncertainty, no neighbour)
//! under the plain controller `u = −γ x̂ − a x̂` (no approximator, no bounding term, no adaptation), where `x̂` is
//! the received state. Without anomaly `x' = −γ x`. Every window replays with a delay τ longer than the window's
//! end, so the controller receives the constant pre-history `x̂ = x(0) = x0` and `x' = a (x − x*)` with
//! `x* = x0 (1 + γ/a)`: from `x_h` at the window start, `x(t_h + s) = x* − (x* − x_h) e^{a s}`, which falls
//! monotonically. The run diverges when `|x|` exceeds the divergence threshold `D` (here 10), which happens inside
//! the window exactly when `(x* − x_h) e^{a t_d} > x* + D`; otherwise the state decays again after the window and
//! the run converges.

use std::sync::Arc;

use resilient_anomaly::{AnomalySchedule, AnomalyWindow, ReplayMode};
use resilient_model::{NeighbourStates, NetworkBuilder, SubsystemDynamics};
use resilient_simulation::{ClosedLoopSystem, Scenario, ScenarioParameters, SimulationSettings};

use crate::controllers::plain_controller;

/// `a` of `x' = a x + u`.
pub const GROWTH: f64 = 1.0;
/// γ.
pub const GAIN: f64 = 2.0;
/// x(0).
pub const INITIAL: f64 = 1.0;
/// The divergence threshold D on |x|.
pub const DIVERGENCE: f64 = 10.0;

/// `x' = a x + u`.
#[derive(Debug)]
pub struct Unstable;

impl SubsystemDynamics for Unstable {
    fn order(&self) -> usize {
        1
    }
    fn nominal_dynamics(&self, x: &[f64]) -> f64 {
        GROWTH * x[0]
    }
    fn model_uncertainty(&self, _x: &[f64], _t: f64) -> f64 {
        0.0
    }
    fn interconnection(&self, _neighbours: &NeighbourStates<'_>) -> f64 {
        0.0
    }
}

/// The scenario with replay windows `(start, duration)` of delay `delay`, over `horizon` seconds.
pub fn scenario(windows: &[(f64, f64)], delay: f64, horizon: f64) -> Scenario {
    scaled_scenario(1.0, windows, delay, horizon)
}

/// [`scenario`] with x(0), the divergence threshold and the convergence tolerance multiplied by `scale`: the system
/// and its controller are linear, so every state scales with x(0) and the thresholds of [`duration_threshold`] and
/// [`resting_threshold`] stay the same.
pub fn scaled_scenario(scale: f64, windows: &[(f64, f64)], delay: f64, horizon: f64) -> Scenario {
    let mut builder = NetworkBuilder::new();
    builder.add_subsystem("unstable", Arc::new(Unstable), vec![]);
    let network = builder.build().unwrap();
    let system = ClosedLoopSystem::new(network, vec![plain_controller(GAIN)], vec![scale * INITIAL]).unwrap();
    let windows =
        windows.iter().map(|&(start, duration)| AnomalyWindow::replay(start, duration, delay, vec![0])).collect();
    let schedule = AnomalySchedule::new(windows, ReplayMode::Measurements, 1).unwrap();
    let defaults = SimulationSettings::default();
    let (divergence_threshold, convergence_tolerance) = (scale * DIVERGENCE, scale * defaults.convergence_tolerance);
    let settings = SimulationSettings { horizon, divergence_threshold, convergence_tolerance, ..defaults };
    ScenarioParameters {
        name: "made-up".into(),
        description: "x' = x + u under replay".into(),
        system,
        schedule,
        settings,
    }
    .check()
    .expect("a valid scenario")
}

/// `x*`.
pub fn equilibrium() -> f64 {
    INITIAL * (1.0 + GAIN / GROWTH)
}

/// The state at the end of a window of duration `duration` entered at `x_h`.
pub fn after_window(x_h: f64, duration: f64) -> f64 {
    equilibrium() - (equilibrium() - x_h) * (GROWTH * duration).exp()
}

/// The largest duration of a window starting at `start` (from the undisturbed decay) that keeps |x| ≤ D.
pub fn duration_threshold(start: f64) -> f64 {
    let x_h = INITIAL * (-GAIN * start).exp();
    ((equilibrium() + DIVERGENCE) / (equilibrium() - x_h)).ln() / GROWTH
}

/// The smallest resting time between window 1 (`start`, `first`) and window 2 (duration `second`) that keeps
/// |x| ≤ D during window 2.
pub fn resting_threshold(start: f64, first: f64, second: f64) -> f64 {
    let x_end = after_window(INITIAL * (-GAIN * start).exp(), first);
    // Window 2 stays within D when x_h ≥ x* − (x* + D) e^{−a t_d,2}; between the windows x decays as e^{−γ t}.
    let entry = equilibrium() - (equilibrium() + DIVERGENCE) * (-GROWTH * second).exp();
    assert!(x_end < entry && entry < 0.0, "the made-up case needs a negative entry bound");
    (x_end / entry).ln() / GAIN
}
