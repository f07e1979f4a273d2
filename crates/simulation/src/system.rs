//! The delay differential system as an integrator sees it.

use crate::history::History;

/// A system `y' = f(t, y, past)` whose right-hand side may read the recorded past of some components.
///
/// The integrators call [`rhs`](Self::rhs) only at times where `f` is smooth in `t` on the current step: the driver
/// ends every step on a breakpoint and tells the system about the new segment between steps.
pub trait DelaySystem {
    /// Per-evaluation scratch memory, created once per run (or per thread).
    type Scratch;

    /// Dimension of `y`.
    fn dimension(&self) -> usize;

    /// Indices of the components of `y` whose past the right-hand side reads, in history-slot order.
    fn recorded_components(&self) -> &[usize];

    /// Fresh scratch memory.
    fn scratch(&self) -> Self::Scratch;

    /// The longest step an integrator may take on the current segment: a stage at `t + c·h` reads the past at
    /// `t + c·h − τ`, which must lie in a completed step, so `h ≤ τ` for every delay read now. Default: unlimited.
    fn max_step(&self) -> f64 {
        f64::INFINITY
    }

    /// Writes `f(t, y, past)` into `dydt`. Must not allocate.
    fn rhs(&self, t: f64, y: &[f64], past: &History, scratch: &mut Self::Scratch, dydt: &mut [f64]);
}
