//! Empirical resilience thresholds (docs/model.md §6): the largest anomaly duration (starts kept), the smallest resting time
//! (later windows shifted), the largest replay delay or the strongest magnitude for which the closed loop still
//! converges, found by bracketing and bisection, beside the theorem's bound.
//!
//! The search walks from the benign end of the range (short windows, long rests, small delays) towards the
//! stressful end: a scan at the bracketing resolution (run in parallel), then bisection between the last scanned
//! point that converges and the first that fails, down to the tolerance. When a scanned point beyond the first
//! failure converges again, the outcome is not monotone in the parameter; the report says so and gives the first
//! failure.
//!
//! * [`ThresholdProblem`] (`problem`) — which parameter of which windows, the runs;
//! * `range` and `magnitude` — the searched range, its hard limits and what sets each end (a magnitude search starts
//!   at the targeted kinds' harmless magnitude, from their [descriptors](resilient_anomaly::MagnitudeDescriptor));
//! * [`bracket_and_bisect`] (`search`) — the scan and the bisection;
//! * [`confirm_bracket`] (`confirm`) — with [`SearchMethod::Dp5Bracket`], the scan and the bisection run with DP5 and
//!   the final bracket is confirmed (and repaired where needed) with the scenario's own integrator, so the reported
//!   threshold always lies between a converging and a failing run of that integrator;
//! * `report` — [`ThresholdReport`] as text and JSON.

mod confirm;
mod magnitude;
#[cfg(test)]
mod oracle;
mod problem;
mod range;
mod report;
mod search;

pub use confirm::Confirmation;

use resilient_simulation::{SimulationError, SimulationResult};
use serde::Serialize;

use crate::variation::VariationError;
use resilient_anomaly::{ScheduleParameter, Target};
use resilient_bounds::TheoremBound;

pub use confirm::confirm_bracket;
pub use problem::{
    BRACKETING_DIVERGENCE_THRESHOLD, BRACKETING_PEAK_FACTOR, BRACKETING_RTOL, HANDOVER_AT_START, HANDOVER_SHARE,
    ThresholdProblem,
};
pub use search::bracket_and_bisect;

/// Why a threshold search cannot be carried out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ThresholdError {
    /// The parameter cannot be searched (only duration, resting and delay can).
    #[error("a threshold can be searched for `duration`, `resting` or `delay`, not `{0}`")]
    Parameter(&'static str),
    /// A search setting is out of range.
    #[error("{field} {message}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The schedule cannot be changed as asked.
    #[error(transparent)]
    Variation(#[from] VariationError),
    /// A run could not be carried out.
    #[error("the run at {symbol} = {value}: {source}")]
    Simulation {
        /// The parameter's symbol.
        symbol: &'static str,
        /// The parameter value of the run.
        value: f64,
        /// What went wrong.
        source: SimulationError,
    },
}

/// How to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchSettings {
    /// Bisect until the bracket is at most this wide (seconds; default 1e-3).
    pub tolerance: f64,
    /// Number of points of the bracketing scan, ends included (default 32).
    pub points: usize,
    /// Lower end of the searched range (default: see [`ThresholdProblem::range`]).
    pub minimum: Option<f64>,
    /// Upper end of the searched range.
    pub maximum: Option<f64>,
    /// Which integrator brackets the threshold (default: [`SearchMethod::dp5_bracket`]).
    pub method: SearchMethod,
}

impl Default for SearchSettings {
    fn default() -> Self {
        Self { tolerance: 1e-3, points: 32, minimum: None, maximum: None, method: SearchMethod::default() }
    }
}

/// Which integrator runs the scan and the bisection of a search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SearchMethod {
    /// Every run with the scenario's own integrator (for the paper's scenarios RK4 at dt = 1e-3).
    Direct,
    /// The scan and the bisection with DP5 at these tolerances (a run counts as diverged at
    /// |x| > [`BRACKETING_DIVERGENCE_THRESHOLD`], or [`BRACKETING_PEAK_FACTOR`] times the largest |x| of the scenario's
    /// run without anomaly where that is larger), then both ends of the final bracket run again with
    /// the scenario's own integrator; where it disagrees, the bracket is widened and bisected again with that
    /// integrator until a converging and a failing run of it lie within the tolerance ([`confirm_bracket`]). A
    /// scenario that DP5 cannot run or that already runs DP5 is searched directly.
    Dp5Bracket {
        /// DP5's relative tolerance.
        rtol: f64,
        /// DP5's absolute tolerance.
        atol: f64,
        /// The share of the deciding RK4's evaluations to the same time a DP5 run may use before it is stopped and
        /// the value run with RK4 instead (default [`HANDOVER_SHARE`]).
        handover_share: f64,
        /// The evaluations a DP5 run may use before the share applies (default [`HANDOVER_AT_START`]).
        handover_at_start: f64,
    },
}

/// DP5 bracketing ([`SearchMethod::dp5_bracket`]): the same guarantee as [`SearchMethod::Direct`], a converging and
/// a failing run of the scenario's own integrator within the tolerance, at a fraction of the cost (1.5–9× faster on
/// the shipped scenarios; README, "Empirical thresholds").
impl Default for SearchMethod {
    fn default() -> Self {
        Self::dp5_bracket()
    }
}

