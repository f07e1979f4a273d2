//! The empirical thresholds of the report: which searches it runs ([`THRESHOLD_SEARCHES`]), each search beside its
//! theorem's bound ([`ThresholdEntry`]), with a finer scan around a found duration threshold, and the band where the
//! outcomes alternate when a scan is not monotone.

use resilient_bounds::BoundsReport;
use resilient_cases::PaperScenario;
use resilient_cases::PaperTable;
use resilient_cases::paper::{DELAY, SUBSYSTEMS};
use resilient_experiments::{
    Probe, ScheduleParameter, SearchMethod, SearchSettings, Target, TheoremBound, ThresholdOutcome, ThresholdProblem,
    ThresholdReport,
};
use resilient_simulation::Scenario;
use resilient_text::{list, number};

use crate::reading::Reading;

/// A threshold search of the report: which scenario, which parameter, which windows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThresholdSpec {
    /// The base scenario.
    pub paper: PaperScenario,
    /// The searched parameter.
    pub parameter: ScheduleParameter,
    /// The windows it changes.
    pub target: Target,
}

impl ThresholdSpec {
    /// `bounded-duration-duration`: the stem of its file names.
    pub fn stem(&self) -> String {
        format!("{}-{}", self.paper.short_name(), self.parameter.keyword())
    }

    /// Why the report searches it, in terms of the paper's schedules: `Table I: the largest duration of all six
    /// windows (starts kept) of the bounded-duration schedule`.
    pub fn purpose(&self) -> String {
        let paper = self.paper;
        let table = paper.table().map(|t| format!("Table {}: ", t.numeral())).unwrap_or_default();
        let windows = paper.windows().len();
        let all_channels = paper.attacked_channels().len() == SUBSYSTEMS;
        match (self.parameter, self.target) {
            (ScheduleParameter::Duration, Target::All) if all_channels => format!(
                "{table}the largest duration of {} (starts kept)",
                list::all_of(windows, "all-channel window", "all-channel windows")
            ),
            (ScheduleParameter::Duration, Target::All) if Some(paper) == first_duration_search() => format!(
                "{table}the largest duration of {} (starts kept) of the {paper} schedule",
                list::all_of(windows, "window", "windows")
            ),
            (ScheduleParameter::Duration, Target::All) => {
                format!("{table}the same for the {paper} schedule (its starts differ slightly)")
            }
            (ScheduleParameter::Resting, Target::Window(1)) => {
                let points: Vec<String> = PaperTable::Resting
                    .scenarios()
                    .iter()
                    .filter_map(|p| p.resting_times().first().map(|t| number::short(*t)))
                    .collect();
                format!(
                    "{table}the smallest resting time after window 1 (window 2 shifts with it); the paper's two \
                     resting-time scenarios are the points t_r = {} s of this family",
                    points.join(" s and ")
                )
            }
            (ScheduleParameter::Delay, _) => format!(
                "the largest replay delay τ of the {paper} schedule (the paper fixes τ = {} s; Theorems 1–2 do not \
                 depend on τ)",
                number::short(DELAY)
            ),
            (parameter, target) => format!("{table}{}", parameter.describe(target)),
        }
    }
}

/// The scenario of the first duration search on a partial-channel schedule in [`THRESHOLD_SEARCHES`]: the others are
/// described as "the same".
fn first_duration_search() -> Option<PaperScenario> {
    THRESHOLD_SEARCHES
        .iter()
        .find(|s| s.parameter == ScheduleParameter::Duration && s.paper.attacked_channels().len() < SUBSYSTEMS)
        .map(|s| s.paper)
}

/// The searches of the report.
pub const THRESHOLD_SEARCHES: [ThresholdSpec; 5] = [
    ThresholdSpec {
        paper: PaperScenario::BoundedDuration,
        parameter: ScheduleParameter::Duration,
        target: Target::All,
    },
    ThresholdSpec { paper: PaperScenario::LongDuration, parameter: ScheduleParameter::Duration, target: Target::All },
    ThresholdSpec {
        paper: PaperScenario::SufficientResting,
        parameter: ScheduleParameter::Resting,
        target: Target::Window(1),
    },
    ThresholdSpec {
        paper: PaperScenario::SufficientResting,
        parameter: ScheduleParameter::Duration,
        target: Target::All,
    },
    ThresholdSpec { paper: PaperScenario::BoundedDuration, parameter: ScheduleParameter::Delay, target: Target::All },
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

/// Runs the search `spec` from `base` under `reading`, beside its theorem's bound from the scenario's bounds
/// `analysis` (none when it was not made), and
/// for a duration threshold found, the finer scan around it.
pub fn search(
    base: &Scenario,
    reading: Reading,
    spec: ThresholdSpec,
    analysis: Option<&Result<BoundsReport, String>>,
    search: &SearchSettings,
) -> ThresholdEntry {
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
                    method: search.method,
                };
                Some(problem.run(&probe, bound).map_err(|e| e.to_string()))
            }
            _ => None,
        },
        _ => None,
    };
    ThresholdEntry { spec, reading, bound, bound_note, report, boundary_probe }
}

