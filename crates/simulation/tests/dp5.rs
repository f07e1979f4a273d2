//! The adaptive Dormand–Prince integrator against closed-form delay solutions.

use resilient_anomaly::AnomalyWindow;
use resilient_simulation::{IntegratorChoice, SimulationSettings, simulate};
use resilient_test_support::closures::*;
use resilient_test_support::delay::delay_solution_from_constant;

fn dp5(rtol: f64, atol: f64, horizon: f64) -> SimulationSettings {
    SimulationSettings {
        integrator: IntegratorChoice::Dp5 { rtol, atol },
        horizon,
        sample_interval: 0.05,
        ..Default::default()
    }
}

/// x' = −x(t − 1) for t ∈ [0, 6) (a replay window from 0 with τ = 1 and the plain controller of gain 1), then
/// x' = −x: at tight tolerance DP5 follows the closed form to 1e-10 along the whole run.
#[test]
fn dp5_matches_the_closed_form_delay_solution_at_tight_tolerance() {
    let (tau, duration, horizon) = (1.0, 6.0, 8.0);
    let scenario = scalar_scenario(
        no_uncertainty(),
        1.0,
        vec![AnomalyWindow::replay(0.0, duration, tau, vec![0])],
        dp5(1e-12, 1e-14, horizon),
    );
    let result = simulate(&scenario).unwrap();
    let mut worst: f64 = 0.0;
    for row in result.trajectory.rows() {
        let t = row[0];
        let exact = if t <= duration {
            delay_solution_from_constant(1.0, tau, t)
        } else {
            delay_solution_from_constant(1.0, tau, duration) * (-(t - duration)).exp()
        };
        worst = worst.max((row[1] - exact).abs());
        if t > 0.0 && t < duration {
            // The received value is the state one delay earlier.
            let past = delay_solution_from_constant(1.0, tau, t - tau);
            assert!((row[2] - past).abs() < 1e-10, "received at {t}: {} vs {past}", row[2]);
        }
    }
    assert!(worst < 1e-10, "largest error {worst:e}");
    // The breakpoints k·τ are stepped onto: at least one segment per delay inside the window.
    assert!(result.segments >= 7, "{}", result.segments);
}

/// Error falls with the tolerance, roughly in proportion.
#[test]
fn dp5_error_falls_with_the_tolerance() {
    let (tau, duration, horizon) = (1.0, 4.5, 6.0);
    let exact = delay_solution_from_constant(1.0, tau, duration) * (-(horizon - duration)).exp();
    let mut errors = Vec::new();
    for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let scenario = scalar_scenario(
            no_uncertainty(),
            1.0,
            vec![AnomalyWindow::replay(0.0, duration, tau, vec![0])],
            dp5(rtol, rtol * 1e-3, horizon),
        );
        let result = simulate(&scenario).unwrap();
        let last = result.trajectory.row(result.trajectory.len() - 1);
        assert_eq!(last[0], horizon);
        errors.push((last[1] - exact).abs());
        assert!(errors.last().unwrap() <= &(50.0 * rtol), "rtol {rtol}: error {:e}", errors.last().unwrap());
    }
    for pair in errors.windows(2) {
        assert!(pair[1] < pair[0] / 10.0, "errors must fall with rtol: {errors:?}");
    }
}

/// Windows that start while the solution moves: every edge and every propagated kink is a breakpoint, so the
/// controller does not reject a storm of steps at the edges.
#[test]
fn dp5_rejects_few_steps_at_window_edges() {
    let windows: Vec<AnomalyWindow> =
        (0..6).map(|h| AnomalyWindow::replay(0.5 + 1.5 * h as f64, 0.7, 0.2, vec![0])).collect();
    let scenario = scalar_scenario(Box::new(|x: &[f64], _t| 0.3 * x[0].sin()), 2.0, windows, dp5(1e-8, 1e-11, 10.0));
    let result = simulate(&scenario).unwrap();
    let statistics = result.statistics;
    // 12 window edges and their propagated kinks: at most one rejection per segment on average.
    assert!(
        statistics.rejected_steps <= result.segments as u64,
        "{} rejected steps for {} segments ({} accepted)",
        statistics.rejected_steps,
        result.segments,
        statistics.steps
    );
}
