//! The bounds of Theorems 1–2 as one table: as CSV one row per reading, scenario and window with every input and
//! constant; in Markdown one row per reading (the bounded-duration analysis) with the Lipschitz constants, w1–w3,
//! t_d*, ρ1, ρ2, κ, and t_r* after each duration of the paper's windows. A column both show is listed once.

use resilient_bounds::{Bound, BoundsReport, WindowReport};
use resilient_cases::{PaperScenario, PaperTable};
use resilient_text::number;
use resilient_text::table::{Cell, Style, Table, TableSpec};

use crate::evidence::Evidence;
use crate::reading::Reading;

/// One row: an analysis, and in CSV one of its windows (`h` 0-based).
struct BoundsRow<'a> {
    reading: Reading,
    paper: PaperScenario,
    bounds: &'a BoundsReport,
    window: Option<(usize, &'a WindowReport)>,
}

/// A bound: its value in seconds in CSV (empty beyond `f64`), `≈ 1.55 × 10^-6 s` in Markdown.
fn bound_cell(bound: &Bound) -> Cell {
    Cell::Rendered { csv: bound.value().map_or(String::new(), number::exact_or_empty), markdown: bound.cell() }
}

/// The durations t_d of the paper's windows, each with a scenario that has it: the schedule that holds in each
/// table first (0.63 s, then 0.64 s; 1.2 s, 1.85 s).
fn paper_durations() -> Vec<(PaperScenario, f64)> {
    let mut durations: Vec<(PaperScenario, f64)> = Vec::new();
    for table in PaperTable::ALL {
        for paper in table.scenarios().into_iter().rev() {
            for d in paper.window_durations() {
                if !durations.iter().any(|(_, e)| *e == d) {
                    durations.push((paper, d));
                }
            }
        }
    }
    durations
}

fn spec<'a>(evidence: &'a Evidence) -> TableSpec<'a, BoundsRow<'a>> {
    let number = |value: f64| Cell::Number(value, Style::Short);
    let window = |r: &BoundsRow, cell: &dyn Fn(usize, &WindowReport) -> Cell| {
        r.window.map_or(Cell::Missing, |(h, w)| cell(h, w))
    };
    let mut spec = TableSpec::new()
        .column("reading", "reading", |r: &BoundsRow| Cell::Keyword(r.reading.keyword().into()))
        .csv_column("scenario", |r| Cell::text(r.paper.short_name()))
        .csv_column("h", move |r| window(r, &|h, _| Cell::from(h + 1)))
        .csv_column("t_h", move |r| window(r, &|_, w| number(w.start)))
        .csv_column("t_d", move |r| window(r, &|_, w| number(w.duration)))
        .csv_column("t_r", move |r| window(r, &|_, w| Cell::optional(w.resting_time, Style::Short)))
        .csv_column("gamma", move |r| number(r.bounds.inputs.gain))
        .csv_column("c_m", move |r| number(r.bounds.inputs.c_max))
        .csv_column("b_m", move |r| number(r.bounds.inputs.b_max))
        .column("L_alpha", "L_α", move |r| number(r.bounds.inputs.lipschitz.alpha))
        .column("L_beta", "L_β", move |r| number(r.bounds.inputs.lipschitz.beta))
        .column("L_pi", "L_π", move |r| number(r.bounds.inputs.lipschitz.pi))
        .column("L_Omega", "L_Ω", move |r| number(r.bounds.inputs.lipschitz.omega))
        .csv_column("theta_bar", move |r| number(r.bounds.inputs.theta_bar))
        .csv_column("lambda_bar", move |r| number(r.bounds.inputs.lambda_bar))
        .column("w1", "w1", move |r| number(r.bounds.duration.w1))
        .column("w2", "w2", move |r| number(r.bounds.duration.w2))
        .column("w3", "w3", move |r| number(r.bounds.duration.w3))
        .column("t_d_bound", "t_d* (eq. 20)", |r| bound_cell(&r.bounds.duration.t_d_bound))
        .csv_column("t_d_bound_log10", |r| Cell::optional(r.bounds.duration.t_d_bound.log10(), Style::Exact))
        .csv_column("t_d_holds", move |r| window(r, &|_, w| Cell::optional_flag(w.duration_holds)))
        .column("rho1", "ρ1", move |r| number(r.bounds.resting.rho1))
        .column("rho2", "ρ2", move |r| number(r.bounds.resting.rho2))
        .column("kappa", "κ", move |r| number(r.bounds.resting.kappa))
        .csv_column("t_r_bound", move |r| window(r, &|_, w| bound_cell(&w.required_resting_time)))
        .csv_column("t_r_bound_log10", move |r| {
            window(r, &|_, w| Cell::optional(w.required_resting_time.log10(), Style::Exact))
        })
        .csv_column("t_r_holds", move |r| window(r, &|_, w| Cell::optional_flag(w.resting_holds)));
    for (paper, d) in paper_durations() {
        spec = spec.markdown_column(format!("t_r* at t_d = {} s", number::short(d)), move |r: &BoundsRow| {
            evidence
                .bounds_of(paper, r.reading)
                .and_then(|b| b.windows.iter().find(|w| (w.duration - d).abs() < 1e-9))
                .map_or(Cell::Missing, |w| bound_cell(&w.required_resting_time))
        });
    }
    spec
}

/// The bounds as CSV: one row per reading, analysed scenario and window.
pub fn bounds_csv(evidence: &Evidence) -> String {
    let rows = evidence.bounds.iter().filter_map(|entry| entry.report.as_ref().ok().map(|b| (entry, b))).flat_map(
        |(entry, bounds)| {
            bounds.windows.iter().enumerate().map(move |(h, w)| BoundsRow {
                reading: entry.reading,
                paper: entry.paper,
                bounds,
                window: Some((h, w)),
            })
        },
    );
    spec(evidence).to_csv(rows)
}

/// The bounds in Markdown: one row per reading, the analysis of the bounded-duration schedule.
pub fn bounds_table(evidence: &Evidence) -> Table {
    let paper = PaperScenario::BoundedDuration;
    let rows = evidence.settings.readings.iter().filter_map(|&reading| {
        evidence.bounds_of(paper, reading).map(|bounds| BoundsRow { reading, paper, bounds, window: None })
    });
    spec(evidence).to_table(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_durations_are_those_of_the_paper_windows() {
        let durations: Vec<f64> = paper_durations().iter().map(|(_, d)| *d).collect();
        assert_eq!(durations, [0.63, 0.64, 1.2, 1.85]);
    }
}
