//! Property tests of the engine on random small systems and random valid schedules.

use std::sync::Arc;

use proptest::prelude::*;
use resilient_anomaly::{AnomalySchedule, AnomalyWindow, ReplayMode};
use resilient_controller::{Basis, ControllerSettings, GaussianRbf};
use resilient_model::NetworkBuilder;
use resilient_simulation::{
    ClosedLoopSystem, IntegratorChoice, Scenario, ScenarioParameters, SimulationSettings, simulate,
};
use resilient_test_support::closures::*;

/// A random subsystem: order, gain, a nominal term a·sin(x1) + b·x_n, an uncertainty c·sin(x1)·x_n or an exactly
/// representable θ*ᵀπ(x), and couplings e·sin(neighbour x1).
#[derive(Debug, Clone)]
struct RandomSubsystem {
    order: usize,
    gain: f64,
    a: f64,
    b: f64,
    c: f64,
    e: f64,
    initial: Vec<f64>,
    theta_star: Vec<f64>,
}

fn subsystem() -> impl Strategy<Value = RandomSubsystem> {
    (1usize..=3, 1.2f64..3.0, -2.0f64..2.0, -1.0f64..1.0, -0.5f64..0.5, -0.5f64..0.5).prop_flat_map(
        |(order, gain, a, b, c, e)| {
            (proptest::collection::vec(-1.5f64..1.5, order), proptest::collection::vec(-1.0f64..1.0, 10))
                .prop_map(move |(initial, theta_star)| RandomSubsystem { order, gain, a, b, c, e, initial, theta_star })
        },
    )
}

#[derive(Debug, Clone)]
struct RandomWindow {
    start: f64,
    duration: f64,
    delay: f64,
    channels: Vec<bool>,
}

fn window() -> impl Strategy<Value = RandomWindow> {
    (0.0f64..2.5, 0.01f64..1.0, 0.005f64..0.5, proptest::collection::vec(any::<bool>(), 3))
        .prop_map(|(start, duration, delay, channels)| RandomWindow { start, duration, delay, channels })
}

/// Builds the scenario; `exact` makes the uncertainty exactly representable by each controller's basis.
fn build(
    subsystems: &[RandomSubsystem],
    windows: &[RandomWindow],
    exact: bool,
    integrator: IntegratorChoice,
) -> Scenario {
    let m = subsystems.len();
    let mut builder = NetworkBuilder::new();
    for (i, s) in subsystems.iter().enumerate() {
        let n = s.order;
        let (a, b, c, e) = (s.a, s.b, s.c, s.e);
        let basis = GaussianRbf::diagonal(n, 10, -1.0, 1.0, 0.5);
        let theta = s.theta_star.clone();
        let uncertainty: TimeFunction = if exact {
            Box::new(move |x: &[f64], _t| {
                let mut pi = [0.0; 10];
                basis.evaluate(x, &mut pi);
                theta.iter().zip(pi).map(|(w, p)| w * p).sum::<f64>()
            })
        } else {
            Box::new(move |x: &[f64], _t| c * x[0].sin() * x[n - 1])
        };
        let dynamics = ClosureSubsystem {
            order: n,
            nominal: Box::new(move |x: &[f64]| a * x[0].sin() + b * x[n - 1]),
            uncertainty,
            coupling: Box::new(move |nb: &resilient_model::NeighbourStates<'_>| {
                (0..nb.len()).map(|k| e * nb.state(k)[0].sin()).sum()
            }),
        };
        let neighbours: Vec<usize> = (0..m).filter(|&j| j != i).collect();
        builder.add_subsystem(format!("s{i}"), Arc::new(dynamics), neighbours);
    }
    let network = builder.build().unwrap();
    let controllers = subsystems.iter().map(|s| ControllerSettings::paper(s.gain)).collect();
    let initial = subsystems.iter().flat_map(|s| s.initial.clone()).collect();
    let system = ClosedLoopSystem::new(network, controllers, initial).unwrap();
    // Keep the windows valid: attacked channels within the network, and on each channel no overlap (drop a window
    // that would overlap an earlier one on any of its channels).
    let mut accepted: Vec<AnomalyWindow> = Vec::new();
    for w in windows {
        let channels: Vec<usize> = (0..m).filter(|&j| w.channels[j]).collect();
        if channels.is_empty() {
            continue;
        }
        let overlaps = accepted.iter().any(|o| {
            o.channels.iter().any(|c| channels.contains(c)) && w.start < o.end() && o.start < w.start + w.duration
        });
        if !overlaps {
            accepted.push(AnomalyWindow::replay(w.start, w.duration, w.delay, channels));
        }
    }
    let schedule = AnomalySchedule::new(accepted, ReplayMode::Measurements, m).unwrap();
    let settings = SimulationSettings { integrator, horizon: 3.0, sample_interval: 0.01, ..Default::default() };
    ScenarioParameters { name: "random".into(), description: String::new(), system, schedule, settings }
        .check()
        .expect("a valid scenario")
}

