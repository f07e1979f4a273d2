//! Sweeps: a grid or seeded random sampling over schedule parameters on top of a base scenario, run in parallel.
//!
//! A [`SweepPlan`] is validated once ([`SweepPlan::new`] checks every value and builds every run's schedule before
//! anything runs, so a bad range is rejected with a clear message); [`run_sweep`] then runs any subset of its runs
//! on the current rayon pool and returns one [`RunRecord`] per run, in run order. Run `r`'s parameters depend on
//! `r` alone (grids: mixed-radix digits of `r`, the last parameter fastest; random: counter-based draws from
//! `(seed, r)`), and each run is a deterministic simulation, so the table is bit-identical whatever the thread
//! count, and the [`Shard`]s of a sweep merge back into the unsharded table byte for byte.

mod file;
pub mod journal;
mod load;
pub mod random;
mod shard;
mod table;

use rayon::prelude::*;
use resilient_simulation::{Scenario, simulate};

use crate::variation::{ScheduleChange, VariationError, channels_text};
use resilient_anomaly::{ScheduleParameter, Target};
use resilient_text::number::exact;

pub use file::SweepFile;
pub use load::{LoadedSweep, SweepLoadError, from_text, load};
pub use shard::{Shard, ShardError};
pub use table::{
    METADATA_JSON, MergeError, PARQUET_AVAILABLE, RESULTS_CSV, RESULTS_PARQUET, SweepMetadata, SweepTable, TableColumn,
    TableError, column_kind, columns, fingerprint, merge_shards, read_shard, records_csv,
};

/// The largest number of runs a sweep may have.
pub const MAX_RUNS: usize = 10_000_000;

/// The most windows a run's schedule may have (`windows = N` lays out copies of the last window): the limit of
/// scenario files, so that a count like 10¹⁸ is refused instead of exhausting memory.
pub const MAX_WINDOWS: usize = 1_000_000;

/// Why a sweep cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// A field of the sweep is out of range.
    #[error("{field}: {message}")]
    Field {
        /// The field (`grid.duration`, `random.runs`, `settings.omega`, …).
        field: String,
        /// What is wrong.
        message: String,
        /// Where in the field's value, when one element or key of it is at fault (`[Index(1)]`: its second
        /// element; `[Key("step")]`: the `step` of a range).
        within: Vec<Part>,
    },
    /// Some runs cannot be made (their schedule or settings are invalid): nothing has run.
    #[error(
        "{invalid} of {total} runs cannot be made, so no run was started; the first is run {run} ({point}): {message}"
    )]
    InvalidRuns {
        /// Invalid runs.
        invalid: usize,
        /// Runs in the sweep.
        total: usize,
        /// The first invalid run.
        run: usize,
        /// Its parameters.
        point: String,
        /// Why.
        message: String,
        /// The parameter whose change failed (`duration`, `resting`, …), when the schedule change itself failed
        /// (a window target that does not exist); none when the changed schedule is invalid.
        parameter: Option<&'static str>,
    },
    /// The sweep was stopped before all its runs were done ([`Progress::cancelled`]).
    #[error("the sweep was cancelled")]
    Cancelled,
    /// A run could not be carried out.
    #[error("run {run} ({point}): {message}")]
    Run {
        /// The run.
        run: usize,
        /// Its parameters.
        point: String,
        /// Why.
        message: String,
    },
}

/// A part of a field's value: a key of its table or an element of its list.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Part {
    /// A key.
    Key(&'static str),
    /// A 0-based element.
    Index(usize),
}

fn field(field: impl Into<String>, message: impl Into<String>) -> SweepError {
    SweepError::Field { field: field.into(), message: message.into(), within: Vec::new() }
}

/// [`field`] with the part of its value at fault.
fn field_at(field: impl Into<String>, within: Vec<Part>, message: impl Into<String>) -> SweepError {
    SweepError::Field { field: field.into(), message: message.into(), within }
}

/// The values one parameter takes.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisValues {
    /// Seconds (start, duration, resting, delay).
    Seconds(Vec<f64>),
    /// Window counts.
    Counts(Vec<usize>),
    /// Attacked channel sets (0-based).
    Channels(Vec<Vec<usize>>),
}

impl AxisValues {
    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            AxisValues::Seconds(v) => v.len(),
            AxisValues::Counts(v) => v.len(),
            AxisValues::Channels(v) => v.len(),
        }
    }

    /// True when there is no value.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One grid axis: a parameter and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The parameter.
    pub parameter: ScheduleParameter,
    /// Its values, in order.
    pub values: AxisValues,
}

