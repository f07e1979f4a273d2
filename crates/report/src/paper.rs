//! Running the case study of Section V: the five scenarios under every reading, the bounds of Theorems 1–2 and
//! the empirical thresholds, each stage in parallel.

use std::time::Instant;

use rayon::prelude::*;
use resilient_bounds::{AnalysisOptions, BoundsReport, analyse};
use resilient_cases::PaperScenario;
use resilient_experiments::{
    ScheduleParameter, SearchSettings, Target, TheoremBound, ThresholdError, ThresholdOutcome, ThresholdProblem,
    ThresholdReport,
};
use resilient_output::RunSummary;
use resilient_simulation::{Overrides, Scenario, Trajectory, simulate};

use crate::ReportError;
use crate::claims::{Claim, claims};
use crate::reading::Reading;
use resilient_text::number;

/// What `resilient paper` runs.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportSettings {
    /// The readings of the open choices (default: all four, the defaults first).
    pub readings: Vec<Reading>,
    /// A horizon instead of the paper's 15 s (for quick checks; the report says so).
    pub horizon: Option<f64>,
    /// An RK4 step instead of 1e-3 s.
    pub dt: Option<f64>,
    /// The threshold searches' settings; `None` skips them.
    pub thresholds: Option<SearchSettings>,
    /// The command line, for the manifest and the report.
    pub command: String,
}

impl Default for ReportSettings {
    fn default() -> Self {
        Self {
            readings: Reading::ALL.to_vec(),
            horizon: None,
            dt: None,
            thresholds: Some(SearchSettings::default()),
            command: "resilient paper".into(),
        }
    }
}

impl ReportSettings {
    /// Checks the settings (the readings include the defaults, the horizon and step are positive numbers).
    pub fn validate(&self) -> Result<(), ReportError> {
        if self.readings.first() != Some(&Reading::Defaults) {
            return Err(ReportError::Settings("the readings must start with the defaults (`default`)".into()));
        }
        for (k, r) in self.readings.iter().enumerate() {
            if self.readings[..k].contains(r) {
                return Err(ReportError::Settings(format!("the reading `{r}` is given twice")));
            }
        }
        for (name, value) in [("horizon", self.horizon), ("dt", self.dt)] {
            if let Some(v) = value
                && !(v.is_finite() && v > 0.0)
            {
                return Err(ReportError::Settings(format!("--{name} must be a finite number > 0, got {v}")));
            }
        }
        if let Some(search) = &self.thresholds {
            // The same checks the searches make, before anything runs (a bad value would fail every search).
            search.validate().map_err(|error| match error {
                ThresholdError::Setting { field, message } => {
                    ReportError::Settings(format!("{} {message}", SearchSettings::flag(field)))
                }
                other => ReportError::Settings(other.to_string()),
            })?;
        }
        Ok(())
    }

    /// The flags that repeat these settings on `resilient simulate` (`--horizon 3 --dt 0.005`).
    pub fn simulate_flags(&self) -> Vec<String> {
        let mut flags = Vec::new();
        if let Some(h) = self.horizon {
            flags.extend(["--horizon".to_string(), number::exact(h)]);
        }
        if let Some(dt) = self.dt {
            flags.extend(["--dt".to_string(), number::exact(dt)]);
        }
        flags
    }

    /// True when the run differs from the paper's setting (a shorter horizon, another step).
    pub fn is_shortened(&self) -> bool {
        self.horizon.is_some() || self.dt.is_some()
    }
}

/// A paper scenario under a reading and the report's settings.
pub fn scenario(paper: PaperScenario, reading: Reading, settings: &ReportSettings) -> Result<Scenario, ReportError> {
    let overrides = Overrides { horizon: settings.horizon, dt: settings.dt, ..reading.overrides() };
    overrides.apply(&paper.scenario()).map_err(|e| ReportError::Settings(e.to_string()))
}

