//! The report's section on the reading space (`resilient paper --explore`): how many of the 288 readings of the
//! open choices reproduce each claim of Section V, the best readings and what they get.

use std::collections::BTreeMap;

use resilient_experiments::readings::output::ranked;
use resilient_experiments::readings::{Claim, ReadingResult};
use resilient_text::number;

use crate::contents::{RenderedFigure, figure_block};
use crate::document::{Block, Document};
use crate::layout::READINGS_STEM;
use crate::paper::PaperReport;

/// The section, when the search ran.
pub fn section(doc: &mut Document, report: &PaperReport, figures: &BTreeMap<String, RenderedFigure>) {
    let Some(results) = &report.evidence.reading_space else { return };
    doc.push(Block::Heading(2, "Every reading of the open choices".into()));
    doc.push(Block::Paragraph(format!(
        "{} readings: Ω ∈ {{‖x‖₂, 1, ‖x‖₁}} × replay ∈ {{measurements, controller}} × robust law ∈ {{literal, sign, \
         smooth}} × σ ∈ {{0.25, 0.5, 1, 2}} × centres ∈ {{diagonal, grid}} × projection ∈ {{off, on}} (θ̄, λ̄ four \
         times the initial estimates), each run on the five scenarios with the paper's RK4 step. `readings/readings.csv` \
         has every reading with each scenario's outcome, divergence time, MSE and range of λ̂.",
        results.len()
    )));
    if let Some(figure) = figure_block(figures, READINGS_STEM) {
        doc.push(figure);
    }
    let counts: Vec<String> = Claim::ALL
        .iter()
        .map(|c| {
            let n = results.iter().filter(|r| r.claims.holds(*c)).count();
            format!("({}) {}: {n} of {}", c.letter(), c.text(), results.len())
        })
        .collect();
    doc.push(Block::Bullets(counts));
    let contrast = |claim: Claim| results.iter().filter(|r| r.claims.holds(claim)).count();
    let (durations, resting) = (contrast(Claim::DurationContrast), contrast(Claim::RestingContrast));
    doc.push(Block::Paragraph(match (durations, resting) {
        (0, 0) => "No reading reproduces either contrast of Section V — (d), bounded-duration converging while \
                   long-duration is not stable, or (g), insufficient resting escaping while sufficient resting stays \
                   bounded — so there is no reading under which to search the paper's 0.63/0.64 s and 5.5/5.8 s \
                   thresholds."
            .to_string(),
        _ => format!(
            "{durations} readings reproduce the duration contrast (d) and {resting} the resting contrast (g); \
             `resilient readings` lists them, and `resilient threshold … ` with their flags searches the \
             thresholds under them."
        ),
    }));
    let sorted = ranked(results);
    let best = sorted.first().map_or(0, |r| r.claims.count());
    let top: Vec<&&ReadingResult> = sorted.iter().filter(|r| r.claims.count() == best).collect();
    let mut items = Vec::new();
    for r in top.iter().take(5) {
        let held: Vec<String> =
            Claim::ALL.iter().filter(|c| r.claims.holds(**c)).map(|c| format!("({})", c.letter())).collect();
        let outcomes: Vec<String> = r
            .outcomes
            .iter()
            .map(|o| {
                let what = match o.diverged_at {
                    Some(t) => format!("diverged at {} s", number::short(t)),
                    None if o.converged => "converged".into(),
                    None => "bounded".into(),
                };
                format!("{} {what}", o.scenario.short_name())
            })
            .collect();
        items.push(format!("`{}`: holds {} — {}", r.reading.label(), held.join(", "), outcomes.join("; ")));
    }
    doc.push(Block::Paragraph(format!(
        "The best readings hold {best} of the 9 claims ({} readings do); the first {}:",
        top.len(),
        items.len()
    )));
    doc.push(Block::Bullets(items));
}
