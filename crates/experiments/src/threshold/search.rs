//! The search: a scan from the benign end of the range towards the stressful end, then bisection between the last
//! scanned point that converges and the first that fails.

use super::{Probe, Search, SearchRange, ThresholdOutcome};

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
            confirmation: vec![],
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
            confirmation: vec![],
            outcome: ThresholdOutcome::FailsEverywhere { at: values[0] },
            converges_again_at,
        });
    }
    let mut bisection = Vec::new();
    let (converges, fails) = bisect(values[first_failure - 1], values[first_failure], tolerance, |middle| {
        let probe = evaluate(&[middle])?.into_iter().next().expect("one probe per value");
        let converged = probe.converged;
        bisection.push(probe);
        Ok(converged)
    })?;
    Ok(Search {
        scan,
        bisection,
        confirmation: vec![],
        outcome: ThresholdOutcome::Found { converges, fails },
        converges_again_at,
    })
}

/// Halves the bracket between a `converges` and a `fails` value until it is at most `tolerance` wide (or no double
/// lies between its ends); `converged` runs the middle and says whether it converged.
pub(super) fn bisect<E>(
    mut converges: f64,
    mut fails: f64,
    tolerance: f64,
    mut converged: impl FnMut(f64) -> Result<bool, E>,
) -> Result<(f64, f64), E> {
    while (fails - converges).abs() > tolerance {
        let middle = 0.5 * (converges + fails);
        if middle == converges || middle == fails {
            break;
        }
        if converged(middle)? {
            converges = middle;
        } else {
            fails = middle;
        }
    }
    Ok((converges, fails))
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::threshold::oracle::{oracle, range};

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