/// How the searches `entries` (made with `method`) decided their thresholds, in sentences: which integrator
/// bracketed, which one confirmed, how many runs of each, and which searches ran every point with RK4.
pub fn method_text(method: SearchMethod, entries: &[ThresholdEntry]) -> String {
    let reports: Vec<&ThresholdReport> =
        entries.iter().flat_map(|e| e.report.iter().chain(e.boundary_probe.iter().flat_map(|p| p.iter()))).collect();
    let total: usize = reports.iter().map(|r| r.runs).sum();
    let deciding: usize = reports.iter().map(|r| r.method.deciding_runs).sum();
    let SearchMethod::Dp5Bracket { handover_share, handover_at_start, .. } = method else {
        return format!(
            "Every run of every search ({total} runs) is an RK4 run at the scenario's step (`--bracket direct`)."
        );
    };
    let bracketed: Vec<&&ThresholdReport> = reports.iter().filter(|r| r.method.kind == "dp5_bracket").collect();
    let handed_over: usize = bracketed.iter().map(|r| r.method.handed_over).sum();
    let mut direct: Vec<String> = entries
        .iter()
        .filter_map(|e| {
            let report = e.report.as_ref().ok().filter(|r| r.method.kind == "direct")?;
            let why = report.method.fallback.as_deref().unwrap_or("direct");
            Some(format!("{} {} ({}: {why})", e.spec.paper.short_name(), e.spec.parameter.keyword(), e.reading.label()))
        })
        .collect();
    direct.dedup();
    let bracketing = bracketed.first().map_or("DP5".to_string(), |r| r.method.bracketing.clone());
    let confirming = bracketed.first().map_or("RK4".to_string(), |r| r.method.deciding.clone());
    let mut text = format!(
        "The scan and the bisection run with {bracketing}; a DP5 run that has used more than {} times the evaluations \
         RK4 spends to the same time (beyond the first {}) is stopped there and its value run with {confirming} instead ({handed_over} \
         runs: DP5 is cheap where a run converges and dear on the stiff way up to a blow-up). Both ends of the final \
         bracket then run with the scenario's own integrator, {confirming}, and where it disagrees at an end, the \
         bracket is widened from that end and bisected again with it, so every reported threshold lies between a \
         converging and a failing run of {confirming} at most the tolerance apart (`--bracket dp5`, the default; \
         `--bracket direct` runs every point with RK4). The finer scans around the duration thresholds are searched \
         the same way, so the bands where outcomes alternate are of DP5 runs except at the values RK4 ran. {deciding} \
         of the {total} runs are RK4 runs.",
        number::short(handover_share),
        number::short(handover_at_start),
    );
    if !direct.is_empty() {
        text.push_str(&format!(" These searches run every point with RK4: {}.", direct.join(", ")));
    }
    text
}

/// The band of a search whose scan was not monotone: `(first failure, last convergence)`, the values between which
/// the outcome alternates (the last convergence is the scanned value farthest towards the stressful end that still
/// converges). `None` when the scan was monotone or no threshold was found.
pub fn boundary_band(report: &ThresholdReport) -> Option<(f64, f64)> {
    let ThresholdOutcome::Found { converges, fails } = report.search.outcome else { return None };
    let again = report.search.converges_again_at.iter().copied();
    let last = if report.larger_is_worse { again.fold(f64::NAN, f64::max) } else { again.fold(f64::NAN, f64::min) };
    let beyond = if report.larger_is_worse { last > converges } else { last < converges };
    beyond.then_some((fails, last))
}

