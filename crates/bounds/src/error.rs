//! Why the bounds could not be computed.

use resilient_simulation::SimulationError;

/// Why the bounds could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BoundsError {
    /// An input is out of range; `field` is its name as in the JSON report (`theta_bar`, `vartheta`, `L_alpha`, `box`, …).
    #[error("`{field}` {message}")]
    Input {
        /// The input.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// An intermediate constant does not fit in f64 (inputs near 10^300).
    #[error("{quantity} = {value} is not a finite number; the inputs are too large for f64")]
    NotRepresentable {
        /// The constant (`w1`, `rho1`, …).
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
    /// A gradient is not finite somewhere in the box, so the box admits no Lipschitz constant.
    #[error(
        "{constant} of subsystem {subsystem}: the gradient is not finite at {point:?} inside the box; state a smaller \
         box or give the constant"
    )]
    NonFiniteGradient {
        /// `L_alpha`, `L_beta`, `L_pi` or `L_Omega`.
        constant: &'static str,
        /// 1-based subsystem number.
        subsystem: usize,
        /// Where.
        point: Vec<f64>,
    },
    /// A run needed for the box or for the checks could not be carried out.
    #[error("the {run} run failed: {source}")]
    Simulation {
        /// `baseline` or `anomalous`.
        run: &'static str,
        /// Why.
        source: SimulationError,
    },
}

/// Shorthand for an input error.
pub(crate) fn input(field: impl Into<String>, message: impl Into<String>) -> BoundsError {
    BoundsError::Input { field: field.into(), message: message.into() }
}
