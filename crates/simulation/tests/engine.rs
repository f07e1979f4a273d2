//! The engine against independent truth: Lyapunov decrease, closed-form delay solutions, analytic blow-up.

use std::sync::Arc;

use resilient_anomaly::{AnomalySchedule, AnomalyWindow};
use resilient_controller::{Basis, ControllerSettings, GaussianRbf};
use resilient_model::NetworkBuilder;
use resilient_simulation::{ClosedLoopSystem, IntegratorChoice, ScenarioParameters, SimulationSettings, simulate};
use resilient_test_support::closures::*;
use resilient_test_support::delay::delay_solution_from_constant;

fn rk4(dt: f64, horizon: f64) -> SimulationSettings {
    SimulationSettings { integrator: IntegratorChoice::Rk4 { dt }, horizon, ..Default::default() }
}

/// Without anomaly and with an uncertainty the approximator represents exactly (η_i = θ*ᵀπ_i, so λ* = 0), the
/// Lyapunov function V_M of eq. 62 has V̇_M = −Σ γ_i Σ_k z_ik² ≤ 0 (eq. 16–17): check the decrease sample by sample
/// and the integral identity V(T) − V(0) = −∫ Σ γ_i z_i² dt, on a network of orders 1, 2 and 3.
#[test]
fn lyapunov_function_decreases_without_anomaly() {
    let orders = [2usize, 1, 3];
    let gains = [1.5, 2.0, 1.2];
    let theta_star: Vec<Vec<f64>> =
        (0..3).map(|i| (0..10).map(|k| 0.8 * ((k + 3 * i) as f64 * 0.7).sin()).collect()).collect();
    let mut builder = NetworkBuilder::new();
    for i in 0..3 {
        let n = orders[i];
        let basis = GaussianRbf::diagonal(n, 10, -1.0, 1.0, 0.5);
        let weights = theta_star[i].clone();
        let uncertainty = Box::new(move |x: &[f64], _t: f64| {
            let mut pi = [0.0; 10];
            basis.evaluate(x, &mut pi);
            weights.iter().zip(pi).map(|(w, p)| w * p).sum::<f64>()
        });
        let coupling: Coupling = Box::new(|nb| {
            (0..nb.len()).map(|k| 0.3 * nb.state(k)[0].sin() + 0.1 * nb.state(k)[0] * nb.state(k)[0]).sum()
        });
        let nominal: Function = Box::new(move |x| -2.0 * x[0].sin() + 0.5 * x[n - 1]);
        let dynamics = ClosureSubsystem { order: n, nominal, uncertainty, coupling };
        let neighbours = match i {
            0 => vec![1],
            1 => vec![0, 2],
            _ => vec![1],
        };
        builder.add_subsystem(format!("s{i}"), Arc::new(dynamics), neighbours);
    }
    let network = builder.build().unwrap();
    let controllers: Vec<ControllerSettings> = gains.iter().map(|&g| ControllerSettings::paper(g)).collect();
    let initial = vec![0.8, -0.5, 1.2, 0.3, 0.2, -0.4];
    let system = ClosedLoopSystem::new(network, controllers, initial).unwrap();
    let settings = SimulationSettings { record_weights: true, sample_interval: 0.005, ..rk4(1e-3, 10.0) };
    let scenario = ScenarioParameters {
        name: "lyapunov".into(),
        description: String::new(),
        system,
        schedule: AnomalySchedule::none(),
        settings,
    }
    .check()
    .expect("a valid scenario");
    let result = simulate(&scenario).unwrap();
    assert!(result.metrics.divergence.is_none());
    let trajectory = &result.trajectory;
    let designs: Vec<_> = scenario.system().controllers().iter().map(|c| c.design().clone()).collect();
    let offsets = [0usize, 2, 3, 6];
    let lyapunov = |row: &[f64]| -> (f64, f64) {
        let (mut v, mut dissipation) = (0.0, 0.0);
        for i in 0..3 {
            let x = &row[1 + offsets[i]..1 + offsets[i + 1]];
            let mut z = vec![0.0; orders[i]];
            designs[i].error_coordinates(x, &mut z);
            let squares: f64 = z.iter().map(|z| z * z).sum();
            v += 0.5 * squares;
            dissipation += gains[i] * squares;
            let first_weight = trajectory.column_index(&format!("theta{}_1", i + 1)).unwrap();
            for k in 0..10 {
                let error = theta_star[i][k] - row[first_weight + k];
                v += 0.5 * error * error; // Γ = I
            }
            let lambda = row[trajectory.column_index(&format!("lambda{}", i + 1)).unwrap()];
            v += 0.5 * lambda * lambda; // λ* = 0, ζ = 1
        }
        (v, dissipation)
    };
    let rows: Vec<(f64, f64, f64)> = trajectory.rows().map(|row| (row[0], lyapunov(row).0, lyapunov(row).1)).collect();
    let mut integral = 0.0;
    for pair in rows.windows(2) {
        let (t0, v0, d0) = pair[0];
        let (t1, v1, d1) = pair[1];
        assert!(v1 <= v0 + 1e-10, "V_M increased from {v0} to {v1} at t = {t1}");
        integral += 0.5 * (t1 - t0) * (d0 + d1);
    }
    let (v_start, v_end) = (rows[0].1, rows.last().unwrap().1);
    assert!(v_start - v_end > 0.1, "V_M should fall noticeably: {v_start} → {v_end}");
    // Trapezoid on a 5 ms grid: relative error ~1e-5 of the integral.
    assert!(((v_start - v_end) - integral).abs() < 1e-4 * integral, "ΔV = {} vs ∫ = {integral}", v_start - v_end);
    // z → 0.
    assert!(result.metrics.final_error.iter().all(|e| *e < 1e-2), "{:?}", result.metrics.final_error);
    assert!(result.metrics.converged);
}

