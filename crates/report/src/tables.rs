//! The report's tables, each described once as a [`TableSpec`] of typed cells and rendered to CSV and Markdown
//! from it: Tables I–II ([`mse`]), the bounds ([`bounds`]) and the thresholds ([`thresholds`]), as files in
//! `tables/`; the verdicts at a glance, the runs and the readings in the report itself.

pub mod bounds;
pub mod bounds_variants;
pub mod mse;
pub mod thresholds;

use resilient_cases::PaperTable;
use resilient_text::table::{Cell, Table, TableSpec};

use crate::claims::Claim;
use crate::document::{Block, Document};
use crate::evidence::Evidence;
use crate::paper::PaperReport;
use crate::prose::verdict_cell;
use crate::reading::Reading;
use crate::run::PaperRun;
use crate::section_v::first_states;

/// Every claim with our verdict under the defaults and across the readings.
pub fn glance_table(report: &PaperReport) -> Table {
    TableSpec::new()
        .markdown_column("claim of the paper", |c: &&Claim| Cell::Text(c.statement.clone()))
        .markdown_column("where", |c| Cell::Text(c.source.clone()))
        .markdown_column("the paper", |c| Cell::Text(c.paper.clone()))
        .markdown_column("ours (defaults)", |c| Cell::Text(c.defaults().evidence.clone()))
        .markdown_column("verdict (defaults)", |c| Cell::Text(verdict_cell(c.defaults().verdict)))
        .markdown_column("across readings", |c| Cell::Text(c.across_readings()))
        .to_table(&report.claims)
}

/// Every run: its outcome, its MSE, its files and the command that repeats it.
pub fn runs_table(evidence: &Evidence) -> Table {
    TableSpec::new()
        .markdown_column("reading", |r: &&PaperRun| Cell::Keyword(r.reading.keyword().into()))
        .markdown_column("scenario", |r| Cell::text(r.paper.short_name()))
        .markdown_column("outcome", |r| Cell::Text(r.outcome().short_text()))
        .markdown_column(format!("MSE {}", first_states(" … ")), |r| {
            let mse = resilient_text::number::paper_list(r.mse());
            Cell::Text(if r.outcome().is_bounded() { mse } else { format!("{mse} (until the divergence)") })
        })
        .markdown_column("files", |r| {
            let dir = r.directory();
            Cell::Text(format!("[{dir}/]({dir}/summary.json)"))
        })
        .markdown_column("repeat with", |r| Cell::Keyword(r.command.clone()))
        .to_table(&evidence.runs)
}

/// The readings: what each means and its flags of `resilient simulate`.
pub fn readings_table(readings: &[Reading]) -> Table {
    TableSpec::new()
        .markdown_column("reading", |r: &&Reading| Cell::Keyword(r.keyword().into()))
        .markdown_column("what it means", |r| Cell::text(r.describe()))
        .markdown_column("flags of `resilient simulate`", |r| {
            let flags = r.flags().join(" ");
            if flags.is_empty() { Cell::text("(none)") } else { Cell::Keyword(flags) }
        })
        .to_table(readings)
}

/// `tables/tables.md`: Tables I–II under every reading, the bounds and the thresholds.
pub fn tables_document(evidence: &Evidence) -> Document {
    let numerals: Vec<&str> = PaperTable::ALL.iter().map(|t| t.numeral()).collect();
    let mut doc = Document {
        title: format!("Tables {}, the bounds and the thresholds, as produced", numerals.join(" and ")),
        blocks: vec![],
    };
    for &r in &evidence.settings.readings {
        for table in PaperTable::ALL {
            doc.push(Block::Heading(
                2,
                format!("Table {}, reading `{}` ({})", table.numeral(), r.keyword(), r.label()),
            ));
            doc.push(Block::Table(mse::mse_table(evidence, r, table)));
        }
    }
    doc.push(Block::Heading(2, "Bounds".into()));
    doc.push(Block::Table(bounds::bounds_table(evidence)));
    if evidence.settings.thresholds.is_some() {
        doc.push(Block::Heading(2, "Thresholds".into()));
        doc.push(Block::Table(thresholds::thresholds_table(evidence, &evidence.settings.readings)));
    }
    doc
}
