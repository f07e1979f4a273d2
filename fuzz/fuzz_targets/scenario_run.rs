//! Scenario files that load are run for a short while: every output is finite, or the run reports divergence (or
//! refuses its settings with a message). The horizon is cut to 0.05 s and large scenarios are skipped, to keep each
//! input fast.
#![no_main]

use libfuzzer_sys::fuzz_target;
use resilient_simulation::{IntegratorChoice, simulate};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(file) = resilient_scenario::load_str(text, "fuzz.toml") else { return };
    let mut scenario = file.scenario;
    if scenario.system.network().len() > 16 || scenario.schedule.windows().len() > 64 {
        return;
    }
    if scenario.system.closed_loop_dimension() > 2000 {
        return;
    }
    scenario.settings.horizon = scenario.settings.horizon.min(0.05);
    scenario.settings.sample_interval = scenario.settings.sample_interval.max(1e-3);
    scenario.settings.metric_interval = scenario.settings.metric_interval.max(1e-3);
    scenario.settings.convergence_window = scenario.settings.convergence_window.min(scenario.settings.horizon);
    if let IntegratorChoice::Rk4 { dt } = scenario.settings.integrator
        && dt < 1e-4
    {
        return;
    }
    match simulate(&scenario) {
        Ok(result) => {
            for row in result.trajectory.rows() {
                assert!(row.iter().all(|v| v.is_finite()), "a non-finite sample was written");
            }
            assert!(result.metrics.mse.iter().all(|v| v.is_finite()));
        }
        Err(error) => assert!(!error.to_string().is_empty()),
    }
});
