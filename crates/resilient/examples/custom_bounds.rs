//! The resilience bounds of your own system: a subsystem that gives its gradients, so the Lipschitz constants of
//! Theorems 1–2 come from exact gradients (not central differences), and the two theorems for a replay schedule.
//! Run: `cargo run --release -p resilient --example custom_bounds`

use resilient::prelude::*;

/// `InvertedPendulum(a, c, k)`: x1' = x2, x2' = a·sin(x1) − c·x2 + u + k·sin(neighbour's x1) (eq. 1–2).
#[derive(Debug)]
struct InvertedPendulum(f64, f64, f64);

impl SubsystemDynamics for InvertedPendulum {
    fn order(&self) -> usize {
        2
    }
    fn nominal_dynamics(&self, x: &[f64]) -> f64 {
        self.0 * x[0].sin() - self.1 * x[1]
    }
    fn model_uncertainty(&self, x: &[f64], _t: f64) -> f64 {
        0.3 * x[0] * x[1]
    }
    fn interconnection(&self, neighbours: &NeighbourStates<'_>) -> f64 {
        self.2 * neighbours.state(0)[0].sin()
    }
    /// ∂α/∂x: the bounds estimate L_α from it (Assumption 1).
    fn nominal_gradient(&self, x: &[f64], gradient: &mut [f64]) -> bool {
        gradient.copy_from_slice(&[self.0 * x[0].cos(), -self.1]);
        true
    }
    /// ∂β/∂x̄, neighbour after neighbour: the bounds estimate L_β from it (eq. 35).
    fn interconnection_gradient(&self, neighbours: &NeighbourStates<'_>, gradient: &mut [f64]) -> bool {
        gradient.copy_from_slice(&[self.2 * neighbours.state(0)[0].cos(), 0.0]);
        true
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scenario = ScenarioBuilder::new("two inverted pendulums")
        .subsystem(Subsystem::new("left", InvertedPendulum(4.0, 0.2, 0.5), [0.8, 0.0]).reading(["right"]).gain(2.5))
        .subsystem(Subsystem::new("right", InvertedPendulum(3.0, 0.1, 0.8), [-0.5, 0.3]).reading(["left"]))
        .window(Window::of(Replay { delay: 0.1 }).at(2.0).lasting(0.4).on(["left", "right"]))
        .window(Window::of(Replay { delay: 0.1 }).at(6.0).lasting(0.4).on(["left"]))
        .horizon(10.0)
        .build()?;
    let report = analyse(&scenario, &AnalysisOptions::default())?;
    print!("{}", report.to_text());
    Ok(())
}
