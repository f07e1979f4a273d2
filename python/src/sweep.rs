//! `resilient.sweep` and `resilient.merge`: a sweep file's runs (or one shard of them) on a rayon pool, stopped by
//! Ctrl-C, and the shards of a sweep joined; each gives the table of `resilient sweep` (results.csv, sweep.json) and
//! its columns as numpy arrays.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyList;

use resilient_experiments::sweep::{
    Progress, RunRecord, Shard, SweepError, SweepMetadata, SweepTable, TableColumn, column_kind, from_text, load,
    merge_shards, records_csv, run_sweep,
};

use crate::arguments::{ArgumentError, FromArgument, items, optional};
use crate::errors::{Failure, guarded, input, keyword, warn};
use crate::run::InProgress;
use crate::workers::{interruptible, pool};

/// A table as the Python `Table` is made of it: the columns `(name, values)` (numpy arrays; lists of `str` or
/// `None` for the text columns), the CSV text of results.csv and the JSON of sweep.json.
type TableParts = (Vec<(String, Py<PyAny>)>, String, String);

/// Reads `shard=`: `(K, N)`, two whole numbers (the library checks 1 ≤ K ≤ N).
fn read_shard(value: &Bound<'_, PyAny>) -> Result<(i64, i64), ArgumentError> {
    const EXPECTED: &str = "(K, N), two whole numbers";
    let pair = |k: &Bound<'_, PyAny>, n: &Bound<'_, PyAny>| Ok((i64::read("shard", k)?, i64::read("shard", n)?));
    match items(value).as_deref() {
        Some([k, n]) => pair(k, n),
        _ => Err(ArgumentError::wrong_type("shard", EXPECTED, value)),
    }
    .map_err(|error| match error {
        ArgumentError::WrongType { .. } => ArgumentError::wrong_type("shard", EXPECTED, value),
        other => other,
    })
}

/// Counts finished runs; tells the sweep to stop once `cancel` is set.
struct Cancellable<'a> {
    cancel: &'a AtomicBool,
    finished: AtomicUsize,
}

impl Progress for Cancellable<'_> {
    fn finished(&self, _record: &RunRecord) {
        self.finished.fetch_add(1, Ordering::SeqCst);
    }

    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::SeqCst)
    }
}

/// Runs a sweep file (`path`) or the text of one (`text`; a relative base scenario file is read from the working
/// directory), or shard `(K, N)` of it (see the Python `resilient.sweep`).
#[pyfunction]
#[pyo3(signature = (*, path = None, text = None, shard = None, threads = None))]
pub fn sweep<'py>(
    py: Python<'py>,
    path: Option<PathBuf>,
    text: Option<String>,
    shard: Option<Bound<'py, PyAny>>,
    threads: Option<Bound<'py, PyAny>>,
) -> PyResult<TableParts> {
    let shard = shard.as_ref().map(read_shard).transpose()?;
    let threads: Option<i64> = optional("threads", &threads)?;
    let (table, metadata, warnings) = guarded(|| {
        py.detach(|| {
            let (loaded, name) = match (&path, &text) {
                (Some(path), None) => (load(path), path.display().to_string()),
                (None, Some(text)) => (from_text(text, "<string>", None), "<string>".to_string()),
                _ => return Err(input("give the path of a sweep file or its text, not both")),
            };
            let loaded = loaded.map_err(input)?;
            let shard = shard
                .map(|(k, n)| {
                    Shard::parse(&format!("{k}/{n}")).map_err(|_| {
                        input(format!("{} must be (K, N) with 1 ≤ K ≤ N, got ({k}, {n})", keyword("shard")))
                    })
                })
                .transpose()?;
            let plan = &loaded.plan;
            let runs: Vec<usize> = match shard {
                Some(shard) => shard.runs(plan.len()),
                None => (0..plan.len()).collect(),
            };
            let pool = pool(threads)?;
            let cancel = AtomicBool::new(false);
            let progress = Cancellable { cancel: &cancel, finished: AtomicUsize::new(0) };
            let start = Instant::now();
            let (outcome, interrupt) = {
                let _running = InProgress::start();
                interruptible(&cancel, || pool.install(|| run_sweep(plan, &runs, &progress)))
            };
            let records = match outcome? {
                Ok(records) => records,
                Err(SweepError::Cancelled) => {
                    let done = progress.finished.load(Ordering::SeqCst);
                    return Err(interrupt.stopped(format!("the sweep was stopped after {done} of {} runs", runs.len())));
                }
                Err(error) => return Err(Failure::Run(error.to_string())),
            };
            let mut call = vec![format!("{name:?}")];
            call.extend(shard.map(|s| format!("shard=({}, {})", s.index, s.count)));
            call.extend(threads.map(|t| format!("threads={t}")));
            let metadata = SweepMetadata::new(
                plan,
                &records,
                name,
                loaded.fingerprint(),
                shard,
                pool.current_num_threads(),
                start.elapsed().as_secs_f64(),
                format!("resilient.sweep({})", call.join(", ")),
            );
            Ok((records_csv(plan, &records), metadata, loaded.warnings))
        })
    })?;
    warn(py, &warnings)?;
    guarded(|| parts(py, &table, &metadata))
}

