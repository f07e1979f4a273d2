//! Run metrics (docs/model.md §6): MSE of the first states, convergence, divergence.

/// Where and why a run diverged (docs/model.md §5): the first time any |x| exceeded the threshold or any value became
/// non-finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    /// The time in seconds.
    pub time: f64,
    /// The offending signal: `x3_1`, `theta2_5`, `lambda1`, `u4`, … or `step size` when the adaptive integrator's
    /// step collapsed (then `value` is the step size). When values became non-finite, the plant state that escaped:
    /// of those non-finite, the one largest at the last finite state.
    pub state: String,
    /// Its value when finite (above the threshold), `None` when it became NaN or infinite.
    pub value: Option<f64>,
    /// When a value became non-finite: the plant state largest in magnitude at the last finite state, and its
    /// value (usually the subsystem that blew up and took the others with it through an interconnection).
    pub largest: Option<(String, f64)>,
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.value {
            Some(step) if self.state == "step size" => {
                write!(f, "diverged at t = {:.4} s (the adaptive step size collapsed to {step:.1e} s", self.time)?;
                if let Some((state, value)) = &self.largest {
                    write!(f, "; largest state: {state} = {value:.3e}")?;
                }
                write!(f, ")")
            }
            Some(v) => write!(f, "diverged at t = {:.4} s ({} = {:.3e})", self.time, self.state, v),
            None => match &self.largest {
                Some((state, value)) if *state == self.state => write!(
                    f,
                    "diverged at t = {:.4} s ({state} escaped: {value:.3e} at the last finite state, then non-finite)",
                    self.time
                ),
                Some((state, value)) => write!(
                    f,
                    "diverged at t = {:.4} s ({} became non-finite; largest state just before: {state} = {value:.3e})",
                    self.time, self.state
                ),
                None => write!(f, "diverged at t = {:.4} s ({} became non-finite)", self.time, self.state),
            },
        }
    }
}

/// The metrics of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// MSE_i: the mean of x_i1(t_k)² over the grid `t_k = k·δ` (docs/model.md §6), up to the divergence time if any.
    pub mse: Vec<f64>,
    /// Σ_k |z_ik| at the end of the run (the horizon, or the last finite state before divergence).
    pub final_error: Vec<f64>,
    /// `max_{t ∈ [T − window, T]} Σ_k |z_ik|` per subsystem; `None` when the run diverged before the window.
    pub tail_error: Option<Vec<f64>>,
    /// Not diverged and every tail error below the tolerance.
    pub converged: bool,
    /// The divergence, if any.
    pub divergence: Option<Divergence>,
    /// The largest |x_ik| seen at the step ends.
    pub max_abs_state: f64,
    /// Number of points of the metric grid used.
    pub metric_points: usize,
}
