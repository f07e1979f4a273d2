//! Scenario files through the real binary: `simulate FILE.toml`, `check`, and the bad-input corpus.

use crate::util::*;

#[test]
fn every_bad_scenario_exits_with_code_2_and_writes_nothing() {
    let dir = repository().join("crates/scenario/tests/bad-scenarios");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        count += 1;
        let source = std::fs::read_to_string(&path).unwrap();
        let expected: Vec<&str> = source.lines().filter_map(|l| l.strip_prefix("# expect: ")).collect();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let out = TempDir::new(&name);
        let path = path.to_str().unwrap();
        for args in [vec!["simulate", path, "--out", out.path().to_str().unwrap()], vec!["check", path]] {
            let run = resilient(&args);
            let stderr = text(&run.stderr);
            assert_eq!(run.status.code(), Some(2), "{name} {args:?}: {stderr}");
            assert!(stderr.starts_with("error: "), "{name}: {stderr}");
            for fragment in &expected {
                assert!(stderr.contains(fragment), "{name}: `{fragment}` not in\n{stderr}");
            }
            assert!(!stderr.contains("panicked"), "{name}: {stderr}");
            assert!(text(&run.stdout).is_empty(), "{name}: printed before failing");
            assert!(!out.path().exists(), "{name}: the output directory was created");
        }
    }
    assert!(count >= 70, "{count} corpus files");
}

