//! The threshold searches as one table: as CSV one row per search made, with its range, outcome, bound and ratio;
//! in Markdown one row per search of the report, with the threshold, the theorem's bound and their ratio in
//! words. A column both show is listed once.

use resilient_experiments::{ScheduleParameter, Target, ThresholdOutcome};
use resilient_text::table::{Cell, Style, Table, TableSpec};

use crate::evidence::Evidence;
use crate::reading::Reading;
use crate::thresholds::{THRESHOLD_SEARCHES, ThresholdEntry};

fn spec<'a>() -> TableSpec<'a, &'a ThresholdEntry> {
    let number = |value: f64| Cell::Number(value, Style::Exact);
    // The CSV columns of the outcome: `found` with both ends, `never_fails` up to, `fails_everywhere` at.
    let outcome = |e: &ThresholdEntry| e.report.as_ref().ok().map(|r| r.search.outcome);
    TableSpec::new()
        .column("reading", "reading", |e: &&ThresholdEntry| Cell::Keyword(e.reading.keyword().into()))
        .csv_column("scenario", |e| Cell::text(e.spec.paper.short_name()))
        .csv_column("parameter", |e| Cell::text(e.spec.parameter.keyword()))
        .csv_column("target", |e| match e.spec.target {
            Target::All => Cell::text("all"),
            Target::Window(k) => Cell::from(k),
        })
        .markdown_column("search", |e| {
            Cell::Text(format!("{}: {}", e.spec.paper.short_name(), e.spec.parameter.describe(e.spec.target)))
        })
        .csv_column("low", move |e| e.report.as_ref().map_or(Cell::Missing, |r| number(r.range.low)))
        .csv_column("high", move |e| e.report.as_ref().map_or(Cell::Missing, |r| number(r.range.high)))
        .csv_column("outcome", move |e| match outcome(e) {
            Some(ThresholdOutcome::Found { .. }) => Cell::text("found"),
            Some(ThresholdOutcome::NeverFails { .. }) => Cell::text("never_fails"),
            Some(ThresholdOutcome::FailsEverywhere { .. }) => Cell::text("fails_everywhere"),
            None => Cell::Missing,
        })
        .csv_column("converges", move |e| match outcome(e) {
            Some(ThresholdOutcome::Found { converges, .. }) => number(converges),
            Some(ThresholdOutcome::NeverFails { up_to }) => number(up_to),
            _ => Cell::Missing,
        })
        .csv_column("fails", move |e| match outcome(e) {
            Some(ThresholdOutcome::Found { fails, .. }) => number(fails),
            Some(ThresholdOutcome::FailsEverywhere { at }) => number(at),
            _ => Cell::Missing,
        })
        .markdown_column("empirical threshold", |e| Cell::Text(e.threshold_text()))
        .markdown_column("theorem bound", |e| match (&e.bound, &e.bound_note) {
            (Some(b), _) => Cell::Text(b.to_string()),
            (None, Some(note)) => Cell::Text(format!("– ({note})")),
            (None, None) => Cell::Missing,
        })
        .markdown_column("ratio to the bound", |e| {
            let what = match e.spec.parameter {
                ScheduleParameter::Resting => "bound / empirical",
                _ => "empirical / bound",
            };
            let ratio = e.ratio_text();
            let has_ratio =
                e.report.as_ref().is_ok_and(|r| r.comparison.as_ref().is_some_and(|c| c.ratio_log10.is_some()));
            Cell::Text(if has_ratio { format!("{ratio} ({what})") } else { ratio })
        })
        .column("runs", "runs", |e| Cell::from(e.report.as_ref().map_or(0, |r| r.runs)))
        .csv_column("tolerance", move |e| e.report.as_ref().map_or(Cell::Missing, |r| number(r.tolerance)))
        .csv_column("bound", |e| e.bound.as_ref().map_or(Cell::Missing, |b| Cell::text(b.theorem.symbol())))
        .csv_column("bound_seconds", |e| Cell::optional(e.bound.as_ref().and_then(|b| b.seconds.value()), Style::Exact))
        .csv_column("bound_log10", |e| Cell::optional(e.bound.as_ref().map(|b| b.log10()), Style::Exact))
        .csv_column("relation", |e| {
            let comparison = e.report.as_ref().ok().and_then(|r| r.comparison.as_ref());
            comparison.map_or(Cell::Missing, |c| Cell::Text(c.relation.to_string()))
        })
        .csv_column("ratio_log10", |e| {
            let comparison = e.report.as_ref().ok().and_then(|r| r.comparison.as_ref());
            Cell::optional(comparison.and_then(|c| c.ratio_log10), Style::Exact)
        })
        .column("wall_seconds", "time", |e| e.report.as_ref().map_or(Cell::Missing, |r| Cell::Seconds(r.wall_seconds)))
}

/// The searches made, as CSV (a search that could not be made has no row).
pub fn thresholds_csv(evidence: &Evidence) -> String {
    spec().to_csv(evidence.thresholds.iter().filter(|e| e.report.is_ok()))
}

/// The searches of the report under `readings`, in Markdown.
pub fn thresholds_table(evidence: &Evidence, readings: &[Reading]) -> Table {
    let rows = readings.iter().flat_map(|&reading| {
        THRESHOLD_SEARCHES.iter().filter_map(move |spec| evidence.threshold_of(spec.paper, spec.parameter, reading))
    });
    spec().to_table(rows)
}
