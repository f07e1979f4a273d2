//! The journal of a sweep in progress: every finished run, appended as it completes, so that an interrupted sweep
//! (Ctrl-C, a scheduler's SIGTERM, SIGKILL, a lost node) can be resumed without running its finished runs again.
//!
//! # Format (`resilient-journal/1`)
//!
//! A text file of lines, each `PAYLOAD CHECK\n`: `PAYLOAD` is one line of compact JSON, `CHECK` the first 16 hex
//! digits of the SHA-256 of `PAYLOAD`'s bytes. Line 1 is the header: the format tag and the [`SweepIdentity`] of the
//! sweep it belongs to. Every further line is one finished run: its index, its parameters and every value of its
//! table row, each `f64` as the 16 hex digits of its IEEE-754 bits (so a record gives back the row bit for bit).
//! The file is only ever appended to; one line is written by one `write` call.
//!
//! # Damage
//!
//! Reading ([`read`]) checks every line. The last line may fail its check — it was being written when the process
//! was killed, or was not yet on disk when the machine went down ("torn") — and is then dropped: its run simply
//! runs again. Any other line that fails its check, or a record that cannot be of this journal (a run index out of
//! range, outside the shard, recorded twice, with the wrong number of values), is refused with its line and byte
//! offset ([`JournalError::Damaged`]): a damaged journal is never shortened silently.
//!
//! # Syncing
//!
//! Each record is written to the file as its run finishes, so a killed process loses none. The file is synced to
//! the disk (`fdatasync`) every [`SYNC_RECORDS`] records, or with the first record that comes [`SYNC_INTERVAL`] or
//! more after the previous sync: a power failure loses at most the records of the last batch, which are run again.
//!
//! # One writer
//!
//! A [`Journal`] holds an advisory lock (`flock`) on its file while it is open, so a second process that would
//! append to the same journal (the same sweep started twice) is refused ([`JournalError::Busy`]).

mod format;
mod writer;

use std::collections::HashMap;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::{Progress, RunPoint, RunRecord, Shard, SweepPlan, columns};
use format::{CHECK_DIGITS, Entry, Header, next_line, payload};
use resilient_output::sha256_hex;
pub use writer::Journal;

/// The journal's file name inside a sweep's output directory.
pub const JOURNAL: &str = "runs.journal";
/// The format tag of the header line.
pub const JOURNAL_FORMAT: &str = "resilient-journal/1";
/// The journal is synced to the disk at least every this many records.
pub const SYNC_RECORDS: usize = 256;
/// … or with the first record that comes this long after the previous sync.
pub const SYNC_INTERVAL: Duration = Duration::from_secs(1);

/// The longest header line read (its columns grow with the subsystems).
const MAX_HEADER: u64 = 64 << 20;

/// Which sweep a journal belongs to: a resumed sweep must be the same sweep, run by the same version with the same
/// settings, on the same shard.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SweepIdentity {
    /// What the sweep is, for messages: the sweep file, or a description of the map (not compared).
    pub sweep: String,
    /// The fingerprint of the sweep's definition ([`fingerprint`](super::fingerprint)).
    pub fingerprint: String,
    /// The version of `resilient` that runs it.
    pub version: String,
    /// SHA-256 of the resolved settings of the base scenario (as the manifest records them) and of its source.
    pub settings: String,
    /// The shard, or null for a whole sweep.
    pub shard: Option<Shard>,
    /// Runs in the whole sweep.
    pub total_runs: usize,
    /// The table's header line.
    pub columns: String,
}

impl SweepIdentity {
    /// The identity of `plan` run by this version: `sweep` names it, `fingerprint` is its definition's, `settings`
    /// the settings and sources that decide its runs (digested here).
    pub fn new(
        plan: &SweepPlan,
        sweep: String,
        fingerprint: String,
        settings: &serde_json::Value,
        shard: Option<Shard>,
    ) -> Self {
        Self {
            sweep,
            fingerprint,
            version: env!("CARGO_PKG_VERSION").to_string(),
            settings: sha256_hex(settings.to_string().as_bytes()),
            shard,
            total_runs: plan.len(),
            columns: columns(plan).join(","),
        }
    }

    /// The fields in which `other` differs from `self` (`sweep` is a name, not compared).
    pub fn differences(&self, other: &SweepIdentity) -> Vec<&'static str> {
        let mut differs = Vec::new();
        if self.fingerprint != other.fingerprint {
            differs.push("fingerprint");
        }
        if self.version != other.version {
            differs.push("version");
        }
        if self.settings != other.settings {
            differs.push("settings");
        }
        if self.shard != other.shard {
            differs.push("shard");
        }
        if self.total_runs != other.total_runs {
            differs.push("total runs");
        }
        if self.columns != other.columns {
            differs.push("columns");
        }
        differs
    }

    /// The runs this identity's sweep or shard has, in order.
    pub fn runs(&self) -> Vec<usize> {
        match self.shard {
            Some(shard) => shard.runs(self.total_runs),
            None => (0..self.total_runs).collect(),
        }
    }

    /// `sweep `a.toml` (fingerprint …, version 0.1.0, settings 3f9a…, shard 2/3 of 40 runs)`.
    pub fn describe(&self) -> String {
        let part = match self.shard {
            Some(shard) => format!("shard {shard} of {} runs", self.total_runs),
            None => format!("{} runs", self.total_runs),
        };
        format!(
            "`{}` (fingerprint {}, version {}, settings {}, {part})",
            self.sweep,
            self.fingerprint,
            self.version,
            &self.settings[..self.settings.len().min(CHECK_DIGITS)]
        )
    }

    /// The subsystems of the sweep (its `mse` columns).
    fn subsystems(&self) -> usize {
        self.columns.split(',').filter(|c| c.starts_with("mse")).count()
    }
}

