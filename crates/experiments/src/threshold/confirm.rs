//! The confirmation of a bracket found with one integrator by another: both ends run again with the deciding
//! integrator; where an end disagrees, the bracket is widened from the disagreeing end (a first step of the
//! tolerance, then steps doubling from the scan's spacing) until the deciding integrator has a converging and a
//! failing run, and bisected with it down to the tolerance. The outcome is therefore decided by the deciding
//! integrator alone.

use super::search::bisect;
use super::{Probe, SearchRange, ThresholdOutcome};

/// What [`confirm_bracket`] found: the deciding integrator's runs and outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Confirmation {
    /// The runs of the deciding integrator, in order.
    pub probes: Vec<Probe>,
    /// The outcome as the deciding integrator has it.
    pub outcome: ThresholdOutcome,
    /// Values where the deciding integrator converges beyond one of its own failures (not monotone).
    pub converges_again_at: Vec<f64>,
}

/// Confirms `bracketed`, the outcome of a search with another integrator, by runs of the deciding integrator
/// (`evaluate`, one batch of values at a time, one probe per value in order) over `range`, down to `tolerance`.
///
/// The widening from a disagreeing end takes a first step of `tolerance` (an end a hair off costs one run), then
/// steps of `scan_step` (the spacing of the bracketing scan; at least twice the tolerance), doubling: where the two
/// integrators put the switch many tolerances apart, the widening reaches it in a few runs rather than in
/// log₂(distance / tolerance) of them, and the bisection after it halves a bracket of the scan's width.
///
/// A found bracket runs both its ends; `NeverFails` runs the stressful end, `FailsEverywhere` the benign end.
/// Where the deciding integrator fails at the converging end, the bracket moves towards the benign end; where it
/// converges at the failing end, towards the stressful end; reaching either end of the range without a switch gives
/// `FailsEverywhere` or `NeverFails`.
pub fn confirm_bracket<E>(
    range: &SearchRange,
    larger_is_worse: bool,
    tolerance: f64,
    scan_step: f64,
    bracketed: ThresholdOutcome,
    mut evaluate: impl FnMut(&[f64]) -> Result<Vec<Probe>, E>,
) -> Result<Confirmation, E> {
    let (benign, stressful) = if larger_is_worse { (range.low, range.high) } else { (range.high, range.low) };
    let towards_stress = if larger_is_worse { 1.0 } else { -1.0 };
    let mut probes: Vec<Probe> = Vec::new();
    let mut converges_again_at = Vec::new();
    let candidates: Vec<f64> = match bracketed {
        ThresholdOutcome::Found { converges, fails } => vec![converges, fails],
        ThresholdOutcome::NeverFails { up_to } => vec![up_to],
        ThresholdOutcome::FailsEverywhere { at } => vec![at],
    };
    probes.extend(evaluate(&candidates)?);
    // The most benign failure and, short of it, the most severe convergence.
    let severity = |v: f64| v * towards_stress;
    let mut fails: Option<f64> =
        probes.iter().filter(|p| !p.converged).map(|p| p.value).min_by(|a, b| severity(*a).total_cmp(&severity(*b)));
    let mut converges: Option<f64> = probes
        .iter()
        .filter(|p| p.converged && fails.is_none_or(|f| severity(p.value) < severity(f)))
        .map(|p| p.value)
        .max_by(|a, b| severity(*a).total_cmp(&severity(*b)));
    converges_again_at.extend(
        probes
            .iter()
            .filter(|p| p.converged && fails.is_some_and(|f| severity(p.value) > severity(f)))
            .map(|p| p.value),
    );
    let mut steps = std::iter::once(tolerance)
        .chain(std::iter::successors(Some(scan_step.max(2.0 * tolerance)), |step| Some(2.0 * step)));
    let mut one = |value: f64, probes: &mut Vec<Probe>| -> Result<bool, E> {
        let probe = evaluate(&[value])?.into_iter().next().expect("one probe per value");
        probes.push(probe);
        Ok(probe.converged)
    };
    while converges.is_none() {
        let failing = fails.expect("a run failed");
        if failing == benign {
            return Ok(Confirmation {
                probes,
                outcome: ThresholdOutcome::FailsEverywhere { at: benign },
                converges_again_at,
            });
        }
        let value = failing - towards_stress * steps.next().expect("endless");
        let value = if severity(value) <= severity(benign) { benign } else { value };
        if one(value, &mut probes)? {
            converges = Some(value);
        } else {
            fails = Some(value);
        }
    }
    while fails.is_none() {
        let converging = converges.expect("a run converged");
        if converging == stressful {
            return Ok(Confirmation {
                probes,
                outcome: ThresholdOutcome::NeverFails { up_to: stressful },
                converges_again_at,
            });
        }
        let value = converging + towards_stress * steps.next().expect("endless");
        let value = if severity(value) >= severity(stressful) { stressful } else { value };
        if one(value, &mut probes)? {
            converges = Some(value);
        } else {
            fails = Some(value);
        }
    }
    let (converges, fails) = (converges.expect("set above"), fails.expect("set above"));
    let (converges, fails) = bisect(converges, fails, tolerance, |middle| one(middle, &mut probes))?;
    Ok(Confirmation { probes, outcome: ThresholdOutcome::Found { converges, fails }, converges_again_at })
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::threshold::oracle::{oracle, range};

    fn found(outcome: ThresholdOutcome) -> (f64, f64) {
        match outcome {
            ThresholdOutcome::Found { converges, fails } => (converges, fails),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn an_agreeing_bracket_costs_two_runs() {
        let bracket = ThresholdOutcome::Found { converges: 0.6, fails: 0.6008 };
        let confirmed = confirm_bracket(&range(0.0, 2.0), true, 1e-3, 1e-3, bracket, oracle(|v| v <= 0.6004)).unwrap();
        assert_eq!(confirmed.outcome, bracket);
        assert_eq!(confirmed.probes.len(), 2);
    }

    #[test]
    fn a_failing_converging_end_moves_the_bracket_to_the_benign_side() {
        // The bracketing integrator put the switch at 0.625; the deciding one switches at 0.5. Binary fractions keep
        // every step exact: tolerance 2⁻¹⁰.
        let tolerance = 1.0 / 1024.0;
        let bracket = ThresholdOutcome::Found { converges: 0.625, fails: 0.625 + tolerance / 2.0 };
        let confirmed =
            confirm_bracket(&range(0.0, 2.0), true, tolerance, tolerance, bracket, oracle(|v| v <= 0.5)).unwrap();
        let (converges, fails) = found(confirmed.outcome);
        assert!(converges <= 0.5 && fails > 0.5 && fails - converges <= tolerance, "{converges} {fails}");
        // Expansion by 2⁻¹⁰, 2⁻⁹, …: after k steps 0.625 − (2ᵏ − 1)·2⁻¹⁰, converging first at k = 8 (0.3760); the
        // bracket [0.3760, 0.5010] of width 2⁻³ takes 7 bisection steps: 2 + 8 + 7 runs.
        assert_eq!(confirmed.probes.len(), 17);
        assert_eq!(confirmed.probes[9].value, 0.625 - 255.0 * tolerance);
    }

    #[test]
    fn the_widening_jumps_to_the_scan_step_after_its_first_step() {
        // As above with a scan step of 2⁻⁴: 0.625 − 2⁻¹⁰ fails, − 2⁻⁴ (0.5615) fails, − 2⁻³ (0.4365) converges; the
        // bracket of width 2⁻³ takes 7 bisection steps: 2 + 3 + 7 runs instead of 17.
        let tolerance = 1.0 / 1024.0;
        let bracket = ThresholdOutcome::Found { converges: 0.625, fails: 0.625 + tolerance / 2.0 };
        let confirmed =
            confirm_bracket(&range(0.0, 2.0), true, tolerance, 1.0 / 16.0, bracket, oracle(|v| v <= 0.5)).unwrap();
        let (converges, fails) = found(confirmed.outcome);
        assert!(converges <= 0.5 && fails > 0.5 && fails - converges <= tolerance, "{converges} {fails}");
        let widening: Vec<f64> = confirmed.probes[2..5].iter().map(|p| p.value).collect();
        assert_eq!(widening, [0.625 - tolerance, 0.625 - tolerance - 0.0625, 0.625 - tolerance - 0.0625 - 0.125]);
        assert_eq!(confirmed.probes.len(), 12);
        // A scan step below twice the tolerance widens as from the tolerance: 1, 2, 4, … tolerances.
        let small = confirm_bracket(&range(0.0, 2.0), true, tolerance, tolerance, bracket, oracle(|v| v <= 0.5));
        assert_eq!(small.unwrap().probes[4].value, 0.625 - 7.0 * tolerance);
    }

    #[test]
    fn a_converging_failing_end_moves_the_bracket_to_the_stressful_side_resting_times_downwards() {
        // Resting times: smaller is worse. The bracket says the threshold is at 5.3; the deciding run needs ≥ 5.1.
        let bracket = ThresholdOutcome::Found { converges: 5.3, fails: 5.2995 };
        let confirmed = confirm_bracket(&range(0.0, 8.0), false, 1e-3, 1e-3, bracket, oracle(|v| v >= 5.1)).unwrap();
        let (converges, fails) = found(confirmed.outcome);
        assert!(converges >= 5.1 && fails < 5.1 && converges - fails <= 1e-3, "{converges} {fails}");
    }

    #[test]
    fn the_ends_of_the_range_give_no_threshold() {
        let never = ThresholdOutcome::NeverFails { up_to: 2.0 };
        let confirmed = confirm_bracket(&range(0.0, 2.0), true, 1e-3, 1e-3, never, oracle(|_| true)).unwrap();
        assert_eq!((confirmed.outcome, confirmed.probes.len()), (never, 1));
        // DP5 converged everywhere, the deciding integrator fails beyond 1.99: a threshold after all.
        let confirmed = confirm_bracket(&range(0.0, 2.0), true, 1e-3, 1e-3, never, oracle(|v| v <= 1.99)).unwrap();
        let (converges, fails) = found(confirmed.outcome);
        assert!(converges <= 1.99 && fails > 1.99 && fails - converges <= 1e-3);
        // DP5 found a bracket, the deciding integrator fails everywhere down to the benign end.
        let bracket = ThresholdOutcome::Found { converges: 0.1, fails: 0.1005 };
        let confirmed = confirm_bracket(&range(0.05, 2.0), true, 1e-3, 1e-3, bracket, oracle(|_| false)).unwrap();
        assert_eq!(confirmed.outcome, ThresholdOutcome::FailsEverywhere { at: 0.05 });
        assert_eq!(confirmed.probes.last().map(|p| p.value), Some(0.05));
        let everywhere = ThresholdOutcome::FailsEverywhere { at: 0.05 };
        let confirmed = confirm_bracket(&range(0.05, 2.0), true, 1e-3, 1e-3, everywhere, oracle(|v| v < 0.07)).unwrap();
        let (converges, fails) = found(confirmed.outcome);
        assert!(converges < 0.07 && fails >= 0.07 && fails - converges <= 1e-3);
    }

    #[test]
    fn a_recovery_beyond_a_failure_is_reported() {
        // Fails on [0.55, 0.6004) only: the bracket's converging end 0.6 fails, its failing end 0.6008 converges.
        let bracket = ThresholdOutcome::Found { converges: 0.6, fails: 0.6008 };
        let confirmed =
            confirm_bracket(&range(0.0, 2.0), true, 1e-3, 1e-3, bracket, oracle(|v| !(0.55..0.6004).contains(&v)))
                .unwrap();
        assert_eq!(confirmed.converges_again_at, vec![0.6008]);
        let (converges, fails) = found(confirmed.outcome);
        assert!(converges < 0.55 && fails >= 0.55 && fails - converges <= 1e-3, "{converges} {fails}");
    }
}
