//! What `resilient merge` reads from shard directories: `sweep.json` and `results.csv`, possibly edited by hand or
//! cut short. The input is split at the first NUL byte into the two files, and merged with a copy of itself and
//! alone. Any content gives tables or an error, never a panic or an allocation the input does not justify.
#![no_main]

use std::path::PathBuf;

use libfuzzer_sys::fuzz_target;
use resilient_experiments::sweep::{SweepMetadata, SweepTable, merge_shards};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let (json, csv) = text.split_once('\0').unwrap_or((text, ""));
    let Ok(metadata) = serde_json::from_str::<SweepMetadata>(json) else { return };
    let table = match SweepTable::parse(csv, "results.csv") {
        Ok(table) => table,
        Err(error) => {
            assert!(error.to_string().contains("results.csv"));
            return;
        }
    };
    let one = (PathBuf::from("a"), metadata.clone(), table.clone());
    let two = (PathBuf::from("b"), metadata, table);
    for shards in [vec![one.clone()], vec![one, two]] {
        if let Err(error) = merge_shards(&shards) {
            assert!(!error.to_string().is_empty());
        }
    }
});