/// Why a journal cannot be read, resumed or written.
#[derive(Debug, thiserror::Error)]
pub enum JournalError {
    /// Reading or writing the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The journal.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The file is not a journal of this format.
    #[error("{path}: not a sweep journal ({reason})")]
    NotAJournal {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// A line other than the last fails its check, or a record cannot belong to the journal's sweep.
    #[error(
        "{path}, line {line} (byte {offset}): {reason}; a damaged journal is not resumed, so that no finished run is \
         dropped unnoticed (to keep the {intact} records before it, cut the file there: `truncate -s {offset} {path}`)"
    )]
    Damaged {
        /// The journal.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// Byte offset of the line's start.
        offset: u64,
        /// Records before the damaged line.
        intact: usize,
        /// What is wrong.
        reason: String,
    },
    /// Another process has the journal open: it is running this sweep now.
    #[error(
        "{path} is in use: another process is running this sweep now (it holds the journal's lock); wait for it to \
         end, or stop it first"
    )]
    Busy {
        /// The journal.
        path: PathBuf,
    },
    /// The journal belongs to another sweep (or shard, version, settings).
    #[error("{path} is the journal of another sweep ({}): the journal's is {}, this one is {}", differs.join(", "), journal.describe(), this.describe())]
    OtherSweep {
        /// The journal.
        path: PathBuf,
        /// The fields that differ.
        differs: Vec<&'static str>,
        /// The journal's identity.
        journal: Box<SweepIdentity>,
        /// This sweep's.
        this: Box<SweepIdentity>,
    },
}

/// A torn last line that [`read`] dropped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TornTail {
    /// Its 1-based line.
    pub line: usize,
    /// The byte offset where it starts (the journal's intact length).
    pub offset: u64,
    /// Its bytes.
    pub bytes: u64,
}

/// What a journal holds, read and checked line by line.
#[derive(Debug, Clone, PartialEq)]
pub struct JournalContents {
    /// The sweep it belongs to; `None` when the journal is empty (or its only line, the header, is torn).
    pub identity: Option<SweepIdentity>,
    /// The finished runs, in the order they finished.
    pub records: Vec<RunRecord>,
    /// The torn last line, dropped.
    pub torn: Option<TornTail>,
    /// The line and byte offset of each record.
    lines: Vec<(usize, u64)>,
    intact_length: u64,
}

impl JournalContents {
    /// The runs of the journal's sweep (or shard) that it does not hold, in order.
    pub fn missing(&self) -> Vec<usize> {
        let Some(identity) = &self.identity else { return Vec::new() };
        let mut done = vec![false; identity.total_runs];
        for record in &self.records {
            done[record.run] = true;
        }
        identity.runs().into_iter().filter(|&r| !done[r]).collect()
    }

    /// Checks that the journal (read from `path`) belongs to `identity`'s sweep and that every record's parameters
    /// are bit for bit those of its run in `plan`. An empty journal belongs to any sweep.
    pub fn check(&self, path: &Path, plan: &SweepPlan, identity: &SweepIdentity) -> Result<(), JournalError> {
        let Some(journal) = &self.identity else { return Ok(()) };
        let differs = journal.differences(identity);
        if !differs.is_empty() {
            return Err(JournalError::OtherSweep {
                path: path.to_path_buf(),
                differs,
                journal: Box::new(journal.clone()),
                this: Box::new(identity.clone()),
            });
        }
        for (k, (record, &(line, offset))) in self.records.iter().zip(&self.lines).enumerate() {
            let expected = plan.point(record.run);
            if !same_point(&record.point, &expected) {
                return Err(JournalError::Damaged {
                    path: path.to_path_buf(),
                    line,
                    offset,
                    intact: k,
                    reason: format!(
                        "run {} has the parameters ({}) where this sweep's run {} has ({})",
                        record.run,
                        record.point.describe(),
                        record.run,
                        expected.describe()
                    ),
                });
            }
        }
        Ok(())
    }
}

/// True when two points are the same bit for bit.
fn same_point(a: &RunPoint, b: &RunPoint) -> bool {
    let bits = |v: Option<f64>| v.map(f64::to_bits);
    a.windows == b.windows
        && bits(a.start) == bits(b.start)
        && bits(a.duration) == bits(b.duration)
        && bits(a.resting) == bits(b.resting)
        && bits(a.delay) == bits(b.delay)
        && a.channels == b.channels
        && bits(a.magnitude) == bits(b.magnitude)
}

