//! `analyse` on the paper's case and on small made-up networks: every constant against its derivation.

use std::sync::Arc;

use resilient_anomaly::{AnomalySchedule, AnomalyWindow, ReplayMode};
use resilient_bounds::{
    AnalysisOptions, Bound, BoxChoice, BoxSource, CheckStatus, LipschitzMethod, LipschitzOverrides, ParameterBounds,
    StateBox, analyse,
};
use resilient_cases::PaperScenario;
use resilient_controller::{ControllerSettings, Projection};
use resilient_model::{NeighbourStates, NetworkBuilder, SubsystemDynamics};
use resilient_simulation::{ClosedLoopSystem, Scenario, ScenarioParameters, SimulationSettings};

use resilient_test_support::suprema::sup_u_abs_sin_u;

/// sup |cos x| over [low, high].
fn sup_abs_cos(low: f64, high: f64) -> f64 {
    let pi = std::f64::consts::PI;
    if (low / pi).floor() != (high / pi).floor() || low.rem_euclid(pi) == 0.0 {
        1.0
    } else {
        low.cos().abs().max(high.cos().abs())
    }
}

fn max_abs(b: &StateBox, k: usize) -> f64 {
    b.lower()[k].abs().max(b.upper()[k].abs())
}

fn close(estimate: f64, truth: f64, what: &str) {
    assert!((estimate - truth).abs() <= 1e-6 * truth, "{what}: estimate {estimate}, true {truth}");
    assert!(estimate <= truth * (1.0 + 4.0 * f64::EPSILON), "{what}: estimate {estimate} above {truth}");
}

/// Every `; `-separated part of every check's detail has balanced parentheses and brackets.
fn assert_parts_balanced(report: &resilient_bounds::BoundsReport) {
    for check in &report.checks {
        for part in check.explanation().split("; ") {
            for (open, close) in [('(', ')'), ('[', ']')] {
                let depth = part.chars().try_fold(0i32, |depth, c| {
                    let depth = depth + (c == open) as i32 - (c == close) as i32;
                    (depth >= 0).then_some(depth)
                });
                assert_eq!(depth, Some(0), "`{part}` in {}: {}", check.assumption, check.explanation());
            }
        }
    }
}

