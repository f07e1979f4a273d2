//! The bounds of a scenario: its constants, its Lipschitz constants over a box, both theorems, and the checks of
//! their assumptions against the scenario's own run.

use resilient_anomaly::AnomalySchedule;
use resilient_model::NeighbourStates;
use resilient_simulation::Scenario;

use crate::error::{BoundsError, input};
use crate::lipschitz::{
    Maximum, NonFinite, SamplingSettings, StateBox, central_gradient, central_jacobian, lipschitz_euclidean,
    lipschitz_sum_norm,
};
use crate::magnitude::Bound;
use crate::report::{
    AssumptionCheck, BoundsReport, BoxReport, BoxSource, CheckStatus, LipschitzEstimate, LipschitzMethod,
    LipschitzReport, RunCheck, SubsystemLipschitz, WindowReport,
};
use crate::run_check::{divergence_exit, run_and_check};
use crate::theorems::{BoundInputs, LipschitzConstants};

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
    let everything_given =
        overrides.alpha.is_some() && overrides.beta.is_some() && overrides.pi.is_some() && overrides.omega.is_some();
    let mut baseline_result = None;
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
            let simulation = |source| BoundsError::Simulation { run: "baseline", source };
            let baseline = scenario
                .modified(|p| {
                    p.schedule = AnomalySchedule::none();
                    p.settings.sample_interval = dense_sampling(scenario.settings());
                })
                .map_err(|e| simulation(e.into()))?;
            let (result, check) = run_and_check(&baseline, None).map_err(simulation)?;
            let boxes = check.visited.iter().map(|b| b.enlarged(relative_margin, absolute_margin)).collect();
            let divergence = result.metrics.divergence.clone();
            baseline_result = Some((result, check));
            BoxReport { source: BoxSource::Baseline { relative_margin, absolute_margin, divergence }, boxes }
        }
    };
    let lipschitz =
        estimate_constants(scenario, overrides, &state_box.boxes, &options.sampling).map_err(|error| {
            match (&state_box.source, error) {
                (BoxSource::Baseline { divergence: Some(d), .. }, error @ BoundsError::NonFiniteGradient { .. }) => {
                    input("box", format!("the default box holds the baseline run, which {d}; {error}"))
                }
                (_, error) => error,
            }
        })?;
    let constants = LipschitzConstants {
        alpha: lipschitz.alpha.value,
        beta: lipschitz.beta.value,
        pi: lipschitz.pi.value,
        omega: lipschitz.omega.value,
    };
    let inputs =
        BoundInputs::from_scenario(scenario, constants, options.theta_bar, options.lambda_bar, &options.vartheta)?;
    let mut duration = inputs.duration_bound()?;
    let mut resting = inputs.resting_bound()?;
    let schedule = &scenario.schedule();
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
    let windows = schedule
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
        let check = match baseline_result {
            // The baseline stays inside the box grown from it, unless it diverged.
            Some((result, check)) if schedule.is_empty() => {
                RunCheck { left_box: divergence_exit(network, &result, &state_box.boxes), ..check }
            }
            _ => {
                let simulation = |source| BoundsError::Simulation { run: "anomalous", source };
                let run = scenario
                    .modified(|p| p.settings.sample_interval = dense_sampling(scenario.settings()))
                    .map_err(|e| simulation(e.into()))?;
                run_and_check(&run, Some(&state_box.boxes)).map_err(simulation)?.1
            }
        };
        Some(check)
    } else {
        None
    };
    let checks = assumption_checks(scenario, options, &inputs, &state_box, run.as_ref(), not_applicable.as_deref());
    let controllers = scenario.system().controllers();
    Ok(BoundsReport {
        scenario: scenario.name().to_string(),
        description: scenario.description().to_string(),
        gains: controllers.iter().map(|c| c.design().gain()).collect(),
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
    })
}

