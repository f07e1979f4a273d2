//! `resilient`: the reference implementation of *Resilient distributed control for uncertain nonlinear
//! interconnected systems under network anomaly* (Wang, Li, Parisini, Zhao).
//!
//! This crate gathers the workspace's crates under one roof:
//!
//! | module | crate | what |
//! |---|---|---|
//! | [`model`] | `resilient-model` | subsystems, interconnections, the network (eq. 1–2) |
//! | [`controller`] | `resilient-controller` | backstepping design, RBF basis, Ω, adaptive laws (eq. 3–19) |
//! | [`anomaly`] | `resilient-anomaly` | anomaly windows, schedules, replay, the received-value layer (eq. 25, 27) |
//! | [`simulation`] | `resilient-simulation` | integrators, history, closed loop, metrics (docs/model.md §5–6) |
//! | [`cases`] | `resilient-cases` | the paper's four pendulums and scenarios (Section V) |
//! | [`output`] | `resilient-output` | trajectory CSV, run summaries, atomic writes |
//! | [`bounds`] | `resilient-bounds` | the resilience bounds of Theorems 1–2, Lipschitz constants over a box |
//! | [`scenario`] | `resilient-scenario` | scenario files: systems and schedules in TOML, with expressions |
//! | [`experiments`] | `resilient-experiments` | empirical thresholds, sweeps, shards, resilience maps |
//! | [`plot`] | `resilient-plot` | embedded font, colour scales, heat maps, log–log charts, SVG + PNG |
//! | [`report`] | `resilient-report` | the paper reproduced: figures, Tables I–II, bounds, thresholds, verdicts |
//!
//! Worked programs are in `crates/resilient/examples/` (`cargo run --release -p resilient --example …`):
//! `custom_subsystem` (your own dynamics, a mixed anomaly schedule, the bounds), `threshold` (how long the paper's
//! system survives, beside Theorem 1), `scenario_file` (a TOML scenario from Rust).
//!
//! [`prelude`] brings what a program usually needs into scope:
//!
//! ```
//! use resilient::prelude::*;
//!
//! let scenario = PaperScenario::Baseline.scenario().modified(|p| p.settings.horizon = 2.0).unwrap();
//! let result = simulate(&scenario).unwrap();
//! assert!(result.metrics.divergence.is_none());
//! ```

pub use resilient_anomaly as anomaly;
pub use resilient_bounds as bounds;
pub use resilient_cases as cases;
pub use resilient_controller as controller;
pub use resilient_experiments as experiments;
pub use resilient_model as model;
pub use resilient_output as output;
pub use resilient_plot as plot;
pub use resilient_report as report;
pub use resilient_scenario as scenario;
pub use resilient_simulation as simulation;

/// The names most programs use: building and running a scenario, the paper's case, the anomaly kinds, the bounds.
pub mod prelude {
    pub use resilient_anomaly::{
        AnomalyKind, Bias, ComponentValues, Hold, Noise, PacketDrop, Ramp, Replay, ReplayMode, Scale,
        ScheduleParameter, Target,
    };
    pub use resilient_bounds::{AnalysisOptions, BoundsReport, TheoremBound, analyse};
    pub use resilient_cases::PaperScenario;
    pub use resilient_controller::ControllerSettings;
    pub use resilient_model::{NeighbourStates, SubsystemDynamics};
    pub use resilient_scenario::named;
    pub use resilient_simulation::{
        IntegratorChoice, Overrides, Scenario, ScenarioBuilder, SimulationResult, Subsystem, Window, simulate,
    };
}
