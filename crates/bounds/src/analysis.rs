//! The bounds of a scenario: its constants, its Lipschitz constants over a box, both theorems, and the checks of
//! their assumptions against the scenario's own run.

use std::sync::atomic::{AtomicBool, Ordering};

use resilient_anomaly::AnomalySchedule;
use resilient_simulation::{Scenario, ScenarioParameters};

use crate::checks::assumption_checks;
use crate::error::{BoundsError, input};
use crate::estimates::estimate_constants;
use crate::lipschitz::{SamplingSettings, StateBox};
use crate::magnitude::Bound;
use crate::progress::{AnalysisProgress, AnalysisStage, Silent};
use crate::report::{BoundsReport, BoxReport, BoxSource, RunCheck, WindowReport};
use crate::run_check::{divergence_exit, run_and_check};
use crate::theorems::{BoundInputs, LipschitzConstants};
use crate::variants::{Interconnection, Variant, VariantBounds, VariantWindowInput, variant_bounds};

/// Lipschitz constants the user gives instead of estimates (`None`: estimate it).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LipschitzOverrides {
    /// L_α.
    pub alpha: Option<f64>,
    /// L_β.
    pub beta: Option<f64>,
    /// L_π.
    pub pi: Option<f64>,
    /// L_Ω.
    pub omega: Option<f64>,
}

impl LipschitzOverrides {
    /// Whether all four are given (then no box is needed).
    pub fn all_given(&self) -> bool {
        self.alpha.is_some() && self.beta.is_some() && self.pi.is_some() && self.omega.is_some()
    }
}

/// The box over which the Lipschitz constants are estimated.
#[derive(Debug, Clone, PartialEq)]
pub enum BoxChoice {
    /// The smallest box holding `x(0)` and the output samples of the baseline run (the scenario with
    /// [`AnomalySchedule::none`], sampled at least 10⁴ times over its horizon), each side grown by
    /// `relative_margin` × its width + `absolute_margin`.
    Baseline {
        /// Relative margin per side (default 0.1).
        relative_margin: f64,
        /// Absolute margin per side (default 0.1).
        absolute_margin: f64,
    },
    /// One box per subsystem, over its own coordinates.
    Given(Vec<StateBox>),
}

impl Default for BoxChoice {
    /// The baseline box with margins 10% + 0.1.
    fn default() -> Self {
        BoxChoice::Baseline { relative_margin: 0.1, absolute_margin: 0.1 }
    }
}

/// Where θ̄ and λ̄ come from (‖θ*_i‖, ‖θ̂_i‖ < θ̄ and |λ*_i|, |λ̂_i| < λ̄, after eq. 13).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub enum ParameterBounds {
    /// [`AnalysisOptions::theta_bar`] and [`AnalysisOptions::lambda_bar`] as given.
    #[default]
    Given,
    /// The projection's bounds, the largest over the subsystems (`max_i` of its ‖θ̂_i‖ and |λ̂_i| bounds); an error
    /// when a subsystem's projection is off.
    Projection,
    /// The supremum of ‖θ̂_i‖ and of |λ̂_i| over the subsystems and the baseline run (no anomaly), times
    /// `1 + relative_margin`, plus `absolute_margin`.
    BaselineRun {
        /// Relative margin (default 0.1).
        relative_margin: f64,
        /// Absolute margin, so that an estimate that stays at 0 still has a bound above it (default 0.01).
        absolute_margin: f64,
    },
}

impl ParameterBounds {
    /// The baseline run's suprema with margins 10% + 0.01.
    pub const FROM_BASELINE_RUN: ParameterBounds =
        ParameterBounds::BaselineRun { relative_margin: 0.1, absolute_margin: 0.01 };
}

/// How [`analyse`] computes the bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisOptions {
    /// θ̄ (default 1, docs/model.md §7).
    pub theta_bar: f64,
    /// λ̄ (default 1).
    pub lambda_bar: f64,
    /// ϑ_i: one value for every subsystem, or one per subsystem (default 1).
    pub vartheta: Vec<f64>,
    /// Constants given instead of estimated.
    pub lipschitz: LipschitzOverrides,
    /// The box of the estimates.
    pub state_box: BoxChoice,
    /// How hard the estimates look.
    pub sampling: SamplingSettings,
    /// Run the scenario (anomaly windows included) to check the box and ‖θ̂‖ < θ̄ against what it does.
    pub check_run: bool,
    /// Where θ̄ and λ̄ come from (default: as given).
    pub parameter_bounds: ParameterBounds,
    /// The variants of the bounds to compute besides the printed ones (default: all three; `paper` repeats the
    /// printed constants of [`BoundsReport::duration`] and [`BoundsReport::resting`]).
    pub variants: Vec<Variant>,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            theta_bar: 1.0,
            lambda_bar: 1.0,
            vartheta: vec![1.0],
            lipschitz: LipschitzOverrides::default(),
            state_box: BoxChoice::default(),
            sampling: SamplingSettings::default(),
            check_run: true,
            parameter_bounds: ParameterBounds::Given,
            variants: Variant::ALL.to_vec(),
        }
    }
}

