//! Golden outputs: every output of the shipped scenarios (trajectories, summaries, check reports, bounds JSON and
//! text, a threshold search, sweep tables, a map, the paper report's tables, figures and JSON), digested and compared
//! with `tests/golden/digests.txt`. A restructuring proves itself by leaving every digest unchanged.
//!
//! Only what differs between two identical runs is normalised away before digesting: wall times, the git commit, and
//! the temporary and repository paths. An intended change of an output is recorded by running
//! `RESILIENT_BLESS=1 cargo test -p resilient-cli --test integration golden`, which rewrites the digest file; the
//! commit that does so says which outputs changed and why. `RESILIENT_GOLDEN_KEEP=DIR` keeps the normalised outputs
//! in `DIR` for a `diff -r` against another build's.

use crate::util::*;
use std::collections::BTreeMap;
use std::path::Path;

/// The shipped scenarios: the built-ins, the paper's files and every example file.
fn shipped_scenarios() -> Vec<(String, String)> {
    let mut scenarios: Vec<(String, String)> =
        ["baseline", "long-duration", "bounded-duration", "insufficient-resting"]
            .iter()
            .chain(&["sufficient-resting"])
            .map(|name| (format!("paper-{name}"), format!("paper:{name}")))
            .collect();
    for folder in ["scenarios/paper", "scenarios/examples"] {
        let mut files: Vec<_> = std::fs::read_dir(repository().join(folder))
            .unwrap()
            .map(|entry| entry.unwrap().path())
            .filter(|path| path.extension().is_some_and(|e| e == "toml"))
            .collect();
        files.sort();
        for file in files {
            let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
            let label = format!("{}-{stem}", folder.rsplit('/').next().unwrap());
            scenarios.push((format!("file-{label}"), file.to_string_lossy().into_owned()));
        }
    }
    for network in ["network:ring:8", "network:grid:3x3", "network:random:20:4"] {
        scenarios.push((network.replace(':', "-"), network.to_string()));
    }
    scenarios
}

/// Every command of the golden set: a label and its arguments. Each runs in a fresh working directory of its own, so
/// output directories are relative paths.
fn commands() -> Vec<(String, Vec<String>)> {
    let mut commands = Vec::new();
    let push = |commands: &mut Vec<(String, Vec<String>)>, label: String, args: &[&str]| {
        commands.push((label, args.iter().map(|a| a.to_string()).collect()));
    };
    for (label, scenario) in shipped_scenarios() {
        push(&mut commands, format!("simulate-{label}"), &["simulate", &scenario, "--out", "run"]);
        push(&mut commands, format!("check-{label}"), &["check", &scenario]);
        let replay_only = !label.contains("kind-");
        if replay_only && !label.starts_with("network") && !label.ends_with("baseline") {
            push(&mut commands, format!("bounds-{label}"), &["bounds", &scenario, "--json"]);
        }
    }
    for scenario in ["paper:baseline", "paper:bounded-duration", "paper:sufficient-resting"] {
        let label = scenario.replace(':', "-");
        push(
            &mut commands,
            format!("simulate-dp5-{label}"),
            &["simulate", scenario, "--integrator", "dp5", "--out", "run"],
        );
        push(&mut commands, format!("bounds-text-{label}"), &["bounds", scenario]);
    }
    for omega in ["one", "norm1"] {
        let args = ["simulate", "paper:bounded-duration", "--omega", omega, "--weights", "--out", "run"];
        push(&mut commands, format!("simulate-omega-{omega}"), &args);
    }
    let args = ["simulate", "paper:long-duration", "--replay", "controller", "--record", "1,3", "--out", "run"];
    push(&mut commands, "simulate-replay-controller".into(), &args);
    let args = ["simulate", "network:ring:8", "--record", "all", "--sigma", "1", "--sample", "0.05", "--out", "run"];
    push(&mut commands, "simulate-ring-record-all".into(), &args);
    for vary in ["duration", "resting", "delay"] {
        let (scenario, horizon) =
            if vary == "resting" { ("paper:sufficient-resting", "15") } else { ("paper:bounded-duration", "6") };
        let args =
            ["threshold", scenario, "--vary", vary, "--horizon", horizon, "--points", "6", "--tol", "0.02", "--json"];
        push(&mut commands, format!("threshold-{vary}"), &args);
    }
    let args = ["threshold", "paper:bounded-duration", "--vary", "duration", "--horizon", "6", "--points", "6"];
    push(&mut commands, "threshold-text".into(), &[&args[..], &["--tol", "0.02"]].concat());
    for (sweep, shard) in
        [("duration-delay-grid", "1/6"), ("random-schedules", "2/20"), ("resting-grid-on-file", "3/12")]
    {
        let file = file(&format!("scenarios/sweeps/{sweep}.toml"));
        push(&mut commands, format!("sweep-{sweep}"), &["sweep", &file, "--shard", shard, "--out", "sweep"]);
    }
    let args = [
        "map",
        "paper:bounded-duration",
        "--x",
        "duration",
        "--y",
        "delay",
        "--x-range",
        "0.1:0.6:4",
        "--y-range",
        "0.05:0.3:3",
        "--horizon",
        "4",
        "--out",
        "map",
    ];
    push(&mut commands, "map".into(), &args);
    let args = ["paper", "--horizon", "15", "--dt", "0.01", "--points", "4", "--tol", "0.1", "--readings"];
    push(&mut commands, "paper".into(), &[&args[..], &["default,one", "--out", "report"]].concat());
    push(&mut commands, "plot".into(), &["simulate", "paper:insufficient-resting", "--out", "run"]);
    commands
}

