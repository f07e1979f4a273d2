//! The real binary, driven as a user would.

use crate::util::*;

#[test]
fn the_five_paper_scenarios_run_and_write_well_formed_outputs() {
    for name in ["baseline", "long-duration", "bounded-duration", "insufficient-resting", "sufficient-resting"] {
        let dir = TempDir::new(name);
        let scenario = format!("paper:{name}");
        let out = resilient(&["simulate", &scenario, "--out", dir.path().to_str().unwrap()]);
        assert!(out.status.success(), "{name}: {}", text(&out.stderr));
        let stdout = text(&out.stdout);
        assert!(stdout.contains("verdict:"), "{stdout}");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
        assert_eq!(summary["scenario"], scenario);
        assert_eq!(summary["horizon"], 15.0);
        assert_eq!(summary["dt"], 0.001);
        let mse = summary["mse"].as_array().unwrap();
        assert_eq!(mse.len(), 4);
        assert!(mse.iter().all(|v| v.as_f64().unwrap().is_finite()));
        assert!(summary["converged"].is_boolean());
        match &summary["diverged"] {
            serde_json::Value::Null => assert_eq!(summary["end_time"], 15.0),
            d => {
                assert!(d["time"].as_f64().unwrap() > 0.0);
                assert!(d["state"].as_str().unwrap().starts_with('x') || d["state"].as_str().unwrap().starts_with('d'));
                assert_eq!(summary["converged"], false);
            }
        }
        for field in ["steps", "rhs_evaluations", "wall_seconds", "command", "replay", "omega", "schedule"] {
            assert!(!summary[field].is_null(), "{field} missing");
        }
        let csv = std::fs::read_to_string(dir.path().join("trajectory.csv")).unwrap();
        let header = csv.lines().next().unwrap();
        assert!(header.starts_with("t,x1_1,x1_2,x2_1,x2_2,x3_1,x3_2,x4_1,x4_2,r1_1,"), "{header}");
        assert!(header.ends_with("theta_norm1,theta_norm2,theta_norm3,theta_norm4,J"), "{header}");
        assert!(csv.lines().count() > 100);
        let lowercase = csv.to_lowercase();
        assert!(!lowercase.contains("nan") && !lowercase.contains("inf"), "non-finite text in {name}");
        let columns = header.split(',').count();
        assert!(csv.lines().skip(1).all(|line| line.split(',').count() == columns));
    }
}

#[test]
fn list_prints_the_builtin_scenarios() {
    let out = resilient(&["simulate", "--list"]);
    assert!(out.status.success());
    assert_eq!(text(&out.stdout).lines().filter(|l| l.starts_with("paper:")).count(), 5);
}

