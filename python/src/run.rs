//! `resilient.simulate`: one run of the engine without the GIL, which Ctrl-C stops, and what it produced — the
//! trajectory as numpy arrays, the summary and the run directory of `resilient simulate --out`.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use numpy::PyArray1;
use pyo3::prelude::*;

use resilient_output::{RunDirectory, RunSummary, ScenarioSource};
use resilient_simulation::{Sample, SampleObserver, Scenario, SimulationError, SimulationResult, simulate_observed};

use crate::arguments::{ArgumentError, FromArgument, items, list_from, optional};
use crate::errors::{self, Failure, guarded, input, keyword, warn};
use crate::keywords::RunArguments;
use crate::scenario::ScenarioArgument;

/// Runs executing now, each without the GIL.
static RUNS_IN_PROGRESS: AtomicUsize = AtomicUsize::new(0);

/// Counts a run in [`RUNS_IN_PROGRESS`] while it lives.
pub struct InProgress;

impl InProgress {
    /// A run starts.
    pub fn start() -> Self {
        RUNS_IN_PROGRESS.fetch_add(1, Ordering::SeqCst);
        InProgress
    }
}

impl Drop for InProgress {
    fn drop(&mut self) {
        RUNS_IN_PROGRESS.fetch_sub(1, Ordering::SeqCst);
    }
}

/// The number of runs (simulations, sweeps, searches, analyses) executing now without the GIL, in any thread: two
/// threads that each run a simulation see 2 while both are running.
#[pyfunction]
#[pyo3(name = "_runs_in_progress")]
pub fn runs_in_progress() -> usize {
    RUNS_IN_PROGRESS.load(Ordering::SeqCst)
}

/// How often a run asks Python whether a signal (Ctrl-C) arrived.
pub const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// Asks Python, at most every [`SIGNAL_POLL`], to run the handlers of pending signals (briefly re-attaching to the
/// interpreter); keeps the exception a handler raises (`KeyboardInterrupt`). Python runs signal handlers in its
/// main thread only: elsewhere the question is answered at once with no.
pub struct Interrupt {
    last: Instant,
    /// What a signal handler raised.
    pub raised: Option<PyErr>,
}

impl Interrupt {
    /// Nothing raised yet.
    pub fn new() -> Self {
        Self { last: Instant::now(), raised: None }
    }

    /// True when a signal handler has raised (then [`raised`](Self::raised) holds its exception).
    pub fn poll(&mut self) -> bool {
        if self.raised.is_none() && self.last.elapsed() >= SIGNAL_POLL {
            self.last = Instant::now();
            if let Err(error) = Python::attach(|py| py.check_signals()) {
                self.raised = Some(error);
            }
        }
        self.raised.is_some()
    }

    /// The exception to raise for a run stopped at `time` of `horizon`, with a note saying where it stopped.
    pub fn stopped(self, what: String) -> Failure {
        match self.raised {
            Some(error) => Failure::Interrupted { error, note: format!("resilient: {what}") },
            None => Failure::Run(what),
        }
    }
}

impl Default for Interrupt {
    fn default() -> Self {
        Self::new()
    }
}

impl SampleObserver for Interrupt {
    fn observe(&mut self, _sample: &Sample<'_>) -> ControlFlow<()> {
        if self.poll() { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    }
}

/// `record=`: `"all"`, or the 1-based numbers of the subsystems whose signals go into the trajectory.
pub enum Record {
    /// `"all"`.
    Word(String),
    /// `[1, 3]`.
    Numbers(Vec<i64>),
}

impl Record {
    /// What `record=` must be.
    const EXPECTED: &'static str = "\"all\" or a list of subsystem numbers";

    /// Reads a `record=` value: a `str`, or a list (tuple, array, …) of whole numbers.
    fn read(value: &Bound<'_, PyAny>) -> Result<Self, ArgumentError> {
        if let Ok(word) = String::read("record", value) {
            return Ok(Record::Word(word));
        }
        let Some(entries) = items(value) else {
            return Err(ArgumentError::wrong_type("record", Self::EXPECTED, value));
        };
        list_from("record", Self::EXPECTED, value, &entries).map(Record::Numbers)
    }

