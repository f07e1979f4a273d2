//! The claims of Section V, one by one, checked against our runs under every reading.

use resilient_cases::PaperScenario;
use resilient_experiments::{ScheduleParameter, ThresholdOutcome, ThresholdReport};
use serde::Serialize;

use crate::paper::{Outcome, PaperReport, PaperRun};
use crate::reading::Reading;
use resilient_text::number;

/// Whether a claim of the paper holds in our runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// It holds.
    Reproduces,
    /// Part of it holds.
    Partly,
    /// It does not hold.
    DoesNotReproduce,
    /// It was not checked (e.g. the threshold searches were skipped).
    NotTested,
}

impl Verdict {
    /// `reproduces`, `partly`, `does not reproduce`, `not tested`.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Reproduces => "reproduces",
            Verdict::Partly => "partly",
            Verdict::DoesNotReproduce => "does not reproduce",
            Verdict::NotTested => "not tested",
        }
    }
}

/// A claim checked under one reading.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimCheck {
    /// The reading.
    pub reading: Reading,
    /// The verdict.
    pub verdict: Verdict,
    /// The evidence: numbers and figure references.
    pub evidence: String,
}

/// A claim of the paper and its checks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// A short identifier (`fig7-bounded-stable`).
    pub id: &'static str,
    /// Where the paper makes it.
    pub source: &'static str,
    /// The claim, in the paper's terms.
    pub statement: String,
    /// What the paper reports for it.
    pub paper: String,
    /// One check per reading, the defaults first.
    pub checks: Vec<ClaimCheck>,
}

impl Claim {
    /// The check under `reading`.
    pub fn check(&self, reading: Reading) -> Option<&ClaimCheck> {
        self.checks.iter().find(|c| c.reading == reading)
    }

    /// The check under the defaults.
    pub fn defaults(&self) -> &ClaimCheck {
        self.check(Reading::Defaults).expect("every claim is checked under the defaults")
    }

    /// Under which readings it reproduces, in words: `none of the 4 readings`, `all 4 readings`, `one, norm1`.
    pub fn across_readings(&self) -> String {
        let tested: Vec<&ClaimCheck> = self.checks.iter().filter(|c| c.verdict != Verdict::NotTested).collect();
        if tested.is_empty() {
            return "not tested".into();
        }
        let holding: Vec<&str> =
            tested.iter().filter(|c| c.verdict == Verdict::Reproduces).map(|c| c.reading.keyword()).collect();
        let partly: Vec<&str> =
            tested.iter().filter(|c| c.verdict == Verdict::Partly).map(|c| c.reading.keyword()).collect();
        let n = tested.len();
        let quoted = |list: &[&str]| list.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ");
        let failing: Vec<&str> =
            tested.iter().filter(|c| c.verdict == Verdict::DoesNotReproduce).map(|c| c.reading.keyword()).collect();
        let mut text = match holding.len() {
            0 if n == 1 => "not under the one reading run".to_string(),
            0 => format!("under none of the {n} readings"),
            k if k == n && n == 1 => "under the one reading run".to_string(),
            k if k == n => format!("under all {n} readings"),
            _ if failing.is_empty() => format!("under {}", quoted(&holding)),
            _ => format!("under {}; not under {}", quoted(&holding), quoted(&failing)),
        };
        if !partly.is_empty() {
            text.push_str(&format!("; partly under {}", quoted(&partly)));
        }
        text
    }
}

/// The paper's figure numbers of a scenario: (anomaly flag, states); none for the baseline.
pub fn figure_numbers(paper: PaperScenario) -> Option<(u8, u8)> {
    match paper {
        PaperScenario::Baseline => None,
        PaperScenario::LongDuration => Some((4, 5)),
        PaperScenario::BoundedDuration => Some((6, 7)),
        PaperScenario::InsufficientResting => Some((8, 9)),
        PaperScenario::SufficientResting => Some((10, 11)),
    }
}

/// `Fig. 7 (ours)` for the defaults, `Fig. 7 (ours, one)` for another reading, `the baseline figure`.
pub fn figure_reference(paper: PaperScenario, reading: Reading) -> String {
    let which = match figure_numbers(paper) {
        Some((_, states)) => format!("Fig. {states}"),
        None => "Fig. B".to_string(),
    };
    if reading == Reading::Defaults { format!("{which} (ours)") } else { format!("{which} (ours, `{reading}`)") }
}

