//! The results table (one row per run), its metadata, merging shards, and Parquet (feature `parquet`).
//!
//! The CSV text is canonical: every number is written in the shortest form that reads back as the same `f64`, so
//! a table is a pure function of the sweep, and merging shards only reorders whole lines.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{RunRecord, Shard, SweepPlan};
use resilient_text::number;

/// The table's file name inside a sweep directory.
pub const RESULTS_CSV: &str = "results.csv";
/// The metadata's file name inside a sweep directory.
pub const METADATA_JSON: &str = "sweep.json";
/// The Parquet copy's file name inside a sweep directory.
pub const RESULTS_PARQUET: &str = "results.parquet";
/// The metadata format tag.
pub const FORMAT: &str = "resilient-sweep/1";

/// The type of a table column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableColumn {
    /// Unsigned integers (`run`, `windows`, `steps`).
    Integer,
    /// Real numbers, empty when absent.
    Real,
    /// `true` / `false`.
    Boolean,
    /// Text, empty when absent (`channels`, `diverged_state`).
    Text,
}

/// The type of the column called `name`.
pub fn column_kind(name: &str) -> TableColumn {
    match name {
        "run" | "windows" | "steps" => TableColumn::Integer,
        "converged" => TableColumn::Boolean,
        "channels" | "diverged_state" => TableColumn::Text,
        _ => TableColumn::Real,
    }
}

/// The column names of a sweep's table.
pub fn columns(plan: &SweepPlan) -> Vec<String> {
    let mut columns = vec!["run".to_string()];
    columns.extend(plan.varied().iter().map(|p| p.keyword().to_string()));
    columns.extend(
        ["converged", "diverged_at", "diverged_state", "end_time", "max_abs_state", "tail_error"].map(String::from),
    );
    columns.extend((1..=plan.subsystems()).map(|i| format!("mse{i}")));
    columns.push("steps".into());
    columns
}

fn optional(value: Option<f64>) -> String {
    value.map(number::exact).unwrap_or_default()
}

/// One record as a CSV line (no newline).
fn record_line(plan: &SweepPlan, record: &RunRecord) -> String {
    let mut fields = vec![record.run.to_string()];
    fields.extend(plan.varied().iter().map(|&p| record.point.text(p).unwrap_or_default()));
    fields.push(record.converged.to_string());
    fields.push(optional(record.diverged_at));
    fields.push(record.diverged_state.clone().unwrap_or_default());
    fields.push(number::exact(record.end_time));
    fields.push(number::exact(record.max_abs_state));
    fields.push(optional(record.tail_error));
    fields.extend(record.mse.iter().map(|v| number::exact(*v)));
    fields.push(record.steps.to_string());
    fields.join(",")
}

/// The records as a table.
pub fn records_csv(plan: &SweepPlan, records: &[RunRecord]) -> SweepTable {
    SweepTable {
        header: columns(plan).join(","),
        rows: records.iter().map(|r| (r.run, record_line(plan, r))).collect(),
    }
}

/// A results table: the header and one line per run, with its run index.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// The header line.
    pub header: String,
    /// `(run, line)` per run, in table order.
    pub rows: Vec<(usize, String)>,
}

/// Why a table cannot be read or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    /// The text is not a sweep table.
    #[error("{path}, line {line}: {message}")]
    Malformed {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Parquet could not be written.
    #[error("Parquet: {0}")]
    Parquet(String),
}

impl SweepTable {
    /// The column names.
    pub fn columns(&self) -> Vec<&str> {
        self.header.split(',').collect()
    }

    /// The table as CSV text.
    pub fn to_csv(&self) -> Vec<u8> {
        let mut out =
            String::with_capacity(self.header.len() + 1 + self.rows.iter().map(|r| r.1.len() + 1).sum::<usize>());
        out.push_str(&self.header);
        out.push('\n');
        for (_, line) in &self.rows {
            out.push_str(line);
            out.push('\n');
        }
        out.into_bytes()
    }

