//! The driver: segment by segment, step by step, with output sampling, metrics and divergence detection.

use std::time::Instant;

use resilient_anomaly::AnomalySchedule;

use crate::closed_loop::{ClosedLoop, ClosedLoopScratch};
use crate::dp5::Dp5;
use crate::history::History;
use crate::integrator::{IntegrationError, Integrator, IntegratorStatistics, StepOutcome};
use crate::metrics::{Divergence, Metrics};
use crate::rk4::Rk4;
use crate::sample::{Sample, SampleObserver};
use crate::scenario::{Scenario, ScenarioError};
use crate::settings::{IntegratorChoice, SettingError};
use crate::system::DelaySystem;
use crate::trajectory::Trajectory;

/// Why a run could not be carried out (a diverging run is not an error: see [`Metrics::divergence`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The scenario or its settings are invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The integrator failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// An observer stopped the run (see [`SampleObserver::observe`]).
    #[error("the run was cancelled at t = {time} s")]
    Cancelled {
        /// The last sample's time.
        time: f64,
    },
}

/// Everything a run produces.
#[derive(Debug, Clone)]
pub struct SimulationResult {
    /// The output samples on the uniform grid `k · sample_interval`.
    pub trajectory: Trajectory,
    /// MSE, convergence, divergence.
    pub metrics: Metrics,
    /// The time the run ended (the horizon, or the divergence time).
    pub end_time: f64,
    /// Integrator counters.
    pub statistics: IntegratorStatistics,
    /// Number of segments between breakpoints.
    pub segments: usize,
    /// Peak number of history segments held.
    pub history_segments: usize,
    /// Wall-clock time of the run.
    pub wall_seconds: f64,
}

/// The adaptive integrator gives up when its error control asks for a step below this fraction of the horizon
/// (1.5e-8 s for 15 s): the dynamics then change faster than any practical run can resolve, which in this project's
/// systems happens only on the way to a blow-up. The run is reported as diverged there, with the step size.
pub const MIN_STEP_FRACTION: f64 = 1e-9;

/// Runs a scenario.
pub fn simulate(scenario: &Scenario) -> Result<SimulationResult, SimulationError> {
    simulate_observed(scenario, &mut ())
}

/// Runs a scenario and shows every output sample, of every subsystem, to `observer`.
pub fn simulate_observed(
    scenario: &Scenario,
    observer: &mut dyn SampleObserver,
) -> Result<SimulationResult, SimulationError> {
    match scenario.settings().integrator {
        IntegratorChoice::Rk4 { dt } => {
            let start = Instant::now();
            let mut closed_loop = ClosedLoop::new(scenario.system(), scenario.schedule(), scenario.settings().horizon);
            let mut integrator = Rk4::new(dt, closed_loop.recorded_components());
            // Segments alive at once: the steps within τ_max (no more than the run has), plus the short steps the
            // breakpoints inside τ_max add.
            let reach = scenario.schedule().max_delay().min(scenario.settings().horizon);
            let segments =
                (reach / dt).ceil() + most_breakpoints_within(closed_loop.plan().boundaries(), reach) as f64 + 3.0;
            let width = closed_loop.recorded_components().len();
            let bytes = segments * (2 + width * integrator.history_coefficients()) as f64 * 8.0;
            let limit = scenario.settings().max_memory_bytes;
            if width > 0 && bytes > limit as f64 {
                let delay = scenario.schedule().max_delay();
                let too_large =
                    SettingError::HistoryTooLarge { delay, dt, steps: segments, components: width, bytes, limit };
                return Err(ScenarioError::Setting(too_large).into());
            }
            let capacity = segments as usize;
            let mut result = run(scenario, &mut closed_loop, &mut integrator, capacity, observer)?;
            result.wall_seconds = start.elapsed().as_secs_f64();
            Ok(result)
        }
        IntegratorChoice::Dp5 { rtol, atol } => {
            let start = Instant::now();
            let mut closed_loop = ClosedLoop::new(scenario.system(), scenario.schedule(), scenario.settings().horizon);
            let min_step = MIN_STEP_FRACTION * scenario.settings().horizon;
            let mut integrator = Dp5::new(rtol, atol, min_step, closed_loop.recorded_components());
            let mut result = run(scenario, &mut closed_loop, &mut integrator, 64, observer)?;
            result.wall_seconds = start.elapsed().as_secs_f64();
            Ok(result)
        }
    }
}

