//! The reading search on the paper's scenarios: claims judged on real runs.

use std::sync::atomic::AtomicBool;

use resilient_controller::StandardRobustLaw;
use resilient_experiments::readings::{Claim, ExploreOptions, Reading, explore};

/// Over the full horizon, the paper as printed (the default reading) lets long-duration diverge and bounded-duration
/// diverge too, so it holds (b) but not (c) or (d); the sign law makes every scenario converge, so it fails (b) —
/// the divergence the paper reports is the literal law's.
#[test]
fn the_literal_law_holds_b_and_the_sign_law_fails_it() {
    let default = Reading::default_reading();
    let sign = Reading { robust: StandardRobustLaw::Sign, ..default };
    let never = AtomicBool::new(false);
    let results = explore(&[default, sign], &ExploreOptions::default(), &|_, _| {}, &never).unwrap();
    assert_eq!(results.len(), 2);
    let (literal, sign) = (&results[0], &results[1]);
    assert!(literal.claims.holds(Claim::LongDurationUnstable), "{literal:?}");
    assert!(!literal.claims.holds(Claim::BoundedDurationConverges) && !literal.claims.holds(Claim::DurationContrast));
    assert!(!sign.claims.holds(Claim::LongDurationUnstable), "{sign:?}");
    assert!(sign.claims.holds(Claim::BoundedDurationConverges) && sign.claims.holds(Claim::BaselineConverges));
    assert!(sign.outcomes.iter().all(|o| o.converged && o.diverged_at.is_none()));
    // λ̂' = ζ |z_n| Ω ≥ 0 under the sign law: its smallest value is λ̂(0) = 1.
    assert!(sign.outcomes.iter().all(|o| o.lambda_range.unwrap().0 == 1.0));
    assert!(literal.outcomes.iter().any(|o| o.lambda_range.unwrap().0 < 0.0), "the literal λ̂ goes negative");
}
