//! What `report.md` and `report.html` say, section by section, as one [`Document`]: the provenance and setting, the
//! verdict at a glance and why our runs differ, the readings, the figures, Tables I–II, the claims one by one, the
//! bounds, the thresholds, the files and how to reproduce them.

use std::collections::BTreeMap;

use resilient_bounds::Variant;
use resilient_cases::{PaperScenario, PaperTable};
use resilient_experiments::ScheduleParameter;
use resilient_simulation::SimulationSettings;
use resilient_text::number;

use crate::discussion::discussion;
use crate::document::{Block, Document};
use crate::evidence::Timing;
use crate::layout::{VERDICTS_STEM, flag_stem, states_stem};
use crate::paper::PaperReport;
use crate::prose::{
    constants_paragraph, failing_assumptions, integrator_text, scenario_words, setting_paragraph, verdict_cell,
};
use crate::provenance::{git_commit, timings_text};
use crate::reading::Reading;
use crate::section_v::first_states;
use crate::tables::bounds::bounds_table;
use crate::tables::bounds_variants::{duration_ratio_text, variants_table};
use crate::tables::mse::mse_table;
use crate::tables::thresholds::thresholds_table;
use crate::tables::{glance_table, readings_table, runs_table};
use crate::thresholds::{THRESHOLD_SEARCHES, method_text};

/// A figure as drawn: its alt text, caption and PNG.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderedFigure {
    /// Its title, for readers who cannot see it.
    pub alt: String,
    /// Its caption.
    pub caption: String,
    /// The PNG bytes.
    pub png: Vec<u8>,
}

/// The figure drawn under `stem` as a block of the report (its PNG inline, its SVG linked), when it was drawn.
pub fn figure_block(figures: &BTreeMap<String, RenderedFigure>, stem: &str) -> Option<Block> {
    figures.get(stem).map(|f| Block::Figure {
        alt: f.alt.clone(),
        path: format!("{stem}.png"),
        svg: format!("{stem}.svg"),
        caption: f.caption.clone(),
        png: f.png.clone(),
    })
}

/// The report as one document, with the stages' wall times, the figures drawn (by stem) and the total wall time in
/// seconds.
pub fn document(
    report: &PaperReport,
    timings: &[Timing],
    figures: &BTreeMap<String, RenderedFigure>,
    total: f64,
) -> Document {
    let mut doc = Document {
        title: "The paper, reproduced: Section V of \"Resilient distributed control for uncertain nonlinear \
                interconnected systems under network anomaly\""
            .into(),
        blocks: Vec::new(),
    };
    opening(&mut doc, report, timings, total);
    verdicts(&mut doc, report, figures);
    figures_section(&mut doc, report, figures);
    tables_section(&mut doc, report);
    claims_section(&mut doc, report);
    crate::reading_space::section(&mut doc, report, figures);
    bounds_section(&mut doc, report);
    thresholds_section(&mut doc, report);
    files_section(&mut doc, report);
    doc
}

/// `Tables I–II`.
fn paper_tables() -> String {
    let numerals: Vec<&str> = PaperTable::ALL.iter().map(|t| t.numeral()).collect();
    format!("Tables {}", numerals.join("–"))
}

/// The anomaly scenarios in the paper's order, then the baseline.
fn figure_order() -> impl Iterator<Item = PaperScenario> {
    PaperScenario::ALL.into_iter().filter(|p| p.figures().is_some()).chain([PaperScenario::Baseline])
}

/// Who wrote the report and how long it took, the setting, and whether the runs were shortened.
fn opening(doc: &mut Document, report: &PaperReport, timings: &[Timing], total: f64) {
    let evidence = &report.evidence;
    let settings = &evidence.settings;
    let baseline = evidence.run(PaperScenario::Baseline, Reading::Defaults);
    let integrator = baseline.map(|r| integrator_text(&r.summary)).unwrap_or_default();
    let simulation = baseline.map_or_else(SimulationSettings::default, |r| r.scenario.settings().clone());
    doc.push(Block::Paragraph(format!(
        "Written by `{}` (resilient {}, commit `{}`). {} Every number below comes from the runs in this directory \
         ([files](#files)); the paper's numbers are those of its {} (docs/model.md §8).",
        settings.command,
        env!("CARGO_PKG_VERSION"),
        git_commit(),
        timings_text(timings, total, evidence.threads),
        paper_tables()
    )));
    doc.push(Block::Paragraph(setting_paragraph(&integrator, &simulation)));
    if settings.is_shortened() {
        doc.push(Block::Paragraph(format!(
            "**This is a shortened run** ({}): its numbers do not stand for the paper's {} s case study. Run \
             `resilient paper` without these flags for the real report.",
            settings.simulate_flags().join(" "),
            number::short(PaperScenario::Baseline.scenario().settings().horizon)
        )));
    }
}