/// Runs `closed_loop` with `integrator`; `capacity` is the initial history capacity in segments.
fn run<I: Integrator>(
    scenario: &Scenario,
    closed_loop: &mut ClosedLoop<'_>,
    integrator: &mut I,
    capacity: usize,
    external: &mut dyn SampleObserver,
) -> Result<SimulationResult, SimulationError> {
    let settings = &scenario.settings();
    let horizon = settings.horizon;
    integrator.reset(0.0, closed_loop.initial_state());
    let y0 = integrator.state();
    let recorded_initial: Vec<f64> = closed_loop.recorded_components().iter().map(|&c| y0[c]).collect();
    let mut history = History::new(
        0.0,
        recorded_initial,
        integrator.history_coefficients(),
        scenario.schedule().max_delay(),
        capacity,
    );
    let mut scratch = closed_loop.scratch();
    let mut observer = Observer::new(closed_loop, scenario.schedule(), settings);
    let segment_count = closed_loop.plan().len();
    let mut peak_history = 0;
    'segments: for k in 0..segment_count {
        closed_loop.begin_segment(k, integrator.state());
        integrator.restart(&*closed_loop, &history, &mut scratch);
        integrator.set_stop_time(closed_loop.plan().end(k));
        loop {
            let outcome = match integrator.step(&*closed_loop, &mut history, &mut scratch) {
                Ok(outcome) => outcome,
                Err(IntegrationError::StepSizeTooSmall { time, step }) => {
                    observer.step_size_collapsed(&*closed_loop, integrator, &history, time, step, external);
                    break 'segments;
                }
            };
            peak_history = peak_history.max(history.len());
            let last = outcome == StepOutcome::StopReached && k + 1 == segment_count;
            if observer.after_step(&*closed_loop, integrator, &history, last, external) {
                break 'segments;
            }
            if outcome == StepOutcome::StopReached {
                break;
            }
        }
    }
    if let Some(time) = observer.cancelled_at {
        return Err(SimulationError::Cancelled { time });
    }
    let end_time = observer.divergence.as_ref().map_or(horizon, |d| d.time);
    let statistics = integrator.statistics();
    let (trajectory, metrics) = observer.finish(closed_loop, integrator);
    Ok(SimulationResult {
        trajectory,
        metrics,
        end_time,
        statistics,
        segments: segment_count,
        history_segments: peak_history,
        wall_seconds: 0.0,
    })
}

/// Samples outputs and metrics after each step and watches for divergence.
struct Observer<'s> {
    schedule: &'s AnomalySchedule,
    sample_interval: f64,
    metric_interval: f64,
    threshold: f64,
    tolerance: f64,
    window_start: f64,
    record_weights: bool,
    recorded: Vec<usize>,
    next_sample: u64,
    next_metric: u64,
    trajectory: Trajectory,
    row: Vec<f64>,
    x: Vec<f64>,
    /// θ̂_i then λ̂_i of each recorded subsystem, interpolated at a sample time.
    estimates: Vec<f64>,
    scratch: ClosedLoopScratch,
    squared_sum: Vec<f64>,
    metric_points: usize,
    tail_error: Vec<f64>,
    reached_tail: bool,
    max_abs_state: f64,
    divergence: Option<Divergence>,
    evaluation_time: Option<f64>,
    /// The sample at which an external observer stopped the run.
    cancelled_at: Option<f64>,
}

