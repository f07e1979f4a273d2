//! One module per subcommand.

pub mod bench;
mod bench_bounds;
mod bench_sweep;
mod bounds;
mod check;
mod map;
mod merge;
mod paper;
mod parallel;
mod plot;
mod progress;
mod readings;
mod resume;
mod simulate;
mod sweep;
mod threshold;

use std::path::Path;
use std::process::ExitCode;

use resilient_output::{MANIFEST_JSON, Manifest, ScenarioSource, prepare_directory, write_atomic};

use crate::cli::{Cli, Command};
use crate::failure::{Failure, output, run as run_failure};

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode, Failure> {
    match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Bounds(args) => bounds::run(args),
        Command::Check(args) => check::run(args),
        Command::Threshold(args) => threshold::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Map(args) => map::run(args),
        Command::BenchSweep(args) => bench_sweep::run(args),
        Command::Paper(args) => paper::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Readings(args) => readings::run(args),
    }
}

/// The bounds of Theorems 1–2 that `map` compares with (see
/// [`resilient_experiments::threshold_request::comparison_bounds`]).
pub fn theorem_bounds(scenario: &resilient_simulation::Scenario) -> Result<resilient_bounds::BoundsReport, String> {
    resilient_experiments::threshold_request::comparison_bounds(scenario)
}

/// The command line as typed, for summaries and manifests, starting `resilient` whatever path ran the binary (so a
/// recorded command repeats on any machine).
pub fn command_line() -> String {
    let mut parts = vec!["resilient".to_string()];
    parts.extend(std::env::args().skip(1).map(|a| if a.contains(' ') { format!("'{a}'") } else { a }));
    parts.join(" ")
}

/// Makes `dir` ready for a new set of outputs (the command checked it with `check_directory` before it started):
/// creates it, and (with `--force`) removes an earlier run's manifest and the outputs it lists before any output is
/// written, so that a directory holds a `manifest.json` only beside a complete set of outputs and no stale output of
/// the earlier run.
pub fn begin_outputs(dir: &Path, force: bool) -> Result<(), Failure> {
    prepare_directory(dir, force).map_err(output)?;
    resilient_output::remove_previous_outputs(dir).map_err(output)?;
    Ok(())
}

/// Writes `dir/manifest.json` (atomically, after every output it lists): version, git commit, command line,
/// scenario sources with their SHA-256, every setting, the seeds and the outputs.
pub fn write_manifest(
    dir: &Path,
    scenarios: Vec<ScenarioSource>,
    settings: serde_json::Value,
    seeds: Vec<u64>,
    outputs: &[&str],
) -> Result<(), Failure> {
    let mut manifest = Manifest::new(command_line(), scenarios, settings);
    manifest.seeds = seeds;
    manifest.outputs = outputs.iter().map(|s| s.to_string()).collect();
    write_atomic(&dir.join(MANIFEST_JSON), manifest.to_json().as_bytes()).map_err(run_failure)
}
