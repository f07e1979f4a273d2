//! `resilient merge`: join the shards of one sweep into the full table, byte-identical to an unsharded run.

use std::process::ExitCode;

use resilient_experiments::sweep::{merge_shards, read_shard};
use resilient_output::{ScenarioSource, check_directory, sha256_hex};
use resilient_text::list::count;

use crate::cli::MergeArgs;
use crate::commands::sweep::{check_parquet, write_table};
use crate::commands::{begin_outputs, command_line};
use crate::failure::{Failure, input, output, run as run_failure};

pub fn run(args: MergeArgs) -> Result<ExitCode, Failure> {
    check_parquet(args.parquet)?;
    check_directory(&args.output.out, args.output.force).map_err(output)?;
    let mut shards = Vec::with_capacity(args.shards.len());
    for dir in &args.shards {
        let (metadata, table) = read_shard(dir).map_err(input)?;
        shards.push((dir.clone(), metadata, table));
    }
    let (mut metadata, table) = merge_shards(&shards).map_err(input)?;
    metadata.command = command_line();
    println!(
        "merged {}: {} ({} converged, {} diverged, {} bounded but not converged)",
        count(shards.len(), "shard", "shards"),
        count(metadata.runs, "run", "runs"),
        metadata.converged,
        metadata.diverged,
        metadata.not_converged
    );
    // The manifest names every shard's table by its hash, and the sweep they came from.
    let mut sources = Vec::with_capacity(shards.len());
    for (dir, _, _) in &shards {
        let csv = dir.join(resilient_experiments::sweep::RESULTS_CSV);
        let bytes = std::fs::read(&csv).map_err(|e| run_failure(format!("{}: {e}", csv.display())))?;
        sources.push(ScenarioSource {
            name: format!("shard {}", dir.display()),
            file: Some(csv.display().to_string()),
            sha256: Some(sha256_hex(&bytes)),
        });
    }
    let settings = serde_json::json!({
        "sweep": metadata.sweep,
        "fingerprint": metadata.fingerprint,
        "base": metadata.base,
        "total_runs": metadata.total_runs,
        "shards": shards.len(),
    });
    // The seeds, from the shards' own manifests where they have one.
    let mut seeds: Vec<u64> = Vec::new();
    for (dir, _, _) in &shards {
        let manifest = std::fs::read_to_string(dir.join(resilient_output::MANIFEST_JSON))
            .ok()
            .and_then(|text| serde_json::from_str::<resilient_output::Manifest>(&text).ok());
        for seed in manifest.map(|m| m.seeds).unwrap_or_default() {
            if !seeds.contains(&seed) {
                seeds.push(seed);
            }
        }
    }
    let (dir, force) = (&args.output.out, args.output.force);
    write_table(dir, &|| begin_outputs(dir, force), &table, &metadata, args.parquet, (sources, settings, seeds))?;
    Ok(ExitCode::SUCCESS)
}
