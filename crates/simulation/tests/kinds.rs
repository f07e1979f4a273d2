//! Every anomaly kind's received value against its definition, on a scalar loop x' = −r whose trajectory is known in
//! closed form (the plain controller of gain 1 applies u = −r).

use std::sync::Arc;

use resilient_anomaly::{
    AnomalyKind, AnomalySchedule, AnomalyWindow, Bias, ComponentValues, DeliveryContext, Hold, Noise, PacketDrop, Ramp,
    ReplayMode, Scale,
};
use resilient_model::NetworkBuilder;
use resilient_simulation::{
    ClosedLoopSystem, IntegratorChoice, ScenarioParameters, SimulationResult, SimulationSettings, simulate,
};
use resilient_test_support::closures::*;
use resilient_test_support::controllers::plain_controller;

const START: f64 = 0.5;
const DURATION: f64 = 1.0;

fn run_kind(kind: Arc<dyn AnomalyKind>) -> SimulationResult {
    let window = AnomalyWindow { start: START, duration: DURATION, channels: vec![0], kind };
    let settings = SimulationSettings {
        integrator: IntegratorChoice::Rk4 { dt: 1e-3 },
        horizon: 2.0,
        sample_interval: 0.01,
        ..Default::default()
    };
    simulate(&scalar_scenario(no_uncertainty(), 1.0, vec![window], settings)).unwrap()
}

/// (t, x, r) for the samples inside the window.
fn inside(result: &SimulationResult) -> Vec<(f64, f64, f64)> {
    result
        .trajectory
        .rows()
        .filter(|r| r[0] >= START && r[0] < START + DURATION - 1e-9)
        .map(|r| (r[0], r[1], r[2]))
        .collect()
}

fn x_at_start() -> f64 {
    (-START).exp()
}

#[test]
fn hold_freezes_the_last_value_before_the_window() {
    let result = run_kind(Arc::new(Hold));
    let rows = inside(&result);
    assert!(rows.len() > 90);
    for (t, x, r) in rows {
        assert!((r - x_at_start()).abs() < 1e-12, "r({t}) = {r}");
        // x' = −x(t_h) on the window: a straight line.
        assert!((x - x_at_start() * (1.0 - (t - START))).abs() < 1e-9, "x({t}) = {x}");
    }
}

#[test]
fn bias_adds_a_constant_offset() {
    let b = 0.3;
    let result = run_kind(Arc::new(Bias { offsets: ComponentValues(vec![b]) }));
    for (t, x, r) in inside(&result) {
        assert!((r - (x + b)).abs() < 1e-12);
        let exact = (x_at_start() + b) * (-(t - START)).exp() - b;
        assert!((x - exact).abs() < 1e-9, "x({t}) = {x} vs {exact}");
    }
}

#[test]
fn ramp_adds_an_offset_growing_from_the_window_start() {
    let rate = 0.8;
    let result = run_kind(Arc::new(Ramp { rates: ComponentValues(vec![rate]) }));
    for (t, x, r) in inside(&result) {
        let s = t - START;
        assert!((r - (x + rate * s)).abs() < 1e-12);
        let exact = (x_at_start() - rate) * (-s).exp() - rate * s + rate;
        assert!((x - exact).abs() < 1e-9, "x({t}) = {x} vs {exact}");
    }
}

#[test]
fn scale_multiplies_the_delivered_value() {
    let gain = 2.5;
    let result = run_kind(Arc::new(Scale { gains: ComponentValues(vec![gain]) }));
    for (t, x, r) in inside(&result) {
        assert!((r - gain * x).abs() < 1e-12);
        let exact = x_at_start() * (-gain * (t - START)).exp();
        assert!((x - exact).abs() < 1e-9, "x({t}) = {x} vs {exact}");
    }
}

#[test]
fn noise_adds_seeded_piecewise_constant_gaussian_draws() {
    let noise = Noise { deviations: ComponentValues(vec![0.2]), period: 0.05, seed: 11 };
    let result = run_kind(Arc::new(noise.clone()));
    let again = run_kind(Arc::new(noise.clone()));
    assert_eq!(result.trajectory, again.trajectory, "same seed, same run");
    let other = run_kind(Arc::new(Noise { seed: 12, ..noise.clone() }));
    assert_ne!(result.trajectory, other.trajectory);
    for (t, x, r) in inside(&result) {
        let packet = ((t - START) / 0.05 + 1e-9).floor() as u64;
        let expected = 0.2 * noise.draw(0, 0, 0, packet);
        assert!((r - x - expected).abs() < 1e-12, "noise at {t}: {} vs {expected}", r - x);
    }
}