/// The verdict at a glance, why our runs differ, and the readings.
fn verdicts(doc: &mut Document, report: &PaperReport, figures: &BTreeMap<String, RenderedFigure>) {
    doc.push(Block::Heading(2, "Verdict at a glance".into()));
    if let Some(figure) = figure_block(figures, VERDICTS_STEM) {
        doc.push(figure);
    }
    if let Some(paragraph) = robust_law_headline(report) {
        doc.push(Block::Paragraph(paragraph));
    }
    doc.push(Block::Table(glance_table(report)));
    let discussion = discussion(&report.evidence);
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
    doc.push(Block::Table(readings_table(&report.evidence.settings.readings)));
}

/// Which verdicts depend on the robust law: the claims that reproduce under the literal law (the defaults) against
/// those under the sign law, when both readings ran.
fn robust_law_headline(report: &PaperReport) -> Option<String> {
    use crate::claims::Verdict;
    if !report.evidence.settings.readings.contains(&Reading::SignLaw) {
        return None;
    }
    let holds = |reading: Reading| {
        report.claims.iter().filter(|c| c.check(reading).is_some_and(|k| k.verdict == Verdict::Reproduces)).count()
    };
    let changed: Vec<String> = report
        .claims
        .iter()
        .filter(|c| {
            let (literal, sign) = (c.check(Reading::Defaults), c.check(Reading::SignLaw));
            literal.zip(sign).is_some_and(|(a, b)| a.verdict != b.verdict)
        })
        .map(|c| {
            format!("“{}” ({} → {})", c.statement, verdict_of(c, Reading::Defaults), verdict_of(c, Reading::SignLaw))
        })
        .collect();
    let total = report.claims.len();
    let mut text = format!(
        "**The robust law decides part of this verdict.** Eq. 13 and 17 print the robust term without sgn(z_in) (the \
         `literal` law of the defaults); the design they build on has it (`sign`, the fifth reading; docs/model.md \
         §3). {} of {total} claims reproduce under the literal law, {} under the sign law.",
        holds(Reading::Defaults),
        holds(Reading::SignLaw)
    );
    if changed.is_empty() {
        text.push_str(" No claim's verdict changes with the law.");
    } else {
        text.push_str(&format!(" The verdicts that change with it: {}.", changed.join("; ")));
    }
    Some(text)
}

fn verdict_of(claim: &crate::claims::Claim, reading: Reading) -> &'static str {
    claim.check(reading).map_or("not run", |c| c.verdict.text())
}

/// The paper's figures from our runs under the defaults, then the other readings' folded.
fn figures_section(doc: &mut Document, report: &PaperReport, figures: &BTreeMap<String, RenderedFigure>) {
    let numbers: Vec<u8> = PaperScenario::ALL
        .iter()
        .filter_map(|p| p.figures())
        .flat_map(|f| [f.anomaly_flag.number, f.states.number])
        .collect();
    let (first, last) = (numbers.iter().min().copied().unwrap_or(0), numbers.iter().max().copied().unwrap_or(0));
    doc.push(Block::Heading(2, "Figures (defaults)".into()));
    doc.push(Block::Paragraph(format!(
        "Our runs drawn as the paper's Figs. {first}–{last}, plus the baseline (Fig. B). Anomaly windows are shaded \
         by kind; a run that diverged ends at a red line, the rest of its time axis is grey, and its y axes are \
         clipped so the final escape does not flatten the rest (triangles mark where a curve leaves the plot)."
    )));
    let figure_block = |stem: &str| figure_block(figures, stem);
    for p in figure_order() {
        let heading = match p.figures() {
            Some(f) => format!("Figs. {}–{}: {}", f.anomaly_flag.number, f.states.number, scenario_words(p)),
            None => "Fig. B: baseline (no anomaly)".into(),
        };
        doc.push(Block::Heading(3, heading));
        if let Some(stem) = flag_stem(p)
            && let Some(block) = figure_block(&stem)
        {
            doc.push(block);
        }
        if let Some(block) = figure_block(&states_stem(p, Reading::Defaults)) {
            doc.push(block);
        }
    }
    let others: Vec<Reading> = report.evidence.settings.readings.iter().copied().skip(1).collect();
    if !others.is_empty() {
        let mut blocks = Vec::new();
        for &r in &others {
            blocks.push(Block::Heading(3, format!("Reading `{}`: {}", r.keyword(), r.label())));
            blocks.extend(figure_order().filter_map(|p| figure_block(&states_stem(p, r))));
        }
        doc.push(Block::Folded("Figures under the other readings".into(), blocks));
    }
}

