//! The report end to end on a shortened horizon: every file is there and well formed, no table holds NaN or inf,
//! and the paper's numbers in the tables are those of docs/model.md §8.

use std::path::Path;

use resilient_cases::PaperScenario;
use resilient_experiments::{SearchMethod, SearchSettings};
use resilient_output::{RunDirectory, ScenarioSource};
use resilient_report::{PaperReport, Reading, ReportSettings, Verdict, write_report};

/// docs/model.md §8, as written there: Table I long, bounded; Table II insufficient, sufficient.
const PAPER_TABLE_I_LONG: [f64; 4] = [1.61, 4.36, 2.07e2, 0.93];
const PAPER_TABLE_I_BOUNDED: [f64; 4] = [0.92, 1.77, 1.13, 0.54];
const PAPER_TABLE_II_INSUFFICIENT: [f64; 4] = [0.76, 0.85, 0.67, 7.31e164];
const PAPER_TABLE_II_SUFFICIENT: [f64; 4] = [0.52, 0.58, 0.46, 0.85];

use resilient_test_support::temp::TempDir;

fn shortened() -> ReportSettings {
    ReportSettings {
        readings: Reading::ALL.to_vec(),
        horizon: Some(3.0),
        dt: Some(0.005),
        thresholds: Some(SearchSettings {
            tolerance: 0.25,
            points: 3,
            minimum: None,
            maximum: None,
            method: SearchMethod::Direct,
        }),
        command: "resilient paper --horizon 3 --dt 0.005 --points 3 --tol 0.25".into(),
        explore: false,
    }
}

/// Every cell of a CSV file is empty, a word, or a finite number; returns the rows as maps.
fn read_csv(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells.len(), header.len(), "{}: {line}", path.display());
            for cell in &cells {
                let lower = cell.to_ascii_lowercase();
                assert!(!lower.contains("nan") && lower != "inf" && lower != "-inf", "{}: `{cell}`", path.display());
                if let Ok(v) = cell.parse::<f64>() {
                    assert!(v.is_finite(), "{}: {cell}", path.display());
                }
            }
            header.iter().cloned().zip(cells.iter().map(|c| c.to_string())).collect()
        })
        .collect()
}

/// A Markdown/HTML text holds no `NaN` and no `inf` as a number.
fn assert_no_non_finite(name: &str, text: &str) {
    for word in text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '+')) {
        let lower = word.to_ascii_lowercase();
        assert!(lower != "nan" && lower != "inf" && lower != "-inf" && lower != "infinity", "{name}: `{word}`");
    }
}

