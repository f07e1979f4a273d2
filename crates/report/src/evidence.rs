//! The evidence of `resilient paper`: the five scenarios run under every reading, the bounds of Theorems 1–2 of
//! each anomaly scenario, and the threshold searches, each stage in parallel (rayon). The claims are checked
//! against it ([`crate::claims`]); it knows nothing of them.

use std::time::Instant;

use rayon::prelude::*;
use resilient_bounds::{AnalysisOptions, BoundsReport, analyse_all};
use resilient_cases::PaperScenario;
use resilient_experiments::ScheduleParameter;
use resilient_output::RunSummary;
use resilient_simulation::{Scenario, simulate};
use resilient_text::number;

use crate::ReportError;
use crate::reading::Reading;
use crate::run::{Outcome, PaperRun, scenario, simulate_command};
use crate::settings::ReportSettings;
use crate::thresholds::{THRESHOLD_SEARCHES, ThresholdEntry, ThresholdSpec, search};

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

/// How long a stage took.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    /// The stage.
    pub stage: String,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// Everything the report's claims are checked against: the runs, the bounds and the threshold searches.
#[derive(Debug, Clone)]
pub struct Evidence {
    /// The settings.
    pub settings: ReportSettings,
    /// The runs: every reading × the five scenarios, readings in order, scenarios in the paper's order.
    pub runs: Vec<PaperRun>,
    /// The bounds of the four anomaly scenarios under every reading.
    pub bounds: Vec<BoundsEntry>,
    /// The threshold searches (empty when skipped).
    pub thresholds: Vec<ThresholdEntry>,
    /// The reading space searched (`--explore`), one result per reading.
    pub reading_space: Option<Vec<resilient_experiments::readings::ReadingResult>>,
    /// The stages' wall times.
    pub timings: Vec<Timing>,
    /// Worker threads.
    pub threads: usize,
    /// When gathering started.
    pub started: Instant,
}

impl Evidence {
    /// The number of stages of `resilient paper` under these settings (its progress lines count them): the runs,
    /// the bounds, the thresholds when searched, and writing.
    pub fn stages(settings: &ReportSettings) -> usize {
        3 + usize::from(settings.thresholds.is_some()) + usize::from(settings.explore)
    }

    /// Runs everything, reporting each stage through `progress`.
    pub fn gather(settings: &ReportSettings, progress: &(dyn Fn(&str) + Sync)) -> Result<Self, ReportError> {
        settings.validate()?;
        let started = Instant::now();
        let threads = rayon::current_num_threads();
        let mut timings = Vec::new();
        let stages = Self::stages(settings);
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
                Ok(PaperRun { paper, reading, command, scenario: scenario.clone(), result, summary })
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
        // Under one reading the four anomaly scenarios differ only in their schedules: one baseline run serves them.
        let analysed: Vec<Scenario> = anomalous.iter().map(|&k| scenarios[k].clone()).collect();
        let bounds: Vec<BoundsEntry> = anomalous
            .iter()
            .zip(analyse_all(&analysed, &options))
            .map(|(&k, report)| BoundsEntry {
                reading: pairs[k].0,
                paper: pairs[k].1,
                report: report.map_err(|e| e.to_string()),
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
        if let Some(settings_of_search) = &settings.thresholds {
            let jobs: Vec<(Reading, ThresholdSpec)> =
                settings.readings.iter().flat_map(|&r| THRESHOLD_SEARCHES.map(|s| (r, s))).collect();
            progress(&format!(
                "[3/{stages}] empirical thresholds: {} searches ({} per reading; tolerance {} s, {} scan points)",
                jobs.len(),
                THRESHOLD_SEARCHES.len(),
                number::short(settings_of_search.tolerance),
                settings_of_search.points
            ));
            let clock = Instant::now();
            let done = std::sync::atomic::AtomicUsize::new(0);
            // The searches under a switching robust law start first: their bracket confirmations are the longest
            // chains of runs one after the other (DP5 is a poor guide to RK4's chattering), and started last they
            // would leave a core idle at the end of the stage. The results keep the jobs' order.
            let switching = |&(reading, spec): &(Reading, ThresholdSpec)| {
                let k = pairs.iter().position(|&p| p == (reading, spec.paper)).expect("every pair runs");
                scenarios[k].system().controllers().iter().any(|c| c.robust_law().switches())
            };
            let mut order: Vec<usize> = (0..jobs.len()).collect();
            order.sort_by_key(|&j| !switching(&jobs[j]));
            let mut started: Vec<(usize, ThresholdEntry)> = order
                .par_iter()
                .map(|&j| (j, jobs[j]))
                .map(|(j, (reading, spec))| {
                    let k = pairs.iter().position(|&p| p == (reading, spec.paper)).expect("every pair runs");
                    let analysis =
                        bounds.iter().find(|b| b.paper == spec.paper && b.reading == reading).map(|b| &b.report);
                    let entry = search(&scenarios[k], reading, spec, analysis, settings_of_search);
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
                    (j, entry)
                })
                .collect();
            started.sort_by_key(|&(j, _)| j);
            thresholds = started.into_iter().map(|(_, entry)| entry).collect();
            timings.push(Timing { stage: "thresholds".into(), seconds: clock.elapsed().as_secs_f64() });
        }
        let mut reading_space = None;
        if settings.explore {
            use resilient_experiments::readings::{ExploreOptions, Reading as OpenChoices, explore};
            let all = OpenChoices::all();
            let stage = stages - 1;
            progress(&format!(
                "[{stage}/{stages}] the reading space: {} readings × 5 scenarios (resilient readings)",
                all.len()
            ));
            let clock = Instant::now();
            let never = std::sync::atomic::AtomicBool::new(false);
            let results = explore(&all, &ExploreOptions { horizon: settings.horizon }, &|_, _| {}, &never)
                .map_err(|e| ReportError::Input(e.to_string()))?;
            progress(&format!("      {} readings in {:.1} s", results.len(), clock.elapsed().as_secs_f64()));
            timings.push(Timing { stage: "reading space".into(), seconds: clock.elapsed().as_secs_f64() });
            reading_space = Some(results);
        }
        Ok(Self { settings: settings.clone(), runs, bounds, thresholds, reading_space, timings, threads, started })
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