/// Tables I–II under every reading.
fn tables_section(doc: &mut Document, report: &PaperReport) {
    for (k, table) in PaperTable::ALL.into_iter().enumerate() {
        doc.push(Block::Heading(2, format!("Table {}: {}", table.numeral(), table.subject())));
        if k == 0 {
            doc.push(Block::Paragraph(format!(
                "The paper's MSE of {} beside ours; for a run that diverged, the time, and the MSE over the time \
                 before it (not comparable with an MSE over the whole horizon).",
                first_states(" … ")
            )));
        }
        for &r in &report.evidence.settings.readings {
            doc.push(Block::Heading(4, format!("Reading `{}` ({})", r.keyword(), r.label())));
            doc.push(Block::Table(mse_table(&report.evidence, r, table)));
        }
    }
}

/// Each claim with its check under every reading.
fn claims_section(doc: &mut Document, report: &PaperReport) {
    doc.push(Block::Heading(2, "Claim by claim".into()));
    for (k, claim) in report.claims.iter().enumerate() {
        doc.push(Block::Heading(3, format!("{}. {}", k + 1, claim.statement)));
        let mut items = vec![format!("Where: {}. The paper: {}.", claim.source, claim.paper)];
        for c in &claim.checks {
            items.push(format!("`{}`: {} — {}", c.reading.keyword(), verdict_cell(c.verdict), c.evidence));
        }
        doc.push(Block::Bullets(items));
    }
}

/// The bounds of Theorems 1–2: the shared constants, the table, the assumptions that fail.
fn bounds_section(doc: &mut Document, report: &PaperReport) {
    let evidence = &report.evidence;
    doc.push(Block::Heading(2, "Resilience bounds (Theorems 1–2)".into()));
    if let Some(b) = evidence.bounds_of(PaperScenario::BoundedDuration, Reading::Defaults) {
        doc.push(Block::Paragraph(constants_paragraph(b)));
    }
    doc.push(Block::Paragraph(
        "Theorem 1 (eq. 20–21) bounds each anomaly's duration by t_d*; Theorem 2 (eq. 91–92) asks each resting time \
         to be at least t_r*(t_d,h), which grows like e^{2ρ1 t_d,h}. Values beyond f64 are computed in log space."
            .into(),
    ));
    doc.push(Block::Table(bounds_table(evidence)));
    let paper = PaperScenario::BoundedDuration;
    if let Some(b) = evidence.bounds_of(paper, Reading::Defaults)
        && !b.variants.is_empty()
    {
        let empirical =
            evidence.threshold_of(paper, ScheduleParameter::Duration, Reading::Defaults).and_then(|t| t.empirical());
        doc.push(Block::Paragraph(format!(
            "The variants side by side ({paper} schedule, defaults; derived in docs/bounds.md): `paper` as printed, \
             `topology` with D_β from the neighbour graph in place of M L_β, `attacked` with D_β over the attacked \
             channels only (its rows above the windows read the union of every window's channels). A ratio of the \
             empirical threshold to t_d* is a conservativeness only where every checked assumption of Theorem 1 \
             holds; elsewhere it is the formula's value, not a guarantee."
        )));
        doc.push(Block::Table(variants_table(b, empirical)));
    }
    let failing = failing_assumptions(evidence);
    if !failing.is_empty() {
        doc.push(Block::Paragraph(
            "Assumptions of the theorems that fail in these runs (`resilient bounds` gives the details):".into(),
        ));
        doc.push(Block::Bullets(failing));
    }
}

