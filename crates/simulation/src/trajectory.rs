//! The sampled trajectory of a run: one row per output sample, one column per signal.

/// A table of samples, row-major, with named columns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    columns: Vec<String>,
    values: Vec<f64>,
}

impl Trajectory {
    /// An empty table with these columns and room for `rows` rows.
    pub fn with_capacity(columns: Vec<String>, rows: usize) -> Self {
        let width = columns.len();
        Self { columns, values: Vec::with_capacity(rows * width) }
    }

    /// The column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        if self.columns.is_empty() { 0 } else { self.values.len() / self.columns.len() }
    }

    /// True when there is no row.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `k`.
    pub fn row(&self, k: usize) -> &[f64] {
        let width = self.columns.len();
        &self.values[k * width..(k + 1) * width]
    }

    /// Iterates over the rows.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks_exact(self.columns.len().max(1))
    }

    /// The index of a column.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// A copy of one column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let index = self.column_index(name)?;
        Some(self.rows().map(|row| row[index]).collect())
    }

    /// Appends a row (its length must be the number of columns).
    pub fn push_row(&mut self, row: &[f64]) {
        assert_eq!(row.len(), self.columns.len());
        self.values.extend_from_slice(row);
    }

    /// Keeps only the first `rows` rows.
    pub fn truncate(&mut self, rows: usize) {
        self.values.truncate(rows * self.columns.len());
    }
}