#[test]
fn the_paper_case_bounded_duration() {
    let scenario = PaperScenario::BoundedDuration.scenario();
    let report = analyse(&scenario, &AnalysisOptions::default()).unwrap();
    let inputs = &report.inputs;
    // docs/model.md §2, §8: n = 2, γ ∈ {1.5, 2}: c_i,m = 1 + γ_i, b_i,m = γ_i², so c_m = 3, b_m = 4; γ = 1.5.
    assert_eq!((inputs.subsystem_count(), inputs.max_order()), (4, 2));
    assert_eq!(inputs.gain, 1.5);
    assert_eq!(inputs.c_max, 3.0);
    assert_eq!(inputs.b_max, 4.0);
    assert_eq!(report.c_max_per_subsystem, vec![3.0, 2.5, 2.5, 3.0]);
    assert_eq!(report.b_max_per_subsystem, vec![4.0, 2.25, 2.25, 4.0]);
    // z_i(0) = (x1, x2 + γ_i x1) = (3, 2 + 3γ_i); s_i = ½‖z_i(0)‖² (above ϑ_i = 1): 36.5 and 25.625.
    assert_eq!(inputs.initial_errors, vec![vec![3.0, 8.0], vec![3.0, 6.5], vec![3.0, 6.5], vec![3.0, 8.0]]);
    assert_eq!(report.resting.s, vec![36.5, 25.625, 25.625, 36.5]);
    assert_eq!(inputs.durations, vec![0.63; 6]);

    let boxes = &report.state_box.boxes;
    assert!(matches!(report.state_box.source, BoxSource::Baseline { divergence: None, .. }));
    for b in boxes {
        assert!(b.contains(&[3.0, 2.0]) && b.contains(&[0.0, 0.0]), "{b}");
    }
    // L_α_i = sup max(k_i |cos x_i1|, M_p/G) with k_i = m_i g l_i / G; every box holds x_i1 = 0, so L_α_i = k_i and
    // L_α = k_3 = 15 · 10 · 0.8 / 9.81.
    let lipschitz = &report.lipschitz;
    for (i, (m, l)) in [(15.0, 0.5), (10.0, 0.5), (15.0, 0.8), (10.0, 0.5)].iter().enumerate() {
        let estimate = &lipschitz.alpha.subsystems[i];
        assert_eq!(estimate.method, LipschitzMethod::ExactGradient);
        close(estimate.value, m * 10.0 * l / 9.81, &format!("L_α_{}", i + 1));
        assert_eq!(estimate.samples, 4096 + 1 + 4);
    }
    assert_eq!(lipschitz.alpha.attained_by, Some(2));
    // L_β_i: the largest partial of β_i over the neighbours' boxes.
    // β_1 = sin x21, β_4 = sin x31: sup |cos|; β_2 = x11 x12 + cos(0.5 e^{x31}): |x12|, |x11| and u|sin u|, u = 0.5e^{x31};
    // β_3 = x21 x22 + cos(0.5 e^{x41}) likewise.
    let product_and_cosine = |product: &StateBox, exponential: &StateBox| {
        max_abs(product, 0)
            .max(max_abs(product, 1))
            .max(sup_u_abs_sin_u(0.5 * exponential.lower()[0].exp(), 0.5 * exponential.upper()[0].exp()))
    };
    let truths = [
        sup_abs_cos(boxes[1].lower()[0], boxes[1].upper()[0]),
        product_and_cosine(&boxes[0], &boxes[2]),
        product_and_cosine(&boxes[1], &boxes[3]),
        sup_abs_cos(boxes[2].lower()[0], boxes[2].upper()[0]),
    ];
    for (i, truth) in truths.iter().enumerate() {
        close(lipschitz.beta.subsystems[i].value, *truth, &format!("L_β_{}", i + 1));
    }
    assert_eq!(lipschitz.beta.subsystems[1].region.dimension(), 4);
    // Ω = ‖x‖₂: ∇Ω = x/‖x‖, ‖·‖_∞ ≤ 1 with equality on the axes, which every box crosses.
    for s in &lipschitz.omega.subsystems {
        close(s.value, 1.0, "L_Ω");
    }
    // π: 10 Gaussians, σ = 0.5. One row of the Jacobian alone reaches e^{−1/2}/σ (at distance σ from its centre),
    // and ‖J‖₂ ≤ ‖J‖_F ≤ √10 e^{−1/2}/σ.
    let single = (-0.5f64).exp() / 0.5;
    assert!(lipschitz.pi.value >= single && lipschitz.pi.value <= 10f64.sqrt() * single, "{}", lipschitz.pi.value);

    // Theorem 1 from the constants, by eq. 21.
    let (l, theta, lambda) = (lipschitz, 1.0, 1.0);
    let shared = 3.0 * (l.alpha.value + 3.0 * theta * l.pi.value + 3.0 * lambda * l.omega.value + 4.0 * l.beta.value);
    assert!((report.duration.w1 - (shared + 4.5 + 4.0 + 4.0)).abs() < 1e-12 * report.duration.w1);
    assert!((report.duration.w2 - (shared + 1.5 + 4.0)).abs() < 1e-12 * report.duration.w2);
    let t_d = report.duration.t_d_bound.value().unwrap();
    assert!(t_d > 0.0 && t_d < 1e-4, "{t_d}");
    // Theorem 2: ρ1 t_d ≈ 186 for t_d = 0.63 s, so t_r* ≈ 10^{2·186/ln 10} ≈ 10^164.
    for w in &report.windows {
        assert_eq!(w.duration_holds, Some(false));
        let log10 = w.required_resting_time.log10().unwrap();
        assert!((150.0..180.0).contains(&log10), "{log10}");
    }
    assert_eq!(report.windows[0].resting_time.map(|t| (t * 100.0).round() / 100.0), Some(1.2));
    assert_eq!(report.windows[0].resting_holds, Some(false));
    assert_eq!(report.windows[5].resting_time, None);
    assert_eq!(report.windows[5].resting_holds, None);

    let status = |fragment: &str| {
        report.checks.iter().find(|c| c.assumption.contains(fragment)).unwrap_or_else(|| panic!("{fragment}")).status
    };
    assert_eq!(status("γ > 1"), CheckStatus::Holds);
    assert_eq!(status("replay"), CheckStatus::Holds);
    // θ̂_i(0) = (1, …, 1) has norm √10 > θ̄ = 1 and the projection is off.
    assert_eq!(status("‖θ̂_i‖"), CheckStatus::Fails);
    assert_eq!(status("θ*"), CheckStatus::Unverified);
    // With the defaults this schedule diverges (README): the run leaves the box.
    assert_eq!(status("stays in the box"), CheckStatus::Fails);
    let run = report.run.as_ref().unwrap();
    assert!(run.divergence.is_some());
    assert!(run.left_box.is_some());
    // The renderers print a detail one `; `-part a line (the paper report its first two parts): each part is a
    // well-formed clause, the divergence's parenthesis closed on its own line.
    assert_parts_balanced(&report);
    let region = report.checks.iter().find(|c| c.assumption.contains("stays in the box")).unwrap();
    assert!(region.explanation().contains("; the run diverged at t = "), "{}", region.explanation());
    assert!((run.max_weight_norm[0] - 10f64.sqrt()).abs() < 0.5);

    // JSON: the paper's names, and finite numbers.
    let json = report.to_json();
    for field in [
        "M",
        "n_m",
        "gamma",
        "c_m",
        "b_m",
        "theta_bar",
        "lambda_bar",
        "w1",
        "w2",
        "w3",
        "t_d_bound",
        "rho1",
        "rho2",
        "kappa",
        "s_i",
    ] {
        assert!(json[field].is_number() || json[field].is_array(), "{field}: {}", json[field]);
    }
    for field in ["L_alpha", "L_beta", "L_pi", "L_Omega"] {
        assert!(json[field]["value"].is_number(), "{field}");
        assert_eq!(json[field]["lower_estimate_of_supremum"], true);
    }
    assert_eq!(json["L_alpha"]["subsystem"], 3);
    // 10^164 s still fits in f64 (the resting-time scenarios' 10^310 and 10^477 do not).
    assert!(json["windows"][0]["t_r_bound"].as_f64().unwrap() > 1e150);
    assert!(json["windows"][0]["t_r_bound_log10"].as_f64().unwrap() > 150.0);
    assert_eq!(json["box"]["source"], "baseline");
}