    /// Reads a table written by [`to_csv`](Self::to_csv); `path` names it in errors.
    pub fn parse(text: &str, path: &str) -> Result<Self, TableError> {
        let malformed = |line: usize, message: String| TableError::Malformed { path: path.to_string(), line, message };
        let mut lines = text.lines();
        let header = lines.next().ok_or_else(|| malformed(1, "the file is empty".into()))?.to_string();
        if !header.starts_with("run,") {
            return Err(malformed(
                1,
                format!("not a sweep table: the header should start with `run,`, got `{header}`"),
            ));
        }
        let width = header.split(',').count();
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            let fields = line.split(',').count();
            if fields != width {
                return Err(malformed(k + 2, format!("{fields} fields where the header has {width}")));
            }
            let run = line.split(',').next().unwrap_or_default();
            let run: usize =
                run.parse().map_err(|_| malformed(k + 2, format!("the run index `{run}` is not a whole number")))?;
            rows.push((run, line.to_string()));
        }
        Ok(Self { header, rows })
    }
}

/// What `sweep.json` says of a table: which sweep, which shard, and a summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepMetadata {
    /// Always `resilient-sweep/1` (the format this version writes).
    pub format: String,
    /// The version of `resilient` that wrote it.
    pub version: String,
    /// The sweep file (or a description of the map).
    pub sweep: String,
    /// A fingerprint of the sweep's definition: shards merge only with shards of the same sweep.
    pub fingerprint: String,
    /// The base scenario.
    pub base: String,
    /// Runs in the whole sweep.
    pub total_runs: usize,
    /// The shard, or null for a whole sweep.
    pub shard: Option<Shard>,
    /// Runs in this table.
    pub runs: usize,
    /// The table's columns.
    pub columns: Vec<String>,
    /// Runs that converged.
    pub converged: usize,
    /// Runs that diverged.
    pub diverged: usize,
    /// Runs that stayed bounded but did not converge.
    pub not_converged: usize,
    /// Runs taken from the journal of an interrupted run of the sweep (`--resume`), not run again.
    #[serde(default)]
    pub resumed: usize,
    /// Worker threads.
    pub threads: usize,
    /// Wall-clock seconds of the runs (of this invocation, when resumed).
    pub wall_seconds: f64,
    /// The command that wrote it.
    pub command: String,
}

impl SweepMetadata {
    /// The metadata of `records`, a part (`shard`) or the whole of `plan`.
    pub fn new(
        plan: &SweepPlan,
        records: &[RunRecord],
        sweep: String,
        fingerprint: String,
        shard: Option<Shard>,
        threads: usize,
        wall_seconds: f64,
        command: String,
    ) -> Self {
        let converged = records.iter().filter(|r| r.converged).count();
        let diverged = records.iter().filter(|r| r.diverged_at.is_some()).count();
        Self {
            format: FORMAT.into(),
            version: env!("CARGO_PKG_VERSION").into(),
            sweep,
            fingerprint,
            base: plan.base().name().to_string(),
            total_runs: plan.len(),
            shard,
            runs: records.len(),
            columns: columns(plan),
            converged,
            diverged,
            not_converged: records.len() - converged - diverged,
            resumed: 0,
            threads,
            wall_seconds,
            command,
        }
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("metadata serializes") + "\n"
    }
}

/// A fingerprint of a sweep's definition (FNV-1a, 64 bits, as 16 hex digits).
pub fn fingerprint(parts: &[&[u8]]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for &byte in *part {
            hash ^= byte as u64;
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
        hash ^= 0xff;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{hash:016x}")
}

/// Why shards cannot be merged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// A shard's file cannot be read or is malformed.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The shards do not make one sweep.
    #[error("{0}")]
    Shards(String),
    /// A shard's directory holds the journal of its unfinished run, and no table.
    #[error(
        "{directory}: shard {shard} of `{sweep}` is unfinished: {done} of {runs} runs done; missing {missing}; finish it \
         with `resilient sweep {sweep} --resume {directory}{shard_flag}` and merge again",
        directory = directory.display(),
        shard = shard.map_or("1/1".to_string(), |s| s.to_string()),
        shard_flag = shard.map_or(String::new(), |s| format!(" --shard {s}")),
        missing = missing_runs(missing, runs - done),
    )]
    Unfinished {
        /// The shard's directory.
        directory: PathBuf,
        /// The sweep, as its journal names it.
        sweep: String,
        /// The shard (none for a whole sweep).
        shard: Option<Shard>,
        /// Runs done.
        done: usize,
        /// Runs of the shard.
        runs: usize,
        /// The first missing runs (at most [`LISTED_MISSING`]).
        missing: Vec<usize>,
    },
}

