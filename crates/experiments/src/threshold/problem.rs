//! A threshold search on a scenario: the parameter, the windows it changes, the scenario at each value and the runs.

use rayon::prelude::*;
use resilient_simulation::{EvaluationLimit, IntegratorChoice, Scenario, SimulationError, simulate, simulate_within};

use super::{
    BenignFailure, Comparison, MethodReport, Probe, Search, SearchMethod, SearchRange, SearchSettings, ThresholdError,
    ThresholdOutcome, ThresholdReport, bracket_and_bisect, confirm_bracket,
};

/// The divergence threshold of the bracketing runs of a DP5-bracketed search: far lower than the default 10⁶,
/// because DP5's error control takes ever smaller steps on the way up (the paper's long-duration run: 5 175 RHS
/// evaluations to |x| = 10³, 1.3 million to 10⁶), and a run still below it once DP5 has spent a quarter of RK4's
/// evaluations is handed over to RK4. The paper's converging runs stay below |x| = 10 (x(0) = (3, 2); the 25 runs of
/// `resilient paper` peak at 4.9–9.0), so 10² leaves them a factor of 10. On `resilient paper`, 10³ handed 163 runs
/// over (264 of the 1237 runs RK4 runs), 10² 107 (208), every search's outcome the same. A bracketing run's verdict
/// only guides the search: the reported bracket's ends are runs of the scenario's own integrator, which keep the
/// scenario's threshold.
pub const BRACKETING_DIVERGENCE_THRESHOLD: f64 = 1e2;

/// A scenario whose run without any anomaly reaches |x| = P brackets with the divergence threshold
/// `max(BRACKETING_DIVERGENCE_THRESHOLD, BRACKETING_PEAK_FACTOR · P)` (never above its own): the factor of 10 the
/// fixed threshold leaves the paper's runs, kept for scenarios whose states are larger. The paper's runs without
/// anomaly stay below |x| = 10, so theirs is 10².
pub const BRACKETING_PEAK_FACTOR: f64 = 10.0;

/// DP5's relative tolerance in the bracketing runs (`--bracket-rtol`). A bracketing run only says whether a value
/// converges; the reported bracket's ends are the scenario's RK4 runs whatever it is. On the paper's 25 searches
/// (`resilient paper`, quiet, 2 threads): rtol 1e-8 (DP5's own default, as accurate as RK4 at dt = 1e-3) 6.96 s,
/// 282 runs handed over; 1e-7 6.40 s; 1e-6 5.87 s, 163 handed over, the same verdicts and thresholds as 1e-8 (one
/// failing end 0.2 ms apart); 1e-5 5.23 s, five thresholds moved within the tolerance; 1e-4 4.79 s, but one
/// threshold moved by 24 ms (default bounded-duration: RK4's outcome alternates near its switch, and the rougher
/// bracket found another switch). 1e-6 is the loosest that keeps the searches' outcomes those of 1e-8.
pub const BRACKETING_RTOL: f64 = 1e-6;

/// The share of the scenario's RK4 evaluations to the same time a DP5 bracketing run may use (beyond
/// [`HANDOVER_AT_START`]); past it, the run stops and the value is run with the scenario's RK4 instead. DP5 is cheap
/// where a run converges and dear on the stiff way up to a blow-up: on the paper's 25 searches with RK4 at dt = 1e-3
/// (60 000 evaluations over 15 s), DP5 at rtol 1e-8 took 3 425 evaluations at the median on converging runs (5 782
/// at the 90th percentile, 40 939 at most) and 49 970 on diverging ones (up to 14.6 million). At rtol 1e-8
/// `resilient paper` took 7.0 s with a quarter, 7.9 s with a fixed 15 000 evaluations, 10.1 s with a tenth
/// (converging runs handed over too) and 85 s without hand-over; at [`BRACKETING_RTOL`] the share matters little
/// (0.15 to 1: 5.91 to 5.94 s). The outcome of a handed-over run is RK4's, as the report says.
pub const HANDOVER_SHARE: f64 = 0.25;

/// The evaluations a DP5 bracketing run may use before [`HANDOVER_SHARE`] applies (its start-up, the first steps
/// after each breakpoint).
pub const HANDOVER_AT_START: f64 = 2000.0;
use crate::variation::{ScheduleChange, VariationError};
use resilient_anomaly::{AnomalySchedule, ScheduleParameter, Target};
use resilient_bounds::TheoremBound;
use resilient_text::{list, number};

