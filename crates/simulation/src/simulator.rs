//! The driver: segment by segment, step by step, with output sampling, metrics and divergence detection.

use std::time::Instant;

use crate::closed_loop::ClosedLoop;
use crate::divergence::DivergenceWatch;
use crate::dp5::{Dp5, SwitchedDp5};
use crate::history::History;
use crate::integrator::{IntegrationError, Integrator, IntegratorStatistics, StepOutcome};
use crate::metrics::{MetricGrid, Metrics};
use crate::rk4::Rk4;
use crate::sample::SampleObserver;
use crate::sampling::Sampling;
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
    /// The run used more right-hand-side evaluations than the [`EvaluationLimit`] of [`simulate_within`] allows.
    #[error("the run used {evaluations} right-hand-side evaluations by t = {time} s, more than its limit")]
    EvaluationsExhausted {
        /// The time the run had reached.
        time: f64,
        /// The evaluations it had used.
        evaluations: u64,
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
///
/// A network large enough to evaluate its right-hand side in parallel
/// ([`PARALLEL_MIN_SUBSYSTEMS`](crate::PARALLEL_MIN_SUBSYSTEMS)) runs on a worker of rayon's pool:
/// each evaluation's `rayon::join` then pushes onto that worker's own queue instead of injecting a job from
/// outside, which would wake and park threads and allocate a queue block every 63 evaluations.
pub fn simulate_observed(
    scenario: &Scenario,
    observer: &mut dyn SampleObserver,
) -> Result<SimulationResult, SimulationError> {
    simulate_limited(scenario, observer, EvaluationLimit::NONE)
}

/// How many right-hand-side evaluations a run may have used by time t: `at_start + per_second · t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvaluationLimit {
    /// Evaluations allowed at t = 0.
    pub at_start: f64,
    /// Evaluations allowed per simulated second.
    pub per_second: f64,
}

impl EvaluationLimit {
    /// No limit.
    pub const NONE: EvaluationLimit = EvaluationLimit { at_start: f64::INFINITY, per_second: 0.0 };

    /// Whether `evaluations` by `time` are within the limit.
    pub fn allows(&self, evaluations: u64, time: f64) -> bool {
        evaluations as f64 <= self.at_start + self.per_second * time
    }
}

/// Runs a scenario unless it needs more right-hand-side evaluations than `limit` allows: then it stops at the first
/// step end past the limit with [`SimulationError::EvaluationsExhausted`]. A threshold search brackets with DP5 this
/// way and hands a run DP5 finds expensive (the stiff way up to a blow-up) to the scenario's own RK4.
pub fn simulate_within(scenario: &Scenario, limit: EvaluationLimit) -> Result<SimulationResult, SimulationError> {
    simulate_limited(scenario, &mut (), limit)
}

/// [`simulate_observed`] with a limit on the evaluations.
fn simulate_limited(
    scenario: &Scenario,
    observer: &mut dyn SampleObserver,
    evaluation_limit: EvaluationLimit,
) -> Result<SimulationResult, SimulationError> {
    let parallel = scenario.system().network().len() >= crate::closed_loop::PARALLEL_MIN_SUBSYSTEMS
        && rayon::current_num_threads() > 1
        && rayon::current_thread_index().is_none();
    if parallel {
        rayon::scope(|_| simulate_here(scenario, observer, evaluation_limit))
    } else {
        simulate_here(scenario, observer, evaluation_limit)
    }
}

/// [`simulate_observed`] on the calling thread.
fn simulate_here(
    scenario: &Scenario,
    observer: &mut dyn SampleObserver,
    evaluation_limit: EvaluationLimit,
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
            let mut result = run(scenario, &mut closed_loop, &mut integrator, capacity, observer, evaluation_limit)?;
            result.wall_seconds = start.elapsed().as_secs_f64();
            Ok(result)
        }
        IntegratorChoice::Dp5 { rtol, atol } => {
            let start = Instant::now();
            let mut closed_loop = ClosedLoop::new(scenario.system(), scenario.schedule(), scenario.settings().horizon);
            let min_step = MIN_STEP_FRACTION * scenario.settings().horizon;
            let integrator = Dp5::new(rtol, atol, min_step, closed_loop.recorded_components());
            let mut result = if closed_loop.switching_surfaces() > 0 {
                run(scenario, &mut closed_loop, &mut SwitchedDp5::new(integrator), 64, observer, evaluation_limit)?
            } else {
                let mut integrator = integrator;
                run(scenario, &mut closed_loop, &mut integrator, 64, observer, evaluation_limit)?
            };
            result.wall_seconds = start.elapsed().as_secs_f64();
            Ok(result)
        }
    }
}

/// Runs `closed_loop` with `integrator`; `capacity` is the initial history capacity in segments; the run stops with
/// [`SimulationError::EvaluationsExhausted`] once it has used more than `evaluation_limit` allows.
fn run<I: Integrator + Sync>(
    scenario: &Scenario,
    closed_loop: &mut ClosedLoop<'_>,
    integrator: &mut I,
    capacity: usize,
    external: &mut dyn SampleObserver,
    evaluation_limit: EvaluationLimit,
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
    let mut divergence = DivergenceWatch::new(settings.divergence_threshold);
    // The largest |x| of the run includes x(0) (a decaying run's largest state is its initial one).
    divergence.max_abs_state = scenario.system().initial_state().iter().fold(0.0, |m: f64, x| m.max(x.abs()));
    let mut metrics = MetricGrid::new(closed_loop, settings);
    let mut sampling = Sampling::new(closed_loop, scenario.schedule(), settings, scenario.trajectory_layout());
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
                    // The last step ended at `time`: everything up to it is sampled first.
                    metrics.sample(&*closed_loop, integrator, time, true, &mut divergence);
                    sampling.sample(&*closed_loop, integrator, &history, time, true, &mut divergence, external);
                    divergence.step_size_collapsed(&*closed_loop, integrator, time, step);
                    break 'segments;
                }
                Err(error) => return Err(error.into()),
            };
            peak_history = peak_history.max(history.len());
            let last = outcome == StepOutcome::StopReached && k + 1 == segment_count;
            let (until, include_end) = divergence.check_step(&*closed_loop, integrator, last);
            metrics.sample(&*closed_loop, integrator, until, include_end, &mut divergence);
            let going =
                sampling.sample(&*closed_loop, integrator, &history, until, include_end, &mut divergence, external);
            if !going || divergence.divergence.is_some() {
                break 'segments;
            }
            if outcome == StepOutcome::StopReached {
                break;
            }
            let evaluations = integrator.statistics().rhs_evaluations;
            if !evaluation_limit.allows(evaluations, integrator.time()) {
                return Err(SimulationError::EvaluationsExhausted { time: integrator.time(), evaluations });
            }
        }
    }
    if let Some(time) = sampling.cancelled_at {
        return Err(SimulationError::Cancelled { time });
    }
    let end_time = divergence.divergence.as_ref().map_or(horizon, |d| d.time);
    let statistics = integrator.statistics();
    let trajectory = sampling.finish(&divergence);
    let metrics = metrics.finish(closed_loop, integrator, divergence);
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