impl BoundInputs {
    /// The inputs of a scenario: γ = min_i γ_i, c_m = max_i c_i,m and b_m = max_i b_i,m from the exact backstepping
    /// constants (eq. 23–24), `z_i(0) = T_i x_i(0)` (eq. 3), the durations of the schedule's windows; the Lipschitz
    /// constants, θ̄, λ̄ and ϑ_i (one value for all or one per subsystem) as given.
    pub fn from_scenario(
        scenario: &Scenario,
        lipschitz: LipschitzConstants,
        theta_bar: f64,
        lambda_bar: f64,
        vartheta: &[f64],
    ) -> Result<Self, BoundsError> {
        let system = &scenario.system();
        let network = system.network();
        let controllers = system.controllers();
        let m = network.len();
        let vartheta = match vartheta.len() {
            1 => vec![vartheta[0]; m],
            n if n == m => vartheta.to_vec(),
            n => return Err(input("vartheta", format!("has {n} values; give one value or one per subsystem ({m})"))),
        };
        let initial_errors = controllers
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let mut z = vec![0.0; network.order(i)];
                c.design().error_coordinates(network.block(system.initial_state(), i), &mut z);
                z
            })
            .collect();
        let inputs = Self {
            gain: controllers.iter().map(|c| c.design().gain()).fold(f64::INFINITY, f64::min),
            c_max: controllers.iter().map(|c| c.design().c_max()).fold(0.0, f64::max),
            b_max: controllers.iter().map(|c| c.design().b_max()).fold(0.0, f64::max),
            lipschitz,
            theta_bar,
            lambda_bar,
            vartheta,
            initial_errors,
            durations: scenario.schedule().windows().iter().map(|w| w.duration).collect(),
        };
        inputs.validate()?;
        Ok(inputs)
    }
}

/// The bounds of a scenario (Theorems 1 and 2) with every constant and the checks of their assumptions.
///
/// 1. Unless every Lipschitz constant is given, the box: stated, or (default) the baseline run's box with margins.
/// 2. Per subsystem and constant, the largest gradient norm found in the box (see [`crate::lipschitz`]); L_* is
///    the largest over the subsystems (eq. 22).
/// 3. Theorem 1 and, per window, Theorem 2, from [`BoundInputs::from_scenario`].
/// 4. With [`AnalysisOptions::check_run`], the scenario's own run: does it leave the box, does ‖θ̂_i‖ reach θ̄?
pub fn analyse(scenario: &Scenario, options: &AnalysisOptions) -> Result<BoundsReport, BoundsError> {
    analyse_reporting(scenario, options, &Silent)
}

/// [`analyse`], reporting each stage and how far it has got to `progress` (a progress bar on large networks).
pub fn analyse_reporting(
    scenario: &Scenario,
    options: &AnalysisOptions,
    progress: &dyn AnalysisProgress,
) -> Result<BoundsReport, BoundsError> {
    analyse_with(scenario, options, progress, None)
}

/// [`analyse`] for many scenarios at once, in parallel, with one baseline run for every group of scenarios that
/// differ only in their anomaly schedule, name and description (the baseline run is the scenario without anomaly,
/// so it is the same for all of them): the paper's four anomaly scenarios under one reading share one. The results
/// are those of [`analyse`] on each scenario, in order.
///
/// Scenarios are grouped by the `Debug` form of their closed-loop system and simulation settings, which prints
/// every parameter of the built-in types; a custom subsystem, basis or bounding function whose `Debug` omits a
/// parameter that changes its run must not be analysed here with another scenario that differs only in it.
pub fn analyse_all(scenarios: &[Scenario], options: &AnalysisOptions) -> Vec<Result<BoundsReport, BoundsError>> {
    use rayon::prelude::*;
    let keys: Vec<String> = scenarios.iter().map(baseline_key).collect();
    let firsts: Vec<usize> = (0..keys.len()).filter(|&k| !keys[..k].contains(&keys[k])).collect();
    let group: Vec<usize> =
        keys.iter().map(|key| firsts.iter().position(|&f| keys[f] == *key).expect("every key has a first")).collect();
    let baselines: Vec<Option<Result<RunCheck, BoundsError>>> =
        firsts.par_iter().map(|&k| needs_baseline(options).then(|| baseline_run(&scenarios[k], &Silent))).collect();
    scenarios
        .par_iter()
        .zip(&group)
        .map(|(scenario, &g)| analyse_with(scenario, options, &Silent, baselines[g].as_ref()))
        .collect()
}

