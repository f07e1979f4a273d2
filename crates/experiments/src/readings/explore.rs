//! Running every reading on the five paper scenarios, in parallel.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

use resilient_cases::paper::PaperScenario;
use resilient_controller::CentreLayout;
use resilient_simulation::{Overrides, PARALLEL_MIN_SUBSYSTEMS, Sample, SampleObserver, Scenario, simulate_observed};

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

/// A finished search: the results, and how many runs it simulated and how many it took from a twin.
#[derive(Debug, Clone, PartialEq)]
pub struct Search {
    /// One result per reading, in the order the readings were given.
    pub results: Vec<ReadingResult>,
    /// Runs simulated.
    pub simulated: usize,
    /// Projection-off runs not simulated because their projection-on twin certified the same run (the projection
    /// never changed an update law there, so it was the identity at every evaluation).
    pub reused: usize,
}

/// Runs every reading in `readings` on the five paper scenarios: [`search`]'s results.
pub fn explore(
    readings: &[Reading],
    options: &ExploreOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancelled: &AtomicBool,
) -> Result<Vec<ReadingResult>, ExploreError> {
    search(readings, options, progress, cancelled).map(|search| search.results)
}

/// Runs every reading in `readings` on the five paper scenarios, on the current rayon pool; `progress` hears of each
/// finished run (runs done, runs to do), and the search stops soon after `cancelled` is set. Results come in
/// `readings`' order, and are the same whatever the pool's size.
///
/// Two kinds of run are shared, both exactly:
/// * The baseline has no anomaly window, so the replay mode cannot change it: its run is shared by the two readings
///   that differ only there (1 296 runs for the 288 readings, not 1 440).
/// * A reading with projection runs before its twin without: where the projection never changed an update law
///   ([`resilient_controller::take_projection_acted`]), the two runs compute the same numbers at every evaluation,
///   and the twin takes its outcome instead of running.
///
/// The runs are handed out longest first (the 100-weight grid readings, then the 10-weight diagonal ones), one at a
/// time to whichever thread is free, so the threads finish within about one short run of each other.
pub fn search(
    readings: &[Reading],
    options: &ExploreOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancelled: &AtomicBool,
) -> Result<Search, ExploreError> {
    run_search(readings, options, true, progress, cancelled)
}

/// [`search`], with the projection twins' sharing on or off (`share_projection_twins`).
fn run_search(
    readings: &[Reading],
    options: &ExploreOptions,
    share_projection_twins: bool,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancelled: &AtomicBool,
) -> Result<Search, ExploreError> {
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
    let jobs = jobs(&unique, share_projection_twins);
    let total = unique.len();
    let done = AtomicUsize::new(0);
    let simulated = AtomicUsize::new(0);
    let reused = AtomicUsize::new(0);
    let computed: Vec<OnceLock<ScenarioOutcome>> = (0..total).map(|_| OnceLock::new()).collect();
    let failure: Mutex<Option<ExploreError>> = Mutex::new(None);
    let next = AtomicUsize::new(0);
    let finish = |slot: usize, outcome: ScenarioOutcome| {
        computed[slot].set(outcome).expect("each run is computed once");
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
    };
    let work = || {
        while failure.lock().expect("no worker panics holding the lock").is_none() {
            let Some(job) = jobs.get(next.fetch_add(1, Ordering::Relaxed)) else { break };
            let result = (|| -> Result<(), ExploreError> {
                let (outcome, acted) = run_one(&unique[job.first], &bases, cancelled)?;
                simulated.fetch_add(1, Ordering::Relaxed);
                if let Some(twin) = job.twin {
                    if acted {
                        let (twin_outcome, _) = run_one(&unique[twin], &bases, cancelled)?;
                        simulated.fetch_add(1, Ordering::Relaxed);
                        finish(twin, twin_outcome);
                    } else {
                        reused.fetch_add(1, Ordering::Relaxed);
                        finish(twin, outcome.clone());
                    }
                }
                finish(job.first, outcome);
                Ok(())
            })();
            if let Err(error) = result {
                failure.lock().expect("no worker panics holding the lock").get_or_insert(error);
            }
        }
    };
    rayon::scope(|scope| {
        for _ in 1..rayon::current_num_threads() {
            scope.spawn(|_| work());
        }
        work();
    });
    if let Some(error) = failure.into_inner().expect("no worker panicked") {
        return Err(error);
    }
    let computed: Vec<ScenarioOutcome> =
        computed.into_iter().map(|outcome| outcome.into_inner().expect("every run finished")).collect();
    let mut outcomes = slot_of.into_iter().map(|slot| computed[slot].clone());
    let results = readings
        .iter()
        .map(|reading| {
            let five: [ScenarioOutcome; 5] = std::array::from_fn(|_| outcomes.next().expect("five per reading"));
            let claims = claims(&five);
            ReadingResult { reading: *reading, outcomes: five, claims }
        })
        .collect();
    Ok(Search { results, simulated: simulated.into_inner(), reused: reused.into_inner() })
}

/// One unit of work: the run in slot `first`, and the slot of its projection-off twin when the twin may take its
/// outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Job {
    first: usize,
    twin: Option<usize>,
}

