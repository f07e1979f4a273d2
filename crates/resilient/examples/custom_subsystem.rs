//! Your own subsystem in Rust: two coupled inverted pendulums, a replay window then a bias, run by DP5.
//! Run: `cargo run --release -p resilient --example custom_subsystem`

use resilient::prelude::*;

/// `InvertedPendulum(a, c, d, k)`: x1' = x2, x2' = a·sin(x1) − c·x2 + u + η + k·sin(neighbour's x1), where the
/// uncertainty η = d·x1·x2 is unknown to the controller (eq. 1–2).
#[derive(Debug)]
struct InvertedPendulum(f64, f64, f64, f64);

impl SubsystemDynamics for InvertedPendulum {
    fn order(&self) -> usize {
        2
    }
    fn nominal_dynamics(&self, x: &[f64]) -> f64 {
        self.0 * x[0].sin() - self.1 * x[1]
    }
    fn model_uncertainty(&self, x: &[f64], _t: f64) -> f64 {
        self.2 * x[0] * x[1]
    }
    fn interconnection(&self, neighbours: &NeighbourStates<'_>) -> f64 {
        self.3 * neighbours.state(0)[0].sin()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scenario = ScenarioBuilder::new("two inverted pendulums")
        .subsystem(
            Subsystem::new("left", InvertedPendulum(4.0, 0.2, 0.3, 0.5), [0.8, 0.0]).reading(["right"]).gain(2.5),
        )
        .subsystem(Subsystem::new("right", InvertedPendulum(3.0, 0.1, -0.2, 0.8), [-0.5, 0.3]).reading(["left"]))
        .window(Window::of(Replay { delay: 0.1 }).at(2.0).lasting(0.4).on(["left", "right"]))
        .window(Window::of(Bias { offsets: ComponentValues(vec![0.2, 0.0]) }).at(5.0).lasting(1.0).on(["right"]))
        .integrator(IntegratorChoice::dp5())
        .horizon(10.0)
        .build()?;
    let result = simulate(&scenario)?;
    println!("MSE {:?}, converged: {}", result.metrics.mse, result.metrics.converged);
    Ok(())
}
