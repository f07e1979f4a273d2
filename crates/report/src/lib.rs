//! The paper, reproduced: the case study of Section V run end to end, drawn as the paper's figures, set
//! beside its Tables I–II, bounded by its Theorems 1–2, probed by empirical thresholds, and judged claim by claim.
//!
//! * [`reading`] — the readings of the paper's open choices (Ω = ‖x‖₂, 1, ‖x‖₁; replayed measurements or the whole
//!   controller);
//! * [`evidence`] — [`Evidence::gather`]: the five scenarios under every reading, the bounds of Theorems 1–2
//!   ([`resilient_bounds::analyse`]) and the threshold searches ([`resilient_experiments::ThresholdProblem`]),
//!   each stage in parallel (rayon); it knows nothing of the claims;
//! * [`claims`] — `claims(&evidence)`: the paper's claims and our verdicts with their evidence;
//! * [`paper`] — [`PaperReport::build`]: the evidence, then the claims checked against it;
//! * [`figures`] — the anomaly flag J(t) (Figs. 4, 6, 8, 10) and the state trajectories (Figs. 5, 7, 9, 11) of any
//!   run, windows shaded by kind, divergences marked;
//! * [`run_figures`] — the figures of any `resilient simulate --out` directory (`resilient plot`);
//! * [`layout`] — where each file goes and which figures are drawn;
//! * [`tables`] — each table described once and rendered to CSV and Markdown;
//! * [`prose`], [`discussion`] — the report's sentences, computed from the evidence;
//! * [`contents`] — what `report.md` and `report.html` say, as one [`document::Document`];
//! * [`document`] — one document model rendered as Markdown and as a self-contained HTML page;
//! * [`report_json`], [`provenance`] — `report.json`, the commit and the stages' wall times;
//! * [`files`] — [`write_report`]: every file of the report, atomically.
//!
//! ```no_run
//! use resilient_report::{PaperReport, ReportSettings, write_report};
//!
//! let settings = ReportSettings::default();
//! let report = PaperReport::build(&settings, &|line| eprintln!("{line}")).unwrap();
//! let written = write_report(&report, "paper-report".as_ref(), false, &|line| eprintln!("{line}")).unwrap();
//! println!("{} files in {:.1} s", written.files.len(), written.total_seconds);
//! ```

pub mod claims;
pub mod contents;
pub mod discussion;
pub mod document;
pub mod evidence;
pub mod figures;
pub mod files;
pub mod layout;
pub mod paper;
pub mod prose;
pub mod provenance;
pub mod reading;
pub mod reading_space;
pub mod report_json;
pub mod run;
pub mod run_figures;
pub mod section_v;
pub mod settings;
pub mod tables;
pub mod thresholds;

pub use claims::{Claim, ClaimCheck, Verdict};
pub use evidence::Evidence;
pub use files::{Written, prepare_report_directory, write_report};
pub use paper::PaperReport;
pub use reading::Reading;
pub use run::PaperRun;
pub use run_figures::plot_run_directory;
pub use settings::ReportSettings;
pub use thresholds::THRESHOLD_SEARCHES;

/// Why the report (or a run's figures) cannot be produced.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A setting is out of range.
    #[error("{0}")]
    Settings(String),
    /// A run could not be carried out.
    #[error("simulating {0}")]
    Simulation(String),
    /// An input file is missing or malformed.
    #[error("{0}")]
    Input(String),
    /// A figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] resilient_plot::PlotError),
    /// A file could not be written.
    #[error(transparent)]
    Output(#[from] resilient_output::OutputError),
}
