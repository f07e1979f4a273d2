//! The report's sentences and paragraphs that are not tables: how a run ended, the setting and the definitions of
//! the outcomes, the verdicts as words, the constants of the bounds and the assumptions that fail.

use resilient_bounds::{BoundsReport, CheckStatus};
use resilient_cases::PaperScenario;
use resilient_output::RunSummary;
use resilient_plot::superscript_power;
use resilient_simulation::SimulationSettings;
use resilient_text::{duration, number};

use crate::claims::Verdict;
use crate::evidence::Evidence;
use crate::reading::Reading;
use crate::run::{Outcome, PaperRun};
use crate::run_figures::settings_text;
use crate::section_v::first_states;

/// `bounded duration` for `bounded-duration`.
pub fn scenario_words(paper: PaperScenario) -> String {
    paper.short_name().replace('-', " ")
}

/// `Bounded duration`: the first letter upper-case.
pub fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    match chars.next() {
        Some(c) => c.to_uppercase().chain(chars).collect(),
        None => String::new(),
    }
}

/// `RK4 dt = 0.001 s · T = 15 s`.
pub fn integrator_text(summary: &RunSummary) -> String {
    settings_text(summary).split(" · Ω").next().unwrap_or_default().to_string()
}

/// `` , `one` `` after a figure's number for a reading other than the defaults; nothing for the defaults.
pub fn reading_suffix(reading: Reading) -> String {
    if reading == Reading::Defaults { String::new() } else { format!(", `{}`", reading.keyword()) }
}

/// `diverged at t = 2.921 s; subsystem 3 escapes first (x3_2 = 1.569e5 just before), and its curves end there` or
/// `converged; MSE of x_11…x_41 = …`.
pub fn outcome_sentence(run: &PaperRun) -> String {
    let outcome = run.outcome();
    match &outcome {
        Outcome::Diverged { largest, .. } => {
            let first = match (outcome.escaped_subsystem(), largest) {
                (Some(i), Some((state, value))) => {
                    format!("; subsystem {i} escapes first ({state} = {} just before)", number::paper(*value))
                }
                _ => String::new(),
            };
            format!("{}{first}, and its curves end there", outcome.short_text())
        }
        _ => format!("{}; MSE of {} = {}", outcome.short_text(), first_states("…"), number::paper_list(run.mse())),
    }
}

/// A verdict as a table cell: `**reproduces**`, `not tested`.
pub fn verdict_cell(verdict: Verdict) -> String {
    match verdict {
        Verdict::Reproduces => "**reproduces**".into(),
        Verdict::Partly => "**partly**".into(),
        Verdict::DoesNotReproduce => "**does not reproduce**".into(),
        Verdict::NotTested => "not tested".into(),
    }
}

/// `10⁶` for a power of ten, the number otherwise.
fn threshold_words(value: f64) -> String {
    let exponent = value.log10().round();
    if value > 0.0 && 10f64.powf(exponent) == value { superscript_power(exponent as i32) } else { number::short(value) }
}

/// `the last second`, `the last 2 s`: the end of a run over which convergence is tested.
pub fn last_seconds_words(seconds: f64) -> String {
    if seconds == 1.0 { "the last second".into() } else { format!("the last {} s", number::short(seconds)) }
}

/// The paragraph on what every run shares: the setting of Section V, the integrator of the defaults, and what MSE,
/// converged and diverged mean under the runs' `settings`.
pub fn setting_paragraph(integrator: &str, settings: &SimulationSettings) -> String {
    format!(
        "Setting: {}; {integrator}; Ω and the replay mode per reading (below); MSE_i = mean of x_i1² on a {} grid over \
         [0, T] (up to the divergence time if any); converged = not diverged and max Σ_k |z_ik| < {} over {}; \
         diverged = some |x| > {} or a non-finite value.",
        crate::section_v::setting(),
        duration::elapsed(settings.metric_interval),
        number::short(settings.convergence_tolerance),
        last_seconds_words(settings.convergence_window),
        threshold_words(settings.divergence_threshold)
    )
}

/// The paragraph of the constants every reading shares in the analysis `b`.
pub fn constants_paragraph(b: &BoundsReport) -> String {
    let inputs = &b.inputs;
    let z: Vec<String> = inputs.initial_errors.iter().map(|z| format!("({})", number::paper_list(z))).collect();
    format!(
        "Inputs shared by every reading: M = {}, n_m = {}, γ = min_i γ_i = {}, c_m = {}, b_m = {} (eq. 23–24), \
         θ̄ = {}, λ̄ = {}, ϑ_i = {} (docs/model.md §7 defaults), z_i(0) = T_i x_i(0) = {}, s_i = {}. The Lipschitz constants \
         are estimated over the baseline run's box (each side grown by 10% + 0.1) from exact gradients; a sampled \
         supremum is a lower estimate, so the true t_d* is at most this small and the true t_r* at least this large.",
        inputs.subsystem_count(),
        inputs.max_order(),
        number::short(inputs.gain),
        number::short(inputs.c_max),
        number::short(inputs.b_max),
        number::short(inputs.theta_bar),
        number::short(inputs.lambda_bar),
        number::paper_list(&inputs.vartheta),
        z.join(", "),
        number::paper_list(&b.resting.s)
    )
}

/// The assumptions of the theorems that fail, one item each: which runs, and the first run's details.
pub fn failing_assumptions(evidence: &Evidence) -> Vec<String> {
    let mut groups: Vec<(String, Vec<String>, String)> = Vec::new();
    let mut analysed = 0;
    for &reading in &evidence.settings.readings {
        for p in PaperScenario::ALL.iter().filter(|p| !p.windows().is_empty()) {
            let Some(b) = evidence.bounds_of(*p, reading) else { continue };
            analysed += 1;
            for c in b.checks.iter().filter(|c| c.status == CheckStatus::Fails) {
                let run = format!("`{}` {}", reading.keyword(), p.short_name());
                match groups.iter_mut().find(|g| g.0 == c.assumption) {
                    Some(group) => group.1.push(run),
                    None => {
                        let detail = c.explanation().split("; ").take(2).collect::<Vec<_>>().join("; ");
                        groups.push((c.assumption.clone(), vec![run], detail));
                    }
                }
            }
        }
    }
    let mut failing: Vec<String> = groups
        .into_iter()
        .map(|(assumption, runs, detail)| {
            let which = if runs.len() == analysed {
                format!("in every analysed run ({analysed})")
            } else {
                format!("in {}", runs.join(", "))
            };
            format!("**{assumption}** fails {which}; e.g. {detail}")
        })
        .collect();
    failing.dedup();
    failing
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_of_the_settings() {
        assert_eq!(threshold_words(1e6), "10⁶");
        assert_eq!(threshold_words(2.5e6), "2.5e6");
        assert_eq!(last_seconds_words(1.0), "the last second");
        assert_eq!(last_seconds_words(0.5), "the last 0.5 s");
        assert_eq!(capitalised(&scenario_words(PaperScenario::SufficientResting)), "Sufficient resting");
        let text = setting_paragraph("RK4 dt = 0.001 s · T = 15 s", &SimulationSettings::default());
        assert!(text.contains("on a 1 ms grid"), "{text}");
        assert!(text.contains("< 0.05 over the last second; diverged = some |x| > 10⁶ or"), "{text}");
    }
}