#[test]
fn packet_drop_holds_the_last_delivered_sample() {
    let kind = PacketDrop { probability: 0.5, period: 0.05, seed: 3 };
    let result = run_kind(Arc::new(kind));
    let again = run_kind(Arc::new(kind));
    assert_eq!(result.trajectory, again.trajectory);
    let x_of = |t: f64| -> f64 {
        let row = result.trajectory.rows().find(|r| (r[0] - t).abs() < 1e-9).unwrap();
        row[1]
    };
    let mut losses = 0;
    for (t, _, r) in inside(&result) {
        let current = ((t - START) / 0.05 + 1e-9).floor() as u64;
        // The last delivered packet at or before t (packet 0, the window start, always samples).
        let last = (1..=current)
            .rev()
            .find(|&k| {
                kind.delivers(&DeliveryContext {
                    time: START + k as f64 * 0.05,
                    window_start: START,
                    window: 0,
                    channel: 0,
                })
            })
            .unwrap_or(0);
        if last < current {
            losses += 1;
        }
        let expected = x_of(START + last as f64 * 0.05);
        assert!((r - expected).abs() < 1e-12, "r({t}) = {r}, last delivered packet {last} held {expected}");
    }
    assert!(losses > 10, "with p = 0.5 some samples must be lost ({losses})");
}

/// A schedule mixing kinds on several channels validates when no channel has overlapping windows, runs, and is
/// refused when two windows overlap on one channel.
#[test]
fn a_mixed_schedule_validates_and_runs() {
    let mut builder = NetworkBuilder::new();
    for name in ["a", "b", "c"] {
        let dynamics = ClosureSubsystem {
            order: 2,
            nominal: Box::new(|x: &[f64]| -x[0].sin()),
            uncertainty: no_uncertainty(),
            coupling: Box::new(|nb: &resilient_model::NeighbourStates<'_>| {
                (0..nb.len()).map(|k| 0.2 * nb.state(k)[0]).sum()
            }),
        };
        builder.add_subsystem(name, Arc::new(dynamics), vec![]);
    }
    let network = builder.build().unwrap();
    let system =
        ClosedLoopSystem::new(network, vec![plain_controller(2.0); 3], vec![1.0, 0.0, -0.5, 0.2, 0.3, 0.1]).unwrap();
    let windows = vec![
        AnomalyWindow::replay(0.5, 1.0, 0.1, vec![0, 1]),
        AnomalyWindow {
            start: 0.8,
            duration: 1.0,
            channels: vec![2],
            kind: Arc::new(Bias { offsets: ComponentValues(vec![0.1, -0.1]) }),
        },
        AnomalyWindow { start: 2.0, duration: 0.5, channels: vec![0], kind: Arc::new(Hold) },
        AnomalyWindow {
            start: 2.2,
            duration: 0.5,
            channels: vec![1, 2],
            kind: Arc::new(Noise { deviations: ComponentValues(vec![0.05]), period: 0.02, seed: 1 }),
        },
    ];
    let schedule = AnomalySchedule::new(windows.clone(), ReplayMode::Measurements, 3).unwrap();
    assert!(!schedule.is_replay_only());
    let settings = SimulationSettings { horizon: 4.0, ..Default::default() };
    let scenario = ScenarioParameters { name: "mixed".into(), description: String::new(), system, schedule, settings }
        .check()
        .expect("a valid scenario");
    let result = simulate(&scenario).unwrap();
    assert!(result.metrics.divergence.is_none());
    assert!(result.trajectory.rows().all(|r| r.iter().all(|v| v.is_finite())));
    let mut overlapping = windows;
    overlapping.push(AnomalyWindow { start: 1.2, duration: 0.2, channels: vec![1], kind: Arc::new(Hold) });
    let error = AnomalySchedule::new(overlapping, ReplayMode::Measurements, 3).unwrap_err().to_string();
    assert!(error.contains("overlap on channel 2"), "{error}");
    // A bias with three offsets on a two-state channel is refused before the run.
    let schedule = AnomalySchedule::new(
        vec![AnomalyWindow {
            start: 1.0,
            duration: 1.0,
            channels: vec![0],
            kind: Arc::new(Bias { offsets: ComponentValues(vec![0.1, 0.2, 0.3]) }),
        }],
        ReplayMode::Measurements,
        3,
    )
    .unwrap();
    let error = scenario.with_schedule(schedule).unwrap_err().to_string();
    assert!(error.contains("3 values") && error.contains("2 states"), "{error}");
}
