//! The robust law as a setting (eq. 13, 17; docs/model.md §3): `--robust literal|sign|smooth[:ε]`.

use crate::util::*;

fn run(args: &[&str]) -> (serde_json::Value, Vec<Vec<f64>>, Vec<String>) {
    let dir = TempDir::new("robust");
    let mut all = vec!["simulate"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", path(dir.path())]);
    let out = resilient(&all);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    let summary = serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    (summary, rows, header)
}

fn column(rows: &[Vec<f64>], header: &[String], name: &str) -> Vec<f64> {
    let k = header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    rows.iter().map(|r| r[k]).collect()
}

/// An independent implementation of the sign law (RK4 dt = 1e-3, Ω = ‖x‖₂, the other defaults) gives these MSEs of
/// x_11 … x_41 to four digits; all three scenarios converge and λ̂ ends near 7.
#[test]
fn the_sign_law_reproduces_an_independent_implementation_on_the_paper_scenarios() {
    let expected = [
        ("bounded-duration", [0.3028, 0.3745, 0.3808, 0.3370]),
        ("long-duration", [0.3028, 0.3745, 0.3809, 0.3370]),
        ("insufficient-resting", [0.2882, 0.3579, 0.3593, 0.3371]),
    ];
    for (name, mse) in expected {
        let (summary, rows, header) = run(&[&format!("paper:{name}"), "--robust", "sign"]);
        assert_eq!(summary["converged"], true, "{name}");
        assert!(summary["diverged"].is_null(), "{name}");
        assert_eq!(summary["robust"], serde_json::json!(["sign", "sign", "sign", "sign"]));
        for (i, want) in mse.iter().enumerate() {
            let got = summary["mse"][i].as_f64().unwrap();
            assert!((got - want).abs() <= 0.5e-4 + 1e-12, "{name} x{}_1: MSE {got}, independent {want}", i + 1);
        }
        for i in 1..=4 {
            let lambda = column(&rows, &header, &format!("lambda{i}"));
            // λ̂' = ζ |z_n| Ω ≥ 0: the estimate never decreases from λ̂(0) = 1.
            assert!(lambda.windows(2).all(|w| w[1] >= w[0]), "{name}: λ̂_{i} decreased");
            let last = *lambda.last().unwrap();
            assert!((4.5..9.0).contains(&last), "{name}: λ̂_{i}(T) = {last}");
        }
    }
}

/// As printed (s = 1), λ̂' = ζ z_n Ω changes sign with z_n: λ̂ goes negative in the baseline, which the paper's own
/// assumption |λ̂_i| < λ̄ with λ* > 0 rules out (docs/model.md §3).
#[test]
fn the_literal_law_drives_the_bounding_estimate_negative_in_the_baseline() {
    let (summary, rows, header) = run(&["paper:baseline"]);
    assert_eq!(summary["robust"][0], "literal");
    let lowest = (1..=4).flat_map(|i| column(&rows, &header, &format!("lambda{i}"))).fold(f64::INFINITY, f64::min);
    assert!(lowest < -1.0, "lowest λ̂ {lowest}");
}

#[test]
fn the_smooth_law_takes_its_epsilon_and_bad_values_name_the_flag() {
    let (summary, ..) = run(&["paper:baseline", "--robust", "smooth:0.05", "--horizon", "1"]);
    assert_eq!(summary["robust"][3], "smooth:0.05");
    let (summary, ..) = run(&["paper:baseline", "--robust", "smooth", "--horizon", "1"]);
    assert_eq!(summary["robust"][0], "smooth:0.05");
    for bad in ["smooth:0", "smooth:-1", "signum"] {
        let out = resilient(&["simulate", "paper:baseline", "--robust", bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let stderr = text(&out.stderr);
        assert!(stderr.contains("--robust") && stderr.starts_with("error:"), "{bad}: {stderr}");
    }
}

#[test]
fn a_sweep_sets_the_law_in_its_settings_and_names_a_bad_one() {
    let dir = TempDir::new("robust-sweep");
    std::fs::create_dir_all(dir.path()).unwrap();
    let good = dir.path().join("good.toml");
    std::fs::write(
        &good,
        "base = \"paper:bounded-duration\"\n[settings]\nrobust = \"sign\"\nhorizon = 2\n[grid]\ndelay = [0.1, 0.2]\n",
    )
    .unwrap();
    let out_dir = dir.path().join("out");
    let out = resilient(&["sweep", path(&good), "--out", path(&out_dir)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "base = \"paper:bounded-duration\"\n[settings]\nrobust = \"sgn\"\n[grid]\ndelay = [0.1, 0.2]\n",
    )
    .unwrap();
    let out = resilient(&["sweep", path(&bad), "--out", path(&dir.path().join("bad-out"))]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("bad.toml:3:10: [settings], `robust`: ") && stderr.contains("sgn"), "{stderr}");
}

/// Two integrators on one smooth law: DP5 (rtol 1e-8) and RK4 at the paper's dt = 1e-3 agree on the MSEs of the
/// default ε = 0.05 (the reason for that default, crates/controller/src/robust.rs).
#[test]
fn the_default_smooth_law_is_resolved_by_both_integrators() {
    let (rk4, ..) = run(&["paper:bounded-duration", "--robust", "smooth"]);
    let (dp5, ..) = run(&["paper:bounded-duration", "--robust", "smooth", "--integrator", "dp5"]);
    for i in 0..4 {
        let (a, b) = (rk4["mse"][i].as_f64().unwrap(), dp5["mse"][i].as_f64().unwrap());
        assert!((a - b).abs() < 1e-5, "x{}_1: RK4 {a}, DP5 {b}", i + 1);
    }
}

/// DP5 with the sign law (Filippov sliding) against RK4's dt → 0 limit on the unattacked baseline (T = 3 s): RK4's
/// chattering converges at first order, so its limit is extrapolated from dt = 1e-4 and 3e-5 as
/// m(3e-5) + (m(3e-5) − m(1e-4)) · 3/7; DP5 at rtol 1e-8 lands within 5e-6 of it (RK4 at 3e-5 is itself ~2e-5 off).
#[test]
fn dp5_with_the_sign_law_lands_on_the_limit_of_rk4s_chattering() {
    let base = ["paper:baseline", "--robust", "sign", "--horizon", "3"];
    let with = |extra: &[&str]| run(&[&base[..], extra].concat()).0;
    let (coarse, fine) = (with(&["--dt", "1e-4"]), with(&["--dt", "3e-5"]));
    let dp5 = with(&["--integrator", "dp5", "--rtol", "1e-8"]);
    for i in 0..4 {
        let (m1, m2) = (coarse["mse"][i].as_f64().unwrap(), fine["mse"][i].as_f64().unwrap());
        let limit = m2 + (m2 - m1) * 3.0 / 7.0;
        let got = dp5["mse"][i].as_f64().unwrap();
        assert!((got - limit).abs() < 5e-6, "x{}_1: DP5 {got}, RK4 limit {limit} (from {m1}, {m2})", i + 1);
    }
}

/// Under a replay of measurements the controller reproduces the switching of τ earlier: DP5 with the sign law
/// lands on the ε → 0 limit of the smooth law (which replays its own past value exactly), here within 5e-4 of
/// smooth:0.001 on bounded-duration at T = 2.5 s, on every subsystem, including those replayed.
#[test]
fn dp5_with_the_sign_law_under_replay_is_the_limit_of_the_smooth_law() {
    let base = ["paper:bounded-duration", "--horizon", "2.5", "--integrator", "dp5", "--rtol", "1e-8"];
    let (sign, ..) = run(&[&base[..], &["--robust", "sign"]].concat());
    let (smooth, ..) = run(&[&base[..], &["--robust", "smooth:0.001"]].concat());
    for i in 0..4 {
        let (a, b) = (sign["mse"][i].as_f64().unwrap(), smooth["mse"][i].as_f64().unwrap());
        assert!((a - b).abs() < 5e-4, "x{}_1: sign {a}, smooth:0.001 {b}", i + 1);
    }
    assert_eq!(sign["converged"], smooth["converged"]);
}

/// The same on generated networks, where several surfaces' replayed factors jump at the instant the driver also
/// stops at (window start + τ, each sum rounded its own way): the run goes on past it (it once ended there with a
/// step collapsed to a few ulps, reported as a divergence) and lands within 5e-4 of smooth:0.001 on every subsystem.
#[test]
fn dp5_with_the_sign_law_runs_through_the_replays_of_generated_networks() {
    for network in ["network:ring:8", "network:random:12:3"] {
        let base = [network, "--horizon", "3", "--integrator", "dp5", "--rtol", "1e-8"];
        let (sign, ..) = run(&[&base[..], &["--robust", "sign"]].concat());
        let (smooth, ..) = run(&[&base[..], &["--robust", "smooth:0.001"]].concat());
        assert!(sign["diverged"].is_null(), "{network}: {}", sign["diverged"]);
        let (a, b) = (sign["mse"].as_array().unwrap(), smooth["mse"].as_array().unwrap());
        assert_eq!(a.len(), b.len());
        for (i, (a, b)) in a.iter().zip(b).enumerate() {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            assert!((a - b).abs() < 5e-4, "{network} x{}_1: sign {a}, smooth:0.001 {b}", i + 1);
        }
    }
}

/// `robust` in `[defaults]` and per subsystem: the subsystem's own value wins, `check` shows both, the summary
/// records them.
#[test]
fn a_scenario_file_sets_the_law_in_its_defaults_and_per_subsystem() {
    let dir = TempDir::new("robust-file");
    std::fs::create_dir_all(dir.path()).unwrap();
    let file = dir.path().join("laws.toml");
    std::fs::write(
        &file,
        "[defaults]\nrobust = \"sign\"\nnominal = \"-sin(x1)\"\n\n[[subsystem]]\nname = \"a\"\norder = 2\n\
         initial_state = [1, 0]\ngain = 2\n\n[[subsystem]]\nname = \"b\"\norder = 2\ninitial_state = [0.5, 0]\n\
         gain = 1.5\nrobust = \"smooth:0.1\"\ninterconnection = { a = \"0.2*a.x1\" }\n\n[simulation]\nhorizon = 1\n",
    )
    .unwrap();
    let out = resilient(&["check", path(&file)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("robust law") && stdout.contains("sign") && stdout.contains("smooth:0.1"), "{stdout}");
    let (summary, ..) = run(&[path(&file)]);
    assert_eq!(summary["robust"], serde_json::json!(["sign", "smooth:0.1"]));
}

/// `resilient readings` on a shortened horizon: all 288 readings, each with its six choices and nine claims as
/// true/false, every number finite, the figure written.
#[test]
fn the_reading_search_writes_every_reading_and_every_claim() {
    let dir = TempDir::new("readings");
    let out = resilient(&["readings", "--horizon", "0.2", "--out", path(dir.path())]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // Every one of the 1296 runs is either simulated or taken from its twin with projection.
    let stdout = text(&out.stdout);
    let done = stdout.lines().find(|l| l.starts_with("done in")).unwrap_or_else(|| panic!("{stdout}"));
    let counts: Vec<usize> = done.split(' ').filter_map(|word| word.parse().ok()).collect();
    assert_eq!(counts.iter().rev().take(2).sum::<usize>(), 1296, "{done}");
    // The shortened horizon is said before the run and where the claims are judged.
    assert!(stdout.contains("this is not the paper's case study: T = 0.2 s, not 15 s"), "{stdout}");
    assert!(stdout.contains("each claim of Section V, judged on these shortened runs:"), "{stdout}");
    let csv = std::fs::read_to_string(dir.path().join("readings.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 288);
    let claim_columns: Vec<usize> =
        (0..header.len()).filter(|&k| header[k].len() > 2 && header[k].as_bytes()[1] == b'_').collect();
    assert_eq!(claim_columns.len(), 9, "{header:?}");
    let mut labels = std::collections::BTreeSet::new();
    for row in &rows {
        assert_eq!(row.len(), header.len());
        labels.insert(row[..6].join(" "));
        for &k in &claim_columns {
            assert!(row[k] == "true" || row[k] == "false", "{}: {}", header[k], row[k]);
        }
        let held = claim_columns.iter().filter(|&&k| row[k] == "true").count();
        assert_eq!(row[6], held.to_string());
        for (k, cell) in row.iter().enumerate().skip(7) {
            if let Ok(v) = cell.parse::<f64>() {
                assert!(v.is_finite(), "{}: {cell}", header[k]);
            }
        }
    }
    assert_eq!(labels.len(), 288, "every reading once");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("readings.json")).unwrap()).unwrap();
    assert_eq!(json["readings"].as_array().unwrap().len(), 288);
    assert!(std::fs::metadata(dir.path().join("readings.png")).unwrap().len() > 1000);
}
