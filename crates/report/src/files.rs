//! Writing the report into its directory: the directory made ready (a previous report replaced), every run's
//! files, the figures, the tables, the analyses and searches as JSON, `report.md`, `report.html`, `report.json`,
//! and `manifest.json` last, each file written atomically.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;
use resilient_cases::{PaperScenario, PaperTable};
use resilient_output::{Manifest, RunDirectory, ScenarioSource, prepare_directory, write_atomic};
use resilient_plot::{render_png, render_svg};
use serde_json::json;

use crate::ReportError;
use crate::contents::{RenderedFigure, document};
use crate::evidence::{Evidence, Timing};
use crate::figures::RunPlot;
use crate::layout::{
    BOUNDS_CSV, READINGS, READINGS_STEM, REPORT_HTML, REPORT_JSON, REPORT_MD, TABLES_MD, THRESHOLDS_CSV, VERDICTS_STEM,
    bounds_json, figure_jobs, folders, probe_json, table_csv, threshold_json,
};
use crate::paper::PaperReport;
use crate::report_json::report_json;
use crate::tables::bounds::bounds_csv;
use crate::tables::mse::mse_csv;
use crate::tables::tables_document;
use crate::tables::thresholds::thresholds_csv;

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// Every file, relative to the report's directory, sorted.
    pub files: Vec<String>,
    /// Wall-clock seconds from the start of the build to the report's text (the time the report states).
    pub total_seconds: f64,
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Output(resilient_output::OutputError::Io { path: path.to_path_buf(), source })
}

/// Makes `dir` ready for a report: creates it, accepts an empty one, replaces a previous report (the files its
/// `manifest.json` lists as outputs are removed first, so no stale file survives), and accepts any other
/// non-empty directory only with `force`.
pub fn prepare_report_directory(dir: &Path, force: bool) -> Result<(), ReportError> {
    let manifest_path = dir.join(resilient_output::MANIFEST_JSON);
    let previous_report = std::fs::read_to_string(&manifest_path)
        .ok()
        .and_then(|text| serde_json::from_str::<Manifest>(&text).ok())
        .is_some_and(|m| m.outputs.iter().any(|o| o == REPORT_MD) && m.outputs.iter().any(|o| o == REPORT_JSON));
    if previous_report {
        resilient_output::remove_previous_outputs(dir)?;
        Ok(())
    } else {
        Ok(prepare_directory(dir, force)?)
    }
}

/// JSON text as the report's files hold it: pretty, with a final line break.
fn pretty(value: &serde_json::Value) -> String {
    serde_json::to_string_pretty(value).expect("JSON serializes") + "\n"
}

/// The report's manifest: the command, the five scenarios, the settings and every output.
fn manifest(evidence: &Evidence, outputs: Vec<String>) -> Manifest {
    let settings = &evidence.settings;
    let mut manifest = Manifest::new(
        settings.command.clone(),
        PaperScenario::ALL.iter().map(|p| ScenarioSource::builtin(p.name())).collect(),
        json!({
            "readings": settings.readings.iter().map(|r| r.keyword()).collect::<Vec<_>>(),
            "horizon": settings.horizon,
            "dt": settings.dt,
            "threshold_tolerance": settings.thresholds.map(|s| s.tolerance),
            "threshold_points": settings.thresholds.map(|s| s.points),
            "threads": evidence.threads,
        }),
    );
    manifest.outputs = outputs;
    manifest
}

/// Writes every run's directory (`runs/<reading>/<scenario>/`) as `resilient simulate --out` does
/// ([`RunDirectory`]); returns the files written, relative to `dir`.
fn write_runs(evidence: &Evidence, dir: &Path, force: bool) -> Result<Vec<String>, ReportError> {
    let run_files: Vec<Vec<String>> = evidence
        .runs
        .par_iter()
        .map(|run| {
            let sub = run.directory();
            let source = ScenarioSource::builtin(run.paper.name());
            let directory =
                RunDirectory { scenario: &run.scenario, result: &run.result, source: &source, command: &run.command };
            let written = directory.write(&dir.join(&sub), force)?;
            Ok(written.iter().map(|f| format!("{sub}/{f}")).collect())
        })
        .collect::<Result<_, ReportError>>()?;
    Ok(run_files.into_iter().flatten().collect())
}

