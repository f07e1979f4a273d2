//! The DP5-bracketed search against the all-RK4 search on the paper's bounded-duration schedule over a shortened
//! horizon: the same threshold within the tolerance, every reported end an RK4 run, and a DP5 bracket that RK4
//! contradicts (DP5 at a loose tolerance) repaired with RK4.

use resilient_cases::PaperScenario;
use resilient_controller::StandardRobustLaw;
use resilient_experiments::{
    Probe, ScheduleParameter, SearchMethod, SearchSettings, ThresholdOutcome, ThresholdProblem, ThresholdReport,
};
use resilient_simulation::{IntegratorKind, Overrides, Scenario};
use resilient_test_support::made_up as common;

/// The bounded-duration schedule over T = 4 s (its first two windows), where a run converges when it does not
/// diverge (convergence tolerance 10³ on the tail error: 4 s is too short to settle to the default 0.05).
fn short_bounded_duration() -> Scenario {
    let short = Overrides { horizon: Some(4.0), ..Default::default() };
    short
        .apply(&PaperScenario::BoundedDuration.scenario())
        .unwrap()
        .modified(|p| p.settings.convergence_tolerance = 1e3)
        .unwrap()
}

fn bracket(report: &ThresholdReport) -> (f64, f64) {
    match report.search.outcome {
        ThresholdOutcome::Found { converges, fails } => (converges, fails),
        other => panic!("{other:?}\n{}", report.to_text()),
    }
}

/// The RK4 run at `value` among the confirming runs.
fn confirming(report: &ThresholdReport, value: f64) -> Probe {
    *report.search.confirmation.iter().rev().find(|p| p.value == value).unwrap_or_else(|| panic!("{value} not run"))
}

/// The all-RK4 search of the made-up system's duration threshold (16 points up to 3 s, tolerance 1e-3 s).
fn direct_on_made_up() -> SearchSettings {
    SearchSettings { tolerance: 1e-3, points: 16, minimum: None, maximum: Some(3.0), method: SearchMethod::Direct }
}

/// Both searches of `parameter`: direct, and DP5-bracketed with `method`.
fn both(parameter: ScheduleParameter, settings: SearchSettings, method: SearchMethod) -> [ThresholdReport; 2] {
    let scenario = short_bounded_duration();
    let problem = ThresholdProblem::new(&scenario, parameter, None).unwrap();
    let direct = problem.run(&SearchSettings { method: SearchMethod::Direct, ..settings }, None).unwrap();
    let bracketed = problem.run(&SearchSettings { method, ..settings }, None).unwrap();
    [direct, bracketed]
}

/// The bracketed search's ends are RK4 runs (a converging and a failing one) and its bracket meets the direct
/// one's, so the two thresholds are within the tolerance.
fn assert_agree(direct: &ThresholdReport, bracketed: &ThresholdReport) {
    let tolerance = direct.tolerance;
    let (c_direct, f_direct) = bracket(direct);
    let (c, f) = bracket(bracketed);
    assert!(confirming(bracketed, c).converged && !confirming(bracketed, f).converged);
    assert!((f - c).abs() <= tolerance && (f_direct - c_direct).abs() <= tolerance);
    assert!((c - c_direct).abs() <= tolerance, "{c} vs {c_direct}\n{}\n{}", direct.to_text(), bracketed.to_text());
    assert_eq!(direct.method.kind, "direct");
    assert_eq!(direct.method.deciding_runs, direct.runs);
    assert_eq!(bracketed.method.kind, "dp5_bracket");
    let handed_over = bracketed.search.scan.iter().chain(&bracketed.search.bisection).filter(|p| p.handed_over).count();
    assert_eq!(bracketed.method.handed_over, handed_over);
    let confirming = bracketed.search.confirmation.len() - bracketed.method.reused;
    assert_eq!(bracketed.method.deciding_runs, confirming + handed_over);
    assert!(bracketed.method.text.contains("confirmed with RK4 dt = 0.001 s"), "{}", bracketed.method.text);
    assert!(bracketed.to_text().contains(&format!("method: {}", bracketed.method.text)));
}

#[test]
fn a_bracketed_duration_search_agrees_with_the_all_rk4_one() {
    let settings = SearchSettings { tolerance: 2e-3, points: 8, maximum: Some(1.2), ..Default::default() };
    let [direct, bracketed] = both(ScheduleParameter::Duration, settings, SearchMethod::dp5_bracket());
    assert_agree(&direct, &bracketed);
    assert_eq!(bracketed.search.confirmation.len(), 2, "DP5 at rtol 1e-8 and RK4 agree on this bracket");
}

#[test]
fn a_bracketed_delay_search_agrees_with_the_all_rk4_one() {
    let settings = SearchSettings { tolerance: 2e-3, points: 8, ..Default::default() };
    let [direct, bracketed] = both(ScheduleParameter::Delay, settings, SearchMethod::dp5_bracket());
    assert_agree(&direct, &bracketed);
}

