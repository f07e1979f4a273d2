//! Writing the report: every run's files, the figures, the tables, the JSON, `report.md`, `report.html` and a
//! manifest, each file written atomically.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;
use resilient_bounds::BoundsReport;
use resilient_cases::PaperScenario;
use resilient_experiments::ScheduleParameter;
use resilient_output::{Manifest, ScenarioSource, prepare_directory, trajectory_csv, write_atomic};
use resilient_plot::{render_png, render_svg};
use serde_json::{Value, json};

use crate::ReportError;
use crate::claims::Verdict;
use crate::document::{Block, Document, Table};
use crate::evidence::{Evidence, Timing};
use crate::figures::{AnomalyFlagFigure, RunPlot, StatesFigure, pendulum_units, schedule_text};
use crate::paper::PaperReport;
use crate::reading::Reading;
use crate::run::{Outcome, PaperRun};
use crate::run_figures::{RunFigure, settings_text};
use crate::thresholds::THRESHOLD_SPECS;
use resilient_text::duration;
use resilient_text::number;

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// Every file, relative to the report's directory, sorted.
    pub files: Vec<String>,
    /// Wall-clock seconds from the start of the build to the report's text (the time the report states).
    pub total_seconds: f64,
}

fn figure_numbers(paper: PaperScenario) -> Option<(u8, u8)> {
    paper.figures().map(|f| (f.anomaly_flag.number, f.states.number))
}

/// What the paper says of a scenario's run, in a few words.
fn paper_says(paper: PaperScenario) -> &'static str {
    match paper {
        PaperScenario::Baseline => "(not shown in the paper)",
        PaperScenario::LongDuration => "not stable",
        PaperScenario::BoundedDuration => "converges asymptotically",
        PaperScenario::InsufficientResting => "leaves the safety set",
        PaperScenario::SufficientResting => "bounded",
    }
}

/// The paper's captions of Figs. 4–11.
fn paper_caption(number: u8) -> &'static str {
    match number {
        4 => "Anomaly time intervals",
        5 => "Trajectory of system states x_ij with long anomaly time",
        6 => "Bounded anomaly time intervals",
        7 => "Trajectory of system states x_ij with bounded anomaly duration",
        8 => "Two anomalies with insufficient anomaly resting time",
        9 => "Trajectory of system states x_ij with insufficient anomaly resting time",
        10 => "Two anomalies with sufficient anomaly resting time",
        11 => "Trajectory of system states x_ij with sufficient anomaly resting time",
        _ => "",
    }
}

/// `bounded duration` for `bounded-duration`.
fn words(paper: PaperScenario) -> String {
    paper.short_name().replace('-', " ")
}

/// A figure to draw: where, what, and its caption.
struct FigureJob<'a> {
    stem: String,
    figure: RunFigure<'a>,
    caption: String,
}

impl FigureJob<'_> {
    /// The figure's title, as its alt text.
    fn alt(&self) -> String {
        match &self.figure {
            RunFigure::Flag(f) => f.title.clone(),
            RunFigure::States(f) => f.title.clone(),
        }
    }
}

/// The relative stem of a scenario's state figure under a reading (`figures/fig07-bounded-duration-states`).
pub fn states_stem(paper: PaperScenario, reading: Reading) -> String {
    let name = match figure_numbers(paper) {
        Some((_, n)) => format!("fig{n:02}-{}-states", paper.short_name()),
        None => "baseline-states".to_string(),
    };
    match reading {
        Reading::Defaults => format!("figures/{name}"),
        other => format!("figures/{}/{name}", other.keyword()),
    }
}

/// The relative stem of a scenario's anomaly-flag figure (`figures/fig06-bounded-duration-anomaly-flag`).
pub fn flag_stem(paper: PaperScenario) -> Option<String> {
    figure_numbers(paper).map(|(n, _)| format!("figures/fig{n:02}-{}-anomaly-flag", paper.short_name()))
}

fn figure_jobs<'a>(report: &PaperReport, plots: &'a [RunPlot]) -> Vec<FigureJob<'a>> {
    let mut jobs = Vec::new();
    for (run, plot) in report.evidence.runs.iter().zip(plots) {
        let numbers = figure_numbers(run.paper);
        if run.reading == Reading::Defaults
            && let (Some((flag, _)), Some(stem)) = (numbers, flag_stem(run.paper))
        {
            jobs.push(FigureJob {
                stem,
                figure: RunFigure::Flag(AnomalyFlagFigure {
                    windows: &plot.windows,
                    horizon: plot.horizon,
                    title: format!("Fig. {flag} (ours): anomaly flag J(t), {}", words(run.paper)),
                    subtitle: vec![schedule_text(&plot.windows)],
                }),
                caption: format!(
                    "**Fig. {flag} (ours).** The paper's caption: \"{}\". The anomaly flag J(t) of the {} schedule: {}.",
                    paper_caption(flag),
                    words(run.paper),
                    schedule_text(&plot.windows)
                ),
            });
        }
        let title = match numbers {
            Some((_, n)) => format!("Fig. {n} (ours): states, {}", words(run.paper)),
            None => "Baseline (ours): states, no anomaly".to_string(),
        };
        let outcome = run.outcome();
        let paper_line = match run.paper {
            PaperScenario::Baseline => format!("ours: {}", outcome.short_text()),
            p => format!("ours: {} · the paper: {}", outcome.short_text(), paper_says(p)),
        };
        let caption_lead = match numbers {
            Some((_, n)) => format!(
                "**Fig. {n} (ours{}).** The paper's caption: \"{}\".",
                reading_suffix(run.reading),
                paper_caption(n)
            ),
            None => format!("**Fig. B (ours{}).** The baseline: no anomaly.", reading_suffix(run.reading)),
        };
        jobs.push(FigureJob {
            stem: states_stem(run.paper, run.reading),
            figure: RunFigure::States(StatesFigure {
                run: plot,
                panels: (0..plot.subsystems.len()).collect(),
                title,
                subtitle: {
                    let mut lines = Vec::new();
                    if !plot.windows.is_empty() {
                        lines.push(schedule_text(&plot.windows));
                    }
                    lines.push(format!(
                        "reading “{}”: {} · {}",
                        run.reading.keyword(),
                        run.reading.figure_text(!plot.windows.is_empty()),
                        integrator_text(&run.summary)
                    ));
                    lines.push(paper_line);
                    lines
                },
                units: pendulum_units(),
            }),
            caption: format!(
                "{caption_lead} Our run under the reading `{}` ({}): {}. One panel per subsystem, x_i1 (angle, rad) \
                 solid, x_i2 (velocity, rad/s) dashed; shaded: anomaly windows.",
                run.reading.keyword(),
                run.reading.label(),
                outcome_sentence(run)
            ),
        });
    }
    jobs
}

