//! `SubsystemDynamics::plant_terms` (one call for α_i, β_i and η_i, which the right-hand side makes for a subsystem
//! that nothing attacked reaches) against the three methods it replaces, bit for bit: for the native pendulums of
//! the paper and of a generated network (every coupling and uncertainty of Section V) and for every file-defined
//! subsystem of the shipped scenarios (orders 1, 2 and 3, expressions in `t`), at states spread over ±6.

use std::path::PathBuf;

use resilient::cases::PaperScenario;
use resilient::cases::networks::NetworkSpec;
use resilient::simulation::Scenario;

fn files() -> Vec<(String, Scenario)> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut found = Vec::new();
    for folder in ["paper", "examples"] {
        let mut paths: Vec<PathBuf> =
            std::fs::read_dir(root.join(folder)).unwrap().map(|entry| entry.unwrap().path()).collect();
        paths.sort();
        for path in paths.into_iter().filter(|p| p.extension().is_some_and(|e| e == "toml")) {
            let scenario = resilient::scenario::load_file(&path).unwrap().scenario;
            found.push((path.display().to_string(), scenario));
        }
    }
    found
}

#[test]
fn plant_terms_are_the_three_methods_bit_for_bit() {
    let mut cases: Vec<(String, Scenario)> =
        PaperScenario::ALL.iter().map(|s| (format!("{s:?}"), s.scenario())).collect();
    let ring = NetworkSpec::parse("ring:12").unwrap().scenario();
    cases.push(("network:ring:12".into(), ring));
    let files = files();
    assert!(files.len() >= 15, "the paper's five files and the examples");
    cases.extend(files);
    let mut checked = 0;
    for (name, scenario) in &cases {
        let network = scenario.system().network();
        let dimension = network.state_dimension();
        for sample in 0..200 {
            let x: Vec<f64> = (0..dimension).map(|c| 6.0 * ((sample * 31 + c * 17) as f64 * 0.618).sin()).collect();
            let t = 0.05 * sample as f64;
            for i in 0..network.len() {
                let offsets = network.state_offsets();
                let state = &x[offsets[i]..offsets[i + 1]];
                let neighbours = network.neighbour_states(&x, i);
                let dynamics = network.subsystem(i);
                let terms = dynamics.plant_terms(state, &neighbours, t);
                let separate = [
                    dynamics.nominal_dynamics(state),
                    dynamics.interconnection(&neighbours),
                    dynamics.model_uncertainty(state, t),
                ];
                let together = [terms.nominal, terms.interconnection, terms.uncertainty];
                assert_eq!(together.map(f64::to_bits), separate.map(f64::to_bits), "{name}, subsystem {i}, {x:?}");
                checked += 1;
            }
        }
    }
    assert!(checked > 10_000, "{checked} evaluations");
}