#[test]
fn the_baseline_stays_in_its_own_box_and_a_given_box_can_be_left() {
    let baseline = PaperScenario::Baseline.scenario();
    let report = analyse(&baseline, &AnalysisOptions::default()).unwrap();
    assert!(report.windows.is_empty());
    let check = report.checks.iter().find(|c| c.assumption.contains("stays in the box")).unwrap();
    assert_eq!(check.status, CheckStatus::Holds, "{}", check.explanation());

    // A given box [−4, 4]²: L_β_2 = max(4, 4, sup u|sin u| over u ∈ [0.5e^{−4}, 0.5e^4]).
    let scenario = PaperScenario::SufficientResting.scenario();
    let boxes = vec![StateBox::symmetric(2, 4.0).unwrap(); 4];
    let options = AnalysisOptions { state_box: BoxChoice::Given(boxes), ..AnalysisOptions::default() };
    let report = analyse(&scenario, &options).unwrap();
    assert_eq!(report.state_box.source, BoxSource::Given);
    let truth = sup_u_abs_sin_u(0.5 * (-4f64).exp(), 0.5 * 4f64.exp());
    assert!(truth > 20.0);
    close(report.lipschitz.beta.value, truth, "L_β on [−4, 4]²");
    // The run's velocities reach about −8: it leaves [−4, 4] in a second coordinate.
    let run = report.run.as_ref().unwrap();
    let exit = run.left_box.as_ref().unwrap();
    assert!(exit.state.ends_with("_2") && exit.value.unwrap() < -4.0, "{exit:?}");
    let check = report.checks.iter().find(|c| c.assumption.contains("stays in the box")).unwrap();
    assert_eq!(check.status, CheckStatus::Fails);
    // A wider box gives a larger constant (the growth of cos(0.5 e^x)'s constant is visible in L_β).
    let boxes = vec![StateBox::symmetric(2, 5.0).unwrap(); 4];
    let wider =
        analyse(&scenario, &AnalysisOptions { state_box: BoxChoice::Given(boxes), ..AnalysisOptions::default() })
            .unwrap();
    close(wider.lipschitz.beta.value, sup_u_abs_sin_u(0.5 * (-5f64).exp(), 0.5 * 5f64.exp()), "L_β on [−5, 5]²");
    assert!(wider.lipschitz.beta.value > report.lipschitz.beta.value);
    assert!(wider.duration.t_d_bound.value().unwrap() < report.duration.t_d_bound.value().unwrap());
}

/// A run that stops because DP5's step collapsed (a divergence of no plant state) left the box through the largest
/// plant state just before: the exit names that state and its own range, not the first coordinate's.
#[test]
fn a_step_size_divergence_leaves_the_box_through_its_largest_state() {
    let scenario = PaperScenario::BoundedDuration.scenario();
    let scenario = scenario
        .modified(|p| {
            p.settings.integrator = resilient_simulation::IntegratorChoice::Dp5 { rtol: 1e-10, atol: 1e-12 };
        })
        .expect("valid settings");
    // A box wide enough to hold every output sample, so only the divergence can leave it.
    let boxes = vec![StateBox::symmetric(2, 1e4).unwrap(); 4];
    let given = LipschitzOverrides { alpha: Some(1.0), beta: Some(1.0), pi: Some(1.0), omega: Some(1.0) };
    let options =
        AnalysisOptions { state_box: BoxChoice::Given(boxes), lipschitz: given, ..AnalysisOptions::default() };
    let report = analyse(&scenario, &options).unwrap();
    let run = report.run.as_ref().unwrap();
    let divergence = run.divergence.as_ref().expect("the step collapses");
    assert_eq!(divergence.state, "step size", "{divergence}");
    let (largest, value) = divergence.largest.clone().unwrap();
    let exit = run.left_box.as_ref().expect("a diverged run left the box");
    assert_eq!((exit.state.as_str(), exit.value), (largest.as_str(), Some(value)));
    assert!(exit.state.starts_with("x3_"), "{exit:?}");
    assert_eq!(exit.range, (-1e4, 1e4));
    assert_eq!(exit.time, divergence.time);
}

