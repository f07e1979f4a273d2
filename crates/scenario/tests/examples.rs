//! The worked examples in `scenarios/examples/` load, say what they show, and run.

use std::path::PathBuf;

use resilient_scenario::{ScenarioFile, load_file};
use resilient_simulation::simulate;

fn example(name: &str) -> (String, ScenarioFile) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/examples").join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    (text, load_file(&path).unwrap_or_else(|e| panic!("{e}")))
}

#[test]
fn the_third_order_example_runs_and_converges() {
    let (text, file) = example("third-order-arm.toml");
    assert!(text.starts_with("# A third-order subsystem"), "a comment header says what it shows");
    let network = file.scenario.system().network();
    assert_eq!(network.order(0), 3);
    assert_eq!(network.max_order(), 3);
    assert_eq!(file.scenario.schedule().windows().len(), 4);
    assert!((file.scenario.schedule().resting_times()[0] - 2.6).abs() < 1e-12);
    let design = file.scenario.system().controllers()[0].design();
    assert_eq!((design.c_max(), design.b_max()), (6.0, 11.0), "the header's constants");
    assert!(file.warnings().is_empty(), "{:?}", file.warnings());
    let result = simulate(&file.scenario).unwrap();
    assert!(result.metrics.divergence.is_none());
    assert!(result.metrics.converged, "{:?}", result.metrics.tail_error);
}

#[test]
fn the_ring_example_runs_and_converges() {
    let (text, file) = example("ring-of-ten.toml");
    assert!(text.starts_with("# Ten pendulums on a ring"), "a comment header says what it shows");
    let network = file.scenario.system().network();
    assert_eq!(network.len(), 10);
    assert_eq!(network.edge_count(), 20);
    for i in 0..10 {
        let mut expected = vec![((i + 9) % 10) as u32, ((i + 1) % 10) as u32];
        let mut got = network.neighbours(i).to_vec();
        expected.sort_unstable();
        got.sort_unstable();
        assert_eq!(got, expected, "p{} reads its two ring neighbours", i + 1);
    }
    let windows = file.scenario.schedule().windows();
    assert_eq!(windows.len(), 6);
    assert!(windows.iter().any(|w| w.channels == [0, 3, 6]));
    assert!(windows.iter().any(|w| w.channels == [1, 4]));
    let result = simulate(&file.scenario).unwrap();
    assert!(result.metrics.divergence.is_none());
    assert!(result.metrics.converged, "{:?}", result.metrics.tail_error);
    assert_eq!(result.metrics.mse.len(), 10);
}

/// The per-kind examples on the paper's plant load, run, and deliver what their kind defines.
#[test]
fn anomaly_kind_examples_deliver_their_definitions() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/examples");
    let run = |name: &str| {
        let file = resilient_scenario::load_file(dir.join(format!("kind-{name}.toml"))).unwrap();
        let result = resilient_simulation::simulate(&file.scenario).unwrap();
        assert!(result.metrics.divergence.is_none(), "{name}");
        result
    };
    let inside = |t: f64| (2.3..3.5 - 1e-9).contains(&t);
    let column = |result: &resilient_simulation::SimulationResult, name: &str| result.trajectory.column(name).unwrap();
    let bias = run("bias");
    let (t, x31, r31, x32, r32) = (
        column(&bias, "t"),
        column(&bias, "x3_1"),
        column(&bias, "r3_1"),
        column(&bias, "x3_2"),
        column(&bias, "r3_2"),
    );
    for k in 0..t.len() {
        let (d1, d2) = if inside(t[k]) { (0.5, -0.2) } else { (0.0, 0.0) };
        assert!((r31[k] - x31[k] - d1).abs() < 1e-12 && (r32[k] - x32[k] - d2).abs() < 1e-12, "bias at {}", t[k]);
    }
    let scale = run("scale");
    let (t, x21, r21) = (column(&scale, "t"), column(&scale, "x2_1"), column(&scale, "r2_1"));
    for k in 0..t.len() {
        let gain = if inside(t[k]) { 1.5 } else { 1.0 };
        assert!((r21[k] - gain * x21[k]).abs() < 1e-12, "scale at {}", t[k]);
    }
    let hold = run("hold");
    let (t, x11, r11) = (column(&hold, "t"), column(&hold, "x1_1"), column(&hold, "r1_1"));
    let start = t.iter().position(|&s| (s - 2.3).abs() < 1e-9).unwrap();
    for k in 0..t.len() {
        let expected = if inside(t[k]) { x11[start] } else { x11[k] };
        assert!((r11[k] - expected).abs() < 1e-12, "hold at {}", t[k]);
    }
    for name in ["drop", "ramp", "noise", "mixed"] {
        let result = run(name);
        assert!(result.trajectory.rows().all(|row| row.iter().all(|v| v.is_finite())));
    }
}