/// A threshold search on a scenario: which parameter, for which windows.
#[derive(Debug, Clone)]
pub struct ThresholdProblem<'a> {
    pub(super) base: &'a Scenario,
    /// `base` recording no subsystem and computing no MSE: a probe needs only whether and when the run converges or
    /// diverges, so its runs skip the trajectory's interpolation and control evaluations at every output sample and
    /// the metric grid before the convergence window (the integration is the same).
    probes: Scenario,
    pub(super) parameter: ScheduleParameter,
    pub(super) target: Target,
    /// The bracketing threshold of the first DP5-bracketed search, with the integrator and limit of its run without
    /// anomaly: a later search of the same problem with the same method (`resilient paper`'s finer probe of a
    /// found duration) reuses it instead of running that run again.
    bracketing: std::sync::OnceLock<(IntegratorChoice, EvaluationLimit, f64)>,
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
        let probes = base
            .modified(|p| {
                p.settings.recorded_subsystems = Some(Vec::new());
                p.settings.record_weights = false;
                p.settings.mean_square_error = false;
            })
            .map_err(VariationError::from)?;
        let target = target.unwrap_or(parameter.default_target());
        let problem = Self { base, probes, parameter, target, bracketing: std::sync::OnceLock::new() };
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

    /// True when larger values are more severe (durations, delays, magnitudes), false for resting times and for a
    /// magnitude below a harmless magnitude other than 0 (a scale's gain below 1: the benign gain 1 is then the upper
    /// end, smaller gains corrupt more).
    pub fn larger_is_worse(&self) -> bool {
        match self.parameter {
            ScheduleParameter::Resting => false,
            ScheduleParameter::Magnitude => {
                !self.shared_harmless().is_some_and(|harmless| self.current_value().is_ok_and(|m| m < harmless))
            }
            _ => true,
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
        self.scenario_on(self.base, value)
    }

    /// `base` (the base scenario, perhaps with another integrator) with the parameter set to `value`.
    fn scenario_on(&self, base: &Scenario, value: f64) -> Result<Scenario, VariationError> {
        let schedule = self.change(value).apply(base.schedule(), base.system().network().len())?;
        Ok(base.with_schedule(schedule)?)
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

    pub(super) fn selected(&self, h: usize) -> bool {
        match self.target {
            Target::All => true,
            Target::Window(k) => h + 1 == k,
        }
    }

    /// Runs the base scenario at each value, in parallel (on the current rayon pool).
    pub fn evaluate(&self, values: &[f64]) -> Result<Vec<Probe>, ThresholdError> {
        self.evaluate_on(&self.probes, values)
    }

    /// Runs `base` at each value, in parallel.
    fn evaluate_on(&self, base: &Scenario, values: &[f64]) -> Result<Vec<Probe>, ThresholdError> {
        let symbol = self.parameter.symbol();
        values
            .par_iter()
            .map(|&value| {
                let scenario = self.scenario_on(base, value)?;
                let result =
                    simulate(&scenario).map_err(|source| ThresholdError::Simulation { symbol, value, source })?;
                Ok(Probe::of(value, &result, false))
            })
            .collect()
    }

    /// Runs `bracketing` (the DP5 base) at each value, in parallel; a run that needs more than `limit` allows is
    /// stopped there and the value run with the scenario's own integrator instead (its probe says so).
    fn evaluate_handing_over(
        &self,
        bracketing: &Scenario,
        limit: EvaluationLimit,
        values: &[f64],
    ) -> Result<Vec<Probe>, ThresholdError> {
        let symbol = self.parameter.symbol();
        values
            .par_iter()
            .map(|&value| {
                let failure = |source| ThresholdError::Simulation { symbol, value, source };
                match simulate_within(&self.scenario_on(bracketing, value)?, limit) {
                    Ok(result) => Ok(Probe::of(value, &result, false)),
                    Err(SimulationError::EvaluationsExhausted { .. }) => {
                        let result = simulate(&self.scenario_on(&self.probes, value)?).map_err(failure)?;
                        Ok(Probe::of(value, &result, true))
                    }
                    Err(source) => Err(failure(source)),
                }
            })
            .collect()
    }

    /// The divergence threshold of the bracketing runs: [`BRACKETING_DIVERGENCE_THRESHOLD`], or
    /// [`BRACKETING_PEAK_FACTOR`] times the largest |x| of the scenario's run without any anomaly (x(0) and the step
    /// ends, with the bracketing integrator, within `limit`) where that is larger, and never above the scenario's
    /// own threshold. A scenario whose converging states reach the hundreds keeps its converging runs below the
    /// bracketing threshold. When the run without anomaly diverges or exhausts `limit`, its states say nothing about
    /// the converging ones' scale, and the fixed threshold stands.
    fn bracketing_divergence(&self, integrator: IntegratorChoice, limit: EvaluationLimit) -> f64 {
        if let Some(&(used, used_limit, threshold)) = self.bracketing.get()
            && (used, used_limit) == (integrator, limit)
        {
            return threshold;
        }
        let own = self.base.settings().divergence_threshold;
        let nominal = self.probes.modified(|p| {
            p.schedule = AnomalySchedule::none();
            p.settings.integrator = integrator;
        });
        let peak = match nominal.map(|scenario| simulate_within(&scenario, limit)) {
            Ok(Ok(result)) if result.metrics.divergence.is_none() => result.metrics.max_abs_state,
            _ => 0.0,
        };
        let threshold = own.min(BRACKETING_DIVERGENCE_THRESHOLD.max(BRACKETING_PEAK_FACTOR * peak));
        // Only the first search's is kept; another method's search computes its own.
        let _ = self.bracketing.set((integrator, limit, threshold));
        threshold
    }

    /// When a DP5 bracketing run is handed over: once it has used more than `share` of what the scenario's RK4
    /// spends to reach the same time (4 evaluations per step), beyond `at_start`.
    fn handover_limit(&self, share: f64, at_start: f64) -> EvaluationLimit {
        match self.base.settings().integrator {
            IntegratorChoice::Rk4 { dt } => EvaluationLimit { at_start, per_second: share * 4.0 / dt },
            IntegratorChoice::Dp5 { .. } => EvaluationLimit::NONE,
        }
    }

    /// Searches the threshold and compares it with `bound` when given.
    pub fn run(
        &self,
        settings: &SearchSettings,
        bound: Option<TheoremBound>,
    ) -> Result<ThresholdReport, ThresholdError> {
        let start = std::time::Instant::now();
        let range = self.range(settings)?;
        let (search, method) = self.search(&range, settings)?;
        let empirical = match search.outcome {
            ThresholdOutcome::Found { converges, .. } => Some(converges),
            _ => None,
        };
        let comparison = bound.map(|bound| self.compare(bound, search.outcome));
        // The deciding integrator's run at the benign end: the scan's first run of a direct search, a confirming run
        // of a bracketed one.
        let benign_failure = match search.outcome {
            ThresholdOutcome::FailsEverywhere { at } => search
                .confirmation
                .iter()
                .rev()
                .find(|p| p.value == at)
                .or(search.scan.first())
                .map(|probe| self.benign_failure(probe)),
            _ => None,
        };
        Ok(ThresholdReport {
            scenario: self.base.name().to_string(),
            parameter: self.parameter,
            target: self.target,
            larger_is_worse: self.larger_is_worse(),
            description: self.parameter.describe(self.target),
            runs: search.scan.len() + search.bisection.len() + search.confirmation.len() - method.reused,
            range,
            tolerance: settings.tolerance,
            method,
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
    /// The scan and the bisection over `range` as `settings.method` says, and how they were made.
    fn search(&self, range: &SearchRange, settings: &SearchSettings) -> Result<(Search, MethodReport), ThresholdError> {
        let deciding = describe(&self.base.settings().integrator);
        let direct = |fallback: Option<String>| -> Result<(Search, MethodReport), ThresholdError> {
            let search =
                bracket_and_bisect(range, self.larger_is_worse(), settings.tolerance, settings.points, |values| {
                    self.evaluate(values)
                })?;
            let runs = search.scan.len() + search.bisection.len();
            let text = match &fallback {
                None => format!("scan and bisection with {deciding}: {runs} runs"),
                Some(why) => format!("scan and bisection with {deciding}: {runs} runs (not bracketed with DP5: {why})"),
            };
            let method = MethodReport {
                handed_over: 0,
                reused: 0,
                kind: "direct",
                bracketing: deciding.clone(),
                deciding: deciding.clone(),
                deciding_runs: runs,
                fallback,
                text,
            };
            Ok((search, method))
        };
        let SearchMethod::Dp5Bracket { rtol, atol, handover_share, handover_at_start } = settings.method else {
            return direct(None);
        };
        if matches!(self.base.settings().integrator, IntegratorChoice::Dp5 { .. }) {
            return direct(Some("the scenario runs DP5 itself".into()));
        }
        let integrator = IntegratorChoice::Dp5 { rtol, atol };
        let handover = self.handover_limit(handover_share, handover_at_start);
        let divergence = self.bracketing_divergence(integrator, handover);
        let bracketing_base = match self.probes.modified(|p| {
            p.settings.integrator = integrator;
            p.settings.divergence_threshold = divergence;
        }) {
            Ok(base) => base,
            Err(refusal) => return direct(Some(refusal.to_string())),
        };
        let larger_is_worse = self.larger_is_worse();
        let mut search = bracket_and_bisect(range, larger_is_worse, settings.tolerance, settings.points, |values| {
            self.evaluate_handing_over(&bracketing_base, handover, values)
        })?;
        // The handed-over runs are runs of the deciding integrator already: an end of the bracket among them is
        // confirmed without running it again.
        let decided: Vec<Probe> =
            search.scan.iter().chain(&search.bisection).filter(|p| p.handed_over).copied().collect();
        let mut reused = 0;
        let scan_step = (range.high - range.low) / (settings.points.max(2) - 1) as f64;
        let confirmed =
            confirm_bracket(range, larger_is_worse, settings.tolerance, scan_step, search.outcome, |values| {
                let known = |v: f64| decided.iter().find(|p| p.value == v).copied();
                let fresh: Vec<f64> = values.iter().copied().filter(|&v| known(v).is_none()).collect();
                let mut ran = self.evaluate(&fresh)?.into_iter();
                let probes: Vec<Probe> = values
                    .iter()
                    .map(|&v| known(v).or_else(|| ran.next()).expect("one probe per fresh value"))
                    .collect();
                reused += values.len() - fresh.len();
                Ok::<_, ThresholdError>(probes)
            })?;
        let handed_over = decided.len();
        search.outcome = confirmed.outcome;
        search.converges_again_at.extend(confirmed.converges_again_at);
        search.confirmation = confirmed.probes;
        let bracketing = format!("{}, diverged at |x| > {}", describe(&integrator), number::short(divergence));
        let runs = search.confirmation.len() - reused + handed_over;
        let deciding_name = self.base.settings().integrator.keyword().to_uppercase();
        let handed = match handed_over {
            0 => String::new(),
            n => format!(
                "; {n} of them stopped once DP5 had spent {} times {deciding_name}'s evaluations to the same time and \
                 run with {deciding_name}",
                number::short(handover_share)
            ),
        };
        let confirming = list::count(runs, &format!("{deciding_name} run"), &format!("{deciding_name} runs"));
        let again = match reused {
            0 => String::new(),
            n => format!(", {n} of the bracket's ends among the runs handed over"),
        };
        let method = MethodReport {
            kind: "dp5_bracket",
            text: format!(
                "scan and bisection with {bracketing} ({} runs{handed}), bracket confirmed with {deciding}{again}: \
                 {confirming}",
                search.scan.len() + search.bisection.len(),
            ),
            bracketing,
            deciding,
            deciding_runs: runs,
            handed_over,
            reused,
            fallback: None,
        };
        Ok((search, method))
    }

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

/// An integrator in words: `RK4 dt = 0.001 s`, `DP5 rtol 1e-8, atol 1e-10`.
fn describe(integrator: &IntegratorChoice) -> String {
    match *integrator {
        IntegratorChoice::Rk4 { dt } => format!("RK4 dt = {} s", number::short(dt)),
        IntegratorChoice::Dp5 { rtol, atol } => {
            format!("DP5 rtol {}, atol {}", number::short(rtol), number::short(atol))
        }
    }
}