/// Writes the report into `dir` (refusing a non-empty directory without `force`), reporting progress.
pub fn write_report(
    report: &PaperReport,
    dir: &Path,
    force: bool,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<Written, ReportError> {
    let evidence = &report.evidence;
    prepare_report_directory(dir, force)?;
    let stage = Evidence::stages(&evidence.settings);
    let clock = Instant::now();
    for folder in folders(&evidence.settings) {
        let path = dir.join(folder);
        std::fs::create_dir_all(&path).map_err(io_error(&path))?;
    }
    let plots: Vec<RunPlot> = evidence
        .runs
        .par_iter()
        .map(|run| RunPlot::new(&run.summary, run.trajectory()).map_err(|e| ReportError::Input(e.to_string())))
        .collect::<Result<_, _>>()?;
    let jobs = figure_jobs(report, &plots);
    progress(&format!(
        "[{stage}/{stage}] writing {} run directories, {} figures (SVG + PNG), tables and the report",
        evidence.runs.len(),
        jobs.len()
    ));
    // The run directories and the figures, each in parallel and both at once (neither waits for the other's tail).
    let (files, rendered) = rayon::join(
        || write_runs(evidence, dir, force),
        || {
            jobs.par_iter()
                .map(|job| {
                    let svg = render_svg(&job.figure)?;
                    let png = render_png(&job.figure)?;
                    write_atomic(&dir.join(format!("{}.svg", job.stem)), svg.as_bytes())?;
                    write_atomic(&dir.join(format!("{}.png", job.stem)), &png)?;
                    Ok((job.stem.clone(), RenderedFigure { alt: job.alt(), caption: job.caption.clone(), png }))
                })
                .collect::<Result<Vec<(String, RenderedFigure)>, ReportError>>()
        },
    );
    let (mut files, rendered) = (files?, rendered?);
    let mut figures = BTreeMap::new();
    if let Some(results) = &evidence.reading_space {
        use resilient_experiments::readings::output;
        let horizon = evidence.settings.horizon.unwrap_or(PaperScenario::Baseline.scenario().settings().horizon);
        let figure = output::figure(results, horizon);
        let (svg, png) = (render_svg(&figure)?, render_png(&figure)?);
        for (name, bytes) in [
            (format!("{READINGS}/readings.csv"), output::to_csv(results).into_bytes()),
            (format!("{READINGS}/readings.json"), pretty(&output::to_json(results, horizon)).into_bytes()),
            (format!("{READINGS_STEM}.svg"), svg.into_bytes()),
            (format!("{READINGS_STEM}.png"), png.clone()),
        ] {
            write_atomic(&dir.join(&name), &bytes)?;
            files.push(name);
        }
        let caption = "Claims (a)–(i) of Section V (columns) under every reading of the open choices (rows, most \
                       claims first); the strips show each row's robust law, replay mode and Ω."
            .to_string();
        figures.insert(READINGS_STEM.to_string(), RenderedFigure { alt: figure.title.clone(), caption, png });
    }
    {
        let figure = crate::figures::verdict_matrix(&report.claims, &evidence.settings.readings);
        let (svg, png) = (render_svg(&figure)?, render_png(&figure)?);
        write_atomic(&dir.join(format!("{VERDICTS_STEM}.svg")), svg.as_bytes())?;
        write_atomic(&dir.join(format!("{VERDICTS_STEM}.png")), &png)?;
        files.push(format!("{VERDICTS_STEM}.svg"));
        files.push(format!("{VERDICTS_STEM}.png"));
        let caption = "The verdict at a glance: each claim of Section V (rows) under each main reading (columns), \
                       from the checks of the table below."
            .to_string();
        figures.insert(VERDICTS_STEM.to_string(), RenderedFigure { alt: figure.title.clone(), caption, png });
    }
    for (stem, figure) in rendered {
        files.push(format!("{stem}.svg"));
        files.push(format!("{stem}.png"));
        figures.insert(stem, figure);
    }
    let mut write = |name: String, contents: &[u8]| -> Result<(), ReportError> {
        write_atomic(&dir.join(&name), contents)?;
        files.push(name);
        Ok(())
    };
    for table in PaperTable::ALL {
        write(table_csv(table), mse_csv(evidence, table).as_bytes())?;
    }
    write(TABLES_MD.into(), tables_document(evidence).to_markdown().as_bytes())?;
    write(BOUNDS_CSV.into(), bounds_csv(evidence).as_bytes())?;
    if evidence.settings.thresholds.is_some() {
        write(THRESHOLDS_CSV.into(), thresholds_csv(evidence).as_bytes())?;
    }
    for b in &evidence.bounds {
        let value = match &b.report {
            Ok(r) => r.to_json(),
            Err(e) => json!({ "scenario": b.paper.name(), "error": e }),
        };
        write(bounds_json(b.reading, b.paper), pretty(&value).as_bytes())?;
    }
    for t in &evidence.thresholds {
        let text = match &t.report {
            Ok(r) => r.to_json(),
            Err(e) => pretty(&json!({ "scenario": t.spec.paper.name(), "error": e })),
        };
        write(threshold_json(t.reading, &t.spec), text.as_bytes())?;
        if let Some(Ok(probe)) = &t.boundary_probe {
            write(probe_json(t.reading, &t.spec), probe.to_json().as_bytes())?;
        }
    }
    let mut timings = evidence.timings.clone();
    timings.push(Timing { stage: "figures and files".into(), seconds: clock.elapsed().as_secs_f64() });
    let total = evidence.started.elapsed().as_secs_f64();
    let doc = document(report, &timings, &figures, total);
    write(REPORT_MD.into(), doc.to_markdown().as_bytes())?;
    write(REPORT_HTML.into(), doc.to_html().as_bytes())?;
    let mut listed = files.clone();
    listed.extend([REPORT_JSON.to_string(), resilient_output::MANIFEST_JSON.to_string()]);
    listed.sort();
    write_atomic(&dir.join(REPORT_JSON), pretty(&report_json(report, &timings, total, &listed)).as_bytes())?;
    let manifest = manifest(evidence, listed.clone());
    write_atomic(&dir.join(resilient_output::MANIFEST_JSON), manifest.to_json().as_bytes())?;
    Ok(Written { files: listed, total_seconds: total })
}