/// True when ours is within 10% of the paper's number.
pub fn agrees(ours: f64, paper: f64) -> bool {
    (ours - paper).abs() <= 0.1 * paper.abs()
}

/// The outcome with the subsystem that escaped first: `diverged at t = 2.921 s (subsystem 3 escapes first:
/// x3_2 = 1.569e5 just before)`.
fn outcome_evidence(run: &PaperRun) -> String {
    let outcome = run.outcome();
    match &outcome {
        Outcome::Diverged { largest: Some((state, value)), .. } => format!(
            "{} (subsystem {} escapes first: {state} = {} just before)",
            outcome.short_text(),
            outcome.escaped_subsystem().map_or("?".to_string(), |i| i.to_string()),
            number::paper(*value)
        ),
        Outcome::Diverged { state, .. } => format!("{} ({state})", outcome.short_text()),
        _ => format!("{}; MSE x_11…x_41 = {}", outcome.short_text(), number::paper_list(run.mse())),
    }
}

fn check(reading: Reading, holds: bool, evidence: String) -> ClaimCheck {
    ClaimCheck { reading, verdict: if holds { Verdict::Reproduces } else { Verdict::DoesNotReproduce }, evidence }
}

/// Table I/II ordering: the MSE of `smaller` below that of `larger` for every subsystem.
fn order_check(report: &PaperReport, reading: Reading, smaller: PaperScenario, larger: PaperScenario) -> ClaimCheck {
    let (Some(a), Some(b)) = (report.run(smaller, reading), report.run(larger, reading)) else {
        return ClaimCheck { reading, verdict: Verdict::NotTested, evidence: "not run".into() };
    };
    let (oa, ob) = (a.outcome(), b.outcome());
    match (oa.is_bounded(), ob.is_bounded()) {
        (true, true) => {
            // In the paper's order when smaller by more than 1%; equal within 1%; reversed otherwise.
            let relation = |x: f64, y: f64| {
                if (x - y).abs() <= 0.01 * x.abs().max(y.abs()) {
                    '≈'
                } else if x < y {
                    '<'
                } else {
                    '>'
                }
            };
            let relations: Vec<char> = a.mse().iter().zip(b.mse()).map(|(x, y)| relation(*x, *y)).collect();
            let count = relations.iter().filter(|r| **r == '<').count();
            let pairs: Vec<String> = a
                .mse()
                .iter()
                .zip(b.mse())
                .zip(&relations)
                .enumerate()
                .map(|(i, ((x, y), r))| format!("x_{}1: {} {r} {}", i + 1, number::paper(*x), number::paper(*y)))
                .collect();
            let largest = a
                .mse()
                .iter()
                .zip(b.mse())
                .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(f64::MIN_POSITIVE))
                .fold(0.0, f64::max);
            let verdict = match count {
                c if c == relations.len() => Verdict::Reproduces,
                0 => Verdict::DoesNotReproduce,
                _ => Verdict::Partly,
            };
            ClaimCheck {
                reading,
                verdict,
                evidence: format!(
                    "{count} of {} subsystems in the paper's order by more than 1% ({} vs {}; the largest relative \
                     difference is {}%): {}",
                    relations.len(),
                    smaller.short_name(),
                    larger.short_name(),
                    number::short(100.0 * largest),
                    pairs.join("; ")
                ),
            }
        }
        (true, false) => check(
            reading,
            true,
            format!("{} {}, {} {}", smaller.short_name(), oa.short_text(), larger.short_name(), ob.short_text()),
        ),
        (false, _) => check(
            reading,
            false,
            format!(
                "{} {} (its MSE covers only the time before); {} {}",
                smaller.short_name(),
                oa.short_text(),
                larger.short_name(),
                ob.short_text()
            ),
        ),
    }
}

