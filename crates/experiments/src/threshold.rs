//! Empirical resilience thresholds (docs/model.md §6): the largest anomaly duration (starts kept), the smallest resting time
//! (later windows shifted) or the largest replay delay for which the closed loop still converges, found by
//! bracketing and bisection, beside the theorem's bound.
//!
//! The search walks from the benign end of the range (short windows, long rests, small delays) towards the
//! stressful end: a scan at the bracketing resolution (run in parallel), then bisection between the last scanned
//! point that converges and the first that fails, down to the tolerance. When a scanned point beyond the first
//! failure converges again, the outcome is not monotone in the parameter; the report says so and gives the first
//! failure.

use rayon::prelude::*;
use resilient_simulation::{IntegratorChoice, Scenario, SimulationError, simulate};
use serde::Serialize;

use crate::variation::{ScheduleChange, VariationError};
use resilient_anomaly::{ScheduleParameter, Target};
use resilient_bounds::TheoremBound;
use resilient_text::list::count;
use resilient_text::number;

/// Why a threshold search cannot be carried out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ThresholdError {
    /// The parameter cannot be searched (only duration, resting and delay can).
    #[error("a threshold can be searched for `duration`, `resting` or `delay`, not `{0}`")]
    Parameter(&'static str),
    /// A search setting is out of range.
    #[error("{field} {message}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The schedule cannot be changed as asked.
    #[error(transparent)]
    Variation(#[from] VariationError),
    /// A run could not be carried out.
    #[error("the run at {symbol} = {value}: {source}")]
    Simulation {
        /// The parameter's symbol.
        symbol: &'static str,
        /// The parameter value of the run.
        value: f64,
        /// What went wrong.
        source: SimulationError,
    },
}

/// How to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchSettings {
    /// Bisect until the bracket is at most this wide (seconds; default 1e-3).
    pub tolerance: f64,
    /// Number of points of the bracketing scan, ends included (default 32).
    pub points: usize,
    /// Lower end of the searched range (default: see [`ThresholdProblem::range`]).
    pub minimum: Option<f64>,
    /// Upper end of the searched range.
    pub maximum: Option<f64>,
}

impl Default for SearchSettings {
    fn default() -> Self {
        Self { tolerance: 1e-3, points: 32, minimum: None, maximum: None }
    }
}

impl SearchSettings {
    /// Checks the settings before any run: tolerance finite and > 0, 2–10000 scan points, finite range ends.
    pub fn validate(&self) -> Result<(), ThresholdError> {
        check_settings(self)
    }

    /// The command-line flag of a field a [`ThresholdError::Setting`] names (`tolerance` → `--tol`).
    pub fn flag(field: &str) -> &'static str {
        match field {
            "tolerance" => "--tol",
            "points" => "--points",
            "minimum" => "--min",
            "maximum" => "--max",
            _ => "the searched range",
        }
    }
}

/// The searched range and what limits each end.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchRange {
    /// Lower end (seconds).
    pub low: f64,
    /// Upper end (seconds).
    pub high: f64,
    /// What sets the lower end.
    pub low_reason: String,
    /// What sets the upper end.
    pub high_reason: String,
}

/// One run of the search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Probe {
    /// The parameter value (seconds).
    pub value: f64,
    /// The run converged (docs/model.md §6).
    pub converged: bool,
    /// When the run diverged, the time.
    pub diverged_at: Option<f64>,
    /// `max_i max_{t ∈ [T − 1, T]} Σ_k |z_ik|`, when the run reached the convergence window.
    pub tail_error: Option<f64>,
}

/// What the search found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ThresholdOutcome {
    /// The threshold lies between a value where the run converges and one, at most the tolerance away, where it
    /// fails; the empirical threshold is the converging value.
    Found {
        /// The value closest to the threshold where the run converges.
        converges: f64,
        /// The value closest to the threshold where the run fails.
        fails: f64,
    },
    /// The run converges at every scanned point: no threshold in the searched range.
    NeverFails {
        /// The stressful end of the range.
        up_to: f64,
    },
    /// The run fails already at the benign end of the range: no threshold in the searched range.
    FailsEverywhere {
        /// The benign end of the range.
        at: f64,
    },
}

/// The scan, the bisection and their outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Search {
    /// The scanned points, from the benign end to the stressful end.
    pub scan: Vec<Probe>,
    /// The bisection steps, in order.
    pub bisection: Vec<Probe>,
    /// What was found.
    pub outcome: ThresholdOutcome,
    /// Scanned values beyond the first failure where the run converges again (empty when the outcome is monotone
    /// over the scanned points).
    pub converges_again_at: Vec<f64>,
}

