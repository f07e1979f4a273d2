//! Plotting helpers.