/// The most missing runs a message lists.
pub const LISTED_MISSING: usize = 10;

/// `runs 4, 7, 10` or `runs 4, 7, 10, … and 12 more`.
fn missing_runs(listed: &[usize], total: usize) -> String {
    let list = listed.iter().map(|r| r.to_string()).collect::<Vec<_>>().join(", ");
    let noun = if total == 1 { "run" } else { "runs" };
    if total > listed.len() {
        format!("{noun} {list} and {} more", total - listed.len())
    } else {
        format!("{noun} {list}")
    }
}

/// The error for a shard directory that holds a journal and no table: the sweep it belongs to and its missing runs.
fn unfinished(directory: &Path, journal: &Path) -> MergeError {
    match super::journal::read(journal) {
        Ok(contents) => {
            let Some(identity) = contents.identity.clone() else {
                return MergeError::File {
                    path: journal.to_path_buf(),
                    message: "the journal of an unfinished sweep that holds no finished run yet".into(),
                };
            };
            let missing = contents.missing();
            MergeError::Unfinished {
                directory: directory.to_path_buf(),
                sweep: identity.sweep.clone(),
                shard: identity.shard,
                done: contents.records.len(),
                runs: identity.runs().len(),
                missing: missing.into_iter().take(LISTED_MISSING).collect(),
            }
        }
        Err(error) => MergeError::File {
            path: journal.to_path_buf(),
            message: format!("the journal of an unfinished sweep, unreadable: {error}"),
        },
    }
}

/// Reads the table and metadata of a sweep directory. A directory that holds the journal of an unfinished sweep and
/// no table is [`MergeError::Unfinished`], with its missing runs.
pub fn read_shard(directory: &Path) -> Result<(SweepMetadata, SweepTable), MergeError> {
    const WHAT: &str = "give the --out directory of a finished `resilient sweep` (or of one of its --shard runs)";
    if !directory.is_dir() {
        let message = if directory.exists() { "is not a directory" } else { "no such directory" };
        return Err(MergeError::File { path: directory.to_path_buf(), message: format!("{message}; {WHAT}") });
    }
    let journal = directory.join(super::journal::JOURNAL);
    if !directory.join(METADATA_JSON).exists() && journal.exists() {
        return Err(unfinished(directory, &journal));
    }
    let read = |name: &str| {
        let path = directory.join(name);
        std::fs::read_to_string(&path)
            .map_err(|e| {
                let message = match e.kind() {
                    std::io::ErrorKind::NotFound => format!("not found; {WHAT}"),
                    _ => e.to_string(),
                };
                MergeError::File { path: path.clone(), message }
            })
            .map(|text| (path, text))
    };
    let (meta_path, meta_text) = read(METADATA_JSON)?;
    let metadata: SweepMetadata = serde_json::from_str(&meta_text)
        .map_err(|e| MergeError::File { path: meta_path.clone(), message: format!("not sweep metadata: {e}") })?;
    if metadata.format != FORMAT {
        return Err(MergeError::File {
            path: meta_path,
            message: format!("format `{}`, expected `{FORMAT}`", metadata.format),
        });
    }
    let (csv_path, csv_text) = read(RESULTS_CSV)?;
    let table = SweepTable::parse(&csv_text, &csv_path.display().to_string())
        .map_err(|e| MergeError::File { path: csv_path.clone(), message: e.to_string() })?;
    if table.rows.len() != metadata.runs {
        return Err(MergeError::File {
            path: csv_path,
            message: format!("{} rows where {METADATA_JSON} says {}", table.rows.len(), metadata.runs),
        });
    }
    Ok((metadata, table))
}