/// Brackets and bisects the threshold of a run outcome over `range`.
///
/// `larger_is_worse` says in which direction the anomaly gets more severe (durations and delays: larger; resting
/// times: smaller). `evaluate` runs a batch of parameter values and returns one probe per value, in order (the
/// scan is one batch of `points` values, each bisection step a batch of one).
pub fn bracket_and_bisect<E>(
    range: &SearchRange,
    larger_is_worse: bool,
    tolerance: f64,
    points: usize,
    mut evaluate: impl FnMut(&[f64]) -> Result<Vec<Probe>, E>,
) -> Result<Search, E> {
    let points = points.max(2);
    let span = range.high - range.low;
    let mut values: Vec<f64> = (0..points)
        .map(|k| if k + 1 == points { range.high } else { range.low + span * k as f64 / (points - 1) as f64 })
        .collect();
    if !larger_is_worse {
        values.reverse();
    }
    let scan = evaluate(&values)?;
    let Some(first_failure) = scan.iter().position(|p| !p.converged) else {
        let up_to = *values.last().expect("at least two points");
        return Ok(Search {
            scan,
            bisection: vec![],
            outcome: ThresholdOutcome::NeverFails { up_to },
            converges_again_at: vec![],
        });
    };
    let converges_again_at: Vec<f64> =
        scan[first_failure + 1..].iter().filter(|p| p.converged).map(|p| p.value).collect();
    if first_failure == 0 {
        return Ok(Search {
            scan,
            bisection: vec![],
            outcome: ThresholdOutcome::FailsEverywhere { at: values[0] },
            converges_again_at,
        });
    }
    let (mut converges, mut fails) = (values[first_failure - 1], values[first_failure]);
    let mut bisection = Vec::new();
    while (fails - converges).abs() > tolerance {
        let middle = 0.5 * (converges + fails);
        if middle == converges || middle == fails {
            break;
        }
        let probe = evaluate(&[middle])?.into_iter().next().expect("one probe per value");
        if probe.converged {
            converges = middle;
        } else {
            fails = middle;
        }
        bisection.push(probe);
    }
    Ok(Search { scan, bisection, outcome: ThresholdOutcome::Found { converges, fails }, converges_again_at })
}

/// The empirical threshold compared with a theorem's bound: how conservative the theorem is.
///
/// In JSON every number is finite: when there is no finite ratio, `ratio_log10` is `null`, `relation` is
/// `"none"` and `note` says why in words.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The bound.
    pub bound: TheoremBound,
    /// `log10` of the conservativeness: empirical / bound for durations and delays (the largest admissible
    /// value), bound / empirical for resting times (the smallest required one). Above 0: the theorem is
    /// conservative; below 0: the run fails where the theorem guarantees resilience. `None` (`null`) when there is
    /// no finite ratio: the run converges at every resting time down to 0 (unbounded), or it fails already at the
    /// benign end (no empirical threshold to compare); [`note`](Self::note) says which.
    pub ratio_log10: Option<f64>,
    /// `=` when the threshold was found, `>` when it lies beyond the stressful end of the searched range and the
    /// ratio is only bounded below, `none` when there is no ratio.
    pub relation: &'static str,
    /// Why there is no ratio (`unbounded: …`, `no comparison: …`), when `ratio_log10` is `None`.
    pub note: Option<String>,
}

/// How the run at the benign end of the range failed, when it did (then no threshold can be found in the range).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenignFailure {
    /// The benign end's value of the parameter.
    pub value: f64,
    /// `diverged` or `not_converged` (bounded, but the tail error stays above the tolerance).
    pub outcome: &'static str,
    /// When the run diverged, the time.
    pub diverged_at: Option<f64>,
    /// `max_i max_{t ∈ [T − w, T]} Σ_k |z_ik|`, when the run reached the convergence window.
    pub tail_error: Option<f64>,
    /// The convergence tolerance the tail error is compared with.
    pub tolerance: f64,
    /// The horizon T (seconds).
    pub horizon: f64,
    /// The convergence window w (seconds).
    pub convergence_window: f64,
    /// The outcome in words.
    pub explanation: String,
    /// What to try.
    pub hint: String,
}

/// Everything a threshold search reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThresholdReport {
    /// The scenario.
    pub scenario: String,
    /// The parameter searched.
    pub parameter: ScheduleParameter,
    /// Which windows it changes.
    pub target: Target,
    /// True when larger values are more severe (the scan then runs from `range.low` up); false for resting times
    /// and scale gains below 1 (from `range.high` down).
    pub larger_is_worse: bool,
    /// What the search changes, in words.
    pub description: String,
    /// The searched range.
    pub range: SearchRange,
    /// The bisection tolerance (seconds).
    pub tolerance: f64,
    /// The scan and the bisection.
    pub search: Search,
    /// The empirical threshold: the converging end of the final bracket (None without a threshold in range).
    pub empirical: Option<f64>,
    /// The theorem's bound and the comparison, when a bound was given.
    pub comparison: Option<Comparison>,
    /// Why there is no theorem bound to compare with, when there is none (e.g. the theorems do not bound τ).
    pub bound_note: Option<String>,
    /// How the benign end's run failed, when the search failed there already (`None` otherwise).
    pub benign_failure: Option<BenignFailure>,
    /// Number of runs.
    pub runs: usize,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
}

