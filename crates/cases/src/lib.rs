//! Built-in scenarios.
//!
//! * [`pendulum`] — the paper's pendulum subsystem as native Rust dynamics, with exact gradients;
//! * [`paper`] — the case study of Section V: four coupled pendulums and the five scenarios of SPEC §8, and the
//!   MSE values the paper reports.

pub mod paper;
pub mod pendulum;

pub use paper::{BUILTIN_SCENARIOS, PaperScenario, builtin};
