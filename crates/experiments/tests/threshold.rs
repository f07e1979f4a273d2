//! Threshold searches on the made-up system of `common`, whose thresholds are known in closed form.

use resilient_test_support::made_up as common;

use resilient_experiments::{
    ScheduleParameter, SearchMethod, SearchSettings, Target, Theorem, TheoremBound, ThresholdError, ThresholdOutcome,
    ThresholdProblem,
};
use resilient_simulation::simulate;

#[test]
fn the_closed_form_of_the_made_up_system_matches_the_simulation() {
    // Window [0.5, 1.5): x falls from e^{-1} to x* − (x* − e^{-1}) e, no divergence; converges afterwards.
    let scenario = common::scenario(&[(0.5, 1.0)], 4.0, 8.0);
    let result = simulate(&scenario).unwrap();
    assert!(result.metrics.converged);
    let expected = common::after_window((-1.0f64).exp(), 1.0);
    let at = result.trajectory.column("t").unwrap().iter().position(|t| (t - 1.5).abs() < 1e-9).unwrap();
    let x = result.trajectory.column("x1_1").unwrap()[at];
    assert!((x - expected).abs() < 1e-9, "{x} vs {expected}");
    // The largest |x| (−4.15 at the window's end) stays below D = 10.
    assert!((result.metrics.max_abs_state - expected.abs()).abs() < 1e-9);
}

#[test]
fn bisection_finds_the_known_duration_threshold() {
    let scenario = common::scenario(&[(0.5, 1.0)], 4.0, 8.0);
    let exact = common::duration_threshold(0.5);
    assert!((exact - 1.597).abs() < 1e-3, "{exact}");
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, None).unwrap();
    let settings =
        SearchSettings { tolerance: 1e-3, points: 16, minimum: None, maximum: Some(3.0), method: SearchMethod::Direct };
    let report = problem.run(&settings, None).unwrap();
    let ThresholdOutcome::Found { converges, fails } = report.search.outcome else { panic!("{report:?}") };
    assert!(converges <= exact + 1e-9 && exact - 1e-9 < fails, "[{converges}, {fails}] misses {exact}");
    assert!(fails - converges <= 1e-3);
    assert_eq!(report.empirical, Some(converges));
    assert!(report.search.converges_again_at.is_empty());
    // Scan step 3/15 = 0.2 s → ceil(log2(0.2 / 1e-3)) = 8 bisection steps.
    assert_eq!(report.search.bisection.len(), 8);
    assert_eq!(report.runs, 16 + 8);
    let text = report.to_text();
    assert!(text.contains("theorem bound: (not computed)"), "{text}");
    assert!(text.contains("empirical threshold: t_d = "), "{text}");
}

#[test]
fn bisection_finds_the_known_resting_threshold() {
    // Window 1: [0.5, 1.5); window 2: 1.2 s long after a resting time; τ = 5 s ≥ every window's end.
    let scenario = common::scenario(&[(0.5, 1.0), (3.0, 1.2)], 5.0, 10.0);
    let exact = common::resting_threshold(0.5, 1.0, 1.2);
    assert!((exact - 0.756).abs() < 1e-3, "{exact}");
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Resting, None).unwrap();
    assert_eq!(problem.target(), Target::Window(1));
    let settings =
        SearchSettings { tolerance: 1e-3, points: 11, minimum: None, maximum: Some(2.0), method: SearchMethod::Direct };
    let report = problem.run(&settings, None).unwrap();
    assert_eq!(report.range.low, 0.0);
    let ThresholdOutcome::Found { converges, fails } = report.search.outcome else { panic!("{report:?}") };
    assert!(fails < exact + 1e-9 && exact - 1e-9 <= converges, "[{fails}, {converges}] misses {exact}");
    assert!(converges - fails <= 1e-3);
}