/// A threshold search on a scenario: which parameter, for which windows.
#[derive(Debug, Clone)]
pub struct ThresholdProblem<'a> {
    base: &'a Scenario,
    parameter: ScheduleParameter,
    target: Target,
}

impl<'a> ThresholdProblem<'a> {
    /// Checks that `parameter` (duration, resting or delay) can be searched on `base` for `target` (default: every
    /// window for durations and delays, the resting time after window 1).
    pub fn new(
        base: &'a Scenario,
        parameter: ScheduleParameter,
        target: Option<Target>,
    ) -> Result<Self, ThresholdError> {
        if !matches!(
            parameter,
            ScheduleParameter::Duration
                | ScheduleParameter::Resting
                | ScheduleParameter::Delay
                | ScheduleParameter::Magnitude
        ) {
            return Err(ThresholdError::Parameter(parameter.keyword()));
        }
        let problem = Self { base, parameter, target: target.unwrap_or(parameter.default_target()) };
        // The base values themselves must be a valid change (window numbers, replay windows, enough windows).
        let current = problem.current_value()?;
        problem.scenario_at(current)?;
        Ok(problem)
    }

    /// The scenario searched on.
    pub fn base(&self) -> &'a Scenario {
        self.base
    }

    /// The parameter.
    pub fn parameter(&self) -> ScheduleParameter {
        self.parameter
    }

    /// The windows it changes.
    pub fn target(&self) -> Target {
        self.target
    }

    /// True when larger values are more severe (durations, delays, magnitudes), false for resting times and for
    /// the gain of scale windows below 1 (the benign gain 1 is then the upper end: smaller gains corrupt more).
    pub fn larger_is_worse(&self) -> bool {
        match self.parameter {
            ScheduleParameter::Resting => false,
            ScheduleParameter::Magnitude => !(self.scale_only() && self.current_value().is_ok_and(|m| m < 1.0)),
            _ => true,
        }
    }

    /// The targeted windows that have a magnitude: `(kind, the kind's parameters)`, in start order.
    fn magnitude_windows(&self) -> Vec<(&'static str, Vec<(String, f64)>)> {
        self.base
            .schedule()
            .windows()
            .iter()
            .enumerate()
            .filter(|(h, w)| self.selected(*h) && w.kind.magnitude().is_some())
            .map(|(_, w)| (w.kind.name(), w.kind.parameters()))
            .collect()
    }

    /// True when every targeted window with a magnitude is a scale window (its harmless gain is 1, not 0).
    fn scale_only(&self) -> bool {
        let windows = self.magnitude_windows();
        !windows.is_empty() && windows.iter().all(|(kind, _)| *kind == "scale")
    }

    /// The kinds of the targeted windows with a magnitude, each once, in start order.
    fn magnitude_kinds(&self) -> Vec<&'static str> {
        let mut kinds: Vec<&'static str> = Vec::new();
        for (kind, _) in self.magnitude_windows() {
            if !kinds.contains(&kind) {
                kinds.push(kind);
            }
        }
        kinds
    }

    /// The name of the magnitude: `offset`, `rate`, `gain`, `deviation`, `loss probability`, or `magnitude` when the
    /// targeted windows are of several kinds.
    fn magnitude_word(&self) -> &'static str {
        match self.magnitude_kinds().as_slice() {
            [kind] => magnitude_word(kind),
            _ => "magnitude",
        }
    }

    /// What a magnitude of 0 means for the targeted windows (`offset 0: no corruption`, …).
    fn zero_magnitude_text(&self) -> String {
        let windows = self.magnitude_windows();
        let kinds = self.magnitude_kinds();
        let word = magnitude_word;
        match kinds.as_slice() {
            ["drop"] => {
                let periods: Vec<f64> = windows
                    .iter()
                    .filter_map(|(_, p)| p.iter().find(|(name, _)| name == "period").map(|(_, v)| *v))
                    .collect();
                match periods.first() {
                    Some(period) if periods.iter().all(|p| p == period) => format!(
                        "loss probability 0: no sample lost, though the channel is still sampled every {} s",
                        number::short(*period)
                    ),
                    _ => "loss probability 0: no sample lost, though the channel is still sampled".into(),
                }
            }
            [kind] => format!("{} 0: no corruption", word(kind)),
            _ if kinds.contains(&"scale") => {
                let others: Vec<&str> = kinds.iter().copied().filter(|k| *k != "scale").map(word).collect();
                format!(
                    "{} 0 is harmless, but gain 0 zeroes the scale windows, whose harmless gain is 1: vary them alone \
                     with --window K",
                    others.join(" and ")
                )
            }
            _ => format!("{} 0: no corruption", kinds.iter().map(|k| word(k)).collect::<Vec<_>>().join(" and ")),
        }
    }

    fn change(&self, value: f64) -> ScheduleChange {
        let pair = Some((value, self.target));
        match self.parameter {
            ScheduleParameter::Duration => ScheduleChange { duration: pair, ..Default::default() },
            ScheduleParameter::Resting => ScheduleChange { resting: pair, ..Default::default() },
            ScheduleParameter::Magnitude => ScheduleChange { magnitude: pair, ..Default::default() },
            _ => ScheduleChange { delay: pair, ..Default::default() },
        }
    }

    /// The base scenario with the parameter set to `value`.
    pub fn scenario_at(&self, value: f64) -> Result<Scenario, VariationError> {
        let schedule = self.change(value).apply(self.base.schedule(), self.base.system().network().len())?;
        Ok(self.base.with_schedule(schedule)?)
    }

    /// The parameter's value in the base scenario (the largest over the targeted windows or resting times).
    pub fn current_value(&self) -> Result<f64, VariationError> {
        let windows = self.base.schedule().windows();
        if windows.is_empty() {
            return Err(VariationError::NoWindows(match self.parameter {
                ScheduleParameter::Duration => "duration",
                ScheduleParameter::Resting => "resting time",
                ScheduleParameter::Magnitude => "magnitude",
                _ => "delay",
            }));
        }
        let pick = |values: Vec<f64>| values.into_iter().fold(f64::NEG_INFINITY, f64::max);
        Ok(match (self.parameter, self.target) {
            (ScheduleParameter::Duration, Target::All) => pick(windows.iter().map(|w| w.duration).collect()),
            (ScheduleParameter::Duration, Target::Window(k)) => {
                windows.get(k.wrapping_sub(1)).map_or(0.0, |w| w.duration)
            }
            (ScheduleParameter::Resting, Target::All) => pick(self.base.schedule().resting_times()).max(0.0),
            (ScheduleParameter::Resting, Target::Window(k)) => {
                self.base.schedule().resting_times().get(k.wrapping_sub(1)).copied().unwrap_or(0.0).max(0.0)
            }
            (ScheduleParameter::Magnitude, Target::All) => {
                pick(windows.iter().filter_map(|w| w.kind.magnitude().map(|m| m.1.abs())).collect()).max(0.0)
            }
            (ScheduleParameter::Magnitude, Target::Window(k)) => {
                windows.get(k.wrapping_sub(1)).and_then(|w| w.kind.magnitude()).map_or(0.0, |m| m.1.abs())
            }
            (_, Target::All) => self.base.schedule().max_delay(),
            (_, Target::Window(k)) => windows.get(k.wrapping_sub(1)).and_then(|w| w.delay()).unwrap_or(0.0),
        })
    }

    fn selected(&self, h: usize) -> bool {
        match self.target {
            Target::All => true,
            Target::Window(k) => h + 1 == k,
        }
    }

    /// The hard limits of the parameter (beyond them the schedule is invalid or the run cannot be made), and the
    /// default range: for durations, from the tolerance up to where a window grows into the next window on one of
    /// its channels or reaches the convergence window `[T − 1, T]`; for resting times, from 0 (or where a shifted
    /// window would overlap an earlier one on a channel) up to where the last window reaches the convergence
    /// window; for delays, from the step `dt` (RK4 reads completed steps only) up to 10 × the scenario's τ.
    fn limits(&self, tolerance: f64) -> Result<Limits, ThresholdError> {
        let settings = &self.base.settings();
        let windows = self.base.schedule().windows();
        let settled = settings.horizon - settings.convergence_window;
        let window_text = format!("[{}, {}] s", number::short(settled), number::short(settings.horizon));
        let shares_channel = |a: usize, b: usize| windows[a].channels.iter().find(|c| windows[b].channels.contains(c));
        match self.parameter {
            ScheduleParameter::Duration => {
                let mut hard = (f64::INFINITY, String::new());
                let mut soft = (f64::INFINITY, String::new());
                for a in (0..windows.len()).filter(|&a| self.selected(a)) {
                    for b in a + 1..windows.len() {
                        if let Some(channel) = shares_channel(a, b) {
                            let limit = windows[b].start - windows[a].start;
                            if limit < hard.0 {
                                hard = (
                                    limit,
                                    format!(
                                        "where window {} would grow into window {} on channel {}",
                                        a + 1,
                                        b + 1,
                                        channel + 1
                                    ),
                                );
                            }
                        }
                    }
                    // A window that starts inside the convergence window (or after the horizon) reaches it at any
                    // duration: it sets no limit here.
                    let limit = settled - windows[a].start;
                    if limit > 0.0 && limit < soft.0 {
                        soft =
                            (limit, format!("where window {} would reach the convergence window {window_text}", a + 1));
                    }
                }
                let mut default_high = if soft.0 < hard.0 { soft.clone() } else { hard.clone() };
                if !default_high.0.is_finite() {
                    default_high = (settings.horizon, "the horizon".into());
                }
                Ok(Limits {
                    hard_low: (0.0, "durations are > 0".into()),
                    low_is_open: true,
                    hard_high: hard,
                    default_low: (tolerance, "the tolerance: a window of almost no duration".into()),
                    default_high,
                })
            }
            ScheduleParameter::Resting => match self.target {
                Target::All => {
                    let n = windows.len() as f64;
                    let busy: f64 = windows.iter().map(|w| w.duration).sum();
                    let high = (settled - windows[0].start - busy) / (n - 1.0);
                    Ok(Limits {
                        hard_low: (0.0, "resting times are ≥ 0".into()),
                        low_is_open: false,
                        hard_high: (f64::INFINITY, String::new()),
                        default_low: (0.0, "a resting time of 0".into()),
                        default_high: (
                            high,
                            format!("where the last window would reach the convergence window {window_text}"),
                        ),
                    })
                }
                Target::Window(k) => {
                    let current = windows[k].start - windows[k - 1].end();
                    let mut hard_low = (0.0, "resting times are ≥ 0".to_string());
                    for a in 0..k {
                        for b in k..windows.len() {
                            if let Some(channel) = shares_channel(a, b) {
                                let limit = current + windows[a].end() - windows[b].start;
                                if limit > hard_low.0 {
                                    hard_low = (
                                        limit,
                                        format!(
                                            "where window {} would overlap window {} on channel {}",
                                            b + 1,
                                            a + 1,
                                            channel + 1
                                        ),
                                    );
                                }
                            }
                        }
                    }
                    let later_end = windows[k..].iter().map(|w| w.end()).fold(f64::NEG_INFINITY, f64::max);
                    let high = current + settled - later_end;
                    Ok(Limits {
                        default_low: hard_low.clone(),
                        hard_low,
                        low_is_open: false,
                        hard_high: (f64::INFINITY, String::new()),
                        default_high: (
                            high,
                            format!("where the last window would reach the convergence window {window_text}"),
                        ),
                    })
                }
            },
            ScheduleParameter::Magnitude => {
                // A loss probability cannot exceed 1; other magnitudes are unbounded.
                let probability = windows
                    .iter()
                    .enumerate()
                    .filter(|(h, w)| self.selected(*h) && w.kind.magnitude().is_some_and(|m| m.0 == "probability"))
                    .count()
                    > 0;
                let current = self.current_value()?;
                let hard_high = if probability {
                    (1.0, "a loss probability is at most 1".to_string())
                } else {
                    (f64::INFINITY, String::new())
                };
                let hard_low = (0.0, "magnitudes are ≥ 0".to_string());
                if self.scale_only() {
                    // A gain of 1 delivers the true state: the benign end. Larger gains amplify, smaller ones
                    // attenuate (0 zeroes the channel); search from 1 towards the scenario's side of it.
                    let benign = (1.0, "gain 1: no corruption".to_string());
                    let (default_low, default_high) = if current < 1.0 {
                        ((0.0, "gain 0: the channel reads 0".to_string()), benign)
                    } else if current > 1.0 {
                        let high = (
                            10.0 * current,
                            format!("the default: 10 × the scenario's gain of {}", number::short(current)),
                        );
                        (benign, high)
                    } else {
                        (benign, (10.0, "the default: gain 10".to_string()))
                    };
                    return Ok(Limits { hard_low, low_is_open: false, hard_high, default_low, default_high });
                }
                let default_high = if probability {
                    hard_high.clone()
                } else if current > 0.0 {
                    (
                        10.0 * current,
                        format!(
                            "the default: 10 × the scenario's {} of {}",
                            self.magnitude_word(),
                            number::short(current)
                        ),
                    )
                } else {
                    (1.0, "the default: 1".to_string())
                };
                Ok(Limits {
                    hard_low,
                    low_is_open: false,
                    hard_high,
                    default_low: (0.0, self.zero_magnitude_text()),
                    default_high,
                })
            }
            _ => {
                let (low, reason) = match settings.integrator {
                    IntegratorChoice::Rk4 { dt } => (dt, format!("the step dt = {dt} s: RK4 needs τ ≥ dt")),
                    IntegratorChoice::Dp5 { .. } => (tolerance, "the tolerance".to_string()),
                };
                let current = self.current_value()?;
                Ok(Limits {
                    hard_low: (low, reason.clone()),
                    low_is_open: false,
                    hard_high: (f64::INFINITY, String::new()),
                    default_low: (low, reason),
                    default_high: (
                        10.0 * current,
                        format!("the default: 10 × the scenario's τ of {} s", number::short(current)),
                    ),
                })
            }
        }
    }

    /// The range searched with `settings`: the defaults of the limits, or the minimum and maximum given, which must
    /// stay inside the hard limits.
    pub fn range(&self, settings: &SearchSettings) -> Result<SearchRange, ThresholdError> {
        check_settings(settings)?;
        let limits = self.limits(settings.tolerance)?;
        let symbol = self.parameter.symbol();
        let unit = self.parameter.unit();
        let (low, low_reason) = match settings.minimum {
            Some(minimum) => {
                let below = if limits.low_is_open { minimum <= limits.hard_low.0 } else { minimum < limits.hard_low.0 };
                if below {
                    return Err(ThresholdError::Setting {
                        field: "minimum",
                        message: format!(
                            "{symbol} = {minimum}{unit} is below the smallest possible value {}{unit} ({})",
                            number::short(limits.hard_low.0),
                            limits.hard_low.1
                        ),
                    });
                }
                (minimum, "the minimum given".to_string())
            }
            None => limits.default_low.clone(),
        };
        let (high, high_reason) = match settings.maximum {
            Some(maximum) => {
                if maximum > limits.hard_high.0 {
                    return Err(ThresholdError::Setting {
                        field: "maximum",
                        message: format!(
                            "{symbol} = {maximum}{unit} is beyond {}{unit}, {}",
                            number::short(limits.hard_high.0),
                            limits.hard_high.1
                        ),
                    });
                }
                (maximum, "the maximum given".to_string())
            }
            None => limits.default_high.clone(),
        };
        if high <= low {
            return Err(ThresholdError::Setting {
                field: "range",
                message: format!(
                    "is empty: {symbol} from {}{unit} ({low_reason}) to {}{unit} ({high_reason})",
                    number::short(low),
                    number::short(high)
                ),
            });
        }
        // A limit computed as a difference of starts may land a few ulps past validity: step back onto it.
        let mut high = high;
        for _ in 0..8 {
            if self.scenario_at(high).is_ok() {
                break;
            }
            high = high.next_down();
        }
        let mut low = low;
        for _ in 0..8 {
            if self.scenario_at(low).is_ok() {
                break;
            }
            low = low.next_up();
        }
        self.scenario_at(low)?;
        self.scenario_at(high)?;
        Ok(SearchRange { low, high, low_reason, high_reason })
    }

    /// Runs the base scenario at each value, in parallel (on the current rayon pool).
    pub fn evaluate(&self, values: &[f64]) -> Result<Vec<Probe>, ThresholdError> {
        let symbol = self.parameter.symbol();
        values
            .par_iter()
            .map(|&value| {
                let scenario = self.scenario_at(value)?;
                let result =
                    simulate(&scenario).map_err(|source| ThresholdError::Simulation { symbol, value, source })?;
                let metrics = &result.metrics;
                Ok(Probe {
                    value,
                    converged: metrics.converged,
                    diverged_at: metrics.divergence.as_ref().map(|d| d.time),
                    tail_error: metrics.tail_error.as_ref().map(|e| e.iter().copied().fold(0.0, f64::max)),
                })
            })
            .collect()
    }

    /// Searches the threshold and compares it with `bound` when given.
    pub fn run(
        &self,
        settings: &SearchSettings,
        bound: Option<TheoremBound>,
    ) -> Result<ThresholdReport, ThresholdError> {
        let start = std::time::Instant::now();
        let range = self.range(settings)?;
        let search =
            bracket_and_bisect(&range, self.larger_is_worse(), settings.tolerance, settings.points, |values| {
                self.evaluate(values)
            })?;
        let empirical = match search.outcome {
            ThresholdOutcome::Found { converges, .. } => Some(converges),
            _ => None,
        };
        let comparison = bound.map(|bound| self.compare(bound, search.outcome));
        let benign_failure = match search.outcome {
            ThresholdOutcome::FailsEverywhere { .. } => search.scan.first().map(|probe| self.benign_failure(probe)),
            _ => None,
        };
        Ok(ThresholdReport {
            scenario: self.base.name().to_string(),
            parameter: self.parameter,
            target: self.target,
            larger_is_worse: self.larger_is_worse(),
            description: self.parameter.describe(self.target),
            runs: search.scan.len() + search.bisection.len(),
            range,
            tolerance: settings.tolerance,
            search,
            empirical,
            comparison,
            bound_note: None,
            benign_failure,
            wall_seconds: start.elapsed().as_secs_f64(),
        })
    }
}

