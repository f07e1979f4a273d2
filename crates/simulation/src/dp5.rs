//! Adaptive Dormand–Prince 5(4) with error control, first-same-as-last stages and its own 4th-order continuous
//! extension (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5–6, the coefficients of `DOPRI5`).
//!
//! Written by hand (see `docs/dependencies.md`): a delay system needs the history to be the integrator's own dense
//! output, exact steps onto breakpoints and a step never longer than the smallest active delay (a stage at
//! `t + c·h` reads the past at `t + c·h − τ`, which must be a completed step). The continuous extension of every step
//! is appended to the [`History`] in power form (degree 4, five coefficients per component).

use crate::history::{History, MAX_COEFFICIENTS};
use crate::integrator::{IntegrationError, Integrator, IntegratorStatistics, StepOutcome};
use crate::stage_arithmetic::StageArithmetic;
use crate::system::DelaySystem;

mod switching;
pub use switching::{Mode, SwitchedDp5, ZENO_EVENTS, ZENO_STEP_FACTOR};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Step-size controller constants (Hairer's `DOPRI5` defaults with a PI controller, β = 0.04).
const SAFETY: f64 = 0.9;
const FACTOR_MIN: f64 = 0.2;
const FACTOR_MAX: f64 = 10.0;
const BETA: f64 = 0.04;

/// Adaptive Dormand–Prince 5(4).
#[derive(Debug, Clone)]
pub struct Dp5 {
    rtol: f64,
    atol: f64,
    min_step: f64,
    t: f64,
    t_previous: f64,
    stop: f64,
    h: f64,
    previous_error: f64,
    rejected_last: bool,
    y: Vec<f64>,
    y_new: Vec<f64>,
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    /// Power-form coefficients of the last step's continuous extension, `5 × dimension`, coefficient-major:
    /// coefficient `j` of component `i` at `j · dimension + i`, so that the loop that computes them runs on vector
    /// instructions (component-major, its stores had a stride of five).
    dense: Vec<f64>,
    recorded: Vec<usize>,
    statistics: IntegratorStatistics,
    /// The compilation of the step's passes over the state (baseline or AVX, bit-identical results).
    arithmetic: StageArithmetic,
}

impl Dp5 {
    /// An integrator with tolerances `rtol`, `atol` recording `recorded` (buffers sized by [`Integrator::reset`]),
    /// that gives up ([`IntegrationError::StepSizeTooSmall`]) when the error control asks for a step below `min_step`.
    pub fn new(rtol: f64, atol: f64, min_step: f64, recorded: &[usize]) -> Self {
        Self {
            rtol,
            atol,
            min_step,
            t: 0.0,
            t_previous: 0.0,
            stop: f64::INFINITY,
            h: 0.0,
            previous_error: 1e-4,
            rejected_last: false,
            y: Vec::new(),
            y_new: Vec::new(),
            k: std::array::from_fn(|_| Vec::new()),
            stage: Vec::new(),
            dense: Vec::new(),
            recorded: recorded.to_vec(),
            statistics: IntegratorStatistics::default(),
            arithmetic: StageArithmetic::detect(),
        }
    }

    /// The state dimension the continuous extension was sized for (from `dense` itself, which stays while the
    /// switched integrator has `y` taken out).
    #[inline]
    fn dimension(&self) -> usize {
        self.dense.len() / 5
    }

    /// The continuous extension's five rows of coefficients (`dense`), each of the dimension's length.
    #[inline]
    fn rows(&self) -> [&[f64]; 5] {
        let n = self.dimension();
        let (c0, rest) = self.dense.split_at(n);
        let (c1, rest) = rest.split_at(n);
        let (c2, rest) = rest.split_at(n);
        let (c3, rest) = rest.split_at(n);
        [c0, c1, c2, c3, &rest[..n]]
    }

    /// The step size the next step will try.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Hairer's initial step heuristic from the derivative at the current point.
    fn initial_step<S: DelaySystem>(&mut self, system: &S, history: &History, scratch: &mut S::Scratch) -> f64 {
        let n = self.y.len().max(1) as f64;
        let scale = |v: f64| self.atol + self.rtol * v.abs();
        let d0 = (self.y.iter().map(|v| (v / scale(*v)).powi(2)).sum::<f64>() / n).sqrt();
        let d1 = (self.y.iter().zip(&self.k[0]).map(|(v, f)| (f / scale(*v)).powi(2)).sum::<f64>() / n).sqrt();
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        h0 = h0.min(system.max_step()).min(self.stop - self.t).max(1e-12);
        // One explicit Euler step to estimate the second derivative.
        for i in 0..self.y.len() {
            self.stage[i] = self.y[i] + h0 * self.k[0][i];
        }
        let (first, rest) = self.k.split_at_mut(1);
        system.rhs((self.t + h0).min(self.stop), &self.stage, history, scratch, &mut rest[0]);
        self.statistics.rhs_evaluations += 1;
        let d2 = (self
            .y
            .iter()
            .zip(first[0].iter().zip(&rest[0]))
            .map(|(v, (f0, f1))| ((f1 - f0) / scale(*v)).powi(2))
            .sum::<f64>()
            / n)
            .sqrt()
            / h0;
        let largest = d1.max(d2);
        let h1 = if largest <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / largest).powf(0.2) };
        (100.0 * h0).min(h1).min(system.max_step())
    }
}