/// A table as `resilient sweep` wrote it (`results.csv` text, `sweep.json` text; `name` names them in messages).
#[pyfunction]
pub fn table(py: Python<'_>, csv: String, metadata: String, name: String) -> PyResult<TableParts> {
    let (table, metadata) = guarded(|| py.detach(|| read_table(&csv, &metadata, &name)))?;
    guarded(|| parts(py, &table, &metadata))
}

/// Reads a table and its metadata; `name` names them in messages.
fn read_table(csv: &str, metadata: &str, name: &str) -> Result<(SweepTable, SweepMetadata), Failure> {
    let table = SweepTable::parse(csv, name).map_err(input)?;
    let metadata: SweepMetadata =
        serde_json::from_str(metadata).map_err(|e| input(format!("{name}: not sweep metadata: {e}")))?;
    if table.rows.len() != metadata.runs {
        return Err(input(format!("{name}: {} rows where its metadata says {}", table.rows.len(), metadata.runs)));
    }
    Ok((table, metadata))
}

/// Joins the shards of one sweep, each given as `(results.csv text, sweep.json text)`, into the whole table (see the
/// Python `resilient.merge`); messages name them `tables[0]`, `tables[1]`, ….
#[pyfunction]
pub fn merge(py: Python<'_>, shards: Vec<(String, String)>) -> PyResult<TableParts> {
    let (table, metadata) = guarded(|| {
        py.detach(|| {
            let mut read = Vec::with_capacity(shards.len());
            for (k, (csv, json)) in shards.iter().enumerate() {
                let name = format!("tables[{k}]");
                let (table, metadata) = read_table(csv, json, &name)?;
                read.push((PathBuf::from(name), metadata, table));
            }
            let (mut metadata, table) = merge_shards(&read).map_err(input)?;
            metadata.command = format!("resilient.merge({} tables)", read.len());
            Ok((table, metadata))
        })
    })?;
    guarded(|| parts(py, &table, &metadata))
}

/// The table's columns as arrays, typed by [`column_kind`]: integers as int64, reals as float64 (NaN where a cell
/// is empty), booleans as bool, text as a list of `str` or `None`.
fn parts(py: Python<'_>, table: &SweepTable, metadata: &SweepMetadata) -> Result<TableParts, Failure> {
    let names = table.columns();
    let cells: Vec<Vec<&str>> = table.rows.iter().map(|(_, line)| line.split(',').collect()).collect();
    let unreadable = |row: usize, name: &str, text: &str| {
        input(format!("the table's row {row}, column `{name}`: cannot read `{text}`"))
    };
    let mut columns = Vec::with_capacity(names.len());
    for (c, name) in names.iter().enumerate() {
        let column = cells.iter().map(|row| row[c]).enumerate();
        let values: Py<PyAny> = match column_kind(name) {
            TableColumn::Integer => {
                let values: Vec<i64> =
                    column.map(|(r, t)| t.parse().map_err(|_| unreadable(r, name, t))).collect::<Result<_, _>>()?;
                PyArray1::from_vec(py, values).into_any().unbind()
            }
            TableColumn::Real => {
                let values: Vec<f64> = column
                    .map(
                        |(r, t)| {
                            if t.is_empty() { Ok(f64::NAN) } else { t.parse().map_err(|_| unreadable(r, name, t)) }
                        },
                    )
                    .collect::<Result<_, _>>()?;
                PyArray1::from_vec(py, values).into_any().unbind()
            }
            TableColumn::Boolean => {
                let values: Vec<bool> = column
                    .map(|(r, t)| match t {
                        "true" => Ok(true),
                        "false" => Ok(false),
                        _ => Err(unreadable(r, name, t)),
                    })
                    .collect::<Result<_, _>>()?;
                PyArray1::from_vec(py, values).into_any().unbind()
            }
            TableColumn::Text => {
                let values: Vec<Option<&str>> =
                    cells.iter().map(|row| (!row[c].is_empty()).then_some(row[c])).collect();
                PyList::new(py, values).map_err(Failure::Python)?.into_any().unbind()
            }
        };
        columns.push((name.to_string(), values));
    }
    let csv = String::from_utf8(table.to_csv()).expect("a table is text");
    Ok((columns, csv, metadata.to_json()))
}