#[test]
fn a_theorem_bound_gives_the_conservativeness() {
    let scenario = common::scenario(&[(0.5, 1.0)], 4.0, 8.0);
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, None).unwrap();
    let settings =
        SearchSettings { tolerance: 1e-2, points: 8, minimum: None, maximum: Some(3.0), method: SearchMethod::Direct };
    let bound = TheoremBound::seconds(Theorem::Duration, 1.6e-3);
    let report = problem.run(&settings, Some(bound)).unwrap();
    let comparison = report.comparison.as_ref().unwrap();
    let empirical = report.empirical.unwrap();
    assert!((comparison.ratio_log10.unwrap() - (empirical / 1.6e-3).log10()).abs() < 1e-12);
    assert_eq!(comparison.relation, "=");
    let text = report.to_text();
    assert!(text.contains("theorem bound: t_d* = 0.001600 s (Theorem 1)"), "{text}");
    assert!(text.contains("the theorem is conservative"), "{text}");
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
    assert_eq!(json["comparison"]["bound"]["value"]["seconds"], 1.6e-3);
    assert_eq!(json["search"]["outcome"]["kind"], "found");
}

#[test]
fn no_threshold_in_range_is_said_plainly() {
    // Durations up to 1 s never reach D.
    let scenario = common::scenario(&[(0.5, 1.0)], 4.0, 8.0);
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, None).unwrap();
    let settings = SearchSettings {
        tolerance: 1e-3,
        points: 4,
        minimum: Some(0.1),
        maximum: Some(1.0),
        method: SearchMethod::Direct,
    };
    let report = problem.run(&settings, None).unwrap();
    assert_eq!(report.search.outcome, ThresholdOutcome::NeverFails { up_to: 1.0 });
    assert!(report.to_text().contains("never fails up to 1 s"), "{}", report.to_text());
    assert_eq!(report.empirical, None);
}

#[test]
fn the_range_ends_where_a_window_grows_into_the_next() {
    let scenario = common::scenario(&[(0.5, 0.2), (1.5, 0.2)], 4.0, 8.0);
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, None).unwrap();
    let range = problem.range(&SearchSettings::default()).unwrap();
    assert!((range.high - 1.0).abs() < 1e-12, "{range:?}");
    assert!(range.high_reason.contains("window 1 would grow into window 2 on channel 1"), "{range:?}");
    let err = problem.range(&SearchSettings { maximum: Some(1.5), ..Default::default() }).unwrap_err();
    assert!(err.to_string().contains("beyond 1 s, where window 1 would grow into window 2"), "{err}");
    let err = problem.range(&SearchSettings { tolerance: 0.0, ..Default::default() }).unwrap_err();
    assert!(matches!(err, ThresholdError::Setting { field: "tolerance", .. }));
    let err = ThresholdProblem::new(&scenario, ScheduleParameter::Resting, Some(Target::Window(2))).unwrap_err();
    assert!(err.to_string().contains("window 2 is the last window"), "{err}");
    let err = ThresholdProblem::new(&scenario, ScheduleParameter::Channels, None).unwrap_err();
    assert!(matches!(err, ThresholdError::Parameter("channels")));
    // Delays: from dt (RK4 needs τ ≥ dt) to 10 τ by default.
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Delay, None).unwrap();
    let range = problem.range(&SearchSettings::default()).unwrap();
    assert_eq!((range.low, range.high), (1e-3, 40.0));
}

#[test]
fn a_search_that_fails_at_its_benign_end_claims_no_conservativeness() {
    // Durations from 2 s: every window is longer than the threshold (≈ 1.6 s), so the benign end diverges.
    let scenario = common::scenario(&[(0.5, 1.0)], 4.0, 8.0);
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, None).unwrap();
    let settings = SearchSettings {
        tolerance: 1e-2,
        points: 4,
        minimum: Some(2.0),
        maximum: Some(3.0),
        method: SearchMethod::Direct,
    };
    let bound = TheoremBound::seconds(Theorem::Duration, 1.6e-3);
    let report = problem.run(&settings, Some(bound)).unwrap();
    assert_eq!(report.search.outcome, ThresholdOutcome::FailsEverywhere { at: 2.0 });
    let comparison = report.comparison.as_ref().unwrap();
    assert_eq!(comparison.ratio_log10, None);
    assert_eq!(comparison.relation, "none");
    let text = report.to_text();
    assert!(!text.contains("conservative"), "{text}");
    assert!(
        text.contains("ratio (empirical / bound): no comparison — the run fails already at the benign end"),
        "{text}"
    );
    // The benign end's own outcome, and what to try.
    let failure = report.benign_failure.as_ref().unwrap();
    assert_eq!(failure.outcome, "diverged");
    assert!(failure.diverged_at.is_some());
    assert!(text.contains("at the benign end (t_d = 2 s) the run diverges at t = "), "{text}");
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
    assert!(json["comparison"]["ratio_log10"].is_null());
    assert!(json["comparison"]["note"].as_str().unwrap().starts_with("no comparison"));
    assert_eq!(json["benign_failure"]["outcome"], "diverged");
}

