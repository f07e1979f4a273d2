//! The paper's case as files (`scenarios/paper/*.toml`) gives the same trajectories as the built-in native scenarios.

use std::path::PathBuf;

use resilient_cases::PaperScenario;
use resilient_scenario::load_file;
use resilient_simulation::simulate;

fn paper_file(scenario: PaperScenario) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/paper")
        .join(format!("{}.toml", scenario.short_name()))
}

#[test]
fn every_paper_file_reproduces_the_builtin_trajectory() {
    for scenario in PaperScenario::ALL {
        let file = load_file(paper_file(scenario)).unwrap_or_else(|e| panic!("{e}"));
        let native = scenario.scenario();
        assert_eq!(file.scenario.description(), native.description());
        assert_eq!(file.scenario.settings(), native.settings(), "{scenario}");
        assert_eq!(file.scenario.schedule().windows().len(), native.schedule().windows().len());
        assert!(file.warnings().is_empty(), "{scenario}: {:?}", file.warnings());

        let from_file = simulate(&file.scenario).unwrap();
        let builtin = simulate(&native).unwrap();
        assert_eq!(from_file.trajectory.columns(), builtin.trajectory.columns());
        assert_eq!(from_file.trajectory.len(), builtin.trajectory.len(), "{scenario}");
        assert!(builtin.trajectory.len() > 100);
        let mut worst = 0.0f64;
        for (a, b) in from_file.trajectory.rows().zip(builtin.trajectory.rows()) {
            for (x, y) in a.iter().zip(b) {
                worst = worst.max((x - y).abs() / y.abs().max(1.0));
            }
        }
        // The requirement is 1e-12; the files write the native model's operations in its order, so the
        // trajectories agree to the last bit (what the README claims).
        assert_eq!(worst, 0.0, "{scenario}: trajectories differ by {worst:e} (relative to max(1, |x|))");
        assert_eq!(from_file.metrics.mse, builtin.metrics.mse, "{scenario}");
        assert_eq!(from_file.metrics.divergence, builtin.metrics.divergence, "{scenario}");
        assert_eq!(from_file.metrics.converged, builtin.metrics.converged, "{scenario}");
        assert_eq!(from_file.statistics, builtin.statistics, "{scenario}");
    }
}