/// Table I/II values: ours within 10% of the paper's.
fn values_check(report: &PaperReport, reading: Reading, scenarios: [PaperScenario; 2]) -> ClaimCheck {
    let mut total = 0;
    let mut agreeing = 0;
    let mut parts = Vec::new();
    for paper in scenarios {
        let (Some(run), Some(expected)) = (report.run(paper, reading), paper.paper_mse()) else { continue };
        let outcome = run.outcome();
        total += expected.len();
        if !outcome.is_bounded() {
            parts.push(format!(
                "{}: {} — no MSE over the horizon to compare (MSE before: {})",
                paper.short_name(),
                outcome.short_text(),
                number::paper_list(run.mse())
            ));
            continue;
        }
        let ratios: Vec<f64> = run.mse().iter().zip(expected).map(|(o, p)| o / p).collect();
        agreeing += run.mse().iter().zip(expected).filter(|(o, p)| agrees(**o, *p)).count();
        parts.push(format!(
            "{}: ours / paper = {}",
            paper.short_name(),
            ratios.iter().map(|r| number::paper(*r)).collect::<Vec<_>>().join(", ")
        ));
    }
    let verdict = match agreeing {
        0 => Verdict::DoesNotReproduce,
        a if a == total => Verdict::Reproduces,
        _ => Verdict::Partly,
    };
    ClaimCheck { reading, verdict, evidence: format!("{agreeing} of {total} within 10%; {}", parts.join("; ")) }
}

/// What a search varies, in a few words: `every window's duration, starts kept`.
pub fn search_words(parameter: ScheduleParameter) -> &'static str {
    match parameter {
        ScheduleParameter::Duration => "every window's duration, starts kept",
        ScheduleParameter::Resting => "the resting time after window 1, later windows shifted",
        ScheduleParameter::Delay => "every window's delay τ",
        _ => "a schedule parameter",
    }
}

fn threshold_evidence(
    report: &PaperReport,
    paper: PaperScenario,
    parameter: ScheduleParameter,
    reading: Reading,
) -> String {
    report.threshold_of(paper, parameter, reading).map_or("threshold not searched".into(), |t| {
        format!(
            "empirical threshold of the {} schedule ({}): {}",
            paper.short_name(),
            search_words(parameter),
            t.threshold_text()
        )
    })
}

