//! `report.json`: everything the report says in one file, for programs.

use serde_json::{Value, json};

use resilient_experiments::ScheduleParameter;

use crate::evidence::Timing;
use crate::layout::{bounds_json, threshold_json};
use crate::paper::PaperReport;
use crate::provenance::git_commit;
use crate::run::Outcome;
use crate::tables::bounds_variants::variants_json;

/// `report.json`: the settings, the stages' wall times, the claims, each run, analysis and search with its file,
/// and every file of the report.
pub fn report_json(report: &PaperReport, timings: &[Timing], total: f64, files: &[String]) -> Value {
    let runs: Vec<Value> = report
        .evidence.runs
        .iter()
        .map(|run| {
            let outcome = run.outcome();
            json!({
                "reading": run.reading.keyword(),
                "scenario": run.paper.name(),
                "command": run.command,
                "directory": run.directory(),
                "outcome": match outcome { Outcome::Converged => "converged", Outcome::Bounded { .. } => "bounded", Outcome::Diverged { .. } => "diverged" },
                "diverged_at": run.summary.diverged.as_ref().map(|d| d.time),
                "escaped_subsystem": outcome.escaped_subsystem(),
                "mse": run.mse(),
                "paper_mse": run.paper.paper_mse(),
                "converged": run.summary.converged,
                "wall_seconds": run.summary.wall_seconds,
            })
        })
        .collect();
    let bounds: Vec<Value> = report
        .evidence.bounds
        .iter()
        .map(|b| {
            let empirical = report
                .evidence
                .threshold_of(b.paper, ScheduleParameter::Duration, b.reading)
                .and_then(|t| t.empirical());
            json!({
                "reading": b.reading.keyword(),
                "scenario": b.paper.name(),
                "file": bounds_json(b.reading, b.paper),
                "t_d_bound_log10": b.report.as_ref().ok().and_then(|r| r.duration.t_d_bound.log10()),
                "t_r_bound_log10": b.report.as_ref().ok().map(|r| r.windows.iter().map(|w| w.required_resting_time.log10()).collect::<Vec<_>>()),
                "variants": b.report.as_ref().ok().map(|r| variants_json(r, empirical)),
                "error": b.report.as_ref().err(),
            })
        })
        .collect();
    let thresholds: Vec<Value> = report
        .evidence.thresholds
        .iter()
        .map(|t| {
            json!({
                "reading": t.reading.keyword(),
                "scenario": t.spec.paper.name(),
                "parameter": t.spec.parameter.keyword(),
                "file": threshold_json(t.reading, &t.spec),
                "threshold": t.threshold_text(),
                "empirical": t.empirical(),
                "bound": t.bound.as_ref().map(|b| json!({"symbol": b.theorem.symbol(), "label": b.theorem.label(), "log10": b.log10()})),
                "conservativeness": t.ratio_text(),
                "error": t.report.as_ref().err(),
            })
        })
        .collect();
    json!({
        "version": env!("CARGO_PKG_VERSION"),
        "git_commit": git_commit(),
        "command": report.evidence.settings.command,
        "readings": report.evidence.settings.readings.iter().map(|r| r.keyword()).collect::<Vec<_>>(),
        "horizon": report.evidence.settings.horizon,
        "dt": report.evidence.settings.dt,
        "shortened": report.evidence.settings.is_shortened(),
        "threads": report.evidence.threads,
        "wall_seconds": total,
        "timings": timings.iter().map(|t| json!({"stage": t.stage, "seconds": t.seconds})).collect::<Vec<_>>(),
        "claims": report.claims,
        "runs": runs,
        "bounds": bounds,
        "thresholds": thresholds,
        "files": files,
    })
}
