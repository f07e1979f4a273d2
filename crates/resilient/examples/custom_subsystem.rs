//! Your own interconnected system in Rust: two damped inverted pendulums on carts... simplified to a chain of
//! integrators with a nonlinear drift, coupled to each other, under a replay window and a bias injection.
//!
//! Shows: implementing [`SubsystemDynamics`] (with its gradient, for the Lipschitz estimates of the bounds), building
//! a network and its controllers, mixing anomaly kinds in one schedule, simulating with DP5, and asking for the
//! resilience bounds (which apply to replay only, so the report says so for this mixed schedule).
//!
//! Run: `cargo run --release -p resilient --example custom_subsystem`

use std::sync::Arc;

use resilient::anomaly::{AnomalySchedule, AnomalyWindow, Bias, ComponentValues, ReplayMode};
use resilient::bounds::{AnalysisOptions, analyse};
use resilient::controller::ControllerSettings;
use resilient::model::{NeighbourStates, NetworkBuilder, SubsystemDynamics};
use resilient::simulation::{ClosedLoopSystem, IntegratorChoice, ScenarioParameters, SimulationSettings, simulate};

/// x1' = x2, x2' = a·sin(x1) − c·x2 + u + η + k·sin(neighbour x1): an unstable pendulum (a > 0) with a known
/// coupling and an uncertainty η = d·x1·x2 the controller does not know.
#[derive(Debug)]
struct InvertedPendulum {
    a: f64,
    c: f64,
    d: f64,
    k: f64,
}

impl SubsystemDynamics for InvertedPendulum {
    fn order(&self) -> usize {
        2
    }
    fn nominal_dynamics(&self, x: &[f64]) -> f64 {
        self.a * x[0].sin() - self.c * x[1]
    }
    fn model_uncertainty(&self, x: &[f64], _t: f64) -> f64 {
        self.d * x[0] * x[1]
    }
    fn interconnection(&self, neighbours: &NeighbourStates<'_>) -> f64 {
        (0..neighbours.len()).map(|k| self.k * neighbours.state(k)[0].sin()).sum()
    }
    fn nominal_gradient(&self, x: &[f64], gradient: &mut [f64]) -> bool {
        gradient[0] = self.a * x[0].cos();
        gradient[1] = -self.c;
        true
    }
    fn interconnection_gradient(&self, neighbours: &NeighbourStates<'_>, gradient: &mut [f64]) -> bool {
        for k in 0..neighbours.len() {
            gradient[2 * k] = self.k * neighbours.state(k)[0].cos();
            gradient[2 * k + 1] = 0.0;
        }
        true
    }
}

fn main() {
    let mut builder = NetworkBuilder::new();
    builder.add_subsystem("left", Arc::new(InvertedPendulum { a: 4.0, c: 0.2, d: 0.3, k: 0.5 }), vec![1]);
    builder.add_subsystem("right", Arc::new(InvertedPendulum { a: 3.0, c: 0.1, d: -0.2, k: 0.8 }), vec![0]);
    let network = builder.build().expect("a valid graph");
    let controllers = vec![ControllerSettings::paper(2.5), ControllerSettings::paper(2.0)];
    let system = ClosedLoopSystem::new(network, controllers, vec![0.8, 0.0, -0.5, 0.3]).expect("valid controllers");

    let windows = vec![
        AnomalyWindow::replay(2.0, 0.4, 0.1, vec![0, 1]),
        AnomalyWindow {
            start: 5.0,
            duration: 1.0,
            channels: vec![1],
            kind: Arc::new(Bias { offsets: ComponentValues(vec![0.2, 0.0]) }),
        },
    ];
    let schedule = AnomalySchedule::new(windows, ReplayMode::Measurements, 2).expect("a valid schedule");
    let settings = SimulationSettings {
        integrator: IntegratorChoice::Dp5 { rtol: 1e-8, atol: 1e-10 },
        horizon: 10.0,
        ..SimulationSettings::default()
    };
    let scenario = ScenarioParameters {
        name: "two inverted pendulums".into(),
        description: "replay on both channels, then a bias on the right one".into(),
        system,
        schedule,
        settings,
    }
    .check()
    .expect("a valid scenario");

    let result = simulate(&scenario).expect("the run can be carried out");
    println!("{}: {}", scenario.name(), scenario.description());
    for (i, mse) in result.metrics.mse.iter().enumerate() {
        println!("  MSE(x{}1) = {mse:.4}", i + 1);
    }
    match &result.metrics.divergence {
        Some(d) => println!("  {d}"),
        None => println!(
            "  converged: {} ({} steps, {} rejected)",
            result.metrics.converged, result.statistics.steps, result.statistics.rejected_steps
        ),
    }

    match analyse(&scenario, &AnalysisOptions::default()) {
        Ok(report) => match &report.not_applicable {
            Some(reason) => println!("  bounds: {reason}"),
            None => println!("  Theorem 1: t_d* = {}", report.duration.t_d_bound),
        },
        Err(e) => println!("  bounds: {e}"),
    }
}