/// How a random sweep draws one parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// Uniform on `[low, high]` seconds.
    Uniform(f64, f64),
    /// Log-uniform on `[low, high]` seconds (`0 < low`).
    LogUniform(f64, f64),
    /// One of the values, each equally likely.
    Choice(Vec<f64>),
    /// A window count uniform on `low..=high`.
    Integers(usize, usize),
    /// One of the window counts.
    CountChoice(Vec<usize>),
    /// One of the channel sets (0-based).
    ChannelChoice(Vec<Vec<usize>>),
    /// A channel set of a size uniform on `low..=high`, each subset of that size equally likely.
    Subsets(usize, usize),
}

/// Grid or random sampling.
#[derive(Debug, Clone, PartialEq)]
pub enum Design {
    /// Every combination of the axes' values (the last axis varies fastest).
    Grid(Vec<Axis>),
    /// `runs` runs, each parameter drawn from its distribution with counter-based draws from `(seed, run)`.
    Random {
        /// Number of runs.
        runs: usize,
        /// The seed.
        seed: u64,
        /// The distributions, one per parameter.
        distributions: Vec<(ScheduleParameter, Distribution)>,
    },
}

/// Which windows each parameter changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Targets {
    /// Durations (default: every window).
    pub duration: Target,
    /// Resting times (default: the one after window 1).
    pub resting: Target,
    /// Delays (default: every replay window).
    pub delay: Target,
    /// Channel sets (default: every window).
    pub channels: Target,
    /// Magnitudes (default: every window that has one).
    pub magnitude: Target,
}

impl Default for Targets {
    fn default() -> Self {
        Self {
            duration: ScheduleParameter::Duration.default_target(),
            resting: ScheduleParameter::Resting.default_target(),
            delay: ScheduleParameter::Delay.default_target(),
            channels: ScheduleParameter::Channels.default_target(),
            magnitude: ScheduleParameter::Magnitude.default_target(),
        }
    }
}

/// The parameters of one run (only the varied ones are set).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunPoint {
    /// Number of windows.
    pub windows: Option<usize>,
    /// Start of the first window.
    pub start: Option<f64>,
    /// Duration.
    pub duration: Option<f64>,
    /// Resting time.
    pub resting: Option<f64>,
    /// Delay τ.
    pub delay: Option<f64>,
    /// Attacked channels (0-based).
    pub channels: Option<Vec<usize>>,
    /// Magnitude of the non-replay windows.
    pub magnitude: Option<f64>,
}

impl RunPoint {
    /// The value of `parameter` as table text (channels `1;2;3`), or None when not varied.
    pub fn text(&self, parameter: ScheduleParameter) -> Option<String> {
        let seconds = |v: Option<f64>| v.map(resilient_text::number::exact);
        match parameter {
            ScheduleParameter::Windows => self.windows.map(|n| n.to_string()),
            ScheduleParameter::Start => seconds(self.start),
            ScheduleParameter::Duration => seconds(self.duration),
            ScheduleParameter::Resting => seconds(self.resting),
            ScheduleParameter::Delay => seconds(self.delay),
            ScheduleParameter::Channels => self.channels.as_deref().map(channels_text),
            ScheduleParameter::Magnitude => seconds(self.magnitude),
        }
    }

    /// The value of a seconds parameter.
    pub fn seconds(&self, parameter: ScheduleParameter) -> Option<f64> {
        match parameter {
            ScheduleParameter::Start => self.start,
            ScheduleParameter::Duration => self.duration,
            ScheduleParameter::Resting => self.resting,
            ScheduleParameter::Delay => self.delay,
            ScheduleParameter::Windows => self.windows.map(|n| n as f64),
            ScheduleParameter::Channels => None,
            ScheduleParameter::Magnitude => self.magnitude,
        }
    }

