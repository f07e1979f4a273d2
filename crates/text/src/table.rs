//! Tables described once: a [`TableSpec`] lists the columns — a header and how a row's value reads as a typed
//! [`Cell`] — and renders the same rows as CSV ([`TableSpec::to_csv`], quoted where a cell needs it) and as a
//! [`Table`] of text cells for Markdown and HTML ([`TableSpec::to_table`], [`Table::to_markdown`]).
//!
//! A column may belong to both renderings (the CSV header `L_alpha` and the Markdown header `L_α` of one value), to
//! the CSV only (machine-readable detail) or to the Markdown only (a value in words); the order of the columns is the
//! order of the list in both.
//!
//! ```
//! use resilient_text::table::{Cell, Style, TableSpec};
//!
//! let spec = TableSpec::new()
//!     .column("state", "state", |&(i, _): &(usize, f64)| Cell::Keyword(format!("x{i}_1")))
//!     .column("mse", "MSE", |&(_, mse)| Cell::Number(mse, Style::Paper))
//!     .csv_column("converged", |&(_, mse)| Cell::Flag(mse < 1.0));
//! let rows = [(1, 0.92), (4, 7.31e164)];
//! assert_eq!(spec.to_csv(rows), "state,mse,converged\nx1_1,0.92,true\nx4_1,7.31e164,false\n");
//! assert_eq!(
//!     spec.to_table(rows).to_markdown(),
//!     "| state | MSE |\n|---|---|\n| `x1_1` | 0.92 |\n| `x4_1` | 7.31 × 10^164 |\n"
//! );
//! ```

use crate::{duration, number};

/// How a number reads in a table for people (Markdown, HTML); CSV always holds [`number::exact`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// [`number::exact`]: as in CSV.
    Exact,
    /// [`number::short`]: 4 significant digits (`3.2e-4`).
    Short,
    /// [`number::paper`]: as the paper prints numbers (`7.31 × 10^164`).
    Paper,
}

impl Style {
    /// `value` in this style.
    pub fn format(self, value: f64) -> String {
        match self {
            Style::Exact => number::exact(value),
            Style::Short => number::short(value),
            Style::Paper => number::paper(value),
        }
    }
}

/// What a table shows for a value that is missing, in the Markdown rendering (CSV leaves the cell empty).
pub const MISSING: &str = "–";

/// One cell of a table, typed: how it reads in CSV and how in Markdown follow from its kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// No value: empty in CSV, [`MISSING`] in Markdown.
    Missing,
    /// Text, the same in both (Markdown may hold inline markup).
    Text(String),
    /// A name or keyword: as is in CSV, as code in Markdown (`` `default` ``).
    Keyword(String),
    /// A number: [`number::exact`] in CSV, the style in Markdown; a non-finite value is missing.
    Number(f64, Style),
    /// A count or an index.
    Integer(u64),
    /// `true` or `false`.
    Flag(bool),
    /// A wall time in seconds: [`number::exact`] in CSV, [`duration::elapsed`] in Markdown (`40 ms`).
    Seconds(f64),
    /// A value whose two renderings its own type defines (a bound: its value in seconds in CSV, `≈ 1.55 × 10^-6 s`
    /// in Markdown).
    Rendered {
        /// The CSV cell.
        csv: String,
        /// The Markdown cell.
        markdown: String,
    },
}

impl Cell {
    /// A number, or [`Cell::Missing`] for `None`.
    pub fn optional(value: Option<f64>, style: Style) -> Self {
        value.map_or(Cell::Missing, |v| Cell::Number(v, style))
    }

    /// A flag, or [`Cell::Missing`] for `None`.
    pub fn optional_flag(value: Option<bool>) -> Self {
        value.map_or(Cell::Missing, Cell::Flag)
    }

    /// Text, the same in both renderings.
    pub fn text(text: impl Into<String>) -> Self {
        Cell::Text(text.into())
    }

    /// The cell as CSV holds it (before quoting).
    pub fn csv(&self) -> String {
        match self {
            Cell::Missing => String::new(),
            Cell::Text(text) | Cell::Keyword(text) => text.clone(),
            Cell::Number(value, _) | Cell::Seconds(value) => number::exact_or_empty(*value),
            Cell::Integer(n) => n.to_string(),
            Cell::Flag(flag) => flag.to_string(),
            Cell::Rendered { csv, .. } => csv.clone(),
        }
    }