/// The coupling of a [`Plain`] subsystem to its neighbour j.
#[derive(Debug, Clone, Copy)]
enum PlainCoupling {
    /// cos(0.5 e^{x_j1}).
    CosineOfExponential,
    /// x_j1.
    Linear,
    /// √(1 − x_j1²): not finite (NaN) where |x_j1| > 1.
    HalfCircle,
}

/// A pendulum-like subsystem of order 2 that gives no gradient: α = −sin x1, β one of [`PlainCoupling`], and
/// optionally an uncertainty η = 10 x1² x2² that the controller cannot keep up with.
#[derive(Debug)]
struct Plain {
    coupling: PlainCoupling,
    explosive: bool,
}

impl SubsystemDynamics for Plain {
    fn order(&self) -> usize {
        2
    }
    fn nominal_dynamics(&self, x: &[f64]) -> f64 {
        -x[0].sin()
    }
    fn model_uncertainty(&self, x: &[f64], _t: f64) -> f64 {
        if self.explosive { 10.0 * x[0] * x[0] * x[1] * x[1] } else { 0.0 }
    }
    fn interconnection(&self, neighbours: &NeighbourStates<'_>) -> f64 {
        let x = neighbours.state(0);
        match self.coupling {
            PlainCoupling::CosineOfExponential => (0.5 * x[0].exp()).cos(),
            PlainCoupling::Linear => x[0],
            PlainCoupling::HalfCircle => (1.0 - x[0] * x[0]).sqrt(),
        }
    }
}

fn plain_scenario(schedule: AnomalySchedule) -> Scenario {
    plain_scenario_with(schedule, [2.0, 3.0], [PlainCoupling::CosineOfExponential, PlainCoupling::Linear], false)
}

fn plain_scenario_with(
    schedule: AnomalySchedule,
    gains: [f64; 2],
    coupling: [PlainCoupling; 2],
    explosive: bool,
) -> Scenario {
    let mut builder = NetworkBuilder::new();
    builder.add_subsystem("a", Arc::new(Plain { coupling: coupling[0], explosive }), vec![1]);
    builder.add_subsystem("b", Arc::new(Plain { coupling: coupling[1], explosive }), vec![0]);
    let network = builder.build().unwrap();
    let controllers = gains.iter().map(|&g| ControllerSettings::paper(g)).collect();
    let initial = if explosive { vec![3.0, 2.0, 3.0, 2.0] } else { vec![0.5, 0.0, -0.5, 0.2] };
    let system = ClosedLoopSystem::new(network, controllers, initial).unwrap();
    ScenarioParameters {
        name: "plain".into(),
        description: "two subsystems without gradients".into(),
        system,
        schedule,
        settings: SimulationSettings { horizon: 2.0, ..SimulationSettings::default() },
    }
    .check()
    .expect("a valid scenario")
}

