//! Scenario files (work in progress).

pub mod expression;
mod suggest;
