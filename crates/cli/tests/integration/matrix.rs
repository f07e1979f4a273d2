//! Every command that takes a scenario, against one scenario of each kind, under both integrators: the paper's
//! built-ins, generated networks of 1, 2, 8 and 600 subsystems (600 takes the parallel right-hand side), every
//! shipped scenario file (each anomaly kind, orders 1, 2 and 3), a scenario without anomaly.
//!
//! Each run ends with exit code 0, or with 1 or 2 and one `error: …` line; never a panic (101, or the internal-error
//! code 70); and no output (standard output, standard error, any file written) holds a NaN or an infinity.
//! Horizons are short and the searches coarse, so that the whole matrix stays quick.

use crate::util::*;
use std::path::Path;

/// One scenario of each kind: (label, the name or file as given on the command line).
fn scenarios() -> Vec<(String, String)> {
    let mut scenarios: Vec<(String, String)> = Vec::new();
    for name in ["baseline", "long-duration", "bounded-duration", "insufficient-resting", "sufficient-resting"] {
        scenarios.push((format!("paper-{name}"), format!("paper:{name}")));
    }
    for (ring, grid, random) in
        [("1", "1x1", "1:1"), ("2", "1x2", "2:1"), ("8", "2x4", "8:3"), ("600", "20x30", "600:4")]
    {
        scenarios.push((format!("ring-{ring}"), format!("network:ring:{ring}")));
        scenarios.push((format!("grid-{grid}"), format!("network:grid:{grid}")));
        scenarios.push((format!("random-{random}"), format!("network:random:{random}")));
    }
    for folder in ["scenarios/paper", "scenarios/examples"] {
        let mut files: Vec<_> = std::fs::read_dir(repository().join(folder))
            .unwrap()
            .map(|entry| entry.unwrap().path())
            .filter(|path| path.extension().is_some_and(|e| e == "toml"))
            .collect();
        files.sort();
        for file in files {
            let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
            scenarios.push((format!("file-{stem}"), file.to_string_lossy().into_owned()));
        }
    }
    scenarios
}

/// The `--vary` values of `threshold`.
const VARY: [&str; 9] = ["duration", "resting", "delay", "magnitude", "bias", "ramp", "scale", "noise", "drop"];

/// The run flags of one integrator, short and coarse: 3 s (the first windows of the paper's schedules), 2.6 s on
/// generated networks (their first window is [2, 2.5) s).
fn run_flags(scenario: &str, integrator: &str) -> Vec<&'static str> {
    let horizon = if scenario.starts_with("network:") { "2.6" } else { "3" };
    match integrator {
        "rk4" => vec!["--horizon", horizon, "--integrator", "rk4", "--dt", "0.01"],
        _ => vec!["--horizon", horizon, "--integrator", "dp5", "--rtol", "1e-5", "--atol", "1e-7"],
    }
}

/// The commands of one scenario under one integrator: (label, arguments), run in order in one directory.
fn commands(scenario: &str, integrator: &str, sweep_file: &Path) -> Vec<(String, Vec<String>)> {
    let flags = run_flags(scenario, integrator);
    let mut commands: Vec<(String, Vec<&str>)> = vec![
        ("simulate".into(), [&["simulate", scenario, "--out", "run"][..], &flags].concat()),
        ("plot".into(), vec!["plot", "run"]),
    ];
    // The bounds as text under RK4 and as JSON under DP5 (the same analysis; the runs behind the box differ).
    let bounds = ["bounds", scenario, "--samples", "64"];
    match integrator {
        "rk4" => commands.push(("bounds".into(), [&bounds[..], &flags].concat())),
        _ => commands.push(("bounds-json".into(), [&bounds[..], &["--json"], &flags].concat())),
    }
    if integrator == "rk4" {
        commands.push(("check".into(), vec!["check", scenario]));
    }
    for vary in VARY {
        let search = ["threshold", scenario, "--vary", vary, "--points", "3", "--tol", "0.5", "--json"];
        commands.push((format!("threshold-{vary}"), [&search[..], &flags].concat()));
    }
    let map = [
        "map",
        scenario,
        "--x",
        "duration",
        "--x-range",
        "0.05:0.3:2",
        "--y",
        "delay",
        "--y-range",
        "0.05:0.2:2",
        "--out",
        "map",
        "--yes",
    ];
    commands.push(("map".into(), [&map[..], &flags].concat()));
    commands.push(("sweep".into(), vec!["sweep", sweep_file.to_str().unwrap(), "--out", "sweep", "--yes"]));
    commands.into_iter().map(|(label, args)| (label, args.into_iter().map(String::from).collect())).collect()
}

