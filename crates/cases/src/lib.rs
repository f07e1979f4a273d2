//! Built-in scenarios.
//!
//! * [`pendulum`] — the paper's pendulum subsystem as native Rust dynamics, with exact gradients;
//! * [`paper`] — the case study of Section V: four coupled pendulums and the five scenarios of docs/model.md §8, and
//!   what the paper reports of them: the MSE values of its Tables I–II ([`PaperTable`]), its figure numbers and
//!   captions ([`PaperFigures`]), its words for each outcome;
//! * [`networks`] — generated rings, grids and random graphs of pendulums, for scale.

pub mod networks;
pub mod paper;
pub mod pendulum;

pub use paper::{BUILTIN_SCENARIOS, PaperFigure, PaperFigures, PaperScenario, PaperTable};

use resilient_simulation::Scenario;

/// A built-in scenario by name: `paper:…` (Section V) or `network:…` (generated, see [`networks`]).
pub fn builtin(name: &str) -> Option<Result<Scenario, String>> {
    if let Some(scenario) = PaperScenario::from_name(name) {
        return Some(Ok(scenario.scenario()));
    }
    name.strip_prefix("network:").map(|rest| networks::NetworkSpec::parse(rest).map(|spec| spec.scenario()))
}
