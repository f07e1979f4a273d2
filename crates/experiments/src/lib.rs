//! Experiments on the closed loop: what researchers do with the method.
//!
//! * [`variation`] — changing a scenario's anomaly schedule (durations, resting times, delays, channels, number of
//!   windows, start), always through a validated [`AnomalySchedule`](resilient_anomaly::AnomalySchedule);
//! * [`threshold`] — the empirical resilience thresholds of docs/model.md §6 by bracketing and bisection, beside a theorem's
//!   bound ([`TheoremBound`](resilient_bounds::TheoremBound)) and their ratio, the conservativeness of the theorem;
//! * [`threshold_request`] — a search as the interfaces name it (`vary`, `window`), beside the theorem's bound;
//! * [`sweep`] — grids and seeded random sampling over schedule parameters, run in parallel with rayon,
//!   deterministic whatever the thread count, split into shards and merged back byte for byte;
//! * [`map`] — resilience maps over two parameters, as a table and an SVG/PNG heat map with the theorem bounds.

pub mod map;
pub mod readings;
pub mod sweep;
pub mod threshold;
pub mod threshold_request;
pub mod variation;

pub use resilient_anomaly::{ScheduleParameter, Target};
pub use resilient_bounds::{Theorem, TheoremBound};
pub use threshold::{
    BRACKETING_DIVERGENCE_THRESHOLD, BRACKETING_PEAK_FACTOR, BRACKETING_RTOL, BenignFailure, Comparison, MethodReport,
    Probe, Search, SearchMethod, SearchRange, SearchSettings, ThresholdError, ThresholdOutcome, ThresholdProblem,
    ThresholdReport, bracket_and_bisect, confirm_bracket,
};
pub use variation::{ScheduleChange, VariationError};
