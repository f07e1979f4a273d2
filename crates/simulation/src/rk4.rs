//! Classical fixed-step Runge–Kutta 4 with exact landing on breakpoints and a cubic Hermite history.
//!
//! Steps end on the grid `k·dt` (computed as `k·dt`, never by repeated addition) or on the stop time, whichever is
//! first, so a breakpoint off the grid costs one short step. The derivative at the end of a step is evaluated with
//! the step's own right-hand side and serves both as the next step's first stage (first-same-as-last) and as the
//! end slope of the step's Hermite history segment; after a breakpoint the driver's
//! [`restart`](Integrator::restart) re-evaluates it with the new right-hand side. So the history holds the exact
//! one-sided slopes on both sides of a breakpoint and stays 4th-order accurate across it.

use crate::history::{History, hermite, hermite_coefficients};
use crate::integrator::{IntegrationError, Integrator, IntegratorStatistics, StepOutcome};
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
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    stage: Vec<f64>,
    recorded: Vec<usize>,
    statistics: IntegratorStatistics,
}

impl Rk4 {
    /// An integrator of step `dt` for systems of dimension `dimension` recording `recorded`.
    pub fn new(dt: f64, dimension: usize, recorded: &[usize]) -> Self {
        let zeros = vec![0.0; dimension];
        Self {
            dt,
            t: 0.0,
            t_previous: 0.0,
            stop: f64::INFINITY,
            y: zeros.clone(),
            y_previous: zeros.clone(),
            f: zeros.clone(),
            f_previous: zeros.clone(),
            k2: zeros.clone(),
            k3: zeros.clone(),
            k4: zeros.clone(),
            stage: zeros,
            recorded: recorded.to_vec(),
            statistics: IntegratorStatistics::default(),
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

fn axpy(out: &mut [f64], y: &[f64], a: f64, k: &[f64]) {
    for ((o, y), k) in out.iter_mut().zip(y).zip(k) {
        *o = y + a * k;
    }
}

impl Integrator for Rk4 {
    fn reset(&mut self, t: f64, y: &[f64]) {
        self.t = t;
        self.t_previous = t;
        self.y.copy_from_slice(y);
        self.y_previous.copy_from_slice(y);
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
        let half = 0.5 * h;
        axpy(&mut self.stage, &self.y, half, &self.f);
        system.rhs(t + half, &self.stage, history, scratch, &mut self.k2);
        axpy(&mut self.stage, &self.y, half, &self.k2);
        system.rhs(t + half, &self.stage, history, scratch, &mut self.k3);
        axpy(&mut self.stage, &self.y, h, &self.k3);
        system.rhs(t_next, &self.stage, history, scratch, &mut self.k4);
        std::mem::swap(&mut self.y, &mut self.y_previous);
        std::mem::swap(&mut self.f, &mut self.f_previous);
        let sixth = h / 6.0;
        for i in 0..self.y.len() {
            self.y[i] =
                self.y_previous[i] + sixth * (self.f_previous[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        system.rhs(t_next, &self.y, history, scratch, &mut self.f);
        self.statistics.rhs_evaluations += 4;
        self.statistics.steps += 1;
        let (y0, y1, f0, f1, recorded) = (&self.y_previous, &self.y, &self.f_previous, &self.f, &self.recorded);
        history.push_segment(t, h, |coefficients| {
            for (c, &component) in coefficients.chunks_exact_mut(4).zip(recorded) {
                c.copy_from_slice(&hermite_coefficients(y0[component], y1[component], f0[component], f1[component], h));
            }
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

    fn statistics(&self) -> IntegratorStatistics {
        self.statistics
    }

    fn history_coefficients(&self) -> usize {
        4
    }
}
