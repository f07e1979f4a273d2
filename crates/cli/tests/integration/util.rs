//! The harness every CLI test uses: the real binary, temporary directories, repository paths.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub use resilient_test_support::temp::TempDir;

/// Runs the real binary.
pub fn resilient(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_resilient")).args(args).output().expect("the binary runs")
}

/// Bytes as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A path as a command-line argument.
pub fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The repository's root.
pub fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A file of the repository as a command-line argument.
pub fn file(relative: &str) -> String {
    repository().join(relative).to_string_lossy().into_owned()
}

/// Same as [`file`] (the name the exit-code tests use).
pub fn repository_file(relative: &str) -> String {
    file(relative)
}
