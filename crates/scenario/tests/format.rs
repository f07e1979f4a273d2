//! What each key of the format does, checked on the validated scenario.

use resilient_anomaly::ReplayMode;
use resilient_cases::pendulum::{Coupling, Pendulum, PendulumUncertainty};
use resilient_model::{NeighbourStates, SubsystemDynamics};
use resilient_scenario::{ScenarioFile, load_str};
use resilient_simulation::IntegratorChoice;

fn load(text: &str) -> ScenarioFile {
    load_str(text, "test.toml").unwrap_or_else(|e| panic!("{e}"))
}

const TWO: &str = r#"
[parameters]
k = 2
c = 0.5

[defaults]
order = 2
initial_state = [1, -1]
gain = 2
nominal = "-k*sin(x1) - c*x2"
parameters = { c = 0.25 }

[[subsystem]]
name = "left"
interconnection = "0.5*sin(right.x1)"

[[subsystem]]
name = "right"
parameters = { k = 3 }
gain = 0.8
uncertainty = "x1*cos(t)"
interconnection = { left = "left.x1*left.x2" }
"#;

#[test]
fn defaults_and_parameters_are_layered() {
    let file = load(TWO);
    let network = file.scenario.system().network();
    assert_eq!(network.len(), 2);
    assert_eq!(file.scenario.system().initial_state(), &[1.0, -1.0, 1.0, -1.0]);
    let x = [0.3, 0.7];
    // left: k = 2 from [parameters], c = 0.25 from [defaults] parameters (shadowing [parameters]).
    assert_eq!(network.subsystem(0).nominal_dynamics(&x), -2.0 * 0.3f64.sin() - 0.25 * 0.7);
    // right: its own k = 3 shadows both.
    assert_eq!(network.subsystem(1).nominal_dynamics(&x), -3.0 * 0.3f64.sin() - 0.25 * 0.7);
    assert_eq!(network.subsystem(1).model_uncertainty(&x, 2.0), 0.3 * 2f64.cos());
    assert_eq!(network.subsystem(0).model_uncertainty(&x, 2.0), 0.0, "no uncertainty given: η = 0");
    let gains: Vec<f64> = file.scenario.system().controllers().iter().map(|c| c.design().gain()).collect();
    assert_eq!(gains, [2.0, 0.8]);
    // Defaults of docs/model.md §3 for everything not given.
    let controller = &file.scenario.system().controllers()[0];
    assert_eq!(controller.weight_count(), 10);
    assert_eq!(controller.initial_weights(), &[1.0; 10]);
    assert_eq!(controller.bounding_function().describe(), "norm");
    assert_eq!(file.scenario.settings().integrator, IntegratorChoice::Rk4 { dt: 1e-3 });
    assert_eq!(file.scenario.settings().horizon, 15.0);
    assert!(file.scenario.schedule().is_empty());
    // γ = 0.8 ≤ 1 is allowed, with a warning.
    let warnings = file.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("`right`") && warnings[0].contains("γ = 0.8 ≤ 1"), "{}", warnings[0]);
    assert!(file.report().contains("warning: subsystem 2 (`right`): γ = 0.8 ≤ 1"));
}