impl<'s> Observer<'s> {
    fn new(
        closed_loop: &ClosedLoop<'_>,
        schedule: &'s AnomalySchedule,
        settings: &crate::settings::SimulationSettings,
    ) -> Self {
        let network = closed_loop.system().network();
        let m = network.len();
        let recorded: Vec<usize> = settings.recorded_subsystems.clone().unwrap_or_else(|| (0..m).collect());
        let mut columns = vec!["t".to_string()];
        for &i in &recorded {
            for k in 0..network.order(i) {
                columns.push(network.state_label(i, k));
            }
        }
        for &i in &recorded {
            for k in 0..network.order(i) {
                columns.push(format!("r{}_{}", i + 1, k + 1));
            }
        }
        columns.extend(recorded.iter().map(|i| format!("u{}", i + 1)));
        columns.extend(recorded.iter().map(|i| format!("lambda{}", i + 1)));
        columns.extend(recorded.iter().map(|i| format!("theta_norm{}", i + 1)));
        columns.push("J".to_string());
        if settings.record_weights {
            for &i in &recorded {
                for k in 0..closed_loop.weight_range(i).len() {
                    columns.push(format!("theta{}_{}", i + 1, k + 1));
                }
            }
        }
        let estimate_count = recorded.iter().map(|&i| closed_loop.weight_range(i).len() + 1).sum();
        let samples = (settings.horizon / settings.sample_interval + 1e-9).floor() as usize + 1;
        let width = columns.len();
        Self {
            schedule,
            sample_interval: settings.sample_interval,
            metric_interval: settings.metric_interval,
            threshold: settings.divergence_threshold,
            tolerance: settings.convergence_tolerance,
            window_start: settings.horizon - settings.convergence_window,
            record_weights: settings.record_weights,
            recorded,
            next_sample: 0,
            next_metric: 0,
            trajectory: Trajectory::with_capacity(columns, samples),
            row: vec![0.0; width],
            estimates: vec![0.0; estimate_count],
            x: vec![0.0; closed_loop.plant_dimension()],
            scratch: closed_loop.scratch(),
            squared_sum: vec![0.0; m],
            metric_points: 0,
            tail_error: vec![0.0; m],
            reached_tail: false,
            max_abs_state: 0.0,
            divergence: None,
            evaluation_time: None,
            cancelled_at: None,
        }
    }

    /// Handles the step just taken; returns true when the run must stop (divergence).
    fn after_step<I: Integrator>(
        &mut self,
        closed_loop: &ClosedLoop<'_>,
        integrator: &I,
        history: &History,
        last: bool,
        external: &mut dyn SampleObserver,
    ) -> bool {
        let t = integrator.time();
        let t_previous = integrator.previous_time();
        let plant = closed_loop.plant_dimension();
        // Divergence: the first component above the threshold (plant) or non-finite (anything).
        let state = integrator.state();
        let mut offending = None;
        for (index, value) in state.iter().enumerate() {
            if !value.is_finite() {
                offending = Some((index, None, false));
                break;
            }
            if index < plant {
                let magnitude = value.abs();
                if magnitude > self.threshold {
                    offending = Some((index, Some(*value), false));
                    break;
                }
                self.max_abs_state = self.max_abs_state.max(magnitude);
            }
        }
        // A finite state with a non-finite derivative (e.g. exp overflowing in a coupling) makes the step's
        // continuous extension unusable too.
        if offending.is_none()
            && let Some(index) = integrator.derivative().iter().position(|v| !v.is_finite())
        {
            offending = Some((index, None, true));
        }
        let mut until = t;
        let mut include_end = last;
        if let Some((index, value, rate)) = offending {
            let label = closed_loop.component_label(index);
            let label = if rate { format!("d{label}/dt") } else { label };
            match value {
                Some(_) => {
                    // Above the threshold: locate the crossing on the continuous extension.
                    let time = crossing_time(integrator, index, t_previous, t, self.threshold);
                    let value = Some(integrator.interpolate_component(time, index));
                    self.divergence = Some(Divergence { time, state: label, value, largest: None });
                    until = time;
                    include_end = false;
                }
                None => {
                    // Non-finite at the step end: the extension is unusable, the step start is the last finite state.
                    // One overflow usually turns every coupled state non-finite within the same step, so the first
                    // non-finite index says nothing; the state named is the one that escaped: of the plant states
                    // non-finite now, the largest at the step start (the first on ties).
                    // One pass: the largest plant state at the step start overall, and among those now non-finite
                    // (a derivative-only failure, `rate`, names no state).
                    let mut largest: Option<(usize, f64)> = None;
                    let mut escaped: Option<(usize, f64)> = None;
                    for c in 0..plant {
                        let v = integrator.interpolate_component(t_previous, c);
                        let larger = |best: Option<(usize, f64)>| best.is_none_or(|(_, b)| v.abs() > b.abs());
                        if larger(largest) {
                            largest = Some((c, v));
                        }
                        if !rate && !state[c].is_finite() && larger(escaped) {
                            escaped = Some((c, v));
                        }
                    }
                    let label = escaped.map_or(label, |(c, _)| closed_loop.component_label(c));
                    let largest = largest.map(|(c, v)| (closed_loop.component_label(c), v));
                    self.divergence = Some(Divergence { time: t, state: label, value: None, largest });
                    until = t_previous;
                    include_end = true;
                }
            }
            self.evaluation_time = Some(until);
        }
        self.sample_metrics(closed_loop, integrator, until, include_end);
        if !self.sample_outputs(closed_loop, integrator, history, until, include_end, external) {
            return true;
        }
        self.divergence.is_some()
    }

