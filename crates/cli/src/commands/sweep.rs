//! `resilient sweep`: run a sweep file (or one shard of it) in parallel and write its table.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use resilient_experiments::sweep::{
    METADATA_JSON, PARQUET_AVAILABLE, RESULTS_CSV, RESULTS_PARQUET, Shard, SweepFile, SweepMetadata, SweepPlan,
    SweepTable, fingerprint, records_csv,
};
use resilient_output::{prepare_directory, write_atomic};

use crate::cli::SweepArgs;
use crate::commands::command_line;
use crate::commands::parallel::{duration_text, pool, run_estimated};
use crate::failure::{Failure, input, output, run as run_failure};
use crate::overrides::Overrides;
use crate::scenarios;

/// Refuses `--parquet` in a build without the feature, before anything runs.
pub fn check_parquet(parquet: bool) -> Result<(), Failure> {
    if parquet && !PARQUET_AVAILABLE {
        return Err(input(
            "--parquet: this build has no Parquet support; rebuild with `cargo build --release --features parquet`",
        ));
    }
    Ok(())
}

/// Writes the table (CSV, and Parquet when asked) and the metadata into `dir`, each atomically.
pub fn write_table(dir: &Path, table: &SweepTable, metadata: &SweepMetadata, parquet: bool) -> Result<(), Failure> {
    let csv = dir.join(RESULTS_CSV);
    let parquet_bytes = if parquet { Some(to_parquet(table)?) } else { None };
    write_atomic(&csv, &table.to_csv()).map_err(run_failure)?;
    if let Some(bytes) = parquet_bytes {
        write_atomic(&dir.join(RESULTS_PARQUET), &bytes).map_err(run_failure)?;
    }
    write_atomic(&dir.join(METADATA_JSON), metadata.to_json().as_bytes()).map_err(run_failure)?;
    let extra = if parquet { format!(", {RESULTS_PARQUET}") } else { String::new() };
    println!("wrote {} ({RESULTS_CSV}{extra}, {METADATA_JSON})", dir.display());
    Ok(())
}

#[cfg(feature = "parquet")]
fn to_parquet(table: &SweepTable) -> Result<Vec<u8>, Failure> {
    table.to_parquet().map_err(run_failure)
}

#[cfg(not(feature = "parquet"))]
fn to_parquet(_table: &SweepTable) -> Result<Vec<u8>, Failure> {
    Err(input("--parquet: this build has no Parquet support"))
}

/// The base scenario of a sweep file: a built-in name, or a file relative to the sweep file's directory.
fn base_spec(file: &Path, base: &str) -> String {
    if resilient_cases::builtin(base).is_some() {
        return base.to_string();
    }
    let relative = file.parent().map(|dir| dir.join(base)).unwrap_or_else(|| PathBuf::from(base));
    if Path::new(base).is_relative() && relative.exists() { relative.display().to_string() } else { base.to_string() }
}

/// Reads and validates a sweep file into a plan; every error names the file.
pub fn load_plan(path: &Path) -> Result<(SweepPlan, Vec<u8>), Failure> {
    let name = path.display();
    let bytes = std::fs::read(path).map_err(|e| input(format!("{name}: {e}")))?;
    let text = std::str::from_utf8(&bytes).map_err(|_| input(format!("{name}: not UTF-8 text")))?;
    let file = SweepFile::parse(text).map_err(|e| input(format!("{name}: {e}")))?;
    let mut scenario =
        scenarios::load(&base_spec(path, &file.base)).map_err(|e| input(format!("{name}: base: {e}")))?;
    let settings = &file.settings;
    Overrides {
        omega: settings.omega.clone(),
        sigma: settings.sigma,
        dt: settings.dt,
        horizon: settings.horizon,
        sample: settings.sample,
        replay: settings.replay.clone(),
        ..Overrides::default()
    }
    .apply(&mut scenario)
    .map_err(|e| input(format!("{name}: [settings]: {e}")))?;
    let (design, targets) = file.design().map_err(|e| input(format!("{name}: {e}")))?;
    let plan = SweepPlan::new(scenario, design, targets).map_err(|e| input(format!("{name}: {e}")))?;
    Ok((plan, bytes))
}

pub fn run(args: SweepArgs) -> Result<ExitCode, Failure> {
    check_parquet(args.parquet)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose().map_err(input)?;
    let (plan, bytes) = load_plan(&args.file)?;
    let pool = pool(args.threads)?;
    let runs: Vec<usize> = match shard {
        Some(shard) => shard.runs(plan.len()),
        None => (0..plan.len()).collect(),
    };
    prepare_directory(&args.out, args.force).map_err(output)?;
    let varied: Vec<&str> = plan.varied().iter().map(|p| p.keyword()).collect();
    let part = shard.map(|s| format!(", shard {s}: {} runs", runs.len())).unwrap_or_default();
    println!(
        "sweep {}: {} runs over {} on {}{part}",
        args.file.display(),
        plan.len(),
        varied.join(" × "),
        plan.base().name
    );
    let (records, wall) = run_estimated(&plan, &runs, &pool, args.yes)?;
    let table = records_csv(&plan, &records);
    let metadata = SweepMetadata::new(
        &plan,
        &records,
        args.file.display().to_string(),
        fingerprint(&[&bytes, env!("CARGO_PKG_VERSION").as_bytes()]),
        shard,
        pool.current_num_threads(),
        wall,
        command_line(),
    );
    println!(
        "{} runs in {} ({:.1} runs/s): {} converged, {} diverged, {} bounded but not converged",
        records.len(),
        duration_text(wall),
        records.len() as f64 / wall.max(1e-9),
        metadata.converged,
        metadata.diverged,
        metadata.not_converged
    );
    write_table(&args.out, &table, &metadata, args.parquet)?;
    Ok(ExitCode::SUCCESS)
}