    /// `duration = 0.6, resting = 5` for messages.
    pub fn describe(&self) -> String {
        ScheduleParameter::ALL
            .iter()
            .filter_map(|&p| self.text(p).map(|t| format!("{} = {t}", p.keyword())))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The outcome and metrics of one run: one row of the results table.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// The run index.
    pub run: usize,
    /// Its parameters.
    pub point: RunPoint,
    /// Converged (docs/model.md §6).
    pub converged: bool,
    /// When the run diverged, the time.
    pub diverged_at: Option<f64>,
    /// When the run diverged, the offending signal.
    pub diverged_state: Option<String>,
    /// The time the run ended.
    pub end_time: f64,
    /// The largest |x_ik| seen.
    pub max_abs_state: f64,
    /// `max_i max_{t ∈ [T − 1, T]} Σ_k |z_ik|` when the run reached the convergence window.
    pub tail_error: Option<f64>,
    /// MSE_i per subsystem (up to the divergence time if any).
    pub mse: Vec<f64>,
    /// Integrator steps.
    pub steps: u64,
}

/// Told of every finished run (e.g. a progress bar). Called from the worker threads.
pub trait Progress: Sync {
    /// Run `record.run` has finished.
    fn finished(&self, record: &RunRecord);

    /// True when the sweep should stop: no further run starts, and [`run_sweep`] ends with
    /// [`SweepError::Cancelled`] (a user's interrupt). Asked before each run. Default: never.
    fn cancelled(&self) -> bool {
        false
    }
}

impl Progress for () {
    fn finished(&self, _record: &RunRecord) {}
}

/// A validated sweep: the base scenario, the design, the targets.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    base: Scenario,
    design: Design,
    targets: Targets,
    varied: Vec<ScheduleParameter>,
    runs: usize,
}

const STREAMS_PER_PARAMETER: u64 = 1 << 16;

impl SweepPlan {
    /// Validates the design (values in range, at least one parameter, each parameter once, at most
    /// [`MAX_RUNS`] runs) and builds every run's schedule and checks its settings, so that a sweep that cannot be
    /// run in full is rejected before anything runs.
    pub fn new(base: Scenario, design: Design, targets: Targets) -> Result<Self, SweepError> {
        let channel_count = base.system().network().len();
        let (section, mut varied): (&str, Vec<ScheduleParameter>) = match &design {
            Design::Grid(axes) => ("grid", axes.iter().map(|a| a.parameter).collect()),
            Design::Random { distributions, .. } => ("random", distributions.iter().map(|d| d.0).collect()),
        };
        if varied.is_empty() {
            return Err(field(
                section,
                "varies no parameter; give at least one of windows, start, duration, resting, delay, channels",
            ));
        }
        let mut sorted = varied.clone();
        sorted.sort();
        if let Some(pair) = sorted.windows(2).find(|p| p[0] == p[1]) {
            return Err(field(format!("{section}.{}", pair[0].keyword()), "is given twice"));
        }
        varied.sort();
        let runs = match &design {
            Design::Grid(axes) => {
                let mut runs: usize = 1;
                for axis in axes {
                    let name = format!("grid.{}", axis.parameter.keyword());
                    check_axis(&name, axis, channel_count)?;
                    runs = runs.checked_mul(axis.values.len()).filter(|r| *r <= MAX_RUNS).ok_or_else(|| {
                        field("grid", format!("has more than {MAX_RUNS} runs; split it into several sweeps"))
                    })?;
                }
                runs
            }
            Design::Random { runs, distributions, .. } => {
                if *runs == 0 || *runs > MAX_RUNS {
                    return Err(field("random.runs", format!("must be between 1 and {MAX_RUNS}, got {runs}")));
                }
                for (parameter, distribution) in distributions {
                    check_distribution(
                        &format!("random.{}", parameter.keyword()),
                        *parameter,
                        distribution,
                        channel_count,
                    )?;
                }
                *runs
            }
        };
        let plan = Self { base, design, targets, varied, runs };
        plan.preflight()?;
        Ok(plan)
    }

    /// Number of runs.
    pub fn len(&self) -> usize {
        self.runs
    }

    /// True when the sweep has no run (never: a plan has at least one).
    pub fn is_empty(&self) -> bool {
        self.runs == 0
    }

    /// The varied parameters, in table order.
    pub fn varied(&self) -> &[ScheduleParameter] {
        &self.varied
    }

    /// The base scenario.
    pub fn base(&self) -> &Scenario {
        &self.base
    }

    /// The design.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// The targets.
    pub fn targets(&self) -> Targets {
        self.targets
    }

    /// Number of subsystems (MSE columns).
    pub fn subsystems(&self) -> usize {
        self.base.system().network().len()
    }

