//! `resilient sweep`: run a sweep file (or one shard of it) in parallel and write its table.

use std::path::Path;
use std::process::ExitCode;

use resilient_experiments::sweep::journal::SweepIdentity;
use resilient_experiments::sweep::{
    LoadedSweep, METADATA_JSON, PARQUET_AVAILABLE, RESULTS_CSV, RESULTS_PARQUET, Shard, SweepMetadata, SweepPlan,
    SweepTable, records_csv,
};
use resilient_output::{ScenarioSource, scenario_settings, schedule_seeds, write_atomic};

use crate::cli::SweepArgs;
use crate::commands::parallel::{pool, run_estimated};
use crate::commands::resume::{IDENTITY_KEY, Prepared, Resumable, decisive_settings};
use crate::commands::{command_line, write_manifest};
use crate::failure::{Failure, input, run as run_failure};
use resilient_text::duration;

/// Refuses `--parquet` in a build without the feature, before anything runs.
pub fn check_parquet(parquet: bool) -> Result<(), Failure> {
    if parquet && !PARQUET_AVAILABLE {
        return Err(input(
            "--parquet: this build has no Parquet support; rebuild with `cargo build --release --features parquet`",
        ));
    }
    Ok(())
}

/// Writes the table (CSV, and Parquet when asked) and the metadata into `dir`, each atomically, then the run
/// manifest (`sources`, `settings`, `seeds`) last. `begin` makes the directory ready, once the Parquet copy (which
/// can fail) is made.
pub fn write_table(
    dir: &Path,
    begin: &dyn Fn() -> Result<(), Failure>,
    table: &SweepTable,
    metadata: &SweepMetadata,
    parquet: bool,
    (sources, settings, seeds): (Vec<ScenarioSource>, serde_json::Value, Vec<u64>),
) -> Result<(), Failure> {
    let csv = dir.join(RESULTS_CSV);
    let parquet_bytes = if parquet { Some(to_parquet(table)?) } else { None };
    begin()?;
    write_atomic(&csv, &table.to_csv()).map_err(run_failure)?;
    if let Some(bytes) = parquet_bytes {
        write_atomic(&dir.join(RESULTS_PARQUET), &bytes).map_err(run_failure)?;
    }
    write_atomic(&dir.join(METADATA_JSON), metadata.to_json().as_bytes()).map_err(run_failure)?;
    let mut outputs = vec![RESULTS_CSV];
    if parquet {
        outputs.push(RESULTS_PARQUET);
    }
    outputs.push(METADATA_JSON);
    write_manifest(dir, sources, settings, seeds, &outputs)?;
    let extra = if parquet { format!(", {RESULTS_PARQUET}") } else { String::new() };
    println!("wrote {} ({RESULTS_CSV}{extra}, {METADATA_JSON}, manifest.json)", dir.display());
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

/// Reads and validates a sweep file into a plan (every error names the file), printing the base scenario's
/// warnings. Also returns the file's bytes and where the base scenario came from.
pub fn load_plan(path: &Path) -> Result<(SweepPlan, Vec<u8>, ScenarioSource), Failure> {
    let loaded = resilient_experiments::sweep::load(path).map_err(input)?;
    crate::scenarios::print_warnings(&loaded.warnings, loaded.plan.base().system().network().len());
    Ok((loaded.plan, loaded.bytes, loaded.base))
}

/// The seed of a random sweep (none for a grid).
fn sweep_seed(plan: &SweepPlan) -> Vec<u64> {
    match plan.design() {
        resilient_experiments::sweep::Design::Random { seed, .. } => vec![*seed],
        _ => Vec::new(),
    }
}

pub fn run(args: SweepArgs) -> Result<ExitCode, Failure> {
    check_parquet(args.parquet)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose().map_err(input)?;
    let (plan, bytes, base_source) = load_plan(&args.file)?;
    let pool = pool(args.threads.threads)?;
    let runs: Vec<usize> = match shard {
        Some(shard) => shard.runs(plan.len()),
        None => (0..plan.len()).collect(),
    };
    let fingerprint = LoadedSweep::fingerprint_of(&bytes);
    let base_settings = scenario_settings(plan.base());
    let decisive = decisive_settings(plan.base(), base_source.sha256.as_deref());
    let identity = SweepIdentity::new(&plan, args.file.display().to_string(), fingerprint.clone(), &decisive, shard);
    let mut resumable = match Resumable::prepare(&args.output, &plan, identity.clone())? {
        Prepared::Run(resumable) => resumable,
        Prepared::Finished(message) => {
            println!("{message}");
            return Ok(ExitCode::SUCCESS);
        }
    };
    let varied: Vec<&str> = plan.varied().iter().map(|p| p.keyword()).collect();
    let part = shard.map(|s| format!(", shard {s}: {} runs", runs.len())).unwrap_or_default();
    println!(
        "sweep {}: {} runs over {} on {}{part}",
        args.file.display(),
        plan.len(),
        varied.join(" × "),
        plan.base().name()
    );
    if let Some(note) = resumable.note() {
        println!("{note}");
    }
    let remaining = resumable.remaining(&runs);
    let (new, wall) = run_estimated(&plan, &remaining, &pool, args.yes, &resumable)?;
    let resumed = resumable.resumed();
    let ran = new.len();
    let records = resumable.all_records(new);
    let table = records_csv(&plan, &records);
    let mut metadata = SweepMetadata::new(
        &plan,
        &records,
        args.file.display().to_string(),
        fingerprint,
        shard,
        pool.current_num_threads(),
        wall,
        command_line(),
    );
    metadata.resumed = resumed;
    let outcomes = format!(
        "{} converged, {} diverged, {} bounded but not converged",
        metadata.converged, metadata.diverged, metadata.not_converged
    );
    let rate = ran as f64 / wall.max(1e-9);
    if resumed == 0 {
        println!("{} runs in {} ({rate:.1} runs/s): {outcomes}", records.len(), duration::elapsed(wall));
    } else {
        println!(
            "{} runs ({resumed} from the journal, {ran} run now in {}, {rate:.1} runs/s): {outcomes}",
            records.len(),
            duration::elapsed(wall)
        );
    }
    let settings = serde_json::json!({
        "base": base_settings,
        "sweep": {
            "fingerprint": metadata.fingerprint,
            "total_runs": plan.len(),
            "shard": shard,
            "threads": metadata.threads,
            "resumed": resumed,
        },
        IDENTITY_KEY: identity,
    });
    let mut seeds = sweep_seed(&plan);
    seeds.extend(schedule_seeds(plan.base()).into_iter().filter(|s| !seeds.contains(s)).collect::<Vec<_>>());
    let sweep_source = ScenarioSource::file(&args.file.display().to_string(), &args.file, &bytes);
    let manifest = (vec![sweep_source, base_source], settings, seeds);
    let dir = args.output.directory();
    write_table(dir, &|| resumable.begin_outputs(), &table, &metadata, args.parquet, manifest)?;
    resumable.finish();
    Ok(ExitCode::SUCCESS)
}