/// A NaN or an infinity written as a number (`NaN`, `nan`, `inf`, `-inf`, `Infinity`).
fn non_finite_token(text: &str) -> Option<String> {
    let pattern = regex::Regex::new(r"(?i)(^|[^a-z0-9_])([-+]?(nan|inf|infinity))($|[^a-z0-9_])").unwrap();
    pattern.captures(text).map(|c| {
        let at = c.get(2).unwrap().start();
        text[at.saturating_sub(60)..(at + 60).min(text.len())].to_string()
    })
}

fn text_files(dir: &Path, into: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            text_files(&path, into);
        } else if path.extension().is_some_and(|e| ["csv", "json", "md", "html", "svg", "txt"].iter().any(|t| e == *t))
        {
            into.push(path);
        }
    }
}

/// Runs one scenario's commands under one integrator; returns the failures found.
fn run_cell(root: &Path, label: &str, scenario: &str, integrator: &str) -> (usize, Vec<String>) {
    let work = root.join(format!("{label}-{integrator}"));
    std::fs::create_dir_all(&work).unwrap();
    // The sweep file: the same settings as the flags, a grid of two durations.
    let settings: String = run_flags(scenario, integrator)
        .chunks(2)
        .map(|pair| {
            let key = pair[0].trim_start_matches("--");
            if key == "integrator" { format!("{key} = {:?}\n", pair[1]) } else { format!("{key} = {}\n", pair[1]) }
        })
        .collect();
    let sweep_file = work.join("sweep.toml");
    let sweep = format!("base = {scenario:?}\n\n[settings]\n{settings}\n[grid]\nduration = [0.1, 0.2]\n");
    std::fs::write(&sweep_file, sweep).unwrap();
    let mut failures = Vec::new();
    let commands = commands(scenario, integrator, &sweep_file);
    for (command, args) in &commands {
        let out =
            std::process::Command::new(env!("CARGO_BIN_EXE_resilient")).args(args).current_dir(&work).output().unwrap();
        let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
        let name = format!("{scenario} [{integrator}] {command}");
        match out.status.code() {
            Some(0) => {}
            Some(1 | 2) => {
                if !stderr.lines().any(|line| line.starts_with("error: ")) {
                    failures.push(format!("{name}: exit {:?} without an `error:` line: {stderr}", out.status.code()));
                }
            }
            code => failures.push(format!("{name}: exit {code:?}: {stderr}")),
        }
        if stderr.contains("panicked") || stderr.contains("internal error") {
            failures.push(format!("{name}: a panic: {stderr}"));
        }
        for (stream, content) in [("stdout", &stdout), ("stderr", &stderr)] {
            if let Some(at) = non_finite_token(content) {
                failures.push(format!("{name}: a non-finite number on {stream}: …{at}…"));
            }
        }
    }
    let mut files = Vec::new();
    text_files(&work, &mut files);
    for file in files {
        let content = std::fs::read_to_string(&file).unwrap_or_default();
        if let Some(at) = non_finite_token(&content) {
            failures.push(format!("{scenario} [{integrator}] {}: a non-finite number: …{at}…", file.display()));
        }
    }
    let _ = std::fs::remove_dir_all(&work);
    (commands.len(), failures)
}

#[test]
fn every_command_on_every_kind_of_scenario_ends_cleanly() {
    let root = TempDir::created("matrix");
    let cells: Vec<(String, String, &str)> = scenarios()
        .into_iter()
        .flat_map(|(label, scenario)| ["rk4", "dp5"].map(|integrator| (label.clone(), scenario.clone(), integrator)))
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(2, 4);
    let results: Vec<(usize, Vec<String>)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut found = Vec::new();
                    loop {
                        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some((label, scenario, integrator)) = cells.get(k) else { break };
                        found.push(run_cell(root.path(), label, scenario, integrator));
                    }
                    found
                })
            })
            .collect();
        workers.into_iter().flat_map(|w| w.join().unwrap()).collect()
    });
    let runs: usize = results.iter().map(|(n, _)| n).sum();
    let failures: Vec<String> = results.into_iter().flat_map(|(_, f)| f).collect();
    assert!(failures.is_empty(), "{} of {runs} runs failed:\n{}", failures.len(), failures.join("\n"));
    // The matrix's size, as the README's reliability section states it.
    let readme = std::fs::read_to_string(repository().join("README.md")).unwrap();
    let size = format!("{} scenarios × 2 integrators", scenarios().len());
    assert!(
        readme.contains(&size) && readme.contains(&format!("{runs} runs")),
        "the README should say {size}, {runs} runs"
    );
}