/// The band over every run of several searches of one parameter (a search and the finer scan around its
/// threshold): `(first failure, last convergence)` — the mildest value that failed and the most severe one that
/// converged — when they overlap (the outcome alternates between them), `None` when every failing run is more
/// severe than every converging one.
pub fn band_over_runs(reports: &[&ThresholdReport]) -> Option<(f64, f64)> {
    let larger_is_worse = reports.first()?.larger_is_worse;
    let severity = |v: f64| if larger_is_worse { v } else { -v };
    // A value that the deciding integrator ran again to confirm a bracket counts with its verdict.
    let runs = reports.iter().flat_map(|r| {
        let confirmed = |p: &&Probe| r.search.confirmation.iter().any(|c| c.value == p.value);
        r.search.scan.iter().chain(&r.search.bisection).filter(move |p| !confirmed(p)).chain(&r.search.confirmation)
    });
    let (mut first_failure, mut last_convergence): (Option<f64>, Option<f64>) = (None, None);
    for run in runs {
        let slot = if run.converged { &mut last_convergence } else { &mut first_failure };
        let better = match *slot {
            None => true,
            Some(current) if run.converged => severity(run.value) > severity(current),
            Some(current) => severity(run.value) < severity(current),
        };
        if better {
            *slot = Some(run.value);
        }
    }
    match (first_failure, last_convergence) {
        (Some(f), Some(c)) if severity(f) < severity(c) => Some((f, c)),
        _ => None,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use resilient_experiments::{MethodReport, Search, SearchRange, Target};

    use super::*;

    /// A run at `value` that converged or not (no divergence time, no tail error).
    fn probe(value: f64, converged: bool) -> Probe {
        Probe { value, converged, diverged_at: None, tail_error: None, handed_over: false }
    }

    /// A duration search of the bounded-duration schedule with a threshold at 0.1992 s, converging again at
    /// `converges_again_at`.
    pub(crate) fn duration_search(converges_again_at: Vec<f64>) -> ThresholdReport {
        ThresholdReport {
            scenario: "paper:bounded-duration".into(),
            parameter: ScheduleParameter::Duration,
            target: Target::All,
            larger_is_worse: true,
            description: "the duration of every window (starts kept)".into(),
            range: SearchRange { low: 0.15, high: 0.3, low_reason: String::new(), high_reason: String::new() },
            tolerance: 1e-3,
            method: MethodReport {
                kind: "direct",
                bracketing: "RK4 dt = 0.001 s".into(),
                deciding: "RK4 dt = 0.001 s".into(),
                deciding_runs: 4,
                handed_over: 0,
                reused: 0,
                fallback: None,
                text: "scan and bisection with RK4 dt = 0.001 s: 4 runs".into(),
            },
            search: Search {
                scan: vec![probe(0.15, true), probe(0.2, false), probe(0.234, true), probe(0.3, false)],
                bisection: vec![],
                confirmation: vec![],
                outcome: ThresholdOutcome::Found { converges: 0.1992, fails: 0.2 },
                converges_again_at,
            },
            empirical: Some(0.1992),
            comparison: None,
            bound_note: None,
            benign_failure: None,
            runs: 4,
            wall_seconds: 0.1,
        }
    }

    #[test]
    fn a_non_monotone_scan_has_a_band() {
        assert_eq!(boundary_band(&duration_search(vec![0.234])), Some((0.2, 0.234)));
        assert_eq!(boundary_band(&duration_search(vec![0.18])), None, "converging again below the threshold");
        assert_eq!(boundary_band(&duration_search(vec![])), None);
    }

    #[test]
    fn purposes_name_the_paper_schedules() {
        let purposes: Vec<String> = THRESHOLD_SEARCHES.iter().map(ThresholdSpec::purpose).collect();
        assert_eq!(
            purposes[0],
            "Table I: the largest duration of all six windows (starts kept) of the bounded-duration schedule"
        );
        assert_eq!(purposes[1], "Table I: the same for the long-duration schedule (its starts differ slightly)");
        assert!(purposes[2].ends_with("the points t_r = 5.5 s and 5.8 s of this family"), "{}", purposes[2]);
        assert_eq!(purposes[3], "Table II: the largest duration of both all-channel windows (starts kept)");
        assert!(purposes[4].contains("the paper fixes τ = 0.18 s"), "{}", purposes[4]);
    }

    /// The band over a monotone search and a finer scan around its threshold that fails at its own lower end and
    /// converges again above the threshold: the mildest failure and the most severe convergence of both.
    #[test]
    fn the_band_spans_every_run_of_a_search_and_its_probe() {
        let mut search = duration_search(vec![]);
        search.search.scan = vec![probe(0.15, true), probe(0.3, false)];
        search.search.bisection = vec![probe(0.2, true), probe(0.25, false), probe(0.22, true)];
        assert_eq!(band_over_runs(&[&search]), None, "monotone: every failure beyond every convergence");
        let mut finer = duration_search(vec![]);
        finer.search.scan = vec![probe(0.19, false), probe(0.21, true), probe(0.24, true), probe(0.26, false)];
        finer.search.bisection.clear();
        assert_eq!(band_over_runs(&[&search, &finer]), Some((0.19, 0.24)));
        // Resting times: smaller is worse, so the mildest failure is the largest failing value.
        let mut resting = duration_search(vec![]);
        resting.larger_is_worse = false;
        resting.search.scan = vec![probe(5.0, true), probe(3.0, false), probe(2.0, true), probe(1.0, false)];
        resting.search.bisection.clear();
        assert_eq!(band_over_runs(&[&resting]), Some((3.0, 2.0)));
    }
}