/// `RK4 dt = 0.001 s · T = 15 s`.
fn integrator_text(summary: &resilient_output::RunSummary) -> String {
    settings_text(summary).split(" · Ω").next().unwrap_or_default().to_string()
}

fn reading_suffix(reading: Reading) -> String {
    if reading == Reading::Defaults { String::new() } else { format!(", `{}`", reading.keyword()) }
}

/// `diverged at t = 2.921 s: subsystem 3 escapes first (x3_2 = 1.569e5 just before)` or `converged, MSE …`.
fn outcome_sentence(run: &PaperRun) -> String {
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
        _ => format!("{}; MSE of x_11…x_41 = {}", outcome.short_text(), number::paper_list(run.mse())),
    }
}

/// The MSE cell of one of our runs: the number, or `diverged at t = … s (MSE until then: …)`.
fn our_cell(run: &PaperRun, i: usize) -> String {
    match run.outcome() {
        Outcome::Diverged { time, .. } => {
            format!("diverged at t = {} s (MSE until then: {})", number::short(time), number::paper(run.mse()[i]))
        }
        _ => number::paper(run.mse()[i]),
    }
}

/// Table I (`[long, bounded]`) or II (`[insufficient, sufficient]`) under one reading.
fn mse_table(report: &PaperReport, reading: Reading, scenarios: [PaperScenario; 2]) -> Table {
    let mut header = vec!["".to_string()];
    for p in scenarios {
        header.push(format!("{}: paper", capitalised(&words(p))));
        header.push(format!("{}: ours", capitalised(&words(p))));
    }
    let mut table = Table { header, rows: Vec::new() };
    let runs: Vec<&PaperRun> = scenarios.iter().filter_map(|p| report.evidence.run(*p, reading)).collect();
    if runs.len() != 2 {
        return table;
    }
    let mut outcome_row = vec!["outcome".to_string()];
    for (p, run) in scenarios.iter().zip(&runs) {
        outcome_row.push(paper_says(*p).to_string());
        outcome_row.push(run.outcome().short_text());
    }
    table.push(outcome_row);
    for i in 0..4 {
        let mut row = vec![format!("MSE x_{}1", i + 1)];
        for (p, run) in scenarios.iter().zip(&runs) {
            row.push(number::paper(p.paper_mse().expect("a paper table")[i]));
            row.push(our_cell(run, i));
        }
        table.push(row);
    }
    table
}

fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    match chars.next() {
        Some(c) => c.to_uppercase().chain(chars).collect(),
        None => String::new(),
    }
}

/// The MSE tables as CSV: one row per reading, scenario and subsystem.
fn mse_csv(report: &PaperReport, table: &str, scenarios: [PaperScenario; 2]) -> String {
    let mut out = String::from(
        "table,reading,scenario,state,paper_mse,our_mse,our_outcome,diverged_at,converged,reproduces_within_10_percent\n",
    );
    for &reading in &report.evidence.settings.readings {
        for p in scenarios {
            let Some(run) = report.evidence.run(p, reading) else { continue };
            let outcome = run.outcome();
            for (i, (ours, paper)) in run.mse().iter().zip(p.paper_mse().expect("a paper table")).enumerate() {
                let diverged_at = match outcome {
                    Outcome::Diverged { time, .. } => number::exact(time),
                    _ => String::new(),
                };
                let outcome_word = match outcome {
                    Outcome::Converged => "converged",
                    Outcome::Bounded { .. } => "bounded",
                    Outcome::Diverged { .. } => "diverged",
                };
                out.push_str(&format!(
                    "{table},{},{},x{}_1,{},{},{outcome_word},{diverged_at},{},{}\n",
                    reading.keyword(),
                    p.short_name(),
                    i + 1,
                    number::exact(paper),
                    number::exact(*ours),
                    outcome == Outcome::Converged,
                    outcome.is_bounded() && crate::claims::agrees(*ours, paper)
                ));
            }
        }
    }
    out
}

fn bound_log10(bound: &resilient_bounds::Bound) -> String {
    bound.log10().map_or(String::new(), number::exact_or_empty)
}

fn bound_value(bound: &resilient_bounds::Bound) -> String {
    bound.value().map_or(String::new(), number::exact_or_empty)
}

fn bounds_csv(report: &PaperReport) -> String {
    let mut out = String::from(
        "reading,scenario,h,t_h,t_d,t_r,gamma,c_m,b_m,L_alpha,L_beta,L_pi,L_Omega,theta_bar,lambda_bar,w1,w2,w3,\
         t_d_bound,t_d_bound_log10,t_d_holds,rho1,rho2,kappa,t_r_bound,t_r_bound_log10,t_r_holds\n",
    );
    for entry in &report.evidence.bounds {
        let Ok(b) = &entry.report else { continue };
        let l = &b.inputs.lipschitz;
        for (h, w) in b.windows.iter().enumerate() {
            let row = [
                entry.reading.keyword().to_string(),
                entry.paper.short_name().to_string(),
                (h + 1).to_string(),
                number::exact_or_empty(w.start),
                number::exact_or_empty(w.duration),
                w.resting_time.map_or(String::new(), number::exact_or_empty),
                number::exact_or_empty(b.inputs.gain),
                number::exact_or_empty(b.inputs.c_max),
                number::exact_or_empty(b.inputs.b_max),
                number::exact_or_empty(l.alpha),
                number::exact_or_empty(l.beta),
                number::exact_or_empty(l.pi),
                number::exact_or_empty(l.omega),
                number::exact_or_empty(b.inputs.theta_bar),
                number::exact_or_empty(b.inputs.lambda_bar),
                number::exact_or_empty(b.duration.w1),
                number::exact_or_empty(b.duration.w2),
                number::exact_or_empty(b.duration.w3),
                bound_value(&b.duration.t_d_bound),
                bound_log10(&b.duration.t_d_bound),
                w.duration_holds.map_or(String::new(), |v| v.to_string()),
                number::exact_or_empty(b.resting.rho1),
                number::exact_or_empty(b.resting.rho2),
                number::exact_or_empty(b.resting.kappa),
                bound_value(&w.required_resting_time),
                bound_log10(&w.required_resting_time),
                w.resting_holds.map_or(String::new(), |v| v.to_string()),
            ];
            out.push_str(&row.join(","));
            out.push('\n');
        }
    }
    out
}