    /// The cell as a Markdown table shows it.
    pub fn markdown(&self) -> String {
        match self {
            Cell::Missing => MISSING.into(),
            Cell::Text(text) => text.clone(),
            Cell::Keyword(text) => format!("`{text}`"),
            Cell::Number(value, _) | Cell::Seconds(value) if !value.is_finite() => MISSING.into(),
            Cell::Number(value, style) => style.format(*value),
            Cell::Integer(n) => n.to_string(),
            Cell::Flag(flag) => flag.to_string(),
            Cell::Seconds(value) => duration::elapsed(*value),
            Cell::Rendered { markdown, .. } => markdown.clone(),
        }
    }
}

impl From<usize> for Cell {
    fn from(n: usize) -> Self {
        Cell::Integer(n as u64)
    }
}

/// One column: its headers in the renderings it belongs to, and its cell of a row.
struct Column<'a, R> {
    csv: Option<String>,
    markdown: Option<String>,
    cell: Box<dyn Fn(&R) -> Cell + 'a>,
}

/// A table described once: its columns, in order, each with its headers and the cell of a row `R`.
pub struct TableSpec<'a, R> {
    columns: Vec<Column<'a, R>>,
}

impl<R> Default for TableSpec<'_, R> {
    fn default() -> Self {
        Self { columns: Vec::new() }
    }
}

impl<R> std::fmt::Debug for TableSpec<'_, R> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let headers: Vec<(&Option<String>, &Option<String>)> =
            self.columns.iter().map(|c| (&c.csv, &c.markdown)).collect();
        f.debug_struct("TableSpec").field("columns", &headers).finish()
    }
}

impl<'a, R> TableSpec<'a, R> {
    /// A table without columns.
    pub fn new() -> Self {
        Self::default()
    }

    fn with(mut self, csv: Option<String>, markdown: Option<String>, cell: impl Fn(&R) -> Cell + 'a) -> Self {
        self.columns.push(Column { csv, markdown, cell: Box::new(cell) });
        self
    }

    /// Appends a column of both renderings: `csv` heads it in CSV, `markdown` in Markdown.
    pub fn column(self, csv: &str, markdown: impl Into<String>, cell: impl Fn(&R) -> Cell + 'a) -> Self {
        self.with(Some(csv.into()), Some(markdown.into()), cell)
    }

    /// Appends a column of the CSV rendering only.
    pub fn csv_column(self, csv: &str, cell: impl Fn(&R) -> Cell + 'a) -> Self {
        self.with(Some(csv.into()), None, cell)
    }

    /// Appends a column of the Markdown rendering only.
    pub fn markdown_column(self, markdown: impl Into<String>, cell: impl Fn(&R) -> Cell + 'a) -> Self {
        self.with(None, Some(markdown.into()), cell)
    }

    /// The CSV header, in order.
    pub fn csv_header(&self) -> Vec<&str> {
        self.columns.iter().filter_map(|c| c.csv.as_deref()).collect()
    }

    /// The Markdown header, in order.
    pub fn markdown_header(&self) -> Vec<&str> {
        self.columns.iter().filter_map(|c| c.markdown.as_deref()).collect()
    }

    /// The rows as CSV: the header line, then one line per row, each ending in `\n`; a cell holding a comma, a quote
    /// or a line break is quoted.
    pub fn to_csv(&self, rows: impl IntoIterator<Item = R>) -> String {
        let mut writer = csv::WriterBuilder::new().from_writer(Vec::new());
        let expect = "writing CSV into memory cannot fail";
        writer.write_record(self.csv_header()).expect(expect);
        for row in rows {
            let cells = self.columns.iter().filter(|c| c.csv.is_some()).map(|c| (c.cell)(&row).csv());
            writer.write_record(cells.collect::<Vec<_>>()).expect(expect);
        }
        let bytes = writer.into_inner().expect(expect);
        String::from_utf8(bytes).expect("the cells are text")
    }

