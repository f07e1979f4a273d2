//! Atomic writes and output directories.
//!
//! Every output file is written to a temporary file beside it (`.NAME.tmp-PID-N`) and renamed into place, so a
//! reader sees the old file or the complete new one, never a part. The temporaries in progress are registered, so
//! that a process interrupted by a signal can remove them ([`remove_temporaries`]) before it exits.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The directory exists and holds files.
    #[error("output directory {0} already exists and is not empty; pass --force to overwrite it")]
    Exists(PathBuf),
    /// The path exists and is not a directory.
    #[error("{0} exists and is not a directory")]
    NotADirectory(PathBuf),
    /// Nothing can be created where an output would go (a read-only file system, a directory without write
    /// permission, a pseudo-file system such as `/proc`, a parent directory that does not exist).
    #[error("cannot write {path}: nothing can be created in {at}: {source}")]
    NotWritable {
        /// The output directory or file asked for.
        path: PathBuf,
        /// The directory a new entry was tried in: the output directory itself, or the nearest of its parents that
        /// exists (for a file, its parent).
        at: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// An I/O error.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io { path: path.to_path_buf(), source }
}

/// Checks that `dir` can take outputs, leaving nothing behind: it does not exist, or is an empty directory, or
/// (with `force`) any directory, and a new entry can be made where it is or would be created. Commands call this
/// before they start working, and [`prepare_directory`] only when they write, so that bad input or an interrupted
/// run never leaves an output directory behind.
pub fn check_directory(dir: &Path, force: bool) -> Result<(), OutputError> {
    // An entry of the file system, followed or not: a link to nothing is there, and is no directory.
    let is_entry = |path: &Path| path.symlink_metadata().is_ok();
    if is_entry(dir) {
        if !dir.is_dir() {
            return Err(OutputError::NotADirectory(dir.to_path_buf()));
        }
        let mut entries = std::fs::read_dir(dir).map_err(io(dir))?;
        if entries.next().is_some() && !force {
            return Err(OutputError::Exists(dir.to_path_buf()));
        }
        return probe_writable(dir, dir);
    }
    // A path under an existing file can never become a directory.
    let mut ancestor = dir.parent();
    while let Some(path) = ancestor.filter(|p| !p.as_os_str().is_empty()) {
        if is_entry(path) {
            if !path.is_dir() {
                return Err(OutputError::NotADirectory(path.to_path_buf()));
            }
            return probe_writable(dir, path);
        }
        ancestor = path.parent();
    }
    probe_writable(dir, Path::new("."))
}

/// Checks, leaving nothing behind, that the file `path` can be written: its parent (`.` for a bare name) is an
/// existing directory in which a new entry can be made. For commands that write one named file (`--plot FILE`),
/// before they work.
pub fn check_file_destination(path: &Path) -> Result<(), OutputError> {
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if parent.exists() && !parent.is_dir() {
        return Err(OutputError::NotADirectory(parent.to_path_buf()));
    }
    probe_writable(path, parent)
}

/// Whether an entry can be made in `at` (the output `path` itself when it is an existing directory, or the nearest
/// of its parents that exists), found by making one and removing it at once: a command learns before it works, not
/// after a long run, that `--out /proc/run` or a read-only mount cannot take its outputs. Permission bits alone
/// would not say (root passes them, and `/proc` refuses every new entry whatever they say).
fn probe_writable(path: &Path, at: &Path) -> Result<(), OutputError> {
    let probe = at.join(format!(".resilient-probe-{}-{}", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed)));
    match std::fs::create_dir(&probe) {
        Ok(()) => {
            let _ = std::fs::remove_dir(&probe);
            Ok(())
        }
        Err(source) => Err(OutputError::NotWritable { path: path.to_path_buf(), at: at.to_path_buf(), source }),
    }
}

/// Makes `dir` ready for outputs: creates it, or accepts an existing empty one, or (with `force`) a non-empty one.
/// The directories it creates are registered: [`remove_temporaries`] removes those still empty.
pub fn prepare_directory(dir: &Path, force: bool) -> Result<(), OutputError> {
    check_directory(dir, force)?;
    if dir.exists() {
        return Ok(());
    }
    // The levels that do not exist yet, innermost first.
    let missing: Vec<PathBuf> =
        dir.ancestors().take_while(|p| !p.as_os_str().is_empty() && !p.exists()).map(Path::to_path_buf).collect();
    // Registered and created under the lock: a signal handler that takes it sees every directory this process made
    // (a directory created before its registration would outlive an interrupt between the two, empty).
    let mut registered = created();
    registered.extend(missing);
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    Ok(())
}

