//! The received-value layer on the paper's system, read off the trajectory.

use resilient_anomaly::ReplayMode;
use resilient_cases::PaperScenario;
use resilient_simulation::{SimulationResult, Trajectory, simulate};

fn run(mode: ReplayMode) -> (resilient_simulation::Scenario, SimulationResult) {
    let scenario = PaperScenario::BoundedDuration
        .scenario()
        .modified(|p| {
            p.settings.horizon = 2.0;
            p.settings.record_weights = true;
            p.schedule.set_replay_mode(mode);
        })
        .expect("valid settings");
    let result = simulate(&scenario).unwrap();
    assert!(result.metrics.divergence.is_none());
    (scenario, result)
}

fn value(trajectory: &Trajectory, row: usize, name: &str) -> f64 {
    trajectory.row(row)[trajectory.column_index(name).unwrap()]
}

/// Samples are every 0.01 s and τ = 0.18 s: the value received at sample k during a window is the true state at
/// sample k − 18, on channels 1–3; channel 4 is never attacked. Outside windows received = true.
#[test]
fn received_values_are_the_true_states_tau_earlier() {
    let (_, result) = run(ReplayMode::Measurements);
    let t = &result.trajectory;
    let mut inside = 0;
    for k in 0..t.len() {
        let time = t.row(k)[0];
        let active = (0.72..0.72 + 0.63).contains(&time);
        assert_eq!(value(t, k, "J"), if active { 1.0 } else { 0.0 }, "J at {time}");
        for i in 1..=4 {
            for c in 1..=2 {
                let received = value(t, k, &format!("r{i}_{c}"));
                let truth = value(t, k, &format!("x{i}_{c}"));
                if active && i <= 3 {
                    let past = value(t, k - 18, &format!("x{i}_{c}"));
                    assert!((received - past).abs() < 1e-12, "r{i}_{c}({time}) = {received}, x(t − τ) = {past}");
                    assert!((received - truth).abs() > 1e-6, "the replay must differ from the truth at {time}");
                    inside += 1;
                } else {
                    assert_eq!(received, truth, "r{i}_{c} at {time}");
                }
            }
        }
    }
    assert!(inside > 300);
}

/// Recomputes u_i from the trajectory's received values and estimates through the controller's own law, and
/// checks that the neighbours' interconnection terms used the replayed channel: subsystem 2 reads channels 1 and
/// 3 (both replayed), subsystem 4 reads channel 3 (replayed) although its own channel is not attacked.
#[test]
fn neighbours_controllers_read_the_replayed_channel() {
    let (scenario, result) = run(ReplayMode::Measurements);
    let t = &result.trajectory;
    let network = scenario.system().network();
    let k = t.rows().position(|r| (r[0] - 1.0).abs() < 1e-9).unwrap();
    let row = |prefix: &str| -> Vec<f64> {
        (1..=4)
            .flat_map(|i| (1..=2).map(move |c| (i, c)))
            .map(|(i, c)| value(t, k, &format!("{prefix}{i}_{c}")))
            .collect()
    };
    let received = row("r");
    let truth = row("x");
    for i in [1usize, 3] {
        let controller = &scenario.system().controllers()[i];
        let dynamics = network.subsystem(i);
        let weights: Vec<f64> = (1..=10).map(|w| value(t, k, &format!("theta{}_{w}", i + 1))).collect();
        let lambda = value(t, k, &format!("lambda{}", i + 1));
        let own = &received[2 * i..2 * i + 2];
        let mut pi = [0.0; 10];
        let control_with = |neighbour_states: &[f64], pi: &mut [f64]| {
            let beta = dynamics.interconnection(&network.neighbour_states(neighbour_states, i));
            controller.control(own, dynamics.nominal_dynamics(own), beta, &weights, lambda, pi).control
        };
        let expected = control_with(&received, &mut pi);
        let with_truth = control_with(&truth, &mut pi);
        let u = value(t, k, &format!("u{}", i + 1));
        assert!((u - expected).abs() < 1e-10, "u{} = {u}, recomputed {expected}", i + 1);
        assert!((u - with_truth).abs() > 1e-4, "u{} must differ from a control with true neighbour states", i + 1);
    }
}

/// In `controller` mode (eq. 25 literally) an attacked subsystem's control uses its estimates τ earlier.
#[test]
fn controller_mode_replays_the_estimates_too() {
    let (scenario, result) = run(ReplayMode::Controller);
    let t = &result.trajectory;
    let network = scenario.system().network();
    let k = t.rows().position(|r| (r[0] - 1.2).abs() < 1e-9).unwrap();
    let i = 0;
    let controller = &scenario.system().controllers()[i];
    let dynamics = network.subsystem(i);
    let received: Vec<f64> =
        (1..=4).flat_map(|s| (1..=2).map(move |c| (s, c))).map(|(s, c)| value(t, k, &format!("r{s}_{c}"))).collect();
    let own = &received[0..2];
    let beta = dynamics.interconnection(&network.neighbour_states(&received, i));
    let estimates_at = |row: usize| -> (Vec<f64>, f64) {
        ((1..=10).map(|w| value(t, row, &format!("theta1_{w}"))).collect(), value(t, row, "lambda1"))
    };
    let mut pi = [0.0; 10];
    let (delayed_weights, delayed_lambda) = estimates_at(k - 18);
    let expected =
        controller.control(own, dynamics.nominal_dynamics(own), beta, &delayed_weights, delayed_lambda, &mut pi);
    let (current_weights, current_lambda) = estimates_at(k);
    let current =
        controller.control(own, dynamics.nominal_dynamics(own), beta, &current_weights, current_lambda, &mut pi);
    let u = value(t, k, "u1");
    assert!((u - expected.control).abs() < 1e-10, "u1 = {u}, with delayed estimates {}", expected.control);
    assert!((u - current.control).abs() > 1e-6, "u1 must differ from the control with current estimates");
}