    /// The rows as a table of Markdown cells.
    pub fn to_table(&self, rows: impl IntoIterator<Item = R>) -> Table {
        let mut table = Table::new(&self.markdown_header());
        for row in rows {
            let cells = self.columns.iter().filter(|c| c.markdown.is_some()).map(|c| (c.cell)(&row).markdown());
            table.push(cells.collect());
        }
        table
    }
}

/// A table of text cells (with inline markup), as Markdown and HTML show it: a header row and rows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// The column headings.
    pub header: Vec<String>,
    /// The rows; each as long as the header.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these headings and no row.
    pub fn new(header: &[&str]) -> Self {
        Self { header: header.iter().map(|h| h.to_string()).collect(), rows: Vec::new() }
    }

    /// Appends a row.
    ///
    /// # Panics
    /// If the row is not as long as the header (a programming error).
    pub fn push(&mut self, row: Vec<String>) {
        assert_eq!(row.len(), self.header.len(), "a row of {} cells for {} columns", row.len(), self.header.len());
        self.rows.push(row);
    }

    /// The table as a Markdown pipe table (GitHub flavour), `|` in cells escaped, ending in a line break.
    pub fn to_markdown(&self) -> String {
        let line = |cells: &[String]| {
            format!("| {} |\n", cells.iter().map(|c| c.replace('|', "\\|")).collect::<Vec<_>>().join(" | "))
        };
        let mut out = line(&self.header);
        out.push_str(&format!("|{}\n", "---|".repeat(self.header.len())));
        for row in &self.rows {
            out.push_str(&line(row));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_read_as_their_kind_says() {
        assert_eq!((Cell::Missing.csv(), Cell::Missing.markdown()), (String::new(), "–".to_string()));
        let number = Cell::Number(3.2e-4, Style::Short);
        assert_eq!((number.csv(), number.markdown()), ("0.00032".to_string(), "3.2e-4".to_string()));
        let infinite = Cell::Number(f64::INFINITY, Style::Paper);
        assert_eq!((infinite.csv(), infinite.markdown()), (String::new(), "–".to_string()));
        let keyword = Cell::Keyword("norm1".into());
        assert_eq!((keyword.csv(), keyword.markdown()), ("norm1".to_string(), "`norm1`".to_string()));
        let seconds = Cell::Seconds(0.04);
        assert_eq!((seconds.csv(), seconds.markdown()), ("0.04".to_string(), "40 ms".to_string()));
        assert_eq!(Cell::optional_flag(None).csv(), "");
        assert_eq!(Cell::from(3usize).markdown(), "3");
    }

    #[test]
    fn one_spec_renders_both_tables_in_one_column_order() {
        let spec = TableSpec::new()
            .column("name", "name", |r: &(&str, f64)| Cell::text(r.0))
            .csv_column("value", |r| Cell::Number(r.1, Style::Exact))
            .markdown_column("value in words", |r| Cell::text(format!("about {}", number::short(r.1))))
            .column("flag", "flag", |r| Cell::Flag(r.1 > 1.0));
        assert_eq!(spec.csv_header(), ["name", "value", "flag"]);
        assert_eq!(spec.markdown_header(), ["name", "value in words", "flag"]);
        let rows = [("a, b", 0.5), ("say \"x\"", 2.0), ("a | b", 1.0)];
        // Quoted where a cell holds a comma or a quote, and nowhere else.
        assert_eq!(spec.to_csv(rows), "name,value,flag\n\"a, b\",0.5,false\n\"say \"\"x\"\"\",2,true\na | b,1,false\n");
        let text = spec.to_csv(rows);
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let names: Vec<String> = reader.records().map(|r| r.unwrap()[0].to_string()).collect();
        assert_eq!(names, ["a, b", "say \"x\"", "a | b"], "the quoted CSV reads back as the cells");
        let markdown = spec.to_table(rows).to_markdown();
        assert_eq!(markdown.lines().next(), Some("| name | value in words | flag |"));
        assert!(markdown.contains("| a \\| b | about 1 | false |"), "{markdown}");
    }

    #[test]
    #[should_panic(expected = "a row of 1 cells for 2 columns")]
    fn a_row_must_fill_the_header() {
        Table::new(&["a", "b"]).push(vec!["x".into()]);
    }
}
