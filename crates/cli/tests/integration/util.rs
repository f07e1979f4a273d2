//! The harness every CLI test uses: the real binary, temporary directories, repository paths.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

pub use resilient_test_support::temp::TempDir;

/// Runs the real binary.
pub fn resilient(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_resilient")).args(args).output().expect("the binary runs")
}

/// Starts the real binary, standard output and error piped.
pub fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_resilient"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts")
}

/// Sends `signal` (`TERM`, `KILL`, …) to a running child.
pub fn send_signal(child: &Child, signal: &str) {
    let sent = Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status().expect("kill runs");
    assert!(sent.success(), "kill -{signal} {}", child.id());
}

/// The files of `dir`, sorted; none may be a temporary.
pub fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert!(names.iter().all(|n| !n.contains(".tmp-")), "a temporary file was left: {names:?}");
    names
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
