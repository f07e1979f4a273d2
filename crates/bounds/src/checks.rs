//! The checks of the theorems' assumptions against the scenario and its run.

use resilient_simulation::Scenario;

use crate::report::{AssumptionCheck, BoundsReport, BoxReport, BoxSource, CheckStatus, RunCheck};
use crate::theorems::BoundInputs;
use crate::variants::{Variant, VariantBounds};

/// A divergence as one clause of a check's detail: `diverged at t = 2.9210 s (x2_2 became non-finite, largest
/// state just before: x3_2 = 1.569e5)`. The renderers split a detail into lines at `; `, so the clause holds none:
/// its parenthesis closes on the same line.
fn divergence_clause(divergence: &resilient_simulation::Divergence) -> String {
    divergence.to_string().replace("; ", ", ")
}

pub(crate) fn assumption_checks(
    scenario: &Scenario,
    inputs: &BoundInputs,
    state_box: &BoxReport,
    run: Option<&RunCheck>,
    not_applicable: Option<&str>,
) -> Vec<AssumptionCheck> {
    let mut checks = Vec::new();
    // `subsystems`: the check's findings per subsystem, each naming its subsystem (empty for most checks).
    let mut check = |assumption: &str, status: CheckStatus, detail: String, subsystems: Vec<String>| {
        checks.push(AssumptionCheck { assumption: assumption.to_string(), status, detail, subsystems });
    };
    let gamma = inputs.gain;
    check(
        "γ > 1 (Theorems 1–2)",
        if gamma > 1.0 { CheckStatus::Holds } else { CheckStatus::Fails },
        format!("γ = min_i γ_i = {gamma}"),
        Vec::new(),
    );
    match not_applicable {
        Some(reason) => check("replay anomalies (Section II.B)", CheckStatus::Fails, reason.to_string(), Vec::new()),
        None => check(
            "replay anomalies (Section II.B)",
            CheckStatus::Holds,
            if scenario.schedule().is_empty() {
                "no anomaly window".into()
            } else {
                format!("{} replay windows", scenario.schedule().windows().len())
            },
            Vec::new(),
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
            Vec::new(),
        );
    }
    // ‖θ̂_i‖ < θ̄ and |λ̂_i| < λ̄ (after eq. 13): by projection, or else only as far as the run shows.
    let controllers = scenario.system().controllers();
    let (theta_bar, lambda_bar) = (inputs.theta_bar, inputs.lambda_bar);
    let mut failures = Vec::new();
    let mut unchecked = Vec::new();
    for (i, controller) in controllers.iter().enumerate() {
        match controller.projection() {
            Some(p) => {
                // The projection only removes the outward part of an update on the ball's surface: it keeps
                // estimates inside that start inside, and never brings in one that starts outside.
                let outside = controller.estimates_outside_projection();
                if p.weight_bound > theta_bar || p.bounding_parameter_bound > lambda_bar {
                    failures.push(format!(
                        "subsystem {}: projection keeps ‖θ̂‖ ≤ {} and |λ̂| ≤ {}, above θ̄ = {theta_bar}, λ̄ = {lambda_bar}",
                        i + 1,
                        p.weight_bound,
                        p.bounding_parameter_bound
                    ));
                } else if !outside.is_empty() {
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
                        "subsystem {}: projection on, but {}, and a projection never brings an estimate inside{reached}",
                        i + 1,
                        resilient_controller::OutsideProjection::describe_all(&outside)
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
        check(estimates, CheckStatus::Fails, format!("θ̄ = {theta_bar}, λ̄ = {lambda_bar}"), failures);
    } else if !unchecked.is_empty() {
        check(
            estimates,
            CheckStatus::Unverified,
            format!("projection off and no run checked (subsystems {unchecked:?})"),
            Vec::new(),
        );
    } else {
        check(estimates, CheckStatus::Holds, format!("θ̄ = {theta_bar}, λ̄ = {lambda_bar}"), Vec::new());
    }
    check(
        "‖θ*_i‖ < θ̄, |λ*_i| < λ̄ (Section II.C)",
        CheckStatus::Unverified,
        "θ*_i and λ*_i are the unknown optimal parameters; θ̄ and λ̄ are taken as given".into(),
        Vec::new(),
    );
    if let BoxSource::Baseline { divergence: Some(d), .. } = &state_box.source {
        check(
            "the baseline run stays bounded (default box)",
            CheckStatus::Fails,
            format!("the baseline run {}; the box holds its path up to there", divergence_clause(d)),
            Vec::new(),
        );
    }
    let region = "the run stays in the box (Assumptions 1, 2, 4 hold on it)";
    match (&state_box.source, run) {
        (BoxSource::Unused, _) => {
            check(region, CheckStatus::Unverified, "every Lipschitz constant was given; no box".into(), Vec::new())
        }
        (_, None) => check(region, CheckStatus::Unverified, "the run was not checked".into(), Vec::new()),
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
                    Vec::new(),
                )
            }
            None => check(
                region,
                CheckStatus::Holds,
                "the boxes it visited".to_string(),
                run.visited.iter().enumerate().map(|(i, b)| format!("subsystem {}: {b}", i + 1)).collect(),
            ),
        },
    }
    checks
}

impl BoundsReport {
    /// The assumptions of Theorem 1 that fail for variant `v` (docs/bounds.md §3, §5): every failing check, and for
    /// `paper` with gains that differ its min_i γ_i in the terms γ makes grow. Empty when every checked assumption
    /// holds: only then is the ratio of an empirical threshold to v's t_d* a conservativeness.
    pub fn failing_assumptions(&self, v: &VariantBounds) -> Vec<String> {
        let mut failing: Vec<String> =
            self.checks.iter().filter(|c| c.status == CheckStatus::Fails).map(|c| c.assumption.clone()).collect();
        let heterogeneous = self.gains.iter().any(|g| *g != self.inputs.gain);
        if v.variant == Variant::Paper && heterogeneous {
            let high = self.gains.iter().copied().fold(self.inputs.gain, f64::max);
            failing.push(format!(
                "γ bounds the growing terms of w1, w2 (γ_i from {} to {}, the printed bound takes min_i γ_i; \
                 docs/bounds.md §3)",
                resilient_text::number::short(self.inputs.gain),
                resilient_text::number::short(high)
            ));
        }
        failing
    }
}
