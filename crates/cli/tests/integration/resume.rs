//! Interrupted sweeps and maps, resumed with `--resume`: killed with SIGKILL at seeded pseudo-random moments, stopped
//! with SIGTERM in the middle of a shard, journals of other sweeps, a damaged and a torn journal. Every final table
//! is compared byte for byte with the table of an uninterrupted run.

use std::path::{Path, PathBuf};
use std::process::Child;
use std::sync::OnceLock;
use std::time::Duration;

use resilient_experiments::sweep::journal;
use resilient_experiments::sweep::random;

use crate::util::*;

/// 16 durations × 3 delays = 48 runs of 6 s (at dt = 0.002) on the paper's system.
const SWEEP: &str = "base = \"paper:sufficient-resting\"\n[settings]\nhorizon = 6\ndt = 0.002\n\
                     [grid]\nduration = { from = 0.1, to = 0.3, count = 16 }\ndelay = [0.1, 0.18, 0.25]\n";
const RUNS: usize = 48;

/// The sweep file in `dir`.
fn sweep_file(dir: &TempDir) -> PathBuf {
    let file = dir.join("sweep.toml");
    std::fs::write(&file, SWEEP).unwrap();
    file
}

/// The table of the sweep run without interruption (once for every test).
fn uninterrupted() -> &'static [u8] {
    static TABLE: OnceLock<Vec<u8>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let dir = TempDir::created("resume-whole");
        let file = sweep_file(&dir);
        let out = resilient(&["sweep", path(&file), "--out", path(&dir.join("whole")), "--threads", "2"]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        std::fs::read(dir.join("whole/results.csv")).unwrap()
    })
}

/// The records the journal in `dir` holds (0 without a journal).
fn journaled(dir: &Path) -> usize {
    let path = dir.join(journal::JOURNAL);
    if !path.exists() {
        return 0;
    }
    journal::read(&path).unwrap_or_else(|e| panic!("{e}")).records.len()
}