/// Checks every claim of Section V under every reading of the report.
pub fn claims(report: &PaperReport) -> Vec<Claim> {
    use PaperScenario::*;
    let readings = &report.settings.readings;
    let per_reading = |f: &dyn Fn(Reading) -> ClaimCheck| readings.iter().map(|&r| f(r)).collect::<Vec<_>>();
    let outcome_claim = |paper: PaperScenario, holds: &dyn Fn(&Outcome) -> bool, extra: &dyn Fn(Reading) -> String| {
        per_reading(&|r| match report.run(paper, r) {
            Some(run) => {
                let mut evidence = format!("{} ({})", outcome_evidence(run), figure_reference(paper, r));
                let more = extra(r);
                if !more.is_empty() {
                    evidence.push_str("; ");
                    evidence.push_str(&more);
                }
                check(r, holds(&run.outcome()), evidence)
            }
            None => ClaimCheck { reading: r, verdict: Verdict::NotTested, evidence: "not run".into() },
        })
    };
    let none = |_: Reading| String::new();
    let duration_threshold = |r: Reading| threshold_evidence(report, BoundedDuration, ScheduleParameter::Duration, r);
    let resting_threshold = |r: Reading| threshold_evidence(report, SufficientResting, ScheduleParameter::Resting, r);
    let mut list = vec![
        Claim {
            id: "baseline-converges",
            source: "Section V (the premise of the case study)",
            statement: "Without anomalies the distributed adaptive controller drives every state to zero.".into(),
            paper: "implied (no figure, no table)".into(),
            checks: outcome_claim(Baseline, &|o| *o == Outcome::Converged, &none),
        },
        Claim {
            id: "fig5-long-unstable",
            source: "Section V.A, Fig. 5",
            statement: "With six replay windows of t_d = 0.64 s on channels 1–3 the states cannot be kept stable."
                .into(),
            paper: format!("not stable; Table I MSE {}", number::paper_list(&LongDuration.paper_mse().expect("paper"))),
            checks: outcome_claim(LongDuration, &|o| *o != Outcome::Converged, &none),
        },
        Claim {
            id: "fig7-bounded-stable",
            source: "Section V.A, Fig. 7",
            statement: "With six replay windows of t_d = 0.63 s on channels 1–3 the states converge asymptotically \
                        to zero."
                .into(),
            paper: format!(
                "converges; Table I MSE {}",
                number::paper_list(&BoundedDuration.paper_mse().expect("paper"))
            ),
            checks: outcome_claim(BoundedDuration, &|o| *o == Outcome::Converged, &duration_threshold),
        },
        Claim {
            id: "table1-order",
            source: "Section V.A, Table I",
            statement: "The MSE with bounded anomaly duration is smaller than with long anomaly duration.".into(),
            paper: "every x_i1: bounded < long".into(),
            checks: per_reading(&|r| order_check(report, r, BoundedDuration, LongDuration)),
        },
        Claim {
            id: "table1-values",
            source: "Section V.A, Table I",
            statement:
                "The MSE of x_11 … x_41 under long and bounded duration (our numbers within 10% of the paper's).".into(),
            paper: format!(
                "long {}; bounded {}",
                number::paper_list(&LongDuration.paper_mse().expect("paper")),
                number::paper_list(&BoundedDuration.paper_mse().expect("paper"))
            ),
            checks: per_reading(&|r| values_check(report, r, [LongDuration, BoundedDuration])),
        },
        Claim {
            id: "duration-contrast",
            source: "Section V.A, Figs. 5 and 7",
            statement: "The admissible anomaly duration of these schedules lies between 0.63 s and 0.64 s: the 0.63 s \
                        schedule is stable, the 0.64 s one is not."
                .into(),
            paper: "stable at 0.63 s, unstable at 0.64 s".into(),
            checks: per_reading(&|r| duration_contrast(report, r)),
        },
        Claim {
            id: "fig9-insufficient-unbounded",
            source: "Section V.B, Fig. 9, Table II",
            statement:
                "With a resting time of 5.5 s between the all-channel windows (2.3 s, 1.2 s) and (9.0 s, 1.85 s) \
                        the states are not kept within the safety set."
                    .into(),
            paper: format!(
                "unbounded; Table II MSE {}",
                number::paper_list(&InsufficientResting.paper_mse().expect("paper"))
            ),
            checks: outcome_claim(InsufficientResting, &|o| !o.is_bounded(), &resting_threshold),
        },
        Claim {
            id: "fig11-sufficient-bounded",
            source: "Section V.B, Fig. 11",
            statement: "With a resting time of 5.8 s (second window at 9.3 s) all signals remain bounded.".into(),
            paper: format!(
                "bounded; Table II MSE {}",
                number::paper_list(&SufficientResting.paper_mse().expect("paper"))
            ),
            checks: outcome_claim(SufficientResting, &|o| o.is_bounded(), &none),
        },
        Claim {
            id: "table2-order",
            source: "Section V.B, Table II",
            statement: "The MSE with sufficient resting time is smaller than with insufficient resting time.".into(),
            paper: "every x_i1: sufficient < insufficient".into(),
            checks: per_reading(&|r| order_check(report, r, SufficientResting, InsufficientResting)),
        },
        Claim {
            id: "table2-values",
            source: "Section V.B, Table II",
            statement: "The MSE of x_11 … x_41 under insufficient and sufficient resting time (our numbers within 10% \
                        of the paper's)."
                .into(),
            paper: format!(
                "insufficient {}; sufficient {}",
                number::paper_list(&InsufficientResting.paper_mse().expect("paper")),
                number::paper_list(&SufficientResting.paper_mse().expect("paper"))
            ),
            checks: per_reading(&|r| values_check(report, r, [InsufficientResting, SufficientResting])),
        },
        Claim {
            id: "resting-contrast",
            source: "Section V.B, Figs. 9 and 11",
            statement: "The required resting time lies between 5.5 s and 5.8 s: 5.5 s is insufficient, 5.8 s \
                        sufficient."
                .into(),
            paper: "insufficient at 5.5 s, sufficient at 5.8 s".into(),
            checks: per_reading(&|r| resting_contrast(report, r)),
        },
        Claim {
            id: "theorem1-covers-simulation",
            source: "Sections I and V (\"simulation results … demonstrate the effectiveness of the theoretical \
                     analysis\"), Theorem 1",
            statement: "The stable duration scenario illustrates Theorem 1: its windows (0.63 s) are admissible \
                        durations, t_d,h ≤ t_d* (eq. 20)."
                .into(),
            paper: "no value of t_d* is given".into(),
            checks: per_reading(&|r| theorem1_check(report, r)),
        },
        Claim {
            id: "theorem2-covers-simulation",
            source: "Sections I and V, Theorem 2",
            statement: "The sufficient resting time (5.8 s) illustrates Theorem 2: it meets t_r,h ≥ t_r* (eq. 91)."
                .into(),
            paper: "no value of t_r* is given".into(),
            checks: per_reading(&|r| theorem2_check(report, r)),
        },
    ];
    list.retain(|c| !c.checks.is_empty());
    list
}

