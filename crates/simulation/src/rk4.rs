//! Classical fixed-step Runge–Kutta 4 with exact landing on breakpoints and a cubic Hermite history.
//!
//! Steps end on the grid `k·dt` (computed as `k·dt`, never by repeated addition) or on the stop time, whichever is
//! first, so a breakpoint off the grid costs one short step. The derivative at the end of a step is evaluated with
//! the step's own right-hand side and serves both as the next step's first stage (first-same-as-last) and as the
//! end slope of the step's Hermite history segment; after a breakpoint the driver's
//! [`restart`](Integrator::restart) re-evaluates it with the new right-hand side. So the history holds the exact
//! one-sided slopes on both sides of a breakpoint and stays 4th-order accurate across it.

use crate::history::{History, MAX_COEFFICIENTS, hermite, hermite_coefficients};
use crate::integrator::{IntegrationError, Integrator, IntegratorStatistics, StepOutcome};
use crate::parallel::{combine, for_each_item, in_parallel};
use crate::stage_arithmetic::StageArithmetic;
use crate::system::DelaySystem;

/// Classical RK4 with step `dt` and recorded components `recorded` (the system's).
#[derive(Debug, Clone)]
pub struct Rk4 {
    dt: f64,
    t: f64,
    t_previous: f64,
    stop: f64,
    y: Vec<f64>,
    y_previous: Vec<f64>,
    f: Vec<f64>,
    f_previous: Vec<f64>,
    /// The stage derivative being evaluated (k2, then k3, then k4).
    k: Vec<f64>,
    stage: Vec<f64>,
    recorded: Vec<usize>,
    statistics: IntegratorStatistics,
    /// The compilation of the stage combinations (baseline or AVX, bit-identical results).
    arithmetic: StageArithmetic,
}

impl Rk4 {
    /// An integrator of step `dt` recording `recorded`; its buffers are sized by [`Integrator::reset`].
    pub fn new(dt: f64, recorded: &[usize]) -> Self {
        Self {
            dt,
            t: 0.0,
            t_previous: 0.0,
            stop: f64::INFINITY,
            y: Vec::new(),
            y_previous: Vec::new(),
            f: Vec::new(),
            f_previous: Vec::new(),
            k: Vec::new(),
            stage: Vec::new(),
            recorded: recorded.to_vec(),
            statistics: IntegratorStatistics::default(),
            arithmetic: StageArithmetic::detect(),
        }
    }

    /// The step size.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The end of the next step: the next grid point `k·dt` after `t`, or the stop time if it comes first.
    /// A grid point within `1e-9·dt` of `t` or of the stop time is merged with it.
    fn next_stop(&self) -> f64 {
        let tolerance = 1e-9 * self.dt;
        let mut k = (self.t / self.dt).floor() + 1.0;
        let mut grid = k * self.dt;
        if grid - self.t <= tolerance {
            k += 1.0;
            grid = k * self.dt;
        }
        if grid >= self.stop - tolerance { self.stop } else { grid }
    }
}

impl Integrator for Rk4 {
    fn reset(&mut self, t: f64, y: Vec<f64>) {
        let n = y.len();
        self.t = t;
        self.t_previous = t;
        self.y_previous = y.clone();
        self.y = y;
        for buffer in [&mut self.f, &mut self.f_previous, &mut self.k, &mut self.stage] {
            buffer.clear();
            buffer.resize(n, 0.0);
        }
        self.statistics = IntegratorStatistics::default();
    }

    fn restart<S: DelaySystem>(&mut self, system: &S, history: &History, scratch: &mut S::Scratch) {
        system.rhs(self.t, &self.y, history, scratch, &mut self.f);
        self.statistics.rhs_evaluations += 1;
    }

    fn set_stop_time(&mut self, stop: f64) {
        self.stop = stop;
    }

