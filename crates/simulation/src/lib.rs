//! Closed-loop simulation of interconnected systems under network anomalies (docs/model.md §5–6).
//!
//! * [`Scenario`] — a [`ClosedLoopSystem`] (network + one adaptive controller per subsystem + initial state), an
//!   anomaly schedule and [`SimulationSettings`];
//! * [`simulate`] — runs it: segment by segment between the schedule's breakpoints, with an [`Integrator`]
//!   ([`Rk4`] or the adaptive [`Dp5`]) that lands exactly on each one and records its continuous extension into the [`History`] that
//!   replay reads; samples the outputs on a uniform grid independent of the step; computes the [`Metrics`] of
//!   docs/model.md §6 and stops with a [`Divergence`] when a state blows up;
//! * [`ClosedLoop`] — the closed-loop right-hand side (eq. 1, 13, 17 under eq. 25, 27) as a [`DelaySystem`].

mod builder;
mod closed_loop;
mod divergence;
mod dp5;
mod history;
mod integrator;
mod layout;
mod metrics;
mod override_words;
mod overrides;
mod parallel;
mod rk4;
mod sample;
mod sampling;
mod scenario;
mod settings;
mod simulator;
mod stage_arithmetic;
mod system;
mod trajectory;
mod uniform_order;

pub use builder::{BuildError, ScenarioBuilder, Subsystem, Window};
pub use closed_loop::{ClosedLoop, ClosedLoopScratch, PARALLEL_GRAIN, PARALLEL_MIN_SUBSYSTEMS};
pub use divergence::Divergence;
pub use dp5::{Dp5, Mode, SwitchedDp5};
pub use history::{History, MAX_COEFFICIENTS, hermite, hermite_coefficients};
pub use integrator::{IntegrationError, Integrator, IntegratorStatistics, StepOutcome};
pub use layout::{Column, TrajectoryLayout};
pub use metrics::Metrics;
pub use override_words::{OverrideWords, WordError};
pub use overrides::{IntegratorKind, Override, OverrideError, Overrides};
pub use parallel::PARALLEL_MIN_COMPONENTS;
pub use rk4::Rk4;
pub use sample::{Sample, SampleObserver};
pub use scenario::{ClosedLoopSystem, Scenario, ScenarioError, ScenarioParameters};
pub use settings::{
    DEFAULT_MAX_MEMORY_BYTES, IntegratorChoice, MAX_SAMPLES, MAX_STEPS, Setting, SettingError, SimulationSettings,
};
pub use simulator::{EvaluationLimit, SimulationError, SimulationResult, simulate, simulate_observed, simulate_within};
pub use system::DelaySystem;
pub use trajectory::Trajectory;