/// With the plain controller of gain 1 and no plant terms, x' = −r: during a replay window x' = −x(t − τ).
/// A window starting at 0 gives the classic method-of-steps problem with a constant initial past.
#[test]
fn rk4_matches_the_closed_form_delay_solution_to_fourth_order() {
    let (tau, duration, horizon) = (1.0, 3.5, 5.0);
    let exact_end = delay_solution_from_constant(1.0, tau, duration) * (-(horizon - duration)).exp();
    let mut errors = Vec::new();
    for dt in [0.1, 0.05, 0.025, 0.0125] {
        let scenario = scalar_scenario(
            no_uncertainty(),
            1.0,
            vec![AnomalyWindow::replay(0.0, duration, tau, vec![0])],
            SimulationSettings { sample_interval: 0.05, ..rk4(dt, horizon) },
        );
        let result = simulate(&scenario).unwrap();
        // Along the window the samples follow the closed form.
        for row in result.trajectory.rows() {
            if row[0] < duration {
                let exact = delay_solution_from_constant(1.0, tau, row[0]);
                assert!((row[1] - exact).abs() < 2e-4, "t = {}: {} vs {exact}", row[0], row[1]);
            }
        }
        let last = result.trajectory.row(result.trajectory.len() - 1);
        assert_eq!(last[0], horizon);
        errors.push((last[1] - exact_end).abs());
    }
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(order > 3.8 && order < 4.3, "observed order {order:.3} from errors {errors:?}");
    }
    assert!(errors[3] < 1e-8, "{errors:?}");
}

/// Polynomials in u with exponential factor: p(u) + q(u) e^{−u}, coefficients lowest degree first.
#[derive(Clone, Debug)]
struct ExpPoly {
    p: Vec<f64>,
    q: Vec<f64>,
}

fn eval(c: &[f64], u: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, c| acc * u + c)
}

fn shift(c: &[f64], tau: f64) -> Vec<f64> {
    // c(u − τ) via binomial expansion.
    let mut out = vec![0.0; c.len()];
    for (k, &ck) in c.iter().enumerate() {
        let mut binomial = 1.0;
        for j in 0..=k {
            out[j] += ck * binomial * (-tau).powi((k - j) as i32);
            binomial = binomial * (k - j) as f64 / (j + 1) as f64;
        }
    }
    out
}

fn integrate_poly(c: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0];
    out.extend(c.iter().enumerate().map(|(k, ck)| ck / (k + 1) as f64));
    out
}

/// An antiderivative of q(u) e^{−u}: −e^{−u} Σ_k q^{(k)}(u), returned as the polynomial factor of e^{−u}.
fn integrate_exp(q: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; q.len()];
    let mut derivative = q.to_vec();
    while !derivative.is_empty() {
        for (k, d) in derivative.iter().enumerate() {
            out[k] -= d;
        }
        derivative = derivative.iter().enumerate().skip(1).map(|(k, d)| k as f64 * d).collect();
    }
    out
}

