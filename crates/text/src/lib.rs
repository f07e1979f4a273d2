//! How `resilient` writes numbers, durations, counts and lists, and how a value relates to its symbol.
//!
//! Every command, report and figure writes text through this crate, so one quantity reads the same everywhere:
//!
//! * [`number`] — the number styles: [`number::exact`] (the shortest text that reads back as the same `f64`, for
//!   tables and files), [`number::short`] (4 significant digits, `3.2e-4`), [`number::significant`] (4 significant
//!   digits with their zeros, `3.200e-4`, for aligned columns), [`number::paper`] (as the paper prints them,
//!   `7.31 × 10^164`), [`number::magnitude`] (`12.50`, `≈ 2.88 × 10^411`, for values that may leave `f64`),
//!   [`number::ratio`] and [`number::percent`];
//! * [`duration`] — elapsed times (`40 ms`, `45.0 s`, `3 min 20 s`) and byte counts;
//! * [`list`] — counts with their noun in the singular or plural, numbered items, `1–3` ranges;
//! * [`listing`] — per-subsystem listings of a text report, shortened for a large network;
//! * [`Relation`] — whether a value is stated exactly (`=`) or approximately (`≈`), so that no caller inspects text;
//! * [`suggest`] — "did you mean": the closest valid word to a typo;
//! * [`table`] — tables described once (columns of typed cells) and rendered as CSV and as Markdown;
//! * [`title`] — a scenario's name in a figure's title.

pub mod duration;
pub mod list;
pub mod listing;
pub mod number;
mod relation;
pub mod suggest;
pub mod table;
pub mod title;

pub use relation::{Relation, Stated};