/// What identifies a scenario's baseline run: its system and settings, not its schedule, name or description.
fn baseline_key(scenario: &Scenario) -> String {
    format!("{:?}\n{:?}", scenario.system(), scenario.settings())
}

/// Whether the analysis reads the baseline run: for the default box (unless every Lipschitz constant is given) or
/// for θ̄ and λ̄ from it.
fn needs_baseline(options: &AnalysisOptions) -> bool {
    matches!(options.state_box, BoxChoice::Baseline { .. }) && !options.lipschitz.all_given()
        || matches!(options.parameter_bounds, ParameterBounds::BaselineRun { .. })
}

/// [`analyse_reporting`] with the baseline run's check already made (by [`analyse_all`]) or `None` (run it here
/// when needed).
fn analyse_with(
    scenario: &Scenario,
    options: &AnalysisOptions,
    progress: &dyn AnalysisProgress,
    shared_baseline: Option<&Result<RunCheck, BoundsError>>,
) -> Result<BoundsReport, BoundsError> {
    let baseline = |scenario: &Scenario, progress: &dyn AnalysisProgress| match shared_baseline {
        Some(shared) => shared.clone(),
        None => baseline_run(scenario, progress),
    };
    let network = scenario.system().network();
    let m = network.len();
    let overrides = &options.lipschitz;
    for (field, value) in
        [("L_alpha", overrides.alpha), ("L_beta", overrides.beta), ("L_pi", overrides.pi), ("L_Omega", overrides.omega)]
    {
        if let Some(v) = value
            && !(v.is_finite() && v >= 0.0)
        {
            return Err(input(field, format!("must be a finite number ≥ 0, got {v}")));
        }
    }
    let samples = options.sampling.samples;
    if !(1..=SamplingSettings::MAX_SAMPLES).contains(&samples) {
        return Err(input(
            "samples",
            format!("must be between 1 and {}, got {samples}", SamplingSettings::MAX_SAMPLES),
        ));
    }
    let everything_given = overrides.all_given();
    let mut baseline_check = None;
    let state_box = match &options.state_box {
        BoxChoice::Given(boxes) => {
            if boxes.len() != m {
                return Err(input("box", format!("has {} subsystem boxes for {m} subsystems", boxes.len())));
            }
            for (i, b) in boxes.iter().enumerate() {
                if b.dimension() != network.order(i) {
                    return Err(input(
                        "box",
                        format!(
                            "subsystem {} has order {} but its box has {} ranges",
                            i + 1,
                            network.order(i),
                            b.dimension()
                        ),
                    ));
                }
                // A coordinate held at one value: the estimates would take no derivative along it, and no trajectory
                // that moves it stays in the box.
                if let Some(k) = (0..b.dimension()).find(|&k| b.lower()[k] >= b.upper()[k]) {
                    return Err(input(
                        "box",
                        format!(
                            "subsystem {}, coordinate {}: [{}, {}] is a single point; the Lipschitz constants need \
                             a box with lower < upper in every coordinate",
                            i + 1,
                            k + 1,
                            b.lower()[k] + 0.0, // −0 as 0
                            b.upper()[k] + 0.0
                        ),
                    ));
                }
            }
            BoxReport { source: BoxSource::Given, boxes: boxes.clone() }
        }
        BoxChoice::Baseline { .. } if everything_given => BoxReport { source: BoxSource::Unused, boxes: Vec::new() },
        &BoxChoice::Baseline { relative_margin, absolute_margin } => {
            for (field, value) in [("relative_margin", relative_margin), ("absolute_margin", absolute_margin)] {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(input(field, format!("must be a finite number ≥ 0, got {value}")));
                }
            }
            let check = baseline(scenario, progress)?;
            let boxes = check.visited.iter().map(|b| b.enlarged(relative_margin, absolute_margin)).collect();
            let divergence = check.divergence.clone();
            baseline_check = Some(check);
            BoxReport { source: BoxSource::Baseline { relative_margin, absolute_margin, divergence }, boxes }
        }
    };
    // The run under the anomaly needs only the box, as the Lipschitz estimates do: where it runs (a schedule with
    // windows; without, it may be the baseline's own check, decided below), the two run at once. The results are
    // the same either way (each is deterministic); an error of the estimates still comes first, and stops the run
    // beside them, whose result would be dropped.
    let schedule = &scenario.schedule();
    let stop = AtomicBool::new(false);
    let anomalous_run = || {
        let simulation = |source| BoundsError::Simulation { run: "anomalous", source };
        let run = scenario.modified(watched).map_err(|e| simulation(e.into()))?;
        let boxes = Some(&state_box.boxes[..]);
        run_and_check(&run, boxes, AnalysisStage::AnomalousRun, progress, Some(&stop)).map_err(simulation)
    };
    let estimates = || {
        let estimates = estimate_constants(scenario, overrides, &state_box.boxes, &options.sampling, progress);
        if estimates.is_err() {
            stop.store(true, Ordering::Relaxed);
        }
        estimates
    };
    let (lipschitz, early_run) = if options.check_run && !schedule.is_empty() {
        let (lipschitz, run) = rayon::join(estimates, anomalous_run);
        (lipschitz, Some(run))
    } else {
        (estimates(), None)
    };
    let lipschitz = lipschitz.map_err(|error| match (&state_box.source, error) {
        (BoxSource::Baseline { divergence: Some(d), .. }, error @ BoundsError::NonFiniteGradient { .. }) => {
            input("box", format!("the default box holds the baseline run, which {d}; {error}"))
        }
        (_, error) => error,
    })?;
    let constants = LipschitzConstants {
        alpha: lipschitz.alpha.value,
        beta: lipschitz.beta.value,
        pi: lipschitz.pi.value,
        omega: lipschitz.omega.value,
    };
    let (theta_bar, lambda_bar) = match options.parameter_bounds {
        ParameterBounds::Given => (options.theta_bar, options.lambda_bar),
        ParameterBounds::Projection => projection_bounds(scenario)?,
        ParameterBounds::BaselineRun { relative_margin, absolute_margin } => {
            for (field, value) in [("relative_margin", relative_margin), ("absolute_margin", absolute_margin)] {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(input(field, format!("must be a finite number ≥ 0, got {value}")));
                }
            }
            if baseline_check.is_none() {
                baseline_check = Some(baseline(scenario, progress)?);
            }
            let check = baseline_check.as_ref().expect("just run");
            let sup = |values: &[f64]| values.iter().copied().fold(0.0, f64::max);
            let widen = |field: &str, value: f64| {
                let bound = value * (1.0 + relative_margin) + absolute_margin;
                if bound.is_finite() {
                    Ok(bound)
                } else {
                    Err(input(field, format!("the baseline run's supremum {value} gives no finite bound")))
                }
            };
            (widen("theta_bar", sup(&check.max_weight_norm))?, widen("lambda_bar", sup(&check.max_bounding_parameter))?)
        }
    };
    let inputs = BoundInputs::from_scenario(scenario, constants, theta_bar, lambda_bar, &options.vartheta)?;
    let mut duration = inputs.duration_bound()?;
    let mut resting = inputs.resting_bound()?;
    let not_applicable = (!schedule.is_replay_only()).then(|| {
        let mut kinds: Vec<&str> = Vec::new();
        for kind in schedule.windows().iter().filter(|w| !w.kind.is_replay()).map(|w| w.kind.name()) {
            if !kinds.contains(&kind) {
                kinds.push(kind);
            }
        }
        format!("Theorems 1–2 apply to replay anomalies only; this schedule has {} windows", kinds.join(", "))
    });
    if let Some(reason) = &not_applicable {
        duration.t_d_bound = Bound::Undefined { reason: reason.clone() };
        resting.required = resting.required.iter().map(|_| Bound::Undefined { reason: reason.clone() }).collect();
    }
    let resting_times = schedule.resting_times();
    let windows: Vec<WindowReport> = schedule
        .windows()
        .iter()
        .enumerate()
        .map(|(h, w)| {
            let resting_time = resting_times.get(h).copied();
            let required = resting.required[h].clone();
            let resting_holds = match (&not_applicable, resting_time) {
                (None, Some(t_r)) => resting.holds(w.duration, t_r),
                _ => None,
            };
            WindowReport {
                start: w.start,
                duration: w.duration,
                resting_time,
                kind: w.kind.name().to_string(),
                channels: w.channels.clone(),
                duration_holds: duration.holds(w.duration),
                required_resting_time: required,
                resting_holds,
            }
        })
        .collect();
    let run = if options.check_run {
        let check = match (early_run, baseline_check) {
            (Some(run), _) => run?,
            // The baseline stays inside the box grown from it, unless it diverged.
            (None, Some(check)) if schedule.is_empty() => {
                RunCheck { left_box: divergence_exit(network, check.divergence.as_ref(), &state_box.boxes), ..check }
            }
            (None, _) => anomalous_run()?,
        };
        Some(check)
    } else {
        None
    };
    let checks = assumption_checks(scenario, &inputs, &state_box, run.as_ref(), not_applicable.as_deref());
    let controllers = scenario.system().controllers();
    let gains: Vec<f64> = controllers.iter().map(|c| c.design().gain()).collect();
    let neighbours: Vec<Vec<usize>> =
        (0..m).map(|i| network.neighbours(i).iter().map(|&j| j as usize).collect()).collect();
    let reader_constants = (!lipschitz.beta.given).then(|| lipschitz.beta.subsystems.iter().map(|s| s.value).collect());
    let interconnection = Interconnection::new(&neighbours, reader_constants, lipschitz.beta.value)?;
    let window_inputs: Vec<VariantWindowInput> = windows
        .iter()
        .map(|w| VariantWindowInput {
            channels: w.channels.clone(),
            duration: w.duration,
            resting_time: w.resting_time,
        })
        .collect();
    let mut variants = Vec::new();
    for &variant in &options.variants {
        if !variants.iter().any(|v: &VariantBounds| v.variant == variant) {
            variants.push(variant_bounds(
                variant,
                &inputs,
                &gains,
                &interconnection,
                &window_inputs,
                not_applicable.as_deref(),
            )?);
        }
    }
    Ok(BoundsReport {
        scenario: scenario.name().to_string(),
        description: scenario.description().to_string(),
        gains,
        c_max_per_subsystem: controllers.iter().map(|c| c.design().c_max()).collect(),
        b_max_per_subsystem: controllers.iter().map(|c| c.design().b_max()).collect(),
        inputs,
        lipschitz,
        state_box,
        run,
        duration,
        resting,
        windows,
        checks,
        not_applicable,
        parameter_bounds: options.parameter_bounds,
        variants,
    })
}