#[test]
fn a_paper_file_runs_like_the_builtin_and_writes_its_outputs() {
    let from_file = TempDir::new("paper-file");
    let builtin = TempDir::new("paper-builtin");
    let path = file("scenarios/paper/insufficient-resting.toml");
    let run = resilient(&["simulate", &path, "--out", from_file.path().to_str().unwrap()]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert!(text(&run.stdout).contains("verdict:"));
    let run = resilient(&["simulate", "paper:insufficient-resting", "--out", builtin.path().to_str().unwrap()]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let read = |dir: &TempDir| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap()
    };
    let (a, b) = (read(&from_file), read(&builtin));
    assert_eq!(a["scenario"], path.as_str());
    for key in ["mse", "final_error", "converged", "diverged", "steps", "schedule", "resting_times", "gains"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    let csv_a = std::fs::read_to_string(from_file.path().join("trajectory.csv")).unwrap();
    let csv_b = std::fs::read_to_string(builtin.path().join("trajectory.csv")).unwrap();
    assert_eq!(csv_a, csv_b, "the trajectories are written identically");
}

#[test]
fn check_prints_what_the_file_defines() {
    let run = resilient(&["check", &file("scenarios/paper/sufficient-resting.toml")]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let stdout = text(&run.stdout);
    for fragment in [
        "subsystems: M = 4, plant dimension 8",
        "pendulum2  reads pendulum1, pendulum3",
        "α = (-7.6452599388379205 * sin(x1)) - (0.2038735983690112 * x2)",
        "C_i = [1, 0; -2, 1]  b_i = [4, -2]  c̄_i = [3, 1]  c_i,m = 3  b_i,m = 4",
        "network: c_m = 3, b_m = 4, n_m = 2, γ = min γ_i = 1.5",
        "anomaly schedule: 2 windows",
        "replay τ = 0.18",
        "5.8",
        "no warnings",
        "is valid",
    ] {
        assert!(stdout.contains(fragment), "`{fragment}` not in\n{stdout}");
    }
    // Third order, γ = 2: C = T⁻¹ with z2 = x2 + 2x1, z3 = x3 + 4x2 + 5x1; b from −5x2 − 4x3 (eq. 19, 23–24).
    let run = resilient(&["check", &file("scenarios/examples/third-order-arm.toml")]);
    let stdout = text(&run.stdout);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert!(stdout.contains("C_i = [1, 0, 0; -2, 1, 0; 3, -4, 1]  b_i = [-2, 11, -4]  c̄_i = [6, 5, 1]"), "{stdout}");
    assert!(stdout.contains("network: c_m = 6, b_m = 11, n_m = 3"), "{stdout}");
    // A built-in name works too.
    let run = resilient(&["check", "paper:insufficient-resting"]);
    assert!(run.status.success());
    assert!(text(&run.stdout).contains("5.5"), "{}", text(&run.stdout));
}

#[test]
fn warnings_go_to_stderr_and_output_weights_are_written() {
    let dir = TempDir::new("weights");
    std::fs::create_dir_all(dir.path()).unwrap();
    let scenario = dir.path().join("weak.toml");
    std::fs::write(
        &scenario,
        "[[subsystem]]\nname = \"a\"\norder = 1\ninitial_state = [0.5]\ngain = 0.9\nnominal = \"-x1\"\nbasis = { count = 3 }\n\n\
         [simulation]\nhorizon = 1\n\n[output]\nweights = true\n",
    )
    .unwrap();
    let out = dir.path().join("run");
    let scenario = scenario.to_str().unwrap();
    let run = resilient(&["simulate", scenario, "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert!(text(&run.stderr).contains("warning: subsystem 1 (`a`): γ = 0.9 ≤ 1"), "{}", text(&run.stderr));
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with("J,theta1_1,theta1_2,theta1_3"), "{}", csv.lines().next().unwrap());
    let run = resilient(&["check", scenario]);
    assert!(run.status.success());
    assert!(text(&run.stdout).contains("is valid (1 warning)"), "{}", text(&run.stdout));
}

#[test]
fn a_missing_file_is_bad_input() {
    let run = resilient(&["simulate", "no/such/scenario.toml"]);
    assert_eq!(run.status.code(), Some(2));
    assert!(text(&run.stderr).contains("no/such/scenario.toml: cannot read the scenario file: no such file"));
    let run = resilient(&["check", "nothing.toml"]);
    assert_eq!(run.status.code(), Some(2));
}

/// A scenario file of first-order subsystems `s1`, `s2`, … in a fresh directory `name`: `[defaults]` with `gain`,
/// then one `[[subsystem]]` per entry of `subsystems` (the lines after its name). Returns the directory, which
/// removes itself when dropped, and the file's path.
fn subsystems_file(name: &str, gain: f64, subsystems: &[String]) -> (TempDir, String) {
    let dir = TempDir::new(name);
    std::fs::create_dir_all(dir.path()).unwrap();
    let mut toml = format!(
        "[defaults]\norder = 1\ninitial_state = [0.5]\ngain = {gain}\nnominal = \"-x1\"\nbasis = {{ count = 3 }}\n\n"
    );
    for (k, lines) in subsystems.iter().enumerate() {
        toml.push_str(&format!("[[subsystem]]\nname = \"s{}\"\n{lines}\n", k + 1));
    }
    let path = dir.path().join(format!("{name}.toml"));
    std::fs::write(&path, toml).unwrap();
    let path = path.to_str().unwrap().to_string();
    (dir, path)
}

/// `check` of a file-defined chain of 20 weak subsystems (γ = 0.9, one warning each): every per-subsystem listing
/// (the table, the graph, the expressions, the constants, the warnings) shows the first 8 and the last 2 and says
/// which were left out; `--all` lists all 20 of each, and the rows both print are the same.
#[test]
fn check_shortens_the_listings_of_a_large_network_unless_all() {
    let chain: Vec<String> = (1..=20)
        .map(|k| {
            if k == 1 { String::new() } else { format!("interconnection = {{ s{} = \"0.1*s{}.x1\" }}\n", k - 1, k - 1) }
        })
        .collect();
    let (_dir, scenario) = subsystems_file("twenty", 0.9, &chain);
    let scenario = scenario.as_str();
    let (shortened, every) = (resilient(&["check", scenario]), resilient(&["check", scenario, "--all"]));
    assert!(shortened.status.success() && every.status.success(), "{}", text(&shortened.stderr));
    let (shortened, every) = (text(&shortened.stdout), text(&every.stdout));
    // The subsystem table, the graph, the expressions and the constants.
    assert_eq!(shortened.matches("\n  … 10 subsystems left out (9–18)\n").count(), 4, "{shortened}");
    assert!(shortened.contains("\nwarning: … 10 more warnings left out\n"), "{shortened}");
    assert!(shortened.ends_with("is valid (20 warnings)\n"), "{shortened}");
    assert!(!every.contains("left out"), "{every}");
    for (name, count) in [("s12", 0), ("s8", 4), ("s20", 4)] {
        // A subsystem's name starts its rows in the graph, the expressions (α) and the constants, and is quoted in
        // its warning.
        let rows = |report: &str| {
            report
                .lines()
                .filter(|l| l.contains(&format!("`{name}`")) || l.trim_start().starts_with(&format!("{name} ")))
                .count()
        };
        assert_eq!(rows(&shortened), count, "{name}:\n{shortened}");
        assert_eq!(rows(&every), 4, "{name}:\n{every}");
    }
    let warnings = |report: &str| report.lines().filter(|l| l.starts_with("warning: subsystem")).count();
    assert_eq!((warnings(&shortened), warnings(&every)), (10, 20));
    // A run prints the file's warnings to stderr, shortened the same way.
    let run = resilient(&["simulate", scenario, "--horizon", "0.1"]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let stderr = text(&run.stderr);
    assert_eq!(warnings(&stderr), 10, "{stderr}");
    assert!(
        stderr.contains("warning: … 10 more warnings left out (`resilient check --all` lists every one)\n"),
        "{stderr}"
    );
}

/// A small network lists everything however long a listing: five subsystems with two warnings each print all ten.
#[test]
fn check_of_a_small_network_lists_every_warning() {
    let (_dir, scenario) = subsystems_file("five", 0.9, &[(); 5].map(|()| "omega = \"x1 - 10\"\n".to_string()));
    let run = resilient(&["check", &scenario]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let stdout = text(&run.stdout);
    assert_eq!(stdout.lines().filter(|l| l.starts_with("warning: subsystem")).count(), 10, "{stdout}");
    assert!(!stdout.contains("left out") && stdout.ends_with("is valid (10 warnings)\n"), "{stdout}");
}

/// A hub read by 19 others: its `reads` row and its per-neighbour terms χ are shortened as the listings are.
#[test]
fn check_shortens_a_hubs_neighbours_and_terms() {
    let terms: Vec<String> = (2..=20).map(|k| format!("s{k} = \"0.01*s{k}.x1\"")).collect();
    let mut star = vec![format!("interconnection = {{ {} }}\n", terms.join(", "))];
    star.extend(std::iter::repeat_n(String::new(), 19));
    let (_dir, scenario) = subsystems_file("star", 2.0, &star);
    let (shortened, every) = (resilient(&["check", &scenario]), resilient(&["check", &scenario, "--all"]));
    assert!(shortened.status.success(), "{}", text(&shortened.stderr));
    let (shortened, every) = (text(&shortened.stdout), text(&every.stdout));
    assert!(
        shortened.contains("  s1    reads s2, s3, s4, s5, s6, s7, s8, s9, …, s19, s20 (19 subsystems)  read by —\n")
    );
    assert!(shortened.contains("\n        … 9 terms χ left out\n"), "{shortened}");
    assert!(!shortened.contains("χ from s12 ") && every.contains("χ from s12 = 0.01 * s12.x1\n"), "{every}");
}

/// `check` of a ring of 1000: the table's number column widens to the count, and 100 attacked channels read as a
/// shortened line.
#[test]
fn check_of_a_ring_of_a_thousand_reads_as_a_page() {
    let run = resilient(&["check", "network:ring:1000"]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let stdout = text(&run.stdout);
    assert!(stdout.lines().count() < 80, "{stdout}");
    assert!(stdout.contains("\n  1000  p1000 "), "{stdout}");
    assert!(stdout.contains("\n     1  p1 "), "{stdout}");
    assert!(stdout.contains(" … ") && stdout.contains(" (100 channels)"), "{stdout}");
    let every = text(&resilient(&["check", "network:ring:1000", "--all"]).stdout);
    assert!(every.contains("\n   500  p500 ") && every.lines().count() > 3000, "{}", every.lines().count());
}