impl ThresholdProblem<'_> {
    /// The empirical outcome of a search beside the theorem's `bound`.
    fn compare(&self, bound: TheoremBound, outcome: ThresholdOutcome) -> Comparison {
        let symbol = self.parameter.symbol();
        let unit = self.parameter.unit();
        let no_ratio = |note: String| Comparison { bound, ratio_log10: None, relation: "none", note: Some(note) };
        let (value, relation) = match outcome {
            ThresholdOutcome::Found { converges, .. } => (converges, "="),
            ThresholdOutcome::NeverFails { up_to } => (up_to, ">"),
            ThresholdOutcome::FailsEverywhere { at } => {
                return no_ratio(format!(
                    "no comparison: the run fails already at the benign end ({symbol} = {}{unit})",
                    number::short(at)
                ));
            }
        };
        let bound_log = bound.log10();
        let ratio_log10 = if self.larger_is_worse() { value.log10() - bound_log } else { bound_log - value.log10() };
        if ratio_log10.is_finite() {
            return Comparison { bound, ratio_log10: Some(ratio_log10), relation, note: None };
        }
        match outcome {
            ThresholdOutcome::NeverFails { up_to } if !self.larger_is_worse() && up_to == 0.0 => {
                no_ratio(format!("unbounded: the run converges at every resting time down to 0{unit}"))
            }
            _ => no_ratio(format!(
                "undefined: the ratio of {symbol} = {}{unit} and {} is not a finite number",
                number::short(value),
                bound
            )),
        }
    }

    /// How the run at the benign end (`probe`, which failed) ended, and what to try.
    fn benign_failure(&self, probe: &Probe) -> BenignFailure {
        let settings = &self.base.settings();
        let symbol = self.parameter.symbol();
        let unit = self.parameter.unit();
        let at = format!("{symbol} = {}{unit}", number::short(probe.value));
        let horizon = number::short(settings.horizon);
        let (outcome, explanation, hint) = match probe.diverged_at {
            Some(time) => (
                "diverged",
                format!("at the benign end ({at}) the run diverges at t = {} s", number::short(time)),
                "something other than the varied parameter makes the run fail (the windows not varied, or the \
                 plant itself): `resilient simulate` shows the run at the benign end"
                    .to_string(),
            ),
            None => (
                "not_converged",
                format!(
                    "at the benign end ({at}) the run is bounded but not converged by T = {horizon} s: tail Σ|z| = {} \
                     over [{}, {horizon}] s, above the tolerance {}",
                    probe.tail_error.map_or("?".to_string(), number::short),
                    number::short(settings.horizon - settings.convergence_window),
                    number::short(settings.convergence_tolerance)
                ),
                format!("a longer --horizon (now {horizon} s) gives the runs time to settle"),
            ),
        };
        BenignFailure {
            value: probe.value,
            outcome,
            diverged_at: probe.diverged_at,
            tail_error: probe.tail_error,
            tolerance: settings.convergence_tolerance,
            horizon: settings.horizon,
            convergence_window: settings.convergence_window,
            explanation,
            hint,
        }
    }
}