    /// The parameters of run `run`.
    pub fn point(&self, run: usize) -> RunPoint {
        let mut point = RunPoint::default();
        match &self.design {
            Design::Grid(axes) => {
                let mut rest = run;
                for axis in axes.iter().rev() {
                    let k = rest % axis.values.len();
                    rest /= axis.values.len();
                    set(&mut point, axis.parameter, &axis.values, k);
                }
            }
            Design::Random { seed, distributions, .. } => {
                for (parameter, distribution) in distributions {
                    let stream = STREAMS_PER_PARAMETER * (*parameter as u64);
                    sample(&mut point, *parameter, distribution, *seed, run as u64, stream, self.subsystems());
                }
            }
        }
        point
    }

    /// The schedule change of a run.
    pub fn change(&self, point: &RunPoint) -> ScheduleChange {
        ScheduleChange {
            windows: point.windows,
            start: point.start,
            duration: point.duration.map(|d| (d, self.targets.duration)),
            resting: point.resting.map(|r| (r, self.targets.resting)),
            delay: point.delay.map(|d| (d, self.targets.delay)),
            channels: point.channels.clone().map(|c| (c, self.targets.channels)),
            magnitude: point.magnitude.map(|m| (m, self.targets.magnitude)),
        }
    }

    /// The scenario of the run at `point`.
    fn prepare(&self, point: &RunPoint) -> Result<Scenario, String> {
        let schedule = self
            .change(point)
            .apply(self.base.schedule(), self.subsystems())
            .map_err(|e: VariationError| e.to_string())?;
        self.base.with_schedule(schedule).map_err(|e| e.to_string())
    }

    /// The scenario of run `run`.
    pub fn scenario(&self, run: usize) -> Result<Scenario, SweepError> {
        let point = self.point(run);
        self.prepare(&point).map_err(|message| SweepError::Run { run, point: point.describe(), message })
    }

    fn preflight(&self) -> Result<(), SweepError> {
        let channel_count = self.subsystems();
        let check = |run: usize| -> Option<(RunPoint, String, Option<&'static str>)> {
            let point = self.point(run);
            let result = self
                .change(&point)
                .apply(self.base.schedule(), channel_count)
                .map_err(|e| (e.to_string(), e.parameter()))
                .and_then(|schedule| self.base.check_schedule(&schedule).map_err(|e| (e.to_string(), None)));
            result.err().map(|(message, parameter)| (point, message, parameter))
        };
        let invalid: Vec<usize> = (0..self.runs).into_par_iter().filter(|&r| check(r).is_some()).collect();
        if let Some(&run) = invalid.first() {
            let (point, message, parameter) = check(run).expect("invalid");
            return Err(SweepError::InvalidRuns {
                invalid: invalid.len(),
                total: self.runs,
                run,
                point: point.describe(),
                message,
                parameter,
            });
        }
        Ok(())
    }
}

fn set(point: &mut RunPoint, parameter: ScheduleParameter, values: &AxisValues, k: usize) {
    match values {
        AxisValues::Seconds(v) => set_seconds(point, parameter, v[k]),
        AxisValues::Counts(v) => point.windows = Some(v[k]),
        AxisValues::Channels(v) => point.channels = Some(v[k].clone()),
    }
}

fn set_seconds(point: &mut RunPoint, parameter: ScheduleParameter, value: f64) {
    match parameter {
        ScheduleParameter::Start => point.start = Some(value),
        ScheduleParameter::Duration => point.duration = Some(value),
        ScheduleParameter::Resting => point.resting = Some(value),
        ScheduleParameter::Delay => point.delay = Some(value),
        ScheduleParameter::Windows => point.windows = Some(value as usize),
        ScheduleParameter::Channels => {}
        ScheduleParameter::Magnitude => point.magnitude = Some(value),
    }
}

fn sample(
    point: &mut RunPoint,
    parameter: ScheduleParameter,
    distribution: &Distribution,
    seed: u64,
    run: u64,
    stream: u64,
    channel_count: usize,
) {
    let u = random::unit(seed, run, stream);
    match distribution {
        Distribution::Uniform(low, high) => set_seconds(point, parameter, low + (high - low) * u),
        Distribution::LogUniform(low, high) => {
            let (a, b) = (low.ln(), high.ln());
            set_seconds(point, parameter, (a + (b - a) * u).exp().clamp(*low, *high))
        }
        Distribution::Choice(values) => {
            set_seconds(point, parameter, values[random::index(seed, run, stream, values.len())])
        }
        Distribution::Integers(low, high) => {
            point.windows = Some(low + random::index(seed, run, stream, high - low + 1));
        }
        Distribution::CountChoice(values) => {
            point.windows = Some(values[random::index(seed, run, stream, values.len())])
        }
        Distribution::ChannelChoice(sets) => {
            point.channels = Some(sets[random::index(seed, run, stream, sets.len())].clone())
        }
        Distribution::Subsets(low, high) => {
            let size = low + random::index(seed, run, stream, high - low + 1);
            // A partial Fisher–Yates shuffle of 0..M, one draw per position.
            let mut channels: Vec<usize> = (0..channel_count).collect();
            for position in 0..size {
                let pick = position + random::index(seed, run, stream + 1 + position as u64, channel_count - position);
                channels.swap(position, pick);
            }
            let mut chosen = channels[..size].to_vec();
            chosen.sort_unstable();
            point.channels = Some(chosen);
        }
    }
}

