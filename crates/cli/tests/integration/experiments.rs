//! The experiment commands (threshold, sweep, merge, map, bench-sweep), driven through the real binary.

use crate::util::*;

const SHORT: [&str; 4] = ["--horizon", "4", "--dt", "0.002"];

#[test]
fn threshold_reports_the_empirical_value_beside_the_theorem_bound() {
    let mut args = vec![
        "threshold",
        "paper:bounded-duration",
        "--vary",
        "duration",
        "--points",
        "8",
        "--tol",
        "0.01",
        "--dt",
        "0.005",
    ];
    let out = resilient(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("varying the duration of every window (starts kept)"), "{stdout}");
    assert!(stdout.contains("where window 2 would grow into window 3 on channel 1"), "{stdout}");
    assert!(stdout.contains("empirical threshold: t_d = "), "{stdout}");
    // Theorem 1 for the paper's case with the default box: t_d* ≈ 1.55e-6 s (see `resilient bounds`).
    assert!(stdout.contains("theorem bound: t_d* ≈ 1.55 × 10^-6 s (Theorem 1)"), "{stdout}");
    assert!(stdout.contains("ratio (empirical / bound) = "), "{stdout}");
    // A ring that never fails over the searched range: its ratio is a lower bound, a floored power of ten.
    let ring = resilient(&["threshold", "network:ring:20", "--vary", "duration", "--points", "4"]);
    let ring = text(&ring.stdout);
    let line = ring.lines().find(|l| l.starts_with("ratio")).unwrap_or_else(|| panic!("{ring}"));
    let exponent: i32 = line
        .strip_prefix("ratio (empirical / bound) > 10^")
        .and_then(|rest| rest.split(' ').next())
        .and_then(|e| e.parse().ok())
        .unwrap_or_else(|| panic!("{line}"));
    assert!(ring.contains("never fails up to 3 s"), "{ring}");
    assert!(exponent >= 6, "{line}");
    args.push("--json");
    let out = resilient(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_str(&text(&out.stdout)).unwrap();
    assert_eq!(json["parameter"], "duration");
    assert_eq!(json["search"]["scan"].as_array().unwrap().len(), 8);
    assert_eq!(json["comparison"]["bound"]["symbol"], "t_d*");
    assert!(json["comparison"]["ratio_log10"].as_f64().unwrap() > 4.0, "the theorem is conservative by > 10^4");
    let outcome = &json["search"]["outcome"];
    assert_eq!(outcome["kind"], "found");
    let (converges, fails) = (outcome["converges"].as_f64().unwrap(), outcome["fails"].as_f64().unwrap());
    assert!(converges < fails && fails - converges <= 0.01);
    assert_eq!(json["empirical"].as_f64().unwrap(), converges);
}

/// The default search brackets with DP5 and decides with the scenario's RK4; `--bracket direct` runs every point
/// with RK4. Both end on a converging and a failing RK4 run within the tolerance, and the two brackets overlap: the
/// same threshold within `--tol`.
#[test]
fn threshold_brackets_with_dp5_by_default_and_agrees_with_the_direct_search() {
    let args =
        ["threshold", "paper:bounded-duration", "--vary", "duration", "--points", "8", "--tol", "0.01", "--json"];
    let search = |extra: &[&str]| {
        let out = resilient(&[&args[..], extra].concat());
        assert!(out.status.success(), "{}", text(&out.stderr));
        let json: serde_json::Value = serde_json::from_str(&text(&out.stdout)).unwrap();
        let outcome = &json["search"]["outcome"];
        assert_eq!(outcome["kind"], "found", "{json}");
        let bracket = (outcome["converges"].as_f64().unwrap(), outcome["fails"].as_f64().unwrap());
        (json["method"].clone(), bracket)
    };
    let (default, (converges, fails)) = search(&[]);
    assert_eq!(default["kind"], "dp5_bracket", "{default}");
    assert_eq!(default["deciding"], "RK4 dt = 0.001 s", "{default}");
    assert!(default["text"].as_str().unwrap().contains("bracket confirmed with RK4 dt = 0.001 s"), "{default}");
    let (direct, (direct_converges, direct_fails)) = search(&["--bracket", "direct"]);
    assert_eq!(direct["kind"], "direct", "{direct}");
    for (low, high) in [(converges, fails), (direct_converges, direct_fails)] {
        assert!(low < high && high - low <= 0.01, "[{low}, {high}]");
    }
    assert!(
        converges < direct_fails && direct_converges < fails,
        "[{converges}, {fails}] against the direct search's [{direct_converges}, {direct_fails}]"
    );
}

#[test]
fn threshold_refuses_bad_input_with_code_2() {
    for (extra, fragment) in [
        (vec!["--vary", "channels"], "--vary must be duration, resting, delay"),
        (vec!["--vary", "duration", "--max", "3"], "--max gives t_d = 3 s, beyond 1.44 s, where window 2 would grow"),
        (vec!["--vary", "duration", "--window", "9"], "window 9 does not exist"),
        (vec!["--vary", "resting", "--window", "6"], "window 6 is the last window"),
        (vec!["--vary", "delay", "--tol", "0"], "--tol must be a finite number > 0"),
        (vec!["--vary", "duration", "--min", "0"], "--min gives t_d = 0 s, below the smallest possible value"),
        (vec!["--vary", "duration", "--bracket", "dp5", "--bracket-rtol", "0"], "--bracket-rtol must be a number"),
        (vec!["--vary", "duration", "--bracket", "dp5", "--bracket-rtol", "NaN"], "--bracket-rtol must be a number"),
    ] {
        let mut args = vec!["threshold", "paper:bounded-duration"];
        args.extend(extra.iter().copied());
        let out = resilient(&args);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {}", text(&out.stdout));
        assert!(text(&out.stderr).contains(fragment), "{extra:?}: {}", text(&out.stderr));
    }
}

const SWEEP: &str = r#"
base = "paper:bounded-duration"
seed = 5

[settings]
horizon = 3
dt = 0.002

[random]
runs = 7
duration = { uniform = [0.2, 0.6] }
delay = { choice = [0.1, 0.18] }
channels = { subsets = [1, 4] }
"#;

#[test]
fn sweep_shards_merge_into_the_unsharded_table_byte_for_byte() {
    let dir = TempDir::created("sweep");
    let file = dir.join("sweep.toml");
    std::fs::write(&file, SWEEP).unwrap();
    let whole = dir.join("whole");
    let out = resilient(&["sweep", path(&file), "--out", path(&whole), "--threads", "2"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("7 runs over duration × delay × channels"), "{}", text(&out.stdout));
    let mut shards = Vec::new();
    for (k, threads) in [(1, "1"), (2, "2"), (3, "1")] {
        let shard = dir.join(&format!("shard{k}"));
        let spec = format!("{k}/3");
        let out = resilient(&["sweep", path(&file), "--out", path(&shard), "--shard", &spec, "--threads", threads]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        shards.push(shard);
    }
    let merged = dir.join("merged");
    let out = resilient(&["merge", path(&shards[2]), path(&shards[0]), path(&shards[1]), "--out", path(&merged)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let table = std::fs::read(whole.join("results.csv")).unwrap();
    assert_eq!(std::fs::read(merged.join("results.csv")).unwrap(), table);
    let text_table = String::from_utf8(table).unwrap();
    assert_eq!(text_table.lines().count(), 8);
    assert!(text_table.starts_with("run,duration,delay,channels,converged,diverged_at,"));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(merged.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(meta["total_runs"], 7);
    assert!(meta["shard"].is_null());
    let shard_meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(shards[1].join("sweep.json")).unwrap()).unwrap();
    assert_eq!(shard_meta["shard"]["index"], 2);
    assert_eq!(shard_meta["runs"], 2);
    // A missing shard is named.
    let out = resilient(&["merge", path(&shards[0]), path(&shards[2]), "--out", path(&dir.join("partial"))]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("shards missing: 2/3"), "{}", text(&out.stderr));
    // Parquet needs the feature (CI builds default features only); with it, the merged copy is identical too.
    let pq = dir.join("pq");
    let out =
        resilient(&["merge", path(&shards[0]), path(&shards[1]), path(&shards[2]), "--out", path(&pq), "--parquet"]);
    if cfg!(feature = "parquet") {
        assert!(out.status.success(), "{}", text(&out.stderr));
        let whole_pq = dir.join("whole-pq");
        let out = resilient(&["sweep", path(&file), "--out", path(&whole_pq), "--parquet"]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        assert_eq!(
            std::fs::read(pq.join("results.parquet")).unwrap(),
            std::fs::read(whole_pq.join("results.parquet")).unwrap()
        );
    } else {
        assert_eq!(out.status.code(), Some(2));
        assert!(text(&out.stderr).contains("no Parquet support"), "{}", text(&out.stderr));
        assert!(!pq.exists());
    }
}

#[test]
fn a_sweep_over_a_bad_range_is_rejected_before_any_run_starts() {
    let dir = TempDir::created("bad-sweep");
    let file = dir.join("bad.toml");
    // Durations up to 2 s: from 1.44 s on, window 2 grows into window 3 on channel 1.
    std::fs::write(
        &file,
        "base = \"paper:bounded-duration\"\n[grid]\nduration = { from = 0.5, to = 2.0, step = 0.25 }\n",
    )
    .unwrap();
    let out_dir = dir.join("out");
    let out = resilient(&["sweep", path(&file), "--out", path(&out_dir)]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("bad.toml: 3 of 7 runs cannot be made, so no run was started"), "{stderr}");
    assert!(stderr.contains("run 4 (duration = 1.5)"), "{stderr}");
    assert!(!out_dir.exists(), "nothing is written");
    for (body, fragment) in [
        ("[grid]\ndelay = [0.0005]\n", "longer than the smallest replay delay"),
        ("[grid]\nduration = [-1]\n", "bad.toml:3:13: [grid], `duration`: durations must be finite and > 0, got -1"),
        ("[grid]\nduration = [1]\n[settings]\ndt = -1\n", "bad.toml:5:6: [settings]: `dt` must be a finite number > 0"),
        ("[grid]\nwindow = [1]\n", "bad.toml:3:1: [grid]: unknown key `window`"),
    ] {
        std::fs::write(&file, format!("base = \"paper:bounded-duration\"\n{body}")).unwrap();
        let out = resilient(&["sweep", path(&file), "--out", path(&out_dir)]);
        assert_eq!(out.status.code(), Some(2), "{body}");
        assert!(text(&out.stderr).contains(fragment), "{body}: {}", text(&out.stderr));
        assert!(!out_dir.exists());
    }
    std::fs::write(&file, "base = \"paper:nothing\"\n[grid]\nduration = [1]\n").unwrap();
    let out = resilient(&["sweep", path(&file), "--out", path(&out_dir)]);
    assert!(text(&out.stderr).contains("bad.toml: base: unknown scenario `paper:nothing`"), "{}", text(&out.stderr));
}

#[test]
fn a_large_sweep_needs_yes_when_not_interactive() {
    let dir = TempDir::created("large");
    let file = dir.join("large.toml");
    std::fs::write(
        &file,
        "base = \"paper:bounded-duration\"\n[settings]\nhorizon = 0.05\n[grid]\ndelay = { from = 0.01, to = 0.2, count = 1001 }\n",
    )
    .unwrap();
    let out = resilient(&["sweep", path(&file), "--out", path(&dir.join("out"))]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stdout).contains("1001 runs on"), "{}", text(&out.stdout));
    assert!(text(&out.stderr).contains("this sweep has 1001 runs, estimated"), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("pass --yes to start it"), "{}", text(&out.stderr));
    assert!(!dir.join("out").exists(), "a refused sweep creates no output directory");
    let out = resilient(&["sweep", path(&file), "--out", path(&dir.join("out")), "--yes"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(std::fs::read_to_string(dir.join("out/results.csv")).unwrap().lines().count(), 1002);
}

#[test]
fn map_writes_the_grid_and_the_heat_map() {
    let dir = TempDir::created("map");
    let out_dir = dir.join("map");
    let mut args = vec![
        "map",
        "paper:bounded-duration",
        "--x",
        "duration",
        "--y",
        "delay",
        "--x-range",
        "0.1:0.6:3",
        "--y-range",
        "0.05:0.3:3",
        "--out",
        path(&out_dir),
    ];
    args.extend(SHORT);
    let out = resilient(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("3 × 3 = 9 runs (duration × delay)"), "{stdout}");
    assert!(stdout.contains("theorem bound on the duration: t_d* ≈ 1.55 × 10^-6 s (Theorem 1)"), "{stdout}");
    let csv = std::fs::read_to_string(out_dir.join("map.csv")).unwrap();
    assert_eq!(csv.lines().count(), 10);
    assert!(csv.starts_with("run,duration,delay,converged,"));
    // Run j·3 + i is x value i, y value j.
    assert!(csv.lines().nth(2).unwrap().starts_with("1,0.35,0.05,"), "{csv}");
    let svg = std::fs::read_to_string(out_dir.join("map.svg")).unwrap();
    assert!(svg.contains("Resilience map: paper:bounded-duration") && svg.contains("replay delay τ (s)"));
    assert_eq!(&std::fs::read(out_dir.join("map.png")).unwrap()[..4], b"\x89PNG");
    let out = resilient(&["map", "paper:bounded-duration", "--y", "duration", "--out", path(&dir.join("x"))]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("both `duration`"), "{}", text(&out.stderr));
    let out = resilient(&["map", "paper:bounded-duration", "--y", "delay", "--x-range", "1:0", "--out", "x"]);
    assert!(text(&out.stderr).contains("--x-range must be FROM:TO or FROM:TO:COUNT"), "{}", text(&out.stderr));
}

#[test]
fn bench_sweep_prints_throughput_and_efficiency() {
    let out = resilient(&["bench-sweep", "--runs", "2", "--repeats", "1", "--horizon", "0.5"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("runs/s") && stdout.contains("efficiency"), "{stdout}");
    assert_eq!(
        stdout.lines().filter(|l| l.trim_start().starts_with('1') || l.trim_start().starts_with('2')).count(),
        2
    );
}

#[test]
fn threshold_explains_why_a_parameter_has_no_theorem_bound() {
    let mut args = vec!["threshold", "paper:bounded-duration", "--vary", "delay", "--points", "6", "--tol", "0.02"];
    args.extend(SHORT);
    let out = resilient(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("theorem bound: none — Theorems 1–2 do not depend on the delay τ"), "{stdout}");
}

#[test]
fn threshold_varies_the_magnitude_of_a_kind() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/examples/kind-bias.toml");
    let mut args = vec!["threshold", file, "--vary", "bias", "--points", "4", "--max", "2", "--tol", "0.5"];
    args.extend(SHORT);
    let out = resilient(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("searched: m from 0 (offset 0: no corruption) to 2 (the maximum given)"), "{stdout}");
    assert!(stdout.contains("Theorems 1–2 apply to replay anomalies only"), "{stdout}");
    let wrong = resilient(&["threshold", file, "--vary", "noise"]);
    assert_eq!(wrong.status.code(), Some(2));
    assert!(text(&wrong.stderr).contains("the scenario has no `noise` window"), "{}", text(&wrong.stderr));
}