fn not_tested(reading: Reading, why: &str) -> ClaimCheck {
    ClaimCheck { reading, verdict: Verdict::NotTested, evidence: why.into() }
}

fn duration_contrast(report: &PaperReport, reading: Reading) -> ClaimCheck {
    let bounded = report.threshold_of(PaperScenario::BoundedDuration, ScheduleParameter::Duration, reading);
    let long = report.threshold_of(PaperScenario::LongDuration, ScheduleParameter::Duration, reading);
    let (Some(bounded), Some(long)) = (bounded, long) else {
        return not_tested(reading, "the threshold searches were skipped");
    };
    let (Ok(b), Ok(l)) = (&bounded.report, &long.report) else {
        return not_tested(reading, &format!("{}; {}", bounded.threshold_text(), long.threshold_text()));
    };
    // Stable at 0.63 s on the bounded schedule, unstable at 0.64 s on the long one.
    let stable_at_063 = match b.search.outcome {
        ThresholdOutcome::Found { converges, .. } => converges >= 0.63 - b.tolerance,
        ThresholdOutcome::NeverFails { up_to } => up_to >= 0.63,
        ThresholdOutcome::FailsEverywhere { .. } => false,
    };
    let unstable_at_064 = match l.search.outcome {
        ThresholdOutcome::Found { fails, .. } => fails <= 0.64 + l.tolerance,
        ThresholdOutcome::NeverFails { .. } => false,
        ThresholdOutcome::FailsEverywhere { .. } => true,
    };
    check(
        reading,
        stable_at_063 && unstable_at_064,
        format!(
            "empirical threshold of the bounded-duration schedule: {}; of the long-duration schedule: {}",
            bounded.threshold_text(),
            long.threshold_text()
        ),
    )
}

fn resting_contrast(report: &PaperReport, reading: Reading) -> ClaimCheck {
    let Some(entry) = report.threshold_of(PaperScenario::SufficientResting, ScheduleParameter::Resting, reading) else {
        return not_tested(reading, "the threshold searches were skipped");
    };
    let Ok(r) = &entry.report else { return not_tested(reading, &entry.threshold_text()) };
    let holds = match r.search.outcome {
        ThresholdOutcome::Found { converges, fails } => converges <= 5.8 + r.tolerance && fails >= 5.5 - r.tolerance,
        _ => false,
    };
    let runs = [PaperScenario::InsufficientResting, PaperScenario::SufficientResting]
        .iter()
        .filter_map(|&p| report.run(p, reading).map(|run| format!("{} {}", p.short_name(), run.outcome().short_text())))
        .collect::<Vec<_>>()
        .join(", ");
    check(
        reading,
        holds,
        format!("empirical threshold (resting time after window 1): {}; {runs}", entry.threshold_text()),
    )
}

fn theorem1_check(report: &PaperReport, reading: Reading) -> ClaimCheck {
    let Some(bounds) = report.bounds_of(PaperScenario::BoundedDuration, reading) else {
        return not_tested(reading, "the bounds could not be computed");
    };
    let bound = &bounds.duration.t_d_bound;
    match bound.magnitude() {
        Some(m) => {
            let holds = bounds.duration.holds(0.63).unwrap_or(false);
            let m = *m;
            let factor = 10f64.powf(0.63f64.log10() - m.log10());
            check(
                reading,
                holds,
                format!(
                    "{} (w1 = {}, w2 = {}, w3 = {}): the paper's 0.63 s is {} times the bound, so Theorem 1 \
                     guarantees nothing for any of the paper's windows",
                    bound.equation("t_d*"),
                    number::short(bounds.duration.w1),
                    number::short(bounds.duration.w2),
                    number::short(bounds.duration.w3),
                    number::paper(factor)
                ),
            )
        }
        None => check(reading, false, format!("t_d* undefined: {bound}")),
    }
}