/// What the scenario without anomaly, densely sampled, does.
fn baseline_run(scenario: &Scenario, progress: &dyn AnalysisProgress) -> Result<RunCheck, BoundsError> {
    let simulation = |source| BoundsError::Simulation { run: "baseline", source };
    let baseline = scenario
        .modified(|p| {
            p.schedule = AnomalySchedule::none();
            watched(p);
        })
        .map_err(|e| simulation(e.into()))?;
    run_and_check(&baseline, None, AnalysisStage::BaselineRun, progress, None).map_err(simulation)
}

/// θ̄ and λ̄ from the projection's bounds: the largest over the subsystems.
fn projection_bounds(scenario: &Scenario) -> Result<(f64, f64), BoundsError> {
    let mut bounds = (0.0f64, 0.0f64);
    for (i, controller) in scenario.system().controllers().iter().enumerate() {
        let Some(p) = controller.projection() else {
            return Err(input(
                "theta_bar",
                format!("subsystem {} has no projection, so θ̄ and λ̄ cannot come from its bounds", i + 1),
            ));
        };
        bounds = (bounds.0.max(p.weight_bound), bounds.1.max(p.bounding_parameter_bound));
    }
    Ok(bounds)
}

/// The settings of the runs behind the box and the checks, which only a [`run_and_check`] watch reads: sampled at
/// least 10⁴ times over the horizon (1.5 ms for the paper's 15 s) so that an excursion between two of the
/// scenario's own samples is not missed, and recording no subsystem (the watch sees every subsystem's state and
/// estimates at every sample whatever the trajectory holds, so the samples skip the trajectory's controls and rows;
/// memory stays bounded).
fn watched(parameters: &mut ScenarioParameters) {
    let settings = &mut parameters.settings;
    settings.sample_interval = settings.sample_interval.min(settings.horizon / 1e4);
    settings.recorded_subsystems = Some(Vec::new());
}
