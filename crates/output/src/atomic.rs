//! Atomic writes and output directories.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The directory exists and holds files.
    #[error("output directory {0} already exists and is not empty; pass --force to overwrite it")]
    Exists(PathBuf),
    /// The path exists and is not a directory.
    #[error("{0} exists and is not a directory")]
    NotADirectory(PathBuf),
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

/// Makes `dir` ready for outputs: creates it, or accepts an existing empty one, or (with `force`) a non-empty one.
pub fn prepare_directory(dir: &Path, force: bool) -> Result<(), OutputError> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(OutputError::NotADirectory(dir.to_path_buf()));
        }
        let mut entries = std::fs::read_dir(dir).map_err(io(dir))?;
        if entries.next().is_some() && !force {
            return Err(OutputError::Exists(dir.to_path_buf()));
        }
        Ok(())
    } else {
        std::fs::create_dir_all(dir).map_err(io(dir))
    }
}

/// Writes `contents` to `path` through a temporary file in the same directory and a rename, so readers see the
/// old file or the complete new one, never a part.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), OutputError> {
    let directory = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temporary = directory.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&temporary).map_err(io(&temporary))?;
        file.write_all(contents).map_err(io(&temporary))?;
        file.sync_all().map_err(io(&temporary))?;
        std::fs::rename(&temporary, path).map_err(io(path))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_and_directory_rules() {
        let base = std::env::temp_dir().join(format!("resilient-output-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        prepare_directory(&base, false).unwrap();
        let file = base.join("a.txt");
        write_atomic(&file, b"hello").unwrap();
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "hello");
        write_atomic(&file, b"world").unwrap();
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "world");
        assert_eq!(std::fs::read_dir(&base).unwrap().count(), 1, "no temporary file left behind");
        assert!(matches!(prepare_directory(&base, false), Err(OutputError::Exists(_))));
        prepare_directory(&base, true).unwrap();
        assert!(matches!(prepare_directory(&file, true), Err(OutputError::NotADirectory(_))));
        std::fs::remove_dir_all(&base).unwrap();
    }
}
