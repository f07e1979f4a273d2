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

    /// Number of switching surfaces σ_k(t, y) = 0 across which the right-hand side jumps (a robust law that
    /// switches on z_in = 0, docs/model.md §3). On each, `f` depends on a switching factor s_k ∈ [−1, 1]: affinely,
    /// and only through the components [`switched_components`](Self::switched_components). Default: none.
    fn switching_surfaces(&self) -> usize {
        0
    }

    /// The components of `dydt` that the switching factor of surface `surface` enters.
    fn switched_components(&self, surface: usize) -> &[usize] {
        let _ = surface;
        &[]
    }

    /// The switching argument σ_k(t, y) of surface `surface` (its sign is the sign of the mode the law takes).
    fn switching_argument(
        &self,
        surface: usize,
        t: f64,
        y: &[f64],
        past: &History,
        scratch: &mut Self::Scratch,
    ) -> f64 {
        let _ = (surface, t, y, past, scratch);
        0.0
    }

    /// The delay τ when surface `surface`'s argument at `t` is a replayed past value (the controller reads its
    /// own measurements of `t − τ`, eq. 25, 27): its law then reproduces the switching of `t − τ`. Default: never.
    fn switching_delay(&self, surface: usize, t: f64) -> Option<f64> {
        let _ = (surface, t);
        None
    }

    /// Holds the switching factor of surface `surface` at `switching` in the evaluations with `scratch`
    /// (`None`: the law's own value at the evaluated point).
    fn hold_switching(&self, scratch: &mut Self::Scratch, surface: usize, switching: Option<f64>) {
        let _ = (scratch, surface, switching);
    }
}