/// The name of a kind's magnitude (`bias` → `offset`).
fn magnitude_word(kind: &str) -> &'static str {
    match kind {
        "bias" => "offset",
        "ramp" => "rate",
        "scale" => "gain",
        "noise" => "deviation",
        "drop" => "loss probability",
        _ => "magnitude",
    }
}

struct Limits {
    hard_low: (f64, String),
    low_is_open: bool,
    hard_high: (f64, String),
    default_low: (f64, String),
    default_high: (f64, String),
}

fn check_settings(settings: &SearchSettings) -> Result<(), ThresholdError> {
    if !settings.tolerance.is_finite() || settings.tolerance <= 0.0 {
        return Err(ThresholdError::Setting {
            field: "tolerance",
            message: format!("must be a finite number > 0, got {}", settings.tolerance),
        });
    }
    if !(2..=10_000).contains(&settings.points) {
        return Err(ThresholdError::Setting {
            field: "points",
            message: format!("must be between 2 and 10000, got {}", settings.points),
        });
    }
    for (field, value) in [("minimum", settings.minimum), ("maximum", settings.maximum)] {
        if let Some(v) = value
            && !v.is_finite()
        {
            return Err(ThresholdError::Setting { field, message: format!("must be a finite number, got {v}") });
        }
    }
    Ok(())
}

