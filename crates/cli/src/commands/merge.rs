//! `resilient merge`: join the shards of one sweep into the full table, byte-identical to an unsharded run.

use std::process::ExitCode;

use resilient_experiments::sweep::{merge_shards, read_shard};
use resilient_output::prepare_directory;

use crate::cli::MergeArgs;
use crate::commands::command_line;
use crate::commands::sweep::{check_parquet, write_table};
use crate::failure::{Failure, input, output};

pub fn run(args: MergeArgs) -> Result<ExitCode, Failure> {
    check_parquet(args.parquet)?;
    let mut shards = Vec::with_capacity(args.shards.len());
    for dir in &args.shards {
        let (metadata, table) = read_shard(dir).map_err(input)?;
        shards.push((dir.clone(), metadata, table));
    }
    let (mut metadata, table) = merge_shards(&shards).map_err(input)?;
    metadata.command = command_line();
    prepare_directory(&args.out, args.force).map_err(output)?;
    println!(
        "merged {} shards: {} runs ({} converged, {} diverged, {} bounded but not converged)",
        shards.len(),
        metadata.runs,
        metadata.converged,
        metadata.diverged,
        metadata.not_converged
    );
    write_table(&args.out, &table, &metadata, args.parquet)?;
    Ok(ExitCode::SUCCESS)
}
