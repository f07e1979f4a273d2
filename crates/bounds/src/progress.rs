//! What an analysis reports while it runs, for a progress bar on large networks: its stages (the baseline run, the
//! Lipschitz estimates, the anomalous run) and how far each has got. The Lipschitz estimates and the run under the
//! anomaly need only the box, so they run at once: their reports interleave, each naming its stage.

use std::fmt;

/// A stage of [`analyse_reporting`](crate::analyse_reporting).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnalysisStage {
    /// The scenario without anomaly, which gives the default box and θ̄, λ̄; measured in ms of simulated time.
    BaselineRun,
    /// The Lipschitz constants L_α, L_β, L_π, L_Ω (eq. 21–24), sampled per subsystem; measured in subsystems.
    LipschitzEstimates,
    /// The scenario itself, to check the assumptions along it; measured in ms of simulated time.
    AnomalousRun,
}

impl fmt::Display for AnalysisStage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            AnalysisStage::BaselineRun => "baseline run",
            AnalysisStage::LipschitzEstimates => "Lipschitz estimates",
            AnalysisStage::AnomalousRun => "run under the anomaly",
        })
    }
}

impl AnalysisStage {
    /// The unit its progress counts: `ms simulated` or `subsystems`.
    pub fn unit(self) -> &'static str {
        match self {
            AnalysisStage::BaselineRun | AnalysisStage::AnomalousRun => "ms simulated",
            AnalysisStage::LipschitzEstimates => "subsystems",
        }
    }
}

/// Receives an analysis's progress. Called from the analysis's worker threads (hence `Sync`), for two stages at
/// once where they overlap.
pub trait AnalysisProgress: Sync {
    /// `stage` begins, with `total` units of work ([`AnalysisStage::unit`]).
    fn begin(&self, stage: AnalysisStage, total: u64);
    /// `done` of `stage`'s units are done (never decreasing within a stage, which has begun).
    fn update(&self, stage: AnalysisStage, done: u64);
}

/// No progress reports.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl AnalysisProgress for Silent {
    fn begin(&self, _: AnalysisStage, _: u64) {}
    fn update(&self, _: AnalysisStage, _: u64) {}
}