#[test]
fn models_without_gradients_fall_back_to_central_differences() {
    let scenario = plain_scenario(AnomalySchedule::none());
    let region = StateBox::new(vec![-1.0, -1.0], vec![2.5, 1.0]).unwrap();
    let options =
        AnalysisOptions { state_box: BoxChoice::Given(vec![region.clone(), region]), ..AnalysisOptions::default() };
    let report = analyse(&scenario, &options).unwrap();
    let lipschitz = &report.lipschitz;
    for s in lipschitz.alpha.subsystems.iter().chain(&lipschitz.beta.subsystems) {
        assert_eq!(s.method, LipschitzMethod::CentralDifferences);
    }
    assert_eq!(lipschitz.alpha.method_summary(), "central differences, sampled");
    // The basis and Ω give their gradients.
    assert_eq!(lipschitz.pi.subsystems[0].method, LipschitzMethod::ExactGradient);
    // α = −sin x1 on x1 ∈ [−1, 2.5] ∋ 0: 1. β_a = cos(0.5 e^{x_b1}): sup u|sin u| over u ∈ [0.5e^{−1}, 0.5e^{2.5}]
    // (the critical point near 4.913 wins, ≈ 4.81). β_b = x_a1: 1. Central differences are within ~1e-10.
    let within = |estimate: f64, truth: f64| (estimate - truth).abs() <= 1e-6 * truth;
    assert!(within(lipschitz.alpha.value, 1.0), "{}", lipschitz.alpha.value);
    let truth = sup_u_abs_sin_u(0.5 * (-1f64).exp(), 0.5 * 2.5f64.exp());
    assert!((truth - 4.81).abs() < 0.01, "{truth}");
    assert!(within(lipschitz.beta.subsystems[0].value, truth), "{}", lipschitz.beta.subsystems[0].value);
    assert!(within(lipschitz.beta.subsystems[1].value, 1.0));
    assert_eq!(lipschitz.beta.attained_by, Some(0));
    // The inputs come from the two controllers: γ = min(2, 3), c_m = 1 + 3, b_m = 9.
    assert_eq!((report.inputs.gain, report.inputs.c_max, report.inputs.b_max), (2.0, 4.0, 9.0));
    // z_a(0) = (0.5, 0 + 2·0.5), z_b(0) = (−0.5, 0.2 − 3·0.5).
    assert_eq!(report.inputs.initial_errors, vec![vec![0.5, 1.0], vec![-0.5, 0.2 - 1.5]]);
}

/// One anomaly split into two windows on different channels overlaps itself in time: eq. 25 has one anomaly at a
/// time, so the check fails and says how to write it; windows one after the other pass.
#[test]
fn windows_overlapping_in_time_fail_the_one_anomaly_check() {
    let options = AnalysisOptions {
        lipschitz: LipschitzOverrides { alpha: Some(1.0), beta: Some(1.0), pi: Some(1.0), omega: Some(1.0) },
        ..AnalysisOptions::default()
    };
    let check_of = |windows: Vec<AnomalyWindow>| {
        let schedule = AnomalySchedule::new(windows, ReplayMode::Measurements, 2).unwrap();
        let report = analyse(&plain_scenario(schedule), &options).unwrap();
        report.checks.into_iter().find(|c| c.assumption.starts_with("one anomaly at a time"))
    };
    let split = vec![AnomalyWindow::replay(0.2, 0.3, 0.1, vec![0]), AnomalyWindow::replay(0.2, 0.3, 0.1, vec![1])];
    let check = check_of(split).expect("the overlap is reported");
    assert_eq!(check.status, CheckStatus::Fails);
    assert!(check.explanation().contains("windows 1 and 2 overlap in time"), "{}", check.explanation());
    assert!(check.explanation().contains("one window on the union of their channels"), "{}", check.explanation());
    let sequential = vec![AnomalyWindow::replay(0.2, 0.3, 0.1, vec![0]), AnomalyWindow::replay(0.6, 0.3, 0.1, vec![1])];
    assert!(check_of(sequential).is_none());
}

#[test]
fn non_replay_windows_give_no_bound() {
    let windows = vec![
        AnomalyWindow::replay(0.2, 0.3, 0.1, vec![0]),
        AnomalyWindow {
            start: 1.0,
            duration: 0.5,
            channels: vec![1],
            kind: Arc::new(resilient_anomaly::Bias { offsets: resilient_anomaly::ComponentValues(vec![0.1]) }),
        },
    ];
    let schedule = AnomalySchedule::new(windows, ReplayMode::Measurements, 2).unwrap();
    let scenario = plain_scenario(schedule);
    let options = AnalysisOptions {
        lipschitz: LipschitzOverrides { alpha: Some(1.0), beta: Some(1.0), pi: Some(1.0), omega: Some(1.0) },
        ..AnalysisOptions::default()
    };
    let report = analyse(&scenario, &options).unwrap();
    let reason = report.not_applicable.as_deref().unwrap();
    assert!(reason.contains("replay anomalies only") && reason.contains("bias"), "{reason}");
    assert!(matches!(report.duration.t_d_bound, Bound::Undefined { .. }));
    for w in &report.windows {
        assert!(matches!(w.required_resting_time, Bound::Undefined { .. }));
        assert_eq!(w.resting_holds, None);
        assert_eq!(w.duration_holds, None);
    }
    let check = report.checks.iter().find(|c| c.assumption.contains("replay")).unwrap();
    assert_eq!(check.status, CheckStatus::Fails);
    // Every constant given: no box, no baseline run; the constants are used as given.
    assert_eq!(report.state_box.source, BoxSource::Unused);
    assert!(report.lipschitz.alpha.given && report.lipschitz.alpha.subsystems.is_empty());
    assert_eq!(report.lipschitz.beta.method_summary(), "given");
    // w1 = c_m(1 + 3 + 3 + 2) + 3γ + 4 + b_m = 4·9 + 6 + 4 + 9.
    assert_eq!(report.duration.w1, 55.0);
    assert!(report.to_json()["t_d_bound"].is_null());
    assert!(report.to_json()["t_d_bound_note"].as_str().unwrap().contains("replay"));
}