impl ThresholdReport {
    /// The report as text for a terminal.
    pub fn to_text(&self) -> String {
        let symbol = self.parameter.symbol();
        let unit = self.parameter.unit();
        let s = |v: f64| format!("{}{unit}", number::short(v));
        let mut out = String::new();
        let mut line = |text: String| {
            out.push_str(&text);
            out.push('\n');
        };
        line(format!("threshold search: {} — varying {}", self.scenario, self.description));
        let (benign, stressful, benign_reason, stressful_reason) = if !self.larger_is_worse {
            (self.range.high, self.range.low, &self.range.high_reason, &self.range.low_reason)
        } else {
            (self.range.low, self.range.high, &self.range.low_reason, &self.range.high_reason)
        };
        line(format!(
            "searched: {symbol} from {} ({benign_reason}) to {} ({stressful_reason})",
            s(benign),
            s(stressful)
        ));
        let scan = &self.search.scan;
        let step = (self.range.high - self.range.low) / (scan.len().max(2) - 1) as f64;
        let first_failure = scan.iter().position(|p| !p.converged);
        let scan_summary = match first_failure {
            None => "converges at every point".to_string(),
            Some(0) => format!("fails already at {}", s(scan[0].value)),
            Some(k) => format!("converges up to {}, first fails at {}", s(scan[k - 1].value), s(scan[k].value)),
        };
        line(format!("scan: {}, step {} — {scan_summary}", count(scan.len(), "run", "runs"), s(step)));
        if !self.search.bisection.is_empty() {
            line(format!(
                "bisection: {}, to a tolerance of {}",
                count(self.search.bisection.len(), "run", "runs"),
                s(self.tolerance)
            ));
        }
        let worse = if self.larger_is_worse { "up to" } else { "down to" };
        match self.search.outcome {
            ThresholdOutcome::Found { converges, fails } => line(format!(
                "empirical threshold: {symbol} = {} (converges at {}, fails at {})",
                s(converges),
                s(converges),
                s(fails)
            )),
            ThresholdOutcome::NeverFails { up_to } => line(format!(
                "no threshold in the searched range: never fails {worse} {} (converges at all {} scanned points)",
                s(up_to),
                scan.len()
            )),
            ThresholdOutcome::FailsEverywhere { at } => {
                line(format!(
                    "no threshold in the searched range: the run fails already at {symbol} = {}, the benign end",
                    s(at)
                ));
                if let Some(failure) = &self.benign_failure {
                    line(format!("  {}", failure.explanation));
                    line(format!("  hint: {}", failure.hint));
                }
            }
        }
        if !self.search.converges_again_at.is_empty() {
            let values: Vec<String> = self.search.converges_again_at.iter().map(|v| number::short(*v)).collect();
            line(format!(
                "warning: the outcome is not monotone in {symbol}: after the first failure the run converges again at \
                 {}{unit}; the threshold above is the first failure",
                values.join(", ")
            ));
        }
        match &self.comparison {
            None => line(match &self.bound_note {
                Some(note) => format!("theorem bound: none — {note}"),
                None => "theorem bound: (not computed)".to_string(),
            }),
            Some(c) => {
                line(format!("theorem bound: {}", c.bound));
                let what = if self.parameter == ScheduleParameter::Resting {
                    "bound / empirical"
                } else {
                    "empirical / bound"
                };
                match (c.ratio_log10, &c.note) {
                    (Some(ratio), _) => {
                        let verdict = if ratio >= 0.0 {
                            "the theorem is conservative by this factor"
                        } else {
                            "below 1: the run fails where the theorem guarantees resilience"
                        };
                        line(format!("ratio ({what}) {} {} — {verdict}", c.relation, number::ratio(ratio)));
                    }
                    // `unbounded — …`, `no comparison — …`: no number to claim conservativeness with.
                    (None, note) => {
                        line(format!("ratio ({what}): {}", note.as_deref().unwrap_or("none").replacen(": ", " — ", 1)))
                    }
                }
            }
        }
        line(format!("{} in {:.2} s", count(self.runs, "run", "runs"), self.wall_seconds));
        out
    }