    /// The subsystems, 0-based (`None`: every subsystem); the library checks that they exist, each once.
    fn subsystems(&self) -> Result<Option<Vec<usize>>, Failure> {
        match self {
            Record::Word(word) if word == "all" => Ok(None),
            Record::Word(word) => Err(input(format!(
                "{} must be \"all\" or a list of subsystem numbers, got {word:?}",
                keyword("record")
            ))),
            Record::Numbers(numbers) => {
                numbers
                    .iter()
                    .map(|&n| {
                        usize::try_from(n).ok().filter(|&n| n >= 1).map(|n| n - 1).ok_or_else(|| {
                            input(format!("{}: subsystems are numbered from 1, got {n}", keyword("record")))
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()
                    .map(Some)
            }
        }
    }

    /// As a call writes it.
    fn call_argument(&self) -> String {
        match self {
            Record::Word(word) => format!("record={word:?}"),
            Record::Numbers(numbers) => {
                format!("record=[{}]", numbers.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", "))
            }
        }
    }
}

/// What one run produced, and the scenario as it ran (the keywords applied).
#[pyclass(frozen, module = "resilient._native", name = "Run")]
pub struct NativeRun {
    scenario: Arc<Scenario>,
    result: Arc<SimulationResult>,
    source: ScenarioSource,
    command: String,
}

impl NativeRun {
    fn directory(&self) -> RunDirectory<'_> {
        RunDirectory { scenario: &self.scenario, result: &self.result, source: &self.source, command: &self.command }
    }
}

#[pymethods]
impl NativeRun {
    /// The trajectory's columns, in the order of trajectory.csv: `(name, values)` with 1-D float64 arrays.
    fn columns<'py>(&self, py: Python<'py>) -> Vec<(String, Bound<'py, PyArray1<f64>>)> {
        let trajectory = &self.result.trajectory;
        let columns: Vec<(String, Vec<f64>)> = py.detach(|| {
            let width = trajectory.columns().len();
            let mut values: Vec<Vec<f64>> = (0..width).map(|_| Vec::with_capacity(trajectory.len())).collect();
            for row in trajectory.rows() {
                for (column, value) in values.iter_mut().zip(row) {
                    column.push(*value);
                }
            }
            trajectory.columns().iter().cloned().zip(values).collect()
        });
        columns.into_iter().map(|(name, values)| (name, PyArray1::from_vec(py, values))).collect()
    }

    /// summary.json, as text.
    fn summary_json(&self) -> String {
        RunSummary::new(&self.scenario, &self.result, self.command.clone()).to_json()
    }

    /// MSE_i of x_i1 per subsystem (up to the divergence time if any).
    fn mse<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.result.metrics.mse)
    }

    /// Converged (docs/model.md §6).
    #[getter]
    fn converged(&self) -> bool {
        self.result.metrics.converged
    }

    /// The call that repeats the run.
    #[getter]
    fn command(&self) -> String {
        self.command.clone()
    }

    /// Writes what `resilient simulate --out DIR` writes (trajectory.csv, summary.json, manifest.json); a
    /// non-empty directory needs `force`. Returns the files written.
    #[pyo3(signature = (dir, force = None))]
    fn save(&self, py: Python<'_>, dir: Bound<'_, PyAny>, force: Option<Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
        let dir = PathBuf::read("dir", &dir)?;
        let force = optional("force", &force)?.unwrap_or(false);
        guarded(|| {
            py.detach(|| self.directory().write(&dir, force))
                .map(|files| files.iter().map(|f| f.to_string()).collect())
                .map_err(errors::output)
        })
    }
}

/// Runs a scenario (see the Python `resilient.simulate`).
#[pyfunction]
#[pyo3(signature = (
    scenario, *, omega = None, replay = None, integrator = None, dt = None, rtol = None, atol = None, horizon = None,
    sample = None, sigma = None, max_memory = None, robust = None, record = None, weights = None
))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: Bound<'py, PyAny>,
    omega: Option<Bound<'py, PyAny>>,
    replay: Option<Bound<'py, PyAny>>,
    integrator: Option<Bound<'py, PyAny>>,
    dt: Option<Bound<'py, PyAny>>,
    rtol: Option<Bound<'py, PyAny>>,
    atol: Option<Bound<'py, PyAny>>,
    horizon: Option<Bound<'py, PyAny>>,
    sample: Option<Bound<'py, PyAny>>,
    sigma: Option<Bound<'py, PyAny>>,
    max_memory: Option<Bound<'py, PyAny>>,
    robust: Option<Bound<'py, PyAny>>,
    record: Option<Bound<'py, PyAny>>,
    weights: Option<Bound<'py, PyAny>>,
) -> PyResult<NativeRun> {
    let scenario = ScenarioArgument::read(&scenario)?;
    let keywords =
        RunArguments { omega, replay, integrator, dt, rtol, atol, horizon, sample, sigma, max_memory, robust }
            .read()?;
    let record = record.as_ref().map(Record::read).transpose()?;
    let weights = optional("weights", &weights)?.unwrap_or(false);
    let (run, warnings) = guarded(|| {
        py.detach(|| {
            let (resolved, changed, warnings) = keywords.prepare(&scenario)?;
            let recorded = record.as_ref().map(Record::subsystems).transpose()?;
            let changed = changed
                .modified(|p| {
                    p.settings.record_weights |= weights;
                    if let Some(recorded) = recorded {
                        p.settings.recorded_subsystems = recorded;
                    }
                })
                .map_err(errors::scenario)?;
            let mut arguments = vec![resolved.call.clone()];
            arguments.extend(keywords.call_arguments());
            arguments.extend(record.as_ref().map(Record::call_argument));
            if weights {
                arguments.push("weights=True".into());
            }
            let command = format!("resilient.simulate({})", arguments.join(", "));
            let _running = InProgress::start();
            let mut interrupt = Interrupt::new();
            let result = match simulate_observed(&changed, &mut interrupt) {
                Ok(result) => result,
                Err(SimulationError::Cancelled { time }) => {
                    let horizon = changed.settings().horizon;
                    return Err(interrupt.stopped(format!("the run was stopped at t = {time} s of {horizon} s")));
                }
                Err(error) => return Err(errors::simulation(error)),
            };
            let run = NativeRun {
                scenario: Arc::new(changed),
                result: Arc::new(result),
                source: resolved.named.source.clone(),
                command,
            };
            Ok((run, warnings))
        })
    })?;
    warn(py, &warnings)?;
    Ok(run)
}