/// The `resilient simulate` command that repeats one run.
pub fn simulate_command(paper: PaperScenario, reading: Reading, settings: &ReportSettings) -> String {
    let mut parts = vec!["resilient".to_string(), "simulate".into(), paper.name().into()];
    parts.extend(reading.flags().iter().map(|f| f.to_string()));
    parts.extend(settings.simulate_flags());
    parts.join(" ")
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Converged (docs/model.md §6).
    Converged,
    /// Stayed bounded without meeting the convergence test: the largest tail error Σ_k |z_ik| over `[T − 1, T]`.
    Bounded {
        /// max_i max_{t ∈ [T−1, T]} Σ_k |z_ik|.
        tail_error: f64,
    },
    /// Diverged.
    Diverged {
        /// When.
        time: f64,
        /// The signal that crossed the threshold or became non-finite.
        state: String,
        /// The largest plant state just before a value became non-finite.
        largest: Option<(String, f64)>,
    },
}

impl Outcome {
    /// True when the run did not diverge (the paper's "bounded").
    pub fn is_bounded(&self) -> bool {
        !matches!(self, Outcome::Diverged { .. })
    }

    /// `converged`, `bounded, not converged (…)`, `diverged at t = 2.921 s`.
    pub fn short_text(&self) -> String {
        match self {
            Outcome::Converged => "converged".into(),
            Outcome::Bounded { tail_error } => {
                format!("bounded, not converged (tail Σ|z| = {})", number::short(*tail_error))
            }
            Outcome::Diverged { time, .. } => format!("diverged at t = {} s", number::short(*time)),
        }
    }

    /// The subsystem that escaped first, when the run diverged and the summary says which state was largest.
    pub fn escaped_subsystem(&self) -> Option<usize> {
        let Outcome::Diverged { state, largest, .. } = self else { return None };
        let name = largest.as_ref().map_or(state.as_str(), |(s, _)| s.as_str());
        name.strip_prefix('x')?.split_once('_')?.0.parse().ok()
    }
}

/// One run of the case study.
#[derive(Debug, Clone)]
pub struct PaperRun {
    /// The scenario.
    pub paper: PaperScenario,
    /// The reading.
    pub reading: Reading,
    /// The `resilient simulate` command that repeats it.
    pub command: String,
    /// What it reports.
    pub summary: RunSummary,
    /// Its trajectory.
    pub trajectory: Trajectory,
}

impl PaperRun {
    /// How it ended.
    pub fn outcome(&self) -> Outcome {
        let s = &self.summary;
        match &s.diverged {
            Some(d) => Outcome::Diverged {
                time: d.time,
                state: d.state.clone(),
                largest: d.largest_state.clone().zip(d.largest_value),
            },
            None if s.converged => Outcome::Converged,
            None => Outcome::Bounded {
                tail_error: s.tail_error.as_ref().map_or(0.0, |e| e.iter().copied().fold(0.0, f64::max)),
            },
        }
    }

    /// MSE of x_i1 per subsystem (up to the divergence time if any).
    pub fn mse(&self) -> &[f64] {
        &self.summary.mse
    }

    /// Where the run's files go, relative to the report: `runs/default/bounded-duration`.
    pub fn directory(&self) -> String {
        format!("runs/{}/{}", self.reading.keyword(), self.paper.short_name())
    }
}

/// The bounds of one scenario under one reading.
#[derive(Debug, Clone)]
pub struct BoundsEntry {
    /// The scenario.
    pub paper: PaperScenario,
    /// The reading.
    pub reading: Reading,
    /// The analysis, or why it could not be made.
    pub report: Result<BoundsReport, String>,
}

/// A threshold search of the report: which scenario, which parameter, which windows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThresholdSpec {
    /// The base scenario.
    pub paper: PaperScenario,
    /// The searched parameter.
    pub parameter: ScheduleParameter,
    /// The windows it changes.
    pub target: Target,
    /// Why the report searches it.
    pub purpose: &'static str,
}

impl ThresholdSpec {
    /// `bounded-duration-duration`: the stem of its file names.
    pub fn stem(&self) -> String {
        format!("{}-{}", self.paper.short_name(), self.parameter.keyword())
    }
}