fn check_seconds(name: &str, parameter: ScheduleParameter, values: &[f64]) -> Result<(), SweepError> {
    for (index, &v) in values.iter().enumerate() {
        let ok = v.is_finite()
            && match parameter {
                ScheduleParameter::Duration | ScheduleParameter::Delay => v > 0.0,
                _ => v >= 0.0,
            };
        if !ok {
            let rule = match parameter {
                ScheduleParameter::Duration => "durations must be finite and > 0",
                ScheduleParameter::Delay => "delays τ must be finite and > 0",
                ScheduleParameter::Resting => "resting times must be finite and ≥ 0",
                _ => "start times must be finite and ≥ 0",
            };
            return Err(field_at(name, vec![Part::Index(index)], format!("{rule}, got {}", exact(v))));
        }
    }
    Ok(())
}

fn check_channels(name: &str, index: usize, set: &[usize], channel_count: usize) -> Result<(), SweepError> {
    if set.is_empty() {
        return Err(field_at(
            name,
            vec![Part::Index(index)],
            "a channel set is empty; a window attacks at least one channel",
        ));
    }
    for (k, &c) in set.iter().enumerate() {
        if c >= channel_count {
            return Err(field_at(
                name,
                vec![Part::Index(index), Part::Index(k)],
                format!(
                    "channel {} does not exist (the scenario has {})",
                    c + 1,
                    resilient_text::list::numbered(channel_count, "channel", "channels")
                ),
            ));
        }
        if set[..k].contains(&c) {
            return Err(field_at(
                name,
                vec![Part::Index(index), Part::Index(k)],
                format!("channel {} is listed twice in one set", c + 1),
            ));
        }
    }
    Ok(())
}

fn check_axis(name: &str, axis: &Axis, channel_count: usize) -> Result<(), SweepError> {
    if axis.values.is_empty() {
        return Err(field(name, "has no value"));
    }
    match (&axis.values, axis.parameter) {
        (AxisValues::Seconds(v), p) if !matches!(p, ScheduleParameter::Windows | ScheduleParameter::Channels) => {
            check_seconds(name, p, v)
        }
        (AxisValues::Counts(v), ScheduleParameter::Windows) => {
            match v.iter().position(|&n| n == 0 || n > MAX_WINDOWS) {
                Some(i) if v[i] == 0 => {
                    Err(field_at(name, vec![Part::Index(i)], "the number of windows must be at least 1, got 0"))
                }
                Some(i) => Err(field_at(
                    name,
                    vec![Part::Index(i)],
                    format!("{} windows are more than a schedule may hold ({MAX_WINDOWS})", v[i]),
                )),
                None => Ok(()),
            }
        }
        (AxisValues::Channels(sets), ScheduleParameter::Channels) => {
            sets.iter().enumerate().try_for_each(|(i, s)| check_channels(name, i, s, channel_count))
        }
        _ => Err(field(name, "values of the wrong kind for this parameter")),
    }
}