/// The output sample interval of the runs behind the box and the checks: the scenario's, but at least 10⁴
/// samples over the horizon (1.5 ms for the paper's 15 s), so that an excursion between two of the scenario's own
/// samples is not missed (memory stays bounded by the 10⁴ rows).
fn dense_sampling(settings: &resilient_simulation::SimulationSettings) -> f64 {
    settings.sample_interval.min(settings.horizon / 1e4)
}

fn non_finite(constant: &'static str, i: usize) -> impl FnOnce(NonFinite) -> BoundsError {
    move |e| BoundsError::NonFiniteGradient { constant, subsystem: i + 1, point: e.point }
}

fn subsystem_estimate(maximum: Maximum, method: LipschitzMethod, region: StateBox) -> SubsystemLipschitz {
    SubsystemLipschitz {
        value: maximum.value,
        method,
        region,
        point: maximum.point,
        samples: maximum.samples,
        evaluations: maximum.evaluations,
    }
}

fn constant_estimate(region: StateBox) -> SubsystemLipschitz {
    SubsystemLipschitz {
        value: 0.0,
        method: LipschitzMethod::Constant,
        region,
        point: Vec::new(),
        samples: 0,
        evaluations: 0,
    }
}

fn combine(given: Option<f64>, subsystems: Vec<SubsystemLipschitz>) -> LipschitzEstimate {
    match given {
        Some(value) => LipschitzEstimate { value, given: true, subsystems: Vec::new(), attained_by: None },
        None => {
            let mut attained_by = 0;
            for (i, s) in subsystems.iter().enumerate() {
                if s.value > subsystems[attained_by].value {
                    attained_by = i;
                }
            }
            LipschitzEstimate {
                value: subsystems[attained_by].value,
                given: false,
                subsystems,
                attained_by: Some(attained_by),
            }
        }
    }
}

fn method(exact: bool) -> LipschitzMethod {
    if exact { LipschitzMethod::ExactGradient } else { LipschitzMethod::CentralDifferences }
}

/// One subsystem's estimates of L_α_i, L_β_i, L_π_i, L_Ω_i (`None` where the constant is given).
type SubsystemConstants = [Option<SubsystemLipschitz>; 4];

/// The four constants: given, or per subsystem the sampled supremum of the gradient norm in its box. Subsystems are
/// estimated in parallel (each estimate is deterministic, so the result does not depend on the threads); the first
/// failing subsystem in network order is reported.
fn estimate_constants(
    scenario: &Scenario,
    overrides: &LipschitzOverrides,
    boxes: &[StateBox],
    sampling: &SamplingSettings,
) -> Result<LipschitzReport, BoundsError> {
    use rayon::prelude::*;
    let m = scenario.system().network().len();
    let estimates: Vec<Result<SubsystemConstants, BoundsError>> =
        (0..m).into_par_iter().map(|i| subsystem_constants(scenario, overrides, boxes, sampling, i)).collect();
    let (mut alpha, mut beta, mut pi, mut omega) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for estimate in estimates {
        let [a, b, p, o] = estimate?;
        for (list, value) in [(&mut alpha, a), (&mut beta, b), (&mut pi, p), (&mut omega, o)] {
            list.extend(value);
        }
    }
    Ok(LipschitzReport {
        alpha: combine(overrides.alpha, alpha),
        beta: combine(overrides.beta, beta),
        pi: combine(overrides.pi, pi),
        omega: combine(overrides.omega, omega),
    })
}