/// Text with what differs between two identical runs replaced: wall times, the commit, paths.
fn normalise(text: &str, work: &Path) -> String {
    let root = repository();
    let canonical = std::fs::canonicalize(&root).unwrap();
    let mut text = text.replace(&work.to_string_lossy().into_owned(), "<work>");
    text = text.replace(&canonical.to_string_lossy().into_owned(), "<repository>");
    text = text.replace(&root.to_string_lossy().into_owned(), "<repository>");
    let patterns = [
        // JSON fields that hold a wall time or the build's commit.
        (r#""(wall_seconds|seconds|elapsed_seconds|git_commit)": ("[^"]*"|[-0-9.e+]+)"#, r#""$1": <varies>"#),
        // The build's commit as the report prints it.
        (r"commit (`|<code>)[0-9a-f]{40}(-dirty)?", "commit $1<varies>"),
        // Durations as printed: "13.6 ms", "in 1.9 s", "(33.0 runs/s)".
        (r"\b[0-9]+(\.[0-9]+)? (ms|µs|ns)\b", "<time>"),
        (r"\bin [0-9]+(\.[0-9]+)? s\b", "in <time>"),
        // A sweep's estimate, from a timed first run: `estimated 1.2 s (from one run of 1.1 s)`.
        (r"\b(estimated|one run of) [0-9]+(\.[0-9]+)? (s|min [0-9]+ s|h)\b", "$1 <time>"),
        (r"[0-9]+(\.[0-9]+)? runs/s", "<rate>"),
        (r"(wall time|took|ran for)[^\n|]*", "$1 <time>"),
    ];
    for (pattern, replacement) in patterns {
        text = regex::Regex::new(pattern).unwrap().replace_all(&text, replacement).into_owned();
    }
    // A CSV table's wall-time column.
    if text.lines().next().is_some_and(|header| header.split(',').any(|name| name == "wall_seconds")) {
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let column = reader.headers().unwrap().iter().position(|name| name == "wall_seconds").unwrap();
        let mut writer = csv::Writer::from_writer(Vec::new());
        writer.write_record(reader.headers().unwrap()).unwrap();
        for record in reader.records() {
            let record: Vec<String> = record
                .unwrap()
                .iter()
                .enumerate()
                .map(|(i, cell)| if i == column { "<varies>".to_string() } else { cell.to_string() })
                .collect();
            writer.write_record(&record).unwrap();
        }
        text = String::from_utf8(writer.into_inner().unwrap()).unwrap();
    }
    text
}

/// The digest of one output: SHA-256 of its normalised bytes (text files) or of its bytes (images).
fn digest(path: &Path, work: &Path) -> (String, Vec<u8>) {
    use sha2::{Digest, Sha256};
    let bytes = std::fs::read(path).unwrap();
    let is_text = path.extension().is_some_and(|e| ["csv", "json", "md", "html", "svg", "txt"].iter().any(|t| e == *t));
    let content = if is_text { normalise(&String::from_utf8(bytes).unwrap(), work).into_bytes() } else { bytes };
    let hex = Sha256::digest(&content).iter().map(|byte| format!("{byte:02x}")).collect();
    (hex, content)
}

fn files_under(dir: &Path, into: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() { files_under(&path, into) } else { into.push(path) }
    }
}