#[test]
fn projection_decides_the_estimate_check() {
    let scenario = PaperScenario::Baseline.scenario();
    let scenario = scenario
        .modified(|p| {
            p.settings.horizon = 3.0;
        })
        .expect("valid settings");
    let scenario = scenario
        .modified(|p| {
            p.system
                .modify_controllers(|s| {
                    s.projection = Some(Projection { weight_bound: 5.0, bounding_parameter_bound: 5.0 })
                })
                .unwrap()
        })
        .unwrap();
    let given = LipschitzOverrides { alpha: Some(1.0), beta: Some(1.0), pi: Some(1.0), omega: Some(1.0) };
    let options = AnalysisOptions { lipschitz: given, ..AnalysisOptions::default() };
    let report = analyse(&scenario, &options).unwrap();
    let check = report.checks.iter().find(|c| c.assumption.contains("‖θ̂_i‖")).unwrap();
    assert_eq!(check.status, CheckStatus::Fails);
    assert!(check.explanation().contains("projection keeps ‖θ̂‖ ≤ 5"), "{}", check.explanation());
    let options = AnalysisOptions { theta_bar: 10.0, lambda_bar: 10.0, lipschitz: given, ..AnalysisOptions::default() };
    let report = analyse(&scenario, &options).unwrap();
    let check = report.checks.iter().find(|c| c.assumption.contains("‖θ̂_i‖")).unwrap();
    assert_eq!(check.status, CheckStatus::Holds, "{}", check.explanation());
}

/// A projection keeps inside estimates that start inside; the paper's θ̂_i(0) = (1, …, 1) (norm √10) starts outside
/// a ball of radius θ̄ = 1, and the projection never brings it in, so the assumption fails with projection on too.
#[test]
fn estimates_that_start_outside_the_projection_fail_the_check() {
    let scenario = PaperScenario::Baseline.scenario();
    let scenario = scenario
        .modified(|p| {
            p.settings.horizon = 3.0;
        })
        .expect("valid settings");
    let scenario = scenario
        .modified(|p| {
            p.system
                .modify_controllers(|s| {
                    s.projection = Some(Projection { weight_bound: 1.0, bounding_parameter_bound: 1.0 })
                })
                .unwrap()
        })
        .unwrap();
    let given = LipschitzOverrides { alpha: Some(1.0), beta: Some(1.0), pi: Some(1.0), omega: Some(1.0) };
    let options = AnalysisOptions { lipschitz: given, ..AnalysisOptions::default() };
    let report = analyse(&scenario, &options).unwrap();
    let check = report.checks.iter().find(|c| c.assumption.contains("‖θ̂_i‖")).unwrap();
    assert_eq!(check.status, CheckStatus::Fails, "{}", check.explanation());
    assert!(check.explanation().contains("‖θ̂_i(0)‖ = 3.1623"), "{}", check.explanation());
    assert!(check.explanation().contains("never brings an estimate inside"), "{}", check.explanation());
    // Starting inside (θ̂_i(0) = 0.1·1, norm 0.316; λ̂_i(0) = 0.5), the projection keeps the run inside.
    let scenario = scenario
        .modified(|p| {
            p.system
                .modify_controllers(|s| {
                    s.initial_weights = vec![0.1; 10];
                    s.initial_bounding_parameter = 0.5;
                })
                .unwrap()
        })
        .unwrap();
    let report = analyse(&scenario, &options).unwrap();
    let check = report.checks.iter().find(|c| c.assumption.contains("‖θ̂_i‖")).unwrap();
    assert_eq!(check.status, CheckStatus::Holds, "{}", check.explanation());
}

