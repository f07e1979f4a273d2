//! Tables I and II: the paper's MSE of x_11 … x_41 beside ours, as CSV (one row per reading, scenario and state)
//! and in the paper's layout (per reading: an outcome row and a row per state, a paper and an ours column per
//! scenario). Both layouts show the same typed cells (`paper_mse_cell`, `our_mse_cell`).

use resilient_cases::{PaperScenario, PaperTable};
use resilient_text::number;
use resilient_text::table::{Cell, Style, Table, TableSpec};

use crate::claims::agrees;
use crate::evidence::Evidence;
use crate::prose::{capitalised, scenario_words};
use crate::reading::Reading;
use crate::run::{Outcome, PaperRun};

/// The paper's MSE of state `x_{i+1}1` of a scenario: as the paper prints it.
fn paper_mse_cell(paper: PaperScenario, i: usize) -> Cell {
    Cell::optional(paper.paper_mse().and_then(|mse| mse.get(i).copied()), Style::Paper)
}

/// Our MSE of state `x_{i+1}1`: the number in CSV; in Markdown the number, or `diverged at t = … s (MSE until
/// then: …)`.
fn our_mse_cell(run: &PaperRun, i: usize) -> Cell {
    let mse = run.mse()[i];
    let markdown = match run.outcome() {
        Outcome::Diverged { time, .. } => {
            format!("diverged at t = {} s (MSE until then: {})", number::short(time), number::paper(mse))
        }
        _ => number::paper(mse),
    };
    Cell::Rendered { csv: number::exact_or_empty(mse), markdown }
}

/// One row of the CSV: a state of one scenario's run under one reading.
struct StateRow<'a> {
    table: PaperTable,
    run: &'a PaperRun,
    /// The state `x_{i+1}1`.
    i: usize,
}

/// The CSV of a table: one row per reading, scenario and state.
pub fn mse_csv(evidence: &Evidence, table: PaperTable) -> String {
    let spec = TableSpec::new()
        .csv_column("table", |r: &StateRow| Cell::text(r.table.numeral()))
        .csv_column("reading", |r| Cell::text(r.run.reading.keyword()))
        .csv_column("scenario", |r| Cell::text(r.run.paper.short_name()))
        .csv_column("state", |r| Cell::Text(format!("x{}_1", r.i + 1)))
        .csv_column("paper_mse", |r| paper_mse_cell(r.run.paper, r.i))
        .csv_column("our_mse", |r| our_mse_cell(r.run, r.i))
        .csv_column("our_outcome", |r| {
            Cell::text(match r.run.outcome() {
                Outcome::Converged => "converged",
                Outcome::Bounded { .. } => "bounded",
                Outcome::Diverged { .. } => "diverged",
            })
        })
        .csv_column("diverged_at", |r| match r.run.outcome() {
            Outcome::Diverged { time, .. } => Cell::Number(time, Style::Exact),
            _ => Cell::Missing,
        })
        .csv_column("converged", |r| Cell::Flag(r.run.outcome() == Outcome::Converged))
        .csv_column("reproduces_within_10_percent", |r| {
            let paper = r.run.paper.paper_mse().map(|mse| mse[r.i]);
            Cell::Flag(r.run.outcome().is_bounded() && paper.is_some_and(|p| agrees(r.run.mse()[r.i], p)))
        });
    let mut rows = Vec::new();
    for &reading in &evidence.settings.readings {
        for paper in table.scenarios() {
            let Some(run) = evidence.run(paper, reading) else { continue };
            let states = run.mse().len().min(paper.paper_mse().map_or(0, |m| m.len()));
            rows.extend((0..states).map(|i| StateRow { table, run, i }));
        }
    }
    spec.to_csv(rows)
}

/// A row of the paper's layout.
#[derive(Clone, Copy)]
enum Line {
    /// How each run ended.
    Outcome,
    /// The MSE of state `x_{i+1}1`.
    State(usize),
}

/// A table under one reading in the paper's layout (empty when a run is missing).
pub fn mse_table(evidence: &Evidence, reading: Reading, table: PaperTable) -> Table {
    let runs: Vec<&PaperRun> = table.scenarios().iter().filter_map(|p| evidence.run(*p, reading)).collect();
    let mut spec = TableSpec::new().markdown_column("", |line: &Line| match line {
        Line::Outcome => Cell::text("outcome"),
        Line::State(i) => Cell::Text(format!("MSE x_{}1", i + 1)),
    });
    for paper in table.scenarios() {
        let name = capitalised(&scenario_words(paper));
        let run = evidence.run(paper, reading);
        spec = spec
            .markdown_column(format!("{name}: paper"), move |line| match line {
                Line::Outcome => paper.paper_outcome().map_or(Cell::Missing, Cell::text),
                Line::State(i) => paper_mse_cell(paper, *i),
            })
            .markdown_column(format!("{name}: ours"), move |line| match (line, run) {
                (Line::Outcome, Some(run)) => Cell::Text(run.outcome().short_text()),
                (Line::State(i), Some(run)) => our_mse_cell(run, *i),
                (_, None) => Cell::Missing,
            });
    }
    let states = table.scenarios()[0].paper_mse().map_or(0, |m| m.len());
    let lines: Vec<Line> = if runs.len() == table.scenarios().len() {
        std::iter::once(Line::Outcome).chain((0..states).map(Line::State)).collect()
    } else {
        Vec::new()
    };
    spec.to_table(lines)
}
