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

use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::{Progress, RunPoint, RunRecord, Shard, SweepPlan, columns};
use resilient_output::sha256_hex;

/// The journal's file name inside a sweep's output directory.
pub const JOURNAL: &str = "runs.journal";
/// The format tag of the header line.
pub const JOURNAL_FORMAT: &str = "resilient-journal/1";
/// The journal is synced to the disk at least every this many records.
pub const SYNC_RECORDS: usize = 32;
/// … or with the first record that comes this long after the previous sync.
pub const SYNC_INTERVAL: Duration = Duration::from_secs(1);

/// Hex digits of the check at the end of each line.
const CHECK_DIGITS: usize = 16;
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

/// An `f64` written as the 16 hex digits of its bits.
#[derive(Debug, Clone, Copy)]
struct Bits(f64);

impl Serialize for Bits {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&format!("{:016x}", self.0.to_bits()))
    }
}

impl<'de> Deserialize<'de> for Bits {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = <std::borrow::Cow<'de, str>>::deserialize(deserializer)?;
        if text.len() != 16 {
            return Err(serde::de::Error::custom(format!("`{text}` is not 16 hex digits")));
        }
        u64::from_str_radix(&text, 16)
            .map(|bits| Bits(f64::from_bits(bits)))
            .map_err(|_| serde::de::Error::custom(format!("`{text}` is not 16 hex digits")))
    }
}

fn bits(value: Option<f64>) -> Option<Bits> {
    value.map(Bits)
}

fn value(bits: Option<Bits>) -> Option<f64> {
    bits.map(|b| b.0)
}

/// The header line's payload.
#[derive(Serialize, Deserialize)]
struct Header {
    format: String,
    #[serde(flatten)]
    identity: SweepIdentity,
}

/// A record line's payload: a [`RunRecord`] with every `f64` as its bits.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    run: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    windows: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    start: Option<Bits>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    duration: Option<Bits>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    resting: Option<Bits>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    delay: Option<Bits>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    channels: Option<Vec<usize>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    magnitude: Option<Bits>,
    converged: bool,
    diverged_at: Option<Bits>,
    diverged_state: Option<String>,
    end_time: Bits,
    max_abs_state: Bits,
    tail_error: Option<Bits>,
    mse: Vec<Bits>,
    steps: u64,
}

impl Entry {
    fn of(record: &RunRecord) -> Self {
        let p = &record.point;
        Self {
            run: record.run,
            windows: p.windows,
            start: bits(p.start),
            duration: bits(p.duration),
            resting: bits(p.resting),
            delay: bits(p.delay),
            channels: p.channels.clone(),
            magnitude: bits(p.magnitude),
            converged: record.converged,
            diverged_at: bits(record.diverged_at),
            diverged_state: record.diverged_state.clone(),
            end_time: Bits(record.end_time),
            max_abs_state: Bits(record.max_abs_state),
            tail_error: bits(record.tail_error),
            mse: record.mse.iter().map(|&v| Bits(v)).collect(),
            steps: record.steps,
        }
    }

    fn record(self) -> RunRecord {
        RunRecord {
            run: self.run,
            point: RunPoint {
                windows: self.windows,
                start: value(self.start),
                duration: value(self.duration),
                resting: value(self.resting),
                delay: value(self.delay),
                channels: self.channels,
                magnitude: value(self.magnitude),
            },
            converged: self.converged,
            diverged_at: value(self.diverged_at),
            diverged_state: self.diverged_state,
            end_time: self.end_time.0,
            max_abs_state: self.max_abs_state.0,
            tail_error: value(self.tail_error),
            mse: self.mse.into_iter().map(|b| b.0).collect(),
            steps: self.steps,
        }
    }
}

/// `payload` as a journal line: the payload, a space, its check, a newline.
fn line(payload: &[u8]) -> Vec<u8> {
    let mut line = Vec::with_capacity(payload.len() + CHECK_DIGITS + 2);
    line.extend_from_slice(payload);
    line.push(b' ');
    line.extend_from_slice(&sha256_hex(payload).as_bytes()[..CHECK_DIGITS]);
    line.push(b'\n');
    line
}

/// The payload of a complete line whose check holds.
fn payload(line: &[u8]) -> Option<&[u8]> {
    let body = line.strip_suffix(b"\n")?;
    let split = body.len().checked_sub(CHECK_DIGITS + 1)?;
    let (payload, check) = (&body[..split], &body[split..]);
    (check[0] == b' ' && check[1..] == sha256_hex(payload).as_bytes()[..CHECK_DIGITS]).then_some(payload)
}

/// The journal line of `record`.
fn record_line(record: &RunRecord) -> Vec<u8> {
    line(&serde_json::to_vec(&Entry::of(record)).expect("a record serializes"))
}

fn header_line(identity: &SweepIdentity) -> Vec<u8> {
    let header = Header { format: JOURNAL_FORMAT.into(), identity: identity.clone() };
    line(&serde_json::to_vec(&header).expect("a header serializes"))
}