#[test]
fn bad_options_name_the_field() {
    let scenario = plain_scenario(AnomalySchedule::none());
    let cases: Vec<(AnalysisOptions, &str)> = vec![
        (AnalysisOptions { vartheta: vec![1.0, 2.0, 3.0], ..AnalysisOptions::default() }, "`vartheta`"),
        (AnalysisOptions { vartheta: vec![-1.0], ..AnalysisOptions::default() }, "`vartheta`"),
        (
            AnalysisOptions {
                lipschitz: LipschitzOverrides { alpha: Some(-1.0), ..LipschitzOverrides::default() },
                ..AnalysisOptions::default()
            },
            "`L_alpha`",
        ),
        (AnalysisOptions { theta_bar: f64::NAN, ..AnalysisOptions::default() }, "`theta_bar`"),
        (
            AnalysisOptions {
                state_box: BoxChoice::Given(vec![StateBox::symmetric(2, 1.0).unwrap()]),
                ..AnalysisOptions::default()
            },
            "`box`",
        ),
        (
            AnalysisOptions {
                state_box: BoxChoice::Given(vec![StateBox::symmetric(3, 1.0).unwrap(); 2]),
                ..AnalysisOptions::default()
            },
            "`box`",
        ),
    ];
    for (options, field) in cases {
        let message = analyse(&scenario, &options).unwrap_err().to_string();
        assert!(message.contains(field), "{message} should name {field}");
    }
    // A box where the gradient overflows: cos(0.5 e^x) at x = 800.
    let region = StateBox::new(vec![-1.0, -1.0], vec![800.0, 1.0]).unwrap();
    let options =
        AnalysisOptions { state_box: BoxChoice::Given(vec![region.clone(), region]), ..AnalysisOptions::default() };
    let message = analyse(&scenario, &options).unwrap_err().to_string();
    assert!(message.contains("L_beta of subsystem 1") && message.contains("not finite"), "{message}");
}

#[test]
fn a_gain_at_most_one_and_a_diverging_baseline_are_flagged() {
    let linear = [PlainCoupling::Linear; 2];
    // γ = min(0.8, 3) ≤ 1: the theorems' assumption fails, the numbers are still computed.
    let scenario = plain_scenario_with(AnomalySchedule::none(), [0.8, 3.0], linear, false);
    let report = analyse(&scenario, &AnalysisOptions::default()).unwrap();
    let check = report.checks.iter().find(|c| c.assumption.contains("γ > 1")).unwrap();
    assert_eq!(check.status, CheckStatus::Fails);
    assert!(check.explanation().contains("0.8"), "{}", check.explanation());
    assert!(report.duration.t_d_bound.value().is_some());

    // η = 10 x1² x2² from x(0) = (3, 2) escapes within milliseconds: the default box then holds a diverging path.
    let scenario = plain_scenario_with(AnomalySchedule::none(), [2.0, 3.0], linear, true);
    let report = analyse(&scenario, &AnalysisOptions::default()).unwrap();
    let Some(BoxSource::Baseline { divergence: Some(d), .. }) = Some(&report.state_box.source) else {
        panic!("{:?}", report.state_box.source)
    };
    assert!(d.time < 0.1, "{d}");
    let check = report.checks.iter().find(|c| c.assumption.contains("baseline run stays bounded")).unwrap();
    assert_eq!(check.status, CheckStatus::Fails);
    assert_parts_balanced(&report);
    // The baseline's samples are at most horizon/10⁴ = 0.2 ms apart, so the box follows the escape past x(0).
    let b = &report.state_box.boxes[0];
    assert!(b.upper()[1] - b.lower()[1] > 100.0, "{b}");
    // When a gradient is not finite inside such a box (√(1 − x²) at x(0) = 3, where the run also fails at once),
    // the error says the box came from a diverging baseline.
    let scenario = plain_scenario_with(AnomalySchedule::none(), [2.0, 3.0], [PlainCoupling::HalfCircle; 2], true);
    let message = analyse(&scenario, &AnalysisOptions::default()).unwrap_err().to_string();
    assert!(message.contains("`box`") && message.contains("baseline run") && message.contains("diverged"), "{message}");
    assert!(message.contains("L_beta of subsystem 1"), "{message}");
}