/// Merges the shards of one sweep (each `(directory, metadata, table)`) into the whole table, in run order: the
/// same bytes as the unsharded run. Checks that every shard belongs to the same sweep and that shards `1..=N` are
/// each present once.
pub fn merge_shards(
    shards: &[(PathBuf, SweepMetadata, SweepTable)],
) -> Result<(SweepMetadata, SweepTable), MergeError> {
    let (first_dir, first, first_table) = shards.first().ok_or_else(|| MergeError::Shards("no shard given".into()))?;
    // The metadata was read from files: check it before it sizes anything.
    for (dir, meta, _) in shards {
        let bad = |message: String| MergeError::File { path: dir.join(METADATA_JSON), message };
        if let Some(shard) = meta.shard
            && !(1 <= shard.index && shard.index <= shard.count)
        {
            return Err(bad(format!("shard {}/{} is not a shard K/N with 1 ≤ K ≤ N", shard.index, shard.count)));
        }
        if meta.total_runs > super::MAX_RUNS {
            return Err(bad(format!(
                "{} runs in all, more than a sweep may have ({})",
                meta.total_runs,
                super::MAX_RUNS
            )));
        }
    }
    let count = match first.shard {
        Some(shard) => shard.count,
        None => 1,
    };
    // Shards of another sweep first: a foreign shard is not a missing one.
    for (dir, meta, table) in shards {
        let differs = |what: &str, a: &dyn std::fmt::Display, b: &dyn std::fmt::Display| {
            MergeError::Shards(format!(
                "{} and {} are not shards of the same sweep: {what} {a} vs {b}",
                first_dir.join(METADATA_JSON).display(),
                dir.join(METADATA_JSON).display()
            ))
        };
        if meta.fingerprint != first.fingerprint {
            let sweeps = if meta.sweep != first.sweep {
                format!(" (sweeps `{}` and `{}`)", first.sweep, meta.sweep)
            } else {
                format!(" (both from `{}`, whose definition changed in between)", meta.sweep)
            };
            return Err(differs("fingerprint", &first.fingerprint, &format!("{}{sweeps}", meta.fingerprint)));
        }
        if meta.version != first.version {
            return Err(differs("version", &first.version, &meta.version));
        }
        if meta.total_runs != first.total_runs {
            return Err(differs("total runs", &first.total_runs, &meta.total_runs));
        }
        if table.header != first_table.header {
            return Err(differs("columns", &first_table.header, &table.header));
        }
        let shard_count = meta.shard.map_or(1, |shard| shard.count);
        if shard_count != count {
            return Err(differs("shard count", &count, &shard_count));
        }
    }
    if count > shards.len() {
        let given: Vec<usize> = shards.iter().map(|s| s.1.shard.map_or(1, |shard| shard.index)).collect();
        let missing: Vec<String> =
            (1..=count).filter(|k| !given.contains(k)).take(10).map(|k| format!("{k}/{count}")).collect();
        let more = count - given.len().min(count);
        return Err(MergeError::Shards(format!(
            "shards missing: {}{}",
            missing.join(", "),
            if more > missing.len() {
                format!(" and {} more ({} of {count} given)", more - missing.len(), given.len())
            } else {
                String::new()
            }
        )));
    }
    let mut seen: Vec<Option<&Path>> = vec![None; count];
    for (dir, meta, table) in shards {
        let shard = meta.shard.unwrap_or(Shard { index: 1, count: 1 });
        if let Some(other) = seen[shard.index - 1] {
            return Err(MergeError::Shards(format!(
                "shard {shard} is given twice: {} and {}",
                other.display(),
                dir.display()
            )));
        }
        seen[shard.index - 1] = Some(dir);
        // Compared run by run, without listing the shard's runs.
        let expected = (shard.index - 1..meta.total_runs).step_by(shard.count);
        if !table.rows.iter().map(|r| r.0).eq(expected) {
            return Err(MergeError::File {
                path: dir.join(RESULTS_CSV),
                message: format!("does not hold exactly the runs of shard {shard} in order"),
            });
        }
    }
    let missing: Vec<String> =
        seen.iter().enumerate().filter(|(_, s)| s.is_none()).map(|(k, _)| format!("{}/{count}", k + 1)).collect();
    if !missing.is_empty() {
        return Err(MergeError::Shards(format!("shards missing: {}", missing.join(", "))));
    }
    let mut rows: Vec<(usize, String)> = shards.iter().flat_map(|s| s.2.rows.iter().cloned()).collect();
    rows.sort_by_key(|r| r.0);
    let mut metadata = first.clone();
    metadata.shard = None;
    metadata.runs = rows.len();
    metadata.converged = shards.iter().map(|s| s.1.converged).sum();
    metadata.diverged = shards.iter().map(|s| s.1.diverged).sum();
    metadata.not_converged = shards.iter().map(|s| s.1.not_converged).sum();
    metadata.resumed = shards.iter().map(|s| s.1.resumed).sum();
    metadata.threads = shards.iter().map(|s| s.1.threads).max().unwrap_or(0);
    metadata.wall_seconds = shards.iter().map(|s| s.1.wall_seconds).sum();
    Ok((metadata, SweepTable { header: first_table.header.clone(), rows }))
}