/// The searches of the report.
pub const THRESHOLD_SPECS: [ThresholdSpec; 5] = [
    ThresholdSpec {
        paper: PaperScenario::BoundedDuration,
        parameter: ScheduleParameter::Duration,
        target: Target::All,
        purpose: "Table I: the largest duration of all six windows (starts kept) of the bounded-duration schedule",
    },
    ThresholdSpec {
        paper: PaperScenario::LongDuration,
        parameter: ScheduleParameter::Duration,
        target: Target::All,
        purpose: "Table I: the same for the long-duration schedule (its starts differ slightly)",
    },
    ThresholdSpec {
        paper: PaperScenario::SufficientResting,
        parameter: ScheduleParameter::Resting,
        target: Target::Window(1),
        purpose: "Table II: the smallest resting time after window 1 (window 2 shifts with it); the paper's two \
                  resting-time scenarios are the points t_r = 5.5 s and 5.8 s of this family",
    },
    ThresholdSpec {
        paper: PaperScenario::SufficientResting,
        parameter: ScheduleParameter::Duration,
        target: Target::All,
        purpose: "Table II: the largest duration of both all-channel windows (starts kept)",
    },
    ThresholdSpec {
        paper: PaperScenario::BoundedDuration,
        parameter: ScheduleParameter::Delay,
        target: Target::All,
        purpose: "the largest replay delay τ of the bounded-duration schedule (the paper fixes τ = 0.18 s; \
                  Theorems 1–2 do not depend on τ)",
    },
];

/// One threshold search under one reading, beside the theorem's bound.
#[derive(Debug, Clone)]
pub struct ThresholdEntry {
    /// The search.
    pub spec: ThresholdSpec,
    /// The reading.
    pub reading: Reading,
    /// The theorem's bound it is compared with (Theorem 1 for durations, Theorem 2 for resting times).
    pub bound: Option<TheoremBound>,
    /// Why there is no bound, when there is none.
    pub bound_note: Option<String>,
    /// The search, or why it could not be made.
    pub report: Result<ThresholdReport, String>,
    /// For a duration threshold that was found: a finer scan around it ([`PROBE_POINTS`] points over
    /// `[0.85·t_d, 1.1·t_fail]`), which shows whether the boundary is sharp or a band where outcomes alternate.
    pub boundary_probe: Option<Result<ThresholdReport, String>>,
}

/// Scan points of the finer scan around a found duration threshold ([`ThresholdEntry::boundary_probe`]).
pub const PROBE_POINTS: usize = 36;

impl ThresholdEntry {
    /// The empirical threshold in words: `t_d = 0.2345 s (fails at 0.2353 s)`, `none: converges down to 0 s`.
    pub fn threshold_text(&self) -> String {
        let report = match &self.report {
            Ok(r) => r,
            Err(e) => return format!("not searched: {e}"),
        };
        let symbol = self.spec.parameter.symbol();
        let s = |v: f64| format!("{} s", number::short(v));
        match report.search.outcome {
            ThresholdOutcome::Found { converges, fails } => {
                format!("{symbol} = {} (fails at {})", s(converges), s(fails))
            }
            ThresholdOutcome::NeverFails { up_to } => {
                let direction = if report.parameter == ScheduleParameter::Resting { "down to" } else { "up to" };
                format!("none: converges {direction} {symbol} = {}", s(up_to))
            }
            ThresholdOutcome::FailsEverywhere { at } => format!("none: fails already at {symbol} = {}", s(at)),
        }
    }

    /// The conservativeness of the theorem: `≈ 1.5e5`, `> 3.0e6`, `unbounded: …`, `no comparison: …`, or why there
    /// is none.
    pub fn ratio_text(&self) -> String {
        let Ok(report) = &self.report else { return "–".into() };
        let Some(comparison) = &report.comparison else {
            return self.bound_note.clone().map_or("–".into(), |n| format!("– ({n})"));
        };
        match comparison.ratio_log10 {
            Some(log10) => {
                let relation =
                    if comparison.relation == "=" { "≈ ".to_string() } else { format!("{} ", comparison.relation) };
                let ratio = if log10.abs() < 300.0 {
                    number::paper(10f64.powf(log10))
                } else {
                    format!("10^{}", log10.round())
                };
                format!("{relation}{ratio}")
            }
            // `unbounded: …` or `no comparison: …`.
            None => comparison.note.clone().unwrap_or_else(|| "–".into()),
        }
    }

    /// The empirical threshold, when one was found.
    pub fn empirical(&self) -> Option<f64> {
        self.report.as_ref().ok().and_then(|r| r.empirical)
    }
}

/// How long each stage took.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    /// The stage.
    pub stage: String,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// Everything the report says, before it is written.