/// Method of steps for x'(u) = −x(u − τ) on pieces [mτ, (m+1)τ] after a history x(u) = a e^{−u} on u ≤ 0: each piece
/// is p(u) + q(u) e^{−u}, found exactly by polynomial algebra.
fn method_of_steps(a: f64, tau: f64, pieces: usize) -> Vec<ExpPoly> {
    let mut out: Vec<ExpPoly> = Vec::new();
    let mut start_value = a;
    for m in 0..pieces {
        let previous = if m == 0 { ExpPoly { p: vec![0.0], q: vec![a] } } else { out[m - 1].clone() };
        // rhs(u) = −previous(u − τ) = −p(u − τ) − e^{τ} q(u − τ) e^{−u}
        let rhs_p: Vec<f64> = shift(&previous.p, tau).iter().map(|c| -c).collect();
        let rhs_q: Vec<f64> = shift(&previous.q, tau).iter().map(|c| -c * tau.exp()).collect();
        let mut p = integrate_poly(&rhs_p);
        let q = integrate_exp(&rhs_q);
        let u0 = m as f64 * tau;
        let value_at_start = eval(&p, u0) + eval(&q, u0) * (-u0).exp();
        p[0] += start_value - value_at_start;
        let piece = ExpPoly { p, q };
        let u1 = (m + 1) as f64 * tau;
        start_value = eval(&piece.p, u1) + eval(&piece.q, u1) * (-u1).exp();
        out.push(piece);
    }
    out
}

/// A replay window that starts after the solution has decayed (x = e^{−t} before it): the kinks at the window
/// start propagate to start + kτ, which the integrator must step onto. Compared with the exact method-of-steps
/// solution, RK4 keeps 4th order.
#[test]
fn rk4_keeps_fourth_order_across_propagated_kinks() {
    let (start, tau, duration, horizon): (f64, f64, f64, f64) = (0.5, 0.3, 1.0, 2.0);
    let pieces = method_of_steps((-start).exp(), tau, 4);
    let exact = |t: f64| -> f64 {
        let u = t - start;
        if u <= 0.0 {
            return (-t).exp();
        }
        let m = ((u / tau).floor() as usize).min(pieces.len() - 1);
        eval(&pieces[m].p, u) + eval(&pieces[m].q, u) * (-u).exp()
    };
    let end = exact(start + duration) * (-(horizon - start - duration)).exp();
    let mut errors = Vec::new();
    for dt in [0.02, 0.01, 0.005] {
        let scenario = scalar_scenario(
            no_uncertainty(),
            1.0,
            vec![AnomalyWindow::replay(start, duration, tau, vec![0])],
            SimulationSettings { sample_interval: 0.01, ..rk4(dt, horizon) },
        );
        let result = simulate(&scenario).unwrap();
        for row in result.trajectory.rows().filter(|r| r[0] < start + duration) {
            assert!((row[1] - exact(row[0])).abs() < 1e-5, "t = {}: {} vs {}", row[0], row[1], exact(row[0]));
            // The controller received x(t − τ) inside the window.
            if row[0] > start + 1e-9 {
                assert!((row[2] - exact(row[0] - tau)).abs() < 1e-5, "received at t = {}", row[0]);
            }
        }
        let last = result.trajectory.row(result.trajectory.len() - 1);
        errors.push((last[1] - end).abs());
        // The breakpoints 0.5, 0.8, 1.1, 1.4, 1.5 are all segment boundaries.
        assert!(result.segments >= 6, "{}", result.segments);
    }
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(order > 3.7 && order < 4.4, "observed order {order:.3} from errors {errors:?}");
    }
}

