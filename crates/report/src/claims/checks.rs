//! The checks of the claims: each compares what the paper reports with the evidence under one reading and says
//! why, with the numbers.

use resilient_cases::{PaperScenario, PaperTable};
use resilient_experiments::{ScheduleParameter, ThresholdOutcome};
use resilient_text::number;

use super::{ClaimCheck, Verdict, agrees};
use crate::evidence::Evidence;
use crate::reading::Reading;
use crate::run::{Outcome, PaperRun};
use crate::section_v::{duration, first_states, resting_time};

/// The outcome with the subsystem that escaped first: `diverged at t = 2.921 s (subsystem 3 escapes first:
/// x3_2 = 1.569e5 just before)`.
pub(super) fn outcome_evidence(run: &PaperRun) -> String {
    let outcome = run.outcome();
    match &outcome {
        Outcome::Diverged { largest: Some((state, value)), .. } => format!(
            "{} (subsystem {} escapes first: {state} = {} just before)",
            outcome.short_text(),
            outcome.escaped_subsystem().map_or("?".to_string(), |i| i.to_string()),
            number::paper(*value)
        ),
        Outcome::Diverged { state, .. } => format!("{} ({state})", outcome.short_text()),
        _ => format!("{}; MSE {} = {}", outcome.short_text(), first_states("…"), number::paper_list(run.mse())),
    }
}

pub(super) fn check(reading: Reading, holds: bool, evidence: String) -> ClaimCheck {
    ClaimCheck { reading, verdict: if holds { Verdict::Reproduces } else { Verdict::DoesNotReproduce }, evidence }
}

/// Table I/II ordering: the MSE of `smaller` below that of `larger` for every subsystem.
pub(super) fn order_check(
    evidence: &Evidence,
    reading: Reading,
    smaller: PaperScenario,
    larger: PaperScenario,
) -> ClaimCheck {
    let (Some(a), Some(b)) = (evidence.run(smaller, reading), evidence.run(larger, reading)) else {
        return ClaimCheck { reading, verdict: Verdict::NotTested, evidence: "not run".into() };
    };
    let (oa, ob) = (a.outcome(), b.outcome());
    match (oa.is_bounded(), ob.is_bounded()) {
        (true, true) => {
            // In the paper's order when smaller by more than 1%; equal within 1%; reversed otherwise.
            let relation = |x: f64, y: f64| {
                if (x - y).abs() <= 0.01 * x.abs().max(y.abs()) {
                    '≈'
                } else if x < y {
                    '<'
                } else {
                    '>'
                }
            };
            let relations: Vec<char> = a.mse().iter().zip(b.mse()).map(|(x, y)| relation(*x, *y)).collect();
            let count = relations.iter().filter(|r| **r == '<').count();
            let pairs: Vec<String> = a
                .mse()
                .iter()
                .zip(b.mse())
                .zip(&relations)
                .enumerate()
                .map(|(i, ((x, y), r))| format!("x_{}1: {} {r} {}", i + 1, number::paper(*x), number::paper(*y)))
                .collect();
            let largest = a
                .mse()
                .iter()
                .zip(b.mse())
                .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(f64::MIN_POSITIVE))
                .fold(0.0, f64::max);
            let verdict = match count {
                c if c == relations.len() => Verdict::Reproduces,
                0 => Verdict::DoesNotReproduce,
                _ => Verdict::Partly,
            };
            ClaimCheck {
                reading,
                verdict,
                evidence: format!(
                    "{count} of {} subsystems in the paper's order by more than 1% ({} vs {}; the largest relative \
                     difference is {}%): {}",
                    relations.len(),
                    smaller.short_name(),
                    larger.short_name(),
                    number::short(100.0 * largest),
                    pairs.join("; ")
                ),
            }
        }
        (true, false) => check(
            reading,
            true,
            format!("{} {}, {} {}", smaller.short_name(), oa.short_text(), larger.short_name(), ob.short_text()),
        ),
        (false, _) => check(
            reading,
            false,
            format!(
                "{} {} (its MSE covers only the time before); {} {}",
                smaller.short_name(),
                oa.short_text(),
                larger.short_name(),
                ob.short_text()
            ),
        ),
    }
}