#[test]
fn golden_outputs_of_the_shipped_scenarios_are_unchanged() {
    let root = TempDir::created("golden");
    let keep = std::env::var_os("RESILIENT_GOLDEN_KEEP").map(std::path::PathBuf::from);
    let mut digests = BTreeMap::new();
    let commands = commands();
    // The commands are independent: run them on every core, each in its own directory.
    let results: Vec<_> = std::thread::scope(|scope| {
        let chunks: Vec<_> = commands.chunks(commands.len().div_ceil(2)).collect();
        let handles: Vec<_> = chunks
            .into_iter()
            .map(|chunk| {
                let root = root.path();
                scope.spawn(move || {
                    chunk
                        .iter()
                        .map(|(label, args)| {
                            let work = root.join(label);
                            std::fs::create_dir_all(&work).unwrap();
                            let work = std::fs::canonicalize(&work).unwrap();
                            let args: Vec<&str> = args.iter().map(String::as_str).collect();
                            let out = std::process::Command::new(env!("CARGO_BIN_EXE_resilient"))
                                .args(&args)
                                .current_dir(&work)
                                .output()
                                .unwrap();
                            if label == "plot" && out.status.success() {
                                let plot = std::process::Command::new(env!("CARGO_BIN_EXE_resilient"))
                                    .args(["plot", "run"])
                                    .current_dir(&work)
                                    .output()
                                    .unwrap();
                                assert!(plot.status.success(), "plot: {}", text(&plot.stderr));
                            }
                            (label.clone(), work, out)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    for (label, work, out) in results {
        assert!(out.status.success(), "{label}: exit {:?}: {}", out.status.code(), text(&out.stderr));
        std::fs::write(work.join("stdout.txt"), &out.stdout).unwrap();
        let mut files = Vec::new();
        files_under(&work, &mut files);
        for file in files {
            let name = format!("{label}/{}", file.strip_prefix(&work).unwrap().to_string_lossy());
            let (sha, content) = digest(&file, &work);
            if let Some(keep) = &keep {
                let target = keep.join(&name);
                std::fs::create_dir_all(target.parent().unwrap()).unwrap();
                std::fs::write(target, content).unwrap();
            }
            digests.insert(name, sha);
        }
    }
    let written: String = digests.iter().map(|(name, sha)| format!("{sha}  {name}\n")).collect();
    let golden_file = repository().join("tests/golden/digests.txt");
    if std::env::var_os("RESILIENT_BLESS").is_some() {
        std::fs::create_dir_all(golden_file.parent().unwrap()).unwrap();
        std::fs::write(&golden_file, &written).unwrap();
        return;
    }
    let golden = std::fs::read_to_string(&golden_file).expect("tests/golden/digests.txt (RESILIENT_BLESS=1 writes it)");
    let expected: BTreeMap<&str, &str> =
        golden.lines().filter_map(|line| line.split_once("  ")).map(|(sha, name)| (name, sha)).collect();
    let mut differences = Vec::new();
    for (name, sha) in &digests {
        match expected.get(name.as_str()) {
            None => differences.push(format!("new output {name}")),
            Some(old) if old != sha => differences.push(format!("changed {name}")),
            Some(_) => {}
        }
    }
    for name in expected.keys() {
        if !digests.contains_key(*name) {
            differences.push(format!("missing output {name}"));
        }
    }
    assert!(
        differences.is_empty(),
        "{} of {} outputs differ from tests/golden/digests.txt (RESILIENT_GOLDEN_KEEP=DIR keeps them for a diff):\n{}",
        differences.len(),
        digests.len(),
        differences.join("\n")
    );
}