/// x' = −x + x² (γ = 1, η = x²) from x(0) = 2 blows up at t* = ln 2; it crosses |x| = 1e6 at
/// ln(2(1 − 1e-6)/(1 − 2e-6))… solve 1/(1 − e^t/2) = 1e6: e^t = 2(1 − 1e-6).
#[test]
fn a_blow_up_is_reported_as_divergence_with_finite_outputs() {
    let scenario = scalar_scenario(
        Box::new(|x: &[f64], _t| x[0] * x[0]),
        2.0,
        vec![],
        SimulationSettings { sample_interval: 1e-3, ..rk4(1e-5, 2.0) },
    );
    let result = simulate(&scenario).unwrap();
    let divergence = result.metrics.divergence.clone().expect("must diverge");
    let crossing = (2.0f64 * (1.0 - 1e-6)).ln();
    assert_eq!(divergence.state, "x1_1");
    assert!((divergence.time - crossing).abs() < 1e-4, "{} vs {crossing}", divergence.time);
    assert!(divergence.value.unwrap().abs() >= 1e6, "{divergence}");
    assert!(!result.metrics.converged);
    assert_eq!(result.end_time, divergence.time);
    for row in result.trajectory.rows() {
        assert!(row.iter().all(|v| v.is_finite()));
        assert!(row[0] < divergence.time);
    }
    assert!(result.metrics.mse.iter().all(|v| v.is_finite()));
    assert!(result.metrics.final_error.iter().all(|v| v.is_finite()));
}

/// A value that becomes non-finite (exp overflow in the dynamics) is a divergence too, and nothing non-finite
/// reaches the outputs.
#[test]
fn a_non_finite_value_is_reported_as_divergence() {
    let scenario = scalar_scenario(
        Box::new(|x: &[f64], _t| (50.0 * x[0]).exp() - x[0].exp().exp()),
        3.0,
        vec![],
        SimulationSettings { sample_interval: 1e-3, ..rk4(1e-3, 1.0) },
    );
    let result = simulate(&scenario).unwrap();
    let divergence = result.metrics.divergence.clone().expect("must diverge");
    // By hand: f(3) = e^150 − e^(e^3) is finite, but the k2 stage sits at x ≈ 3 + 5e-4·e^150 ≈ 7e61, where
    // e^(50x) and e^(e^x) are both infinite (inf − inf = NaN): the first step ends non-finite, from x(0) = 3.
    assert_eq!(divergence.time, 1e-3, "{divergence}");
    assert_eq!(divergence.value, None, "non-finite, not a threshold crossing: {divergence}");
    assert_eq!(divergence.largest, Some(("x1_1".to_string(), 3.0)), "{divergence}");
    for row in result.trajectory.rows() {
        assert!(row.iter().all(|v| v.is_finite()));
    }
    assert!(result.metrics.mse.iter().all(|v| v.is_finite()));
    assert!(result.metrics.final_error.iter().all(|v| v.is_finite()));
}

/// τ smaller than the RK4 step is refused with a message that says why and what to do.
#[test]
fn a_delay_shorter_than_the_step_is_refused() {
    let parameters =
        scalar_parameters(no_uncertainty(), 1.0, vec![AnomalyWindow::replay(0.5, 1.0, 0.005, vec![0])], rk4(0.01, 2.0));
    let error = parameters.check().unwrap_err().to_string();
    assert!(error.contains("dt") && error.contains("τ"), "{error}");
}

/// The recorded subsystems must exist, each listed once (the trajectory's columns are named by subsystem).
#[test]
fn recorded_subsystems_are_checked() {
    for (recorded, message) in
        [(vec![0, 0], "subsystem 1 is listed twice"), (vec![1], "subsystem 2 does not exist (the network has 1)")]
    {
        let mut parameters = scalar_parameters(no_uncertainty(), 1.0, vec![], rk4(0.01, 2.0));
        parameters.settings.recorded_subsystems = Some(recorded);
        let error = parameters.check().unwrap_err().to_string();
        assert_eq!(error, format!("simulation setting `record` {message}"));
    }
}

/// The uniform sample grid does not depend on the step.
#[test]
fn samples_are_on_the_requested_grid_whatever_the_step() {
    for dt in [1e-3, 7e-4, 3e-3] {
        let scenario = scalar_scenario(
            no_uncertainty(),
            1.0,
            vec![AnomalyWindow::replay(0.3, 0.4, 0.1, vec![0])],
            SimulationSettings { sample_interval: 0.02, ..rk4(dt, 1.0) },
        );
        let result = simulate(&scenario).unwrap();
        assert_eq!(result.trajectory.len(), 51);
        for (k, row) in result.trajectory.rows().enumerate() {
            assert_eq!(row[0], k as f64 * 0.02);
        }
        let flags = result.trajectory.column("J").unwrap();
        assert_eq!(flags[15], 1.0); // t = 0.30
        assert_eq!(flags[34], 1.0); // t = 0.68
        assert_eq!(flags[35], 0.0); // t = 0.70: windows are half-open
        assert_eq!(flags[14], 0.0);
    }
}

