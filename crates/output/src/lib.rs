//! What a run writes: the trajectory as CSV, the summary as JSON, written atomically (temporary file, then
//! rename) so an error or an interruption never leaves a half-written file.

mod atomic;
mod summary;
mod table;

pub use atomic::{OutputError, prepare_directory, write_atomic};
pub use summary::{DivergenceSummary, IntegratorSummary, RunSummary, WindowSummary};
pub use table::{format_number, trajectory_csv};
