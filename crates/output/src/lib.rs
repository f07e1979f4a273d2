//! What a run writes: the trajectory as CSV, the summary as JSON, written atomically (temporary file, then
//! rename) so an error or an interruption never leaves a half-written file, with a [`Manifest`] beside them.

mod atomic;
mod manifest;
mod run_directory;
mod summary;
mod table;

pub use atomic::{
    OutputError, check_directory, check_file_destination, prepare_directory, prepare_directory_for,
    remove_stale_temporaries, remove_temporaries, write_atomic, write_atomic_with,
};
pub use manifest::{
    MANIFEST_JSON, Manifest, ScenarioSource, remove_previous_outputs, scenario_settings, schedule_seeds, sha256_hex,
};
pub use run_directory::{
    ANOMALY_FLAG_FIGURE, RunDirectory, STATES_FIGURE, SUMMARY_JSON, TRAJECTORY_CSV, is_run_figure, remove_run_figures,
};
pub use summary::{DivergenceSummary, IntegratorSummary, RunSummary, WindowSummary};
pub use table::{trajectory_csv, write_trajectory_csv};
