//! Shard metadata is read from files that anyone can edit: `merge_shards` refuses impossible shards with a
//! message instead of panicking or allocating what the numbers ask for. (The first case was found by the
//! `shard_files` fuzz target: a `sweep.json` with `"index": 0` made `resilient merge` panic.)

use std::path::PathBuf;

use resilient_experiments::sweep::{MergeError, Shard, SweepMetadata, SweepTable, merge_shards};

fn metadata(shard: Option<Shard>, total_runs: usize) -> SweepMetadata {
    SweepMetadata {
        format: "resilient-sweep/1".into(),
        version: "0.1.0".into(),
        sweep: "s.toml".into(),
        fingerprint: "0c6671d5b932a058".into(),
        base: "paper:bounded-duration".into(),
        total_runs,
        shard,
        runs: 1,
        columns: vec!["run".into(), "delay".into()],
        converged: 0,
        diverged: 0,
        not_converged: 1,
        resumed: 0,
        threads: 1,
        wall_seconds: 0.1,
        command: "resilient sweep".into(),
    }
}

fn table(runs: &[usize]) -> SweepTable {
    let text: String =
        std::iter::once("run,delay\n".to_string()).chain(runs.iter().map(|r| format!("{r},0.1\n"))).collect();
    SweepTable::parse(&text, "results.csv").expect("a valid table")
}

fn merge(shards: Vec<(Option<Shard>, usize, &[usize])>) -> Result<usize, MergeError> {
    let shards: Vec<(PathBuf, SweepMetadata, SweepTable)> = shards
        .into_iter()
        .enumerate()
        .map(|(k, (shard, total, runs))| (PathBuf::from(format!("shard{k}")), metadata(shard, total), table(runs)))
        .collect();
    merge_shards(&shards).map(|(_, table)| table.rows.len())
}

#[test]
fn shard_number_zero_is_an_error_not_a_panic() {
    let error = merge(vec![(Some(Shard { index: 0, count: 2 }), 3, &[0, 2])]).unwrap_err().to_string();
    assert!(error.contains("shard0/sweep.json: shard 0/2 is not a shard K/N with 1 ≤ K ≤ N"), "{error}");
    let error = merge(vec![(Some(Shard { index: 3, count: 2 }), 3, &[0, 2])]).unwrap_err().to_string();
    assert!(error.contains("shard 3/2 is not a shard"), "{error}");
}

#[test]
fn huge_counts_in_a_shard_file_allocate_nothing() {
    // 10^18 shards: refused because only one is given, listing a few missing ones.
    let error =
        merge(vec![(Some(Shard { index: 1, count: 1_000_000_000_000_000_000 }), 3, &[0])]).unwrap_err().to_string();
    assert!(error.starts_with("shards missing: 2/1000000000000000000, 3/1000000000000000000"), "{error}");
    assert!(error.ends_with("and 999999999999999989 more (1 of 1000000000000000000 given)"), "{error}");
    assert!(error.len() < 1000, "the message stays short: {}", error.len());
    // 10^18 runs in all: refused before the runs are compared.
    let error = merge(vec![(None, 1_000_000_000_000_000_000, &[0])]).unwrap_err().to_string();
    assert!(error.contains("more than a sweep may have"), "{error}");
}

#[test]
fn valid_shards_still_merge() {
    let merged =
        merge(vec![(Some(Shard { index: 2, count: 2 }), 3, &[1]), (Some(Shard { index: 1, count: 2 }), 3, &[0, 2])])
            .unwrap();
    assert_eq!(merged, 3);
    let error = merge(vec![(Some(Shard { index: 1, count: 2 }), 3, &[0, 1])]).unwrap_err().to_string();
    assert!(error.contains("shards missing: 2/2"), "{error}");
    let error = merge(vec![(Some(Shard { index: 1, count: 1 }), 3, &[0, 1])]).unwrap_err().to_string();
    assert!(error.contains("does not hold exactly the runs of shard 1/1"), "{error}");
}

#[test]
fn a_shard_of_another_sweep_is_named_as_such_not_as_missing_shards() {
    let mut shards: Vec<(PathBuf, SweepMetadata, SweepTable)> = vec![
        (PathBuf::from("shards/1"), metadata(Some(Shard { index: 1, count: 3 }), 3), table(&[0])),
        (PathBuf::from("other"), metadata(Some(Shard { index: 2, count: 3 }), 3), table(&[1])),
    ];
    shards[1].1.fingerprint = "ffffffffffffffff".into();
    shards[1].1.sweep = "other.toml".into();
    let error = merge_shards(&shards).unwrap_err().to_string();
    assert!(!error.contains("missing"), "{error}");
    assert!(
        error.starts_with(
            "shards/1/sweep.json and other/sweep.json are not shards of the same sweep: fingerprint 0c6671d5b932a058 \
             vs ffffffffffffffff (sweeps `s.toml` and `other.toml`)"
        ),
        "{error}"
    );
    // A shard count that differs is a different sweep too, not a missing shard.
    shards[1].1 = metadata(Some(Shard { index: 2, count: 4 }), 3);
    let error = merge_shards(&shards).unwrap_err().to_string();
    assert!(error.contains("not shards of the same sweep: shard count 3 vs 4"), "{error}");
}
