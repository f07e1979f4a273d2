//! Why our runs differ from the paper's, in sentences computed from the evidence: for the "Why they differ" part of
//! the report.

use resilient_cases::{PaperScenario, PaperTable};
use resilient_experiments::{ScheduleParameter, ThresholdOutcome, ThresholdReport};
use resilient_text::{list, number};

use crate::evidence::Evidence;
use crate::layout::probe_json;
use crate::prose::last_seconds_words;
use crate::reading::Reading;
use crate::run::{Outcome, PaperRun};
use crate::section_v::{all_channel, duration};
use crate::thresholds::band_over_runs;

/// Data-driven sentences on why the paper's contrasts do or do not appear: the duration schedules, the
/// resting-time schedules under the defaults, and what each other reading changes.
pub fn discussion(evidence: &Evidence) -> Vec<String> {
    let mut out = Vec::new();
    let d = Reading::Defaults;
    if let (Some(long), Some(bounded)) =
        (evidence.run(PaperScenario::LongDuration, d), evidence.run(PaperScenario::BoundedDuration, d))
        && !long.outcome().is_bounded()
        && !bounded.outcome().is_bounded()
    {
        out.push(both_durations_diverge(evidence, long, bounded));
        out.extend(long_duration_observation(long));
    }
    if let (Some(insufficient), Some(sufficient)) =
        (evidence.run(PaperScenario::InsufficientResting, d), evidence.run(PaperScenario::SufficientResting, d))
        && insufficient.outcome().is_bounded()
        && sufficient.outcome().is_bounded()
    {
        out.push(both_resting_times_bounded(evidence, insufficient, sufficient));
    }
    for &reading in evidence.settings.readings.iter().skip(1) {
        out.push(what_a_reading_changes(evidence, reading));
    }
    out
}

/// Both duration schedules diverge under the defaults: which subsystem escapes, and how long windows may last.
fn both_durations_diverge(evidence: &Evidence, long: &PaperRun, bounded: &PaperRun) -> String {
    let (ol, ob) = (long.outcome(), bounded.outcome());
    let mut text = format!(
        "Under the defaults both duration schedules diverge ({} with {} s windows, {} with {} s windows)",
        ol.short_text(),
        number::short(duration(long.paper)),
        ob.short_text(),
        number::short(duration(bounded.paper))
    );
    if let (Some(a), Some(b)) = (ol.escaped_subsystem(), ob.escaped_subsystem())
        && a == b
    {
        text.push_str(&format!("; in both, subsystem {a} escapes first"));
    }
    text.push('.');
    if let Some(t) = evidence.threshold_of(bounded.paper, ScheduleParameter::Duration, Reading::Defaults)
        && let Ok(search) = &t.report
    {
        // Every run of the search and of the finer scan around its threshold: a band when they overlap.
        let probe = t.boundary_probe.as_ref().and_then(|p| p.as_ref().ok());
        let mut searches = vec![search];
        searches.extend(probe);
        let band = band_over_runs(&searches);
        if let Some(sentence) = survival_sentence(search, band) {
            text.push_str(&sentence);
        }
        if let Some(p) = probe.filter(|_| band.is_some()) {
            text.push_str(&format!(
                " (A finer scan of {} points over [{}, {}] s, `{}`, after the search's {} points found t_d = {} s.)",
                p.search.scan.len(),
                number::short(p.range.low),
                number::short(p.range.high),
                probe_json(t.reading, &t.spec),
                search.search.scan.len(),
                number::short(search.empirical.unwrap_or(f64::NAN)),
            ));
        }
    }
    text
}

/// The index of the largest value.
fn largest(values: &[f64]) -> Option<usize> {
    (0..values.len()).max_by(|&a, &b| values[a].total_cmp(&values[b]))
}

/// `tens`, `hundreds`, `thousands` for the decade of a value from 10 to 10⁴.
fn decade_words(value: f64) -> Option<&'static str> {
    match value.log10().floor() as i32 {
        1 => Some("tens"),
        2 => Some("hundreds"),
        3 => Some("thousands"),
        _ => None,
    }
}

