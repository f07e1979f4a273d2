//! One run of the case study: a paper scenario under a reading, how it ended, and the command that repeats it.

use resilient_cases::PaperScenario;
use resilient_output::RunSummary;
use resilient_simulation::{Column, Overrides, Scenario, SimulationResult, Trajectory};
use resilient_text::number;

use crate::ReportError;
use crate::reading::Reading;
use crate::settings::ReportSettings;

/// A paper scenario under a reading and the report's settings.
pub fn scenario(paper: PaperScenario, reading: Reading, settings: &ReportSettings) -> Result<Scenario, ReportError> {
    let overrides = Overrides { horizon: settings.horizon, dt: settings.dt, ..reading.overrides() };
    overrides.apply(&paper.scenario()).map_err(|e| ReportError::Settings(e.to_string()))
}

/// The `resilient simulate` command that repeats one run.
pub fn simulate_command(paper: PaperScenario, reading: Reading, settings: &ReportSettings) -> String {
    let mut parts = vec!["resilient".to_string(), "simulate".into(), paper.name().into()];
    parts.extend(reading.flags().iter().map(|f| f.to_string()));
    parts.extend(settings.simulate_flags());
    parts.join(" ")
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Converged (docs/model.md §6).
    Converged,
    /// Stayed bounded without meeting the convergence test: the largest tail error Σ_k |z_ik| over `[T − 1, T]`.
    Bounded {
        /// max_i max_{t ∈ [T−1, T]} Σ_k |z_ik|.
        tail_error: f64,
    },
    /// Diverged.
    Diverged {
        /// When.
        time: f64,
        /// The signal that crossed the threshold or became non-finite.
        state: String,
        /// The largest plant state just before a value became non-finite.
        largest: Option<(String, f64)>,
    },
}

impl Outcome {
    /// True when the run did not diverge (the paper's "bounded").
    pub fn is_bounded(&self) -> bool {
        !matches!(self, Outcome::Diverged { .. })
    }

    /// `converged`, `bounded, not converged (…)`, `diverged at t = 2.921 s`.
    pub fn short_text(&self) -> String {
        match self {
            Outcome::Converged => "converged".into(),
            Outcome::Bounded { tail_error } => {
                format!("bounded, not converged (tail Σ|z| = {})", number::short(*tail_error))
            }
            Outcome::Diverged { time, .. } => format!("diverged at t = {} s", number::short(*time)),
        }
    }

    /// The subsystem that escaped first, when the run diverged and the summary says which state was largest.
    pub fn escaped_subsystem(&self) -> Option<usize> {
        let Outcome::Diverged { state, largest, .. } = self else { return None };
        let name = largest.as_ref().map_or(state.as_str(), |(s, _)| s.as_str());
        match Column::parse(name)? {
            Column::State { subsystem, .. } => Some(subsystem + 1),
            _ => None,
        }
    }
}

/// One run of the case study.
#[derive(Debug, Clone)]
pub struct PaperRun {
    /// The scenario.
    pub paper: PaperScenario,
    /// The reading.
    pub reading: Reading,
    /// The `resilient simulate` command that repeats it.
    pub command: String,
    /// The scenario as it ran (the reading's and the settings' changes applied).
    pub scenario: Scenario,
    /// What the run produced.
    pub result: SimulationResult,
    /// What it reports.
    pub summary: RunSummary,
}

impl PaperRun {
    /// Its trajectory.
    pub fn trajectory(&self) -> &Trajectory {
        &self.result.trajectory
    }

    /// How it ended.
    pub fn outcome(&self) -> Outcome {
        let s = &self.summary;
        match &s.diverged {
            Some(d) => Outcome::Diverged {
                time: d.time,
                state: d.state.clone(),
                largest: d.largest_state.clone().zip(d.largest_value),
            },
            None if s.converged => Outcome::Converged,
            None => Outcome::Bounded {
                tail_error: s.tail_error.as_ref().map_or(0.0, |e| e.iter().copied().fold(0.0, f64::max)),
            },
        }
    }

    /// MSE of x_i1 per subsystem (up to the divergence time if any).
    pub fn mse(&self) -> &[f64] {
        &self.summary.mse
    }

    /// Where the run's files go, relative to the report: `runs/default/bounded-duration`.
    pub fn directory(&self) -> String {
        format!("runs/{}/{}", self.reading.keyword(), self.paper.short_name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diverged(state: &str, largest: Option<&str>) -> Outcome {
        Outcome::Diverged { time: 2.9, state: state.into(), largest: largest.map(|s| (s.to_string(), 1e6)) }
    }

    #[test]
    fn the_escaped_subsystem_is_read_from_the_state_columns_name() {
        assert_eq!(diverged("x4_1", None).escaped_subsystem(), Some(4));
        assert_eq!(diverged("x10_2", None).escaped_subsystem(), Some(10));
        // The largest plant state wins over the signal that crossed the threshold.
        assert_eq!(diverged("u2", Some("x3_2")).escaped_subsystem(), Some(3));
        // Signals that are not plant states name no subsystem.
        assert_eq!(diverged("lambda3", None).escaped_subsystem(), None);
        assert_eq!(diverged("step size", None).escaped_subsystem(), None);
        assert_eq!(Outcome::Converged.escaped_subsystem(), None);
    }
}