    fn step<S: DelaySystem>(
        &mut self,
        system: &S,
        history: &mut History,
        scratch: &mut S::Scratch,
    ) -> Result<StepOutcome, IntegrationError> {
        let t = self.t;
        let t_next = self.next_stop();
        let h = t_next - t;
        if h <= 0.0 || !h.is_finite() {
            return Err(IntegrationError::StepSizeTooSmall { time: t, step: h });
        }
        // Six state-sized buffers in all (memory at 10⁵ subsystems): the new state accumulates in `y` while
        // `y_previous`, `f_previous` hold the step's start for the stages and the Hermite history.
        let half = 0.5 * h;
        let (third, sixth) = (h / 3.0, h / 6.0);
        let n = self.y.len();
        std::mem::swap(&mut self.y, &mut self.y_previous);
        std::mem::swap(&mut self.f, &mut self.f_previous);
        let parallel = in_parallel(n);
        let (y0, k1) = (&self.y_previous[..n], &self.f_previous[..n]);
        let arithmetic = self.arithmetic;
        combine(parallel, &mut self.stage, &mut self.y, y0, k1, |stage, y, y0, k1| {
            arithmetic.two_sums(stage, y, y0, k1, half, sixth)
        });
        system.rhs(t + half, &self.stage, history, scratch, &mut self.k);
        combine(parallel, &mut self.stage, &mut self.y, y0, &self.k, |stage, y, y0, k| {
            arithmetic.accumulate_and_stage(stage, y, y0, k, half, third)
        });
        system.rhs(t + half, &self.stage, history, scratch, &mut self.k);
        combine(parallel, &mut self.stage, &mut self.y, y0, &self.k, |stage, y, y0, k| {
            arithmetic.accumulate_and_stage(stage, y, y0, k, h, third)
        });
        system.rhs(t_next, &self.stage, history, scratch, &mut self.k);
        combine(parallel, &mut self.stage, &mut self.y, y0, &self.k, |_, y, _, k| arithmetic.accumulate(y, k, sixth));
        system.rhs(t_next, &self.y, history, scratch, &mut self.f);
        self.statistics.rhs_evaluations += 4;
        self.statistics.steps += 1;
        let (y0, y1, f0, f1, recorded) = (&self.y_previous, &self.y, &self.f_previous, &self.f, &self.recorded);
        history.push_segment(t, h, |coefficients| {
            for_each_item(coefficients, 4, recorded, |coefficients, recorded| {
                for (c, &component) in coefficients.chunks_exact_mut(4).zip(recorded) {
                    let (y0, y1, f0, f1) = (y0[component], y1[component], f0[component], f1[component]);
                    c.copy_from_slice(&hermite_coefficients(y0, y1, f0, f1, h));
                }
            })
        });
        // Keep what the samples of this step still read (down to t − τ), not only what the next step reads.
        history.prune(t);
        self.t_previous = t;
        self.t = t_next;
        Ok(if t_next >= self.stop { StepOutcome::StopReached } else { StepOutcome::Internal })
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn previous_time(&self) -> f64 {
        self.t_previous
    }

    fn state(&self) -> &[f64] {
        &self.y
    }

    fn derivative(&self) -> &[f64] {
        &self.f
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        let h = self.t - self.t_previous;
        if h <= 0.0 || t >= self.t {
            out.copy_from_slice(&self.y);
            return;
        }
        if t <= self.t_previous {
            out.copy_from_slice(&self.y_previous);
            return;
        }
        let theta = (t - self.t_previous) / h;
        for i in 0..out.len() {
            out[i] = hermite(self.y_previous[i], self.y[i], self.f_previous[i], self.f[i], h, theta);
        }
    }

    fn interpolate_component(&self, t: f64, i: usize) -> f64 {
        let h = self.t - self.t_previous;
        if h <= 0.0 || t >= self.t {
            return self.y[i];
        }
        if t <= self.t_previous {
            return self.y_previous[i];
        }
        hermite(self.y_previous[i], self.y[i], self.f_previous[i], self.f[i], h, (t - self.t_previous) / h)
    }

    fn interpolate_each(&self, t: f64, components: impl Iterator<Item = usize>, mut write: impl FnMut(usize, f64)) {
        let h = self.t - self.t_previous;
        if h <= 0.0 || t >= self.t {
            components.for_each(|i| write(i, self.y[i]));
        } else if t <= self.t_previous {
            components.for_each(|i| write(i, self.y_previous[i]));
        } else {
            let theta = (t - self.t_previous) / h;
            for i in components {
                write(i, hermite(self.y_previous[i], self.y[i], self.f_previous[i], self.f[i], h, theta));
            }
        }
    }

    fn extension_coefficients(&self, i: usize) -> [f64; MAX_COEFFICIENTS] {
        let h = self.t - self.t_previous;
        let [c0, c1, c2, c3] = hermite_coefficients(self.y_previous[i], self.y[i], self.f_previous[i], self.f[i], h);
        [c0, c1, c2, c3, 0.0]
    }

    fn statistics(&self) -> IntegratorStatistics {
        self.statistics
    }

    fn history_coefficients(&self) -> usize {
        4
    }
}
