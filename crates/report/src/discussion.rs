//! Why our runs differ from the paper's, in sentences computed from the evidence: for the "Why they differ" part of
//! the report.

use resilient_cases::PaperScenario;
use resilient_experiments::{ThresholdOutcome, ThresholdReport};
use resilient_text::number;

use crate::section_v::duration;

/// How long windows of the bounded-duration schedule may last, for the discussion: ` The schedule survives windows
/// up to t_d = 0.2345 s only: …` beside the paper's durations, or, when `band` is given (the band where outcomes
/// alternate, e.g. [`band_over_runs`](crate::thresholds::band_over_runs) of the search and its finer scan), that
/// band. `None` without an empirical threshold.
pub fn survival_sentence(report: &ThresholdReport, band: Option<(f64, f64)>) -> Option<String> {
    let ThresholdOutcome::Found { converges, .. } = report.search.outcome else { return None };
    // The paper's two durations: the shorter one (stable in the paper) and the gap to the longer one.
    let shorter = duration(PaperScenario::BoundedDuration);
    let gap = number::short(duration(PaperScenario::LongDuration) - shorter);
    let contrast = format!("so the {gap} s between them cannot separate stable from unstable");
    Some(match band {
        None => format!(
            " The schedule survives windows up to t_d = {} s only: both of the paper's durations are about {:.1} \
             times as long, {contrast}.",
            number::short(converges),
            shorter / converges
        ),
        Some((first_failure, last_convergence)) => {
            let paper = if last_convergence < shorter {
                format!(
                    "both of the paper's durations are about {:.1} times its upper end, {contrast}",
                    shorter / last_convergence
                )
            } else {
                format!(
                    "the paper's durations lie inside it, where the outcome alternates, so the {gap} s between them \
                     cannot separate stable from unstable either"
                )
            };
            format!(
                " The boundary is a band: the mildest failing run seen is at t_d = {} s, the most severe converging \
                 one at {} s, and the outcomes alternate in between; {paper}.",
                number::short(first_failure),
                number::short(last_convergence)
            )
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::thresholds::boundary_band;
    use crate::thresholds::tests::duration_search;

    #[test]
    fn a_non_monotone_scan_is_worded_as_a_band() {
        let band = duration_search(vec![0.234]);
        let text = survival_sentence(&band, boundary_band(&band)).unwrap();
        assert!(
            text.contains(
                "The boundary is a band: the mildest failing run seen is at t_d = 0.2 s, the most severe converging \
                 one at 0.234 s"
            ),
            "{text}"
        );
        assert!(!text.contains("only"), "{text}");
        let monotone = duration_search(vec![]);
        let text = survival_sentence(&monotone, boundary_band(&monotone)).unwrap();
        assert!(text.starts_with(" The schedule survives windows up to t_d = 0.1992 s only: "), "{text}");
        // 0.63 s / 0.1992 s and the 0.01 s between the paper's 0.63 s and 0.64 s.
        assert!(text.contains("about 3.2 times as long, so the 0.01 s between them"), "{text}");
    }
}