#[test]
fn the_report_runs_end_to_end_and_writes_every_file() {
    let dir = TempDir::new("end-to-end");
    let settings = shortened();
    let lines = std::sync::Mutex::new(Vec::<String>::new());
    let progress = |line: &str| lines.lock().unwrap().push(line.to_string());
    let report = PaperReport::build(&settings, &progress).unwrap();
    let readings = Reading::ALL.len();
    assert_eq!(report.evidence.runs.len(), 5 * readings, "five scenarios per reading");
    assert_eq!(report.evidence.bounds.len(), 4 * readings, "the four anomaly scenarios per reading");
    assert_eq!(report.evidence.thresholds.len(), 5 * readings, "five searches per reading");
    let written = write_report(&report, dir.path(), false, &progress).unwrap();
    let lines = lines.into_inner().unwrap();
    for stage in ["[1/4] simulating", "[2/4] resilience bounds", "[3/4] empirical thresholds", "[4/4] writing"] {
        assert!(lines.iter().any(|l| l.starts_with(stage)), "no progress line `{stage}` in {lines:?}");
    }
    assert!(written.total_seconds.is_finite() && written.total_seconds > 0.0);

    // Figures: the paper's Figs. 4–11 and the baseline under the defaults, the state figures of every other reading.
    let mut figures = vec![
        "figures/fig04-long-duration-anomaly-flag",
        "figures/fig05-long-duration-states",
        "figures/fig06-bounded-duration-anomaly-flag",
        "figures/fig07-bounded-duration-states",
        "figures/fig08-insufficient-resting-anomaly-flag",
        "figures/fig09-insufficient-resting-states",
        "figures/fig10-sufficient-resting-anomaly-flag",
        "figures/fig11-sufficient-resting-states",
        "figures/baseline-states",
    ]
    .into_iter()
    .map(String::from)
    .collect::<Vec<_>>();
    for reading in Reading::ALL.iter().skip(1).map(|r| r.keyword()) {
        for name in [
            "fig05-long-duration",
            "fig07-bounded-duration",
            "fig09-insufficient-resting",
            "fig11-sufficient-resting",
            "baseline",
        ] {
            figures.push(format!("figures/{reading}/{name}-states"));
        }
    }
    for stem in &figures {
        let svg = std::fs::read_to_string(dir.path().join(format!("{stem}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.len() > 2_000, "{stem}.svg is {} bytes", svg.len());
        let png = std::fs::read(dir.path().join(format!("{stem}.png"))).unwrap();
        assert!(png.len() > 10_000, "{stem}.png is {} bytes", png.len());
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let info = decoder.read_info().unwrap().info().clone();
        assert_eq!(info.width, 1000, "{stem}: drawn for the column width");
        assert!(info.height > 300, "{stem}");
        assert!(written.files.contains(&format!("{stem}.png")), "{stem} listed");
    }
    // The verdict at a glance opens with the claims × readings figure: every claim's row and every reading's column.
    let labels: Vec<String> = report.claims.iter().map(|c| c.label.replace('<', "&lt;")).collect();
    let labels: Vec<&str> = labels.iter().map(String::as_str).collect();
    let keywords: Vec<&str> = Reading::ALL.iter().map(|r| r.keyword()).collect();
    assert!(svg_holds(dir.path(), "figures/verdicts", &labels), "a row per claim (SVG-escaped)");
    assert!(svg_holds(dir.path(), "figures/verdicts", &keywords), "a column per reading");
    assert!(written.files.contains(&"figures/verdicts.png".to_string()));
    figures.push("figures/verdicts".into());
    assert!(svg_holds(
        dir.path(),
        "figures/fig07-bounded-duration-states",
        &["subsystem 4", "time t (s)", "replay window"]
    ));
    assert!(svg_holds(dir.path(), "figures/fig06-bounded-duration-anomaly-flag", &["J(t)", "0.63 s"]));

    // Tables: the paper's numbers equal docs/model.md §8, read through PaperScenario::paper_mse and as written there.
    let table1 = read_csv(&dir.path().join("tables/table1.csv"));
    let table2 = read_csv(&dir.path().join("tables/table2.csv"));
    assert_eq!(table1.len(), Reading::ALL.len() * 2 * 4, "readings × 2 scenarios × 4 states");
    assert_eq!(table2.len(), table1.len());
    for (rows, paper, spec) in [
        (&table1, PaperScenario::LongDuration, PAPER_TABLE_I_LONG),
        (&table1, PaperScenario::BoundedDuration, PAPER_TABLE_I_BOUNDED),
        (&table2, PaperScenario::InsufficientResting, PAPER_TABLE_II_INSUFFICIENT),
        (&table2, PaperScenario::SufficientResting, PAPER_TABLE_II_SUFFICIENT),
    ] {
        assert_eq!(paper.paper_mse().unwrap(), spec, "{}: PaperScenario::paper_mse is docs/model.md §8", paper.name());
        for reading in Reading::ALL {
            for (i, expected) in spec.iter().enumerate() {
                let row = rows
                    .iter()
                    .find(|r| {
                        r["reading"] == reading.keyword()
                            && r["scenario"] == paper.short_name()
                            && r["state"] == format!("x{}_1", i + 1)
                    })
                    .unwrap_or_else(|| panic!("no row for {reading} {} x{}_1", paper.name(), i + 1));
                assert_eq!(row["paper_mse"].parse::<f64>().unwrap(), *expected);
                let ours: f64 = row["our_mse"].parse().unwrap();
                let run = report.evidence.run(paper, reading).unwrap();
                assert_eq!(ours, run.mse()[i]);
                assert_eq!(row["diverged_at"].is_empty(), run.summary.diverged.is_none());
            }
        }
    }
    let md_tables = std::fs::read_to_string(dir.path().join("tables/tables.md")).unwrap();
    assert!(md_tables.contains("| MSE x_41 | 7.31 × 10^164 |"), "Table II prints the paper's 7.31e164");
    assert!(md_tables.contains("| MSE x_31 | 207 |"));
    assert_no_non_finite("tables.md", &md_tables);
    let bounds = read_csv(&dir.path().join("tables/bounds.csv"));
    assert_eq!(bounds.len(), Reading::ALL.len() * (6 + 6 + 2 + 2), "one row per reading and window");
    for row in &bounds {
        let log10: f64 = row["t_d_bound_log10"].parse().unwrap();
        assert!((-8.0..-4.0).contains(&log10), "t_d* is microseconds: 10^{log10}");
        assert!(row["t_r_bound_log10"].parse::<f64>().unwrap() > 100.0);
    }
    let thresholds = read_csv(&dir.path().join("tables/thresholds.csv"));
    assert!(!thresholds.is_empty());

    // The report: Markdown and self-contained HTML, claim by claim.
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert_no_non_finite("report.md", &md);
    let without_images: String = html
        .split("base64,")
        .enumerate()
        .map(|(k, part)| if k == 0 { part } else { part.split_once('"').map_or("", |(_, rest)| rest) })
        .collect();
    assert!(without_images.contains("Claim by claim") && without_images.len() < html.len() / 4);
    assert_no_non_finite("report.html", &without_images);
    for text in [
        "## Verdict at a glance",
        "## Table I",
        "## Table II",
        "## Claim by claim",
        "Theorem 1",
        "This is a shortened run",
        "Produced in",
    ] {
        assert!(md.contains(text), "report.md lacks `{text}`");
    }
    assert_eq!(html.matches("data:image/png;base64,").count(), figures.len(), "every figure inline");
    assert!(!html.contains("<img src=\"figures/"), "no figure is linked instead of inlined");
    for claim in &report.claims {
        assert_eq!(claim.checks.len(), Reading::ALL.len(), "{}: one check per reading", claim.id);
        assert!(md.contains(&claim.statement), "{} in the report", claim.id);
    }
    // Theorem 1 does not cover the paper's 0.63 s windows under any reading: t_d* is microseconds.
    let theorem1 = report.claims.iter().find(|c| c.id == "theorem1-covers-simulation").unwrap();
    assert!(theorem1.checks.iter().all(|c| c.verdict == Verdict::DoesNotReproduce), "{theorem1:?}");

    // Every run's files, and a manifest listing every output.
    for run in &report.evidence.runs {
        for file in ["trajectory.csv", "summary.json", "manifest.json"] {
            let path = dir.path().join(run.directory()).join(file);
            assert!(std::fs::metadata(&path).unwrap().len() > 100, "{}", path.display());
        }
    }
    // A run's directory is the one `resilient simulate --out` writes for the same run, byte for byte.
    let run = &report.evidence.runs[0];
    let alone = TempDir::new("report-run-alone");
    let source = ScenarioSource::builtin(run.paper.name());
    RunDirectory { scenario: &run.scenario, result: &run.result, source: &source, command: &run.command }
        .write(alone.path(), false)
        .unwrap();
    for file in ["trajectory.csv", "summary.json", "manifest.json"] {
        let read = |base: &Path| std::fs::read(base.join(file)).unwrap();
        assert!(read(&dir.path().join(run.directory())) == read(alone.path()), "{file} of {}", run.directory());
    }
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("manifest.json")).unwrap()).unwrap();
    let outputs: Vec<&str> = manifest["outputs"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    for file in &written.files {
        assert!(dir.path().join(file).is_file(), "{file} listed and written");
        assert!(outputs.contains(&file.as_str()), "{file} in the manifest");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report.json")).unwrap()).unwrap();
    assert_eq!(json["runs"].as_array().unwrap().len(), 5 * Reading::ALL.len());
    assert_eq!(json["shortened"], true);
    // On disk: exactly the listed files and the manifest (no temporary, nothing unlisted).
    let on_disk = files_below(dir.path());
    let mut expected: Vec<String> = written.files.clone();
    expected.push("manifest.json".into());
    expected.sort();
    expected.dedup();
    assert_eq!(on_disk, expected);

    // Writing again replaces the previous report with the same files; a foreign non-empty directory is refused.
    let again = write_report(&report, dir.path(), false, &|_| {}).unwrap();
    assert_eq!(again.files, written.files);
    assert_eq!(files_below(dir.path()), expected);
    let foreign = TempDir::new("foreign");
    std::fs::create_dir_all(foreign.path()).unwrap();
    std::fs::write(foreign.path().join("notes.txt"), "mine").unwrap();
    assert!(write_report(&report, foreign.path(), false, &|_| {}).is_err());
    assert_eq!(std::fs::read_to_string(foreign.path().join("notes.txt")).unwrap(), "mine");
}

/// Every file below `dir`, as sorted paths relative to it (`/`-separated).
fn files_below(dir: &Path) -> Vec<String> {
    let mut files = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(current) = pending.pop() {
        for entry in std::fs::read_dir(&current).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else {
                let relative = path.strip_prefix(dir).unwrap();
                files
                    .push(relative.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/"));
            }
        }
    }
    files.sort();
    files
}

fn svg_holds(dir: &Path, stem: &str, texts: &[&str]) -> bool {
    let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
    texts.iter().all(|t| svg.contains(t))
}

#[test]
fn settings_are_checked() {
    let mut settings = shortened();
    settings.readings = vec![Reading::OmegaOne];
    assert!(PaperReport::build(&settings, &|_| {}).is_err(), "the defaults come first");
    let mut settings = shortened();
    settings.horizon = Some(-1.0);
    assert!(PaperReport::build(&settings, &|_| {}).is_err());
    let mut settings = shortened();
    settings.dt = Some(0.5);
    assert!(PaperReport::build(&settings, &|_| {}).is_err(), "dt above τ = 0.18 s is refused");
}

#[test]
fn a_search_failing_at_its_benign_end_shows_no_conservativeness() {
    use resilient_experiments::{ScheduleParameter, Target, Theorem, TheoremBound, ThresholdOutcome, ThresholdProblem};
    use resilient_report::THRESHOLD_SEARCHES;
    use resilient_report::thresholds::ThresholdEntry;

    // Window 3 alone almost gone, the other five windows still make the run diverge (as under `norm1`).
    let scenario = PaperScenario::BoundedDuration.scenario();
    let scenario = scenario
        .modified(|p| {
            p.settings.horizon = 10.0;
        })
        .expect("valid settings");
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, Some(Target::Window(3))).unwrap();
    let settings =
        SearchSettings { tolerance: 1e-3, points: 4, minimum: None, maximum: None, method: SearchMethod::Direct };
    let bound = TheoremBound::seconds(Theorem::Duration, 1.552e-6);
    let search = problem.run(&settings, Some(bound)).unwrap();
    assert!(matches!(search.search.outcome, ThresholdOutcome::FailsEverywhere { .. }), "{:?}", search.search.outcome);
    let entry = ThresholdEntry {
        spec: THRESHOLD_SEARCHES[0],
        reading: Reading::Defaults,
        bound: Some(bound),
        bound_note: None,
        report: Ok(search),
        boundary_probe: None,
    };
    let ratio = entry.ratio_text();
    assert!(ratio.starts_with("no comparison: the run fails already at the benign end"), "{ratio}");
    assert!(!ratio.contains('<'), "{ratio}");
}
