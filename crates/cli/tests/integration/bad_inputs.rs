//! The bad-input corpus of the repository (`tests/bad-inputs/*.case`) through the real binary: each case's command
//! line exits with its code and its message fragments, prints one `error:` message and no panic, creates no output
//! directory (`{out}`) and leaves an existing one (`{full}`) exactly as it was.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad-inputs")
}

struct Case {
    name: String,
    args: String,
    exit: i32,
    expect: Vec<String>,
}

fn cases() -> Vec<Case> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(corpus_dir())
        .expect("tests/bad-inputs exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "case"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            let field = |key: &'static str| text.lines().filter_map(move |l| l.strip_prefix(key)).map(str::trim);
            let name = path.file_stem().unwrap().to_string_lossy().into_owned();
            let args = field("args:").next().unwrap_or_else(|| panic!("{name}: no `args:` line")).to_string();
            let exit = field("exit:").next().unwrap_or_else(|| panic!("{name}: no `exit:` line")).parse().unwrap();
            let expect: Vec<String> = field("expect:").map(str::to_string).collect();
            assert!(!expect.is_empty(), "{name}: no `expect:` line");
            Case { name, args, exit, expect }
        })
        .collect()
}

/// Every file under `dir` with its contents.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path.clone());
                files.insert(path, Vec::new());
            } else {
                files.insert(path.clone(), std::fs::read(&path).unwrap());
            }
        }
    }
    files
}

/// A case that takes longer than this has lost its way (bad input is refused before anything long runs).
const TIMEOUT: std::time::Duration = std::time::Duration::from_secs(60);

/// Runs the binary from the corpus directory; `None` (and the process killed) when it outlives [`TIMEOUT`].
fn run_with_timeout(args: &[String]) -> Option<std::process::Output> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_resilient"))
        .args(args)
        .current_dir(corpus_dir())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let started = std::time::Instant::now();
    while child.try_wait().expect("waiting works").is_none() {
        if started.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    Some(child.wait_with_output().expect("the output is read"))
}

#[test]
fn every_bad_input_exits_with_its_code_and_message_and_writes_nothing() {
    let cases = cases();
    assert!(cases.len() >= 30, "only {} cases", cases.len());
    let fixtures = snapshot(&corpus_dir());
    let scratch = std::env::temp_dir().join(format!("resilient-bad-inputs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    let mut failures = Vec::new();
    for case in &cases {
        let base = scratch.join(&case.name);
        let out = base.join("out");
        let full = base.join("full");
        std::fs::create_dir_all(full.join("previous")).unwrap();
        std::fs::write(full.join("sentinel.txt"), "an earlier run's output\n").unwrap();
        std::fs::write(full.join("previous/results.csv"), "run\n0\n").unwrap();
        let before = snapshot(&full);
        let args: Vec<String> = case
            .args
            .split_whitespace()
            .map(|a| a.replace("{out}", out.to_str().unwrap()).replace("{full}", full.to_str().unwrap()))
            .collect();
        let Some(run) = run_with_timeout(&args) else {
            failures.push(format!("{}: still running after {} s\n  args: {}", case.name, TIMEOUT.as_secs(), case.args));
            continue;
        };
        let stderr = String::from_utf8_lossy(&run.stderr);
        let mut problems = Vec::new();
        if run.status.code() != Some(case.exit) {
            problems.push(format!("exit {:?}, expected {}", run.status.code(), case.exit));
        }
        if !stderr.contains("error: ") {
            problems.push("no `error:` message".to_string());
        }
        if stderr.contains("panicked") {
            problems.push("panicked".to_string());
        }
        for fragment in &case.expect {
            if !stderr.contains(fragment.as_str()) {
                problems.push(format!("`{fragment}` not in the message"));
            }
        }
        if out.exists() {
            problems.push("created the output directory".to_string());
        }
        if snapshot(&full) != before {
            problems.push("changed the existing output directory".to_string());
        }
        if !problems.is_empty() {
            failures.push(format!("{}: {}\n  args: {}\n  stderr: {stderr}", case.name, problems.join("; "), case.args));
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    assert!(snapshot(&corpus_dir()) == fixtures, "a case changed the corpus directory");
    assert!(failures.is_empty(), "{} of {} cases failed:\n{}", failures.len(), cases.len(), failures.join("\n"));
}

#[test]
fn the_corpus_covers_every_command_and_both_failure_codes() {
    let cases = cases();
    for command in ["simulate", "check", "bounds", "threshold", "sweep", "merge", "map", "bench", "bench-sweep"] {
        assert!(cases.iter().any(|c| c.args.split_whitespace().next() == Some(command)), "no case for `{command}`");
    }
    assert!(cases.iter().any(|c| c.exit == 1), "no failed-run case");
    assert!(cases.iter().filter(|c| c.exit == 2).count() >= 30);
}
