//! Test support: a search range and an outcome oracle in place of runs, for the search and the confirmation tests.

use super::{Probe, SearchRange};

/// The range `[low, high]` without reasons.
pub(super) fn range(low: f64, high: f64) -> SearchRange {
    SearchRange { low, high, low_reason: String::new(), high_reason: String::new() }
}

/// An `evaluate` closure whose runs converge where `converged` says.
pub(super) fn oracle(converged: impl Fn(f64) -> bool) -> impl FnMut(&[f64]) -> Result<Vec<Probe>, ()> {
    move |values| {
        Ok(values
            .iter()
            .map(|&value| Probe {
                value,
                converged: converged(value),
                diverged_at: None,
                tail_error: None,
                handed_over: false,
            })
            .collect())
    }
}