/// The analysis reports its stages — the baseline run over its horizon first, then the Lipschitz estimates over the
/// subsystems and the run under the anomaly over its horizon, which run at once — every update names a stage that
/// has begun, and each stage's progress reaches its total without going past it.
#[test]
fn the_analysis_reports_its_stages_and_their_progress() {
    use resilient_bounds::{AnalysisProgress, AnalysisStage, analyse_reporting};
    use std::sync::Mutex;

    #[derive(Default)]
    struct Recorder(Mutex<Vec<(AnalysisStage, u64, u64)>>);
    impl AnalysisProgress for Recorder {
        fn begin(&self, stage: AnalysisStage, total: u64) {
            self.0.lock().unwrap().push((stage, total, 0));
        }
        fn update(&self, stage: AnalysisStage, done: u64) {
            let mut stages = self.0.lock().unwrap();
            let begun = stages.iter_mut().rev().find(|s| s.0 == stage).expect("an update belongs to a stage begun");
            assert!(done <= begun.1, "{stage}: {done} of {}", begun.1);
            begun.2 = begun.2.max(done);
        }
    }

    let scenario = PaperScenario::BoundedDuration.scenario().modified(|p| p.settings.horizon = 2.0).unwrap();
    let recorder = Recorder::default();
    let reported = analyse_reporting(&scenario, &AnalysisOptions::default(), &recorder).unwrap();
    assert_eq!(reported, analyse(&scenario, &AnalysisOptions::default()).unwrap(), "progress changes nothing");
    let stages = recorder.0.into_inner().unwrap();
    let order: Vec<AnalysisStage> = stages.iter().map(|s| s.0).collect();
    assert_eq!(order.len(), 3, "{stages:?}");
    assert_eq!(order[0], AnalysisStage::BaselineRun, "{stages:?}");
    let mut overlapping = order[1..].to_vec();
    overlapping.sort_by_key(|stage| *stage as u8);
    assert_eq!(overlapping, [AnalysisStage::LipschitzEstimates, AnalysisStage::AnomalousRun], "{stages:?}");
    let total = |wanted: AnalysisStage| stages.iter().find(|s| s.0 == wanted).unwrap().1;
    assert_eq!(total(AnalysisStage::BaselineRun), 2_000, "the baseline run counts ms of simulated time");
    assert_eq!(total(AnalysisStage::AnomalousRun), 2_000, "so does the run under the anomaly");
    assert_eq!(total(AnalysisStage::LipschitzEstimates), 4, "the estimates count the four subsystems");
    for (stage, total, done) in &stages {
        assert_eq!(done, total, "{stage} reaches its total");
    }
}

/// Lipschitz estimates that fail give their error, as when the analysis made them before the run under the anomaly
/// (which now runs beside them and is stopped): a scenario with an anomaly window and a given box in which the
/// gradient of cos(0.5 e^x) overflows.
#[test]
fn failing_estimates_beside_the_run_give_their_own_error() {
    let window = AnomalyWindow::replay(0.2, 0.3, 0.1, vec![0]);
    let schedule = AnomalySchedule::new(vec![window], ReplayMode::Measurements, 2).unwrap();
    let scenario = plain_scenario(schedule);
    let region = StateBox::new(vec![-1.0, -1.0], vec![800.0, 1.0]).unwrap();
    let options = AnalysisOptions { state_box: BoxChoice::Given(vec![region; 2]), ..AnalysisOptions::default() };
    let error = analyse(&scenario, &options).unwrap_err();
    assert!(matches!(error, resilient_bounds::BoundsError::NonFiniteGradient { .. }), "{error:?}");
    assert!(error.to_string().contains("L_beta of subsystem 1"), "{error}");
}

/// `analyse_all` shares one baseline run between scenarios that differ only in their schedule and gives what
/// `analyse` gives on each, in order; a scenario with another system (other gains) is not given their baseline,
/// whose box would differ from its own.
#[test]
fn analysing_many_at_once_is_analysing_each() {
    let schedule = |start: f64, channels: Vec<usize>| {
        AnomalySchedule::new(vec![AnomalyWindow::replay(start, 0.3, 0.1, channels)], ReplayMode::Measurements, 2)
            .unwrap()
    };
    let plain = [PlainCoupling::CosineOfExponential, PlainCoupling::Linear];
    let scenarios = vec![
        plain_scenario(schedule(0.2, vec![0])),
        plain_scenario_with(schedule(0.2, vec![0]), [2.5, 3.0], plain, false),
        plain_scenario(schedule(0.5, vec![0, 1])),
        plain_scenario(AnomalySchedule::none()),
    ];
    for options in [
        AnalysisOptions::default(),
        AnalysisOptions {
            parameter_bounds: ParameterBounds::BaselineRun { relative_margin: 0.5, absolute_margin: 0.1 },
            ..AnalysisOptions::default()
        },
    ] {
        let each: Vec<_> = scenarios.iter().map(|s| analyse(s, &options)).collect();
        let all = resilient_bounds::analyse_all(&scenarios, &options);
        assert_eq!(all, each);
        let boxes = |k: usize| all[k].as_ref().unwrap().state_box.boxes.clone();
        assert_eq!(boxes(0), boxes(2), "one system, one baseline box");
        assert_ne!(boxes(0), boxes(1), "another system, another baseline");
    }
    // An error of the options is each analysis's own.
    let bad = AnalysisOptions {
        state_box: BoxChoice::Baseline { relative_margin: -1.0, absolute_margin: 0.1 },
        ..AnalysisOptions::default()
    };
    let all = resilient_bounds::analyse_all(&scenarios, &bad);
    assert!(all.iter().all(|r| r.as_ref().unwrap_err().to_string().contains("relative_margin")));
}