fn thresholds_csv(report: &PaperReport) -> String {
    let mut out = String::from(
        "reading,scenario,parameter,target,low,high,outcome,converges,fails,runs,tolerance,bound,bound_seconds,\
         bound_log10,relation,ratio_log10,wall_seconds\n",
    );
    for entry in &report.evidence.thresholds {
        let Ok(r) = &entry.report else { continue };
        let (outcome, converges, fails) = match r.search.outcome {
            resilient_experiments::ThresholdOutcome::Found { converges, fails } => {
                ("found", number::exact_or_empty(converges), number::exact_or_empty(fails))
            }
            resilient_experiments::ThresholdOutcome::NeverFails { up_to } => {
                ("never_fails", number::exact_or_empty(up_to), String::new())
            }
            resilient_experiments::ThresholdOutcome::FailsEverywhere { at } => {
                ("fails_everywhere", String::new(), number::exact_or_empty(at))
            }
        };
        let target = match entry.spec.target {
            resilient_experiments::Target::All => "all".to_string(),
            resilient_experiments::Target::Window(k) => k.to_string(),
        };
        let (bound, bound_seconds, bound_log) = match &entry.bound {
            Some(b) => (
                b.theorem.symbol().to_string(),
                b.seconds.value().map_or(String::new(), number::exact_or_empty),
                number::exact_or_empty(b.log10()),
            ),
            None => (String::new(), String::new(), String::new()),
        };
        let (relation, ratio) = match &r.comparison {
            Some(c) => (c.relation.to_string(), c.ratio_log10.map_or(String::new(), number::exact_or_empty)),
            None => (String::new(), String::new()),
        };
        let row = [
            entry.reading.keyword().to_string(),
            entry.spec.paper.short_name().to_string(),
            entry.spec.parameter.keyword().to_string(),
            target,
            number::exact_or_empty(r.range.low),
            number::exact_or_empty(r.range.high),
            outcome.to_string(),
            converges,
            fails,
            r.runs.to_string(),
            number::exact_or_empty(r.tolerance),
            bound,
            bound_seconds,
            bound_log,
            relation,
            ratio,
            number::exact_or_empty(r.wall_seconds),
        ];
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

fn verdict_cell(verdict: Verdict) -> String {
    match verdict {
        Verdict::Reproduces => "**reproduces**".into(),
        Verdict::Partly => "**partly**".into(),
        Verdict::DoesNotReproduce => "**does not reproduce**".into(),
        Verdict::NotTested => "not tested".into(),
    }
}

/// The bounds of one reading as a table row: constants and t_d*, t_r* for each window duration.
fn bounds_rows(report: &PaperReport) -> (Table, Vec<String>) {
    let durations: Vec<(PaperScenario, f64)> = [
        (PaperScenario::BoundedDuration, 0.63),
        (PaperScenario::LongDuration, 0.64),
        (PaperScenario::SufficientResting, 1.2),
        (PaperScenario::SufficientResting, 1.85),
    ]
    .to_vec();
    let mut header: Vec<String> =
        ["reading", "L_α", "L_β", "L_π", "L_Ω", "w1", "w2", "w3", "t_d* (eq. 20)", "ρ1", "ρ2", "κ"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    for (_, d) in &durations {
        header.push(format!("t_r* at t_d = {} s", number::short(*d)));
    }
    let mut table = Table { header, rows: Vec::new() };
    let mut failing = Vec::new();
    for &reading in &report.evidence.settings.readings {
        let Some(b) = report.evidence.bounds_of(PaperScenario::BoundedDuration, reading) else { continue };
        let l = &b.inputs.lipschitz;
        let mut row = vec![
            format!("`{}`", reading.keyword()),
            number::short(l.alpha),
            number::short(l.beta),
            number::short(l.pi),
            number::short(l.omega),
            number::short(b.duration.w1),
            number::short(b.duration.w2),
            number::short(b.duration.w3),
            b.duration.t_d_bound.cell(),
            number::short(b.resting.rho1),
            number::short(b.resting.rho2),
            number::short(b.resting.kappa),
        ];
        for (p, d) in &durations {
            let text = report
                .evidence
                .bounds_of(*p, reading)
                .and_then(|b| b.windows.iter().find(|w| (w.duration - d).abs() < 1e-9))
                .map_or("–".to_string(), |w| w.required_resting_time.cell());
            row.push(text);
        }
        table.push(row);
    }
    // Failing assumptions, grouped: which runs, and the first run's details.
    let mut groups: Vec<(String, Vec<String>, String)> = Vec::new();
    let mut analysed = 0;
    for &reading in &report.evidence.settings.readings {
        for p in PaperScenario::ALL.iter().skip(1) {
            let Some(b) = report.evidence.bounds_of(*p, reading) else { continue };
            analysed += 1;
            for c in b.checks.iter().filter(|c| c.status == resilient_bounds::CheckStatus::Fails) {
                let run = format!("`{}` {}", reading.keyword(), p.short_name());
                match groups.iter_mut().find(|g| g.0 == c.assumption) {
                    Some(group) => group.1.push(run),
                    None => {
                        let detail = c.detail.split("; ").take(2).collect::<Vec<_>>().join("; ");
                        groups.push((c.assumption.clone(), vec![run], detail));
                    }
                }
            }
        }
    }
    for (assumption, runs, detail) in groups {
        let which = if runs.len() == analysed {
            format!("in every analysed run ({analysed})")
        } else {
            format!("in {}", runs.join(", "))
        };
        failing.push(format!("**{assumption}** fails {which}; e.g. {detail}"));
    }
    (table, failing)
}

fn constants_paragraph(b: &BoundsReport) -> String {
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

fn thresholds_table(report: &PaperReport, readings: &[Reading]) -> Table {
    let mut table =
        Table::new(&["reading", "search", "empirical threshold", "theorem bound", "conservativeness", "runs", "time"]);
    for &reading in readings {
        for spec in THRESHOLD_SPECS {
            let Some(entry) = report.evidence.threshold_of(spec.paper, spec.parameter, reading) else { continue };
            let bound = match (&entry.bound, &entry.bound_note) {
                (Some(b), _) => b.to_string(),
                (None, Some(note)) => format!("– ({note})"),
                (None, None) => "–".into(),
            };
            let (runs, time) = match &entry.report {
                Ok(r) => (r.runs.to_string(), duration::elapsed(r.wall_seconds)),
                Err(_) => ("0".into(), "–".into()),
            };
            let what = match spec.parameter {
                ScheduleParameter::Resting => "bound / empirical",
                _ => "empirical / bound",
            };
            let ratio = entry.ratio_text();
            let has_ratio =
                entry.report.as_ref().is_ok_and(|r| r.comparison.as_ref().is_some_and(|c| c.ratio_log10.is_some()));
            let ratio = if has_ratio { format!("{ratio} ({what})") } else { ratio };
            table.push(vec![
                format!("`{}`", reading.keyword()),
                format!("{}: {}", spec.paper.short_name(), spec.parameter.describe(spec.target)),
                entry.threshold_text(),
                bound,
                ratio,
                runs,
                time,
            ]);
        }
    }
    table
}

/// Data-driven sentences on why the paper's contrasts do or do not appear.
fn discussion(report: &PaperReport) -> Vec<String> {
    let mut out = Vec::new();
    let d = Reading::Defaults;
    if let (Some(long), Some(bounded)) =
        (report.evidence.run(PaperScenario::LongDuration, d), report.evidence.run(PaperScenario::BoundedDuration, d))
    {
        let (ol, ob) = (long.outcome(), bounded.outcome());
        if !ol.is_bounded() && !ob.is_bounded() {
            let mut text = format!(
                "Under the defaults both duration schedules diverge ({} with 0.64 s windows, {} with 0.63 s windows)",
                ol.short_text(),
                ob.short_text()
            );
            if let (Some(a), Some(b)) = (ol.escaped_subsystem(), ob.escaped_subsystem())
                && a == b
            {
                text.push_str(&format!("; in both, subsystem {a} escapes first"));
                if a == 3 {
                    text.push_str(" (its uncertainty η_3 = x_31 x_32 is quadratic in its state)");
                }
            }
            text.push('.');
            if let Some(t) =
                report.evidence.threshold_of(PaperScenario::BoundedDuration, ScheduleParameter::Duration, d)
                && let Ok(search) = &t.report
            {
                // Every run of the search and of the finer scan around its threshold: a band when they overlap.
                let probe = t.boundary_probe.as_ref().and_then(|p| p.as_ref().ok());
                let mut searches = vec![search];
                searches.extend(probe);
                let band = crate::thresholds::band_over_runs(&searches);
                if let Some(sentence) = crate::discussion::survival_sentence(search, band) {
                    text.push_str(&sentence);
                }
                if let Some(p) = probe.filter(|_| band.is_some()) {
                    text.push_str(&format!(
                        " (A finer scan of {} points over [{}, {}] s, `thresholds/{}-{}-probe.json`, after the \
                         search's {} points found t_d = {} s.)",
                        p.search.scan.len(),
                        number::short(p.range.low),
                        number::short(p.range.high),
                        t.reading.keyword(),
                        t.spec.stem(),
                        search.search.scan.len(),
                        number::short(search.empirical.unwrap_or(f64::NAN)),
                    ));
                }
            }
            out.push(text);
            if let Some(expected) = PaperScenario::LongDuration.paper_mse() {
                let ratios: Vec<f64> = long.mse().iter().zip(expected).map(|(o, p)| o / p).collect();
                let factor = ratios.iter().map(|r| r.max(1.0 / r)).fold(1.0, f64::max);
                if factor.is_finite() && factor <= 3.0 {
                    out.push(format!(
                        "An observation, not a reproduction: our long-duration MSE over the time before its \
                         divergence ({}) is within a factor of {} of the paper's long-duration column ({}), x_31 in \
                         the hundreds in both; the paper's bounded-duration column ({}) is of the size of a run that \
                         settles.",
                        number::paper_list(long.mse()),
                        number::short(factor),
                        number::paper_list(&expected),
                        number::paper_list(&PaperScenario::BoundedDuration.paper_mse().expect("a paper table"))
                    ));
                }
            }
        }
    }
    if let (Some(ins), Some(suf)) = (
        report.evidence.run(PaperScenario::InsufficientResting, d),
        report.evidence.run(PaperScenario::SufficientResting, d),
    ) && ins.outcome().is_bounded()
        && suf.outcome().is_bounded()
    {
        let mut text = format!(
            "Both resting-time scenarios stay bounded under the defaults ({}, {}), with MSE {} and {}",
            ins.outcome().short_text(),
            suf.outcome().short_text(),
            number::paper_list(ins.mse()),
            number::paper_list(suf.mse())
        );
        if let Some(b) = report.evidence.run(PaperScenario::Baseline, d) {
            text.push_str(&format!(" against the baseline's {}", number::paper_list(b.mse())));
        }
        text.push('.');
        if let Some(t) = report.evidence.threshold_of(PaperScenario::SufficientResting, ScheduleParameter::Resting, d)
            && t.empirical().is_none()
            && t.report.is_ok()
        {
            text.push_str(&format!(
                " Varying the resting time after the first window finds no threshold ({}): with every channel \
                 replayed by the same τ, each controller sees a consistently delayed picture of the whole network, \
                 which these gains tolerate (our reading of the mechanism), whereas a partial replay (channels 1–3) \
                 mixes delayed and current states.",
                t.threshold_text()
            ));
        }
        out.push(text);
    }
    // Readings that change the picture.
    for &reading in report.evidence.settings.readings.iter().skip(1) {
        let outcomes: Vec<(PaperScenario, Outcome)> = PaperScenario::ALL
            .iter()
            .filter_map(|&p| report.evidence.run(p, reading).map(|r| (p, r.outcome())))
            .collect();
        let all_converge = outcomes.iter().all(|(_, o)| *o == Outcome::Converged);
        let diverging: Vec<String> = outcomes
            .iter()
            .filter(|(_, o)| !o.is_bounded())
            .map(|(p, o)| format!("{} ({})", p.short_name(), o.short_text()))
            .collect();
        let not_converged: Vec<String> = outcomes
            .iter()
            .filter(|(_, o)| matches!(o, Outcome::Bounded { .. }))
            .map(|(p, o)| format!("{} ({})", p.short_name(), o.short_text()))
            .collect();
        let mut sentences: Vec<String> = Vec::new();
        if let Some(Outcome::Bounded { tail_error }) =
            outcomes.iter().find(|(p, _)| *p == PaperScenario::Baseline).map(|(_, o)| o.clone())
        {
            sentences.push(format!(
                "Even the baseline misses the convergence test (its largest Σ_k |z_ik| over the last second is {} \
                 against the tolerance 0.05), so under this reading \"converged\" is decided by that margin and the \
                 threshold searches say little.",
                number::short(tail_error)
            ));
        }
        if all_converge {
            sentences.push(
                "Every scenario converges, the long-duration one included, so Table I's contrast is absent here too, \
                 from the other side."
                    .into(),
            );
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
        let text = format!("Under `{}` ({}). {}", reading.keyword(), reading.label(), sentences.join(" "));
        out.push(text);
    }
    out
}

fn glance_table(report: &PaperReport) -> Table {
    let mut table = Table::new(&[
        "claim of the paper",
        "where",
        "the paper",
        "ours (defaults)",
        "verdict (defaults)",
        "across readings",
    ]);
    for claim in &report.claims {
        let check = claim.defaults();
        table.push(vec![
            claim.statement.clone(),
            claim.source.to_string(),
            claim.paper.clone(),
            check.evidence.clone(),
            verdict_cell(check.verdict),
            claim.across_readings(),
        ]);
    }
    table
}

fn runs_table(report: &PaperReport) -> Table {
    let mut table = Table::new(&["reading", "scenario", "outcome", "MSE x_11 … x_41", "files", "repeat with"]);
    for run in &report.evidence.runs {
        let dir = run.directory();
        table.push(vec![
            format!("`{}`", run.reading.keyword()),
            run.paper.short_name().to_string(),
            run.outcome().short_text(),
            if run.outcome().is_bounded() {
                number::paper_list(run.mse())
            } else {
                format!("{} (until the divergence)", number::paper_list(run.mse()))
            },
            format!("[{dir}/]({dir}/summary.json)"),
            format!("`{}`", run.command),
        ]);
    }
    table
}

fn timings_text(timings: &[Timing], total: f64, threads: usize) -> String {
    let parts: Vec<String> = timings.iter().map(|t| format!("{} {}", t.stage, duration::elapsed(t.seconds))).collect();
    let build = if cfg!(debug_assertions) { "a debug build" } else { "a release build" };
    format!(
        "Produced in {} of wall time on {threads} worker thread{} ({build}): {}.",
        duration::elapsed(total),
        if threads == 1 { "" } else { "s" },
        parts.join(", ")
    )
}

/// A figure as drawn: its alt text, caption and PNG.
struct RenderedFigure {
    alt: String,
    caption: String,
    png: Vec<u8>,
}

fn document(report: &PaperReport, figures: &BTreeMap<String, RenderedFigure>, total: f64) -> Document {
    let mut doc = Document {
        title: "The paper, reproduced: Section V of \"Resilient distributed control for uncertain nonlinear \
                interconnected systems under network anomaly\""
            .into(),
        blocks: Vec::new(),
    };
    let settings = &report.evidence.settings;
    let defaults = report
        .evidence
        .run(PaperScenario::Baseline, Reading::Defaults)
        .map(|r| integrator_text(&r.summary))
        .unwrap_or_default();
    doc.push(Block::Paragraph(format!(
        "Written by `{}` (resilient {}, commit `{}`). {} Every number below comes from the runs in this directory \
         ([files](#files)); the paper's numbers are those of its Tables I–II (docs/model.md §8).",
        settings.command,
        env!("CARGO_PKG_VERSION"),
        git_commit(),
        timings_text(&report.evidence.timings, total, report.evidence.threads)
    )));
    doc.push(Block::Paragraph(format!(
        "Setting: the four coupled pendulums of Section V (docs/model.md §8), x_i(0) = (3, 2), γ = (2, 1.5, 1.5, 2), τ = 0.18 s; \
         {defaults}; Ω and the replay mode per reading (below); MSE_i = mean of x_i1² on a 1 ms grid over [0, T] (up to the divergence time if any); \
         converged = not diverged and max Σ_k |z_ik| < 0.05 over the last second; diverged = some |x| > 10⁶ or a \
         non-finite value."
    )));
    if settings.is_shortened() {
        doc.push(Block::Paragraph(format!(
            "**This is a shortened run** ({}): its numbers do not stand for the paper's 15 s case study. Run \
             `resilient paper` without these flags for the real report.",
            settings.simulate_flags().join(" ")
        )));
    }
    doc.push(Block::Heading(2, "Verdict at a glance".into()));
    doc.push(Block::Table(glance_table(report)));
    let discussion = discussion(report);
    if !discussion.is_empty() {
        doc.push(Block::Heading(3, "Why they differ".into()));
        doc.push(Block::Bullets(discussion));
    }
    doc.push(Block::Heading(2, "The readings of the paper's open choices".into()));
    doc.push(Block::Paragraph(
        "The paper gives neither its solver, its horizon, the width of its basis functions, its bounding function \
         Ω_i, nor whether a replay replays the measurements or the whole controller (eq. 25). Every scenario is run \
         under each reading below; the defaults are docs/model.md §3–4. No default was tuned to match the paper."
            .into(),
    ));
    let mut readings = Table::new(&["reading", "what it means", "flags of `resilient simulate`"]);
    for &r in &settings.readings {
        let flags = r.flags().join(" ");
        readings.push(vec![
            format!("`{}`", r.keyword()),
            r.describe().to_string(),
            if flags.is_empty() { "(none)".into() } else { format!("`{flags}`") },
        ]);
    }
    doc.push(Block::Table(readings));

    doc.push(Block::Heading(2, "Figures (defaults)".into()));
    doc.push(Block::Paragraph(
        "Our runs drawn as the paper's Figs. 4–11, plus the baseline (Fig. B). Anomaly windows are shaded by kind; a \
         run that diverged ends at a red line, the rest of its time axis is grey, and its y axes are clipped so the \
         final escape does not flatten the rest (triangles mark where a curve leaves the plot)."
            .into(),
    ));
    let figure_block = |stem: &str| {
        figures.get(stem).map(|f| Block::Figure {
            alt: f.alt.clone(),
            path: format!("{stem}.png"),
            svg: format!("{stem}.svg"),
            caption: f.caption.clone(),
            png: f.png.clone(),
        })
    };
    for p in PaperScenario::ALL.iter().skip(1).chain(std::iter::once(&PaperScenario::Baseline)) {
        let heading = match figure_numbers(*p) {
            Some((a, b)) => format!("Figs. {a}–{b}: {}", words(*p)),
            None => "Fig. B: baseline (no anomaly)".into(),
        };
        doc.push(Block::Heading(3, heading));
        if let Some(stem) = flag_stem(*p)
            && let Some(block) = figure_block(&stem)
        {
            doc.push(block);
        }
        if let Some(block) = figure_block(&states_stem(*p, Reading::Defaults)) {
            doc.push(block);
        }
    }
    let others: Vec<Reading> = settings.readings.iter().copied().skip(1).collect();
    if !others.is_empty() {
        let mut blocks = Vec::new();
        for &r in &others {
            blocks.push(Block::Heading(3, format!("Reading `{}`: {}", r.keyword(), r.label())));
            for p in PaperScenario::ALL.iter().skip(1).chain(std::iter::once(&PaperScenario::Baseline)) {
                if let Some(block) = figure_block(&states_stem(*p, r)) {
                    blocks.push(block);
                }
            }
        }
        doc.push(Block::Folded("Figures under the other readings".into(), blocks));
    }

    doc.push(Block::Heading(2, "Table I: anomaly duration".into()));
    doc.push(Block::Paragraph(
        "The paper's MSE of x_11 … x_41 beside ours; for a run that diverged, the time, and the MSE over the time \
         before it (not comparable with an MSE over the whole horizon)."
            .into(),
    ));
    for &r in &settings.readings {
        doc.push(Block::Heading(4, format!("Reading `{}` ({})", r.keyword(), r.label())));
        doc.push(Block::Table(mse_table(report, r, [PaperScenario::LongDuration, PaperScenario::BoundedDuration])));
    }
    doc.push(Block::Heading(2, "Table II: resting time".into()));
    for &r in &settings.readings {
        doc.push(Block::Heading(4, format!("Reading `{}` ({})", r.keyword(), r.label())));
        doc.push(Block::Table(mse_table(
            report,
            r,
            [PaperScenario::InsufficientResting, PaperScenario::SufficientResting],
        )));
    }

    doc.push(Block::Heading(2, "Claim by claim".into()));
    for (k, claim) in report.claims.iter().enumerate() {
        doc.push(Block::Heading(3, format!("{}. {}", k + 1, claim.statement)));
        let mut items = vec![format!("Where: {}. The paper: {}.", claim.source, claim.paper)];
        for c in &claim.checks {
            items.push(format!("`{}`: {} — {}", c.reading.keyword(), verdict_cell(c.verdict), c.evidence));
        }
        doc.push(Block::Bullets(items));
    }

    doc.push(Block::Heading(2, "Resilience bounds (Theorems 1–2)".into()));
    if let Some(b) = report.evidence.bounds_of(PaperScenario::BoundedDuration, Reading::Defaults) {
        doc.push(Block::Paragraph(constants_paragraph(b)));
    }
    let (table, failing) = bounds_rows(report);
    doc.push(Block::Paragraph(
        "Theorem 1 (eq. 20–21) bounds each anomaly's duration by t_d*; Theorem 2 (eq. 91–92) asks each resting time \
         to be at least t_r*(t_d,h), which grows like e^{2ρ1 t_d,h}. Values beyond f64 are computed in log space."
            .into(),
    ));
    doc.push(Block::Table(table));
    if !failing.is_empty() {
        doc.push(Block::Paragraph(
            "Assumptions of the theorems that fail in these runs (`resilient bounds` gives the details):".into(),
        ));
        let mut unique = failing;
        unique.dedup();
        doc.push(Block::Bullets(unique));
    }

    doc.push(Block::Heading(2, "Empirical thresholds and the conservativeness of the bounds".into()));
    match settings.thresholds {
        None => doc.push(Block::Paragraph("The threshold searches were skipped (`--no-thresholds`).".into())),
        Some(search) => {
            doc.push(Block::Paragraph(format!(
                "Bracketing (a scan of {} points, run in parallel) and bisection to {} s, as `resilient threshold` \
                 does. Conservativeness: empirical / bound for durations (how much longer than t_d* an anomaly may \
                 last), bound / empirical for resting times (how much longer than needed t_r* makes the system \
                 rest).",
                search.points,
                number::short(search.tolerance)
            )));
            let purposes: Vec<String> = THRESHOLD_SPECS
                .iter()
                .map(|s| format!("{} — {}: {}", s.paper.short_name(), s.parameter.keyword(), s.purpose()))
                .collect();
            doc.push(Block::Bullets(purposes));
            doc.push(Block::Table(thresholds_table(report, &settings.readings)));
            if let (Some(t), Some(b)) = (
                report.evidence.threshold_of(
                    PaperScenario::BoundedDuration,
                    ScheduleParameter::Duration,
                    Reading::Defaults,
                ),
                report.evidence.bounds_of(PaperScenario::BoundedDuration, Reading::Defaults),
            ) && let (Some(th), Some(log)) = (t.empirical(), b.duration.t_d_bound.log10())
            {
                doc.push(Block::Paragraph(format!(
                    "Under the defaults Theorem 1 admits anomalies of {} s; the bounded-duration schedule survives \
                     {} s: the bound is conservative by a factor of about {}. After the first 1.2 s window of the \
                     resting-time schedule Theorem 2 asks for {} of rest, while {}.",
                    number::paper(10f64.powf(log)),
                    number::short(th),
                    number::paper(10f64.powf(th.log10() - log)),
                    report
                        .evidence
                        .bounds_of(PaperScenario::SufficientResting, Reading::Defaults)
                        .and_then(|b| b.windows.first().map(|w| w.required_resting_time.equation("t_r*")))
                        .unwrap_or_else(|| "–".into()),
                    report
                        .evidence
                        .threshold_of(PaperScenario::SufficientResting, ScheduleParameter::Resting, Reading::Defaults)
                        .map_or("the resting-time search did not run".into(), |t| format!(
                            "the resting-time search finds {}",
                            t.threshold_text()
                        ))
                )));
            }
        }
    }

    doc.push(Block::Heading(2, "Files".into()));
    doc.push(Block::Paragraph(
        "Every run's trajectory (`trajectory.csv`), summary (`summary.json`) and manifest; the tables as CSV \
         (`tables/`); the full bounds analyses (`bounds/*.json`, fields named as in the paper) and threshold searches \
         (`thresholds/*.json`, every scanned and bisected run); the figures as SVG and PNG (`figures/`); everything \
         in one file (`report.json`); and `manifest.json` (version, commit, command, settings, every output). \
         `resilient plot runs/default/bounded-duration` redraws a run's figures."
            .into(),
    ));
    doc.push(Block::Table(runs_table(report)));
    doc.push(Block::Heading(2, "Reproduce".into()));
    let flags = settings.simulate_flags().iter().map(|f| format!(" {f}")).collect::<String>();
    doc.push(Block::Code(format!(
        "cargo run --release -- paper{flags}\n\
         cargo run --release -- simulate paper:bounded-duration --out run\n\
         cargo run --release -- plot run\n\
         cargo run --release -- bounds paper:bounded-duration\n\
         cargo run --release -- threshold paper:bounded-duration --vary duration"
    )));
    doc
}

fn report_json(report: &PaperReport, total: f64, files: &[String]) -> Value {
    let runs: Vec<Value> = report
        .evidence.runs
        .iter()
        .map(|run| {
            let outcome = run.outcome();
            json!({
                "reading": run.reading.keyword(),
                "scenario": run.paper.name(),
                "command": run.command,
                "directory": run.directory(),
                "outcome": match outcome { Outcome::Converged => "converged", Outcome::Bounded { .. } => "bounded", Outcome::Diverged { .. } => "diverged" },
                "diverged_at": run.summary.diverged.as_ref().map(|d| d.time),
                "escaped_subsystem": outcome.escaped_subsystem(),
                "mse": run.mse(),
                "paper_mse": run.paper.paper_mse(),
                "converged": run.summary.converged,
                "wall_seconds": run.summary.wall_seconds,
            })
        })
        .collect();
    let bounds: Vec<Value> = report
        .evidence.bounds
        .iter()
        .map(|b| {
            json!({
                "reading": b.reading.keyword(),
                "scenario": b.paper.name(),
                "file": format!("bounds/{}-{}.json", b.reading.keyword(), b.paper.short_name()),
                "t_d_bound_log10": b.report.as_ref().ok().and_then(|r| r.duration.t_d_bound.log10()),
                "t_r_bound_log10": b.report.as_ref().ok().map(|r| r.windows.iter().map(|w| w.required_resting_time.log10()).collect::<Vec<_>>()),
                "error": b.report.as_ref().err(),
            })
        })
        .collect();
    let thresholds: Vec<Value> = report
        .evidence.thresholds
        .iter()
        .map(|t| {
            json!({
                "reading": t.reading.keyword(),
                "scenario": t.spec.paper.name(),
                "parameter": t.spec.parameter.keyword(),
                "file": format!("thresholds/{}-{}.json", t.reading.keyword(), t.spec.stem()),
                "threshold": t.threshold_text(),
                "empirical": t.empirical(),
                "bound": t.bound.as_ref().map(|b| json!({"symbol": b.theorem.symbol(), "label": b.theorem.label(), "log10": b.log10()})),
                "conservativeness": t.ratio_text(),
                "error": t.report.as_ref().err(),
            })
        })
        .collect();
    json!({
        "version": env!("CARGO_PKG_VERSION"),
        "git_commit": git_commit(),
        "command": report.evidence.settings.command,
        "readings": report.evidence.settings.readings.iter().map(|r| r.keyword()).collect::<Vec<_>>(),
        "horizon": report.evidence.settings.horizon,
        "dt": report.evidence.settings.dt,
        "shortened": report.evidence.settings.is_shortened(),
        "threads": report.evidence.threads,
        "wall_seconds": total,
        "timings": report.evidence.timings.iter().map(|t| json!({"stage": t.stage, "seconds": t.seconds})).collect::<Vec<_>>(),
        "claims": report.claims,
        "runs": runs,
        "bounds": bounds,
        "thresholds": thresholds,
        "files": files,
    })
}

/// The commit of the build, as the manifests record it.
fn git_commit() -> String {
    Manifest::new(String::new(), vec![], Value::Null).git_commit
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Output(resilient_output::OutputError::Io { path: path.to_path_buf(), source })
}

/// Makes `dir` ready for a report: creates it, accepts an empty one, replaces a previous report (the files its
/// `manifest.json` lists as outputs are removed first, so no stale file survives), and accepts any other
/// non-empty directory only with `force`.
pub fn prepare_report_directory(dir: &Path, force: bool) -> Result<(), ReportError> {
    let manifest_path = dir.join("manifest.json");
    let previous_report = std::fs::read_to_string(&manifest_path)
        .ok()
        .and_then(|text| serde_json::from_str::<Manifest>(&text).ok())
        .is_some_and(|m| m.outputs.iter().any(|o| o == "report.md") && m.outputs.iter().any(|o| o == "report.json"));
    if previous_report {
        resilient_output::remove_previous_outputs(dir)?;
        Ok(())
    } else {
        Ok(prepare_directory(dir, force)?)
    }
}

/// Writes the report into `dir` (refusing a non-empty directory without `force`), reporting progress.
pub fn write_report(
    report: &PaperReport,
    dir: &Path,
    force: bool,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<Written, ReportError> {
    prepare_report_directory(dir, force)?;
    let stage = if report.evidence.settings.thresholds.is_some() { 4 } else { 3 };
    let clock = Instant::now();
    let mut files: Vec<String> = Vec::new();
    let mut subdirectories = vec!["figures".to_string(), "tables".into(), "bounds".into()];
    if report.evidence.settings.thresholds.is_some() {
        subdirectories.push("thresholds".into());
    }
    for r in report.evidence.settings.readings.iter().skip(1) {
        subdirectories.push(format!("figures/{}", r.keyword()));
    }
    for run in &report.evidence.runs {
        subdirectories.push(run.directory());
    }
    for sub in &subdirectories {
        let path = dir.join(sub);
        std::fs::create_dir_all(&path).map_err(io_error(&path))?;
    }
    let plots: Vec<RunPlot> = report
        .evidence
        .runs
        .par_iter()
        .map(|run| RunPlot::new(&run.summary, run.trajectory()).map_err(|e| ReportError::Input(e.to_string())))
        .collect::<Result<_, _>>()?;
    let jobs = figure_jobs(report, &plots);
    progress(&format!(
        "[{stage}/{stage}] writing {} run directories, {} figures (SVG + PNG), tables and the report",
        report.evidence.runs.len(),
        jobs.len()
    ));
    // Run files.
    let run_files: Vec<Vec<String>> = report
        .evidence
        .runs
        .par_iter()
        .map(|run| {
            let sub = run.directory();
            let base = dir.join(&sub);
            write_atomic(&base.join("trajectory.csv"), &trajectory_csv(run.trajectory()))?;
            write_atomic(&base.join("summary.json"), run.summary.to_json().as_bytes())?;
            let mut manifest = Manifest::new(
                run.command.clone(),
                vec![ScenarioSource::builtin(run.paper.name())],
                serde_json::to_value(&run.summary).expect("a summary serializes"),
            );
            manifest.outputs = vec!["trajectory.csv".into(), "summary.json".into()];
            write_atomic(&base.join("manifest.json"), manifest.to_json().as_bytes())?;
            Ok(["trajectory.csv", "summary.json", "manifest.json"].iter().map(|f| format!("{sub}/{f}")).collect())
        })
        .collect::<Result<_, ReportError>>()?;
    files.extend(run_files.into_iter().flatten());
    // Figures, rendered in parallel.
    let rendered: Vec<(String, RenderedFigure)> = jobs
        .par_iter()
        .map(|job| {
            let svg = render_svg(&job.figure)?;
            let png = render_png(&job.figure)?;
            write_atomic(&dir.join(format!("{}.svg", job.stem)), svg.as_bytes())?;
            write_atomic(&dir.join(format!("{}.png", job.stem)), &png)?;
            Ok((job.stem.clone(), RenderedFigure { alt: job.alt(), caption: job.caption.clone(), png }))
        })
        .collect::<Result<_, ReportError>>()?;
    let mut figures = BTreeMap::new();
    for (stem, figure) in rendered {
        files.push(format!("{stem}.svg"));
        files.push(format!("{stem}.png"));
        figures.insert(stem, figure);
    }
    // Tables.
    let mut write = |name: String, contents: &[u8]| -> Result<(), ReportError> {
        write_atomic(&dir.join(&name), contents)?;
        files.push(name);
        Ok(())
    };
    write(
        "tables/table1.csv".into(),
        mse_csv(report, "I", [PaperScenario::LongDuration, PaperScenario::BoundedDuration]).as_bytes(),
    )?;
    write(
        "tables/table2.csv".into(),
        mse_csv(report, "II", [PaperScenario::InsufficientResting, PaperScenario::SufficientResting]).as_bytes(),
    )?;
    let mut tables_md =
        Document { title: "Tables I and II, the bounds and the thresholds, as produced".into(), blocks: vec![] };
    for &r in &report.evidence.settings.readings {
        tables_md.push(Block::Heading(2, format!("Table I, reading `{}` ({})", r.keyword(), r.label())));
        tables_md.push(Block::Table(mse_table(
            report,
            r,
            [PaperScenario::LongDuration, PaperScenario::BoundedDuration],
        )));
        tables_md.push(Block::Heading(2, format!("Table II, reading `{}` ({})", r.keyword(), r.label())));
        tables_md.push(Block::Table(mse_table(
            report,
            r,
            [PaperScenario::InsufficientResting, PaperScenario::SufficientResting],
        )));
    }
    tables_md.push(Block::Heading(2, "Bounds".into()));
    tables_md.push(Block::Table(bounds_rows(report).0));
    if report.evidence.settings.thresholds.is_some() {
        tables_md.push(Block::Heading(2, "Thresholds".into()));
        tables_md.push(Block::Table(thresholds_table(report, &report.evidence.settings.readings)));
    }
    write("tables/tables.md".into(), tables_md.to_markdown().as_bytes())?;
    write("tables/bounds.csv".into(), bounds_csv(report).as_bytes())?;
    if report.evidence.settings.thresholds.is_some() {
        write("tables/thresholds.csv".into(), thresholds_csv(report).as_bytes())?;
    }
    for b in &report.evidence.bounds {
        let value = match &b.report {
            Ok(r) => r.to_json(),
            Err(e) => json!({ "scenario": b.paper.name(), "error": e }),
        };
        let text = serde_json::to_string_pretty(&value).expect("JSON serializes") + "\n";
        write(format!("bounds/{}-{}.json", b.reading.keyword(), b.paper.short_name()), text.as_bytes())?;
    }
    for t in &report.evidence.thresholds {
        let text = match &t.report {
            Ok(r) => r.to_json(),
            Err(e) => {
                serde_json::to_string_pretty(&json!({ "scenario": t.spec.paper.name(), "error": e })).expect("JSON")
                    + "\n"
            }
        };
        write(format!("thresholds/{}-{}.json", t.reading.keyword(), t.spec.stem()), text.as_bytes())?;
        if let Some(Ok(probe)) = &t.boundary_probe {
            write(
                format!("thresholds/{}-{}-probe.json", t.reading.keyword(), t.spec.stem()),
                probe.to_json().as_bytes(),
            )?;
        }
    }
    let mut timings = report.evidence.timings.clone();
    timings.push(Timing { stage: "figures and files".into(), seconds: clock.elapsed().as_secs_f64() });
    let total = report.evidence.started.elapsed().as_secs_f64();
    let with_files =
        PaperReport { evidence: Evidence { timings, ..report.evidence.clone() }, claims: report.claims.clone() };
    let doc = document(&with_files, &figures, total);
    write("report.md".into(), doc.to_markdown().as_bytes())?;
    write("report.html".into(), doc.to_html().as_bytes())?;
    let mut listed = files.clone();
    listed.extend(["report.json".to_string(), "manifest.json".to_string()]);
    listed.sort();
    let json_text = serde_json::to_string_pretty(&report_json(&with_files, total, &listed)).expect("JSON") + "\n";
    write_atomic(&dir.join("report.json"), json_text.as_bytes())?;
    let mut manifest = Manifest::new(
        report.evidence.settings.command.clone(),
        PaperScenario::ALL.iter().map(|p| ScenarioSource::builtin(p.name())).collect(),
        json!({
            "readings": report.evidence.settings.readings.iter().map(|r| r.keyword()).collect::<Vec<_>>(),
            "horizon": report.evidence.settings.horizon,
            "dt": report.evidence.settings.dt,
            "threshold_tolerance": report.evidence.settings.thresholds.map(|s| s.tolerance),
            "threshold_points": report.evidence.settings.thresholds.map(|s| s.points),
            "threads": report.evidence.threads,
        }),
    );
    manifest.outputs = listed.clone();
    write_atomic(&dir.join("manifest.json"), manifest.to_json().as_bytes())?;
    Ok(Written { files: listed, total_seconds: total })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_names_follow_the_paper() {
        assert_eq!(
            states_stem(PaperScenario::BoundedDuration, Reading::Defaults),
            "figures/fig07-bounded-duration-states"
        );
        assert_eq!(states_stem(PaperScenario::Baseline, Reading::OmegaOne), "figures/one/baseline-states");
        assert_eq!(
            flag_stem(PaperScenario::SufficientResting).unwrap(),
            "figures/fig10-sufficient-resting-anomaly-flag"
        );
        assert_eq!(flag_stem(PaperScenario::Baseline), None);
    }
}