/// Table I/II values: ours within 10% of the paper's.
pub(super) fn values_check(evidence: &Evidence, reading: Reading, scenarios: [PaperScenario; 2]) -> ClaimCheck {
    let mut total = 0;
    let mut agreeing = 0;
    let mut parts = Vec::new();
    for paper in scenarios {
        let (Some(run), Some(expected)) = (evidence.run(paper, reading), paper.paper_mse()) else { continue };
        let outcome = run.outcome();
        total += expected.len();
        if !outcome.is_bounded() {
            parts.push(format!(
                "{}: {} — no MSE over the horizon to compare (MSE before: {})",
                paper.short_name(),
                outcome.short_text(),
                number::paper_list(run.mse())
            ));
            continue;
        }
        let ratios: Vec<f64> = run.mse().iter().zip(expected).map(|(o, p)| o / p).collect();
        agreeing += run.mse().iter().zip(expected).filter(|(o, p)| agrees(**o, *p)).count();
        parts.push(format!(
            "{}: ours / paper = {}",
            paper.short_name(),
            ratios.iter().map(|r| number::paper(*r)).collect::<Vec<_>>().join(", ")
        ));
    }
    let verdict = match agreeing {
        0 => Verdict::DoesNotReproduce,
        a if a == total => Verdict::Reproduces,
        _ => Verdict::Partly,
    };
    ClaimCheck { reading, verdict, evidence: format!("{agreeing} of {total} within 10%; {}", parts.join("; ")) }
}

/// What a search varies, in a few words: `every window's duration, starts kept`.
pub fn search_words(parameter: ScheduleParameter) -> &'static str {
    match parameter {
        ScheduleParameter::Duration => "every window's duration, starts kept",
        ScheduleParameter::Resting => "the resting time after window 1, later windows shifted",
        ScheduleParameter::Delay => "every window's delay τ",
        _ => "a schedule parameter",
    }
}

pub(super) fn threshold_evidence(
    evidence: &Evidence,
    paper: PaperScenario,
    parameter: ScheduleParameter,
    reading: Reading,
) -> String {
    evidence.threshold_of(paper, parameter, reading).map_or("threshold not searched".into(), |t| {
        format!(
            "empirical threshold of the {} schedule ({}): {}",
            paper.short_name(),
            search_words(parameter),
            t.threshold_text()
        )
    })
}

pub(super) fn not_tested(reading: Reading, why: &str) -> ClaimCheck {
    ClaimCheck { reading, verdict: Verdict::NotTested, evidence: why.into() }
}

pub(super) fn duration_contrast(evidence: &Evidence, reading: Reading) -> ClaimCheck {
    let bounded = evidence.threshold_of(PaperScenario::BoundedDuration, ScheduleParameter::Duration, reading);
    let long = evidence.threshold_of(PaperScenario::LongDuration, ScheduleParameter::Duration, reading);
    let (Some(bounded), Some(long)) = (bounded, long) else {
        return not_tested(reading, "the threshold searches were skipped");
    };
    let (Ok(b), Ok(l)) = (&bounded.report, &long.report) else {
        return not_tested(reading, &format!("{}; {}", bounded.threshold_text(), long.threshold_text()));
    };
    // Stable at the bounded schedule's duration, unstable at the long one's.
    let (stable_at, unstable_at) = (duration(PaperScenario::BoundedDuration), duration(PaperScenario::LongDuration));
    let stable = match b.search.outcome {
        ThresholdOutcome::Found { converges, .. } => converges >= stable_at - b.tolerance,
        ThresholdOutcome::NeverFails { up_to } => up_to >= stable_at,
        ThresholdOutcome::FailsEverywhere { .. } => false,
    };
    let unstable = match l.search.outcome {
        ThresholdOutcome::Found { fails, .. } => fails <= unstable_at + l.tolerance,
        ThresholdOutcome::NeverFails { .. } => false,
        ThresholdOutcome::FailsEverywhere { .. } => true,
    };
    check(
        reading,
        stable && unstable,
        format!(
            "empirical threshold of the bounded-duration schedule: {}; of the long-duration schedule: {}",
            bounded.threshold_text(),
            long.threshold_text()
        ),
    )
}

