//! Exit codes of every command through the real binary (0 success, 1 the run failed, 2 bad input), the run
//! manifest beside every output, and interrupted runs (SIGTERM) that leave no half-written file.

use crate::util::*;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn code(output: &Output) -> Option<i32> {
    output.status.code()
}

fn manifest(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("manifest.json")).expect("a manifest.json");
    serde_json::from_str(&text).expect("valid JSON")
}

fn sha256(path: &str) -> String {
    let out = Command::new("sha256sum").arg(path).output().expect("sha256sum runs");
    String::from_utf8_lossy(&out.stdout).split_whitespace().next().unwrap().to_string()
}

#[test]
fn every_command_exits_0_on_success() {
    let dir = TempDir::created("success");
    let sweep = repository_file("tests/bad-inputs/files/sweep-ok.toml");
    // Each with a fragment its output must hold.
    let runs: Vec<(&str, Vec<String>, &str)> = vec![
        ("help", vec!["--help".into()], "Usage: resilient <COMMAND>"),
        ("version", vec!["--version".into()], concat!("resilient ", env!("CARGO_PKG_VERSION"))),
        ("check", vec!["check".into(), "paper:baseline".into()], "paper:baseline is valid"),
        (
            "check file",
            vec!["check".into(), repository_file("scenarios/examples/third-order-arm.toml")],
            "third-order-arm.toml is valid",
        ),
        (
            "simulate",
            vec!["simulate".into(), "paper:baseline".into(), "--horizon".into(), "0.05".into()],
            "verdict: bounded but not converged",
        ),
        ("simulate --list", vec!["simulate".into(), "--list".into()], "paper:sufficient-resting"),
        (
            "bounds",
            vec!["bounds".into(), "paper:baseline".into(), "--box".into(), "2".into(), "--samples".into(), "64".into()],
            "t_d* ",
        ),
        (
            "threshold",
            [
                "threshold",
                "paper:bounded-duration",
                "--vary",
                "duration",
                "--horizon",
                "1",
                "--points",
                "3",
                "--tol",
                "0.1",
            ]
            .map(String::from)
            .to_vec(),
            "threshold search: paper:bounded-duration",
        ),
        ("sweep", vec!["sweep".into(), sweep.clone(), "--out".into(), path(&dir.join("sweep")).into()], "results.csv"),
        (
            "map",
            [
                "map",
                "paper:bounded-duration",
                "--x",
                "duration",
                "--y",
                "delay",
                "--x-range",
                "0.1:0.2:2",
                "--y-range",
                "0.1:0.2:2",
                "--horizon",
                "0.05",
                "--out",
                path(&dir.join("map")),
            ]
            .map(String::from)
            .to_vec(),
            "map.png",
        ),
        (
            "bench scale",
            ["bench", "scale", "--sizes", "10", "--horizon", "0.05"].map(String::from).to_vec(),
            "ns/step/subsystem",
        ),
        (
            "bench scale --repeat",
            ["bench", "scale", "--sizes", "10,20", "--horizon", "0.05", "--repeat", "3"].map(String::from).to_vec(),
            "median wall time of 3 runs per size",
        ),
        (
            "bench precision",
            ["bench", "precision", "--horizon", "0.05", "--repeat", "1"].map(String::from).to_vec(),
            "reference DP5 rtol 1e-13",
        ),
        (
            "bench-sweep",
            ["bench-sweep", "--runs", "2", "--repeats", "1", "--horizon", "0.05"].map(String::from).to_vec(),
            "speed-up  efficiency",
        ),
    ];
    for (name, args, fragment) in &runs {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = resilient(&args);
        assert_eq!(code(&out), Some(0), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(stdout.contains(fragment), "{name}: `{fragment}` not in {stdout}");
    }
    // Shards and their merge.
    for k in ["1/2", "2/2"] {
        let shard = dir.join(&format!("shard{}", &k[..1]));
        let out = resilient(&["sweep", &sweep, "--shard", k, "--out", path(&shard)]);
        assert_eq!(code(&out), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let out =
        resilient(&["merge", path(&dir.join("shard1")), path(&dir.join("shard2")), "--out", path(&dir.join("merged"))]);
    assert_eq!(code(&out), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(
        std::fs::read(dir.join("merged/results.csv")).unwrap(),
        std::fs::read(dir.join("sweep/results.csv")).unwrap()
    );
    // A manifest beside every output, listing it, naming the inputs with their hashes, with settings and seeds.
    for (out_dir, outputs) in [
        ("sweep", vec!["results.csv", "sweep.json"]),
        ("shard1", vec!["results.csv", "sweep.json"]),
        ("merged", vec!["results.csv", "sweep.json"]),
        ("map", vec!["map.csv", "map.svg", "map.png"]),
    ] {
        let path = dir.join(out_dir);
        let mut expected: Vec<String> = outputs.iter().map(|s| s.to_string()).collect();
        expected.push("manifest.json".into());
        expected.sort();
        assert_eq!(listing(&path), expected, "{out_dir}");
        let manifest = manifest(&path);
        assert_eq!(manifest["version"], env!("CARGO_PKG_VERSION"));
        assert!(manifest["git_commit"].as_str().is_some_and(|c| !c.is_empty()));
        assert!(manifest["command"].as_str().unwrap().contains(out_dir));
        assert_eq!(manifest["outputs"].as_array().unwrap().len(), outputs.len(), "{out_dir}");
        assert!(manifest["seeds"].is_array());
    }
    let sweep_manifest = manifest(&dir.join("sweep"));
    assert_eq!(sweep_manifest["scenarios"][0]["sha256"], sha256(&sweep).as_str());
    assert_eq!(sweep_manifest["scenarios"][1]["name"], "paper:bounded-duration");
    assert_eq!(sweep_manifest["settings"]["base"]["horizon"], 0.02);
    assert_eq!(sweep_manifest["settings"]["sweep"]["total_runs"], 3);
    let merged = manifest(&dir.join("merged"));
    assert_eq!(merged["scenarios"][0]["sha256"], sha256(path(&dir.join("shard1/results.csv"))).as_str());
    let map = manifest(&dir.join("map"));
    assert_eq!(map["settings"]["x"]["values"], serde_json::json!([0.1, 0.2]));
    assert_eq!(map["settings"]["base"]["integrator"]["dt"], 0.001);
}

#[test]
fn simulate_writes_a_manifest_with_the_file_hash_and_seeds_and_replaces_it_with_force() {
    let dir = TempDir::created("manifest");
    let file = repository_file("scenarios/examples/kind-noise.toml");
    let out_dir = dir.join("run");
    let out = resilient(&["simulate", &file, "--horizon", "3", "--out", path(&out_dir)]);
    assert_eq!(code(&out), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(listing(&out_dir), ["manifest.json", "summary.json", "trajectory.csv"]);
    let first = manifest(&out_dir);
    assert_eq!(first["scenarios"][0]["sha256"], sha256(&file).as_str());
    assert_eq!(first["settings"]["horizon"], 3.0);
    assert_eq!(first["settings"]["schedule"][0]["kind"], "noise");
    assert!(!first["seeds"].as_array().unwrap().is_empty(), "the noise kind's seed");
    // Without --force: refused before the run (exit 2), nothing changed.
    let before = std::fs::read(out_dir.join("trajectory.csv")).unwrap();
    let out = resilient(&["simulate", "paper:baseline", "--horizon", "0.05", "--out", path(&out_dir)]);
    assert_eq!(code(&out), Some(2));
    assert!(String::from_utf8_lossy(&out.stdout).is_empty(), "refused before the run");
    assert_eq!(std::fs::read(out_dir.join("trajectory.csv")).unwrap(), before);
    // With --force: every file replaced, the manifest too.
    let out = resilient(&["simulate", "paper:baseline", "--horizon", "0.05", "--out", path(&out_dir), "--force"]);
    assert_eq!(code(&out), Some(0));
    let second = manifest(&out_dir);
    assert_eq!(second["scenarios"][0]["name"], "paper:baseline");
    assert!(second["scenarios"][0]["sha256"].is_null());
    assert_ne!(std::fs::read(out_dir.join("trajectory.csv")).unwrap(), before);
}

#[test]
fn a_failed_run_exits_1_and_bad_input_exits_2() {
    let out = resilient(&["simulate", "paper:bounded-duration", "--horizon", "3.5", "--fail-on-divergence"]);
    assert_eq!(code(&out), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("DIVERGED"));
    let out = resilient(&["simulate", "paper:bounded-duration", "--horizon", "3.5"]);
    assert_eq!(code(&out), Some(0), "divergence alone is a result, not a failure");
    for args in [vec!["simulate"], vec!["frobnicate"], vec!["sweep", "x.toml"], vec!["threshold", "paper:baseline"]] {
        assert_eq!(code(&resilient(&args)), Some(2), "{args:?}");
    }
}

/// Starts `args`, waits for a line of its standard output containing `marker`, sends SIGTERM after `delay`.
#[cfg(unix)]
fn interrupt(args: &[&str], marker: &str, delay: std::time::Duration) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_resilient"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let seen = lines.by_ref().map_while(Result::ok).any(|line| line.contains(marker));
    assert!(seen, "`{marker}` never printed");
    std::thread::sleep(delay);
    let killed = Command::new("kill").args(["-TERM", &child.id().to_string()]).status().expect("kill runs");
    assert!(killed.success());
    let output = child.wait_with_output().unwrap();
    (output.status.code(), String::from_utf8_lossy(&output.stderr).into_owned())
}

#[cfg(unix)]
#[test]
fn an_interrupted_sweep_leaves_its_journal_and_no_output() {
    let dir = TempDir::created("interrupt-sweep");
    let file = dir.join("long.toml");
    std::fs::write(
        &file,
        "base = \"paper:sufficient-resting\"\n[grid]\ndelay = { from = 0.1, to = 0.2, count = 400 }\n",
    )
    .unwrap();
    let out_dir = dir.join("out");
    let (code, stderr) = interrupt(
        &["sweep", path(&file), "--out", path(&out_dir), "--yes"],
        "runs on",
        std::time::Duration::from_millis(200),
    );
    assert_eq!(code, Some(143), "{stderr}");
    assert!(stderr.contains("interrupted by SIGTERM"), "{stderr}");
    assert!(stderr.contains(&format!("run the same command with --resume {} to continue", out_dir.display())));
    // The first run is journaled as the others start: the journal is the only file, the table is written at the end.
    assert_eq!(listing(&out_dir), ["runs.journal"]);
}

#[cfg(unix)]
#[test]
fn an_interrupted_write_leaves_complete_files_or_none_and_no_temporary() {
    let dir = TempDir::created("interrupt-write");
    // 150001 rows of 9 columns (~24 MB): SIGTERM at several moments of the writing.
    let mut caught_writing = 0;
    for (attempt, millis) in [0u64, 2, 5, 10, 20, 40].into_iter().enumerate() {
        let out_dir = dir.join(&format!("run{attempt}"));
        let args = ["simulate", "paper:baseline", "--sample", "1e-4", "--record", "1", "--out", path(&out_dir)];
        let (code, stderr) = interrupt(&args, "RHS evaluations", std::time::Duration::from_millis(millis));
        let names = if out_dir.exists() { listing(&out_dir) } else { Vec::new() };
        match code {
            Some(143) => {
                assert!(stderr.contains("interrupted by SIGTERM"), "{stderr}");
                caught_writing += usize::from(stderr.contains("removed 1 unfinished temporary file"));
                assert!(!names.is_empty() || !out_dir.exists(), "an empty output directory was left behind");
            }
            Some(0) => assert_eq!(names, ["manifest.json", "summary.json", "trajectory.csv"]),
            other => panic!("exit {other:?}: {stderr}"),
        }
        if let Some(text) = names
            .contains(&"trajectory.csv".to_string())
            .then(|| std::fs::read_to_string(out_dir.join("trajectory.csv")).unwrap())
        {
            assert!(text.ends_with('\n'));
            assert_eq!(text.lines().count(), 150_002, "a trajectory is complete or absent");
        }
        if names.contains(&"manifest.json".to_string()) {
            assert_eq!(
                names,
                ["manifest.json", "summary.json", "trajectory.csv"],
                "a manifest only beside every output"
            );
        }
    }
    assert!(caught_writing > 0, "no attempt was interrupted while a file was being written");
}

/// Runs the binary with the panic test hook set to `when` (`start` or `write`), without `RUST_BACKTRACE` unless
/// `backtrace`.
fn panicking(when: &str, backtrace: bool, args: &[&str]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_resilient"));
    command.args(args).env("RESILIENT_INJECT_PANIC", when).env_remove("RUST_BACKTRACE");
    if backtrace {
        command.env("RUST_BACKTRACE", "1");
    }
    command.output().unwrap()
}

#[test]
fn a_panic_is_one_internal_error_line_with_exit_code_70() {
    let out = panicking("start", false, &["check", "paper:baseline"]);
    assert_eq!(code(&out), Some(70), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line, no raw backtrace: {stderr}");
    let prefix = "error: internal error: `resilient check` panicked at crates/cli/src/internal_error.rs:";
    assert!(lines[0].starts_with(prefix), "{stderr}");
    assert!(lines[0].contains("please report it"), "{stderr}");
    assert!(!stderr.contains("thread 'main'"), "{stderr}");
    // With RUST_BACKTRACE the backtrace follows the line.
    let traced = panicking("start", true, &["check", "paper:baseline"]);
    assert_eq!(code(&traced), Some(70));
    assert!(text(&traced.stderr).lines().count() > 3, "{}", text(&traced.stderr));
}

#[test]
fn a_panic_while_writing_leaves_no_partial_output() {
    // A new directory: the panic comes while its first file is written, so nothing is left, not even the directory.
    let dir = TempDir::new("panic-write");
    let out = panicking("write", false, &["simulate", "paper:baseline", "--horizon", "0.5", "--out", dir.arg()]);
    assert_eq!(code(&out), Some(70), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("`resilient simulate` panicked at crates/output/src/atomic.rs:"), "{stderr}");
    assert!(stderr.contains("(1 unfinished temporary file removed)"), "{stderr}");
    assert!(!dir.path().exists(), "the directory the run created is removed again");
    // Over an earlier run (--force): no temporary is left, and the trajectory is the earlier one or none, never a
    // part of the new one.
    let earlier = resilient(&["simulate", "paper:baseline", "--horizon", "0.5", "--out", dir.arg()]);
    assert!(earlier.status.success(), "{}", text(&earlier.stderr));
    let before = std::fs::read(dir.join("trajectory.csv")).unwrap();
    let args = ["simulate", "paper:baseline", "--horizon", "0.7", "--out", dir.arg(), "--force"];
    let out = panicking("write", false, &args);
    assert_eq!(code(&out), Some(70), "{}", text(&out.stderr));
    listing(dir.path());
    if let Ok(after) = std::fs::read(dir.join("trajectory.csv")) {
        assert_eq!(after, before, "the earlier trajectory, whole");
    }
}