/// The threshold searches beside the theorems' bounds, and their ratio under the defaults.
fn thresholds_section(doc: &mut Document, report: &PaperReport) {
    let evidence = &report.evidence;
    doc.push(Block::Heading(2, "Empirical thresholds beside the bounds".into()));
    let Some(search) = evidence.settings.thresholds else {
        doc.push(Block::Paragraph("The threshold searches were skipped (`--no-thresholds`).".into()));
        return;
    };
    doc.push(Block::Paragraph(format!(
        "Bracketing (a scan of {} points, run in parallel) and bisection to {} s, as `resilient threshold \
         --bracket {}` does. {} \
         The ratio: empirical / bound for durations (how much longer than t_d* an anomaly may last), bound / \
         empirical for resting times (how much longer than needed t_r* makes the system rest). It measures the \
         bound's conservativeness only where every assumption of its theorem holds; where one fails (the bounds \
         section lists them) it is the formula's value, not a guarantee.",
        search.points,
        number::short(search.tolerance),
        search.method.keyword(),
        method_text(search.method, &evidence.thresholds)
    )));
    let purposes: Vec<String> = THRESHOLD_SEARCHES
        .iter()
        .map(|s| format!("{} — {}: {}", s.paper.short_name(), s.parameter.keyword(), s.purpose()))
        .collect();
    doc.push(Block::Bullets(purposes));
    doc.push(Block::Table(thresholds_table(evidence, &evidence.settings.readings)));
    let d = Reading::Defaults;
    let (duration_schedule, resting_schedule) = (PaperScenario::BoundedDuration, PaperScenario::SufficientResting);
    if let (Some(t), Some(b)) = (
        evidence.threshold_of(duration_schedule, ScheduleParameter::Duration, d),
        evidence.bounds_of(duration_schedule, d),
    ) && let (Some(th), Some(log)) = (t.empirical(), b.duration.t_d_bound.log10())
        && let Some(paper_variant) = b.variants.iter().find(|v| v.variant == Variant::Paper)
        && let Some(ratio) = duration_ratio_text(b, paper_variant, Some(th))
    {
        let first_window = resting_schedule.windows().first().map_or(0.0, |w| w.duration);
        doc.push(Block::Paragraph(format!(
            "Under the defaults Theorem 1 as printed admits anomalies of {} s; the {duration_schedule} schedule \
             survives {} s; empirical / t_d*: {ratio}. After the first {} s window of the resting-time \
             schedule Theorem 2 asks for {} of rest, while {}.",
            number::paper(10f64.powf(log)),
            number::short(th),
            number::short(first_window),
            evidence
                .bounds_of(resting_schedule, d)
                .and_then(|b| b.windows.first().map(|w| w.required_resting_time.equation("t_r*")))
                .unwrap_or_else(|| "–".into()),
            evidence.threshold_of(resting_schedule, ScheduleParameter::Resting, d).map_or(
                "the resting-time search did not run".into(),
                |t| format!("the resting-time search finds {}", t.threshold_text())
            )
        )));
    }
}

/// What the directory holds, every run with its files, and the commands that reproduce it.
fn files_section(doc: &mut Document, report: &PaperReport) {
    doc.push(Block::Heading(2, "Files".into()));
    doc.push(Block::Paragraph(
        "Every run's trajectory (`trajectory.csv`), summary (`summary.json`) and manifest; the tables as CSV \
         (`tables/`); the full bounds analyses (`bounds/*.json`, fields named as in the paper) and threshold searches \
         (`thresholds/*.json`, every scanned and bisected run); the figures as SVG and PNG (`figures/`); everything \
         in one file (`report.json`); and `manifest.json` (version, commit, command, settings, every output). \
         `resilient plot runs/default/bounded-duration` redraws a run's figures."
            .into(),
    ));
    doc.push(Block::Table(runs_table(&report.evidence)));
    doc.push(Block::Heading(2, "Reproduce".into()));
    let flags = report.evidence.settings.simulate_flags().iter().map(|f| format!(" {f}")).collect::<String>();
    doc.push(Block::Code(format!(
        "cargo run --release -- paper{flags}\n\
         cargo run --release -- simulate paper:bounded-duration --out run\n\
         cargo run --release -- plot run\n\
         cargo run --release -- bounds paper:bounded-duration\n\
         cargo run --release -- threshold paper:bounded-duration --vary duration"
    )));
}