fn rk4(dt: f64) -> IntegratorChoice {
    IntegratorChoice::Rk4 { dt }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Every output is finite, or the run says it diverged (and what it wrote before is finite).
    #[test]
    fn outputs_are_finite_or_the_run_reports_divergence(
        subsystems in proptest::collection::vec(subsystem(), 1..=3),
        windows in proptest::collection::vec(window(), 0..=3),
    ) {
        let scenario = build(&subsystems, &windows, false, rk4(0.005));
        let result = simulate(&scenario).unwrap();
        for row in result.trajectory.rows() {
            prop_assert!(row.iter().all(|v| v.is_finite()));
        }
        prop_assert!(result.metrics.mse.iter().all(|v| v.is_finite()));
        prop_assert!(result.metrics.final_error.iter().all(|v| v.is_finite()));
        if let Some(d) = &result.metrics.divergence {
            prop_assert!(d.time > 0.0 && d.time <= 3.0);
            prop_assert!(!result.metrics.converged);
        } else {
            prop_assert_eq!(result.end_time, 3.0);
        }
    }

    /// RK4 at a small step and DP5 at a tight tolerance agree when both runs stay bounded.
    #[test]
    fn rk4_and_dp5_agree_where_both_stay_bounded(
        subsystems in proptest::collection::vec(subsystem(), 1..=2),
        windows in proptest::collection::vec(window(), 0..=2),
    ) {
        let fixed = simulate(&build(&subsystems, &windows, false, rk4(5e-4))).unwrap();
        let adaptive = simulate(&build(&subsystems, &windows, false, IntegratorChoice::Dp5 { rtol: 1e-10, atol: 1e-12 })).unwrap();
        prop_assume!(fixed.metrics.divergence.is_none() && adaptive.metrics.divergence.is_none());
        prop_assume!(fixed.metrics.max_abs_state < 50.0);
        let plant: Vec<usize> = (1..fixed.trajectory.columns().len()).filter(|&c| fixed.trajectory.columns()[c].starts_with('x')).collect();
        for (a, b) in fixed.trajectory.rows().zip(adaptive.trajectory.rows()) {
            for &c in &plant {
                prop_assert!((a[c] - b[c]).abs() <= 1e-6 * a[c].abs().max(1.0), "t = {}: {} vs {}", a[0], a[c], b[c]);
            }
        }
    }

    /// Without anomaly and with an exactly representable uncertainty, V_M (eq. 62) never increases.
    #[test]
    fn lyapunov_function_never_increases_without_anomaly(
        subsystems in proptest::collection::vec(subsystem(), 1..=3),
    ) {
        let scenario = build(&subsystems, &[], true, rk4(1e-3));
        let scenario = scenario
            .modified(|p| {
                p.settings.record_weights = true;
            })
            .expect("valid settings");
        let result = simulate(&scenario).unwrap();
        prop_assume!(result.metrics.divergence.is_none());
        let t = &result.trajectory;
        let controllers = scenario.system().controllers();
        let offsets = scenario.system().network().state_offsets().to_vec();
        let mut previous = f64::INFINITY;
        for row in t.rows() {
            let mut v = 0.0;
            for (i, s) in subsystems.iter().enumerate() {
                let x = &row[1 + offsets[i]..1 + offsets[i + 1]];
                let mut z = vec![0.0; s.order];
                controllers[i].design().error_coordinates(x, &mut z);
                v += 0.5 * z.iter().map(|z| z * z).sum::<f64>();
                let first = t.column_index(&format!("theta{}_1", i + 1)).unwrap();
                for k in 0..10 {
                    v += 0.5 * (s.theta_star[k] - row[first + k]).powi(2);
                }
                v += 0.5 * row[t.column_index(&format!("lambda{}", i + 1)).unwrap()].powi(2);
            }
            prop_assert!(v <= previous + 1e-9 * previous.max(1.0), "V_M rose to {} from {} at t = {}", v, previous, row[0]);
            previous = v;
        }
    }
}