impl Integrator for Dp5 {
    fn reset(&mut self, t: f64, y: Vec<f64>) {
        let n = y.len();
        self.t = t;
        self.t_previous = t;
        self.y_new = y.clone();
        self.y = y;
        for buffer in self.k.iter_mut().chain([&mut self.stage]) {
            buffer.clear();
            buffer.resize(n, 0.0);
        }
        self.dense.clear();
        self.dense.resize(5 * n, 0.0);
        self.h = 0.0;
        self.previous_error = 1e-4;
        self.rejected_last = false;
        self.statistics = IntegratorStatistics::default();
    }

    fn restart<S: DelaySystem>(&mut self, system: &S, history: &History, scratch: &mut S::Scratch) {
        system.rhs(self.t, &self.y, history, scratch, &mut self.k[0]);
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
        if self.h <= 0.0 {
            self.h = self.initial_step(system, history, scratch);
        }
        let n = self.y.len();
        let t = self.t;
        let minimum = (16.0 * f64::EPSILON * t.abs().max(1.0)).max(self.min_step);
        loop {
            let mut h = self.h.min(system.max_step());
            let remaining = self.stop - t;
            // Land exactly on the stop time; avoid leaving a sliver behind.
            let last = h >= remaining * (1.0 - 1e-9) || remaining - h < 0.01 * h;
            if last {
                h = remaining;
            }
            // A landing step may be short; only a step the error control asked for counts as collapsed.
            if (!last && h < minimum) || h <= 0.0 || !h.is_finite() {
                return Err(IntegrationError::StepSizeTooSmall { time: t, step: h });
            }
            let t_end = if last { self.stop } else { t + h };
            let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
            // Every buffer sliced to `n` (the stage arithmetic's passes take their length from their output).
            let (k1, k2, k3, k4) = (&mut k1[..n], &mut k2[..n], &mut k3[..n], &mut k4[..n]);
            let (k5, k6, k7) = (&mut k5[..n], &mut k6[..n], &mut k7[..n]);
            let y = &self.y[..n];
            let stage = &mut self.stage[..n];
            let arithmetic = self.arithmetic;
            arithmetic.scaled_sum(stage, y, h * A21, k1);
            system.rhs(t + C2 * h, stage, history, scratch, k2);
            arithmetic.stage(stage, y, h, &[A31, A32], [k1, k2]);
            system.rhs(t + C3 * h, stage, history, scratch, k3);
            arithmetic.stage(stage, y, h, &[A41, A42, A43], [k1, k2, k3]);
            system.rhs(t + C4 * h, stage, history, scratch, k4);
            arithmetic.stage(stage, y, h, &[A51, A52, A53, A54], [k1, k2, k3, k4]);
            system.rhs(t + C5 * h, stage, history, scratch, k5);
            arithmetic.stage(stage, y, h, &[A61, A62, A63, A64, A65], [k1, k2, k3, k4, k5]);
            system.rhs(t_end, stage, history, scratch, k6);
            let y_new = &mut self.y_new[..n];
            arithmetic.stage(y_new, y, h, &[A71, A73, A74, A75, A76], [k1, k3, k4, k5, k6]);
            system.rhs(t_end, y_new, history, scratch, k7);
            self.statistics.rhs_evaluations += 6;
            // The scaled errors component by component (into `stage`, which is free until the next step), then
            // their squares summed in order.
            let errors = [E1, E3, E4, E5, E6, E7];
            arithmetic.scaled_errors(stage, y, y_new, h, &errors, [k1, k3, k4, k5, k6, k7], self.atol, self.rtol);
            let mut sum = 0.0;
            for &scaled in stage.iter() {
                sum += scaled * scaled;
            }
            let error = (sum / n.max(1) as f64).sqrt();
            if !error.is_finite() {
                // A non-finite stage: retry smaller, and once the step cannot shrink further accept the non-finite
                // state so the driver reports the divergence where it happens.
                if h > 10.0 * minimum {
                    self.h = 0.1 * h;
                    self.statistics.rejected_steps += 1;
                    self.rejected_last = true;
                    continue;
                }
            } else if error > 1.0 {
                let factor = (SAFETY * error.powf(-0.2)).max(FACTOR_MIN);
                self.h = h * factor;
                self.statistics.rejected_steps += 1;
                self.rejected_last = true;
                continue;
            }
            // Accepted: PI step-size control (Hairer's DOPRI5).
            let error = if error.is_finite() { error.max(1e-10) } else { 1.0 };
            let exponent = 0.2 - 0.75 * BETA;
            let mut factor = SAFETY * error.powf(-exponent) * self.previous_error.powf(BETA);
            factor = factor.clamp(FACTOR_MIN, if self.rejected_last { 1.0 } else { FACTOR_MAX });
            self.previous_error = error;
            self.rejected_last = false;
            if !last {
                self.h = h * factor;
            } else {
                // Keep the controller's proposal for the next segment rather than the clipped landing step.
                self.h = (h * factor).max(self.h.min(h * FACTOR_MAX));
            }
            // Dense output in power form: y(θ) = c0 + c1 θ + c2 θ² + c3 θ³ + c4 θ⁴.
            let dense = &mut self.dense[..5 * n];
            let (c0, rest) = dense.split_at_mut(n);
            let (c1, rest) = rest.split_at_mut(n);
            let (c2, rest) = rest.split_at_mut(n);
            let (c3, c4) = rest.split_at_mut(n);
            let extension = [D1, D3, D4, D5, D6, D7];
            arithmetic.continuous_extension(
                [&mut *c0, &mut *c1, &mut *c2, &mut *c3, &mut *c4],
                y,
                y_new,
                h,
                &extension,
                [k1, k3, k4, k5, k6, k7],
            );
            let recorded = &self.recorded;
            let rows = [&*c0, &*c1, &*c2, &*c3, &*c4];
            history.push_segment(t, h, |coefficients| {
                for (c, &component) in coefficients.chunks_exact_mut(5).zip(recorded) {
                    for (value, row) in c.iter_mut().zip(rows) {
                        *value = row[component];
                    }
                }
            });
            history.prune(t);
            std::mem::swap(&mut self.y, &mut self.y_new);
            self.k.swap(0, 6);
            self.t_previous = t;
            self.t = t_end;
            self.statistics.steps += 1;
            return Ok(if last { StepOutcome::StopReached } else { StepOutcome::Internal });
        }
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
        &self.k[0]
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        for (i, value) in out.iter_mut().enumerate() {
            *value = self.interpolate_component(t, i);
        }
    }