#[test]
fn a_bracket_that_rk4_contradicts_is_repaired_with_rk4() {
    // The made-up system of `common`, whose duration threshold is known in closed form and whose outcome is monotone
    // in the duration (the paper's schedule at T = 4 s alternates near its switch). DP5 at rtol = atol = 0.5
    // brackets elsewhere; RK4 disagrees at an end, and the repaired bracket holds the exact threshold.
    let scenario = common::scenario(&[(0.5, 1.0)], 4.0, 8.0);
    let exact = common::duration_threshold(0.5);
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, None).unwrap();
    let settings = direct_on_made_up();
    let direct = problem.run(&settings, None).unwrap();
    let SearchMethod::Dp5Bracket { handover_share, handover_at_start, .. } = SearchMethod::dp5_bracket() else {
        unreachable!()
    };
    let loose = SearchMethod::Dp5Bracket { rtol: 0.5, atol: 0.5, handover_share, handover_at_start };
    let bracketed = problem.run(&SearchSettings { method: loose, ..settings }, None).unwrap();
    assert!(bracketed.search.confirmation.len() > 2, "RK4 confirmed the loose bracket:\n{}", bracketed.to_text());
    assert_agree(&direct, &bracketed);
    let (converges, fails) = bracket(&bracketed);
    assert!(converges <= exact + 1e-9 && exact - 1e-9 < fails, "[{converges}, {fails}] misses {exact}");
}

/// The made-up system with x(0) and its divergence threshold 100 times larger (|x| up to 10³; a linear system, so the
/// same threshold): the bracketing runs diverge at 10 times the run without anomaly's largest |x| = 100, not at the
/// fixed 10², so DP5 brackets where RK4 does and RK4 confirms both ends at once. At the fixed 10², every run that
/// rises above 100 would count as failing and RK4 would contradict the bracket.
#[test]
fn a_scenario_with_large_states_brackets_at_a_threshold_scaled_to_them() {
    let settings = direct_on_made_up();
    let exact = common::duration_threshold(0.5);
    for (scale, threshold) in [(1.0, "|x| > 10 ("), (100.0, "|x| > 1000 (")] {
        let scenario = common::scaled_scenario(scale, &[(0.5, 1.0)], 4.0, 8.0);
        let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, None).unwrap();
        let direct = problem.run(&settings, None).unwrap();
        let method = SearchMethod::dp5_bracket();
        let bracketed = problem.run(&SearchSettings { method, ..settings }, None).unwrap();
        assert!(bracketed.method.text.contains(threshold), "{}", bracketed.method.text);
        assert_eq!(bracketed.search.confirmation.len(), 2, "RK4 contradicted the bracket:\n{}", bracketed.to_text());
        assert_agree(&direct, &bracketed);
        let (converges, fails) = bracket(&bracketed);
        assert!(converges <= exact + 1e-9 && exact - 1e-9 < fails, "[{converges}, {fails}] misses {exact}");
    }
}

/// A DP5-bracketed duration search of two points to 0.1 s on the bounded-duration schedule over T = 2 s, changed by
/// `overrides`.
fn two_point_search(overrides: Overrides) -> ThresholdReport {
    let overrides = Overrides { horizon: Some(2.0), ..overrides };
    let scenario = overrides.apply(&PaperScenario::BoundedDuration.scenario()).unwrap();
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, None).unwrap();
    let settings =
        SearchSettings { tolerance: 0.1, points: 2, method: SearchMethod::dp5_bracket(), ..Default::default() };
    problem.run(&settings, None).unwrap()
}

#[test]
fn a_scenario_that_runs_dp5_itself_is_searched_directly_and_says_why() {
    let report = two_point_search(Overrides { integrator: Some(IntegratorKind::Dp5), ..Default::default() });
    assert_eq!(report.method.kind, "direct");
    assert!(report.search.confirmation.is_empty());
    assert_eq!(report.method.deciding_runs, report.runs);
    assert_eq!(report.method.fallback.as_deref(), Some("the scenario runs DP5 itself"));
    assert!(
        report.to_text().contains("(not bracketed with DP5: the scenario runs DP5 itself)"),
        "{}",
        report.to_text()
    );
}

/// DP5 integrates the switching sign law (held modes, located crossings), so its search is bracketed with DP5 and
/// confirmed with the scenario's RK4 like any other.
#[test]
fn the_sign_law_is_bracketed_with_dp5_and_confirmed_with_rk4() {
    let report = two_point_search(Overrides { robust: Some(StandardRobustLaw::Sign), ..Default::default() });
    assert_eq!(report.method.kind, "dp5_bracket", "{}", report.to_text());
    assert!(report.method.fallback.is_none());
    assert_eq!(report.method.deciding_runs, report.search.confirmation.len());
}

/// With no evaluations allowed, every DP5 bracketing run is handed over at its first step: the scan and the
/// bisection are then RK4's own runs at the same values, so the outcome is the direct search's exactly, the
/// bracket's ends are among the handed-over runs (confirmed without running again), and every run is an RK4 run.
#[test]
fn a_search_whose_every_run_is_handed_over_is_the_direct_search() {
    let settings = SearchSettings { tolerance: 2e-3, points: 8, maximum: Some(1.2), ..Default::default() };
    let everything = SearchMethod::Dp5Bracket { rtol: 1e-8, atol: 1e-10, handover_share: 0.0, handover_at_start: 0.0 };
    let [direct, bracketed] = both(ScheduleParameter::Duration, settings, everything);
    assert_eq!(bracketed.search.outcome, direct.search.outcome);
    assert_eq!(
        bracketed.search.scan.iter().map(|p| (p.value, p.converged)).collect::<Vec<_>>(),
        direct.search.scan.iter().map(|p| (p.value, p.converged)).collect::<Vec<_>>()
    );
    assert!(bracketed.search.scan.iter().chain(&bracketed.search.bisection).all(|p| p.handed_over));
    assert_eq!(bracketed.method.handed_over, direct.runs);
    assert_eq!(bracketed.method.reused, 2);
    assert_eq!(bracketed.runs, direct.runs);
    assert_eq!(bracketed.method.deciding_runs, bracketed.runs);
    assert!(bracketed.method.text.contains(&format!("{} of them stopped", direct.runs)), "{}", bracketed.method.text);
    assert_agree(&direct, &bracketed);
}