#[test]
fn interconnections_read_the_neighbours_in_a_stated_order() {
    let text = r#"
[[subsystem]]
name = "a"
order = 1
initial_state = [0]
gain = 2
nominal = "0"

[[subsystem]]
name = "b"
order = 2
initial_state = [0, 0]
gain = 2
nominal = "0"

[[subsystem]]
name = "hub"
order = 1
initial_state = [0]
gain = 2
nominal = "0"
interconnection = "b.x2 - a.x1"

[[subsystem]]
name = "table"
order = 1
initial_state = [0]
gain = 2
nominal = "0"
interconnection = { b = "b.x1", a = "10*a.x1" }
"#;
    let file = load(text);
    let network = file.scenario.system().network();
    // One expression: the neighbours it reads, in network order. A table: the file's order.
    assert_eq!(network.neighbours(2), &[0, 1]);
    assert_eq!(network.neighbours(3), &[1, 0]);
    assert_eq!(network.readers(0), &[2, 3]);
    let x = [1.5, 2.0, 3.0, 0.0, 0.0];
    assert_eq!(network.subsystem(2).interconnection(&network.neighbour_states(&x, 2)), 3.0 - 1.5);
    assert_eq!(network.subsystem(3).interconnection(&network.neighbour_states(&x, 3)), 2.0 + 15.0);
    let mut gradient = [0.0; 3];
    assert!(network.subsystem(3).interconnection_gradient(&network.neighbour_states(&x, 3), &mut gradient));
    // Laid out neighbour after neighbour: b (2 states), then a.
    assert_eq!(gradient, [1.0, 0.0, 10.0]);
    assert!(file.report().contains("χ from a = 10 * a.x1"), "{}", file.report());
}

/// The expression form of the paper's pendulum has the native model's values and exact gradients.
#[test]
fn expression_gradients_match_the_native_pendulum() {
    let text = r#"
[[subsystem]]
name = "p"
order = 2
initial_state = [0, 0]
gain = 2
nominal = "-(15*10*0.5/9.81)*sin(x1) - (2/9.81)*x2"
uncertainty = "x1*x2*x2"
interconnection = "q.x1*q.x2 + cos(0.5*exp(r.x1))"

[[subsystem]]
name = "q"
order = 2
initial_state = [0, 0]
gain = 2
nominal = "0"

[[subsystem]]
name = "r"
order = 2
initial_state = [0, 0]
gain = 2
nominal = "0"
"#;
    let file = load(text);
    let network = file.scenario.system().network();
    let from_file = network.subsystem(0);
    let native = Pendulum::paper(
        15.0,
        0.5,
        PendulumUncertainty::FirstTimesSecondSquared,
        vec![Coupling::Product, Coupling::CosineOfExponential],
    );
    for x in [[0.3, -0.7, 1.1, 0.4, -0.2, 0.9], [2.0, 1.5, -0.6, 0.8, 0.7, -1.3]] {
        let own = &x[..2];
        let neighbours = network.neighbour_states(&x, 0);
        let native_view = NeighbourStates::new(&x, &[0, 2, 4, 6], &[1, 2]);
        assert_eq!(from_file.nominal_dynamics(own), native.nominal_dynamics(own));
        assert_eq!(from_file.model_uncertainty(own, 0.0), native.model_uncertainty(own, 0.0));
        assert_eq!(from_file.interconnection(&neighbours), native.interconnection(&native_view));
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        assert!(from_file.nominal_gradient(own, &mut a) && native.nominal_gradient(own, &mut b));
        for k in 0..2 {
            assert!((a[k] - b[k]).abs() <= 1e-15 * b[k].abs().max(1.0), "∂α/∂x{}: {} vs {}", k + 1, a[k], b[k]);
        }
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        assert!(from_file.interconnection_gradient(&neighbours, &mut a));
        assert!(native.interconnection_gradient(&native_view, &mut b));
        for k in 0..4 {
            assert!((a[k] - b[k]).abs() <= 1e-15 * b[k].abs().max(1.0), "∂β/∂x̄ {k}: {} vs {}", a[k], b[k]);
        }
    }
}