/// The estimates of subsystem `i` (see [`estimate_constants`]).
fn subsystem_constants(
    scenario: &Scenario,
    overrides: &LipschitzOverrides,
    boxes: &[StateBox],
    sampling: &SamplingSettings,
    i: usize,
) -> Result<SubsystemConstants, BoundsError> {
    let network = scenario.system().network();
    let controllers = scenario.system().controllers();
    let (mut alpha, mut beta, mut pi, mut omega) = (None, None, None, None);
    let dynamics = network.subsystem(i);
    let n = network.order(i);
    let mut probe = vec![0.0; n];
    if overrides.alpha.is_none() {
        // L_α_i = sup ‖∇α_i‖_∞ over the subsystem's box (Assumption 1).
        let region = boxes[i].clone();
        let exact = dynamics.nominal_gradient(&vec![0.0; n], &mut probe);
        let maximum = if exact {
            lipschitz_sum_norm(&region, sampling, |x, g| {
                dynamics.nominal_gradient(x, g);
            })
        } else {
            lipschitz_sum_norm(&region, sampling, |x, g| central_gradient(|y| dynamics.nominal_dynamics(y), x, g))
        }
        .map_err(non_finite("L_alpha", i))?;
        alpha = Some(subsystem_estimate(maximum, method(exact), region));
    }
    if overrides.beta.is_none() {
        // L_β_i = sup ‖∇β_i‖_∞ over the product of the neighbours' boxes: the paper's ℓ1 form over x̄_i (eq. 35)
        // sums the differences of all neighbour states, so for β_i = Σ_j χ_ij(x_j) the constant is the largest
        // partial of any χ_ij, not the sum of the χ_ij's own constants.
        let neighbours = network.neighbours(i);
        let region = StateBox::product(neighbours.iter().map(|&j| &boxes[j as usize]));
        if neighbours.is_empty() {
            beta = Some(constant_estimate(region));
        } else {
            // The box's point is x̄_i itself, the neighbours' states one after the other: read it through a view
            // with the neighbours' own offsets, without a network-wide buffer.
            let offsets = network.state_offsets();
            let mut local_offsets = vec![0];
            for &j in neighbours {
                let n_j = offsets[j as usize + 1] - offsets[j as usize];
                local_offsets.push(local_offsets.last().copied().unwrap_or(0) + n_j);
            }
            let local: Vec<u32> = (0..neighbours.len() as u32).collect();
            fn view<'v>(x: &'v [f64], offsets: &'v [usize], local: &'v [u32]) -> NeighbourStates<'v> {
                NeighbourStates::new(x, offsets, local)
            }
            let mut probe = vec![0.0; region.dimension()];
            let exact = dynamics.interconnection_gradient(&view(region.lower(), &local_offsets, &local), &mut probe);
            let maximum = if exact {
                lipschitz_sum_norm(&region, sampling, |x, g| {
                    dynamics.interconnection_gradient(&view(x, &local_offsets, &local), g);
                })
            } else {
                lipschitz_sum_norm(&region, sampling, |x, g| {
                    central_gradient(|y| dynamics.interconnection(&view(y, &local_offsets, &local)), x, g)
                })
            }
            .map_err(non_finite("L_beta", i))?;
            beta = Some(subsystem_estimate(maximum, method(exact), region));
        }
    }
    let controller = &controllers[i];
    if overrides.pi.is_none() {
        // L_π_i = sup ‖∂π_i/∂x‖₂ (spectral norm) over the subsystem's box (Assumption 2).
        let basis = controller.basis();
        let p = basis.len();
        let region = boxes[i].clone();
        if p == 0 {
            pi = Some(constant_estimate(region));
        } else {
            let mut probe = vec![0.0; p * n];
            let exact = basis.jacobian(&vec![0.0; n], &mut probe);
            let maximum = if exact {
                lipschitz_euclidean(&region, sampling, p, |x, j| {
                    basis.jacobian(x, j);
                })
            } else {
                lipschitz_euclidean(&region, sampling, p, |x, j| {
                    central_jacobian(|y, out| basis.evaluate(y, out), p, x, j)
                })
            }
            .map_err(non_finite("L_pi", i))?;
            pi = Some(subsystem_estimate(maximum, method(exact), region));
        }
    }
    if overrides.omega.is_none() {
        // L_Ω_i = sup ‖∇Ω_i‖_∞ over the subsystem's box (Assumption 4).
        let bounding = controller.bounding_function();
        let region = boxes[i].clone();
        let exact = bounding.gradient(&vec![0.0; n], &mut probe);
        let maximum = if exact {
            lipschitz_sum_norm(&region, sampling, |x, g| {
                bounding.gradient(x, g);
            })
        } else {
            lipschitz_sum_norm(&region, sampling, |x, g| central_gradient(|y| bounding.evaluate(y), x, g))
        }
        .map_err(non_finite("L_Omega", i))?;
        omega = Some(subsystem_estimate(maximum, method(exact), region));
    }
    Ok([alpha, beta, pi, omega])
}