#[derive(Debug, Clone)]
pub struct PaperReport {
    /// The settings.
    pub settings: ReportSettings,
    /// The runs: every reading × the five scenarios, readings in order, scenarios in the paper's order.
    pub runs: Vec<PaperRun>,
    /// The bounds of the four anomaly scenarios under every reading.
    pub bounds: Vec<BoundsEntry>,
    /// The threshold searches (empty when skipped).
    pub thresholds: Vec<ThresholdEntry>,
    /// The paper's claims, checked.
    pub claims: Vec<Claim>,
    /// The stages' wall times.
    pub timings: Vec<Timing>,
    /// Worker threads.
    pub threads: usize,
    /// When the build started.
    pub started: Instant,
}

impl PaperReport {
    /// Runs everything, reporting each stage through `progress`.
    pub fn build(settings: &ReportSettings, progress: &(dyn Fn(&str) + Sync)) -> Result<Self, ReportError> {
        settings.validate()?;
        let started = Instant::now();
        let threads = rayon::current_num_threads();
        let mut timings = Vec::new();
        let stages = if settings.thresholds.is_some() { 4 } else { 3 };
        let pairs: Vec<(Reading, PaperScenario)> =
            settings.readings.iter().flat_map(|&r| PaperScenario::ALL.map(|p| (r, p))).collect();
        let scenarios: Vec<Scenario> =
            pairs.iter().map(|&(r, p)| scenario(p, r, settings)).collect::<Result<_, _>>()?;

        progress(&format!(
            "[1/{stages}] simulating {} scenarios × {} readings ({} runs, {threads} threads)",
            PaperScenario::ALL.len(),
            settings.readings.len(),
            pairs.len()
        ));
        let clock = Instant::now();
        let runs: Vec<PaperRun> = pairs
            .par_iter()
            .zip(&scenarios)
            .map(|(&(reading, paper), scenario)| {
                let result =
                    simulate(scenario).map_err(|e| ReportError::Simulation(format!("{}: {e}", paper.name())))?;
                let command = simulate_command(paper, reading, settings);
                let summary = RunSummary::new(scenario, &result, command.clone());
                Ok(PaperRun { paper, reading, command, summary, trajectory: result.trajectory })
            })
            .collect::<Result<_, ReportError>>()?;
        timings.push(Timing { stage: "simulations".into(), seconds: clock.elapsed().as_secs_f64() });
        let diverged = runs.iter().filter(|r| !r.outcome().is_bounded()).count();
        let converged = runs.iter().filter(|r| r.outcome() == Outcome::Converged).count();
        let bounded = runs.len() - converged - diverged;
        progress(&format!(
            "      {} runs in {:.2} s: {converged} converged, {bounded} bounded but not converged, {diverged} diverged",
            runs.len(),
            clock.elapsed().as_secs_f64(),
        ));

        let anomalous: Vec<usize> = (0..pairs.len()).filter(|&k| pairs[k].1 != PaperScenario::Baseline).collect();
        progress(&format!(
            "[2/{stages}] resilience bounds (Theorems 1–2) of {} scenarios × {} readings",
            PaperScenario::ALL.len() - 1,
            settings.readings.len()
        ));
        let clock = Instant::now();
        let options = AnalysisOptions::default();
        let bounds: Vec<BoundsEntry> = anomalous
            .par_iter()
            .map(|&k| BoundsEntry {
                reading: pairs[k].0,
                paper: pairs[k].1,
                report: analyse(&scenarios[k], &options).map_err(|e| e.to_string()),
            })
            .collect();
        timings.push(Timing { stage: "bounds".into(), seconds: clock.elapsed().as_secs_f64() });
        if let Some(entry) = bounds.iter().find(|b| b.reading == Reading::Defaults && b.report.is_ok()) {
            let report = entry.report.as_ref().expect("checked");
            progress(&format!(
                "      {} (defaults) in {:.2} s",
                report.duration.t_d_bound.equation("Theorem 1: t_d*"),
                clock.elapsed().as_secs_f64()
            ));
        }

        let mut thresholds = Vec::new();
        if let Some(search) = &settings.thresholds {
            let jobs: Vec<(Reading, ThresholdSpec)> =
                settings.readings.iter().flat_map(|&r| THRESHOLD_SPECS.map(|s| (r, s))).collect();
            progress(&format!(
                "[3/{stages}] empirical thresholds: {} searches ({} per reading; tolerance {} s, {} scan points)",
                jobs.len(),
                THRESHOLD_SPECS.len(),
                number::short(search.tolerance),
                search.points
            ));
            let clock = Instant::now();
            let done = std::sync::atomic::AtomicUsize::new(0);
            thresholds = jobs
                .par_iter()
                .map(|&(reading, spec)| {
                    let k = pairs.iter().position(|&p| p == (reading, spec.paper)).expect("every pair runs");
                    let entry = threshold(&scenarios[k], reading, spec, &bounds, search);
                    let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                    let runs = entry.report.as_ref().map_or(0, |r| r.runs);
                    progress(&format!(
                        "      {n:>2}/{}  {:<10} {:<21} {:<8} {} ({runs} runs)",
                        jobs.len(),
                        reading.keyword(),
                        spec.paper.short_name(),
                        spec.parameter.keyword(),
                        entry.threshold_text()
                    ));
                    entry
                })
                .collect();
            timings.push(Timing { stage: "thresholds".into(), seconds: clock.elapsed().as_secs_f64() });
        }
        let mut report = Self {
            settings: settings.clone(),
            runs,
            bounds,
            thresholds,
            claims: Vec::new(),
            timings,
            threads,
            started,
        };
        report.claims = claims(&report);
        Ok(report)
    }