/// Waits until the journal in `dir` holds `records` records, while `child` runs.
fn wait_for_records(child: &mut Child, dir: &Path, records: usize) {
    while journaled(dir) < records {
        assert!(child.try_wait().unwrap().is_none(), "the run ended before its journal held {records} records");
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn metadata(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json")).unwrap()).unwrap()
}

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

/// Starts the sweep into `out` and kills it (SIGKILL) once its journal holds `records` records.
fn killed_sweep(file: &Path, out: &Path, records: usize) {
    let mut child = spawn(&["sweep", path(file), "--out", path(out), "--threads", "1"]);
    wait_for_records(&mut child, out, records);
    child.kill().unwrap();
    child.wait().unwrap();
}

#[test]
fn a_sweep_killed_at_random_moments_resumes_to_the_uninterrupted_table() {
    let dir = TempDir::created("resume-kill");
    let file = sweep_file(&dir);
    let out = dir.join("out");
    let args = ["sweep", path(&file), "--resume", path(&out), "--threads", "2"];
    // Four SIGKILLs at seeded pseudo-random moments: once the journal holds a random number of further records (up
    // to a third of those left, so the sweep is still running), and 0–20 ms later, which may fall inside a run or
    // inside a record's write. Every start is the same command, with --resume.
    let mut done = 0;
    for attempt in 0..4u64 {
        let mut child = spawn(&args);
        let target = done + 1 + (random::unit(2024, attempt, 0) * ((RUNS - done) / 3) as f64) as usize;
        wait_for_records(&mut child, &out, target);
        std::thread::sleep(Duration::from_micros((20_000.0 * random::unit(2024, attempt, 1)) as u64));
        child.kill().unwrap();
        child.wait().unwrap();
        let now = journaled(&out);
        assert!(now >= target, "attempt {attempt}: the journal went from {target} to {now} records");
        assert!(now < RUNS, "attempt {attempt}: the sweep ended before its kill");
        done = now;
    }
    // The last start gets to the end.
    let last = resilient(&args);
    assert!(last.status.success(), "{}", text(&last.stderr));
    let stdout = text(&last.stdout);
    assert!(stdout.contains(&format!("{done} of {RUNS} runs done (runs.journal)")), "{stdout}");
    assert_eq!(metadata(&out)["resumed"], done, "every journaled run is counted, none run again");
    assert_eq!(manifest(&out)["settings"]["sweep"]["resumed"], done);
    assert!(std::fs::read(out.join("results.csv")).unwrap() == uninterrupted(), "the table differs");
    assert_eq!(listing(&out), ["manifest.json", "results.csv", "sweep.json"], "the journal is removed at the end");
    // Resuming a finished sweep does nothing.
    let again = resilient(&args);
    assert!(again.status.success() && text(&again.stdout).contains("finished"), "{}", text(&again.stdout));
    assert!(std::fs::read(out.join("results.csv")).unwrap() == uninterrupted());
}

#[cfg(unix)]
#[test]
fn a_shard_stopped_by_sigterm_resumes_and_merges_into_the_whole_table() {
    let dir = TempDir::created("resume-shard");
    let file = sweep_file(&dir);
    let shards: Vec<PathBuf> = (1..=3).map(|k| dir.join(&format!("shard{k}"))).collect();
    for k in [1, 3] {
        let spec = format!("{k}/3");
        let out = resilient(&["sweep", path(&file), "--out", path(&shards[k - 1]), "--shard", &spec]);
        assert!(out.status.success(), "{}", text(&out.stderr));
    }
    // Shard 2/3 (16 runs, one thread): SIGTERM, as a scheduler sends it, once 3 runs are journaled.
    let mut child = spawn(&["sweep", path(&file), "--out", path(&shards[1]), "--shard", "2/3", "--threads", "1"]);
    wait_for_records(&mut child, &shards[1], 3);
    send_signal(&child, "TERM");
    let stopped = child.wait_with_output().unwrap();
    assert_eq!(stopped.status.code(), Some(143), "{}", text(&stopped.stderr));
    assert!(text(&stopped.stderr).contains("--resume"), "{}", text(&stopped.stderr));
    assert_eq!(listing(&shards[1]), ["runs.journal"]);
    let done = journaled(&shards[1]);
    assert!((3..16).contains(&done), "{done} runs done");
    // `merge` refuses the unfinished shard and names its first missing runs (shard 2/3 runs 1, 4, 7, …).
    let contents = journal::read(&shards[1].join(journal::JOURNAL)).unwrap();
    let missing = contents.missing();
    assert_eq!(missing.len(), 16 - done);
    assert!(missing.iter().all(|r| r % 3 == 1));
    let merged = dir.join("merged");
    let args = ["merge", path(&shards[0]), path(&shards[1]), path(&shards[2]), "--out", path(&merged)];
    let refused = resilient(&args);
    assert_eq!(refused.status.code(), Some(2));
    let stderr = text(&refused.stderr);
    let list: Vec<String> = missing.iter().take(10).map(|r| r.to_string()).collect();
    assert!(stderr.contains(&format!("is unfinished: {done} of 16 runs done; missing runs {}", list.join(", "))));
    assert!(stderr.contains(&format!("--resume {} --shard 2/3", shards[1].display())), "{stderr}");
    assert!(!merged.exists());
    // Resumed, the shard completes; the merged table is the whole sweep's.
    let resumed = resilient(&["sweep", path(&file), "--resume", path(&shards[1]), "--shard", "2/3"]);
    assert!(resumed.status.success(), "{}", text(&resumed.stderr));
    assert_eq!(metadata(&shards[1])["resumed"], done);
    assert_eq!(metadata(&shards[1])["runs"], 16);
    let out = resilient(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(std::fs::read(merged.join("results.csv")).unwrap() == uninterrupted(), "the merged table differs");
    assert_eq!(metadata(&merged)["resumed"], done);
}

#[test]
fn a_journal_of_another_sweep_is_refused_and_out_names_resume() {
    let dir = TempDir::created("resume-other");
    let file = sweep_file(&dir);
    let out = dir.join("out");
    killed_sweep(&file, &out, 2);
    let before = std::fs::read(out.join(journal::JOURNAL)).unwrap();
    let done = journaled(&out);
    // Another sweep: one more delay.
    let other = dir.join("other.toml");
    std::fs::write(&other, SWEEP.replace("delay = [0.1, 0.18, 0.25]", "delay = [0.1, 0.18, 0.25, 0.3]")).unwrap();
    let refused = resilient(&["sweep", path(&other), "--resume", path(&out)]);
    assert_eq!(refused.status.code(), Some(2));
    let stderr = text(&refused.stderr);
    assert!(stderr.contains("is the journal of another sweep (fingerprint, total runs)"), "{stderr}");
    assert!(stderr.contains(&format!("the journal's is `{}` (fingerprint ", file.display())), "{stderr}");
    assert!(stderr.contains(&format!("this one is `{}` (fingerprint ", other.display())), "{stderr}");
    assert!(stderr.contains(", 48 runs)") && stderr.contains(", 64 runs)"), "{stderr}");
    // The same sweep on a shard is another run too.
    let refused = resilient(&["sweep", path(&file), "--resume", path(&out), "--shard", "1/2"]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(text(&refused.stderr).contains("another sweep (shard)"), "{}", text(&refused.stderr));
    assert!(text(&refused.stderr).contains("shard 1/2 of 48 runs)"), "{}", text(&refused.stderr));
    // Without --resume the directory is refused, naming --resume; --resume and --force do not go together.
    let refused = resilient(&["sweep", path(&file), "--out", path(&out)]);
    assert_eq!(refused.status.code(), Some(2));
    let stderr = text(&refused.stderr);
    assert!(stderr.contains(&format!("({done} of 48 runs done); continue it with --resume {}", out.display())));
    let refused = resilient(&["sweep", path(&file), "--resume", path(&out), "--force"]);
    assert_eq!(refused.status.code(), Some(2));
    assert_eq!(std::fs::read(out.join(journal::JOURNAL)).unwrap(), before, "a refusal leaves the journal as it was");
    assert_eq!(listing(&out), ["runs.journal"]);
    // --force starts over.
    let fresh = resilient(&["sweep", path(&file), "--out", path(&out), "--force"]);
    assert!(fresh.status.success(), "{}", text(&fresh.stderr));
    assert_eq!(metadata(&out)["resumed"], 0);
    assert!(std::fs::read(out.join("results.csv")).unwrap() == uninterrupted());
    // --resume into a directory of other files is refused.
    let refused = resilient(&["sweep", path(&other), "--resume", path(&out)]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(text(&refused.stderr).contains("the manifest of another finished run"), "{}", text(&refused.stderr));
    std::fs::remove_file(out.join("manifest.json")).unwrap();
    let refused = resilient(&["sweep", path(&file), "--resume", path(&out)]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(text(&refused.stderr).contains("holds files but no journal"), "{}", text(&refused.stderr));
}

#[test]
fn a_damaged_record_is_refused_with_its_position_and_a_torn_last_record_is_run_again() {
    let dir = TempDir::created("resume-damage");
    let file = sweep_file(&dir);
    let out = dir.join("out");
    killed_sweep(&file, &out, 4);
    let path_journal = out.join(journal::JOURNAL);
    // Whole lines only (a kill in the middle of a write leaves a part of one).
    let mut bytes = std::fs::read(&path_journal).unwrap();
    bytes.truncate(bytes.iter().rposition(|&b| b == b'\n').unwrap() + 1);
    let starts: Vec<usize> =
        std::iter::once(0).chain(bytes.iter().enumerate().filter(|b| *b.1 == b'\n').map(|(k, _)| k + 1)).collect();
    let records = starts.len() - 2;
    assert!(records >= 4, "{records} records");
    // One byte of line 3 (the second record) changed.
    let mut damaged = bytes.clone();
    damaged[starts[2] + 10] ^= 0x04;
    std::fs::write(&path_journal, &damaged).unwrap();
    let refused = resilient(&["sweep", path(&file), "--resume", path(&out)]);
    assert_eq!(refused.status.code(), Some(2));
    let stderr = text(&refused.stderr);
    assert!(stderr.contains(&format!("runs.journal, line 3 (byte {}): the line fails its check", starts[2])));
    assert!(stderr.contains(&format!("`truncate -s {} {}`", starts[2], path_journal.display())), "{stderr}");
    assert_eq!(std::fs::read(&path_journal).unwrap(), damaged, "a refused journal is left as it was");
    assert_eq!(listing(&out), ["runs.journal"]);
    // The last record cut in the middle, as a kill during its write leaves it: dropped, and its run runs again.
    let last = starts[starts.len() - 2];
    std::fs::write(&path_journal, &bytes[..last + (bytes.len() - last) / 2]).unwrap();
    let resumed = resilient(&["sweep", path(&file), "--resume", path(&out)]);
    assert!(resumed.status.success(), "{}", text(&resumed.stderr));
    let stdout = text(&resumed.stdout);
    let line = starts.len() - 1;
    assert!(stdout.contains(&format!("{} of 48 runs done (runs.journal)", records - 1)), "{stdout}");
    assert!(stdout.contains(&format!("a torn last record (line {line}, ")), "{stdout}");
    assert_eq!(metadata(&out)["resumed"], records - 1);
    assert!(std::fs::read(out.join("results.csv")).unwrap() == uninterrupted(), "the table differs");
}

#[test]
fn a_killed_map_resumes_to_the_same_table_and_figures() {
    let dir = TempDir::created("resume-map");
    let map = |out: &Path, flag: &str, threads: &str| -> Vec<String> {
        [
            "map",
            "paper:bounded-duration",
            "--x",
            "duration",
            "--y",
            "delay",
            "--x-range",
            "0.1:0.6:6",
            "--y-range",
            "0.05:0.3:4",
            "--horizon",
            "4",
            "--dt",
            "0.002",
            "--threads",
            threads,
            flag,
            path(out),
        ]
        .map(String::from)
        .to_vec()
    };
    let whole = dir.join("whole");
    let args = map(&whole, "--out", "2");
    let out = resilient(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let killed = dir.join("killed");
    let args = map(&killed, "--out", "1");
    let mut child = spawn(&args.iter().map(String::as_str).collect::<Vec<_>>());
    wait_for_records(&mut child, &killed, 3);
    child.kill().unwrap();
    child.wait().unwrap();
    let done = journaled(&killed);
    let args = map(&killed, "--resume", "2");
    let out = resilient(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains(&format!("({done} runs from the journal)")), "{}", text(&out.stdout));
    for name in ["map.csv", "map.svg", "map.png"] {
        assert!(std::fs::read(killed.join(name)).unwrap() == std::fs::read(whole.join(name)).unwrap(), "{name}");
    }
    assert_eq!(manifest(&killed)["settings"]["resumed"], done);
    assert_eq!(listing(&killed), ["manifest.json", "map.csv", "map.png", "map.svg"]);
}

#[test]
fn a_sweep_on_a_scenario_file_resumes_from_another_working_directory() {
    let dir = TempDir::created("resume-file");
    std::fs::copy(file("scenarios/examples/third-order-arm.toml"), dir.join("arm.toml")).unwrap();
    let sweep = "base = \"arm.toml\"\n[settings]\nhorizon = 6\ndt = 0.002\n[grid]\n\
                 start = { from = 0.5, to = 2.25, count = 8 }\nresting = { from = 0.5, to = 3, step = 0.5 }\n";
    std::fs::write(dir.join("sweep.toml"), sweep).unwrap();
    let whole = resilient(&["sweep", path(&dir.join("sweep.toml")), "--out", path(&dir.join("whole"))]);
    assert!(whole.status.success(), "{}", text(&whole.stderr));
    // Started by absolute paths, killed, resumed from the directory by relative ones: the same sweep.
    killed_sweep(&dir.join("sweep.toml"), &dir.join("out"), 2);
    let done = journaled(&dir.join("out"));
    let resumed = std::process::Command::new(env!("CARGO_BIN_EXE_resilient"))
        .args(["sweep", "sweep.toml", "--resume", "out"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(resumed.status.success(), "{}", text(&resumed.stderr));
    assert_eq!(metadata(&dir.join("out"))["resumed"], done);
    assert_eq!(
        std::fs::read(dir.join("out/results.csv")).unwrap(),
        std::fs::read(dir.join("whole/results.csv")).unwrap()
    );
    // The base file's bytes are part of the sweep: an edited base is another sweep.
    killed_sweep(&dir.join("sweep.toml"), &dir.join("edited"), 2);
    let arm = std::fs::read_to_string(dir.join("arm.toml")).unwrap();
    std::fs::write(dir.join("arm.toml"), format!("{arm}\n# edited\n")).unwrap();
    let refused = resilient(&["sweep", path(&dir.join("sweep.toml")), "--resume", path(&dir.join("edited"))]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(text(&refused.stderr).contains("another sweep (settings)"), "{}", text(&refused.stderr));
}