#[test]
fn controller_keys_reach_the_controller() {
    let text = r#"
[[subsystem]]
name = "arm"
order = 3
initial_state = [0.5, 0, -0.5]
gain = 2
nominal = "-x1 - x2 - x3"
omega = "1 + x1^2 + abs(x3)"
basis = { count = 3, width = 0.7, range = [-2, 2], layout = "grid" }
initial_weights = 0.5
weight_adaptation_gain = 2
initial_bounding_parameter = 0.25
bounding_adaptation_gain = 3
projection = { weight_bound = 10, bounding_parameter_bound = 5 }

[[subsystem]]
name = "pole"
order = 1
initial_state = [1]
gain = 3
nominal = "0"
omega = "one"
basis = { count = 2 }
initial_weights = [1, -1]
weight_adaptation_gain = [0.5, 0]
"#;
    let file = load(text);
    let controllers = file.scenario.system().controllers();
    let arm = &controllers[0];
    assert_eq!(arm.weight_count(), 27, "3 centres per axis on a grid over 3 axes");
    assert_eq!(arm.basis().describe(), "27 Gaussian RBFs, σ = 0.7");
    assert_eq!(arm.initial_weights(), &[0.5; 27]);
    assert_eq!(arm.weight_adaptation_gain(), &[2.0; 27]);
    assert_eq!(arm.initial_bounding_parameter(), 0.25);
    assert_eq!(arm.bounding_adaptation_gain(), 3.0);
    let projection = arm.projection().unwrap();
    assert_eq!((projection.weight_bound, projection.bounding_parameter_bound), (10.0, 5.0));
    let omega = arm.bounding_function();
    assert_eq!(omega.describe(), "1 + x1^2 + abs(x3)");
    assert_eq!(omega.evaluate(&[2.0, 9.0, -3.0]), 1.0 + 4.0 + 3.0);
    let mut gradient = [0.0; 3];
    assert!(omega.gradient(&[2.0, 9.0, -3.0], &mut gradient));
    assert_eq!(gradient, [4.0, 0.0, -1.0]);
    // Third-order backstepping with γ = 2: z = T x, C = T⁻¹ (eq. 19).
    assert_eq!(arm.design().inverse(), &[1.0, 0.0, 0.0, -2.0, 1.0, 0.0, 3.0, -4.0, 1.0]);
    let pole = &controllers[1];
    assert_eq!(pole.initial_weights(), &[1.0, -1.0]);
    assert_eq!(pole.weight_adaptation_gain(), &[0.5, 0.0]);
    assert_eq!(pole.bounding_function().describe(), "one");
    let report = file.report();
    assert!(report.contains("Ω = (1 + (x1 ^ 2)) + abs(x3)"), "{report}");
    assert!(report.contains("C_i = [1, 0, 0; -2, 1, 0; 3, -4, 1]"), "{report}");
}

#[test]
fn anomaly_generators_and_channels() {
    let text = r#"
replay = "controller"

[[subsystem]]
name = "a"
order = 1
initial_state = [1]
gain = 2
nominal = "0"

[[subsystem]]
name = "b"
order = 1
initial_state = [1]
gain = 2
nominal = "0"
interconnection = "a.x1"

[[subsystem]]
name = "c"
order = 1
initial_state = [1]
gain = 2
nominal = "0"

[[anomaly]]
first_start = 0.5
duration = 0.3
resting_time = 0.7
count = 4
delay = 0.1
channels = ["a", 3]

[[anomaly]]
starts = [0.6, 2.2]
duration = 0.25
delay = 0.05
kind = "replay"
channels = ["b"]

[[anomaly]]
start = 9.5
duration = 1
delay = 0.2
channels = "all"

[simulation]
horizon = 10
dt = 0.01
sample = 0.5
"#;
    let file = load(text);
    let schedule = &file.scenario.schedule();
    assert_eq!(schedule.replay_mode(), ReplayMode::Controller);
    let windows = schedule.windows();
    assert_eq!(windows.len(), 4 + 2 + 1);
    // Sorted by start. The periodic starts are first + k·(t_d + t_r), a product, not repeated additions.
    let starts: Vec<f64> = windows.iter().map(|w| w.start).collect();
    let periodic = |k: f64| 0.5 + k * (0.3 + 0.7);
    assert_eq!(starts, [periodic(0.0), 0.6, periodic(1.0), 2.2, periodic(2.0), periodic(3.0), 9.5]);
    assert_eq!(windows[0].channels, [0, 2]);
    assert_eq!(windows[1].channels, [1]);
    assert_eq!(windows[1].delay(), Some(0.05));
    assert_eq!(windows[6].channels, [0, 1, 2]);
    assert_eq!(file.scenario.settings().sample_interval, 0.5);
    assert_eq!(file.scenario.settings().integrator, IntegratorChoice::Rk4 { dt: 0.01 });
    // The last window ends after the horizon: valid, cut there, with a warning.
    let warnings = file.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("[9.5 s, 10.5 s) ends after the horizon T = 10 s"), "{}", warnings[0]);
    let report = file.report();
    assert!(report.contains("replay mode `controller`"), "{report}");
}