/// Like [`prepare_directory`], but an existing directory that holds nothing but files `own` recognises (a previous
/// run of the same command: its figures, its table) is accepted without `force`, and those files are overwritten.
/// Returns whether it was such a directory (so its files are the command's own, which it may remove).
pub fn prepare_directory_for(dir: &Path, force: bool, own: impl Fn(&str) -> bool) -> Result<bool, OutputError> {
    if let Ok(entries) = std::fs::read_dir(dir) {
        let mut entries = entries.peekable();
        if entries.peek().is_some() {
            let only_own = entries.all(|entry| {
                entry
                    .is_ok_and(|e| e.file_type().is_ok_and(|t| t.is_file()) && e.file_name().to_str().is_some_and(&own))
            });
            if only_own {
                probe_writable(dir, dir)?;
                return Ok(true);
            }
        }
    }
    prepare_directory(dir, force).map(|()| false)
}

/// Directories [`prepare_directory`] created, innermost first within each call.
static CREATED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn created() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    CREATED.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The temporaries being written now, for [`remove_temporaries`].
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Makes temporary names unique within the process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

fn registry() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    TEMPORARIES.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Removes every temporary file that is being written now and keeps new ones from being created; returns how many
/// were removed. Output directories created by [`prepare_directory`] that are still empty are removed too. For a signal handler that is about to end the process: afterwards no output file is half-written
/// and no temporary is left behind (a rename that has not happened yet fails, as the temporary is gone).
pub fn remove_temporaries() -> usize {
    let mut temporaries = registry();
    let mut removed = 0;
    for path in temporaries.drain(..) {
        if std::fs::remove_file(&path).is_ok() {
            removed += 1;
        }
    }
    // Directories this process created and left empty go too (`remove_dir` refuses a non-empty one).
    let directories = created();
    for dir in directories.iter() {
        let _ = std::fs::remove_dir(dir);
    }
    // Keep both locks: a writer blocked on them never creates its temporary or its directory. The process is about
    // to exit.
    std::mem::forget(temporaries);
    std::mem::forget(directories);
    removed
}

