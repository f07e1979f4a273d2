//! Appending to a journal: one writer (an advisory lock), one `write` per record, syncs in batches.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use super::format::{header_line, record_line};
use super::{JournalContents, JournalError, SYNC_INTERVAL, SYNC_RECORDS, SweepIdentity};
use crate::sweep::RunRecord;

/// The state behind the writer's lock.
#[derive(Debug)]
pub(super) struct WriterState {
    /// The file's length: every line written so far, complete.
    length: u64,
    pub(super) unsynced: usize,
    pub(super) last_sync: Instant,
    /// The first write error: no line is written after it (so that a partial line can only be the last).
    failed: Option<String>,
}

/// A journal open for appending, shared by the worker threads of a sweep.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: File,
    pub(super) state: Mutex<WriterState>,
}

impl Journal {
    /// Starts a new journal at `path` for `identity`'s sweep (an earlier file there is replaced), with its header
    /// synced to the disk together with the directory entry.
    pub fn create(path: &Path, identity: &SweepIdentity) -> Result<Self, JournalError> {
        let io = |source| JournalError::Io { path: path.to_path_buf(), source };
        // Emptied only once locked: a journal another process appends to is left alone.
        let mut file = OpenOptions::new().write(true).create(true).truncate(false).open(path).map_err(io)?;
        lock(&file, path)?;
        file.set_len(0).map_err(io)?;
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
        lock(&file, path)?;
        if file.metadata().map_err(io)?.len() != contents.intact_length {
            file.set_len(contents.intact_length).map_err(io)?;
            file.sync_all().map_err(io)?;
        }
        Ok(Self::writer(path, file, contents.intact_length))
    }

    pub(super) fn writer(path: &Path, file: File, length: u64) -> Self {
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

/// Takes the journal's advisory lock (`flock`, released when the file is closed or the process ends, however it
/// ends), so that two processes never append to one journal.
#[cfg(unix)]
fn lock(file: &File, path: &Path) -> Result<(), JournalError> {
    use std::os::unix::io::AsRawFd;
    // SAFETY: `flock` on the descriptor of `file`, which stays open for the call.
    if unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) } == 0 {
        return Ok(());
    }
    let error = std::io::Error::last_os_error();
    if error.kind() == std::io::ErrorKind::WouldBlock {
        return Err(JournalError::Busy { path: path.to_path_buf() });
    }
    Err(JournalError::Io { path: path.to_path_buf(), source: error })
}

/// No advisory lock where there is no `flock`.
#[cfg(not(unix))]
fn lock(_file: &File, _path: &Path) -> Result<(), JournalError> {
    Ok(())
}

/// Syncs the directory that holds `path`, so that the file's creation or removal is on the disk too. Best effort:
/// some file systems do not sync directories, and the journal's records do not depend on it.
fn sync_directory(path: &Path) {
    let directory = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if let Ok(dir) = File::open(directory) {
        let _ = dir.sync_all();
    }
}
