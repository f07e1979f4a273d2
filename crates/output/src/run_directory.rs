//! A run directory: what `resilient simulate --out DIR` writes, and what `resilient paper` writes for each of its
//! runs, by one code path. `trajectory.csv` (streamed), `summary.json`, and `manifest.json` last, each atomically;
//! `resilient plot` reads such a directory back, and may draw its figures into it ([`is_run_figure`]).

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

/// The stem of the anomaly-flag figure of a run (`anomaly-flag.svg`, `anomaly-flag.png`).
pub const ANOMALY_FLAG_FIGURE: &str = "anomaly-flag";
/// The stem of a run's state figure: `states`, or `states-1`, `states-2`, … when the subsystems take several.
pub const STATES_FIGURE: &str = "states";

/// Whether `name` is a figure of a run (`anomaly-flag`, `states` or `states-K`, as `.svg` or `.png`): what
/// `resilient plot` draws, and what a new run into the same directory removes, so that no figure of an earlier run
/// sits beside the new run's data.
pub fn is_run_figure(name: &str) -> bool {
    let Some(stem) = name.strip_suffix(".svg").or_else(|| name.strip_suffix(".png")) else {
        return false;
    };
    let numbered = |k: &str| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit());
    stem == ANOMALY_FLAG_FIGURE
        || stem == STATES_FIGURE
        || stem.strip_prefix(STATES_FIGURE).and_then(|rest| rest.strip_prefix('-')).is_some_and(numbered)
}

/// Removes the run figures ([`is_run_figure`]) directly inside `dir` (none when it does not exist).
pub fn remove_run_figures(dir: &Path) -> Result<(), OutputError> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_file && entry.file_name().to_str().is_some_and(is_run_figure) {
            let path = entry.path();
            std::fs::remove_file(&path).map_err(|source| OutputError::Io { path, source })?;
        }
    }
    Ok(())
}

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
    /// manifest lists and, when it has one, the figures drawn of that run), writes the trajectory and the summary,
    /// then the manifest.
    /// Returns the files written.
    pub fn write(&self, dir: &Path, force: bool) -> Result<[&'static str; 3], OutputError> {
        prepare_directory(dir, force)?;
        // Only a directory an earlier run wrote (its manifest says so) holds figures drawn of that run.
        if remove_previous_outputs(dir)?.is_some() {
            remove_run_figures(dir)?;
        }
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

#[cfg(test)]
mod tests {
    use super::is_run_figure;

    #[test]
    fn run_figures_are_the_names_plot_draws() {
        for name in
            ["anomaly-flag.svg", "anomaly-flag.png", "states.svg", "states.png", "states-1.png", "states-12.svg"]
        {
            assert!(is_run_figure(name), "{name}");
        }
        for name in
            ["states-.png", "states-a.png", "states-1.pdf", "states", "trajectory.csv", "my-states.png", "x.png"]
        {
            assert!(!is_run_figure(name), "{name}");
        }
    }
}
