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
    let network = file.scenario.system.network();
    assert_eq!(network.order(0), 3);
    assert_eq!(network.max_order(), 3);
    assert_eq!(file.scenario.schedule.windows().len(), 4);
    assert!((file.scenario.schedule.resting_times()[0] - 2.6).abs() < 1e-12);
    let design = file.scenario.system.controllers()[0].design();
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
    let network = file.scenario.system.network();
    assert_eq!(network.len(), 10);
    assert_eq!(network.edge_count(), 20);
    for i in 0..10 {
        let mut expected = vec![((i + 9) % 10) as u32, ((i + 1) % 10) as u32];
        let mut got = network.neighbours(i).to_vec();
        expected.sort_unstable();
        got.sort_unstable();
        assert_eq!(got, expected, "p{} reads its two ring neighbours", i + 1);
    }
    let windows = file.scenario.schedule.windows();
    assert_eq!(windows.len(), 6);
    assert!(windows.iter().any(|w| w.channels == [0, 3, 6]));
    assert!(windows.iter().any(|w| w.channels == [1, 4]));
    let result = simulate(&file.scenario).unwrap();
    assert!(result.metrics.divergence.is_none());
    assert!(result.metrics.converged, "{:?}", result.metrics.tail_error);
    assert_eq!(result.metrics.mse.len(), 10);
}
