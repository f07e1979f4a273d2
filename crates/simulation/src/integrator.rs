//! The stepping interface shared by the integrators (modelled on diffsol's `OdeSolverMethod`).

use crate::history::{History, MAX_COEFFICIENTS};
use crate::system::DelaySystem;

/// Why [`Integrator::step`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    /// An internal step ended before the stop time.
    Internal,
    /// The step ended exactly on the stop time.
    StopReached,
}

/// Counters of an integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IntegratorStatistics {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive integrators).
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Located crossings of a switching surface (DP5 with a switching robust law).
    pub switching_events: u64,
}

/// Why an integration could not continue.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The adaptive step size fell below what the time resolution allows.
    #[error("step size {step:e} s too small at t = {time} s")]
    StepSizeTooSmall {
        /// Time of the failure.
        time: f64,
        /// The step size.
        step: f64,
    },
    /// The switching surface of a robust law was crossed again and again at ever shorter intervals without
    /// settling into a sliding mode (docs/model.md §3).
    #[error(
        "the switching surface z_n = 0 of subsystem {surface} was crossed {count} times in a row at intervals below \
         {factor} minimum steps, ending at t = {time} s, without a sliding mode to settle into; the rk4 integrator, or \
         the regularised law smooth:ε, runs it",
        count = crate::dp5::ZENO_EVENTS,
        factor = crate::dp5::ZENO_STEP_FACTOR
    )]
    SwitchingChatter {
        /// Time of the last crossing.
        time: f64,
        /// 1-based number of the surface (of the switched subsystems, in network order).
        surface: usize,
    },
}

/// A one-step integrator that steps exactly onto a stop time and interpolates within its last step.
///
/// The driver calls [`restart`](Self::restart) after every breakpoint (the right-hand side changed), then
/// [`step`](Self::step) until it returns [`StepOutcome::StopReached`]. Each step appends its continuous extension
/// of the recorded components to the [`History`].
pub trait Integrator {
    /// Starts at `(t, y)`, taking `y` as the integrator's own state buffer (so a run of 10⁵ subsystems holds no
    /// extra copy of it); the other buffers are sized here.
    fn reset(&mut self, t: f64, y: Vec<f64>);

    /// Re-evaluates the derivative at the current point (the right-hand side changed at a breakpoint).
    fn restart<S: DelaySystem>(&mut self, system: &S, history: &History, scratch: &mut S::Scratch);

    /// Sets the time the next steps must land on exactly.
    fn set_stop_time(&mut self, stop: f64);

    /// Takes one step, appends it to `history` and prunes `history`.
    fn step<S: DelaySystem>(
        &mut self,
        system: &S,
        history: &mut History,
        scratch: &mut S::Scratch,
    ) -> Result<StepOutcome, IntegrationError>;

    /// The current time.
    fn time(&self) -> f64;

    /// The time at the start of the last step.
    fn previous_time(&self) -> f64;

    /// The current state.
    fn state(&self) -> &[f64];

    /// The derivative at the current state, as evaluated for the last step's continuous extension.
    fn derivative(&self) -> &[f64];

    /// The state at `t` within the last step, by the integrator's continuous extension; exactly the step's end
    /// points at its two ends. Valid until the next [`restart`](Self::restart) or [`step`](Self::step).
    fn interpolate(&self, t: f64, out: &mut [f64]);

    /// Component `component` of the state at `t` within the last step.
    fn interpolate_component(&self, t: f64, component: usize) -> f64;

    /// Components `components` of the state at `t` within the last step, each handed to `write` with its index:
    /// the values of [`interpolate_component`](Self::interpolate_component), the step's local coordinate computed
    /// once for all of them.
    fn interpolate_each(&self, t: f64, components: impl Iterator<Item = usize>, write: impl FnMut(usize, f64));

    /// The power-basis coefficients, lowest degree first, of component `component`'s continuous extension over the last
    /// step, in the step's local coordinate `θ = (t − previous_time)/(time − previous_time)`: the polynomial that
    /// [`interpolate_component`](Self::interpolate_component) evaluates by Horner's rule strictly inside the step
    /// (the first [`history_coefficients`](Self::history_coefficients) of them; the rest are zero).
    fn extension_coefficients(&self, component: usize) -> [f64; MAX_COEFFICIENTS];

    /// Counters so far.
    fn statistics(&self) -> IntegratorStatistics;

    /// Number of history coefficients per component this integrator writes.
    fn history_coefficients(&self) -> usize;
}

/// An extension polynomial of [`Integrator::extension_coefficients`] at `θ`, by Horner's rule over its first
/// `count` coefficients (5: degree 4; fewer: the cubic form, the zeros beyond `count` adding nothing): bit for bit
/// what the integrators' own interpolation computes inside a step.
#[inline(always)]
pub(crate) fn extension_value(c: &[f64; MAX_COEFFICIENTS], count: usize, theta: f64) -> f64 {
    if count == 5 {
        c[0] + theta * (c[1] + theta * (c[2] + theta * (c[3] + theta * c[4])))
    } else {
        c[0] + theta * (c[1] + theta * (c[2] + theta * c[3]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Dp5, Rk4};

    /// A forced oscillator, y₀' = y₁, y₁' = −y₀ + sin t: smooth, with no past read.
    struct Oscillator;

    impl DelaySystem for Oscillator {
        type Scratch = ();

        fn dimension(&self) -> usize {
            2
        }

        fn recorded_components(&self) -> &[usize] {
            &[]
        }

        fn scratch(&self) {}

        fn rhs(&self, t: f64, y: &[f64], _past: &History, _scratch: &mut (), dydt: &mut [f64]) {
            dydt[0] = y[1];
            dydt[1] = -y[0] + t.sin();
        }
    }

    /// Inside every step, the extension's coefficients evaluated by [`extension_value`] give exactly the bits of
    /// the integrator's own interpolation (what the metric grid and the samples rely on).
    fn extension_matches_interpolation<I: Integrator>(mut integrator: I) {
        let mut history = History::new(0.0, Vec::new(), integrator.history_coefficients(), 0.0, 4);
        integrator.reset(0.0, vec![1.0, 0.5]);
        integrator.restart(&Oscillator, &history, &mut ());
        integrator.set_stop_time(2.0);
        let count = integrator.history_coefficients();
        for _ in 0..5 {
            integrator.step(&Oscillator, &mut history, &mut ()).unwrap();
            let (start, end) = (integrator.previous_time(), integrator.time());
            for k in 1..10 {
                let t = start + (end - start) * k as f64 / 10.0;
                let theta = (t - start) / (end - start);
                for c in 0..2 {
                    let value = extension_value(&integrator.extension_coefficients(c), count, theta);
                    assert_eq!(value.to_bits(), integrator.interpolate_component(t, c).to_bits(), "t = {t}, c = {c}");
                }
            }
        }
    }

    #[test]
    fn rk4_extension_coefficients_reproduce_its_interpolation() {
        extension_matches_interpolation(Rk4::new(0.07, &[]));
    }

    #[test]
    fn dp5_extension_coefficients_reproduce_its_interpolation() {
        extension_matches_interpolation(Dp5::new(1e-6, 1e-9, 1e-12, &[]));
    }
}