impl SearchMethod {
    /// DP5 bracketing at [`BRACKETING_RTOL`] and DP5's default absolute tolerance (1e-10), handing over as
    /// [`HANDOVER_SHARE`] and [`HANDOVER_AT_START`] say.
    pub const fn dp5_bracket() -> Self {
        Self::dp5_bracket_at(BRACKETING_RTOL)
    }

    /// DP5 bracketing at relative tolerance `rtol` (the rest as [`dp5_bracket`](Self::dp5_bracket)).
    pub const fn dp5_bracket_at(rtol: f64) -> Self {
        match resilient_simulation::IntegratorChoice::dp5() {
            resilient_simulation::IntegratorChoice::Dp5 { atol, .. } => SearchMethod::Dp5Bracket {
                rtol,
                atol,
                handover_share: HANDOVER_SHARE,
                handover_at_start: HANDOVER_AT_START,
            },
            resilient_simulation::IntegratorChoice::Rk4 { .. } => SearchMethod::Direct,
        }
    }

    /// The method named `keyword` (`direct`, or `dp5` bracketing at relative tolerance `rtol`, checked with the
    /// other settings by [`SearchSettings::validate`]); any other keyword is a [`ThresholdError::Setting`] of
    /// `bracket`.
    pub fn from_keyword(keyword: &str, rtol: f64) -> Result<Self, ThresholdError> {
        match keyword {
            "direct" => Ok(SearchMethod::Direct),
            "dp5" => Ok(Self::dp5_bracket_at(rtol)),
            other => Err(ThresholdError::Setting {
                field: "bracket",
                message: format!("must be direct or dp5, got `{other}`"),
            }),
        }
    }

    /// `direct` or `dp5`: the keyword of `--bracket`.
    pub fn keyword(&self) -> &'static str {
        match self {
            SearchMethod::Direct => "direct",
            SearchMethod::Dp5Bracket { .. } => "dp5",
        }
    }
}

/// How a search was carried out: which integrator bracketed the threshold and which one decided it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodReport {
    /// `direct` (every run with the scenario's integrator) or `dp5_bracket`.
    pub kind: &'static str,
    /// The integrator of the scan and the bisection (`DP5 rtol 1e-08, atol 1e-10`, `RK4 dt = 0.001 s`).
    pub bracketing: String,
    /// The integrator that decides the reported threshold: the scenario's own.
    pub deciding: String,
    /// Runs of the deciding integrator (all of them for a direct search): the confirming runs and the handed-over ones.
    pub deciding_runs: usize,
    /// Values of the scan and the bisection that DP5 found too expensive ([`HANDOVER_SHARE`]) and handed to the
    /// deciding integrator, which ran them instead.
    #[serde(skip_serializing_if = "is_zero")]
    pub handed_over: usize,
    /// Ends of the bracket whose confirming run is a handed-over run (not run again).
    #[serde(skip_serializing_if = "is_zero")]
    pub reused: usize,
    /// Why a DP5-bracketed search ran directly instead, when it did (DP5 refused, or the scenario runs DP5).
    pub fallback: Option<String>,
    /// The method in one sentence, as the report and the text output state it.
    pub text: String,
}

impl SearchSettings {
    /// Checks the settings before any run: tolerance finite and > 0, 2–10000 scan points, finite range ends.
    pub fn validate(&self) -> Result<(), ThresholdError> {
        range::check_settings(self)
    }

    /// A [`ThresholdError::Setting`] as a command line spells it: its field's flag, then the message
    /// (`--tol must be a finite number > 0, got 0`; `the searched range is empty: …`).
    pub fn flagged(field: &str, message: &str) -> String {
        format!("{} {message}", Self::flag(field))
    }

    /// The command-line flag of a field a [`ThresholdError::Setting`] names (`tolerance` → `--tol`).
    pub fn flag(field: &str) -> &'static str {
        match field {
            "tolerance" => "--tol",
            "points" => "--points",
            "minimum" => "--min",
            "maximum" => "--max",
            "bracket" => "--bracket",
            "bracket_rtol" => "--bracket-rtol",
            _ => "the searched range",
        }
    }
}

/// The searched range and what limits each end.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchRange {
    /// Lower end (seconds).
    pub low: f64,
    /// Upper end (seconds).
    pub high: f64,
    /// What sets the lower end.
    pub low_reason: String,
    /// What sets the upper end.
    pub high_reason: String,
}

/// One run of the search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Probe {
    /// The parameter value (seconds).
    pub value: f64,
    /// The run converged (docs/model.md §6).
    pub converged: bool,
    /// When the run diverged, the time.
    pub diverged_at: Option<f64>,
    /// `max_i max_{t ∈ [T − 1, T]} Σ_k |z_ik|`, when the run reached the convergence window.
    pub tail_error: Option<f64>,
    /// A DP5 bracketing run found too expensive ([`HANDOVER_SHARE`]): the outcome is the deciding integrator's.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub handed_over: bool,
}