/// When our long-duration MSE before the divergence is within a factor of 3 of the paper's long-duration column:
/// that observation (with the state that dominates both, when it is the same one of the same size).
fn long_duration_observation(long: &PaperRun) -> Option<String> {
    let expected = long.paper.paper_mse()?;
    let ratios: Vec<f64> = long.mse().iter().zip(expected).map(|(o, p)| o / p).collect();
    let factor = ratios.iter().map(|r| r.max(1.0 / r)).fold(1.0, f64::max);
    if !(factor.is_finite() && factor <= 3.0) {
        return None;
    }
    let dominant = match (largest(long.mse()), largest(&expected)) {
        (Some(i), Some(j)) if i == j => match (decade_words(long.mse()[i]), decade_words(expected[i])) {
            (Some(ours), Some(paper)) if ours == paper => format!(", x_{}1 in the {ours} in both", i + 1),
            _ => String::new(),
        },
        _ => String::new(),
    };
    let settles = PaperTable::Duration.scenarios().into_iter().find(|p| p.paper_says_stable() && *p != long.paper);
    let settles = settles.and_then(|p| p.paper_mse().map(|mse| (p, mse))).map_or(String::new(), |(p, mse)| {
        format!("; the paper's {p} column ({}) is of the size of a run that settles", number::paper_list(&mse))
    });
    Some(format!(
        "An observation, not a reproduction: our long-duration MSE over the time before its divergence ({}) is within \
         a factor of {} of the paper's long-duration column ({}){dominant}{settles}.",
        number::paper_list(long.mse()),
        number::short(factor),
        number::paper_list(&expected),
    ))
}

/// Both resting-time scenarios stay bounded under the defaults: their MSE beside the baseline's, and why a resting
/// time search finds no threshold.
fn both_resting_times_bounded(evidence: &Evidence, insufficient: &PaperRun, sufficient: &PaperRun) -> String {
    let mut text = format!(
        "Both resting-time scenarios stay bounded under the defaults ({}, {}), with MSE {} and {}",
        insufficient.outcome().short_text(),
        sufficient.outcome().short_text(),
        number::paper_list(insufficient.mse()),
        number::paper_list(sufficient.mse())
    );
    if let Some(b) = evidence.run(PaperScenario::Baseline, Reading::Defaults) {
        text.push_str(&format!(" against the baseline's {}", number::paper_list(b.mse())));
    }
    text.push('.');
    if let Some(t) = evidence.threshold_of(sufficient.paper, ScheduleParameter::Resting, Reading::Defaults)
        && t.empirical().is_none()
        && t.report.is_ok()
        && all_channel(sufficient.paper)
    {
        let partial = PaperTable::Duration.scenarios()[0].attacked_channels();
        text.push_str(&format!(
            " Varying the resting time after the first window finds no threshold ({}): with every channel replayed \
             by the same τ, each controller sees a consistently delayed picture of the whole network, which these \
             gains tolerate (our reading of the mechanism), whereas a partial replay (channels {}) mixes delayed and \
             current states.",
            t.threshold_text(),
            list::list(&partial)
        ));
    }
    text
}

/// What a reading other than the defaults changes: a baseline that misses the convergence test, which scenarios
/// diverge or stay bounded without converging.
fn what_a_reading_changes(evidence: &Evidence, reading: Reading) -> String {
    let outcomes: Vec<(&PaperRun, Outcome)> =
        PaperScenario::ALL.iter().filter_map(|&p| evidence.run(p, reading).map(|r| (r, r.outcome()))).collect();
    let all_converge = outcomes.iter().all(|(_, o)| *o == Outcome::Converged);
    let listed = |keep: &dyn Fn(&Outcome) -> bool| -> Vec<String> {
        outcomes
            .iter()
            .filter(|(_, o)| keep(o))
            .map(|(r, o)| format!("{} ({})", r.paper.short_name(), o.short_text()))
            .collect()
    };
    let diverging = listed(&|o| !o.is_bounded());
    let not_converged = listed(&|o| matches!(o, Outcome::Bounded { .. }));
    let mut sentences: Vec<String> = Vec::new();
    if let Some((baseline, Outcome::Bounded { tail_error })) =
        outcomes.iter().find(|(r, _)| r.paper == PaperScenario::Baseline)
    {
        let settings = baseline.scenario.settings();
        sentences.push(format!(
            "Even the baseline misses the convergence test (its largest Σ_k |z_ik| over {} is {} against the \
             tolerance {}), so under this reading \"converged\" is decided by that margin and the threshold searches \
             say little.",
            last_seconds_words(settings.convergence_window),
            number::short(*tail_error),
            number::short(settings.convergence_tolerance)
        ));
    }
    if all_converge {
        sentences.push(format!(
            "Every scenario converges, the long-duration one included, so Table {}'s contrast is absent here too, \
             from the other side.",
            PaperTable::Duration.numeral()
        ));
    } else {
        let mut sentence = if diverging.is_empty() {
            "No scenario diverges".to_string()
        } else {
            format!("Diverging: {}", diverging.join(", "))
        };
        if !not_converged.is_empty() {
            sentence.push_str(&format!("; bounded without converging: {}", not_converged.join(", ")));
        }
        sentence.push('.');
        sentences.push(sentence);
    }
    format!("Under `{}` ({}). {}", reading.keyword(), reading.label(), sentences.join(" "))
}

/// How long windows of the bounded-duration schedule may last, for the discussion: ` The schedule survives windows
/// up to t_d = 0.2345 s only: …` beside the paper's durations, or, when `band` is given (the band where outcomes
/// alternate, e.g. [`crate::thresholds::band_over_runs`] of the search and its finer scan), that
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