/// A divergence as one clause of a check's detail: `diverged at t = 2.9210 s (x2_2 became non-finite, largest
/// state just before: x3_2 = 1.569e5)`. The renderers split a detail into lines at `; `, so the clause holds none:
/// its parenthesis closes on the same line.
fn divergence_clause(divergence: &resilient_simulation::Divergence) -> String {
    divergence.to_string().replace("; ", ", ")
}

fn assumption_checks(
    scenario: &Scenario,
    options: &AnalysisOptions,
    inputs: &BoundInputs,
    state_box: &BoxReport,
    run: Option<&RunCheck>,
    not_applicable: Option<&str>,
) -> Vec<AssumptionCheck> {
    let mut checks = Vec::new();
    let mut check = |assumption: &str, status: CheckStatus, detail: String| {
        checks.push(AssumptionCheck { assumption: assumption.to_string(), status, detail });
    };
    let gamma = inputs.gain;
    check(
        "γ > 1 (Theorems 1–2)",
        if gamma > 1.0 { CheckStatus::Holds } else { CheckStatus::Fails },
        format!("γ = min_i γ_i = {gamma}"),
    );
    match not_applicable {
        Some(reason) => check("replay anomalies (Section II.B)", CheckStatus::Fails, reason.to_string()),
        None => check(
            "replay anomalies (Section II.B)",
            CheckStatus::Holds,
            if scenario.schedule().is_empty() {
                "no anomaly window".into()
            } else {
                format!("{} replay windows", scenario.schedule().windows().len())
            },
        ),
    }
    // Eq. 25 has one anomaly at a time (an interval and its channel set B_h): windows that overlap in time on
    // different channels are not separate anomalies, and Theorem 2 is not evaluated across an overlap.
    let windows = scenario.schedule().windows();
    let overlaps: Vec<String> = (1..windows.len())
        .filter(|&h| windows[h].start < windows[h - 1].end())
        .map(|h| format!("windows {} and {}", h, h + 1))
        .collect();
    if !overlaps.is_empty() {
        check(
            "one anomaly at a time (eq. 25: an interval [t_h, t_h + t_d,h) and its channel set B_h)",
            CheckStatus::Fails,
            format!(
                "{} overlap in time on different channels, so their resting time is negative and Theorem 2 is not \
                 evaluated between them; to treat them as one anomaly, write one window on the union of their channels",
                overlaps.join(", ")
            ),
        );
    }
    // ‖θ̂_i‖ < θ̄ and |λ̂_i| < λ̄ (after eq. 13): by projection, or else only as far as the run shows.
    let controllers = scenario.system().controllers();
    let (theta_bar, lambda_bar) = (options.theta_bar, options.lambda_bar);
    let mut failures = Vec::new();
    let mut unchecked = Vec::new();
    for (i, controller) in controllers.iter().enumerate() {
        match controller.projection() {
            Some(p) => {
                // The projection only removes the outward part of an update on the ball's surface: it keeps
                // estimates inside that start inside, and never brings in one that starts outside.
                let initial = controller.initial_weights().iter().map(|w| w * w).sum::<f64>().sqrt();
                let initial_bound = controller.initial_bounding_parameter().abs();
                if p.weight_bound > theta_bar || p.bounding_parameter_bound > lambda_bar {
                    failures.push(format!(
                        "subsystem {}: projection keeps ‖θ̂‖ ≤ {} and |λ̂| ≤ {}, above θ̄ = {theta_bar}, λ̄ = {lambda_bar}",
                        i + 1,
                        p.weight_bound,
                        p.bounding_parameter_bound
                    ));
                } else if initial > p.weight_bound || initial_bound > p.bounding_parameter_bound {
                    // (An estimate that starts inside stays inside up to one step's update: the projection acts
                    // on the update law, so a discrete run can overshoot the surface by O(dt).)
                    let reached = run
                        .map(|run| {
                            format!(
                                "; the run reaches ‖θ̂‖ = {:.4}, |λ̂| = {:.4}",
                                run.max_weight_norm[i], run.max_bounding_parameter[i]
                            )
                        })
                        .unwrap_or_default();
                    failures.push(format!(
                        "subsystem {}: projection on, but ‖θ̂_i(0)‖ = {initial:.4}, |λ̂_i(0)| = {initial_bound:.4} start \
                         outside its bounds ({}, {}), and a projection never brings an estimate inside{reached}",
                        i + 1,
                        p.weight_bound,
                        p.bounding_parameter_bound
                    ));
                }
            }
            None => match run {
                Some(run) => {
                    let (weights, bound) = (run.max_weight_norm[i], run.max_bounding_parameter[i]);
                    if weights >= theta_bar || bound >= lambda_bar {
                        let initial = controller.initial_weights().iter().map(|w| w * w).sum::<f64>().sqrt();
                        let already = if initial >= theta_bar {
                            format!(" (‖θ̂_i(0)‖ = {initial:.4} already)")
                        } else {
                            String::new()
                        };
                        failures.push(format!(
                            "subsystem {}: projection off, the run reaches ‖θ̂‖ = {weights:.4}{already}, |λ̂| = {bound:.4}",
                            i + 1
                        ));
                    }
                }
                None => unchecked.push(i + 1),
            },
        }
    }
    let estimates = "‖θ̂_i‖ < θ̄, |λ̂_i| < λ̄ (after eq. 13)";
    if !failures.is_empty() {
        check(estimates, CheckStatus::Fails, format!("θ̄ = {theta_bar}, λ̄ = {lambda_bar}; {}", failures.join("; ")));
    } else if !unchecked.is_empty() {
        check(
            estimates,
            CheckStatus::Unverified,
            format!("projection off and no run checked (subsystems {unchecked:?})"),
        );
    } else {
        check(estimates, CheckStatus::Holds, format!("θ̄ = {theta_bar}, λ̄ = {lambda_bar}"));
    }
    check(
        "‖θ*_i‖ < θ̄, |λ*_i| < λ̄ (Section II.C)",
        CheckStatus::Unverified,
        "θ*_i and λ*_i are the unknown optimal parameters; θ̄ and λ̄ are taken as given".into(),
    );
    if let BoxSource::Baseline { divergence: Some(d), .. } = &state_box.source {
        check(
            "the baseline run stays bounded (default box)",
            CheckStatus::Fails,
            format!("the baseline run {}; the box holds its path up to there", divergence_clause(d)),
        );
    }
    let region = "the run stays in the box (Assumptions 1, 2, 4 hold on it)";
    match (&state_box.source, run) {
        (BoxSource::Unused, _) => {
            check(region, CheckStatus::Unverified, "every Lipschitz constant was given; no box".into())
        }
        (_, None) => check(region, CheckStatus::Unverified, "the run was not checked".into()),
        (_, Some(run)) => match &run.left_box {
            Some(exit) => {
                let value = exit.value.map_or("a non-finite value".to_string(), |v| format!("{v:.4}"));
                let divergence =
                    run.divergence.as_ref().map(|d| format!("; the run {}", divergence_clause(d))).unwrap_or_default();
                check(
                    region,
                    CheckStatus::Fails,
                    format!(
                        "at t = {:.3} s {} = {value} is outside [{:.4}, {:.4}]{divergence}",
                        exit.time, exit.state, exit.range.0, exit.range.1
                    ),
                )
            }
            None => check(
                region,
                CheckStatus::Holds,
                format!("visited {}", run.visited.iter().map(|b| b.to_string()).collect::<Vec<_>>().join("; ")),
            ),
        },
    }
    checks
}