impl Probe {
    /// The probe of a run at `value`.
    pub fn of(value: f64, result: &SimulationResult, handed_over: bool) -> Self {
        let metrics = &result.metrics;
        Probe {
            value,
            converged: metrics.converged,
            diverged_at: metrics.divergence.as_ref().map(|d| d.time),
            tail_error: metrics.tail_error.as_ref().map(|e| e.iter().copied().fold(0.0, f64::max)),
            handed_over,
        }
    }
}

fn is_zero(count: &usize) -> bool {
    *count == 0
}

/// What the search found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ThresholdOutcome {
    /// The threshold lies between a value where the run converges and one, at most the tolerance away, where it
    /// fails; the empirical threshold is the converging value.
    Found {
        /// The value closest to the threshold where the run converges.
        converges: f64,
        /// The value closest to the threshold where the run fails.
        fails: f64,
    },
    /// The run converges at every scanned point: no threshold in the searched range.
    NeverFails {
        /// The stressful end of the range.
        up_to: f64,
    },
    /// The run fails already at the benign end of the range: no threshold in the searched range.
    FailsEverywhere {
        /// The benign end of the range.
        at: f64,
    },
}

/// The scan, the bisection and their outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Search {
    /// The scanned points, from the benign end to the stressful end.
    pub scan: Vec<Probe>,
    /// The bisection steps, in order.
    pub bisection: Vec<Probe>,
    /// The runs of the deciding integrator that confirm (and where needed repair) a bracket found with another
    /// integrator, in order (empty for a direct search).
    pub confirmation: Vec<Probe>,
    /// What was found.
    pub outcome: ThresholdOutcome,
    /// Scanned values beyond the first failure where the run converges again (empty when the outcome is monotone
    /// over the scanned points).
    pub converges_again_at: Vec<f64>,
}

/// The empirical threshold compared with a theorem's bound: how conservative the theorem is.
///
/// In JSON every number is finite: when there is no finite ratio, `ratio_log10` is `null`, `relation` is
/// `"none"` and `note` says why in words.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The bound.
    pub bound: TheoremBound,
    /// `log10` of the conservativeness: empirical / bound for durations and delays (the largest admissible
    /// value), bound / empirical for resting times (the smallest required one). Above 0: the theorem is
    /// conservative; below 0: the run fails where the theorem guarantees resilience. `None` (`null`) when there is
    /// no finite ratio: the run converges at every resting time down to 0 (unbounded), or it fails already at the
    /// benign end (no empirical threshold to compare); [`note`](Self::note) says which.
    pub ratio_log10: Option<f64>,
    /// `=` when the threshold was found, `>` when it lies beyond the stressful end of the searched range and the
    /// ratio is only bounded below, `none` when there is no ratio.
    pub relation: &'static str,
    /// Why there is no ratio (`unbounded: …`, `no comparison: …`), when `ratio_log10` is `None`.
    pub note: Option<String>,
}

/// How the run at the benign end of the range failed, when it did (then no threshold can be found in the range).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenignFailure {
    /// The benign end's value of the parameter.
    pub value: f64,
    /// `diverged` or `not_converged` (bounded, but the tail error stays above the tolerance).
    pub outcome: &'static str,
    /// When the run diverged, the time.
    pub diverged_at: Option<f64>,
    /// `max_i max_{t ∈ [T − w, T]} Σ_k |z_ik|`, when the run reached the convergence window.
    pub tail_error: Option<f64>,
    /// The convergence tolerance the tail error is compared with.
    pub tolerance: f64,
    /// The horizon T (seconds).
    pub horizon: f64,
    /// The convergence window w (seconds).
    pub convergence_window: f64,
    /// The outcome in words.
    pub explanation: String,
    /// What to try.
    pub hint: String,
}

/// Everything a threshold search reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThresholdReport {
    /// The scenario.
    pub scenario: String,
    /// The parameter searched.
    pub parameter: ScheduleParameter,
    /// Which windows it changes.
    pub target: Target,
    /// True when larger values are more severe (the scan then runs from `range.low` up); false for resting times
    /// and scale gains below 1 (from `range.high` down).
    pub larger_is_worse: bool,
    /// What the search changes, in words.
    pub description: String,
    /// The searched range.
    pub range: SearchRange,
    /// The bisection tolerance (seconds).
    pub tolerance: f64,
    /// Which integrators bracketed and decided the threshold.
    pub method: MethodReport,
    /// The scan and the bisection.
    pub search: Search,
    /// The empirical threshold: the converging end of the final bracket (None without a threshold in range).
    pub empirical: Option<f64>,
    /// The theorem's bound and the comparison, when a bound was given.
    pub comparison: Option<Comparison>,
    /// Why there is no theorem bound to compare with, when there is none (e.g. the theorems do not bound τ).
    pub bound_note: Option<String>,
    /// How the benign end's run failed, when the search failed there already (`None` otherwise).
    pub benign_failure: Option<BenignFailure>,
    /// Number of runs.
    pub runs: usize,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
}