/// True when this build writes Parquet (the `parquet` feature).
pub const PARQUET_AVAILABLE: bool = cfg!(feature = "parquet");

#[cfg(feature = "parquet")]
impl SweepTable {
    /// The table as Parquet (Snappy-compressed, one row group), typed by [`column_kind`]; absent values are nulls.
    pub fn to_parquet(&self) -> Result<Vec<u8>, TableError> {
        use std::sync::Arc;

        use arrow_array::{ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt64Array};
        use arrow_schema::{DataType, Field, Schema};
        use parquet::arrow::ArrowWriter;
        use parquet::basic::Compression;
        use parquet::file::properties::WriterProperties;

        let names = self.columns();
        let cells: Vec<Vec<&str>> = self.rows.iter().map(|(_, line)| line.split(',').collect()).collect();
        let bad = |row: usize, name: &str, text: &str| {
            TableError::Parquet(format!("row {row}, column `{name}`: cannot read `{text}`"))
        };
        let mut fields = Vec::with_capacity(names.len());
        let mut arrays: Vec<ArrayRef> = Vec::with_capacity(names.len());
        for (c, name) in names.iter().enumerate() {
            let column = cells.iter().map(|row| row[c]);
            let kind = column_kind(name);
            let (data_type, array): (DataType, ArrayRef) = match kind {
                TableColumn::Integer => {
                    let values: Result<Vec<Option<u64>>, _> = column
                        .enumerate()
                        .map(
                            |(r, t)| {
                                if t.is_empty() { Ok(None) } else { t.parse().map(Some).map_err(|_| bad(r, name, t)) }
                            },
                        )
                        .collect();
                    (DataType::UInt64, Arc::new(UInt64Array::from(values?)))
                }
                TableColumn::Real => {
                    let values: Result<Vec<Option<f64>>, _> = column
                        .enumerate()
                        .map(
                            |(r, t)| {
                                if t.is_empty() { Ok(None) } else { t.parse().map(Some).map_err(|_| bad(r, name, t)) }
                            },
                        )
                        .collect();
                    (DataType::Float64, Arc::new(Float64Array::from(values?)))
                }
                TableColumn::Boolean => {
                    let values: Result<Vec<Option<bool>>, _> = column
                        .enumerate()
                        .map(|(r, t)| match t {
                            "true" => Ok(Some(true)),
                            "false" => Ok(Some(false)),
                            "" => Ok(None),
                            _ => Err(bad(r, name, t)),
                        })
                        .collect();
                    (DataType::Boolean, Arc::new(BooleanArray::from(values?)))
                }
                TableColumn::Text => {
                    let values: Vec<Option<&str>> = column.map(|t| (!t.is_empty()).then_some(t)).collect();
                    (DataType::Utf8, Arc::new(StringArray::from(values)))
                }
            };
            fields.push(Field::new(*name, data_type, true));
            arrays.push(array);
        }
        let schema = Arc::new(Schema::new(fields));
        let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(|e| TableError::Parquet(e.to_string()))?;
        let properties = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_created_by(format!("resilient {}", env!("CARGO_PKG_VERSION")))
            .build();
        let mut buffer = Vec::new();
        let mut writer = ArrowWriter::try_new(&mut buffer, schema, Some(properties))
            .map_err(|e| TableError::Parquet(e.to_string()))?;
        writer.write(&batch).map_err(|e| TableError::Parquet(e.to_string()))?;
        writer.close().map_err(|e| TableError::Parquet(e.to_string()))?;
        Ok(buffer)
    }
}