    /// The report as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a report serializes") + "\n"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn range(low: f64, high: f64) -> SearchRange {
        SearchRange { low, high, low_reason: String::new(), high_reason: String::new() }
    }

    fn oracle(converged: impl Fn(f64) -> bool) -> impl FnMut(&[f64]) -> Result<Vec<Probe>, ()> {
        move |values| {
            Ok(values
                .iter()
                .map(|&value| Probe { value, converged: converged(value), diverged_at: None, tail_error: None })
                .collect())
        }
    }

    #[test]
    fn bisection_brackets_a_known_switch_to_the_tolerance() {
        let threshold = 0.618_033_988_7;
        let search = bracket_and_bisect(&range(0.0, 2.0), true, 1e-4, 21, oracle(|v| v <= threshold)).unwrap();
        let ThresholdOutcome::Found { converges, fails } = search.outcome else { panic!("{:?}", search.outcome) };
        assert!(converges <= threshold && threshold < fails && fails - converges <= 1e-4, "{converges} {fails}");
        // Scan step 0.1 → bracket [0.6, 0.7]; ceil(log2(0.1 / 1e-4)) = 10 bisection steps.
        assert_eq!(search.scan.len(), 21);
        assert_eq!(search.bisection.len(), 10);
        assert!(search.converges_again_at.is_empty());
    }

    #[test]
    fn resting_times_are_searched_from_the_long_end() {
        // Converges for rests ≥ 5.3: the smallest converging resting time.
        let search = bracket_and_bisect(&range(0.0, 8.0), false, 1e-3, 9, oracle(|v| v >= 5.3)).unwrap();
        assert_eq!(search.scan[0].value, 8.0);
        let ThresholdOutcome::Found { converges, fails } = search.outcome else { panic!() };
        assert!(converges >= 5.3 && fails < 5.3 && converges - fails <= 1e-3);
    }

    #[test]
    fn no_threshold_and_non_monotone_outcomes_are_reported() {
        let never = bracket_and_bisect(&range(0.0, 4.0), true, 1e-3, 5, oracle(|_| true)).unwrap();
        assert_eq!(never.outcome, ThresholdOutcome::NeverFails { up_to: 4.0 });
        assert!(never.bisection.is_empty());
        let always = bracket_and_bisect(&range(0.5, 4.0), true, 1e-3, 5, oracle(|_| false)).unwrap();
        assert_eq!(always.outcome, ThresholdOutcome::FailsEverywhere { at: 0.5 });
        // Fails on [1, 2) only: the first failure is bracketed, the recovery beyond it is reported.
        let window = bracket_and_bisect(&range(0.0, 4.0), true, 1e-3, 9, oracle(|v| !(1.0..2.0).contains(&v))).unwrap();
        let ThresholdOutcome::Found { converges, fails } = window.outcome else { panic!() };
        assert!(converges < 1.0 && fails >= 1.0 && fails - converges <= 1e-3);
        assert_eq!(window.converges_again_at, vec![2.0, 2.5, 3.0, 3.5, 4.0]);
    }
}
