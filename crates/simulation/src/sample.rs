//! What a run shows an observer at each output sample: every subsystem's state and estimates, whatever the
//! trajectory records.

use std::ops::ControlFlow;

use crate::closed_loop::ClosedLoop;

/// One output sample of a run (on the grid `k · sample_interval`), as [`SampleObserver`]s see it.
///
/// It covers every subsystem, whatever [`crate::SimulationSettings::recorded_subsystems`] keeps in the
/// trajectory; the estimates are interpolated only when asked for.
pub struct Sample<'s> {
    time: f64,
    state: &'s [f64],
    closed_loop: &'s ClosedLoop<'s>,
    component: &'s dyn Fn(usize) -> f64,
}

impl<'s> Sample<'s> {
    pub(crate) fn new(
        time: f64,
        state: &'s [f64],
        closed_loop: &'s ClosedLoop<'s>,
        component: &'s dyn Fn(usize) -> f64,
    ) -> Self {
        Self { time, state, closed_loop, component }
    }

    /// The sample time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The plant state `x` (eq. 1) of every subsystem, blocks in network order
    /// ([`resilient_model::Network::state_offsets`]); for an observer whose
    /// [`needs_state`](SampleObserver::needs_state) is false, only the recorded subsystems and their neighbours.
    pub fn state(&self) -> &[f64] {
        self.state
    }

    /// ‖θ̂_i‖₂ of subsystem `i` (0-based), as the trajectory's `theta_norm` column computes it.
    pub fn weight_norm(&self, i: usize) -> f64 {
        self.closed_loop.weight_range(i).map(|c| (self.component)(c)).map(|w| w * w).sum::<f64>().sqrt()
    }

    /// λ̂_i of subsystem `i` (0-based).
    pub fn bounding_parameter(&self, i: usize) -> f64 {
        (self.component)(self.closed_loop.bound_index(i))
    }
}

/// Watches a run sample by sample (the observer pattern of the simulator: trajectory writers, checks, progress
/// and cancellation live outside the engine). Every sample it sees is finite and lies before a divergence.
///
/// `Send`: a large network's run, observer included, moves onto a worker of rayon's pool.
pub trait SampleObserver: Send {
    /// Called once per output sample, in time order. [`ControlFlow::Break`] stops the run there: it ends with
    /// [`SimulationError::Cancelled`](crate::SimulationError::Cancelled) (a user's interrupt, a deadline).
    fn observe(&mut self, sample: &Sample<'_>) -> ControlFlow<()>;

    /// Whether [`Sample::state`] must hold every subsystem (the default). An observer that reads only the time or
    /// the estimates says `false`, and a large network's samples then interpolate only the recorded subsystems
    /// and their neighbours.
    fn needs_state(&self) -> bool {
        true
    }
}

/// Observes nothing.
impl SampleObserver for () {
    fn observe(&mut self, _sample: &Sample<'_>) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }

    fn needs_state(&self) -> bool {
        false
    }
}