    /// The integrator could not continue at `time` (its step size collapsed): a divergence there. The last step
    /// ended at `time`, so everything up to it is sampled first.
    fn step_size_collapsed<I: Integrator>(
        &mut self,
        closed_loop: &ClosedLoop<'_>,
        integrator: &I,
        history: &History,
        time: f64,
        step: f64,
        external: &mut dyn SampleObserver,
    ) {
        self.sample_metrics(closed_loop, integrator, time, true);
        self.sample_outputs(closed_loop, integrator, history, time, true, external);
        if self.divergence.is_none() {
            let plant = closed_loop.plant_dimension();
            let largest = (0..plant)
                .map(|c| (c, integrator.state()[c]))
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .map(|(c, v)| (closed_loop.component_label(c), v));
            self.divergence = Some(Divergence { time, state: "step size".into(), value: Some(step), largest });
            self.evaluation_time = Some(time);
        }
    }

    fn due(index: u64, interval: f64, until: f64, include_end: bool) -> Option<f64> {
        let s = index as f64 * interval;
        let slack = 1e-9 * interval;
        if s < until - slack || (include_end && s <= until + slack) { Some(s.min(until)) } else { None }
    }

    fn sample_metrics<I: Integrator>(
        &mut self,
        closed_loop: &ClosedLoop<'_>,
        integrator: &I,
        until: f64,
        include_end: bool,
    ) {
        let network = closed_loop.system().network();
        let offsets = network.state_offsets();
        while let Some(s) = Self::due(self.next_metric, self.metric_interval, until, include_end) {
            for i in 0..network.len() {
                let first = integrator.interpolate_component(s, offsets[i]);
                if !first.is_finite() {
                    // Defensive: the divergence checks make this unreachable.
                    let state = network.state_label(i, 0);
                    self.divergence = Some(Divergence { time: s, state, value: None, largest: None });
                    self.evaluation_time = Some(s);
                    return;
                }
                self.x[offsets[i]] = first;
            }
            self.next_metric += 1;
            self.metric_points += 1;
            for i in 0..network.len() {
                let first = self.x[offsets[i]];
                self.squared_sum[i] += first * first;
            }
            if s >= self.window_start - 1e-9 * self.metric_interval {
                self.reached_tail = true;
                for (i, controller) in closed_loop.system().controllers().iter().enumerate() {
                    for c in offsets[i]..offsets[i + 1] {
                        self.x[c] = integrator.interpolate_component(s, c);
                    }
                    let error = controller.design().error_norm1(&self.x[offsets[i]..offsets[i + 1]]);
                    self.tail_error[i] = self.tail_error[i].max(error);
                }
            }
        }
    }

