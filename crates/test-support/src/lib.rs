//! What the tests of several crates share (a dev-dependency only): the independent truths they check the code
//! against, and the scaffolding they run in.
//!
//! * [`closures`] — subsystems whose α, η and β are closures, and a scalar closed loop built from one;
//! * [`controllers`] — the plain controller (no approximator, no bounding term, no adaptation);
//! * [`delay`] — the closed-form solution of x' = −x(t − τ) from a constant past;
//! * [`made_up`] — a system whose duration and resting-time thresholds are known in closed form;
//! * [`suprema`] — analytic suprema for the Lipschitz estimates;
//! * [`temp`] — temporary directories removed when dropped.

pub mod closures;
pub mod controllers;
pub mod delay;
pub mod made_up;
pub mod suprema;
pub mod temp;
