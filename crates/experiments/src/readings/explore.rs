//! Running every reading on the five paper scenarios, in parallel.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use resilient_cases::paper::PaperScenario;
use resilient_simulation::{Overrides, Sample, SampleObserver, Scenario, simulate_observed};

use super::claims::{ClaimResults, claims};
use super::{Reading, ReadingError};

/// What a search runs.
#[derive(Debug, Clone, Default)]
pub struct ExploreOptions {
    /// A horizon other than the scenarios' 15 s (a short one for tests; claims then judge the shortened runs).
    pub horizon: Option<f64>,
}

/// One scenario's run under one reading.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioOutcome {
    /// Which scenario.
    pub scenario: PaperScenario,
    /// Converged (docs/model.md §6).
    pub converged: bool,
    /// The divergence time, if the run diverged.
    pub diverged_at: Option<f64>,
    /// MSE of x_11 … x_M1 (up to the divergence, if any).
    pub mse: Vec<f64>,
    /// The smallest and largest λ̂_i over all subsystems and output samples (none without a sample).
    pub lambda_range: Option<(f64, f64)>,
}

impl ScenarioOutcome {
    /// Not diverged (the paper's "bounded").
    pub fn is_bounded(&self) -> bool {
        self.diverged_at.is_none()
    }
}

/// One reading's five runs and the claims they hold.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingResult {
    /// The reading.
    pub reading: Reading,
    /// The five outcomes, in [`PaperScenario::ALL`]'s order.
    pub outcomes: [ScenarioOutcome; 5],
    /// Claims (a)–(i).
    pub claims: ClaimResults,
}

/// The extremes of λ̂ over the samples; stops the run when `stop` is set.
struct LambdaRange<'a> {
    subsystems: usize,
    low: f64,
    high: f64,
    stop: &'a AtomicBool,
}

impl SampleObserver for LambdaRange<'_> {
    fn observe(&mut self, sample: &Sample<'_>) -> ControlFlow<()> {
        for i in 0..self.subsystems {
            let lambda = sample.bounding_parameter(i);
            self.low = self.low.min(lambda);
            self.high = self.high.max(lambda);
        }
        if self.stop.load(Ordering::Relaxed) { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    }

    /// Only the estimates λ̂_i are read.
    fn needs_state(&self) -> bool {
        false
    }
}

/// Why a search stopped.
#[derive(Debug, thiserror::Error)]
pub enum ExploreError {
    /// A reading does not apply to a scenario.
    #[error("reading {reading}, {scenario}: {source}")]
    Reading {
        /// The reading's label.
        reading: String,
        /// The scenario.
        scenario: &'static str,
        /// Why.
        source: ReadingError,
    },
    /// A run failed (other than by diverging, which is an outcome).
    #[error("reading {reading}, {scenario}: {message}")]
    Run {
        /// The reading's label.
        reading: String,
        /// The scenario.
        scenario: &'static str,
        /// The simulator's error.
        message: String,
    },
    /// `cancelled` was set.
    #[error("cancelled")]
    Cancelled,
}

/// Runs every reading in `readings` on the five paper scenarios, on the current rayon pool; `progress` hears of each
/// finished run (runs done, runs to do), and the search stops soon after `cancelled` is set. Results come in
/// `readings`' order. The baseline has no anomaly window, so the replay mode cannot change it: its run is shared by
/// the two readings that differ only there (1 296 runs for the 288 readings, not 1 440).
pub fn explore(
    readings: &[Reading],
    options: &ExploreOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancelled: &AtomicBool,
) -> Result<Vec<ReadingResult>, ExploreError> {
    let overrides = Overrides { horizon: options.horizon, ..Overrides::default() };
    let bases: Vec<Scenario> =
        PaperScenario::ALL.iter().map(|s| overrides.apply(&s.scenario())).collect::<Result<_, _>>().map_err(
            |source| ExploreError::Reading {
                reading: "(horizon)".into(),
                scenario: PaperScenario::ALL[0].name(),
                source: source.into(),
            },
        )?;
    // A scenario without anomaly windows replays nothing, so its run is the same under either replay mode: it runs
    // once, under the measurements mode, and both readings take its outcome.
    let canonical = |reading: &Reading, k: usize| -> Reading {
        if bases[k].schedule().windows().is_empty() {
            Reading { replay: resilient_anomaly::ReplayMode::Measurements, ..*reading }
        } else {
            *reading
        }
    };
    let mut unique: Vec<(Reading, usize)> = Vec::new();
    let mut slot_of = Vec::with_capacity(readings.len() * bases.len());
    for reading in readings {
        for k in 0..bases.len() {
            let key = (canonical(reading, k), k);
            let slot = match unique.iter().position(|u| *u == key) {
                Some(slot) => slot,
                None => {
                    unique.push(key);
                    unique.len() - 1
                }
            };
            slot_of.push(slot);
        }
    }
    let total = unique.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let computed: Vec<ScenarioOutcome> = unique
        .par_iter()
        .map(|(reading, k)| {
            let k = *k;
            let paper = PaperScenario::ALL[k];
            let scenario = reading.apply(&bases[k]).map_err(|source| ExploreError::Reading {
                reading: reading.label(),
                scenario: paper.name(),
                source,
            })?;
            let subsystems = scenario.system().controllers().len();
            let mut range = LambdaRange { subsystems, low: f64::INFINITY, high: f64::NEG_INFINITY, stop: cancelled };
            let result = match simulate_observed(&scenario, &mut range) {
                Ok(result) => result,
                Err(resilient_simulation::SimulationError::Cancelled { .. }) => return Err(ExploreError::Cancelled),
                Err(error) => {
                    return Err(ExploreError::Run {
                        reading: reading.label(),
                        scenario: paper.name(),
                        message: error.to_string(),
                    });
                }
            };
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            let metrics = result.metrics;
            Ok(ScenarioOutcome {
                scenario: paper,
                converged: metrics.converged,
                diverged_at: metrics.divergence.as_ref().map(|d| d.time),
                mse: metrics.mse,
                lambda_range: (range.low <= range.high).then_some((range.low, range.high)),
            })
        })
        .collect::<Result<_, _>>()?;
    let outcomes = slot_of.into_iter().map(|slot| computed[slot].clone());
    let mut outcomes = outcomes;
    Ok(readings
        .iter()
        .map(|reading| {
            let five: [ScenarioOutcome; 5] = std::array::from_fn(|_| outcomes.next().expect("five per reading"));
            let claims = claims(&five);
            ReadingResult { reading: *reading, outcomes: five, claims }
        })
        .collect())
}