/// An observer that says stop ends the run at that sample, as a cancellation (not a result).
#[test]
fn an_observer_can_cancel_a_run_at_a_sample() {
    struct StopAt(f64, usize);
    impl resilient_simulation::SampleObserver for StopAt {
        fn observe(&mut self, sample: &resilient_simulation::Sample<'_>) -> std::ops::ControlFlow<()> {
            self.1 += 1;
            if sample.time() >= self.0 { std::ops::ControlFlow::Break(()) } else { std::ops::ControlFlow::Continue(()) }
        }
    }
    let scenario = scalar_scenario(no_uncertainty(), 1.0, vec![], rk4(1e-3, 2.0));
    let mut stop = StopAt(0.5, 0);
    let error = resilient_simulation::simulate_observed(&scenario, &mut stop).unwrap_err();
    assert_eq!(error, resilient_simulation::SimulationError::Cancelled { time: 0.5 });
    assert_eq!(stop.1, 51, "samples every 0.01 s from 0 to 0.5");
}

/// A run under an evaluation limit stops at the first step end past it (RK4: one evaluation at the start, 4 a step),
/// and a limit it stays within changes nothing.
#[test]
fn an_evaluation_limit_stops_a_run_at_the_first_step_past_it() {
    use resilient_simulation::{EvaluationLimit, SimulationError, simulate, simulate_within};
    let scenario = scalar_scenario(no_uncertainty(), 1.0, vec![], rk4(1e-3, 2.0));
    let free = simulate(&scenario).unwrap();
    assert_eq!(free.statistics.rhs_evaluations, 8001);
    // 400 + 1000·t evaluations allowed: 4k + 1 > 400 + k first after k = 134 steps (t = 0.134 s, 537 > 534).
    let limit = EvaluationLimit { at_start: 400.0, per_second: 1000.0 };
    let Err(SimulationError::EvaluationsExhausted { time, evaluations }) = simulate_within(&scenario, limit) else {
        panic!("the run went past its limit")
    };
    assert_eq!(evaluations, 537);
    assert!((time - 0.134).abs() < 1e-12, "{time}");
    let roomy = EvaluationLimit { at_start: 8001.0, per_second: 0.0 };
    let within = simulate_within(&scenario, roomy).unwrap();
    assert_eq!(within.metrics, free.metrics);
    assert_eq!(within.trajectory.columns(), free.trajectory.columns());
    assert!(within.trajectory.column("x1_1").unwrap() == free.trajectory.column("x1_1").unwrap());
    let none = simulate_within(&scenario, EvaluationLimit::NONE).unwrap();
    assert_eq!(none.metrics, free.metrics);
}

/// The largest |x| of a run counts x(0): the made-up system without anomaly decays as x0 e^{−γt}, so its largest
/// state is x0 itself, with either integrator (and at a scale of 100, 100 x0); a growing run's is a later one.
#[test]
fn the_largest_state_of_a_decaying_run_is_its_initial_one() {
    use resilient_test_support::made_up;
    for integrator in [IntegratorChoice::Rk4 { dt: 1e-3 }, IntegratorChoice::dp5()] {
        for scale in [1.0, 100.0] {
            let scenario = made_up::scaled_scenario(scale, &[], 1.0, 4.0)
                .modified(|p| p.settings.integrator = integrator)
                .unwrap();
            let result = simulate(&scenario).unwrap();
            assert_eq!(result.metrics.max_abs_state, scale * made_up::INITIAL, "{integrator:?}");
        }
        // With a replay window of 1 s from t = 0.5 s the state climbs towards x* = 3 x0 before it decays again.
        let climbing = made_up::scenario(&[(0.5, 1.0)], 4.0, 8.0).modified(|p| p.settings.integrator = integrator);
        let result = simulate(&climbing.unwrap()).unwrap();
        assert!(result.metrics.max_abs_state > made_up::INITIAL, "{integrator:?}: {}", result.metrics.max_abs_state);
    }
}