#[test]
fn a_short_horizon_says_that_the_benign_run_has_not_converged() {
    // x decays as e^{−2t}: by T = 1.6 s it is still ≈ 0.04–0.3 over [0.6, 1.6] s, above the tolerance 0.05.
    let scenario = common::scenario(&[(0.2, 0.1)], 4.0, 1.6);
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, None).unwrap();
    let settings =
        SearchSettings { tolerance: 1e-2, points: 3, minimum: None, maximum: Some(0.3), method: SearchMethod::Direct };
    let report = problem.run(&settings, None).unwrap();
    assert!(matches!(report.search.outcome, ThresholdOutcome::FailsEverywhere { .. }), "{report:?}");
    let failure = report.benign_failure.as_ref().unwrap();
    assert_eq!(failure.outcome, "not_converged");
    assert!(failure.tail_error.unwrap() > failure.tolerance);
    let text = report.to_text();
    assert!(text.contains("the run is bounded but not converged by T = 1.6 s: tail Σ|z| = "), "{text}");
    assert!(text.contains("above the tolerance 0.05"), "{text}");
    assert!(text.contains("hint: a longer --horizon (now 1.6 s)"), "{text}");
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
    assert_eq!(json["benign_failure"]["outcome"], "not_converged");
    assert_eq!(json["benign_failure"]["tolerance"], 0.05);
}

#[test]
fn a_resting_time_not_needed_at_all_is_unbounded_in_words() {
    // Two short windows far from the divergence: the run converges at every resting time down to 0.
    let scenario = common::scenario(&[(0.5, 0.1), (1.0, 0.1)], 4.0, 8.0);
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Resting, None).unwrap();
    let settings =
        SearchSettings { tolerance: 1e-2, points: 4, minimum: None, maximum: Some(1.0), method: SearchMethod::Direct };
    let bound = TheoremBound::log10_seconds(Theorem::Resting, 310.4);
    let report = problem.run(&settings, Some(bound)).unwrap();
    assert_eq!(report.search.outcome, ThresholdOutcome::NeverFails { up_to: 0.0 });
    let comparison = report.comparison.as_ref().unwrap();
    assert_eq!(comparison.ratio_log10, None);
    assert_eq!(comparison.note.as_deref(), Some("unbounded: the run converges at every resting time down to 0 s"));
    let text = report.to_text();
    assert!(text.contains("theorem bound: t_r* ≈ 2.51 × 10^310 s (Theorem 2)"), "{text}");
    assert!(text.contains("ratio (bound / empirical): unbounded — the run converges"), "{text}");
    assert!(!text.contains("inf") && !text.contains("NaN") && !text.contains("= ≈"), "{text}");
    let json = report.to_json();
    assert!(!json.contains("inf") && !json.contains("NaN"), "{json}");
}

/// `direct` and `dp5` name the two methods; anything else is a setting error of `bracket`, which a command line
/// spells by its flag.
#[test]
fn a_search_method_is_named_by_its_keyword() {
    use resilient_experiments::SearchMethod;
    assert_eq!(SearchMethod::from_keyword("direct", 1e-6).unwrap(), SearchMethod::Direct);
    assert_eq!(SearchMethod::from_keyword("dp5", 1e-7).unwrap(), SearchMethod::dp5_bracket_at(1e-7));
    for method in [SearchMethod::Direct, SearchMethod::dp5_bracket()] {
        assert_eq!(SearchMethod::from_keyword(method.keyword(), 1e-6).unwrap().keyword(), method.keyword());
    }
    match SearchMethod::from_keyword("rk4", 1e-6).unwrap_err() {
        ThresholdError::Setting { field, message } => {
            assert_eq!(SearchSettings::flagged(field, &message), "--bracket must be direct or dp5, got `rk4`")
        }
        other => panic!("{other}"),
    }
}