fn theorem2_check(report: &PaperReport, reading: Reading) -> ClaimCheck {
    let Some(bounds) = report.bounds_of(PaperScenario::SufficientResting, reading) else {
        return not_tested(reading, "the bounds could not be computed");
    };
    let Some(first) = bounds.windows.first() else { return not_tested(reading, "no window") };
    let holds = first.resting_holds.unwrap_or(false);
    check(
        reading,
        holds,
        format!(
            "{} for t_d,1 = {} s (ρ1 = {}, ρ2 = {}, κ = {}) against the paper's 5.8 s",
            first.required_resting_time.equation("t_r*"),
            number::short(first.duration),
            number::short(bounds.resting.rho1),
            number::short(bounds.resting.rho2),
            number::short(bounds.resting.kappa)
        ),
    )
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
    let runs = reports.iter().flat_map(|r| r.search.scan.iter().chain(&r.search.bisection));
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

/// How long windows of the bounded-duration schedule may last, for the discussion: `The schedule survives windows
/// up to t_d = 0.2345 s only: …`, or, when the scan was not monotone, the band between the first failure and the
/// last convergence. `None` without an empirical threshold.
pub fn survival_sentence(report: &ThresholdReport) -> Option<String> {
    survival_sentence_with_band(report, boundary_band(report))
}

/// [`survival_sentence`] with the band given (e.g. [`band_over_runs`] of the search and its finer scan).
pub fn survival_sentence_with_band(report: &ThresholdReport, band: Option<(f64, f64)>) -> Option<String> {
    let ThresholdOutcome::Found { converges, .. } = report.search.outcome else { return None };
    let contrast = "so the 0.01 s between them cannot separate stable from unstable";
    Some(match band {
        None => format!(
            " The schedule survives windows up to t_d = {} s only: both of the paper's durations are about {:.1} \
             times as long, {contrast}.",
            number::short(converges),
            0.63 / converges
        ),
        Some((first_failure, last_convergence)) => {
            let paper = if last_convergence < 0.63 {
                format!(
                    "both of the paper's durations are about {:.1} times its upper end, {contrast}",
                    0.63 / last_convergence
                )
            } else {
                "the paper's durations lie inside it, where the outcome alternates, so the 0.01 s between them \
                 cannot separate stable from unstable either"
                    .to_string()
            };
            format!(
                " The boundary is a band: the mildest failing run seen is at t_d = {} s, the most severe converging \
                 one at {} s, and the outcomes alternate in between; {paper}.",
                number::short(first_failure),
                number::short(last_convergence)
            )
        }
    })
}

#[cfg(test)]
mod tests {
    use resilient_experiments::{Probe, Search, SearchRange, Target};

    use super::*;

    fn duration_search(converges_again_at: Vec<f64>) -> ThresholdReport {
        let probe = |value: f64, converged: bool| Probe { value, converged, diverged_at: None, tail_error: None };
        ThresholdReport {
            scenario: "paper:bounded-duration".into(),
            parameter: ScheduleParameter::Duration,
            target: Target::All,
            larger_is_worse: true,
            description: "the duration of every window (starts kept)".into(),
            range: SearchRange { low: 0.15, high: 0.3, low_reason: String::new(), high_reason: String::new() },
            tolerance: 1e-3,
            search: Search {
                scan: vec![probe(0.15, true), probe(0.2, false), probe(0.234, true), probe(0.3, false)],
                bisection: vec![],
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
    fn a_non_monotone_scan_is_worded_as_a_band() {
        let band = duration_search(vec![0.234]);
        assert_eq!(boundary_band(&band), Some((0.2, 0.234)));
        let text = survival_sentence(&band).unwrap();
        assert!(
            text.contains("The boundary is a band: the mildest failing run seen is at t_d = 0.2 s, the most severe converging one at 0.234 s"),
            "{text}"
        );
        assert!(!text.contains("only"), "{text}");
        let monotone = duration_search(vec![]);
        assert_eq!(boundary_band(&monotone), None);
        let text = survival_sentence(&monotone).unwrap();
        assert!(text.starts_with(" The schedule survives windows up to t_d = 0.1992 s only: "), "{text}");
    }

    /// The band over a monotone search and a finer scan around its threshold that fails at its own lower end and
    /// converges again above the threshold: the mildest failure and the most severe convergence of both.
    #[test]
    fn the_band_spans_every_run_of_a_search_and_its_probe() {
        let probe = |value: f64, converged: bool| Probe { value, converged, diverged_at: None, tail_error: None };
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