/// The jobs of the unique runs `unique`, longest first: a run with projection is paired with its twin without when
/// `share_projection_twins` is set; the grid readings (100 weights per approximator, about three times the cost of
/// a diagonal run) come first, each group in the runs' order.
fn jobs(unique: &[(Reading, usize)], share_projection_twins: bool) -> Vec<Job> {
    let mut jobs = Vec::with_capacity(unique.len());
    let mut paired = vec![false; unique.len()];
    for (slot, (reading, k)) in unique.iter().enumerate() {
        if share_projection_twins && reading.projection {
            let twin_key = (Reading { projection: false, ..*reading }, *k);
            if let Some(twin) = unique.iter().position(|u| *u == twin_key) {
                paired[twin] = true;
                jobs.push(Job { first: slot, twin: Some(twin) });
                continue;
            }
        }
        jobs.push(Job { first: slot, twin: None });
    }
    jobs.retain(|job| job.twin.is_some() || !paired[job.first]);
    jobs.sort_by_key(|job| {
        let (reading, _) = unique[job.first];
        (std::cmp::Reverse(reading.centres == CentreLayout::Grid), job.first)
    });
    jobs
}

/// Runs `key` (a reading and the index of its base scenario in `bases`) and says whether a projection acted in it.
fn run_one(
    key: &(Reading, usize),
    bases: &[Scenario],
    cancelled: &AtomicBool,
) -> Result<(ScenarioOutcome, bool), ExploreError> {
    let (reading, k) = key;
    let paper = PaperScenario::ALL[*k];
    let scenario = reading.apply(&bases[*k]).map_err(|source| ExploreError::Reading {
        reading: reading.label(),
        scenario: paper.name(),
        source,
    })?;
    let subsystems = scenario.system().controllers().len();
    let mut range = LambdaRange { subsystems, low: f64::INFINITY, high: f64::NEG_INFINITY, stop: cancelled };
    // The flag is per thread: it certifies the run only when the run evaluated on this thread, which it does below
    // the closed loop's parallel size.
    resilient_controller::take_projection_acted();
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
    let acted = resilient_controller::take_projection_acted() || subsystems >= PARALLEL_MIN_SUBSYSTEMS;
    let metrics = result.metrics;
    let outcome = ScenarioOutcome {
        scenario: paper,
        converged: metrics.converged,
        diverged_at: metrics.divergence.as_ref().map(|d| d.time),
        mse: metrics.mse,
        lambda_range: (range.low <= range.high).then_some((range.low, range.high)),
    };
    Ok((outcome, acted))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::readings::output::to_csv;

    fn never() -> AtomicBool {
        AtomicBool::new(false)
    }

    /// A reading and its twin with projection, searched with and without sharing the twins' runs.
    fn both_ways(reading: Reading, horizon: f64) -> (Search, Search) {
        let readings = [reading, Reading { projection: true, ..reading }];
        let options = ExploreOptions { horizon: Some(horizon) };
        let shared = run_search(&readings, &options, true, &|_, _| {}, &never()).unwrap();
        let unshared = run_search(&readings, &options, false, &|_, _| {}, &never()).unwrap();
        assert_eq!(unshared.reused, 0);
        assert_eq!(unshared.simulated, 10);
        (shared, unshared)
    }

    /// Over 0.01 s the estimates move by about 1 % of their bounds' distance (θ̄ = 4 ‖θ̂(0)‖, λ̄ = 4): the projection
    /// never acts, every run with projection stands in for its twin, and the rows are those of the twins run.
    #[test]
    fn a_projection_that_never_acts_shares_its_run_and_changes_no_row() {
        let (shared, unshared) = both_ways(Reading::default_reading(), 0.01);
        assert_eq!((shared.simulated, shared.reused), (5, 5));
        assert_eq!(to_csv(&shared.results), to_csv(&unshared.results));
        assert_eq!(shared.results, unshared.results);
        assert_eq!(unshared.results[0].outcomes, unshared.results[1].outcomes, "the twins' own runs agree");
    }

    /// Over 3 s the literal law's estimates reach the projection's bounds: where the projection acts the twin runs
    /// itself (its outcome differs), and the rows are still those of the twins run separately.
    #[test]
    fn a_projection_that_acts_does_not_share_its_run() {
        let (shared, unshared) = both_ways(Reading::default_reading(), 3.0);
        assert_eq!(to_csv(&shared.results), to_csv(&unshared.results));
        assert_eq!(shared.results, unshared.results);
        assert_eq!(shared.simulated + shared.reused, 10);
        let (off, on) = (&unshared.results[0].outcomes, &unshared.results[1].outcomes);
        let differ = off.iter().zip(on).filter(|(a, b)| a != b).count();
        assert!(differ > 0, "the projection changes some run: {off:?} {on:?}");
        assert!(shared.reused <= 5 - differ, "no run the projection changed is shared ({} shared)", shared.reused);
    }

    /// The grid readings are handed out first, and each run with projection carries its twin.
    #[test]
    fn jobs_are_longest_first_and_pair_the_twins() {
        let unique: Vec<(Reading, usize)> = Reading::all()
            .into_iter()
            .filter(|r| r.omega == Reading::default_reading().omega)
            .map(|r| (r, 1))
            .collect();
        let paired = jobs(&unique, true);
        assert_eq!(paired.len(), unique.len() / 2);
        let grid = paired.iter().take_while(|j| unique[j.first].0.centres == CentreLayout::Grid).count();
        assert_eq!(grid, paired.len() / 2);
        for job in &paired {
            let twin = job.twin.expect("every reading here has its twin");
            assert!(unique[job.first].0.projection && !unique[twin].0.projection);
            assert_eq!(Reading { projection: false, ..unique[job.first].0 }, unique[twin].0);
        }
        assert_eq!(jobs(&unique, false).len(), unique.len());
    }
}