    /// The run of a scenario under a reading.
    pub fn run(&self, paper: PaperScenario, reading: Reading) -> Option<&PaperRun> {
        self.runs.iter().find(|r| r.paper == paper && r.reading == reading)
    }

    /// The bounds of a scenario under a reading, when the analysis succeeded.
    pub fn bounds_of(&self, paper: PaperScenario, reading: Reading) -> Option<&BoundsReport> {
        self.bounds.iter().find(|b| b.paper == paper && b.reading == reading).and_then(|b| b.report.as_ref().ok())
    }

    /// A threshold search under a reading.
    pub fn threshold_of(
        &self,
        paper: PaperScenario,
        parameter: ScheduleParameter,
        reading: Reading,
    ) -> Option<&ThresholdEntry> {
        self.thresholds.iter().find(|t| t.spec.paper == paper && t.spec.parameter == parameter && t.reading == reading)
    }
}

fn threshold(
    base: &Scenario,
    reading: Reading,
    spec: ThresholdSpec,
    bounds: &[BoundsEntry],
    search: &SearchSettings,
) -> ThresholdEntry {
    let analysis = bounds.iter().find(|b| b.paper == spec.paper && b.reading == reading).map(|b| &b.report);
    let bound = resilient_bounds::Theorem::bounding(spec.parameter).and_then(|_| match analysis {
        None => Err("no analysis".to_string()),
        Some(Err(e)) => Err(format!("the analysis failed: {e}")),
        Some(Ok(report)) => report.bound_for(spec.parameter, spec.target),
    });
    let (bound, bound_note) = match bound {
        Ok(bound) => (Some(bound), None),
        Err(note) => (None, Some(note)),
    };
    let problem = ThresholdProblem::new(base, spec.parameter, Some(spec.target));
    let report =
        problem.as_ref().map_err(|e| e.to_string()).and_then(|p| p.run(search, bound).map_err(|e| e.to_string()));
    // A found duration threshold comes from a coarse scan and a bisection, which assume one switch from converging
    // to failing; a finer scan around it tests that assumption.
    let boundary_probe = match (&problem, &report) {
        (Ok(problem), Ok(found)) if spec.parameter == ScheduleParameter::Duration => match found.search.outcome {
            ThresholdOutcome::Found { converges, fails } => {
                let probe = SearchSettings {
                    tolerance: search.tolerance,
                    points: PROBE_POINTS,
                    minimum: Some(0.85 * converges),
                    maximum: Some((1.1 * fails).min(found.range.high)),
                };
                Some(problem.run(&probe, bound).map_err(|e| e.to_string()))
            }
            _ => None,
        },
        _ => None,
    };
    ThresholdEntry { spec, reading, bound, bound_note, report, boundary_probe }
}