/// Reads the next line of at most `limit` bytes into `buffer` (a longer one is read to its end but not kept: it
/// cannot pass its check). Returns the line's length in bytes, 0 at the end of the file.
fn next_line(reader: &mut impl BufRead, limit: u64, buffer: &mut Vec<u8>) -> std::io::Result<u64> {
    buffer.clear();
    let mut length = reader.by_ref().take(limit).read_until(b'\n', buffer)? as u64;
    if length == limit && buffer.last() != Some(&b'\n') {
        let mut rest = Vec::new();
        loop {
            rest.clear();
            let n = reader.by_ref().take(1 << 20).read_until(b'\n', &mut rest)?;
            length += n as u64;
            if n == 0 || rest.last() == Some(&b'\n') {
                break;
            }
        }
        buffer.clear();
    }
    Ok(length)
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

/// The state behind the writer's lock.
#[derive(Debug)]
struct WriterState {
    /// The file's length: every line written so far, complete.
    length: u64,
    unsynced: usize,
    last_sync: Instant,
    /// The first write error: no line is written after it (so that a partial line can only be the last).
    failed: Option<String>,
}

/// A journal open for appending, shared by the worker threads of a sweep.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: File,
    state: Mutex<WriterState>,
}

impl Journal {
    /// Starts a new journal at `path` for `identity`'s sweep (an earlier file there is replaced), with its header
    /// synced to the disk together with the directory entry.
    pub fn create(path: &Path, identity: &SweepIdentity) -> Result<Self, JournalError> {
        let io = |source| JournalError::Io { path: path.to_path_buf(), source };
        let mut file = OpenOptions::new().write(true).create(true).truncate(true).open(path).map_err(io)?;
        let header = header_line(identity);
        file.write_all(&header).map_err(io)?;
        file.sync_all().map_err(io)?;
        sync_directory(path);
        Ok(Self::writer(path, file, header.len() as u64))
    }

    /// Continues the journal at `path`, read as `contents` (and checked against `identity`): a torn last line is cut
    /// off, and an empty journal gets `identity`'s header, before anything is appended.
    pub fn resume(path: &Path, contents: &JournalContents, identity: &SweepIdentity) -> Result<Self, JournalError> {
        if contents.identity.is_none() {
            return Self::create(path, identity);
        }
        let io = |source| JournalError::Io { path: path.to_path_buf(), source };
        let file = OpenOptions::new().append(true).open(path).map_err(io)?;
        if file.metadata().map_err(io)?.len() != contents.intact_length {
            file.set_len(contents.intact_length).map_err(io)?;
            file.sync_all().map_err(io)?;
        }
        Ok(Self::writer(path, file, contents.intact_length))
    }

    fn writer(path: &Path, file: File, length: u64) -> Self {
        let state = WriterState { length, unsynced: 0, last_sync: Instant::now(), failed: None };
        Self { path: path.to_path_buf(), file, state: Mutex::new(state) }
    }

    /// The journal's file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends `record` (one `write`), and syncs the file when a batch is due (see the module's documentation).
    /// After a failed write nothing more is appended: the failed line is cut off again where possible, and every
    /// later call returns the first error.
    pub fn append(&self, record: &RunRecord) -> Result<(), JournalError> {
        let line = record_line(record);
        let io = |source| JournalError::Io { path: self.path.clone(), source };
        let mut state = self.state.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(message) = &state.failed {
            return Err(io(std::io::Error::other(message.clone())));
        }
        if let Err(error) = (&self.file).write_all(&line) {
            let _ = self.file.set_len(state.length);
            state.failed = Some(error.to_string());
            return Err(io(error));
        }
        state.length += line.len() as u64;
        state.unsynced += 1;
        let due = state.unsynced >= SYNC_RECORDS || state.last_sync.elapsed() >= SYNC_INTERVAL;
        if due {
            state.unsynced = 0;
            state.last_sync = Instant::now();
        }
        drop(state);
        if due {
            self.file.sync_data().map_err(io)?;
        }
        Ok(())
    }

    /// Syncs every record written so far to the disk.
    pub fn sync(&self) -> Result<(), JournalError> {
        self.file.sync_data().map_err(|source| JournalError::Io { path: self.path.clone(), source })
    }

    /// Removes the journal: the sweep's outputs are written.
    pub fn remove(self) -> Result<(), JournalError> {
        let path = self.path.clone();
        drop(self.file);
        std::fs::remove_file(&path).map_err(|source| JournalError::Io { path: path.clone(), source })?;
        sync_directory(&path);
        Ok(())
    }
}

/// Syncs the directory that holds `path`, so that the file's creation or removal is on the disk too. Best effort:
/// some file systems do not sync directories, and the journal's records do not depend on it.
fn sync_directory(path: &Path) {
    let directory = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if let Ok(dir) = File::open(directory) {
        let _ = dir.sync_all();
    }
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