    fn interpolate_component(&self, t: f64, i: usize) -> f64 {
        let h = self.t - self.t_previous;
        if h <= 0.0 || t >= self.t {
            return self.y[i];
        }
        if t <= self.t_previous {
            return self.dense[i];
        }
        let theta = (t - self.t_previous) / h;
        let c = self.extension_coefficients(i);
        c[0] + theta * (c[1] + theta * (c[2] + theta * (c[3] + theta * c[4])))
    }

    fn interpolate_each(&self, t: f64, components: impl Iterator<Item = usize>, mut write: impl FnMut(usize, f64)) {
        let h = self.t - self.t_previous;
        if h <= 0.0 || t >= self.t {
            components.for_each(|i| write(i, self.y[i]));
        } else if t <= self.t_previous {
            components.for_each(|i| write(i, self.dense[i]));
        } else {
            let theta = (t - self.t_previous) / h;
            let rows = self.rows();
            for i in components {
                let c = rows.map(|row| row[i]);
                write(i, c[0] + theta * (c[1] + theta * (c[2] + theta * (c[3] + theta * c[4]))));
            }
        }
    }

    #[inline(always)]
    fn extension_coefficients(&self, i: usize) -> [f64; MAX_COEFFICIENTS] {
        let n = self.dimension();
        let c = &self.dense[i..=i + 4 * n];
        [c[0], c[n], c[2 * n], c[3 * n], c[4 * n]]
    }

    fn statistics(&self) -> IntegratorStatistics {
        self.statistics
    }

    fn history_coefficients(&self) -> usize {
        5
    }
}