pub(super) fn resting_contrast(evidence: &Evidence, reading: Reading) -> ClaimCheck {
    let Some(entry) = evidence.threshold_of(PaperScenario::SufficientResting, ScheduleParameter::Resting, reading)
    else {
        return not_tested(reading, "the threshold searches were skipped");
    };
    let Ok(r) = &entry.report else { return not_tested(reading, &entry.threshold_text()) };
    let [insufficient, sufficient] = PaperTable::Resting.scenarios();
    let (fails_at, holds_at) = (resting_time(insufficient), resting_time(sufficient));
    let holds = match r.search.outcome {
        ThresholdOutcome::Found { converges, fails } => {
            converges <= holds_at + r.tolerance && fails >= fails_at - r.tolerance
        }
        _ => false,
    };
    let runs = [insufficient, sufficient]
        .iter()
        .filter_map(|&p| {
            evidence.run(p, reading).map(|run| format!("{} {}", p.short_name(), run.outcome().short_text()))
        })
        .collect::<Vec<_>>()
        .join(", ");
    check(
        reading,
        holds,
        format!("empirical threshold (resting time after window 1): {}; {runs}", entry.threshold_text()),
    )
}

pub(super) fn theorem1_check(evidence: &Evidence, reading: Reading) -> ClaimCheck {
    let Some(bounds) = evidence.bounds_of(PaperScenario::BoundedDuration, reading) else {
        return not_tested(reading, "the bounds could not be computed");
    };
    let bound = &bounds.duration.t_d_bound;
    let paper_duration = duration(PaperScenario::BoundedDuration);
    match bound.magnitude() {
        Some(m) => {
            let holds = bounds.duration.holds(paper_duration).unwrap_or(false);
            let m = *m;
            let factor = 10f64.powf(paper_duration.log10() - m.log10());
            check(
                reading,
                holds,
                format!(
                    "{} (w1 = {}, w2 = {}, w3 = {}): {}",
                    bound.equation("t_d*"),
                    number::short(bounds.duration.w1),
                    number::short(bounds.duration.w2),
                    number::short(bounds.duration.w3),
                    theorem1_verdict(holds, paper_duration, factor)
                ),
            )
        }
        None => check(reading, false, format!("t_d* undefined: {bound}")),
    }
}

/// What eq. 20 says of the paper's windows of `duration` seconds, `factor` times t_d*: admitted where `holds`.
fn theorem1_verdict(holds: bool, duration: f64, factor: f64) -> String {
    let duration = number::short(duration);
    if holds {
        format!(
            "the paper's {duration} s is {} of the bound, so eq. 20 admits the paper's windows",
            number::paper(factor)
        )
    } else {
        format!(
            "the paper's {duration} s is {} times the bound, so Theorem 1 guarantees nothing for any of the paper's \
             windows",
            number::paper(factor)
        )
    }
}

pub(super) fn theorem2_check(evidence: &Evidence, reading: Reading) -> ClaimCheck {
    let Some(bounds) = evidence.bounds_of(PaperScenario::SufficientResting, reading) else {
        return not_tested(reading, "the bounds could not be computed");
    };
    let Some(first) = bounds.windows.first() else { return not_tested(reading, "no window") };
    let holds = first.resting_holds.unwrap_or(false);
    check(
        reading,
        holds,
        format!(
            "{} for t_d,1 = {} s (ρ1 = {}, ρ2 = {}, κ = {}) against the paper's {} s",
            first.required_resting_time.equation("t_r*"),
            number::short(first.duration),
            number::short(bounds.resting.rho1),
            number::short(bounds.resting.rho2),
            number::short(bounds.resting.kappa),
            number::short(resting_time(PaperScenario::SufficientResting))
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sentence follows the verdict: a window inside t_d* is admitted, one beyond it is not covered.
    #[test]
    fn the_theorem_1_sentence_follows_its_verdict() {
        let admitted = theorem1_verdict(true, 0.63, 0.5);
        assert!(admitted.contains("admits") && !admitted.contains("guarantees nothing"), "{admitted}");
        let beyond = theorem1_verdict(false, 0.63, 4.06e5);
        assert!(beyond.contains("guarantees nothing") && !beyond.contains("admits"), "{beyond}");
        assert!(beyond.contains("0.63 s is 4.06 × 10^5 times the bound"), "{beyond}");
    }
}