    /// Writes the output samples due before `until`; returns false when a sample is non-finite (divergence).
    fn sample_outputs<I: Integrator>(
        &mut self,
        closed_loop: &ClosedLoop<'_>,
        integrator: &I,
        history: &History,
        until: f64,
        include_end: bool,
        external: &mut dyn SampleObserver,
    ) -> bool {
        let network = closed_loop.system().network();
        let plant = closed_loop.plant_dimension();
        while let Some(s) = Self::due(self.next_sample, self.sample_interval, until, include_end) {
            for c in 0..plant {
                self.x[c] = integrator.interpolate_component(s, c);
            }
            let mut at = 0;
            for &i in &self.recorded {
                for c in closed_loop.weight_range(i) {
                    self.estimates[at] = integrator.interpolate_component(s, c);
                    at += 1;
                }
                self.estimates[at] = integrator.interpolate_component(s, closed_loop.bound_index(i));
                at += 1;
            }
            closed_loop.observe(s, &self.x, &self.recorded, &self.estimates, history, &mut self.scratch);
            let row = &mut self.row;
            let offsets = network.state_offsets();
            row[0] = s;
            let mut at = 1;
            for source in [&self.x[..], &self.scratch.received[..]] {
                for &i in &self.recorded {
                    let block = &source[offsets[i]..offsets[i + 1]];
                    row[at..at + block.len()].copy_from_slice(block);
                    at += block.len();
                }
            }
            let count = self.recorded.len();
            let mut estimate_at = 0;
            for (k, &i) in self.recorded.iter().enumerate() {
                let p = closed_loop.weight_range(i).len();
                let weights = &self.estimates[estimate_at..estimate_at + p];
                row[at + k] = self.scratch.controls[i];
                row[at + count + k] = self.estimates[estimate_at + p];
                row[at + 2 * count + k] = weights.iter().map(|w| w * w).sum::<f64>().sqrt();
                estimate_at += p + 1;
            }
            at += 3 * count;
            row[at] = if self.schedule.flag(s) { 1.0 } else { 0.0 };
            at += 1;
            if self.record_weights {
                let mut estimate_at = 0;
                for &i in &self.recorded {
                    let p = closed_loop.weight_range(i).len();
                    row[at..at + p].copy_from_slice(&self.estimates[estimate_at..estimate_at + p]);
                    at += p;
                    estimate_at += p + 1;
                }
            }
            if let Some(bad) = row.iter().position(|v| !v.is_finite()) {
                let state = self.trajectory.columns()[bad].clone();
                if self.divergence.as_ref().is_none_or(|d| s <= d.time) {
                    self.divergence = Some(Divergence { time: s, state, value: None, largest: None });
                }
                // The state at `s` is finite (only a derived signal is not): evaluate the end metrics there.
                self.evaluation_time = Some(s);
                return false;
            }
            self.trajectory.push_row(&self.row);
            let component = |c: usize| integrator.interpolate_component(s, c);
            if external.observe(&Sample::new(s, &self.x[..plant], closed_loop, &component)).is_break() {
                self.cancelled_at = Some(s);
                return false;
            }
            self.next_sample += 1;
        }
        true
    }

    fn finish<I: Integrator>(mut self, closed_loop: &ClosedLoop<'_>, integrator: &I) -> (Trajectory, Metrics) {
        let network = closed_loop.system().network();
        let offsets = network.state_offsets();
        let evaluation_time = self.evaluation_time.unwrap_or(integrator.time());
        // A sample-time divergence may precede the step's metric points: drop the rows after it.
        if let Some(d) = &self.divergence {
            let keep = self.trajectory.rows().take_while(|row| row[0] < d.time).count();
            self.trajectory.truncate(keep);
        }
        let final_error = closed_loop
            .system()
            .controllers()
            .iter()
            .enumerate()
            .map(|(i, controller)| {
                let block = offsets[i]..offsets[i + 1];
                let x: Vec<f64> = block.map(|c| integrator.interpolate_component(evaluation_time, c)).collect();
                controller.design().error_norm1(&x)
            })
            .collect();
        let count = self.metric_points.max(1) as f64;
        let mse = self.squared_sum.iter().map(|s| s / count).collect();
        let diverged = self.divergence.is_some();
        let converged = !diverged && self.reached_tail && self.tail_error.iter().all(|e| *e < self.tolerance);
        let metrics = Metrics {
            mse,
            final_error,
            tail_error: (self.reached_tail && !diverged).then_some(self.tail_error),
            converged,
            divergence: self.divergence,
            max_abs_state: self.max_abs_state,
            metric_points: self.metric_points,
        };
        (self.trajectory, metrics)
    }
}

/// The largest number of breakpoints in any interval of length `span`.
fn most_breakpoints_within(boundaries: &[f64], span: f64) -> usize {
    let mut most = 0;
    let mut first = 0;
    for (last, &t) in boundaries.iter().enumerate() {
        while boundaries[first] < t - span {
            first += 1;
        }
        most = most.max(last + 1 - first);
    }
    most
}

/// The first time in `[a, b]` where |component| exceeds `threshold`, by bisection on the continuous extension.
fn crossing_time<I: Integrator>(integrator: &I, component: usize, a: f64, b: f64, threshold: f64) -> f64 {
    let (mut low, mut high) = (a, b);
    if integrator.interpolate_component(low, component).abs() > threshold {
        return low;
    }
    for _ in 0..60 {
        let middle = 0.5 * (low + high);
        if integrator.interpolate_component(middle, component).abs() > threshold {
            high = middle;
        } else {
            low = middle;
        }
        if high - low <= 1e-14 * b.abs().max(1.0) {
            break;
        }
    }
    high
}