/// Removes the temporaries that other processes left in `dir` (`.NAME.tmp-PID-N`, as a process killed by SIGKILL
/// while writing leaves them), for a command that continues an interrupted run there; returns how many.
pub fn remove_stale_temporaries(dir: &Path) -> Result<usize, OutputError> {
    let own = std::process::id().to_string();
    let mut removed = 0;
    for entry in std::fs::read_dir(dir).map_err(io(dir))? {
        let entry = entry.map_err(io(dir))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some((_, suffix)) = name.strip_prefix('.').and_then(|rest| rest.rsplit_once(".tmp-")) else { continue };
        let Some((pid, n)) = suffix.split_once('-') else { continue };
        let digits = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
        if digits(pid) && digits(n) && pid != own && entry.file_type().is_ok_and(|t| t.is_file()) {
            std::fs::remove_file(entry.path()).map_err(io(&entry.path()))?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// Writes `contents` to `path` through a temporary file in the same directory and a rename, so readers see the
/// old file or the complete new one, never a part.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), OutputError> {
    write_atomic_with(path, |writer| writer.write_all(contents))
}

/// Like [`write_atomic`], with the contents streamed by `write` into a buffered writer (no copy of a large output
/// in memory).
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), OutputError> {
    let directory = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
    let temporary = directory.join(format!(".{name}.tmp-{}-{unique}", std::process::id()));
    let file = {
        // Registered before it exists, under the lock: a signal handler that holds the lock sees every temporary.
        let mut temporaries = registry();
        let file = std::fs::File::create(&temporary).map_err(io(&temporary))?;
        temporaries.push(temporary.clone());
        file
    };
    let result = (|| {
        let mut writer = BufWriter::with_capacity(1 << 16, file);
        write(&mut writer).map_err(io(&temporary))?;
        inject_panic();
        let file =
            writer.into_inner().map_err(|e| OutputError::Io { path: temporary.clone(), source: e.into_error() })?;
        file.sync_all().map_err(io(&temporary))?;
        drop(file);
        std::fs::rename(&temporary, path).map_err(io(path))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    registry().retain(|p| p != &temporary);
    result
}

/// Test hook of the command line's panic report: with `RESILIENT_INJECT_PANIC=write` in the environment, every
/// write panics after its temporary file is written and before it is renamed into place.
fn inject_panic() {
    static INJECTED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    if *INJECTED.get_or_init(|| std::env::var("RESILIENT_INJECT_PANIC").is_ok_and(|v| v == "write")) {
        panic!("RESILIENT_INJECT_PANIC=write");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_and_directory_rules() {
        let base = std::env::temp_dir().join(format!("resilient-output-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        check_directory(&base, false).unwrap();
        assert!(!base.exists(), "checking creates nothing");
        prepare_directory(&base, false).unwrap();
        check_directory(&base, false).unwrap();
        check_directory(&base.join("new/deeper"), false).unwrap();
        assert_eq!(std::fs::read_dir(&base).unwrap().count(), 0, "the check's probe leaves nothing behind");
        let file = base.join("a.txt");
        write_atomic(&file, b"hello").unwrap();
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "hello");
        write_atomic(&file, b"world").unwrap();
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "world");
        assert_eq!(std::fs::read_dir(&base).unwrap().count(), 1, "no temporary file left behind");
        assert!(matches!(prepare_directory(&base, false), Err(OutputError::Exists(_))));
        assert!(matches!(check_directory(&base, false), Err(OutputError::Exists(_))));
        prepare_directory(&base, true).unwrap();
        assert!(matches!(prepare_directory(&file, true), Err(OutputError::NotADirectory(_))));
        // Under a file: refused by the check already.
        assert!(matches!(check_directory(&file.join("sub/dir"), false), Err(OutputError::NotADirectory(_))));
        // A link to nothing is no directory, and nothing can be made under it.
        #[cfg(unix)]
        {
            let dangling = base.join("dangling");
            std::os::unix::fs::symlink(base.join("nowhere"), &dangling).unwrap();
            assert!(matches!(check_directory(&dangling, true), Err(OutputError::NotADirectory(_))));
            assert!(matches!(check_directory(&dangling.join("run"), true), Err(OutputError::NotADirectory(_))));
        }
        std::fs::remove_dir_all(&base).unwrap();
    }

    /// `/proc` takes no new entry whatever its permission bits say (and root passes those): the check finds out.
    #[test]
    #[cfg(target_os = "linux")]
    fn a_place_nothing_can_be_created_in_is_refused_by_the_check() {
        let dir = Path::new("/proc/resilient-output-test/run");
        match check_directory(dir, false) {
            Err(OutputError::NotWritable { path: refused, at, .. }) => {
                assert_eq!((refused.as_path(), at.as_path()), (dir, Path::new("/proc")));
            }
            other => panic!("expected NotWritable, got {other:?}"),
        }
        let message = check_directory(dir, false).unwrap_err().to_string();
        assert!(
            message.starts_with("cannot write /proc/resilient-output-test/run: nothing can be created in /proc: "),
            "{message}"
        );
        let file = Path::new("/proc/figure.png");
        assert!(matches!(check_file_destination(file), Err(OutputError::NotWritable { .. })));
        let missing = std::env::temp_dir().join(format!("resilient-output-missing-{}/figure.png", std::process::id()));
        assert!(matches!(check_file_destination(&missing), Err(OutputError::NotWritable { .. })), "no parent");
        check_file_destination(&std::env::temp_dir().join("figure.png")).unwrap();
    }

    #[test]
    fn stale_temporaries_of_other_processes_are_removed() {
        let base = std::env::temp_dir().join(format!("resilient-output-stale-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        prepare_directory(&base, false).unwrap();
        let own = format!(".results.csv.tmp-{}-3", std::process::id());
        let names = [".results.csv.tmp-4242-0", ".sweep.json.tmp-7-12", "results.csv", ".hidden", ".x.tmp-12", &own];
        for name in names {
            std::fs::write(base.join(name), b"x").unwrap();
        }
        assert_eq!(remove_stale_temporaries(&base).unwrap(), 2);
        let mut left: Vec<String> =
            std::fs::read_dir(&base).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        left.sort();
        let mut expected = vec![own.clone(), ".hidden".into(), ".x.tmp-12".into(), "results.csv".into()];
        expected.sort();
        assert_eq!(left, expected);
        std::fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let base = std::env::temp_dir().join(format!("resilient-output-fail-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        prepare_directory(&base, false).unwrap();
        let file = base.join("table.csv");
        write_atomic(&file, b"old\n").unwrap();
        let result = write_atomic_with(&file, |w| {
            w.write_all(b"half of a new ")?;
            Err(std::io::Error::other("interrupted"))
        });
        assert!(matches!(result, Err(OutputError::Io { .. })));
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "old\n");
        assert_eq!(std::fs::read_dir(&base).unwrap().count(), 1, "the temporary is removed");
        assert!(!registry().iter().any(|p| p.starts_with(&base)));
        std::fs::remove_dir_all(&base).unwrap();
    }
}
