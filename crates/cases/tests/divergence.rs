//! Which state a divergence names when one overflow turns the coupled states non-finite within one step.

use resilient_cases::PaperScenario;
use resilient_simulation::simulate;

/// The long-duration run blows up through subsystem 3 (x3_2 ≈ 2.2e5 at the last finite state); every state is
/// non-finite one step later, so the first non-finite index (x1_2) would name the wrong subsystem.
#[test]
fn the_state_named_is_the_one_that_escaped() {
    let result = simulate(&PaperScenario::LongDuration.scenario()).unwrap();
    let divergence = result.metrics.divergence.expect("the long-duration run diverges");
    assert_eq!(divergence.value, None, "non-finite, not a threshold crossing: {divergence}");
    let (largest, value) = divergence.largest.clone().expect("the last finite state is known");
    assert_eq!(divergence.state, largest, "{divergence}");
    assert!(divergence.state.starts_with("x3_"), "{divergence}");
    assert!(value.abs() > 1e4, "{divergence}");
    assert!(divergence.to_string().contains("escaped"), "{divergence}");
}