fn check_distribution(
    name: &str,
    parameter: ScheduleParameter,
    distribution: &Distribution,
    channel_count: usize,
) -> Result<(), SweepError> {
    let seconds = !matches!(parameter, ScheduleParameter::Windows | ScheduleParameter::Channels);
    // The file writes a distribution as `{ uniform = [low, high] }`: its parts are under that key.
    let under = |key: &'static str| {
        move |error: SweepError| match error {
            SweepError::Field { field, message, mut within } => {
                within.insert(0, Part::Key(key));
                SweepError::Field { field, message, within }
            }
            other => other,
        }
    };
    match distribution {
        Distribution::Uniform(low, high) | Distribution::LogUniform(low, high) if seconds => {
            let key = if matches!(distribution, Distribution::LogUniform(..)) { "log_uniform" } else { "uniform" };
            check_seconds(name, parameter, &[*low, *high]).map_err(under(key))?;
            let (a, b) = (exact(*low), exact(*high));
            if low > high {
                return Err(field_at(
                    name,
                    vec![Part::Key(key)],
                    format!("the range [{a}, {b}] is empty (low > high)"),
                ));
            }
            if key == "log_uniform" && *low <= 0.0 {
                return Err(field_at(
                    name,
                    vec![Part::Key(key), Part::Index(0)],
                    format!("log_uniform needs a range above 0, got [{a}, {b}]"),
                ));
            }
            Ok(())
        }
        Distribution::Choice(values) if seconds => {
            if values.is_empty() {
                return Err(field_at(name, vec![Part::Key("choice")], "choice has no value"));
            }
            check_seconds(name, parameter, values).map_err(under("choice"))
        }
        Distribution::Integers(low, high) if parameter == ScheduleParameter::Windows => {
            if *low == 0 {
                return Err(field(name, "the number of windows must be at least 1, got 0"));
            }
            if low > high {
                return Err(field(name, format!("the range [{low}, {high}] is empty (low > high)")));
            }
            if *high > MAX_WINDOWS {
                return Err(field(name, format!("{high} windows are more than a schedule may hold ({MAX_WINDOWS})")));
            }
            Ok(())
        }
        Distribution::CountChoice(values) if parameter == ScheduleParameter::Windows => {
            if values.is_empty() || values.contains(&0) {
                return Err(field(name, "choice needs window counts of at least 1"));
            }
            if let Some(n) = values.iter().find(|&&n| n > MAX_WINDOWS) {
                return Err(field(name, format!("{n} windows are more than a schedule may hold ({MAX_WINDOWS})")));
            }
            Ok(())
        }
        Distribution::ChannelChoice(sets) if parameter == ScheduleParameter::Channels => {
            if sets.is_empty() {
                return Err(field(name, "choice has no channel set"));
            }
            // `{ choice = [[1, 2], [3]] }`: the sets are the list under `choice`.
            sets.iter().enumerate().try_for_each(|(i, s)| {
                check_channels(name, i, s, channel_count).map_err(|error| match error {
                    SweepError::Field { field, message, mut within } => {
                        within.insert(0, Part::Key("choice"));
                        SweepError::Field { field, message, within }
                    }
                    other => other,
                })
            })
        }
        Distribution::Subsets(low, high) if parameter == ScheduleParameter::Channels => {
            if *low == 0 || low > high || *high > channel_count {
                return Err(field(
                    name,
                    format!(
                        "subset sizes [{low}, {high}] must satisfy 1 ≤ low ≤ high ≤ {channel_count} (the channels)"
                    ),
                ));
            }
            Ok(())
        }
        _ => Err(field(name, format!("this distribution does not apply to `{}`", parameter.keyword()))),
    }
}

/// Runs `runs` (indices into `plan`) in parallel on the current rayon pool, telling `progress` of each finished
/// run. The records come back in the order of `runs`.
pub fn run_sweep(plan: &SweepPlan, runs: &[usize], progress: &dyn Progress) -> Result<Vec<RunRecord>, SweepError> {
    runs.par_iter()
        .map(|&run| {
            if progress.cancelled() {
                return Err(SweepError::Cancelled);
            }
            let record = run_one(plan, run)?;
            progress.finished(&record);
            Ok(record)
        })
        .collect()
}

/// Runs run `run` of `plan`.
fn run_one(plan: &SweepPlan, run: usize) -> Result<RunRecord, SweepError> {
    let point = plan.point(run);
    let failure = |message: String| SweepError::Run { run, point: point.describe(), message };
    let scenario = plan.prepare(&point).map_err(failure)?;
    let result = simulate(&scenario).map_err(|e| failure(e.to_string()))?;
    let metrics = result.metrics;
    Ok(RunRecord {
        run,
        converged: metrics.converged,
        diverged_at: metrics.divergence.as_ref().map(|d| d.time),
        diverged_state: metrics.divergence.map(|d| d.state),
        end_time: result.end_time,
        max_abs_state: metrics.max_abs_state,
        tail_error: metrics.tail_error.map(|e| e.into_iter().fold(0.0, f64::max)),
        mse: metrics.mse,
        steps: result.statistics.steps,
        point,
    })
}
