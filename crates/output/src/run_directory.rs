//! A run directory: what `resilient simulate --out DIR` writes, and what `resilient paper` writes for each of its
//! runs, by one code path. `trajectory.csv` (streamed), `summary.json`, and `manifest.json` last, each atomically;
//! `resilient plot` reads such a directory back.

use std::path::Path;

use resilient_simulation::{Scenario, SimulationResult};

use crate::atomic::{OutputError, prepare_directory, write_atomic, write_atomic_with};
use crate::manifest::{
    MANIFEST_JSON, Manifest, ScenarioSource, remove_previous_outputs, scenario_settings, schedule_seeds,
};
use crate::summary::RunSummary;
use crate::table::write_trajectory_csv;

/// The trajectory's file in a run directory.
pub const TRAJECTORY_CSV: &str = "trajectory.csv";
/// The summary's file in a run directory.
pub const SUMMARY_JSON: &str = "summary.json";

/// One run and what it came from, ready to be written as a run directory.
#[derive(Debug, Clone, Copy)]
pub struct RunDirectory<'a> {
    /// The scenario that ran.
    pub scenario: &'a Scenario,
    /// What it produced.
    pub result: &'a SimulationResult,
    /// Where the scenario came from.
    pub source: &'a ScenarioSource,
    /// The command that repeats the run (`resilient simulate paper:bounded-duration --omega one`).
    pub command: &'a str,
}

impl RunDirectory<'_> {
    /// The run's summary (what `summary.json` holds).
    pub fn summary(&self) -> RunSummary {
        RunSummary::new(self.scenario, self.result, self.command.to_string())
    }

    /// Writes the run into `dir`: creates it (a non-empty one needs `force`, and then loses the outputs its earlier
    /// manifest lists), writes the trajectory and the summary, then the manifest. Returns the files written.
    pub fn write(&self, dir: &Path, force: bool) -> Result<[&'static str; 3], OutputError> {
        prepare_directory(dir, force)?;
        remove_previous_outputs(dir)?;
        write_atomic_with(&dir.join(TRAJECTORY_CSV), |out| write_trajectory_csv(&self.result.trajectory, out))?;
        write_atomic(&dir.join(SUMMARY_JSON), self.summary().to_json().as_bytes())?;
        let mut manifest =
            Manifest::new(self.command.to_string(), vec![self.source.clone()], scenario_settings(self.scenario));
        manifest.seeds = schedule_seeds(self.scenario);
        manifest.outputs = vec![TRAJECTORY_CSV.into(), SUMMARY_JSON.into()];
        write_atomic(&dir.join(MANIFEST_JSON), manifest.to_json().as_bytes())?;
        Ok([TRAJECTORY_CSV, SUMMARY_JSON, MANIFEST_JSON])
    }
}