#[test]
fn simulation_and_output_keys() {
    let base = "[[subsystem]]\nname = \"a\"\norder = 1\ninitial_state = [1]\ngain = 2\nnominal = \"0\"\n";
    let file = load(&format!(
        "{base}\n[simulation]\nintegrator = \"dp5\"\nrtol = 1e-7\natol = 1e-9\nhorizon = 4\nsample = 0.02\n\
         metric_interval = 0.002\ndivergence_threshold = 1e3\nconvergence_tolerance = 0.1\nconvergence_window = 0.5\n\
         \n[output]\nweights = true\n"
    ));
    let settings = &file.scenario.settings();
    assert_eq!(settings.integrator, IntegratorChoice::Dp5 { rtol: 1e-7, atol: 1e-9 });
    assert_eq!((settings.horizon, settings.sample_interval, settings.metric_interval), (4.0, 0.02, 0.002));
    assert_eq!(
        (settings.divergence_threshold, settings.convergence_tolerance, settings.convergence_window),
        (1e3, 0.1, 0.5)
    );
    assert!(settings.record_weights);
    let file = load(&format!("{base}\n[simulation]\nintegrator = \"dp5\"\n"));
    assert_eq!(
        file.scenario.settings().integrator,
        IntegratorChoice::Dp5 {
            rtol: resilient_simulation::IntegratorChoice::DEFAULT_RTOL,
            atol: resilient_simulation::IntegratorChoice::DEFAULT_ATOL
        }
    );
}

#[test]
fn positions_inside_multiline_strings_are_exact() {
    let text =
        "[[subsystem]]\nname = \"a\"\norder = 1\ninitial_state = [1]\ngain = 2\nnominal = '''\n-x1\n  + y\n'''\n";
    let error = load_str(text, "m.toml").unwrap_err();
    let location = error.location.unwrap();
    assert_eq!((location.line, location.column), (8, 5), "{error}");
    assert!(error.to_string().contains("unknown name `y`"), "{error}");
}

/// A projection never brings inside an estimate that starts outside its bounds: the file loads, with a warning.
#[test]
fn estimates_starting_outside_the_projection_are_warned_about() {
    let subsystem = |projection: &str| {
        format!(
            "[[subsystem]]\nname = \"a\"\norder = 1\ninitial_state = [1]\ngain = 2\nnominal = \"0\"\n\
             basis = {{ count = 4 }}\nprojection = {projection}\n"
        )
    };
    let file = load(&subsystem("{ weight_bound = 1, bounding_parameter_bound = 2 }"));
    let warnings = file.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("‖θ̂_i(0)‖ = 2.0000 > θ̄ = 1 starts outside the projection's bound;"),
        "{}",
        warnings[0]
    );
    assert!(!warnings[0].contains("λ̂"), "λ̂_i(0) = 1 is inside λ̄ = 2: {}", warnings[0]);
    assert!(warnings[0].contains("never brings an estimate inside"), "{}", warnings[0]);
    let file = load(&subsystem("{ weight_bound = 3, bounding_parameter_bound = 2 }"));
    assert!(file.warnings().is_empty(), "{:?}", file.warnings());
}
