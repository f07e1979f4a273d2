//! `resilient paper` (shortened) and `resilient plot` through the real binary.

use crate::util::*;

const SHORT: [&str; 8] = ["--horizon", "3", "--dt", "0.005", "--points", "3", "--tol", "0.25"];

#[test]
fn paper_writes_a_shortened_report_with_progress_lines() {
    let dir = TempDir::new("paper");
    let mut args = vec!["paper", "--out", dir.arg(), "--readings", "one"];
    args.extend(SHORT);
    let out = resilient(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    for stage in
        ["[1/4] simulating 5 scenarios × 2 readings", "[2/4]", "[3/4] empirical thresholds: 10 searches", "[4/4]"]
    {
        assert!(stderr.contains(stage), "no `{stage}` in {stderr}");
    }
    assert!(text(&out.stdout).contains("report.md"), "{}", text(&out.stdout));
    for file in [
        "report.md",
        "report.html",
        "report.json",
        "manifest.json",
        "tables/table1.csv",
        "tables/table2.csv",
        "tables/bounds.csv",
        "tables/thresholds.csv",
        "figures/fig07-bounded-duration-states.png",
        "figures/fig07-bounded-duration-states.svg",
        "figures/fig10-sufficient-resting-anomaly-flag.png",
        "figures/one/fig07-bounded-duration-states.png",
        "runs/default/bounded-duration/trajectory.csv",
        "runs/one/baseline/summary.json",
    ] {
        let meta = std::fs::metadata(dir.path().join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(meta.len() > 200, "{file} is {} bytes", meta.len());
    }
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(md.contains("Written by `resilient paper --out"), "the command as typed");
    assert!(md.contains("This is a shortened run"));
    assert!(!dir.path().join("figures/norm1").exists(), "only the readings asked for");
    // A run of the report is a run directory `resilient plot` understands, and names the command that repeats it.
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("runs/one/bounded-duration/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["command"], "resilient simulate paper:bounded-duration --omega one --horizon 3 --dt 0.005");
    assert_eq!(summary["horizon"], 3.0);

    // Running again replaces the previous report; another non-empty directory needs --force (bad input, exit 2).
    let again = resilient(
        &[&["paper", "--out", dir.arg(), "--readings", "default", "--no-thresholds"][..], &SHORT[..4]].concat(),
    );
    assert!(again.status.success(), "{}", text(&again.stderr));
    assert!(!dir.path().join("figures/one").exists(), "the previous report's files are gone");
    assert!(!dir.path().join("tables/thresholds.csv").exists());
    let foreign = TempDir::new("paper-foreign");
    std::fs::create_dir_all(foreign.path()).unwrap();
    std::fs::write(foreign.path().join("notes.txt"), "mine").unwrap();
    let refused = resilient(&[&["paper", "--out", foreign.arg(), "--no-thresholds"][..], &SHORT[..4]].concat());
    assert_eq!(refused.status.code(), Some(2), "{}", text(&refused.stderr));
    assert!(text(&refused.stderr).contains("--force"));
}

#[test]
fn paper_rejects_bad_settings() {
    for (args, message) in [
        (vec!["paper", "--readings", "two"], "not a reading"),
        (vec!["paper", "--horizon", "-1"], "--horizon"),
        (vec!["paper", "--tol", "0"], "--tol"),
    ] {
        let out = resilient(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(text(&out.stderr).contains(message), "{args:?}: {}", text(&out.stderr));
    }
}

#[test]
fn plot_draws_the_figures_of_a_simulate_directory() {
    let run = TempDir::new("plot-run");
    let out = resilient(&["simulate", "paper:bounded-duration", "--horizon", "4", "--out", run.arg()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let plotted = resilient(&["plot", run.arg()]);
    assert!(plotted.status.success(), "{}", text(&plotted.stderr));
    for file in ["anomaly-flag.svg", "anomaly-flag.png", "states.svg", "states.png"] {
        let path = run.path().join(file);
        assert!(std::fs::metadata(&path).unwrap().len() > 2000, "{file}");
        assert!(text(&plotted.stdout).contains(file));
    }
    let svg = std::fs::read_to_string(run.path().join("states.svg")).unwrap();
    assert!(svg.contains("diverged at t = 2.921 s"), "the divergence is marked");
    // --out elsewhere; a baseline has no windows, hence no flag figure.
    let baseline = TempDir::new("plot-baseline");
    let figures = TempDir::new("plot-figures");
    assert!(resilient(&["simulate", "paper:baseline", "--horizon", "2", "--out", baseline.arg()]).status.success());
    let plotted = resilient(&["plot", baseline.arg(), "--out", figures.arg()]);
    assert!(plotted.status.success(), "{}", text(&plotted.stderr));
    assert!(figures.path().join("states.png").is_file());
    assert!(!figures.path().join("anomaly-flag.png").exists());
    // A scenario file given by its full path is titled by its file name.
    let file_run = TempDir::new("plot-file");
    let file = repository_file("scenarios/examples/third-order-arm.toml");
    let out = resilient(&["simulate", &file, "--horizon", "0.5", "--out", file_run.arg()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(resilient(&["plot", file_run.arg()]).status.success());
    let svg = std::fs::read_to_string(file_run.path().join("states.svg")).unwrap();
    assert!(svg.contains("States: third-order-arm.toml") && !svg.contains("examples/third"), "the file's name only");
    // A directory that is not a run: bad input.
    let empty = TempDir::new("plot-empty");
    std::fs::create_dir_all(empty.path()).unwrap();
    let failed = resilient(&["plot", empty.arg()]);
    assert_eq!(failed.status.code(), Some(2));
    assert!(text(&failed.stderr).contains("summary.json"), "{}", text(&failed.stderr));
}
