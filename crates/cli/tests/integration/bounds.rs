//! `resilient bounds`, driven through the real binary.

use crate::util::*;

fn json(args: &[&str]) -> serde_json::Value {
    let out = resilient(args);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let lowercase = stdout.to_lowercase();
    assert!(!lowercase.contains("nan") && !lowercase.contains("inf"), "{stdout}");
    serde_json::from_str(&stdout).expect("valid JSON")
}

#[test]
fn the_table_shows_every_constant_and_both_theorems() {
    let out = resilient(&["bounds", "paper:bounded-duration"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    for fragment in [
        "M   = 4",
        "n_m = 2",
        "γ   = 1.500",
        "c_m = 3.000",
        "b_m = 4.000",
        "θ̄   = 1.000",
        "L_α",
        "L_β",
        "L_π",
        "L_Ω",
        "exact gradient, sampled",
        "lower estimate of the supremum",
        "Box: x(0) and the baseline run",
        "w1 = ",
        "w2 = ",
        "w3 = ",
        "t_d* ≈ ",
        "s_i = 36.50, 25.62, 25.62, 36.50",
        "ρ1  = ",
        "ρ2  = ",
        "κ   = ",
        "× 10^164 s",
        "FAILS      the run stays in the box",
        "holds      γ > 1",
    ] {
        assert!(stdout.contains(fragment), "missing `{fragment}` in\n{stdout}");
    }
    // Six windows, none within t_d*.
    assert_eq!(stdout.lines().filter(|l| l.contains("0.6300") && l.contains("NO")).count(), 6, "{stdout}");
    let lowercase = stdout.to_lowercase();
    assert!(!lowercase.contains("nan") && !lowercase.contains(" inf"), "{stdout}");
}

#[test]
fn json_names_the_constants_as_the_paper_does() {
    let report = json(&["bounds", "paper:bounded-duration", "--json"]);
    assert_eq!(report["scenario"], "paper:bounded-duration");
    assert_eq!(report["M"], 4);
    assert_eq!(report["n_m"], 2);
    assert_eq!(report["c_m"], 3.0);
    assert_eq!(report["b_m"], 4.0);
    assert_eq!(report["gamma"], 1.5);
    assert_eq!(report["s_i"], serde_json::json!([36.5, 25.625, 25.625, 36.5]));
    for field in ["w1", "w2", "w3", "t_d_bound", "t_d_bound_log10", "rho1", "rho2", "kappa"] {
        assert!(report[field].as_f64().unwrap().is_finite(), "{field}");
    }
    assert!(report["w1"].as_f64().unwrap() > report["w2"].as_f64().unwrap());
    assert_eq!(report["L_alpha"]["subsystem"], 3);
    assert_eq!(report["L_alpha"]["method"], "exact gradient, sampled");
    assert_eq!(report["L_alpha"]["subsystems"][0]["samples"], 4101);
    let windows = report["windows"].as_array().unwrap();
    assert_eq!(windows.len(), 6);
    assert_eq!(windows[0]["t_d_holds"], false);
    assert!(windows[0]["t_r_bound_log10"].as_f64().unwrap() > 150.0);
    assert!(windows[5]["t_r"].is_null());

    // The resting-time scenario: t_r* leaves f64 (10^310 and 10^477); the value is null beside its log10.
    let report = json(&["bounds", "paper:sufficient-resting", "--json"]);
    let windows = report["windows"].as_array().unwrap();
    assert!(windows[0]["t_r_bound"].is_null());
    assert!(windows[0]["t_r_bound_log10"].as_f64().unwrap() > 300.0);
    assert!(windows[1]["t_r_bound_log10"].as_f64().unwrap() > windows[0]["t_r_bound_log10"].as_f64().unwrap());
    assert!((windows[0]["t_r"].as_f64().unwrap() - 5.8).abs() < 1e-9);
    assert_eq!(windows[0]["t_r_holds"], false);
    let checks = report["assumptions"].as_array().unwrap();
    let in_box = checks.iter().find(|c| c["assumption"].as_str().unwrap().contains("box")).unwrap();
    assert_eq!(in_box["status"], "holds");
}

#[test]
fn given_constants_replace_the_estimates() {
    let report = json(&[
        "bounds",
        "paper:bounded-duration",
        "--lipschitz-alpha",
        "1",
        "--lipschitz-beta",
        "2",
        "--lipschitz-pi",
        "0.5",
        "--lipschitz-omega",
        "1",
        "--theta-bar",
        "2",
        "--lambda-bar",
        "1",
        "--vartheta",
        "1,2,3,4",
        "--json",
    ]);
    // c_m(L_α + 3θ̄L_π + 3λ̄L_Ω + M L_β) = 3 (1 + 3 + 3 + 8) = 45; w1 = 45 + 4.5 + 4 + 4, w2 = 45 + 1.5 + 4.
    assert_eq!(report["w1"], 57.5);
    assert_eq!(report["w2"], 50.5);
    assert_eq!(report["L_beta"]["given"], true);
    assert_eq!(report["L_beta"]["value"], 2.0);
    assert_eq!(report["box"]["source"], "unused");
    assert_eq!(report["vartheta_i"], serde_json::json!([1.0, 2.0, 3.0, 4.0]));
    assert_eq!(report["theta_bar"], 2.0);
}

#[test]
fn the_box_can_be_stated_three_ways() {
    let symmetric = json(&["bounds", "paper:baseline", "--box", "4", "--json"]);
    let ranges = json(&["bounds", "paper:baseline", "--box", "-4:4,-4:4", "--json"]);
    let groups = json(&["bounds", "paper:baseline", "--box=-4:4,-4:4;-4:4,-4:4;-4:4,-4:4;-4:4,-4:4", "--json"]);
    for report in [&symmetric, &ranges, &groups] {
        assert_eq!(report["box"]["source"], "given");
        assert_eq!(report["box"]["subsystems"][2], serde_json::json!([[-4.0, 4.0], [-4.0, 4.0]]));
        assert_eq!(report["L_beta"]["value"], symmetric["L_beta"]["value"]);
    }
    let narrow = json(&["bounds", "paper:baseline", "--box", "-1:3.5,-9:3", "--samples", "512", "--json"]);
    assert_eq!(narrow["box"]["subsystems"][0], serde_json::json!([[-1.0, 3.5], [-9.0, 3.0]]));
    assert_eq!(narrow["L_alpha"]["subsystems"][0]["samples"], 512 + 5);
    assert!(narrow["L_beta"]["value"].as_f64().unwrap() < symmetric["L_beta"]["value"].as_f64().unwrap());
}

#[test]
fn bad_input_exits_with_code_2_naming_the_flag() {
    for (args, fragment) in [
        (vec!["paper:bounded"], "unknown scenario"),
        (vec!["paper:baseline", "--theta-bar", "-1"], "--theta-bar must be"),
        (vec!["paper:baseline", "--lipschitz-pi", "nan"], "--lipschitz-pi must be"),
        (vec!["paper:baseline", "--vartheta", "1,2"], "--vartheta has 2 values"),
        (vec!["paper:baseline", "--vartheta", "0"], "--vartheta values must be"),
        (vec!["paper:baseline", "--samples", "0"], "--samples must be"),
        (vec!["paper:baseline", "--box", "wide"], "--box `wide`"),
        (vec!["paper:baseline", "--box", "-1:x,0:1"], "`x` in `-1:x` is not a number"),
        (vec!["paper:baseline", "--box", "1:0,0:1"], "lower end 1 is above upper end 0"),
        (vec!["paper:baseline", "--box", "-1:1"], "1 ranges; give one per state coordinate (2)"),
        (vec!["paper:baseline", "--box", "-1:1,-1:1;-1:1,-1:1"], "2 groups for 4 subsystems"),
        (vec!["paper:baseline", "--box", "0"], "--box `0`: the half-width must be a finite number > 0, got 0"),
        (
            vec!["paper:baseline", "--box", "1:0,0:1"],
            "--box `1:0,0:1`: subsystem 1: coordinate 1: lower end 1 is above",
        ),
        (vec!["paper:baseline", "--box", "-1:1,2:2"], "--box: subsystem 1, coordinate 2: [2, 2] is a single point"),
        (vec!["paper:baseline", "--lipschitz-beta", "1e308"], "D_beta = inf is not a finite number"),
        (vec!["paper:baseline", "--dt", "0"], "--dt must be"),
    ] {
        let mut full = vec!["bounds"];
        full.extend(args.iter());
        let out = resilient(&full);
        assert_eq!(out.status.code(), Some(2), "{full:?}: {}", text(&out.stdout));
        assert!(text(&out.stderr).contains(fragment), "{full:?}: {}", text(&out.stderr));
    }
}

#[test]
fn variant_selects_the_variants_and_bounds_from_run_sets_theta_bar() {
    let all = json(&["bounds", "paper:bounded-duration", "--json"]);
    let names: Vec<&String> = all["variants"].as_object().unwrap().keys().collect();
    assert_eq!(names, ["attacked", "paper", "topology"]);
    let one = json(&["bounds", "paper:bounded-duration", "--json", "--variant", "topology", "--bounds-from-run"]);
    let names: Vec<&String> = one["variants"].as_object().unwrap().keys().collect();
    assert_eq!(names, ["topology"]);
    assert_eq!(one["theta_bar_source"]["source"], "baseline_run");
    // 1.1 × the baseline's largest ‖θ̂_i‖ + 0.01: above ‖θ̂_i(0)‖ = √10 (docs/model.md §8).
    assert!(one["theta_bar"].as_f64().unwrap() > 1.1 * 10f64.sqrt() + 0.01);
    // The printed constants stay where they are, whatever the variants.
    assert_eq!(all["w1"], all["variants"]["paper"]["w1"]);
    let out = resilient(&["bounds", "paper:bounded-duration", "--variant", "tight"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).starts_with("error: --variant"), "{}", text(&out.stderr));
    let out = resilient(&["bounds", "paper:bounded-duration", "--bounds-from-run", "--theta-bar", "2"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn the_text_shows_the_variants_side_by_side() {
    let out = resilient(&["bounds", "paper:bounded-duration"]);
    let stdout = text(&out.stdout);
    let header = stdout.lines().skip_while(|l| !l.starts_with("Variants (")).nth(1).unwrap();
    let columns: Vec<&str> = header.split_whitespace().collect();
    assert_eq!(columns, ["paper", "topology", "attacked"]);
    let d_beta = stdout.lines().find(|l| l.starts_with("  D_β (eq. 83")).unwrap();
    // M L_β = 69.23 printed, D_β = 18.31 from the path of four pendulums.
    assert!(d_beta.contains("69.23") && d_beta.contains("18.31"), "{d_beta}");
}

#[test]
fn bench_bounds_prints_the_exponents_on_rings() {
    let out = resilient(&[
        "bench",
        "bounds",
        "--topology",
        "ring",
        "--sizes",
        "100,1000",
        "--samples",
        "16",
        "--threshold-max",
        "0",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let row = stdout.lines().find(|l| l.starts_with("ring") && l.split_whitespace().nth(1) == Some("1000")).unwrap();
    let cells: Vec<&str> = row.split_whitespace().collect();
    // Topology: D_β = 2 L_β on every ring, so t_d* ∝ 1/N (docs/bounds.md §2).
    assert_eq!(cells[3], "2.0000");
    assert_eq!(cells[9], "-1.000", "{row}");
    let paper: f64 = cells[8].parse().unwrap();
    assert!(paper < -2.5, "{row}");
}

#[test]
fn bench_bounds_writes_its_figure_and_finite_data_with_the_thresholds_of_rings() {
    let dir = TempDir::new("bench-bounds");
    let out = resilient(&[
        "bench",
        "bounds",
        "--topology",
        "ring,grid",
        "--sizes",
        "16,20",
        "--samples",
        "16",
        "--threshold-max",
        "20",
        "--points",
        "4",
        "--tol",
        "0.1",
        "--out",
        path(dir.path()),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let png = std::fs::read(dir.path().join("bounds_scaling.png")).expect("the PNG is written");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = std::fs::read_to_string(dir.path().join("bounds_scaling.svg")).expect("the SVG is written");
    assert!(svg.contains("t_d* topology") && svg.contains("empirical threshold"), "the legend names the series");
    let csv = std::fs::read_to_string(dir.path().join("bounds_scaling.csv")).expect("the CSV is written");
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header = reader.headers().unwrap().clone();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4, "{csv}");
    for row in &rows {
        let log10 = |variant: &str| -> f64 { row[column(&format!("t_d_bound_log10_{variant}"))].parse().unwrap() };
        let (paper, topology, attacked) = (log10("paper"), log10("topology"), log10("attacked"));
        assert!(paper.is_finite() && topology.is_finite() && attacked.is_finite(), "{csv}");
        // Tightened bounds are never below the printed one (docs/bounds.md §2).
        assert!(topology >= paper && attacked >= topology - 1e-12, "{csv}");
        let threshold = &row[column("threshold")];
        if &row[column("network")] == "ring" {
            let threshold: f64 = threshold.parse().expect("rings of N ≤ 20 are searched");
            assert!(threshold.is_finite() && threshold > 10f64.powf(topology), "{csv}");
            // The paper's gains differ (1.5 and 2): its ratio is never a conservativeness.
            assert_eq!(&row[column("assumptions_hold_paper")], "false", "{csv}");
        } else {
            assert_eq!(threshold, "", "only rings are searched");
        }
    }
    let stdout = text(&out.stdout);
    assert!(stdout.contains("ratio paper (f): the formula's value, not a guarantee"), "{stdout}");
    assert!(stdout.contains("(resilient threshold --vary duration --bracket dp5)"), "the default search: {stdout}");
    let bad = resilient(&["bench", "bounds", "--sizes", "16", "--threshold-max", "0", "--plot", "figure.pdf"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).starts_with("error: --plot figure.pdf"), "{}", text(&bad.stderr));
    let bad = resilient(&["bench", "bounds", "--sizes", "16", "--threshold-max", "0", "--bracket-rtol", "0"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).starts_with("error: --bracket-rtol must be"), "{}", text(&bad.stderr));
}

/// A large network's text report lists the first 8 and the last 2 subsystems of each per-subsystem listing and says
/// which were left out; `--all` lists every one, and the two agree on the rows both print.
#[test]
fn a_large_network_is_listed_shortened_unless_all() {
    let args = ["bounds", "network:ring:40", "--samples", "64", "--horizon", "2"];
    let shortened = resilient(&args);
    assert!(shortened.status.success(), "{}", text(&shortened.stderr));
    let every = resilient(&[&args[..], &["--all"]].concat());
    assert!(every.status.success(), "{}", text(&every.stderr));
    let (shortened, every) = (text(&shortened.stdout), text(&every.stdout));
    assert!(shortened.contains("    … 30 subsystems left out (9–38)\n"), "{shortened}");
    assert!(shortened.contains(" (40 values in [1.500, 2.000])"), "{shortened}");
    assert!(!shortened.contains("subsystem 20:") && every.contains("subsystem 20:"), "{shortened}");
    assert!(!every.contains("left out"), "{every}");
    for row in ["    subsystem 8: ", "    subsystem 39: ", "    subsystem 40: "] {
        let line = |report: &str| report.lines().find(|l| l.starts_with(row)).map(str::to_string);
        assert_eq!(line(&shortened), line(&every), "{row}");
        assert!(line(&shortened).is_some(), "{row} in\n{shortened}");
    }
    assert!(shortened.lines().count() + 60 < every.lines().count(), "{shortened}");
    // The assumption checks list their findings per subsystem as the other listings are: the failing θ̂ bound and
    // the boxes the run visited, each finding naming its subsystem.
    assert_eq!(shortened.matches("\n               … 30 subsystems left out\n").count(), 2, "{shortened}");
    for finding in ["subsystem 20: projection off", "subsystem 20: ["] {
        assert!(every.contains(finding) && !shortened.contains(finding), "{finding}");
    }
    assert!(shortened.contains("z_i(0) = T_i x_i(0): (3.000, 8.000), ") && shortened.contains(" (40 subsystems)\n"));
    // --json has every subsystem whatever the listing, so the two do not go together.
    let both = resilient(&[&args[..], &["--json", "--all"]].concat());
    assert_eq!(both.status.code(), Some(2), "{}", text(&both.stderr));
}
