//! What a run writes: the trajectory as CSV, the summary as JSON, written atomically (temporary file, then
//! rename) so an error or an interruption never leaves a half-written file, with a [`Manifest`] beside them.

mod atomic;
mod manifest;
mod summary;
mod table;

pub use atomic::{OutputError, prepare_directory, write_atomic};
pub use manifest::{Manifest, ScenarioSource, sha256_hex};
pub use summary::{DivergenceSummary, IntegratorSummary, RunSummary, WindowSummary};
pub use table::{format_number, trajectory_csv};