/// Reads the journal at `path` and checks every line (see the module's documentation): a torn last line is dropped
/// and reported in [`JournalContents::torn`]; any other damage is an error naming the line and its byte offset.
pub fn read(path: &Path) -> Result<JournalContents, JournalError> {
    let io = |source| JournalError::Io { path: path.to_path_buf(), source };
    let mut reader = BufReader::with_capacity(1 << 16, File::open(path).map_err(io)?);
    let mut contents =
        JournalContents { identity: None, records: Vec::new(), torn: None, lines: Vec::new(), intact_length: 0 };
    let mut seen: HashMap<usize, usize> = HashMap::new();
    let mut buffer = Vec::new();
    let mut pending: Option<(usize, u64, u64)> = None;
    let (mut number, mut offset, mut limit, mut subsystems) = (0usize, 0u64, MAX_HEADER, 0usize);
    loop {
        let length = next_line(&mut reader, limit, &mut buffer).map_err(io)?;
        if length == 0 {
            break;
        }
        number += 1;
        let damaged = |reason: String, intact: usize| JournalError::Damaged {
            path: path.to_path_buf(),
            line: number,
            offset,
            intact,
            reason,
        };
        // A line that failed its check is damage unless it was the last.
        if let Some((line, at, _)) = pending.take() {
            return Err(JournalError::Damaged {
                path: path.to_path_buf(),
                line,
                offset: at,
                intact: contents.records.len(),
                reason: "the line fails its check (it is damaged, and lines follow it)".into(),
            });
        }
        let Some(payload) = payload(&buffer) else {
            pending = Some((number, offset, length));
            offset += length;
            continue;
        };
        match &contents.identity {
            None => {
                let header: Header = serde_json::from_slice(payload).map_err(|e| JournalError::NotAJournal {
                    path: path.to_path_buf(),
                    reason: format!("line 1 is not a journal header: {e}"),
                })?;
                if header.format != JOURNAL_FORMAT {
                    return Err(JournalError::NotAJournal {
                        path: path.to_path_buf(),
                        reason: format!("format `{}`, this version reads `{JOURNAL_FORMAT}`", header.format),
                    });
                }
                limit = 4096 + 64 * header.identity.columns.split(',').count() as u64;
                subsystems = header.identity.subsystems();
                contents.identity = Some(header.identity);
            }
            Some(identity) => {
                let intact = contents.records.len();
                let entry: Entry = serde_json::from_slice(payload)
                    .map_err(|e| damaged(format!("the record cannot be read: {e}"), intact))?;
                let record = entry.record();
                let run = record.run;
                if run >= identity.total_runs {
                    return Err(damaged(
                        format!("run {run} is beyond the sweep's {} runs", identity.total_runs),
                        intact,
                    ));
                }
                if let Some(shard) = identity.shard
                    && run % shard.count != shard.index - 1
                {
                    return Err(damaged(format!("run {run} is not a run of shard {shard}"), intact));
                }
                if record.mse.len() != subsystems {
                    return Err(damaged(
                        format!("run {run} has {} MSE values for {subsystems} subsystems", record.mse.len()),
                        intact,
                    ));
                }
                if let Some(first) = seen.insert(run, number) {
                    return Err(damaged(format!("run {run} is recorded twice (first on line {first})"), intact));
                }
                contents.records.push(record);
                contents.lines.push((number, offset));
            }
        }
        offset += length;
        contents.intact_length = offset;
    }
    if let Some((line, at, bytes)) = pending {
        contents.torn = Some(TornTail { line, offset: at, bytes });
        if line == 1 {
            contents.identity = None;
        }
    }
    Ok(contents)
}

/// A [`Progress`] that appends every finished run to a journal before telling `inner`. When a write fails, it asks
/// the sweep to stop ([`Progress::cancelled`]); [`Journaled::failure`] then tells why.
pub struct Journaled<'a> {
    journal: &'a Journal,
    inner: &'a dyn Progress,
    failure: Mutex<Option<JournalError>>,
}

impl<'a> Journaled<'a> {
    /// Journals into `journal`, then tells `inner`.
    pub fn new(journal: &'a Journal, inner: &'a dyn Progress) -> Self {
        Self { journal, inner, failure: Mutex::new(None) }
    }

    /// The first write that failed, if any.
    pub fn failure(self) -> Option<JournalError> {
        self.failure.into_inner().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Option<JournalError>> {
        self.failure.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

impl Progress for Journaled<'_> {
    fn finished(&self, record: &RunRecord) {
        if let Err(error) = self.journal.append(record) {
            self.lock().get_or_insert(error);
        }
        self.inner.finished(record);
    }

    fn cancelled(&self) -> bool {
        self.lock().is_some() || self.inner.cancelled()
    }
}

#[cfg(test)]
mod tests;