#[test]
fn bad_input_exits_with_code_2_and_creates_nothing() {
    let dir = TempDir::new("bad");
    let out = resilient(&["simulate", "paper:bounded", "--out", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("unknown scenario `paper:bounded`") && stderr.contains("paper:bounded-duration"),
        "{stderr}"
    );
    assert!(!dir.path().exists());
    for (flag, value, fragment) in [
        ("--dt", "0", "--dt must be a finite number > 0"),
        ("--dt", "0.5", "smallest replay delay"),
        ("--omega", "norm3", "invalid value 'norm3' for '--omega <one|norm|norm1>'"),
        ("--replay", "both", "invalid value 'both' for '--replay <measurements|controller>'"),
        ("--sigma", "-1", "--sigma must be"),
        ("--horizon", "nan", "--horizon must be"),
    ] {
        let out =
            resilient(&["simulate", "paper:bounded-duration", flag, value, "--out", dir.path().to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        assert!(text(&out.stderr).contains(fragment), "{flag} {value}: {}", text(&out.stderr));
        assert!(!dir.path().exists());
    }
}

#[test]
fn an_existing_output_directory_needs_force() {
    let dir = TempDir::new("force");
    let path = dir.path().to_str().unwrap();
    let args = ["simulate", "paper:baseline", "--horizon", "1", "--out", path];
    assert!(resilient(&args).status.success());
    let again = resilient(&args);
    assert_eq!(again.status.code(), Some(2));
    assert!(text(&again.stderr).contains("--force"));
    let mut forced = args.to_vec();
    forced.push("--force");
    assert!(resilient(&forced).status.success());
}

/// A run written over a plotted one (`--force`) leaves no figure of the earlier run beside its data, and a new plot
/// leaves none of an earlier plot, in the run directory or in another one.
#[test]
fn no_figure_of_an_earlier_run_or_plot_survives() {
    let (run, figures) = (TempDir::new("stale-figures"), TempDir::new("stale-figures-out"));
    let (run_path, figures_path) = (run.path().to_str().unwrap(), figures.path().to_str().unwrap());
    let twenty = ["simulate", "network:ring:20", "--horizon", "0.5", "--record", "all", "--out", run_path];
    assert!(resilient(&twenty).status.success());
    assert!(resilient(&["plot", run_path]).status.success());
    assert!(resilient(&["plot", run_path, "--out", figures_path]).status.success());
    let drawn = listing(run.path());
    for figure in ["anomaly-flag.png", "states-1.svg", "states-5.png"] {
        assert!(drawn.iter().any(|f| f == figure), "{figure} in {drawn:?}");
    }
    let baseline = ["simulate", "paper:baseline", "--horizon", "0.5", "--out", run_path, "--force"];
    assert!(resilient(&baseline).status.success());
    assert_eq!(listing(run.path()), ["manifest.json", "summary.json", "trajectory.csv"]);
    assert!(resilient(&["plot", run_path]).status.success());
    assert!(resilient(&["plot", run_path, "--out", figures_path]).status.success());
    let expected = ["manifest.json", "states.png", "states.svg", "summary.json", "trajectory.csv"];
    assert_eq!(listing(run.path()), expected);
    assert_eq!(listing(figures.path()), ["states.png", "states.svg"]);
}

/// Files a run or a plot did not write survive: a directory without an earlier run's manifest keeps its
/// `states.png` under `simulate --force`, and a directory of other pictures is refused by `plot --out` without
/// `--force` and keeps every file of its own with it.
#[test]
fn figures_no_run_drew_are_left_alone() {
    let (mine, run) = (TempDir::new("own-figures"), TempDir::new("own-figures-run"));
    std::fs::create_dir_all(mine.path()).unwrap();
    for name in ["notes.txt", "states.png", "states-3.png"] {
        std::fs::write(mine.path().join(name), b"mine").unwrap();
    }
    let path = mine.path().to_str().unwrap();
    assert!(resilient(&["simulate", "paper:baseline", "--horizon", "0.2", "--out", path, "--force"]).status.success());
    assert_eq!(std::fs::read(mine.path().join("states.png")).unwrap(), b"mine");
    assert_eq!(std::fs::read(mine.path().join("states-3.png")).unwrap(), b"mine");
    let run_path = run.path().to_str().unwrap();
    assert!(resilient(&["simulate", "paper:baseline", "--horizon", "0.2", "--out", run_path]).status.success());
    let pictures = TempDir::new("own-pictures");
    std::fs::create_dir_all(pictures.path()).unwrap();
    for name in ["holiday.png", "states-3.png"] {
        std::fs::write(pictures.path().join(name), b"mine").unwrap();
    }
    let pictures_path = pictures.path().to_str().unwrap();
    let refused = resilient(&["plot", run_path, "--out", pictures_path]);
    assert_eq!(refused.status.code(), Some(2), "{}", text(&refused.stderr));
    assert!(resilient(&["plot", run_path, "--out", pictures_path, "--force"]).status.success());
    let kept = listing(pictures.path());
    assert_eq!(kept, ["holiday.png", "states-3.png", "states.png", "states.svg"]);
    assert_eq!(std::fs::read(pictures.path().join("states-3.png")).unwrap(), b"mine");
}

/// An output directory nothing can be created in is refused before the run, not after it.
#[test]
#[cfg(target_os = "linux")]
fn an_output_directory_that_cannot_be_made_is_refused_before_the_run() {
    let out = resilient(&["simulate", "paper:baseline", "--out", "/proc/resilient-test-run"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stdout).is_empty(), "nothing ran: {}", text(&out.stdout));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("cannot write /proc/resilient-test-run: nothing can be created in /proc"), "{stderr}");
}

#[test]
fn overrides_reach_the_summary() {
    let dir = TempDir::new("overrides");
    let path = dir.path().to_str().unwrap();
    let out = resilient(&[
        "simulate",
        "paper:bounded-duration",
        "--omega",
        "one",
        "--sigma",
        "0.3",
        "--dt",
        "0.002",
        "--horizon",
        "3",
        "--sample",
        "0.05",
        "--replay",
        "controller",
        "--out",
        path,
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["omega"][0], "one");
    assert_eq!(summary["basis"][0], "10 Gaussian RBFs, σ = 0.3");
    assert_eq!(summary["dt"], 0.002);
    assert_eq!(summary["horizon"], 3.0);
    assert_eq!(summary["sample"], 0.05);
    assert_eq!(summary["replay"], "controller");
    let csv = std::fs::read_to_string(dir.path().join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 61);
}

#[test]
fn fail_on_divergence_exits_with_code_1() {
    let out = resilient(&["simulate", "paper:long-duration", "--fail-on-divergence"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stdout));
    assert!(text(&out.stdout).contains("DIVERGED"));
}

/// A `--horizon` shorter than the schedule says what it does to the windows (none of it silently).
#[test]
fn a_short_horizon_flag_says_which_windows_it_drops_or_cuts() {
    let out = resilient(&["simulate", "paper:bounded-duration", "--horizon", "2"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("--horizon 2 s: anomaly windows 2–6 start at or after it and do not act"), "{stderr}");
    let out = resilient(&["simulate", "paper:sufficient-resting", "--horizon", "10"]);
    let stderr = text(&out.stderr);
    assert!(stderr.contains("window 2 ends after it and is cut there"), "{stderr}");
    let out = resilient(&["simulate", "paper:sufficient-resting", "--horizon", "5"]);
    let stderr = text(&out.stderr);
    assert!(stderr.contains("window 2 starts at or after it and does not act"), "{stderr}");
    let out = resilient(&["simulate", "paper:baseline", "--horizon", "2"]);
    assert!(!text(&out.stderr).contains("warning"), "{}", text(&out.stderr));
}

/// `plot --out` and `bench precision --plot` follow the no-overwrite rule: a directory holding other files is
/// refused (exit 2, left as it was) unless `--force`; their own earlier figures are simply redrawn.
#[test]
fn figure_writers_do_not_overwrite_other_files_without_force() {
    let base = TempDir::new("plot-force");
    let run = base.join("run");
    let out = resilient(&["simulate", "paper:bounded-duration", "--horizon", "1", "--out", path(&run)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let other = base.join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("notes.txt"), "mine").unwrap();
    let out = resilient(&["plot", path(&run), "--out", path(&other)]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("pass --force"), "{}", text(&out.stderr));
    assert_eq!(std::fs::read_dir(&other).unwrap().count(), 1, "nothing written");
    let figures = base.join("figures");
    for _ in 0..2 {
        let out = resilient(&["plot", path(&run), "--out", path(&figures)]);
        assert!(out.status.success(), "a fresh directory, then its own earlier figures: {}", text(&out.stderr));
    }
    let out = resilient(&["plot", path(&run), "--out", path(&other), "--force"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(std::fs::read_to_string(other.join("notes.txt")).unwrap(), "mine");
    let out = resilient(&["bench", "precision", "--horizon", "0.1", "--repeat", "1", "--plot", path(&run)]);
    assert_eq!(out.status.code(), Some(2), "a run directory is not the diagram's: {}", text(&out.stderr));
    assert!(text(&out.stdout).is_empty(), "refused before any run: {}", text(&out.stdout));
}

/// `bench precision` reports each setting's median wall time with the fastest and slowest of its runs, in its table
/// and its CSV, and `bench scale --repeat` the range beside the median: fastest ≤ median ≤ slowest for every row.
#[test]
fn benchmarks_report_the_spread_of_their_runs() {
    let dir = TempDir::new("bench-spread");
    let figures = dir.join("figures");
    let out = resilient(&["bench", "precision", "--horizon", "0.2", "--repeat", "3", "--plot", path(&figures)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("fastest ms"), "{}", text(&out.stdout));
    let csv = std::fs::read_to_string(figures.join("precision.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("method,setting,wall_ms,wall_ms_fastest,wall_ms_slowest,max_error"));
    let rows: Vec<Vec<&str>> = lines.map(|line| line.split(',').collect()).collect();
    assert_eq!(rows.len(), 10, "five RK4 steps and five DP5 tolerances: {csv}");
    let mut errors = Vec::new();
    for row in &rows {
        let [median, fastest, slowest, error] = [2, 3, 4, 5].map(|k| row[k].parse::<f64>().expect("a number"));
        assert!(0.0 < fastest && fastest <= median && median <= slowest, "{row:?}");
        assert!(error.is_finite() && error >= 0.0, "{row:?}");
        errors.push(error);
    }
    // The error column against the reference: RK4 is of order 4, so each halving of dt from 2e-3 on divides the
    // error by 2⁴ = 16 (within 2^±0.4; the first halving, from 4e-3, is still outside the asymptotic range), and
    // DP5's error falls as its tolerance tightens.
    for pair in errors[1..5].windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((3.6..=4.4).contains(&order), "observed order {order} from {pair:?}: {csv}");
    }
    assert!(errors[5..].windows(2).all(|pair| pair[1] < pair[0]), "{csv}");
    // Runs of several milliseconds, which the table's 0.1 ms resolution tells apart.
    let out = resilient(&["bench", "scale", "--sizes", "100,200", "--horizon", "1", "--repeat", "3"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("fastest–slowest s"), "{stdout}");
    let sizes: Vec<&str> =
        stdout.lines().filter(|l| l.trim_start().starts_with("100 ") || l.trim_start().starts_with("200 ")).collect();
    assert_eq!(sizes.len(), 2, "a row per size: {stdout}");
    for line in sizes {
        let range = line.split_whitespace().last().expect("the range column");
        let (fastest, slowest) = range.split_once('–').expect("fastest–slowest");
        let median: f64 = line.split_whitespace().nth(2).unwrap().parse().unwrap();
        let (fastest, slowest): (f64, f64) = (fastest.parse().unwrap(), slowest.parse().unwrap());
        assert!(0.0 < fastest && fastest <= median && median <= slowest, "{line}");
    }
}

/// A diverged run's headline is its divergence (docs/model.md §6), before any MSE, which covers only the time before it.
#[test]
fn a_diverged_run_leads_with_its_divergence() {
    let out = resilient(&["simulate", "paper:long-duration"]);
    let stdout = text(&out.stdout);
    let headline = stdout.find("DIVERGED at t = 2.8790 s").expect("the divergence headline");
    let table = stdout.find("MSE until t_div").expect("the MSE column says what it covers");
    assert!(headline < table, "{stdout}");
    let out = resilient(&["simulate", "paper:baseline"]);
    assert!(!text(&out.stdout).contains("DIVERGED"), "{}", text(&out.stdout));
}

/// `--force` replaces an earlier run completely: the outputs its manifest lists go before the new ones are written,
/// so none of them survives beside the new manifest; a file no manifest lists is left alone.
#[test]
fn force_removes_the_outputs_of_the_earlier_run() {
    let dir = TempDir::new("force-replaces");
    let out = resilient(&[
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
        path(dir.path()),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(dir.join("map.png").is_file());
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let out = resilient(&["simulate", "paper:baseline", "--horizon", "0.05", "--out", path(dir.path()), "--force"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let mut names: Vec<String> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    assert_eq!(names, ["manifest.json", "notes.txt", "summary.json", "trajectory.csv"]);
}

/// The table after a run of a network of 13: subsystems 1–8, a line for 9–11, then 12 and 13 and the largest MSE and
/// final Σ|z| with their subsystems; `--all` prints all 13 rows and no such line, and both print the same rows.
#[test]
fn the_table_of_a_large_network_is_shortened_unless_all() {
    let args = ["simulate", "network:ring:13", "--horizon", "1", "--dt", "0.01"];
    let (shortened, every) = (resilient(&args), resilient(&[&args[..], &["--all"]].concat()));
    assert!(shortened.status.success() && every.status.success(), "{}", text(&shortened.stderr));
    let (shortened, every) = (text(&shortened.stdout), text(&every.stdout));
    let row = |report: &str, i: usize| {
        report.lines().find(|l| l.split_whitespace().next() == Some(&i.to_string())).map(str::to_string)
    };
    for i in [1, 8, 12, 13] {
        assert_eq!(row(&shortened, i), row(&every, i), "row {i}");
        assert!(row(&shortened, i).is_some(), "row {i} in\n{shortened}");
    }
    for i in 9..=11 {
        assert!(row(&shortened, i).is_none() && row(&every, i).is_some(), "row {i} in\n{shortened}");
    }
    assert!(shortened.contains("\n  … 3 subsystems left out (9–11); --all lists every one\n"), "{shortened}");
    assert!(shortened.contains("largest MSE: subsystem ") && !every.contains("left out"), "{shortened}");
}
